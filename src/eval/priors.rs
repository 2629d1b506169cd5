//! Learning the method-choice model from a corpus (`htnc priors`), and its file format.
//!
//! Each session is explained, and each node of its true tree is looked up in the table by its
//! task and leaves; the derivation whose children are the true children says which method and
//! branch refined it (a node two branches could have produced counts half for each). Nodes the
//! table lacks (their subtrees interleave past what EXPLAIN recognises, or no cause holds) and
//! empty subtrees are not counted. Probabilities are smoothed by adding one to every count.

use rayon::prelude::*;
use serde_json::{Value as Json, json};

use super::corpus::{Session, TrueTree};
use super::truth::agrees;
use crate::causes::Causes;
use crate::explain::{self, Model, NodeId, Options, Table};
use crate::ir::{Domain, Fact, Symbol, TaskKind, Value};
use crate::tree::Intention;

/// The format name written into and required of a priors file.
pub const FORMAT: &str = "htnc-priors/1";

/// Counts gathered from a corpus.
#[derive(Clone, Debug, PartialEq)]
pub struct Counts {
    /// Per task, sessions with it as the goal.
    pub goal: Vec<f64>,
    /// Per method, per branch, nodes it refined (fractions where two could have).
    pub branch: Vec<Vec<f64>>,
    /// Sessions read.
    pub sessions: usize,
    /// Compound nodes with actions whose branch was found.
    pub matched: usize,
    /// Compound nodes with actions the table lacks.
    pub unmatched: usize,
}

impl Counts {
    fn zero(domain: &Domain) -> Counts {
        Counts {
            goal: vec![0.0; domain.tasks.len()],
            branch: domain.methods.iter().map(|m| vec![0.0; m.branches.len()]).collect(),
            sessions: 0,
            matched: 0,
            unmatched: 0,
        }
    }

    fn merge(mut self, o: Counts) -> Counts {
        self.goal.iter_mut().zip(&o.goal).for_each(|(a, b)| *a += b);
        for (a, b) in self.branch.iter_mut().zip(&o.branch) {
            a.iter_mut().zip(b).for_each(|(x, y)| *x += y);
        }
        self.sessions += o.sessions;
        self.matched += o.matched;
        self.unmatched += o.unmatched;
        self
    }

    /// The model, with add-one smoothing: goals over every task, branches over each task's
    /// branches (of all its methods).
    pub fn model(&self, domain: &Domain) -> Model {
        let goals: f64 = self.goal.iter().sum::<f64>() + domain.tasks.len() as f64;
        let goal = self.goal.iter().map(|c| (c + 1.0) / goals).collect();
        let branch = domain
            .methods
            .iter()
            .enumerate()
            .map(|(mi, m)| {
                let of_task =
                    |f: &dyn Fn(usize) -> f64| -> f64 { domain.methods_of(m.task).iter().map(|o| f(o.index())).sum() };
                let total = of_task(&|o| self.branch[o].iter().sum::<f64>() + self.branch[o].len() as f64);
                self.branch[mi].iter().map(|c| (c + 1.0) / total).collect()
            })
            .collect();
        Model { goal, branch }
    }

    /// The priors file: counts and smoothed probabilities, by task name and branch position.
    pub fn to_json(&self, domain: &Domain) -> Json {
        let model = self.model(domain);
        let goals: Vec<Json> = domain
            .tasks
            .iter()
            .enumerate()
            .map(|(t, task)| json!({"task": task.name.as_str(), "count": self.goal[t], "probability": model.goal[t]}))
            .collect();
        let methods: Vec<Json> = domain
            .tasks
            .iter()
            .filter(|t| matches!(t.kind, TaskKind::Compound(_)))
            .map(|task| {
                let TaskKind::Compound(ms) = &task.kind else { unreachable!("filtered") };
                let branches: Vec<Json> = ms
                    .iter()
                    .enumerate()
                    .flat_map(|(i, &m)| (0..domain.methods[m.index()].branches.len()).map(move |b| (i, m, b)))
                    .map(|(i, m, b)| {
                        json!({"method": i, "branch": b, "label": domain.branch_label(m, b),
                            "count": self.branch[m.index()][b], "probability": model.branch[m.index()][b]})
                    })
                    .collect();
                json!({"task": task.name.as_str(), "branches": branches})
            })
            .collect();
        json!({"format": FORMAT, "smoothing": "add-one", "sessions": self.sessions,
            "nodes": {"matched": self.matched, "unmatched": self.unmatched},
            "goals": goals, "methods": methods})
    }
}

/// Reads a priors file's probabilities for a domain. Tasks and branches the file does not
/// name keep the uniform model's values; a name or position the domain lacks is an error.
pub fn read_model(domain: &Domain, text: &str) -> Result<Model, String> {
    let json: Json = serde_json::from_str(text).map_err(|e| format!("not JSON: {e}"))?;
    if json.get("format").and_then(Json::as_str) != Some(FORMAT) {
        return Err(format!("`format` must be \"{FORMAT}\""));
    }
    let mut model = Model::uniform(domain);
    let task_of = |v: Option<&Json>, at: &str| -> Result<crate::ir::TaskId, String> {
        let name = v.and_then(Json::as_str).ok_or(format!("{at}: `task` must be a task name"))?;
        domain.task(Symbol::intern(name)).ok_or(format!("{at}: the domain has no task `{name}`"))
    };
    let number = |v: Option<&Json>, at: &str| -> Result<f64, String> {
        v.and_then(Json::as_f64)
            .filter(|p| (0.0..=1.0).contains(p))
            .ok_or(format!("{at}: `probability` must be a number in [0, 1]"))
    };
    for (i, g) in json.get("goals").and_then(Json::as_array).ok_or("`goals` must be an array")?.iter().enumerate() {
        let at = format!("goals[{i}]");
        model.goal[task_of(g.get("task"), &at)?.index()] = number(g.get("probability"), &at)?;
    }
    for (i, m) in json.get("methods").and_then(Json::as_array).ok_or("`methods` must be an array")?.iter().enumerate() {
        let at = format!("methods[{i}]");
        let task = task_of(m.get("task"), &at)?;
        let methods = domain.methods_of(task);
        for (k, b) in m
            .get("branches")
            .and_then(Json::as_array)
            .ok_or(format!("{at}: `branches` must be an array"))?
            .iter()
            .enumerate()
        {
            let at = format!("{at}.branches[{k}]");
            let index = |key: &str| b.get(key).and_then(Json::as_u64).map(|x| x as usize);
            let (Some(mi), Some(bi)) = (index("method"), index("branch")) else {
                return Err(format!("{at}: `method` and `branch` must be positions"));
            };
            let Some(&method) = methods.get(mi).filter(|m| bi < domain.methods[m.index()].branches.len()) else {
                return Err(format!("{at}: the task has no method {mi} with a branch {bi}"));
            };
            if let Some(label) = b.get("label").and_then(Json::as_str)
                && label != domain.branch_label(method, bi)
            {
                return Err(format!(
                    "{at}: the branch there is `{}`, not `{label}` (priors of another domain?)",
                    domain.branch_label(method, bi)
                ));
            }
            model.branch[method.index()][bi] = number(b.get("probability"), &at)?;
        }
    }
    Ok(model)
}

/// Counts goals and branches over a corpus, in parallel.
pub fn train(domain: &Domain, causes: &Causes, common: &[Fact], sessions: &[Session], options: &Options) -> Counts {
    sessions
        .par_iter()
        .map(|s| session(domain, causes, common, s, options))
        .reduce(|| Counts::zero(domain), Counts::merge)
}

fn session(domain: &Domain, causes: &Causes, common: &[Fact], s: &Session, options: &Options) -> Counts {
    let mut counts = Counts::zero(domain);
    counts.sessions = 1;
    if let Some(goal) = s.goal(domain) {
        counts.goal[goal.task.index()] += 1.0;
    }
    let (Some(tree), Ok(obs)) = (&s.tree, s.replay(domain, common)) else { return counts };
    let Ok(e) = explain::explain(domain, causes, &obs, options) else { return counts };
    let mut used = vec![false; s.actions.len()];
    let mut walk = Walk { domain, causes, table: &e.table, actions: &s.actions, used: &mut used, counts: &mut counts };
    walk.node(tree);
    counts
}

struct Walk<'a> {
    domain: &'a Domain,
    causes: &'a Causes,
    table: &'a Table,
    actions: &'a [(Symbol, Box<[Value]>)],
    used: &'a mut [bool],
    counts: &'a mut Counts,
}

impl Walk<'_> {
    /// The subtree's leaves and the table nodes that stand for it, counting its branch.
    fn node(&mut self, tree: &TrueTree) -> Option<(Vec<u32>, Vec<NodeId>)> {
        crate::stack::deep(|| match tree {
            TrueTree::Action((name, args)) => {
                let at = (0..self.actions.len())
                    .find(|&i| !self.used[i] && self.actions[i].0 == *name && self.actions[i].1 == *args)?;
                self.used[at] = true;
                let task = self.domain.task(*name)?;
                let leaf = self
                    .table
                    .over(task, at as u32, at as u32 + 1)
                    .iter()
                    .copied()
                    .filter(|&id| self.table.node(id).derivations.is_empty());
                Some((vec![at as u32], leaf.collect()))
            }
            TrueTree::Task((name, args), children) => {
                let mut kids = Vec::new();
                for c in children {
                    let (leaves, nodes) = self.node(c)?;
                    if !leaves.is_empty() {
                        kids.push((leaves, nodes));
                    }
                }
                kids.sort_by_key(|(l, _)| l[0]);
                let mut mine: Vec<u32> = kids.iter().flat_map(|(l, _)| l.iter().copied()).collect();
                mine.sort_unstable();
                if mine.is_empty() {
                    return Some((mine, Vec::new()));
                }
                let task = self.domain.task(*name)?;
                let goal = Intention { task, args: args.iter().cloned().map(Some).collect() };
                let (start, end) = (mine[0], mine[mine.len() - 1] + 1);
                let nodes: Vec<NodeId> = self
                    .table
                    .over(task, start, end)
                    .iter()
                    .copied()
                    .filter(|&id| {
                        let n = self.table.node(id);
                        !n.unfinished && agrees(&n.intention, &goal) && n.positions().eq(mine.iter().copied())
                    })
                    .collect();
                self.count(&nodes, &kids);
                Some((mine, nodes))
            }
        })
    }

    /// Counts the branches whose derivations have these children, each share alike.
    fn count(&mut self, nodes: &[NodeId], kids: &[(Vec<u32>, Vec<NodeId>)]) {
        let mut branches = Vec::new();
        for &id in nodes {
            for d in &self.table.node(id).derivations {
                let same =
                    d.children.len() == kids.len() && d.children.iter().zip(kids).all(|(c, (_, k))| k.contains(c));
                let e = &self.causes.entries[d.entry as usize];
                if same && !branches.contains(&(e.method, e.branch)) {
                    branches.push((e.method, e.branch));
                }
            }
        }
        if branches.is_empty() {
            self.counts.unmatched += 1;
            return;
        }
        self.counts.matched += 1;
        let share = 1.0 / branches.len() as f64;
        for (m, b) in branches {
            self.counts.branch[m.index()][b] += share;
        }
    }
}
