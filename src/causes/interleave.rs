//! The CAUSES table read for interleaved covering trees.
//!
//! When the subtrees of unordered subtasks may interleave, a node's leaves are a subsequence
//! of the observations, and its children, taken in the order of their first leaves, follow one
//! of its branch's orders: an entry of the table. Two facts keep the search for them small:
//! - which earlier children must be finished before a child starts (the ordering constraints
//!   among the kept children), keyed into a trie of their own, so the search never tries a
//!   child before the end of one it must follow;
//! - which actions can stand in a gap of a node: only actions of a subtask unordered with it
//!   or with one of its ancestors, so a task that no unordered subtask reaches has no gaps, and
//!   its children must follow one another without leaving any.

use rustc_hash::FxHashMap;
use smallvec::SmallVec;

use super::CauseEntry;
use crate::ir::{Domain, Precedence, TaskId, TaskKind};

/// Positions of earlier kept children (in an entry's order) that a child must follow: only the
/// immediate ones, the others follow from them.
pub type After = SmallVec<[u16; 2]>;

/// One edge of the trie: the next child's task and which earlier children it must follow.
#[derive(Clone, Debug)]
pub struct Step {
    /// The child's task.
    pub task: TaskId,
    /// The earlier children whose last leaf must come before its first.
    pub after: After,
    /// The trie node it leads to.
    pub next: u32,
}

/// Which subtasks of its branch an entry's children are: the kept ones in order, and the
/// elided ones in the order of `CauseEntry::elided`.
#[derive(Clone, Debug)]
pub struct EntrySubtasks {
    /// The subtask each kept child is.
    pub kept: Box<[usize]>,
    /// The subtask each elided child is.
    pub elided: Box<[usize]>,
}

/// A set of tasks, one bit per task id.
type TaskSet = Box<[u64]>;

fn contains(set: &[u64], task: TaskId) -> bool {
    set[task.index() / 64] >> (task.index() % 64) & 1 == 1
}

fn union(into: &mut [u64], other: &[u64]) -> bool {
    let mut changed = false;
    for (a, b) in into.iter_mut().zip(other) {
        changed |= *b & !*a != 0;
        *a |= b;
    }
    changed
}

#[derive(Clone, Debug, Default)]
struct TrieNode {
    steps: Vec<Step>,
    entries: Vec<u32>,
    /// The entries at or below this node: the ways a parent may go on after these children
    /// (`explain --prefix`), one per partial tree they make (see `Interleaving::build`).
    under: Vec<u32>,
    /// The actions that may stand in a gap of a parent of some entry at or below this node.
    fill: TaskSet,
}

/// The interleaving index of a partially ordered domain.
#[derive(Clone, Debug)]
pub struct Interleaving {
    /// Node 0 is the root.
    trie: Vec<TrieNode>,
    /// The root's steps by task (a first child follows nothing).
    first: FxHashMap<TaskId, u32>,
    /// Per task, the actions that may stand in a gap of one of its nodes.
    fill: Vec<TaskSet>,
}

impl Interleaving {
    /// The index, for a domain with some partially ordered branch; `subtasks` says, per
    /// entry, which subtask of its branch each child is.
    pub fn build(domain: &Domain, entries: &[CauseEntry], subtasks: &[EntrySubtasks]) -> Option<Interleaving> {
        let partial = domain.methods.iter().flat_map(|m| &m.branches).any(|b| b.subtasks.total_order().is_none());
        if !partial {
            return None;
        }
        let words = domain.tasks.len().div_ceil(64);
        let fill = fill_sets(domain, words);
        // Each node's fill is gathered once the trie is complete (below).
        let mut trie = vec![TrieNode::default()];
        let mut order: Option<((u32, usize), Precedence)> = None;
        for (id, e) in entries.iter().enumerate() {
            let key = (e.method.0, e.branch);
            if order.as_ref().is_none_or(|(k, _)| *k != key) {
                let branch = &domain.methods[e.method.index()].branches[e.branch];
                order = Some((key, branch.subtasks.precedence()));
            }
            let Some((_, precedence)) = &order else { continue };
            let mut at = 0usize;
            for (m, child) in e.children.iter().enumerate() {
                let after = immediate_predecessors(precedence, &subtasks[id].kept, m);
                let found = trie[at].steps.iter().find(|s| s.task == child.task && s.after == after).map(|s| s.next);
                at = match found {
                    Some(next) => next as usize,
                    None => {
                        let next = trie.len() as u32;
                        trie.push(TrieNode::default());
                        trie[at].steps.push(Step { task: child.task, after, next });
                        next as usize
                    }
                };
                // Entries of one branch that agree on the subtasks observed so far, and on which
                // were observed empty among them, make the same partial tree: the rest is
                // still to do, in whatever order.
                let same = |o: &u32| same_so_far(entries, subtasks, *o as usize, id, m + 1);
                if !trie[at].under.iter().any(same) {
                    trie[at].under.push(id as u32);
                }
            }
            trie[at].entries.push(id as u32);
        }
        // A node's children were created after it: one pass from the last node gathers each
        // node's fill from its entries and the nodes below it.
        for i in (0..trie.len()).rev() {
            let mut f = vec![0u64; words];
            for &e in &trie[i].entries {
                union(&mut f, &fill[entries[e as usize].parent.index()]);
            }
            for s in &trie[i].steps {
                union(&mut f, &trie[s.next as usize].fill);
            }
            trie[i].fill = f.into();
        }
        let first = trie[0].steps.iter().map(|s| (s.task, s.next)).collect();
        Some(Interleaving { trie, first, fill })
    }

    /// The trie node after a first child of this task, if any entry starts with it.
    pub fn first(&self, task: TaskId) -> Option<u32> {
        self.first.get(&task).copied()
    }

    /// The steps out of a trie node.
    pub fn steps(&self, at: u32) -> &[Step] {
        &self.trie[at as usize].steps
    }

    /// The entries whose kept children are exactly the steps to this node.
    pub fn entries_at(&self, at: u32) -> &[u32] {
        &self.trie[at as usize].entries
    }

    /// The entries whose kept children start with the steps to this node, in declaration order.
    pub fn entries_under(&self, at: u32) -> &[u32] {
        &self.trie[at as usize].under
    }

    /// Whether an action of this task may stand in a gap of a parent of an entry at or below
    /// this node.
    pub fn may_fill_below(&self, at: u32, action: TaskId) -> bool {
        contains(&self.trie[at as usize].fill, action)
    }

    /// Whether an action of this task may stand in a gap of a node of `task`.
    pub fn may_fill(&self, task: TaskId, action: TaskId) -> bool {
        contains(&self.fill[task.index()], action)
    }
}

/// Whether two entries have the same branch, the same first `i` kept subtasks, and the same
/// elided subtasks, standing in the same places, before the `i`-th kept one.
fn same_so_far(entries: &[CauseEntry], subtasks: &[EntrySubtasks], a: usize, b: usize, i: usize) -> bool {
    let (ea, eb) = (&entries[a], &entries[b]);
    let elided_before = |e: &CauseEntry, s: &EntrySubtasks| {
        let mut v: SmallVec<[(usize, usize); 4]> =
            e.elided.iter().zip(s.elided.iter()).filter(|((at, _), _)| *at < i).map(|((at, _), &t)| (t, *at)).collect();
        v.sort_unstable();
        v
    };
    (ea.method, ea.branch) == (eb.method, eb.branch)
        && subtasks[a].kept[..i] == subtasks[b].kept[..i]
        && elided_before(ea, &subtasks[a]) == elided_before(eb, &subtasks[b])
}

/// The earlier kept children child `m` must follow, without those implied by the others.
fn immediate_predecessors(order: &Precedence, kept: &[usize], m: usize) -> After {
    let before: SmallVec<[usize; 8]> = (0..m).filter(|&i| order.before(kept[i], kept[m])).collect();
    before
        .iter()
        .copied()
        .filter(|&i| !before.iter().any(|&k| k > i && order.before(kept[i], kept[k])))
        .map(|i| i as u16)
        .collect()
}

/// Per task, the actions that may stand in a gap of one of its nodes: a least fixed point. A
/// gap of a node is filled by a subtree of a subtask unordered with it in its parent's branch,
/// or it is a gap of the parent.
fn fill_sets(domain: &Domain, words: usize) -> Vec<TaskSet> {
    let actions = reachable_actions(domain, words);
    let branches: Vec<(TaskId, &crate::ir::Network, Precedence)> = domain
        .methods
        .iter()
        .flat_map(|m| m.branches.iter().map(move |b| (m.task, &b.subtasks, b.subtasks.precedence())))
        .collect();
    let mut fill: Vec<Vec<u64>> = vec![vec![0; words]; domain.tasks.len()];
    loop {
        let mut changed = false;
        for (parent, network, order) in &branches {
            let tasks = network.tasks();
            for (a, child) in tasks.iter().enumerate() {
                let mut add = fill[parent.index()].clone();
                for (b, other) in tasks.iter().enumerate() {
                    if order.unordered(a, b) {
                        union(&mut add, &actions[other.task.index()]);
                    }
                }
                changed |= union(&mut fill[child.task.index()], &add);
            }
        }
        if !changed {
            return fill.into_iter().map(Into::into).collect();
        }
    }
}

/// Per task, the primitive tasks its decompositions can reach (itself, for a primitive one).
fn reachable_actions(domain: &Domain, words: usize) -> Vec<Vec<u64>> {
    let mut reach: Vec<Vec<u64>> = vec![vec![0; words]; domain.tasks.len()];
    for (t, task) in domain.tasks.iter().enumerate() {
        if matches!(task.kind, TaskKind::Primitive(_)) {
            reach[t][t / 64] |= 1 << (t % 64);
        }
    }
    loop {
        let mut changed = false;
        for m in &domain.methods {
            for b in &m.branches {
                for child in b.subtasks.tasks() {
                    let below = reach[child.task.index()].clone();
                    changed |= union(&mut reach[m.task.index()], &below);
                }
            }
        }
        if !changed {
            return reach;
        }
    }
}
