//! Imitation results as text, JSON and DOT.

use serde_json::Value as Json;

use super::plan::{self, action_json};
use super::trees::PlanTreeJson;
use super::trees::{intention_json, intention_text, tree_dot};
use crate::imitation::Imitation;
use crate::ir::{Domain, Value};

/// What rendering an imitation needs.
pub struct View<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The result.
    pub imitation: &'a Imitation,
}

impl View<'_> {
    /// Demo objects named by the chosen cover, in order of first mention.
    fn manipulated(&self) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for i in &self.imitation.chosen.intentions {
            for a in i.args.iter().flatten() {
                if let Value::Sym(s) = a
                    && self.imitation.matching.pairs.contains_key(&*s.as_str())
                    && !out.iter().any(|o| **o == *s.as_str())
                {
                    out.push(s.to_string());
                }
            }
        }
        out
    }

    /// Readable text: the chosen cover, the matching of the objects it names, the intentions
    /// in the scene, and the plan with its tree.
    pub fn text(&self) -> String {
        let im = self.imitation;
        let mut out = format!(
            "chosen cover ({} intentions, of {} minimum-cardinality covers):\n",
            im.chosen.intentions.len(),
            im.chosen.candidates
        );
        for i in &im.chosen.intentions {
            out.push_str(&format!("  {}\n", intention_text(self.domain, i)));
        }
        let named = self.manipulated();
        out.push_str(&format!(
            "matching ({} demo objects matched, similarity {}); the objects the cover names:\n",
            im.matching.pairs.len(),
            im.matching.similarity
        ));
        for o in &named {
            out.push_str(&format!("  {o} -> {}\n", im.matching.pairs[o]));
        }
        out.push_str("intentions in the scene:\n");
        for i in &im.intentions {
            out.push_str(&format!("  {}\n", intention_text(self.domain, i)));
        }
        out.push_str(
            &plan::View { domain: self.domain, problem: "imitation", outcome: &im.outcome, stats: None }.text(),
        );
        out
    }

    /// The JSON document: `status`, `matching` (demo id → scene id), `cover`, `intentions`,
    /// `plan` (`actions`, `tree`; absent without a plan), and `failure` when there is none.
    pub fn json(&self) -> Json {
        let im = self.imitation;
        let outcome =
            plan::View { domain: self.domain, problem: "imitation", outcome: &im.outcome, stats: None }.json();
        let outcome = serde_json::to_value(outcome).expect("plans serialise");
        let plan = im.outcome.plans.first().map(|p| {
            serde_json::json!({
                "actions": p.actions.iter().map(|a| action_json(self.domain, a)).collect::<Vec<_>>(),
                "tree": PlanTreeJson::new(self.domain, "imitation", &p.trees),
            })
        });
        let mut doc = serde_json::json!({
            "status": outcome["status"],
            "matching": im.matching.pairs,
            "cover": im.chosen.intentions.iter().map(|i| intention_json(self.domain, i)).collect::<Vec<_>>(),
            "intentions": im.intentions.iter().map(|i| intention_json(self.domain, i)).collect::<Vec<_>>(),
        });
        if let Some(plan) = plan {
            doc["plan"] = plan;
        }
        if let Some(failure) = outcome.get("failure") {
            doc["failure"] = failure.clone();
        }
        doc
    }

    /// DOT: the demonstration's chosen covering trees and the new plan's trees, side by side.
    pub fn dot(&self) -> String {
        let im = self.imitation;
        let mut out = String::from(
            "digraph imitation {\n  rankdir=TB;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n",
        );
        let mut next = 0;
        out.push_str("  subgraph cluster_demo {\n    label=\"demonstration\";\n");
        for t in &im.chosen.trees {
            tree_dot(self.domain, t, &mut next, &mut out);
        }
        out.push_str("  }\n");
        if let Some(p) = im.outcome.plans.first() {
            out.push_str("  subgraph cluster_plan {\n    label=\"plan in the scene\";\n");
            for t in &p.trees {
                tree_dot(self.domain, t, &mut next, &mut out);
            }
            out.push_str("  }\n");
        }
        out.push_str("}\n");
        out
    }
}
