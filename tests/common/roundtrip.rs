//! The plan → explain round trip: EXPLAIN must recover what the planner did.

use htnc::CompiledDomain;
use htnc::explain::{Explanation, Intention, NodeId, Observations, Parsimony, Table, Tree};
use htnc::ir::Network;
use htnc::logic::State;
use htnc::planner::{self, Options};

/// Plans `tasks` from `init` (randomly with `seed`, each subtree contiguous: the covering
/// trees EXPLAIN finds), explains the plan's actions, and checks that every planned top-level
/// task is recovered with exactly the planner's tree. Returns false when there is no plan to
/// check.
pub fn round_trip(d: &CompiledDomain, init: &State, tasks: &Network, seed: Option<u64>) -> bool {
    round_trip_with(d, init, tasks, seed, planner::Ordering::Contiguous).is_some()
}

/// The round trip with the planner's subtrees ordered as `ordering` says (interleaved ones are
/// explained by interleaved covering trees). Returns whether the plan's trees interleave, or
/// `None` when there is no plan to check.
pub fn round_trip_with(
    d: &CompiledDomain,
    init: &State,
    tasks: &Network,
    seed: Option<u64>,
    ordering: planner::Ordering,
) -> Option<bool> {
    let options = Options { random: seed, ordering: Some(ordering), ..Options::default() };
    let outcome = planner::plan(&d.domain, init.clone(), tasks, &options).expect("plan");
    let plan = outcome.plans.first()?;
    if plan.actions.is_empty() {
        return None;
    }
    let obs = htnc::explain::observations::replay(
        &d.domain,
        &init.facts(&d.domain),
        plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect(),
    )
    .expect("the plan replays");
    recovered(d, &obs, &plan.trees);
    Some(plan.trees.iter().any(Tree::is_interleaved))
}

/// Checks that EXPLAIN recovers planned trees from the observations of their actions.
pub fn recovered(d: &CompiledDomain, obs: &Observations, trees: &[Tree]) {
    let e = explain(d, obs);
    for tree in trees {
        let Tree::Task { task, start, end, .. } = tree else { continue };
        if start == end {
            continue;
        }
        let node = find(&e.table, task, &tree.leaves())
            .unwrap_or_else(|| panic!("planned task {task:?} [{start},{end}) is not a singleton cover"));
        assert!(derivable(d, &e.table, tree), "the planner's tree of {task:?} is not a covering tree EXPLAIN found");
        if trees.len() == 1 {
            let graph = e.graph.as_ref().expect("complete explanation");
            let top = graph.contains(&[node]);
            let n = obs.len() as u32;
            let under = e
                .table
                .starting_at(0)
                .any(|r| e.table.node(r).end == n && graph.contains(&[r]) && reaches(&e.table, r, node));
            assert!(top || under, "planned task {task:?} is neither a top-level cover nor under one");
        }
    }
}

fn explain(d: &CompiledDomain, obs: &Observations) -> Explanation {
    let options = htnc::explain::Options { parsimony: Parsimony::MinCardinality, max_covers: 10, ..Default::default() };
    htnc::explain::explain(&d.domain, &d.causes, obs, &options).expect("explain")
}

/// Whether `to` is `from` or below it through any derivation.
fn reaches(table: &Table, from: NodeId, to: NodeId) -> bool {
    let mut seen = vec![false; table.nodes.len()];
    let mut stack = vec![from];
    while let Some(n) = stack.pop() {
        if n == to {
            return true;
        }
        if std::mem::replace(&mut seen[n as usize], true) {
            continue;
        }
        for d in &table.node(n).derivations {
            stack.extend(d.children.iter().copied());
        }
    }
    false
}

/// Whether the table holds this exact tree: every node, branch, child and empty child.
pub fn derivable(d: &CompiledDomain, table: &Table, tree: &Tree) -> bool {
    match tree {
        Tree::Action { task, at } => table.find(task, *at, at + 1).is_some(),
        Tree::Task { task, branch, children, .. } => {
            let Some(node) = find(table, task, &tree.leaves()) else { return false };
            let kept: Vec<&Tree> = children.iter().filter(|c| !is_empty(c)).collect();
            let empty: Vec<&Tree> = children.iter().filter(|c| is_empty(c)).collect();
            table.node(node).derivations.iter().any(|der| {
                let entry = &d.causes.entries[der.entry as usize];
                d.domain.branch_label(entry.method, entry.branch) == *branch
                    && der.children.len() == kept.len()
                    && der.children.iter().zip(&kept).all(|(&c, k)| same(table, c, k) && derivable(d, table, k))
                    && der.empty.len() == empty.len()
                    && same_empties(&der.empty, entry, &empty)
            })
        }
    }
}

/// Whether the empty children of a derivation are those of the tree, in some order (the
/// planner orders an interleaved node's empty children by when it reduced them, EXPLAIN by
/// the branch order it matched).
fn same_empties(args: &[htnc::explain::table::Args], entry: &htnc::causes::CauseEntry, empty: &[&Tree]) -> bool {
    let mut unused: Vec<Intention> = args
        .iter()
        .zip(entry.elided.iter())
        .map(|(a, (_, template))| Intention { task: template.task, args: a.iter().cloned().collect() })
        .collect();
    empty.iter().all(|t| {
        let Tree::Task { task, .. } = t else { return false };
        match unused.iter().position(|found| agrees(found, task)) {
            Some(i) => {
                unused.swap_remove(i);
                true
            }
            None => false,
        }
    })
}

/// The node over exactly these leaves whose intention agrees with `task` (an argument EXPLAIN
/// left unknown agrees with any value).
fn find(table: &Table, task: &Intention, leaves: &[u32]) -> Option<NodeId> {
    let start = *leaves.first()?;
    table.starting_at(start as usize).find(|&n| {
        let node = table.node(n);
        agrees(&node.intention, task) && node.positions().eq(leaves.iter().copied())
    })
}

fn agrees(found: &Intention, planned: &Intention) -> bool {
    found.task == planned.task && found.args.iter().zip(planned.args.iter()).all(|(f, p)| f.is_none() || f == p)
}

fn is_empty(t: &Tree) -> bool {
    matches!(t, Tree::Task { start, end, .. } if start == end)
}

fn same(table: &Table, node: NodeId, t: &Tree) -> bool {
    let n = table.node(node);
    match t {
        Tree::Action { task, at } => agrees(&n.intention, task) && n.start == *at && n.end == at + 1,
        Tree::Task { task, .. } => agrees(&n.intention, task) && n.positions().eq(t.leaves()),
    }
}
