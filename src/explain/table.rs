//! Phase 1, SSCOVERS: every singleton sub-cover of every contiguous span of observations.
//!
//! Spans are completed in the order copct uses (start descending, end ascending), so when the
//! span `[j, k)` is processed every shorter span it can be built from is complete. Each
//! combination of child nodes is therefore examined exactly once (the semi-naive property),
//! except single-child causes within the span, which are closed over with a worklist until
//! nothing new appears. Child sequences are enumerated by walking the CAUSES prefix trie, so a
//! sequence that starts like no child list of any method is never extended; and each is walked
//! once, from its first child as soon as that child's span is complete (the nodes after it all
//! are), then kept for the span it covers.

use std::ops::Range;

use rustc_hash::{FxHashMap, FxHashSet};
use smallvec::SmallVec;

use super::Observations;
use super::derive::{Place, parents};
use crate::causes::{Causes, Prefix};
use crate::deadline::Deadline;
use crate::ir::{Domain, TaskId, Value};
use crate::logic::{Env, EvalError};
pub use crate::tree::{Intention, IntentionArgs};

/// Index of a node in the table.
pub type NodeId = u32;

/// A singleton sub-cover: an intention covering the observations `[start, end)`.
#[derive(Clone, Debug)]
pub struct Node {
    /// The task and arguments.
    pub intention: Intention,
    /// First covered observation.
    pub start: u32,
    /// One past the last covered observation.
    pub end: u32,
    /// Which observations of `[start, end)` it covers, one bit each from `start`, when not all
    /// of them (its subtree interleaves with another); `None` for a contiguous node.
    pub leaves: Option<Box<[u64]>>,
    /// The ways it causes its span; empty for an observation itself. The first one only uses
    /// nodes created before this one, so following first derivations always terminates.
    /// Most nodes have exactly one, kept inline.
    pub derivations: SmallVec<[Derivation; 1]>,
    /// Tree statistics for the parsimony criteria.
    pub stats: Stats,
    /// Whether it is unfinished (`explain --prefix`): it covers the observations from `start`
    /// to the last, and some of its subtasks are not observed yet.
    pub unfinished: bool,
}

/// One way a node causes its span: a CAUSES entry and the child nodes it matched.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Derivation {
    /// Index into `Causes::entries`.
    pub entry: u32,
    /// The children, in order (at most M, usually few enough to stay inline).
    pub children: Children,
    /// Arguments of the entry's elided (empty) children, in the entry's order; for an
    /// unfinished node, of those before its last observed child (its subtasks after
    /// `children` in the entry's order are still to be done).
    pub empty: Box<[Args]>,
}

/// A child sequence of a derivation.
pub type Children = SmallVec<[NodeId; 4]>;

/// Arguments of an elided child: inline for the usual one or two, since a derivation stores
/// them for each of its elided children.
pub type Args = SmallVec<[Option<Value>; 2]>;

/// A parent found for a child sequence.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Parent {
    /// The parent's arguments.
    pub args: IntentionArgs,
    /// Arguments of the elided children.
    pub empty: Box<[Args]>,
}

/// Covering-tree statistics of a node, each the best over its derivations for the criterion
/// that uses it (as copct keeps one table row per derivation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Stats {
    /// Longest shortest causal chain to a leaf (minimax depth maximises the minimum of these).
    pub depth_min: i64,
    /// Longest causal chain to a leaf.
    pub depth_max: i64,
    /// Fewest nodes in its covering tree.
    pub size_min: i64,
    /// Most nodes in its covering tree.
    pub size_max: i64,
}

impl Node {
    /// Whether it covers every observation of `[start, end)`.
    pub fn is_contiguous(&self) -> bool {
        self.leaves.is_none()
    }

    /// Whether it covers observation `pos`.
    pub fn covers(&self, pos: u32) -> bool {
        match &self.leaves {
            _ if pos < self.start || pos >= self.end => false,
            None => true,
            Some(bits) => {
                let i = (pos - self.start) as usize;
                bits[i / 64] >> (i % 64) & 1 == 1
            }
        }
    }

    /// The observations it covers, in increasing order.
    pub fn positions(&self) -> impl Iterator<Item = u32> + '_ {
        (self.start..self.end).filter(|&p| self.covers(p))
    }
}

impl Stats {
    const LEAF: Stats = Stats { depth_min: 0, depth_max: 0, size_min: 1, size_max: 1 };
}

/// The g table.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Every node.
    pub nodes: Vec<Node>,
    /// Nodes by start position, in creation order. Spans are completed by descending start,
    /// so the nodes starting at one position are a run of consecutive ids.
    pub(super) by_start: Vec<Range<NodeId>>,
    /// Nodes by task and span. Hashing these alone is cheap (arguments may be matrices) and
    /// needs no copy of the intention; nodes of one task over one span are few.
    index: FxHashMap<(TaskId, u32, u32), SmallVec<[NodeId; 1]>>,
    /// Every child sequence that has a cause. Phase 1 examines every contiguous sequence of
    /// nodes whose names some method's subtasks spell, so a window of roots has a cause
    /// exactly when it is in here.
    pub(super) caused: FxHashSet<Children>,
    /// Whether `--max-interleave` left out some combination of nodes the domain allows.
    pub interleave_cut: bool,
    /// With `--prefix`, whether each unfinished node that may be a root can be completed.
    pub completions: FxHashMap<NodeId, super::complete::Completion>,
}

impl Table {
    /// An empty table for `n` observations, with room for a few nodes per observation (what
    /// the bundled domains' tables hold) instead of growing from nothing.
    pub(super) fn with_room(n: usize) -> Table {
        let room = 4 * n;
        Table {
            nodes: Vec::with_capacity(room),
            by_start: vec![0..0; n + 1],
            index: FxHashMap::with_capacity_and_hasher(room, Default::default()),
            caused: FxHashSet::with_capacity_and_hasher(room, Default::default()),
            interleave_cut: false,
            completions: FxHashMap::default(),
        }
    }

    /// The contiguous node of an intention over a span, if any.
    pub fn find(&self, intention: &Intention, start: u32, end: u32) -> Option<NodeId> {
        let ids = self.index.get(&(intention.task, start, end))?;
        ids.iter().copied().find(|&id| {
            let node = &self.nodes[id as usize];
            node.leaves.is_none() && !node.unfinished && node.intention == *intention
        })
    }

    /// The nodes of a task from `start` to `end`, contiguous or not.
    pub fn over(&self, task: TaskId, start: u32, end: u32) -> &[NodeId] {
        self.index.get(&(task, start, end)).map_or(&[], |ids| ids.as_slice())
    }

    /// Whether an unfinished node of this intention over `[start, end)` already has this
    /// partial tree by another entry of the same branch (entries that differ only in the order
    /// of what comes after the observed children).
    pub(super) fn has_partial_tree(
        &self,
        causes: &Causes,
        intention: &Intention,
        span: (u32, u32),
        d: &Derivation,
    ) -> bool {
        let branch = |x: &Derivation| {
            let e = &causes.entries[x.entry as usize];
            (e.method, e.branch)
        };
        self.over(intention.task, span.0, span.1).iter().any(|&id| {
            let node = self.node(id);
            node.unfinished
                && node.intention == *intention
                && node
                    .derivations
                    .iter()
                    .any(|x| branch(x) == branch(d) && x.children == d.children && x.empty == d.empty)
        })
    }

    /// The nodes starting at an observation position (none past the end), in creation order.
    pub fn starting_at(&self, pos: usize) -> Range<NodeId> {
        self.by_start.get(pos).cloned().unwrap_or_default()
    }

    /// The node.
    pub fn node(&self, id: NodeId) -> &Node {
        &self.nodes[id as usize]
    }

    /// Whether this sequence of nodes is the child sequence of some derivation.
    pub fn has_cause(&self, children: &[NodeId]) -> bool {
        self.caused.contains(children)
    }

    /// Whether a node may be a root: not an unfinished one known to have no completion.
    pub fn may_be_root(&self, id: NodeId) -> bool {
        !matches!(self.completions.get(&id), Some(super::complete::Completion::Impossible))
    }
}

/// Limits on phase 1.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Stop when this instant passes.
    pub deadline: Deadline,
    /// Refuse to grow the table beyond this many nodes.
    pub max_nodes: usize,
}

impl Budget {
    /// Counts a step of work in `ticks`, and looks at the deadline every `every` steps
    /// (reading it may read the clock).
    pub(super) fn tick(&self, ticks: &mut u32, every: u32) -> Result<(), Interrupted> {
        *ticks += 1;
        if ticks.is_multiple_of(every) && self.deadline.passed() {
            return Err(Interrupted::TimedOut);
        }
        Ok(())
    }
}

/// How phase 1 ended early.
#[derive(Debug)]
pub enum Interrupted {
    /// The deadline passed.
    TimedOut,
    /// The node limit was reached.
    TooLarge,
    /// A condition could not be evaluated.
    Eval(EvalError),
}

/// Context shared by phase 1 and the mid-level checks of phase 2.
pub struct Cx<'a> {
    /// The domain.
    pub domain: &'a Domain,
    /// Its CAUSES table.
    pub causes: &'a Causes,
    /// The observations and states.
    pub obs: &'a Observations,
    /// Which ground tasks are empty in which observation's state, as found so far: the same
    /// elided child is checked for many derivations.
    pub empty: super::empty::Memo,
}

impl<'a> Cx<'a> {
    /// What phase 1 reads, with nothing checked yet.
    pub fn new(domain: &'a Domain, causes: &'a Causes, obs: &'a Observations) -> Cx<'a> {
        Cx { domain, causes, obs, empty: super::empty::Memo::default() }
    }
}

/// Builds the table, with the unfinished nodes too when `prefix`; when interrupted, also says
/// why (the table then holds what was found).
pub fn build(cx: &Cx<'_>, budget: Budget, prefix: bool) -> (Table, Option<Interrupted>) {
    let n = cx.obs.len();
    // Tables of the bundled domains hold a few nodes per observation: start with room for
    // that instead of growing from nothing.
    let table = Table::with_room(n);
    let mut builder = Builder {
        cx,
        table,
        budget,
        // Room for the usual frames and spans, so the buffers rarely grow.
        env: Env::with_capacity(64),
        found: Vec::with_capacity(8),
        current: Vec::with_capacity(16),
        chosen: Vec::with_capacity(cx.causes.max_len),
        waiting: vec![Vec::new(); n + 1],
        complete_to: if prefix { vec![NodeId::MAX; n + 1] } else { Vec::new() },
        ticks: 0,
        j: 0,
        k: 0,
        prefix,
    };
    let interrupted = builder.run().err();
    let mut table = builder.table;
    if interrupted.is_none() {
        compute_stats(&mut table);
    }
    (table, interrupted)
}

/// Phase 1 in progress: the table so far, the span `[j, k)` being completed, and buffers
/// reused from span to span.
struct Builder<'a, 'c> {
    cx: &'a Cx<'c>,
    table: Table,
    budget: Budget,
    env: Env,
    /// Parents found for one child sequence.
    found: Vec<Parent>,
    /// Nodes of the current span, for the closure over single-child causes.
    current: Vec<NodeId>,
    /// The child sequence being extended.
    chosen: Vec<NodeId>,
    /// For the current start, by end: the child sequences of two or more nodes over that span
    /// that spell some entry's children, with the trie position they reach, in the order their
    /// nodes were created (first child first), as the trie walk found them.
    waiting: Vec<Vec<(Prefix, Children)>>,
    /// With `prefix`, for each start, where its run of complete nodes ends: its unfinished
    /// nodes follow them (`NodeId::MAX` while there are none), and are no children of a
    /// complete node. Empty without `prefix`, as there are no unfinished nodes.
    complete_to: Vec<NodeId>,
    ticks: u32,
    j: usize,
    k: usize,
    /// Whether to add the unfinished nodes.
    prefix: bool,
}

impl Builder<'_, '_> {
    fn run(&mut self) -> Result<(), Interrupted> {
        let (cx, n) = (self.cx, self.cx.obs.len());
        for j in (0..n).rev() {
            let first = self.table.nodes.len() as NodeId;
            self.table.by_start[j] = first..first;
            for k in j + 1..=n {
                // Checked per span and per derivation too: a domain whose causes are all
                // single children walks nothing, and a hook in a precondition may be slow.
                self.budget.tick(&mut self.ticks, 1024)?;
                (self.j, self.k) = (j, k);
                self.current.clear();
                let created = self.table.nodes.len() as NodeId;
                if k == j + 1 {
                    let w = &cx.obs.actions[j];
                    let intention = Intention { task: w.task, args: w.args.iter().cloned().map(Some).collect() };
                    let id = insert(&mut self.table, intention, (j as u32, k as u32), None, None, false);
                    self.current.push(id);
                }
                self.combinations(k)?;
                // Single-child causes within the span, until nothing new appears.
                let mut i = 0;
                while i < self.current.len() {
                    let child = self.current[i];
                    i += 1;
                    let task = self.table.node(child).intention.task;
                    let Some(prefix) = cx.causes.step(cx.causes.root(), task) else { continue };
                    for &entry in cx.causes.entries_at(prefix) {
                        self.derive(entry, &[child])?;
                    }
                }
                // The span's nodes are complete: each may be the first child of longer spans.
                for first in created..self.table.nodes.len() as NodeId {
                    let task = self.table.node(first).intention.task;
                    let Some(prefix) = cx.causes.step(cx.causes.root(), task) else { continue };
                    self.chosen.push(first);
                    let walked = self.walk(k, prefix);
                    self.chosen.pop();
                    walked?;
                }
            }
            if self.prefix {
                self.complete_to[j] = self.table.by_start[j].end;
                super::prefix::unfinished_at(cx, &mut self.table, &mut self.env, j, self.budget, &mut self.ticks)?;
            }
        }
        Ok(())
    }

    /// Derives the parents of the sequences of two or more children over the span `[j, k)`, all
    /// from complete shorter spans, that the walks from their first children left for it.
    fn combinations(&mut self, k: usize) -> Result<(), Interrupted> {
        let waiting = std::mem::take(&mut self.waiting[k]);
        let entries = |prefix: Prefix| self.cx.causes.entries_at(prefix);
        let derived = waiting.iter().try_for_each(|(prefix, children)| {
            entries(*prefix).iter().try_for_each(|&entry| self.derive(entry, children))
        });
        // Keep the buffer's room for the next start.
        self.waiting[k] = waiting;
        self.waiting[k].clear();
        derived
    }

    /// Extends `chosen`, which covers `[j, p)`, by every node starting at `p` that the CAUSES
    /// trie allows after `prefix`, keeping each sequence of two or more that spells some entry's
    /// children for the span it covers. The nodes after `j` are complete, so each sequence is
    /// walked once however many spans are completed after it.
    fn walk(&mut self, p: usize, prefix: Prefix) -> Result<(), Interrupted> {
        let cx = self.cx;
        if self.chosen.len() >= 2 && !cx.causes.entries_at(prefix).is_empty() {
            self.waiting[p].push((prefix, Children::from_slice(&self.chosen)));
        }
        if self.chosen.len() == cx.causes.max_len || !cx.causes.extends(prefix) {
            return Ok(());
        }
        self.budget.tick(&mut self.ticks, 1024)?;
        let run = self.table.starting_at(p);
        let complete = self.complete_to.get(p).map_or(run.end, |&to| run.end.min(to));
        for child in run.start..complete {
            let node = self.table.node(child);
            let Some(next) = cx.causes.step(prefix, node.intention.task) else { continue };
            self.chosen.push(child);
            let r = self.walk(node.end as usize, next);
            self.chosen.pop();
            r?;
        }
        Ok(())
    }

    /// Adds the parents a CAUSES entry yields for these children over the current span.
    fn derive(&mut self, entry: u32, children: &[NodeId]) -> Result<(), Interrupted> {
        self.budget.tick(&mut self.ticks, 1024)?;
        let (cx, j, k) = (self.cx, self.j, self.k);
        self.found.clear();
        let place = Place { j, k, reductions: &[j], pending_after: None };
        parents(cx, &self.table, &mut self.env, entry, children, place, &mut self.found).map_err(Interrupted::Eval)?;
        let parent = cx.causes.entries[entry as usize].parent;
        let table = &mut self.table;
        if !self.found.is_empty() && !table.caused.contains(children) {
            table.caused.insert(Children::from_slice(children));
        }
        for found in self.found.drain(..) {
            let intention = Intention { task: parent, args: found.args };
            let before = table.nodes.len();
            let derivation = Derivation { entry, children: Children::from_slice(children), empty: found.empty };
            let id = insert(table, intention, (j as u32, k as u32), None, Some(derivation), false);
            if table.nodes.len() > before {
                self.current.push(id);
                if table.nodes.len() > self.budget.max_nodes {
                    return Err(Interrupted::TooLarge);
                }
            }
        }
        Ok(())
    }
}

/// The node of an intention over these leaves (`None`: all of `[start, end)`), finished or
/// not, added if new, with the derivation added to it if new.
pub(super) fn insert(
    table: &mut Table,
    intention: Intention,
    (start, end): (u32, u32),
    leaves: Option<Box<[u64]>>,
    derivation: Option<Derivation>,
    unfinished: bool,
) -> NodeId {
    // One lookup: the node's slot in the index, then a comparison with the few nodes there.
    let ids = table.index.entry((intention.task, start, end)).or_default();
    let same = |n: &Node| n.intention == intention && n.leaves == leaves && n.unfinished == unfinished;
    let id = match ids.iter().copied().find(|&id| same(&table.nodes[id as usize])) {
        Some(id) => id,
        None => {
            let id = table.nodes.len() as NodeId;
            ids.push(id);
            let derivations = SmallVec::new();
            let node = Node { intention, start, end, leaves, derivations, stats: Stats::LEAF, unfinished };
            table.nodes.push(node);
            // Only the span being completed gains nodes: its start's run grows at the end.
            debug_assert_eq!(table.by_start[start as usize].end, id);
            table.by_start[start as usize].end = id + 1;
            id
        }
    };
    if let Some(d) = derivation {
        let node = &mut table.nodes[id as usize];
        if !node.derivations.contains(&d) {
            node.derivations.push(d);
        }
    }
    id
}

/// Statistics in creation order. Only derivations through older nodes count: they cannot
/// form a cycle (a unary cause chain can lead back to a node), and every node's first
/// derivation is one of them, so one pass gives final values.
pub(super) fn compute_stats(table: &mut Table) {
    for i in 0..table.nodes.len() {
        let mut best: Option<Stats> = None;
        for d in &table.nodes[i].derivations {
            if d.children.iter().any(|&c| c as usize >= i) {
                continue;
            }
            let mut s = Stats { depth_min: i64::MAX, depth_max: 0, size_min: 1, size_max: 1 };
            for &c in d.children.iter() {
                let kid = table.nodes[c as usize].stats;
                s.depth_min = s.depth_min.min(kid.depth_min + 1);
                s.depth_max = s.depth_max.max(kid.depth_max + 1);
                s.size_min += kid.size_min;
                s.size_max += kid.size_max;
            }
            best = Some(match best {
                None => s,
                Some(b) => Stats {
                    depth_min: b.depth_min.max(s.depth_min),
                    depth_max: b.depth_max.max(s.depth_max),
                    size_min: b.size_min.min(s.size_min),
                    size_max: b.size_max.max(s.size_max),
                },
            });
        }
        if let Some(b) = best {
            table.nodes[i].stats = b;
        }
    }
}
