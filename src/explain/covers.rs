//! Phase 2, TLCOVERS: top-level covers as paths through a graph of search states.
//!
//! A state is a position in the observations and the last ≤ M-1 roots placed before it:
//! exactly what decides whether the next root makes a window of ≤ M roots that has a cause.
//! Memoising states turns copct's generator into a dynamic program: the number of top-level
//! covers, and for each parsimony objective its optimum and the number of covers attaining
//! it, come out of one pass over the states, however many covers there are. Enumerating
//! covers is then a walk that never enters a dead end.

use rustc_hash::FxHashMap;
use smallvec::SmallVec;

use super::count::Count;
use super::table::{Cx, Interrupted, Node, NodeId, Table};
use crate::deadline::Deadline;

/// Objectives that decompose over the roots of a cover.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Objective {
    /// Fewest roots.
    Cardinality,
    /// Fewest nodes in the covering forest.
    ForestSizeMin,
    /// Most nodes in the covering forest.
    ForestSizeMax,
    /// Deepest causal chain.
    DepthMax,
    /// Largest shortest causal chain.
    MinimaxDepth,
}

const OBJECTIVES: [Objective; 5] = [
    Objective::Cardinality,
    Objective::ForestSizeMin,
    Objective::ForestSizeMax,
    Objective::DepthMax,
    Objective::MinimaxDepth,
];

impl Objective {
    fn index(self) -> usize {
        self as usize
    }

    fn root_value(self, node: &Node) -> i64 {
        match self {
            Objective::Cardinality => 1,
            Objective::ForestSizeMin => node.stats.size_min,
            Objective::ForestSizeMax => node.stats.size_max,
            Objective::DepthMax => node.stats.depth_max,
            Objective::MinimaxDepth => node.stats.depth_min,
        }
    }

    fn identity(self) -> i64 {
        match self {
            Objective::Cardinality | Objective::ForestSizeMin | Objective::ForestSizeMax => 0,
            Objective::DepthMax => i64::MIN,
            Objective::MinimaxDepth => i64::MAX,
        }
    }

    fn combine(self, a: i64, b: i64) -> i64 {
        match self {
            Objective::Cardinality | Objective::ForestSizeMin | Objective::ForestSizeMax => a.saturating_add(b),
            Objective::DepthMax => a.max(b),
            Objective::MinimaxDepth => a.min(b),
        }
    }

    fn better(self, a: i64, b: i64) -> bool {
        match self {
            Objective::Cardinality | Objective::ForestSizeMin => a < b,
            Objective::ForestSizeMax | Objective::DepthMax | Objective::MinimaxDepth => a > b,
        }
    }
}

/// At most M-1 roots, inline for the usual small M.
type Window = SmallVec<[NodeId; 4]>;

/// One search state.
#[derive(Clone, Debug)]
pub struct State {
    /// Observations before this position are covered.
    pub pos: u32,
    /// Roots that may still form a window with the next ones.
    window: Window,
    /// Where its edges lie in `Graph::edges`.
    edges: std::ops::Range<u32>,
    /// Number of top-level completions from here.
    pub count: Count,
    best: [i64; 5],
    best_count: [Count; 5],
}

/// The state graph.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    /// States; 0 is the start.
    pub states: Vec<State>,
    /// Every state's edges, one state's after another: (next root, state it leads to).
    edges: Vec<(NodeId, u32)>,
    /// States by position followed by window (looked up by slice, without allocating a key).
    index: FxHashMap<SmallVec<[NodeId; 5]>, u32>,
    n: u32,
}

impl Graph {
    /// The admissible next roots of a state and the states they lead to (only ones that
    /// reach the end).
    pub fn next(&self, state: &State) -> &[(NodeId, u32)] {
        &self.edges[state.edges.start as usize..state.edges.end as usize]
    }

    /// Number of top-level covers.
    pub fn count(&self) -> Count {
        self.states.first().map_or(Count::ZERO, |s| s.count.clone())
    }

    /// The optimum of an objective over top-level covers and how many covers attain it.
    pub fn optimum(&self, o: Objective) -> Option<(i64, Count)> {
        let s = self.states.first()?;
        (!s.count.is_zero()).then(|| (s.best[o.index()], s.best_count[o.index()].clone()))
    }

    /// Whether this sequence of roots is a top-level cover.
    pub fn contains(&self, cover: &[NodeId]) -> bool {
        let mut state = 0u32;
        for root in cover {
            let Some(s) = self.states.get(state as usize) else { return false };
            match self.next(s).iter().find(|(r, _)| r == root) {
                Some(&(_, t)) => state = t,
                None => return false,
            }
        }
        self.states.get(state as usize).is_some_and(|s| s.pos == self.n) && (!cover.is_empty() || self.n == 0)
    }

    /// For each node that ends some cover (optimal for `objective`, or any), the total
    /// weight of those covers, a cover weighing the product of its roots' weights.
    pub fn last_roots(
        &self,
        table: &Table,
        objective: Option<Objective>,
        weight: &dyn Fn(NodeId) -> f64,
    ) -> Vec<(NodeId, f64)> {
        let mut ahead = vec![0.0; self.states.len()];
        let mut order: Vec<u32> =
            (0..self.states.len() as u32).filter(|&s| !self.states[s as usize].count.is_zero()).collect();
        order.sort_by_key(|&s| self.states[s as usize].pos);
        let mut last: Vec<(NodeId, f64)> = Vec::new();
        if let Some(start) = ahead.first_mut() {
            *start = 1.0;
        }
        for s in order {
            let state = &self.states[s as usize];
            let a = ahead[s as usize];
            if a == 0.0 {
                continue;
            }
            for &(root, t) in self.next(state) {
                if !self.on_optimal(table, objective, state, root, t) {
                    continue;
                }
                let via = a * weight(root);
                if self.states[t as usize].pos == self.n {
                    match last.iter_mut().find(|(r, _)| *r == root) {
                        Some((_, w)) => *w += via,
                        None => last.push((root, via)),
                    }
                } else {
                    ahead[t as usize] += via;
                }
            }
        }
        last
    }

    /// The heaviest covers (a cover weighs the product of its roots' weights): the weight, how
    /// many covers have it (within a relative 1e-12), and the first `limit` of them.
    pub fn heaviest(&self, weight: &dyn Fn(NodeId) -> f64, limit: usize) -> Option<(f64, Count, Vec<Vec<NodeId>>)> {
        self.states.first().filter(|s| !s.count.is_zero())?;
        let mut order: Vec<u32> = (0..self.states.len() as u32).collect();
        order.sort_by_key(|&s| std::cmp::Reverse(self.states[s as usize].pos));
        let mut best = vec![0.0f64; self.states.len()];
        let mut ties = vec![Count::ZERO; self.states.len()];
        let tied = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a.abs().max(b.abs());
        for s in order {
            let state = &self.states[s as usize];
            if state.pos == self.n {
                (best[s as usize], ties[s as usize]) = (1.0, Count::ONE);
                continue;
            }
            let via = |&(root, t): &(NodeId, u32)| weight(root) * best[t as usize];
            let b = self.next(state).iter().map(via).fold(0.0, f64::max);
            let mut count = Count::ZERO;
            for e in self.next(state).iter().filter(|e| b > 0.0 && tied(via(e), b)) {
                count.add(&ties[e.1 as usize]);
            }
            (best[s as usize], ties[s as usize]) = (b, count);
        }
        let mut covers = Vec::new();
        let mut path = Vec::new();
        self.tied_paths(0, &best, weight, &tied, limit, &mut path, &mut covers);
        Some((best[0], ties[0].clone(), covers))
    }

    #[allow(clippy::too_many_arguments)]
    fn tied_paths(
        &self,
        s: u32,
        best: &[f64],
        weight: &dyn Fn(NodeId) -> f64,
        tied: &dyn Fn(f64, f64) -> bool,
        limit: usize,
        path: &mut Vec<NodeId>,
        out: &mut Vec<Vec<NodeId>>,
    ) {
        crate::stack::deep(|| {
            let state = &self.states[s as usize];
            if out.len() >= limit {
                return;
            }
            if state.pos == self.n {
                out.push(path.clone());
                return;
            }
            for &(root, t) in self.next(state) {
                if best[s as usize] > 0.0 && tied(weight(root) * best[t as usize], best[s as usize]) {
                    path.push(root);
                    self.tied_paths(t, best, weight, tied, limit, path, out);
                    path.pop();
                }
            }
        })
    }

    /// Whether the edge from `state` by `root` into `t` lies on a cover optimal for the
    /// objective (every edge, without one).
    fn on_optimal(&self, table: &Table, objective: Option<Objective>, state: &State, root: NodeId, t: u32) -> bool {
        objective.is_none_or(|o| {
            let k = o.index();
            o.combine(o.root_value(table.node(root)), self.states[t as usize].best[k]) == state.best[k]
        })
    }

    /// Covers in order, lazily: all top-level ones, or those optimal for an objective.
    pub fn covers<'g>(&'g self, table: &'g Table, objective: Option<Objective>) -> CoverIter<'g> {
        let stack = if self.count().is_zero() { Vec::new() } else { vec![(0, 0)] };
        CoverIter { graph: self, table, objective, stack, path: Vec::new() }
    }
}

/// A lazy iterator over covers (each a list of root nodes).
pub struct CoverIter<'g> {
    graph: &'g Graph,
    table: &'g Table,
    objective: Option<Objective>,
    stack: Vec<(u32, usize)>,
    path: Vec<NodeId>,
}

impl Iterator for CoverIter<'_> {
    type Item = Vec<NodeId>;

    fn next(&mut self) -> Option<Vec<NodeId>> {
        loop {
            let &mut (s, ref mut i) = self.stack.last_mut()?;
            let state = &self.graph.states[s as usize];
            if state.pos == self.graph.n {
                let cover = self.path.clone();
                self.stack.pop();
                self.path.pop();
                return Some(cover);
            }
            let Some(&(root, t)) = self.graph.next(state).get(*i) else {
                self.stack.pop();
                self.path.pop();
                continue;
            };
            *i += 1;
            let admissible = self.graph.on_optimal(self.table, self.objective, state, root, t);
            if admissible {
                self.path.push(root);
                self.stack.push((t, 0));
            }
        }
    }
}

/// Builds the state graph from the complete table.
pub fn build(cx: &Cx<'_>, table: &Table, deadline: Deadline) -> Result<Graph, Interrupted> {
    let n = cx.obs.len();
    // Like the table, the graph holds a few states and edges per observation.
    let graph = Graph {
        n: n as u32,
        states: Vec::with_capacity(4 * n + 1),
        edges: Vec::with_capacity(4 * n),
        index: FxHashMap::with_capacity_and_hasher(4 * n + 1, Default::default()),
    };
    let mut solver = Solver { cx, table, deadline, graph, ticks: 0 };
    solver.solve()?;
    Ok(solver.graph)
}

struct Solver<'a, 'c> {
    cx: &'a Cx<'c>,
    table: &'a Table,
    deadline: Deadline,
    graph: Graph,
    ticks: u32,
}

/// A state whose successors are being explored (the explicit stack of the depth-first
/// search, as deep as a cover has roots).
struct Visit {
    id: u32,
    window: Window,
    /// Roots starting at the state's position not yet tried.
    roots: std::ops::Range<NodeId>,
    /// The root whose successor state is being explored.
    waiting: Option<NodeId>,
    count: Count,
    best: [i64; 5],
    best_count: [Count; 5],
    next: SmallVec<[(NodeId, u32); 8]>,
}

impl Visit {
    /// Counts the covers that continue with `root` into state `sub`.
    fn add(&mut self, table: &Table, root: NodeId, t: u32, sub: &State) {
        if sub.count.is_zero() {
            return;
        }
        let first = self.count.is_zero();
        for o in OBJECTIVES {
            let k = o.index();
            let v = o.combine(o.root_value(table.node(root)), sub.best[k]);
            if first || o.better(v, self.best[k]) {
                self.best[k] = v;
                self.best_count[k] = sub.best_count[k].clone();
            } else if v == self.best[k] {
                self.best_count[k].add(&sub.best_count[k]);
            }
        }
        self.count.add(&sub.count);
        self.next.push((root, t));
    }
}

impl Solver<'_, '_> {
    /// Explores every state reachable from the start, depth first, without recursion: a cover
    /// of N single-observation roots is a path N states long.
    fn solve(&mut self) -> Result<(), Interrupted> {
        let mut stack = match self.state(0, &[])? {
            (_, false) => return Ok(()),
            (id, true) => vec![self.visit(id, 0, &[])],
        };
        while let Some(v) = stack.last_mut() {
            let mut descend = None;
            while let Some(root) = v.roots.next() {
                // Roots follow one another: one whose subtree interleaves is no root.
                let node = self.table.node(root);
                if !node.is_contiguous() || !self.table.may_be_root(root) || self.mid_level(&v.window, root) {
                    continue;
                }
                // The last `keep` of the window and the new root.
                let keep = self.cx.causes.max_len.saturating_sub(1);
                let mut w = Window::new();
                if keep > 0 {
                    w.extend_from_slice(&v.window[(v.window.len() + 1).saturating_sub(keep)..]);
                    w.push(root);
                }
                let end = self.table.node(root).end;
                match self.state(end, &w)? {
                    (t, false) => v.add(self.table, root, t, &self.graph.states[t as usize]),
                    (t, true) => {
                        v.waiting = Some(root);
                        descend = Some(self.visit(t, end, &w));
                        break;
                    }
                }
            }
            if let Some(child) = descend {
                stack.push(child);
                continue;
            }
            let Some(done) = stack.pop() else { break };
            let start = self.graph.edges.len() as u32;
            self.graph.edges.extend(done.next.iter().copied());
            let state = &mut self.graph.states[done.id as usize];
            state.edges = start..self.graph.edges.len() as u32;
            state.count = done.count;
            state.best = done.best;
            state.best_count = done.best_count;
            if let Some(parent) = stack.last_mut()
                && let Some(root) = parent.waiting.take()
            {
                parent.add(self.table, root, done.id, &self.graph.states[done.id as usize]);
            }
        }
        Ok(())
    }

    /// The state at `pos` after `window`, and whether it is new and still to be explored
    /// (a terminal state is complete at once).
    fn state(&mut self, pos: u32, window: &[NodeId]) -> Result<(u32, bool), Interrupted> {
        let mut key: SmallVec<[NodeId; 5]> = SmallVec::new();
        key.push(pos);
        key.extend_from_slice(window);
        if let Some(&id) = self.graph.index.get(key.as_slice()) {
            return Ok((id, false));
        }
        self.ticks += 1;
        if self.ticks.is_multiple_of(256) && self.deadline.passed() {
            return Err(Interrupted::TimedOut);
        }
        let id = self.graph.states.len() as u32;
        let terminal = pos == self.graph.n;
        let count = if terminal { Count::ONE } else { Count::ZERO };
        self.graph.states.push(State {
            pos,
            window: Window::from_slice(window),
            edges: 0..0,
            count: count.clone(),
            best: OBJECTIVES.map(|o| if terminal { o.identity() } else { 0 }),
            best_count: std::array::from_fn(|_| count.clone()),
        });
        self.graph.index.insert(key, id);
        Ok((id, !terminal))
    }

    /// A new state's exploration.
    fn visit(&self, id: u32, pos: u32, window: &[NodeId]) -> Visit {
        Visit {
            id,
            window: Window::from_slice(window),
            roots: self.table.starting_at(pos as usize),
            waiting: None,
            count: Count::ZERO,
            best: [0; 5],
            best_count: std::array::from_fn(|_| Count::ZERO),
            next: SmallVec::new(),
        }
    }

    /// Whether appending `root` makes some window of ≤ M roots ending at it have a cause.
    fn mid_level(&self, window: &[NodeId], root: NodeId) -> bool {
        let m = self.cx.causes.max_len;
        for len in 1..=m.min(window.len() + 1) {
            let start = window.len() + 1 - len;
            // Most windows match no child-name sequence at all: the trie says so without
            // allocating a key.
            let names = window[start..].iter().chain([&root]).map(|&n| self.table.node(n).intention.task);
            let mut at = Some(self.cx.causes.root());
            for name in names {
                at = at.and_then(|p| self.cx.causes.step(p, name));
            }
            // A window that reaches the last observation may be the start of an unfinished
            // parent's children (`--prefix`): any entry that starts with its names counts.
            let to_end = self.table.node(root).end == self.graph.n;
            let causes = self.cx.causes;
            if at.is_none_or(|p| if to_end { causes.entries_under(p) } else { causes.entries_at(p) }.is_empty()) {
                continue;
            }
            let mut seq: SmallVec<[NodeId; 8]> = SmallVec::from_slice(&window[start..]);
            seq.push(root);
            if self.table.has_cause(&seq) {
                return true;
            }
        }
        false
    }
}

impl State {
    /// The roots this state remembers (for inspection and tests).
    pub fn window(&self) -> &[NodeId] {
        &self.window
    }
}
