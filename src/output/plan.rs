//! Plans as text, JSON and DOT.

use serde::Serialize;
use serde_json::Value as Json;

use super::trees::{PlanTreeJson, intention_json, tree_dot, tree_text};
use crate::ir::print;
use crate::ir::{Domain, Fact, GroundTask};
use crate::planner::{Outcome, Reason, Status};
use crate::tree::{Intention, Tree};

/// What rendering a planning outcome needs.
pub struct View<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// The problem's name (for the root of multi-task trees).
    pub problem: &'a str,
    /// The outcome.
    pub outcome: &'a Outcome,
    /// Whether to show the search's statistics, with the process's peak memory if known.
    pub stats: Option<Option<u64>>,
}

fn action(domain: &Domain, t: &GroundTask) -> String {
    print::ground(domain.tasks[t.task.index()].name, &t.args)
}

pub(crate) fn action_json(domain: &Domain, t: &GroundTask) -> Json {
    intention_json(domain, &Intention { task: t.task, args: t.args.iter().cloned().map(Some).collect() })
}

fn fact_json(f: &Fact) -> Json {
    let mut items = vec![Json::String(f.pred.to_string())];
    items.extend(f.args.iter().map(|v| serde_json::to_value(v).unwrap_or(Json::Null)));
    Json::Array(items)
}

impl<'a> View<'a> {
    /// Readable text.
    pub fn text(&self) -> String {
        let o = self.outcome;
        let mut out = String::new();
        match o.status {
            Status::Found | Status::TimedOut if !o.plans.is_empty() => {}
            _ => {
                out.push_str(&self.failure_text());
                out.push_str(&self.stats_text());
                return out;
            }
        }
        if o.status == Status::TimedOut {
            out.push_str("timed out; plans found so far:\n");
        }
        for (i, plan) in o.plans.iter().enumerate() {
            out.push_str(&format!("plan {} ({} actions, cost {}):\n", i + 1, plan.actions.len(), plan.cost));
            for (j, a) in plan.actions.iter().enumerate() {
                out.push_str(&format!("  {j:>3} {}\n", action(self.domain, a)));
            }
            out.push_str("tree:\n");
            for t in &plan.trees {
                tree_text(self.domain, t, 1, &mut out);
            }
            if let Some(state) = &plan.final_state {
                out.push_str("final state:\n");
                for f in state {
                    out.push_str(&format!("  {}\n", print::ground(f.pred, &f.args)));
                }
            }
        }
        out.push_str(&self.stats_text());
        out
    }

    fn failure_text(&self) -> String {
        let o = self.outcome;
        let what = match o.status {
            Status::TimedOut => "timed out before finding a plan",
            Status::DepthLimit => "no plan within the depth limit",
            _ => "no plan",
        };
        match &o.failure {
            Some(f) => {
                let reason = match f.reason {
                    Reason::NotApplicable => "its operator's precondition does not hold",
                    Reason::NoMethod => "no branch of any of its methods applies",
                    Reason::DepthLimit => "the depth limit was reached",
                    Reason::Loop => "it recurs below itself with the same arguments in the same state (loop check)",
                    Reason::GoalNotReached => "every task was accomplished, but the goal does not hold at the end",
                };
                format!(
                    "{what}: top-level task {} could not be decomposed\ndeepest point: after {} action(s), {} failed: {reason}\n",
                    action(self.domain, &f.top_level),
                    f.actions,
                    action(self.domain, &f.task)
                )
            }
            None => format!("{what}\n"),
        }
    }

    /// The JSON document (the keys are part of htnc's interface).
    pub fn json(&self) -> PlanJson<'a> {
        let o = self.outcome;
        PlanJson {
            status: o.status,
            plans: o
                .plans
                .iter()
                .map(|p| PlanEntry {
                    actions: p.actions.iter().map(|a| action_json(self.domain, a)).collect(),
                    tree: PlanTreeJson::new(self.domain, self.problem, &p.trees),
                    cost: p.cost,
                    final_state: p.final_state.as_ref().map(|s| s.iter().map(fact_json).collect()),
                })
                .collect(),
            failure: o.failure.as_ref().map(|f| FailureJson {
                top_level: action_json(self.domain, &f.top_level),
                task: action_json(self.domain, &f.task),
                actions: f.actions,
                reason: f.reason,
            }),
            stats: self.stats.map(|peak| StatsJson { search: o.stats, peak_memory_bytes: peak }),
        }
    }

    /// The statistics line of `--stats`.
    fn stats_text(&self) -> String {
        let Some(peak) = self.stats else { return String::new() };
        let s = self.outcome.stats;
        let memory = peak.map_or("unknown".to_string(), |b| format!("{:.1} MiB", b as f64 / 1048576.0));
        format!(
            "stats: {} nodes expanded, {} backtracks, {} loops pruned, peak memory {memory}\n",
            s.nodes_expanded, s.backtracks, s.loops_pruned
        )
    }

    /// DOT: each plan's tree as a cluster.
    pub fn dot(&self) -> String {
        let mut out =
            String::from("digraph plan {\n  rankdir=TB;\n  node [shape=box, style=rounded, fontname=\"Helvetica\"];\n");
        let mut next = 0;
        for (i, plan) in self.outcome.plans.iter().enumerate() {
            out.push_str(&format!("  subgraph cluster_{} {{\n    label=\"plan {}\";\n", i + 1, i + 1));
            for t in &plan.trees {
                tree_dot(self.domain, t, &mut next, &mut out);
            }
            out.push_str("  }\n");
        }
        out.push_str("}\n");
        out
    }
}

/// `htnc plan --format json`.
#[derive(Serialize)]
pub struct PlanJson<'a> {
    status: Status,
    plans: Vec<PlanEntry<'a>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    failure: Option<FailureJson>,
    #[serde(skip_serializing_if = "Option::is_none")]
    stats: Option<StatsJson>,
}

#[derive(Serialize)]
struct StatsJson {
    #[serde(flatten)]
    search: crate::planner::Stats,
    peak_memory_bytes: Option<u64>,
}

#[derive(Serialize)]
struct PlanEntry<'a> {
    actions: Vec<Json>,
    tree: PlanTreeJson<'a>,
    cost: f64,
    #[serde(skip_serializing_if = "Option::is_none")]
    final_state: Option<Vec<Json>>,
}

#[derive(Serialize)]
struct FailureJson {
    top_level: Json,
    task: Json,
    actions: usize,
    reason: Reason,
}

/// One line of a generated corpus, in the Monroe corpus format: `id`, `goal`, `tree`,
/// `actions`, `init`, `interleaved`, `sequential`.
pub fn session_json(domain: &Domain, problem: &crate::ir::Problem, session: &crate::planner::corpus::Session) -> Json {
    let plan = &session.plan;
    let goal = match plan.trees.as_slice() {
        [Tree::Task { task, .. }] | [Tree::Action { task, .. }] => intention_json(domain, task),
        _ => Json::Null,
    };
    serde_json::json!({
        "id": format!("session-{:05}", session.number),
        "goal": goal,
        "tree": PlanTreeJson::new(domain, &problem.name.as_str(), &plan.trees),
        "actions": plan.actions.iter().map(|a| action_json(domain, a)).collect::<Vec<_>>(),
        "init": problem.facts.iter().map(fact_json).collect::<Vec<_>>(),
        "interleaved": session.interleaved,
        "sequential": session.sequential,
    })
}
