//! Phase 2, TLCOVERS: top-level covers as paths through a graph of search states.
//!
//! A state is a position in the observations and the last ≤ M-1 roots placed before it:
//! exactly what decides whether the next root makes a window of ≤ M roots that has a cause.
//! Memoising states turns copct's generator into a dynamic program: the number of top-level
//! covers, and for each parsimony objective its optimum and the number of covers attaining
//! it, come out of one pass over the states, however many covers there are. Enumerating
//! covers is then a walk that never enters a dead end.

use hashbrown::HashTable;
use smallvec::SmallVec;

use super::count::Count;
use super::table::{Node, NodeId, Table};

mod solve;

pub use solve::build;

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
    /// Each objective's optimum over the completions from here.
    best: [i64; 5],
}

/// The state graph.
#[derive(Clone, Debug, Default)]
pub struct Graph {
    /// States; 0 is the start.
    pub states: Vec<State>,
    /// Every state's edges, one state's after another: (next root, state it leads to).
    edges: Vec<(NodeId, u32)>,
    /// States by the hash of their position and window: the states themselves hold the keys,
    /// so looking one up builds no key and the index stores none.
    index: HashTable<u32>,
    /// How many completions each state has, in all and attaining each optimum.
    tallies: Tallies,
    n: u32,
}

/// The states' tallies, kept apart from the states so that the common case stays in machine
/// integers: [`solve`] counts in `u128` and counts again exactly only if that overflows.
#[derive(Clone, Debug)]
enum Tallies {
    Machine(Vec<Tally<u128>>),
    Exact(Vec<Tally<Count>>),
}

impl Default for Tallies {
    fn default() -> Tallies {
        Tallies::Machine(Vec::new())
    }
}

/// A state's number of completions, in all and attaining each objective's optimum.
#[derive(Clone, Debug)]
struct Tally<N> {
    count: N,
    best_count: [N; 5],
}

impl Graph {
    /// The admissible next roots of a state and the states they lead to (only ones that
    /// reach the end).
    pub fn next(&self, state: &State) -> &[(NodeId, u32)] {
        &self.edges[state.edges.start as usize..state.edges.end as usize]
    }

    /// Number of top-level covers.
    pub fn count(&self) -> Count {
        if self.has_covers() { self.completions(0, None) } else { Count::ZERO }
    }

    /// The optimum of an objective over top-level covers and how many covers attain it.
    pub fn optimum(&self, o: Objective) -> Option<(i64, Count)> {
        self.has_covers().then(|| (self.states[0].best[o.index()], self.completions(0, Some(o))))
    }

    /// Whether there is any top-level cover: a start state with a path to the end.
    fn has_covers(&self) -> bool {
        !self.states.is_empty() && self.reaches_end(0)
    }

    /// How many completions state `s` has (attaining the optimum of `objective`, or any).
    fn completions(&self, s: u32, objective: Option<Objective>) -> Count {
        fn of<N: Clone + Into<Count>>(t: &Tally<N>, objective: Option<Objective>) -> Count {
            objective.map_or(&t.count, |o| &t.best_count[o.index()]).clone().into()
        }
        match &self.tallies {
            Tallies::Machine(t) => of(&t[s as usize], objective),
            Tallies::Exact(t) => of(&t[s as usize], objective),
        }
    }

    /// Whether some path leads from state `s` to the end.
    fn reaches_end(&self, s: u32) -> bool {
        match &self.tallies {
            Tallies::Machine(t) => t[s as usize].count != 0,
            Tallies::Exact(t) => !t[s as usize].count.is_zero(),
        }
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
        let mut order: Vec<u32> = (0..self.states.len() as u32).filter(|&s| self.reaches_end(s)).collect();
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
        if !self.has_covers() {
            return None;
        }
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
        let stack = if self.has_covers() { smallvec::smallvec![(0, 0)] } else { SmallVec::new() };
        CoverIter { graph: self, table, objective, stack, path: SmallVec::new() }
    }
}

/// A lazy iterator over covers (each a list of root nodes).
pub struct CoverIter<'g> {
    graph: &'g Graph,
    table: &'g Table,
    objective: Option<Objective>,
    /// The states on the current path with the next edge of each to try, and the path's roots:
    /// inline as long as a cover has few roots.
    stack: SmallVec<[(u32, usize); 8]>,
    path: SmallVec<[NodeId; 8]>,
}

impl Iterator for CoverIter<'_> {
    type Item = Vec<NodeId>;

    fn next(&mut self) -> Option<Vec<NodeId>> {
        loop {
            let &mut (s, ref mut i) = self.stack.last_mut()?;
            let state = &self.graph.states[s as usize];
            if state.pos == self.graph.n {
                let cover = self.path.to_vec();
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
