//! Where the truth is in an explanation: whether a session's goal is a top-level cover
//! (exactly, or up to arguments EXPLAIN left unknown), and, when it is not, which node of the
//! session's true tree the explanation lacks.

use super::corpus::TrueTree;
use crate::explain::{Graph, Table};
use crate::ir::print;
use crate::ir::{Domain, Symbol, Value};
use crate::tree::Intention;

/// Whether the goal covers all the actions as a top-level cover.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Found {
    /// With every argument as the goal has it.
    pub exact: bool,
    /// With every argument EXPLAIN determined as the goal has it (the others unknown).
    pub up_to_unknown: bool,
}

/// Looks for the goal among the single-root top-level covers.
pub fn find(table: &Table, graph: &Graph, goal: &Intention, n: u32) -> Found {
    let mut found = Found::default();
    for root in table.starting_at(0).filter(|&r| table.node(r).end == n && graph.contains(&[r])) {
        let intention = &table.node(root).intention;
        found.exact |= intention == goal;
        found.up_to_unknown |= agrees(intention, goal);
    }
    found
}

/// Whether some covering tree of the goal spans all `n` actions (top-level or not).
pub fn covers(table: &Table, goal: &Intention, n: u32) -> bool {
    table.over(goal.task, 0, n).iter().any(|&r| table.node(r).is_contiguous() && agrees(&table.node(r).intention, goal))
}

/// Whether an inferred intention is the goal where it is known.
pub(super) fn agrees(found: &Intention, goal: &Intention) -> bool {
    found.agrees(goal)
}

/// A node of the true tree that the explanation lacks.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Missed {
    /// The node's task, `(NAME ARG …)`.
    pub task: String,
    /// The positions of its actions.
    pub leaves: Vec<u32>,
    /// Whether its actions are not one contiguous run (siblings' actions interleave).
    #[serde(skip)]
    pub interleaved: bool,
}

/// The first node of the true tree, deepest first, that the table of singleton sub-covers does
/// not hold over its actions (no cause for its children in the state before its first
/// action; `interleaved` says whether those actions are one run). `None` when every node with
/// actions is in the table; `Some` with no task when the tree's leaves are not the actions.
pub fn missed(domain: &Domain, table: &Table, tree: &TrueTree, actions: &[(Symbol, Box<[Value]>)]) -> Option<Missed> {
    let mut used = vec![false; actions.len()];
    let mut out = None;
    let mismatch = leaves(domain, table, tree, actions, &mut used, &mut out).is_none();
    if mismatch && out.is_none() {
        return Some(Missed {
            task: "(leaves differ from the actions)".to_string(),
            leaves: Vec::new(),
            interleaved: false,
        });
    }
    out
}

/// The positions of a subtree's actions (matched to the first unused equal action), checking
/// each compound node on the way up; stops at the first node missed.
fn leaves(
    domain: &Domain,
    table: &Table,
    tree: &TrueTree,
    actions: &[(Symbol, Box<[Value]>)],
    used: &mut [bool],
    out: &mut Option<Missed>,
) -> Option<Vec<u32>> {
    crate::stack::deep(|| match tree {
        TrueTree::Action((name, args)) => {
            let at = (0..actions.len()).find(|&i| !used[i] && actions[i].0 == *name && actions[i].1 == *args)?;
            used[at] = true;
            Some(vec![at as u32])
        }
        TrueTree::Task((name, args), children) => {
            let mut mine = Vec::new();
            for c in children {
                mine.extend(leaves(domain, table, c, actions, used, out)?);
            }
            mine.sort_unstable();
            let (Some(&start), Some(&last)) = (mine.first(), mine.last()) else { return Some(mine) };
            let interleaved = (last - start + 1) as usize != mine.len();
            let present = in_table(domain, table, *name, args, &mine);
            if !present {
                *out = Some(Missed { task: print::ground(name, args), leaves: mine, interleaved });
                return None;
            }
            Some(mine)
        }
    })
}

/// Whether the table holds the task over exactly these leaves (increasing, not empty), up to
/// arguments left unknown.
fn in_table(domain: &Domain, table: &Table, name: Symbol, args: &[Value], leaves: &[u32]) -> bool {
    let Some(task) = domain.task(name) else { return false };
    let goal = Intention { task, args: args.iter().cloned().map(Some).collect() };
    let (start, end) = (leaves[0], leaves[leaves.len() - 1] + 1);
    table.over(task, start, end).iter().any(|&id| {
        let node = table.node(id);
        agrees(&node.intention, &goal) && node.positions().eq(leaves.iter().copied())
    })
}
