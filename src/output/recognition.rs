//! Recognitions as text and JSON (`htnc recognize`).

use serde_json::{Value as Json, json};

use super::explanation::completion_json;
use super::trees::{intention_json, intention_text};
use crate::explain::complete::Completion;
use crate::ir::Domain;
use crate::recognize::{Goal, Recognition};

/// What rendering a recognition needs.
pub struct View<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The recognition.
    pub recognition: &'a Recognition,
    /// List at most this many goals.
    pub top: usize,
    /// The rank of the input's own goal among the candidates, when it names one.
    pub truth: Option<Option<usize>>,
}

impl View<'_> {
    fn shown(&self) -> &[Goal] {
        let goals = &self.recognition.goals;
        &goals[..goals.len().min(self.top)]
    }

    /// The JSON document (the keys are part of htnc's interface).
    pub fn json(&self) -> Json {
        let r = self.recognition;
        let goals: Vec<Json> = self
            .shown()
            .iter()
            .map(|g| {
                json!({
                    "task": intention_json(self.domain, &g.intention),
                    "probability": g.probability,
                    "unfinished": g.unfinished,
                    "completion": completion_json(self.domain, &g.completion),
                })
            })
            .collect();
        let mut out = json!({
            "status": r.status,
            "observations": r.observations,
            "goals": goals,
            "counts": {"candidates": r.goals.len()},
        });
        if let Some(rank) = self.truth {
            out["true_goal_rank"] = json!(rank.map(|i| i + 1));
        }
        out
    }

    /// One line per goal: probability, task, and how it goes on.
    pub fn text(&self) -> String {
        let r = self.recognition;
        let status =
            serde_json::to_value(r.status).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default();
        let mut out = format!("{} observations: {status}; {} candidate goals\n", r.observations, r.goals.len());
        for (i, g) in self.shown().iter().enumerate() {
            let next = match &g.completion {
                Completion::Found(a) if !g.unfinished || a.is_empty() => "done".to_string(),
                Completion::Found(a) => {
                    let name = |x: &crate::ir::GroundTask| self.domain.tasks[x.task.index()].name;
                    let steps: Vec<String> = a.iter().map(|x| crate::ir::print::ground(name(x), &x.args)).collect();
                    format!("then {}", steps.join(" "))
                }
                Completion::Impossible => "cannot be finished".to_string(),
                Completion::CutShort => "completion search cut short".to_string(),
            };
            out.push_str(&format!(
                "{:>3}. {:.4} {}  {next}\n",
                i + 1,
                g.probability,
                intention_text(self.domain, &g.intention)
            ));
        }
        if let Some(rank) = self.truth {
            out.push_str(&match rank {
                Some(i) => format!("the input's goal is candidate {}\n", i + 1),
                None => "the input's goal is not among the candidates\n".to_string(),
            });
        }
        out
    }
}
