//! Phase 1, SSCOVERS: every singleton sub-cover of every contiguous span of observations.
//!
//! Spans are completed in the order copct uses (start descending, end ascending), so when the
//! span `[j, k)` is processed every shorter span it can be built from is complete. Each
//! combination of child nodes is therefore examined exactly once (the semi-naive property),
//! except single-child causes within the span, which are closed over with a worklist until
//! nothing new appears. Child sequences are enumerated by walking the CAUSES prefix trie, so a
//! sequence that starts like no child list of any method is never extended.

use std::ops::{ControlFlow, Range};

use rustc_hash::{FxHashMap, FxHashSet};
use smallvec::SmallVec;

use super::Observations;
use crate::causes::{CauseEntry, Causes, Prefix};
use crate::deadline::Deadline;
use crate::ir::{Domain, TaskId, Term, Value};
use crate::logic::{Env, EvalError, Evaluator, Flow, Stop};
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
}

/// One way a node causes its span: a CAUSES entry and the child nodes it matched.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Derivation {
    /// Index into `Causes::entries`.
    pub entry: u32,
    /// The children, in order (at most M, usually few enough to stay inline).
    pub children: Children,
    /// Arguments of the entry's elided (empty) children, in the entry's order.
    pub empty: Box<[Args]>,
}

/// A child sequence of a derivation.
pub type Children = SmallVec<[NodeId; 4]>;

/// Arguments of an intention.
pub type Args = Box<[Option<Value>]>;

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
        }
    }

    /// The contiguous node of an intention over a span, if any.
    pub fn find(&self, intention: &Intention, start: u32, end: u32) -> Option<NodeId> {
        let ids = self.index.get(&(intention.task, start, end))?;
        ids.iter().copied().find(|&id| {
            let node = &self.nodes[id as usize];
            node.leaves.is_none() && node.intention == *intention
        })
    }

    /// The nodes of a task from `start` to `end`, contiguous or not.
    pub fn over(&self, task: TaskId, start: u32, end: u32) -> &[NodeId] {
        self.index.get(&(task, start, end)).map_or(&[], |ids| ids.as_slice())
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
}

/// Limits on phase 1.
#[derive(Clone, Copy, Debug)]
pub struct Budget {
    /// Stop when this instant passes.
    pub deadline: Deadline,
    /// Refuse to grow the table beyond this many nodes.
    pub max_nodes: usize,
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
}

/// Builds the table; when interrupted, also says why (the table then holds what was found).
pub fn build(cx: &Cx<'_>, budget: Budget) -> (Table, Option<Interrupted>) {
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
        ticks: 0,
        j: 0,
        k: 0,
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
    ticks: u32,
    j: usize,
    k: usize,
}

impl Builder<'_, '_> {
    fn run(&mut self) -> Result<(), Interrupted> {
        let (cx, n) = (self.cx, self.cx.obs.len());
        for j in (0..n).rev() {
            let first = self.table.nodes.len() as NodeId;
            self.table.by_start[j] = first..first;
            for k in j + 1..=n {
                (self.j, self.k) = (j, k);
                self.current.clear();
                if k == j + 1 {
                    let w = &cx.obs.actions[j];
                    let intention = Intention { task: w.task, args: w.args.iter().cloned().map(Some).collect() };
                    let id = insert(&mut self.table, intention, j as u32, k as u32, None, None);
                    self.current.push(id);
                }
                // Combinations of two or more children, all from complete shorter spans.
                self.combinations(j, cx.causes.root())?;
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
            }
        }
        Ok(())
    }

    /// Extends `chosen`, which covers `[j, p)`, by every node starting at `p` that the CAUSES
    /// trie allows after `prefix`, deriving parents once the span is covered.
    fn combinations(&mut self, p: usize, prefix: Prefix) -> Result<(), Interrupted> {
        let (cx, j, k) = (self.cx, self.j, self.k);
        if p == k {
            if self.chosen.len() >= 2 {
                // `derive` reads the children while it changes the table: lend them out.
                let children = std::mem::take(&mut self.chosen);
                let derived = cx.causes.entries_at(prefix).iter().try_for_each(|&entry| self.derive(entry, &children));
                self.chosen = children;
                derived?;
            }
            return Ok(());
        }
        if self.chosen.len() == cx.causes.max_len || !cx.causes.extends(prefix) {
            return Ok(());
        }
        self.ticks += 1;
        if self.ticks.is_multiple_of(1024) && self.budget.deadline.passed() {
            return Err(Interrupted::TimedOut);
        }
        // The nodes at `p` do not change while span `[j, k)` is built, except at `p == j`, where
        // only nodes ending at `k` are added, and those are skipped.
        for child in self.table.starting_at(p) {
            let node = self.table.node(child);
            let end = node.end as usize;
            // A single child spanning the whole span is a unary cause, closed over separately.
            if end > k || (p == j && end == k) {
                continue;
            }
            let Some(next) = cx.causes.step(prefix, node.intention.task) else { continue };
            self.chosen.push(child);
            let r = self.combinations(end, next);
            self.chosen.pop();
            r?;
        }
        Ok(())
    }

    /// Adds the parents a CAUSES entry yields for these children over the current span.
    fn derive(&mut self, entry: u32, children: &[NodeId]) -> Result<(), Interrupted> {
        let (cx, j, k) = (self.cx, self.j, self.k);
        self.found.clear();
        let place = Place { j, k, reductions: &[j] };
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
            let id = insert(table, intention, j as u32, k as u32, None, Some(derivation));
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

/// The node of an intention over these leaves (`None`: all of `[start, end)`), added if new,
/// with the derivation added to it if new.
pub(super) fn insert(
    table: &mut Table,
    intention: Intention,
    start: u32,
    end: u32,
    leaves: Option<Box<[u64]>>,
    derivation: Option<Derivation>,
) -> NodeId {
    // One lookup: the node's slot in the index, then a comparison with the few nodes there.
    let ids = table.index.entry((intention.task, start, end)).or_default();
    let same = |n: &Node| n.intention == intention && n.leaves == leaves;
    let id = match ids.iter().copied().find(|&id| same(&table.nodes[id as usize])) {
        Some(id) => id,
        None => {
            let id = table.nodes.len() as NodeId;
            ids.push(id);
            let node = Node { intention, start, end, leaves, derivations: SmallVec::new(), stats: Stats::LEAF };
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

/// Where a parent found for some children stands.
#[derive(Clone, Copy, Debug)]
pub(super) struct Place<'a> {
    /// Its first leaf.
    pub j: usize,
    /// One past its last leaf.
    pub k: usize,
    /// The states it may have been reduced in: `[j]`, unless actions of other tasks may come
    /// between its reduction and its first leaf (they interleave).
    pub reductions: &'a [usize],
}

/// Every parent intention that the CAUSES entry yields for these children, reduced in one of
/// the place's states.
pub(super) fn parents(
    cx: &Cx<'_>,
    table: &Table,
    env: &mut Env,
    entry: u32,
    children: &[NodeId],
    place: Place<'_>,
    out: &mut Vec<Parent>,
) -> Result<(), EvalError> {
    place.reductions.iter().try_for_each(|&at| parents_at(cx, table, env, entry, children, place, at, out))
}

/// The parents reduced in the state before observation `at`: its precondition (and the
/// failure of earlier branches) holds there, and each empty subtask can be empty in some state
/// from there to its place (exactly at its place when the parent cannot interleave).
#[allow(clippy::too_many_arguments)]
fn parents_at(
    cx: &Cx<'_>,
    table: &Table,
    env: &mut Env,
    entry: u32,
    children: &[NodeId],
    place: Place<'_>,
    at: usize,
    out: &mut Vec<Parent>,
) -> Result<(), EvalError> {
    let e = &cx.causes.entries[entry as usize];
    let method = &cx.domain.methods[e.method.index()];
    let branch = &method.branches[e.branch];
    let (j, k) = (place.j, place.k);
    let eval = Evaluator::new(cx.domain, &cx.obs.states[at]);
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut deferred: Vec<(&Term, &Value)> = Vec::new();
    let mut ok = true;
    'unify: for (template, &child) in e.children.iter().zip(children) {
        for (t, a) in template.args.iter().zip(table.node(child).intention.args.iter()) {
            match (t, a) {
                // An unknown argument constrains nothing.
                (_, None) => {}
                (Term::Call(_), Some(v)) => deferred.push((t, v)),
                (t, Some(v)) => {
                    if !eval.unify_in_fresh_frame(env, t, base, v)? {
                        ok = false;
                        break 'unify;
                    }
                }
            }
        }
    }
    let mut result = Ok(());
    if ok {
        // Only an elided child needs to know where the kept ones start.
        let child_starts: Vec<usize> = if e.elided.is_empty() {
            Vec::new()
        } else {
            children.iter().map(|&c| table.node(c).start as usize).collect()
        };
        let empty_from = if place.reductions.len() > 1 || at < j { at } else { usize::MAX };
        let (early, late) = elided_order(&eval, env, method, e, base);
        let slots = Slots { child_starts: &child_starts, k, from: empty_from };
        let flow = elided(cx, env, e, &slots, &early, base, 0, &mut |env| {
            eval.satisfy(env, &branch.pre, base, &mut |env| {
                for (t, v) in &deferred {
                    match eval.value(env, t, base) {
                        Ok(x) if x == **v => {}
                        Ok(_) => return ControlFlow::Continue(()),
                        Err(err) => return Stop::fail(err),
                    }
                }
                elided(cx, env, e, &slots, &late, base, 0, &mut |env| {
                    let mut args = IntentionArgs::with_capacity(method.head.len());
                    for t in method.head.iter() {
                        match eval.try_value(env, t, base) {
                            Ok(v) => args.push(v),
                            Err(err) => return Stop::fail(err),
                        }
                    }
                    let mut empty = Vec::with_capacity(e.elided.len());
                    for (_, template) in e.elided.iter() {
                        match template.args.iter().map(|t| eval.try_value(env, t, base)).collect::<Result<Args, _>>() {
                            Ok(a) => empty.push(a),
                            Err(err) => return Stop::fail(err),
                        }
                    }
                    match earlier_branch_holds(&eval, env, e, &args) {
                        Ok(true) => {}
                        Ok(false) => {
                            let parent = Parent { args, empty: empty.into() };
                            if !out.contains(&parent) {
                                out.push(parent);
                            }
                        }
                        Err(err) => return Stop::fail(err),
                    }
                    ControlFlow::Continue(())
                })
            })
        });
        if let ControlFlow::Break(Stop::Error(err)) = flow {
            result = Err(*err);
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result
}

/// SHOP's if-then-else: the branch applies only if no earlier branch's precondition holds
/// for the same (ground) task.
fn earlier_branch_holds(
    eval: &Evaluator<'_>,
    env: &mut Env,
    e: &CauseEntry,
    args: &[Option<Value>],
) -> Result<bool, EvalError> {
    if e.branch == 0 {
        return Ok(false);
    }
    let method = &eval.domain.methods[e.method.index()];
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut result = Ok(false);
    let mut head_ok = true;
    for (t, a) in method.head.iter().zip(args) {
        if let Some(v) = a {
            match eval.unify_in_fresh_frame(env, t, base, v) {
                Ok(true) => {}
                Ok(false) => head_ok = false,
                Err(err) => result = Err(err),
            }
        }
    }
    if head_ok && result.is_ok() {
        for earlier in &method.branches[..e.branch] {
            match eval.holds(env, &earlier.pre, base) {
                Ok(true) => {
                    result = Ok(true);
                    break;
                }
                Ok(false) => {}
                Err(err) => {
                    result = Err(err);
                    break;
                }
            }
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result
}

/// Where the elided children of a derivation stand: before the next kept child, or after the
/// last leaf; with interleaving, in any state from `from` on up to that place.
struct Slots<'a> {
    child_starts: &'a [usize],
    k: usize,
    from: usize,
}

/// Which elided children are checked before the precondition, and which after. Top down, a
/// task's parameters are known before its precondition is; bottom up, a parameter that only
/// an elided child passes on (`(get-to ?veh ?place)` left empty) is not, and a negated literal
/// on it would fail for the wrong reason. So a child whose arguments are all known from the
/// kept children, or head parameters not yet known, and that fixes at least one of the
/// latter, comes first; the others need the precondition's bindings and come after it.
fn elided_order(
    eval: &Evaluator<'_>,
    env: &Env,
    method: &crate::ir::Method,
    e: &CauseEntry,
    base: usize,
) -> (SmallVec<[usize; 2]>, SmallVec<[usize; 2]>) {
    let in_head = |v: &crate::ir::VarId| method.head.iter().any(|h| matches!(h, Term::Var(x) if x == v));
    let known = |t: &Term| eval.try_value(env, t, base).is_ok_and(|v| v.is_some());
    (0..e.elided.len()).partition(|&i| {
        let args = &e.elided[i].1.args;
        let fixes = args.iter().any(|t| matches!(t, Term::Var(v) if in_head(v)) && !known(t));
        fixes && args.iter().all(|t| known(t) || matches!(t, Term::Var(v) if in_head(v)))
    })
}

/// Checks, one after another, that the elided children `which` can decompose to nothing in a
/// state where they may stand.
#[allow(clippy::too_many_arguments)]
fn elided(
    cx: &Cx<'_>,
    env: &mut Env,
    e: &CauseEntry,
    slots: &Slots<'_>,
    which: &[usize],
    base: usize,
    i: usize,
    done: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    let Some(&index) = which.get(i) else { return done(env) };
    let (at, template) = &e.elided[index];
    let place = slots.child_starts.get(*at).copied().unwrap_or(slots.k);
    let positions = [slots.from, place];
    let earliest = usize::from(slots.from >= place);
    for &position in &positions[earliest..] {
        let state = &cx.obs.states[position];
        let flow = super::empty::empty(cx.domain, &cx.causes.nullable, state, env, template, base, 0, &mut |env| {
            elided(cx, env, e, slots, which, base, i + 1, done)
        });
        if flow.is_break() {
            return flow;
        }
    }
    ControlFlow::Continue(())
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
