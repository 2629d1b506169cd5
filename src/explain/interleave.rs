//! Phase 1 for partially ordered domains: every singleton sub-cover whose leaves may be any
//! subsequence of the observations that the ordering constraints allow.
//!
//! Positions are completed from the last to the first, as in `table`. At position `j`, every
//! node starting there is taken in turn as a first child, and extended, child by child in the
//! order of their first leaves, by nodes starting later (complete, since their positions are
//! done) as the interleaving trie allows: a child starts after the last leaf of every earlier
//! child it must follow and shares no leaf with the others, and an observation skipped for
//! good must be one that a parent below the trie node may have in a gap. A node new at `j`
//! joins the work list and is taken as a first child in its turn, so every combination of
//! children is examined once.
//!
//! With `--prefix`, the same search also makes the unfinished nodes: a node whose subtasks
//! after its chosen children are not observed yet, or one of whose children is unfinished. An
//! unfinished node runs to the last observation (its remaining leaves come later), so every
//! observation from its first leaf on that is not its own stands in one of its gaps, and no
//! child that must follow an unfinished one can have started. Unfinished children may be
//! several, anywhere among the children (a sibling unordered with them started meanwhile).

use rustc_hash::FxHashMap;
use smallvec::SmallVec;

use super::derive::{self, Place};
use super::observations::Observations;
use super::table::{self, Budget, Cx, Derivation, Interrupted, NodeId, Parent, Table};
use crate::causes::Interleaving;
use crate::ir::TaskId;
use crate::logic::Env;
use crate::tree::Intention;

/// Builds the table of a partially ordered domain. `bound` is `--max-interleave`: at most that
/// many other observations between a node's first and last leaf.
pub fn build(
    cx: &Cx<'_>,
    po: &Interleaving,
    budget: Budget,
    bound: Option<usize>,
    prefix: bool,
) -> (Table, Option<Interrupted>) {
    let n = cx.obs.len();
    let mut builder = Builder {
        cx,
        po,
        table: Table::with_room(n),
        budget,
        bound,
        env: Env::with_capacity(64),
        found: Vec::with_capacity(8),
        current: Vec::with_capacity(16),
        chosen: Vec::with_capacity(cx.causes.max_len),
        union: vec![false; n],
        skipped: Vec::new(),
        at: FxHashMap::default(),
        open_at: FxHashMap::default(),
        open_chosen: 0,
        classes: Vec::new(),
        first_of: FxHashMap::default(),
        derived: FxHashMap::default(),
        ticks: 0,
        j: 0,
        prefix,
    };
    let interrupted = builder.run().err();
    let mut table = builder.table;
    if interrupted.is_none() {
        table::compute_stats(&mut table);
    }
    (table, interrupted)
}

struct Builder<'a, 'c> {
    cx: &'a Cx<'c>,
    po: &'a Interleaving,
    table: Table,
    budget: Budget,
    bound: Option<usize>,
    env: Env,
    found: Vec<Parent>,
    /// The nodes starting at `j`, in creation order: the work list.
    current: Vec<NodeId>,
    /// The children chosen so far, in the order of their first leaves.
    chosen: Vec<NodeId>,
    /// Per observation, whether a chosen child covers it.
    union: Vec<bool>,
    /// Observations the chosen children skip for good (before the last one's first leaf).
    skipped: Vec<u32>,
    /// Complete nodes by first leaf and task.
    at: FxHashMap<(u32, TaskId), SmallVec<[NodeId; 4]>>,
    /// Unfinished nodes by first leaf and task.
    open_at: FxHashMap<(u32, TaskId), SmallVec<[NodeId; 4]>>,
    /// How many of the chosen children are unfinished.
    open_chosen: usize,
    /// Per node, its class (see `DeriveKey`), once asked; `NodeId::MAX` before.
    classes: Vec<NodeId>,
    first_of: FxHashMap<(u32, Intention), NodeId>,
    /// The parents found for each key at the current position.
    derived: FxHashMap<DeriveKey, Vec<Parent>>,
    ticks: u32,
    j: usize,
    /// Whether to add the unfinished nodes.
    prefix: bool,
}

impl Builder<'_, '_> {
    fn run(&mut self) -> Result<(), Interrupted> {
        let (cx, n) = (self.cx, self.cx.obs.len());
        for j in (0..n).rev() {
            self.j = j;
            self.derived.clear();
            let first = self.table.nodes.len() as NodeId;
            self.table.by_start[j] = first..first;
            self.current.clear();
            let w = &cx.obs.actions[j];
            let intention = Intention { task: w.task, args: w.args.iter().cloned().map(Some).collect() };
            let leaf = table::insert(&mut self.table, intention, (j as u32, j as u32 + 1), None, None, false);
            self.current.push(leaf);
            let mut i = 0;
            while i < self.current.len() {
                let x = self.current[i];
                i += 1;
                self.budget.tick(&mut self.ticks, 1024)?;
                let Some(prefix) = self.po.first(self.table.node(x).intention.task) else { continue };
                self.choose(x);
                let r = self.extend(prefix, j as u32);
                self.unchoose(x);
                r?;
            }
            for id in self.table.starting_at(j) {
                let node = self.table.node(id);
                let by_start = if node.unfinished { &mut self.open_at } else { &mut self.at };
                by_start.entry((j as u32, node.intention.task)).or_default().push(id);
            }
        }
        Ok(())
    }

    fn choose(&mut self, node: NodeId) {
        self.mark(node, true);
        self.open_chosen += usize::from(self.table.node(node).unfinished);
        self.chosen.push(node);
    }

    fn unchoose(&mut self, node: NodeId) {
        self.chosen.pop();
        self.open_chosen -= usize::from(self.table.node(node).unfinished);
        self.mark(node, false);
    }

    fn mark(&mut self, node: NodeId, on: bool) {
        let node = &self.table.nodes[node as usize];
        for p in node.positions() {
            self.union[p as usize] = on;
        }
    }

    fn disjoint(&self, node: NodeId) -> bool {
        self.table.node(node).positions().all(|p| !self.union[p as usize])
    }

    /// Derives parents of the chosen children at this trie node, then extends them by every
    /// child a step out of it allows. `last` is the first leaf of the last child chosen.
    fn extend(&mut self, prefix: u32, last: u32) -> Result<(), Interrupted> {
        let (po, cx) = (self.po, self.cx);
        // A single child is a unary cause (the whole table is its work list).
        if self.open_chosen == 0 {
            for &entry in po.entries_at(prefix) {
                self.derive_with_chosen(entry, false)?;
            }
        }
        if self.prefix {
            let i = self.chosen.len();
            for &entry in po.entries_under(prefix) {
                let e = &cx.causes.entries[entry as usize];
                if self.open_chosen > 0 || e.children.len() > i || e.elided.iter().any(|&(at, _)| at >= i) {
                    self.derive_with_chosen(entry, true)?;
                }
            }
        }
        if self.chosen.len() == cx.causes.max_len {
            return Ok(());
        }
        self.budget.tick(&mut self.ticks, 1024)?;
        for step in po.steps(prefix) {
            let actions = &cx.obs.actions;
            if !self.skipped.iter().all(|&q| po.may_fill_below(step.next, actions[q as usize].task)) {
                continue;
            }
            // After the last leaf of every earlier child it must follow.
            let after = step.after.iter().map(|&i| self.table.node(self.chosen[i as usize]).end).max().unwrap_or(0);
            let mark = self.skipped.len();
            let n = actions.len() as u32;
            for p in last + 1..n {
                if self.union[p as usize] {
                    continue;
                }
                if p >= after {
                    let mut candidates = self.at.get(&(p, step.task)).cloned().unwrap_or_default();
                    if let Some(open) = self.open_at.get(&(p, step.task)) {
                        candidates.extend_from_slice(open);
                    }
                    for y in candidates {
                        if !self.disjoint(y) {
                            continue;
                        }
                        self.choose(y);
                        let r = self.extend(step.next, p);
                        self.unchoose(y);
                        r?;
                    }
                }
                // Any later child leaves `p` to a gap of the parent, for good.
                if !po.may_fill_below(step.next, actions[p as usize].task) {
                    break;
                }
                if self.bound.is_some_and(|b| self.skipped.len() >= b) {
                    if self.reaches_further(step.task, p + 1, after) {
                        self.table.interleave_cut = true;
                    }
                    break;
                }
                self.skipped.push(p);
            }
            self.skipped.truncate(mark);
        }
        Ok(())
    }

    /// Whether a node of `task` starts at or after `from` (and `after`) on a free observation.
    fn reaches_further(&self, task: TaskId, from: u32, after: u32) -> bool {
        (from.max(after)..self.cx.obs.len() as u32).any(|q| !self.union[q as usize] && self.at.contains_key(&(q, task)))
    }

    fn derive_with_chosen(&mut self, entry: u32, unfinished: bool) -> Result<(), Interrupted> {
        let children = std::mem::take(&mut self.chosen);
        let r = self.derive(entry, &children, unfinished);
        self.chosen = children;
        r
    }

    /// Adds the parents a CAUSES entry yields for these children (the chosen ones): complete
    /// ones, or `unfinished` ones whose subtasks after them are still to be done.
    fn derive(&mut self, entry: u32, children: &[NodeId], unfinished: bool) -> Result<(), Interrupted> {
        let (cx, j) = (self.cx, self.j);
        let parent = cx.causes.entries[entry as usize].parent;
        let k = if unfinished {
            cx.obs.len()
        } else {
            children.iter().map(|&c| self.table.node(c).end).max().unwrap_or(j as u32) as usize
        };
        let mut gaps = 0;
        for q in j..k {
            if !self.union[q] {
                if !self.po.may_fill(parent, cx.obs.actions[q].task) {
                    return Ok(());
                }
                gaps += 1;
            }
        }
        self.found.clear();
        // The parents depend on the children's intentions and first leaves, not on their
        // other leaves: children that differ only there are derived once.
        let key =
            DeriveKey { entry, k: k as u32, unfinished, children: children.iter().map(|&c| self.class(c)).collect() };
        if let Some(found) = self.derived.get(&key) {
            self.found.extend_from_slice(found);
        } else {
            let reductions = reductions(cx, self.po, entry, j);
            let place = Place { j, k, reductions: &reductions, pending_after: unfinished.then_some(children.len()) };
            derive::parents(cx, &self.table, &mut self.env, entry, children, place, &mut self.found)
                .map_err(Interrupted::Eval)?;
            self.derived.insert(key, self.found.clone());
        }
        if self.found.is_empty() {
            return Ok(());
        }
        if self.bound.is_some_and(|b| gaps > b) {
            self.table.interleave_cut = true;
            return Ok(());
        }
        let leaves = (gaps > 0).then(|| self.leaf_bits(j, k));
        if !self.table.caused.contains(children) {
            self.table.caused.insert(table::Children::from_slice(children));
        }
        for found in std::mem::take(&mut self.found) {
            let intention = Intention { task: parent, args: found.args };
            let children = table::Children::from_slice(children);
            let derivation = Derivation { entry, children, empty: found.empty };
            if unfinished && self.table.has_partial_tree(cx.causes, &intention, (j as u32, k as u32), &derivation) {
                continue;
            }
            let table = &mut self.table;
            let before = table.nodes.len();
            let span = (j as u32, k as u32);
            let id = table::insert(table, intention, span, leaves.clone(), Some(derivation), unfinished);
            if table.nodes.len() > before {
                self.current.push(id);
                if table.nodes.len() > self.budget.max_nodes {
                    return Err(Interrupted::TooLarge);
                }
            }
        }
        Ok(())
    }

    /// The first node with this node's intention and first leaf.
    fn class(&mut self, node: NodeId) -> NodeId {
        let table = &self.table;
        self.classes.resize(table.nodes.len(), NodeId::MAX);
        if self.classes[node as usize] == NodeId::MAX {
            let n = table.node(node);
            let first = *self.first_of.entry((n.start, n.intention.clone())).or_insert(node);
            self.classes[node as usize] = first;
        }
        self.classes[node as usize]
    }

    /// The chosen children's leaves from `j` to `k`, one bit each from `j`.
    fn leaf_bits(&self, j: usize, k: usize) -> Box<[u64]> {
        let mut bits = vec![0u64; (k - j).div_ceil(64)];
        for q in j..k {
            if self.union[q] {
                bits[(q - j) / 64] |= 1 << ((q - j) % 64);
            }
        }
        bits.into()
    }
}

/// The states a parent by this entry with its first leaf at `j` may have been reduced in.
fn reductions(cx: &Cx<'_>, po: &Interleaving, entry: u32, j: usize) -> SmallVec<[usize; 4]> {
    reduction_points(po, cx.obs, cx.causes.entries[entry as usize].parent, j)
}

/// The states a node of `task` with its first leaf at `j` may have been reduced in: the
/// actions just before `j` may belong to tasks that interleave with it (done after its
/// reduction, before its first action), back to the first that cannot.
pub(super) fn reduction_points(po: &Interleaving, obs: &Observations, task: TaskId, j: usize) -> SmallVec<[usize; 4]> {
    let mut at: SmallVec<[usize; 4]> = SmallVec::new();
    at.push(j);
    let mut from = j;
    while from > 0 && po.may_fill(task, obs.actions[from - 1].task) {
        from -= 1;
        at.push(from);
    }
    at
}

/// What the parents a CAUSES entry yields at the current position depend on.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
struct DeriveKey {
    entry: u32,
    k: u32,
    unfinished: bool,
    /// Each child's class: the first node with its intention and first leaf.
    children: SmallVec<[NodeId; 4]>,
}
