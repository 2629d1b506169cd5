//! Explanations as text (indented trees), JSON, and DOT (the covering forest).

use serde::Serialize;
use serde_json::Value as Json;

use super::plan::action_json;
use super::trees::{TreeJson, intention_json, intention_text, tree_dot, tree_text};
use crate::causes::Causes;
use crate::explain::complete::Completion;
use crate::explain::{Count, Explanation, NodeId, Observations, Status, Tree, tree};
use crate::ir::Domain;

/// What rendering an explanation needs.
pub struct View<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// Its CAUSES table.
    pub causes: &'a Causes,
    /// The observations.
    pub obs: &'a Observations,
    /// The explanation.
    pub explanation: &'a Explanation,
}

fn status_text(s: Status) -> &'static str {
    match s {
        Status::Complete => "complete",
        Status::TimedOut => "timed out",
        Status::CoverLimit => "cover limit reached",
        Status::InterleaveBound => "interleaving cut at the bound",
    }
}

fn count(c: &Option<Count>) -> String {
    c.as_ref().map_or_else(|| "unknown".to_string(), |c| c.to_string())
}

impl<'a> View<'a> {
    fn tree(&self, node: NodeId) -> Tree {
        tree(self.domain, self.causes, self.obs, &self.explanation.table, node)
    }

    /// Readable text: counts, then each selected cover as indented trees.
    pub fn text(&self) -> String {
        let e = self.explanation;
        let mut out = format!(
            "{} observations: {}\ntop-level covers: {}; minimum cardinality: {} ({} of them)\n{}: {} selected, {} shown\n",
            e.observations,
            status_text(e.status),
            count(&e.counts.top_level),
            e.counts.cardinality.map_or_else(|| "unknown".to_string(), |c| c.to_string()),
            count(&e.counts.min_cardinality),
            serde_json::to_value(e.parsimony).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default(),
            count(&e.counts.selected),
            e.covers.len()
        );
        for (i, cover) in e.covers.iter().enumerate() {
            let roots: Vec<String> =
                cover.iter().map(|&r| intention_text(self.domain, &e.table.node(r).intention)).collect();
            out.push_str(&format!("\ncover {}: {}\n", i + 1, roots.join(" ")));
            for &r in cover {
                tree_text(self.domain, &self.tree(r), 1, &mut out);
                if let Some(c) = e.table.completions.get(&r) {
                    out.push_str(&format!("  (unfinished) {}\n", completion_text(self.domain, c)));
                }
            }
        }
        out
    }

    /// The JSON document (the keys are part of htnc's interface).
    pub fn json(&self) -> ExplanationJson<'a> {
        let e = self.explanation;
        ExplanationJson {
            status: e.status,
            observations: e.observations,
            parsimony: e.parsimony,
            interleave_bound: e.interleave_bound,
            counts: CountsJson {
                top_level: e.counts.top_level.clone(),
                min_cardinality: e.counts.min_cardinality.clone(),
                cardinality: e.counts.cardinality,
                selected: e.counts.selected.clone(),
            },
            covers: e
                .covers
                .iter()
                .map(|cover| CoverJson {
                    roots: cover
                        .iter()
                        .map(|&r| {
                            let node = e.table.node(r);
                            RootJson {
                                task: intention_json(self.domain, &node.intention),
                                start: node.start,
                                end: node.end,
                                tree: TreeJson::new(self.domain, self.tree(r)),
                                unfinished: node.unfinished,
                                completion: e.table.completions.get(&r).map(|c| completion_json(self.domain, c)),
                            }
                        })
                        .collect(),
                })
                .collect(),
        }
    }

    /// Graphviz DOT of the covering forests of the selected covers, one cluster per cover.
    pub fn dot(&self) -> String {
        let mut out = String::from(
            "digraph explanation {\n  rankdir=TB;\n  ordering=out;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n",
        );
        let mut next = 0usize;
        for (i, cover) in self.explanation.covers.iter().enumerate() {
            out.push_str(&format!("  subgraph cluster_{} {{\n    label=\"cover {}\";\n", i + 1, i + 1));
            let roots: Vec<usize> =
                cover.iter().map(|&r| tree_dot(self.domain, &self.tree(r), &mut next, &mut out)).collect();
            // Roots side by side, in the order they cover the observations.
            if roots.len() > 1 {
                let chain: Vec<String> = roots.iter().map(|r| format!("n{r}")).collect();
                out.push_str(&format!("    {{ rank=same; {} [style=invis]; }}\n", chain.join(" -> ")));
            }
            out.push_str("  }\n");
        }
        out.push_str("}\n");
        out
    }
}

/// `htnc explain --format json`.
#[derive(Serialize)]
pub struct ExplanationJson<'a> {
    status: Status,
    observations: usize,
    parsimony: crate::explain::Parsimony,
    interleave_bound: Option<usize>,
    counts: CountsJson,
    covers: Vec<CoverJson<'a>>,
}

#[derive(Serialize)]
struct CountsJson {
    top_level: Option<Count>,
    min_cardinality: Option<Count>,
    cardinality: Option<i64>,
    selected: Option<Count>,
}

#[derive(Serialize)]
struct CoverJson<'a> {
    roots: Vec<RootJson<'a>>,
}

#[derive(Serialize)]
struct RootJson<'a> {
    task: Json,
    start: u32,
    end: u32,
    tree: TreeJson<'a>,
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    unfinished: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    completion: Option<Json>,
}

/// `{"status": "found" | "impossible" | "cut-short", "actions": [[NAME, ARG…], …]}`.
pub fn completion_json(domain: &Domain, c: &Completion) -> Json {
    let (status, actions) = match c {
        Completion::Found(actions) => ("found", actions.iter().map(|a| action_json(domain, a)).collect()),
        Completion::Impossible => ("impossible", Vec::new()),
        Completion::CutShort => ("cut-short", Vec::new()),
    };
    serde_json::json!({ "status": status, "actions": actions })
}

/// One line saying how an unfinished root goes on.
fn completion_text(domain: &Domain, c: &Completion) -> String {
    match c {
        Completion::Found(actions) if actions.is_empty() => "completion: nothing more to do".to_string(),
        Completion::Found(actions) => {
            let steps: Vec<String> =
                actions.iter().map(|a| crate::ir::print::ground(domain.tasks[a.task.index()].name, &a.args)).collect();
            format!("completion: {}", steps.join(" "))
        }
        Completion::Impossible => "completion: none exists".to_string(),
        Completion::CutShort => "completion: search cut short".to_string(),
    }
}
