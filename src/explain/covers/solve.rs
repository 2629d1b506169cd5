//! Building the state graph: a depth-first search over states that counts, for each state,
//! its completions and each objective's optimum over them.
//!
//! Counts are `u128` while they fit, which is nearly always; a sum that does not fit starts the
//! search again with exact counts, so the hot structures never carry arbitrary precision.

use std::convert::Infallible;
use std::hash::Hasher;

use hashbrown::HashTable;
use rustc_hash::FxHasher;

use smallvec::SmallVec;

use super::{Graph, OBJECTIVES, State, Tallies, Tally, Window};
use crate::causes::Prefix;
use crate::deadline::Deadline;
use crate::explain::count::Count;
use crate::explain::table::{Cx, Interrupted, NodeId, Table};

/// A count the search adds up.
trait Number: Clone {
    /// Why a sum cannot be represented.
    type Overflow;
    const ZERO: Self;
    const ONE: Self;
    fn is_zero(&self) -> bool;
    fn add(&mut self, other: &Self) -> Result<(), Self::Overflow>;
    fn into_tallies(tallies: Vec<Tally<Self>>) -> Tallies;
}

/// A sum past `u128::MAX`.
struct Overflow;

impl Number for u128 {
    type Overflow = Overflow;
    const ZERO: u128 = 0;
    const ONE: u128 = 1;
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn add(&mut self, other: &u128) -> Result<(), Overflow> {
        *self = self.checked_add(*other).ok_or(Overflow)?;
        Ok(())
    }
    fn into_tallies(tallies: Vec<Tally<u128>>) -> Tallies {
        Tallies::Machine(tallies)
    }
}

impl Number for Count {
    type Overflow = Infallible;
    const ZERO: Count = Count::ZERO;
    const ONE: Count = Count::ONE;
    fn is_zero(&self) -> bool {
        Count::is_zero(self)
    }
    fn add(&mut self, other: &Count) -> Result<(), Infallible> {
        Count::add(self, other);
        Ok(())
    }
    fn into_tallies(tallies: Vec<Tally<Count>>) -> Tallies {
        Tallies::Exact(tallies)
    }
}

/// The hash of a state's key: its position, then its window.
fn state_hash(pos: u32, window: &[NodeId]) -> u64 {
    let mut h = FxHasher::default();
    h.write_u32(pos);
    window.iter().for_each(|&n| h.write_u32(n));
    h.finish()
}

/// For each start in a window, the CAUSES prefix its suffix from there spells, if any entry
/// starts so (kept by a state's visit, as long as its window).
type Suffixes = SmallVec<[Option<Prefix>; 4]>;

/// The prefixes a window's suffixes followed by a root spell: made for every root tried, so
/// inline up to M = 8 (Monroe's M is 6), where a stored window's suffixes stay smaller.
type Spelled = SmallVec<[Option<Prefix>; 8]>;

/// Why a search stopped before the end.
enum Stop<O> {
    Interrupted(Interrupted),
    Overflow(O),
}

/// Builds the state graph from the complete table.
pub fn build(cx: &Cx<'_>, table: &Table, deadline: Deadline) -> Result<Graph, Interrupted> {
    match Solver::<u128>::new(cx, table, deadline).solve() {
        Ok(graph) => Ok(graph),
        Err(Stop::Interrupted(i)) => Err(i),
        Err(Stop::Overflow(Overflow)) => match Solver::<Count>::new(cx, table, deadline).solve() {
            Ok(graph) => Ok(graph),
            Err(Stop::Interrupted(i)) => Err(i),
            Err(Stop::Overflow(never)) => match never {},
        },
    }
}

struct Solver<'a, 'c, N> {
    cx: &'a Cx<'c>,
    table: &'a Table,
    deadline: Deadline,
    graph: Graph,
    tallies: Vec<Tally<N>>,
    /// The edges of the states being explored, each state's above its parent's.
    pending: Vec<(NodeId, u32)>,
    ticks: u32,
}

/// A state whose successors are being explored (the explicit stack of the depth-first
/// search, as deep as a cover has roots): indices only, so pushing and popping moves little.
struct Visit {
    id: u32,
    /// Roots starting at the state's position not yet tried.
    roots: std::ops::Range<NodeId>,
    /// The root whose successor state is being explored.
    waiting: Option<NodeId>,
    /// Where this state's edges start in `Solver::pending`.
    pending: usize,
    /// The CAUSES prefixes the state's window's suffixes spell: a next root then costs one
    /// trie step per suffix, not a walk from the trie's root for each.
    suffixes: Suffixes,
}

impl<'a, 'c, N: Number> Solver<'a, 'c, N> {
    fn new(cx: &'a Cx<'c>, table: &'a Table, deadline: Deadline) -> Self {
        let n = cx.obs.len();
        // Like the table, the graph holds a few states and edges per observation.
        let graph = Graph {
            n: n as u32,
            states: Vec::with_capacity(4 * n + 1),
            edges: Vec::with_capacity(4 * n),
            index: HashTable::with_capacity(4 * n + 1),
            tallies: Tallies::default(),
        };
        let tallies = Vec::with_capacity(4 * n + 1);
        Solver { cx, table, deadline, graph, tallies, pending: Vec::with_capacity(4 * n), ticks: 0 }
    }

    /// Explores every state reachable from the start, depth first, without recursion: a cover
    /// of N single-observation roots is a path N states long.
    fn solve(mut self) -> Result<Graph, Stop<N::Overflow>> {
        // As deep as a cover has roots, so at most one visit per observation and the start;
        // inline for short covers, whose explanations are short enough to feel an allocation.
        let mut stack: SmallVec<[Visit; 8]> = SmallVec::with_capacity(self.graph.n as usize + 1);
        if let (id, true) = self.state(0, Window::new())? {
            stack.push(self.visit(id, 0, Suffixes::new()));
        }
        while let Some(v) = stack.last_mut() {
            match self.advance(v)? {
                Some(child) => stack.push(child),
                None => {
                    let Some(done) = stack.pop() else { break };
                    self.finish(&done);
                    if let Some(parent) = stack.last_mut()
                        && let Some(root) = parent.waiting.take()
                    {
                        self.add(parent.id, root, done.id).map_err(Stop::Overflow)?;
                    }
                }
            }
        }
        self.graph.tallies = N::into_tallies(self.tallies);
        Ok(self.graph)
    }

    /// Tries `v`'s next roots until one leads to a state still to be explored (returned).
    fn advance(&mut self, v: &mut Visit) -> Result<Option<Visit>, Stop<N::Overflow>> {
        for root in v.roots.by_ref() {
            // Roots follow one another: one whose subtree interleaves is no root.
            let node = self.table.node(root);
            if !node.is_contiguous() || !self.table.may_be_root(root) {
                continue;
            }
            let window = &self.graph.states[v.id as usize].window;
            let Some(spelled) = self.mid_level(window, &v.suffixes, root) else { continue };
            // The last `keep` of the window and the new root, with the prefixes their suffixes spell.
            let keep = self.cx.causes.max_len.saturating_sub(1);
            let from = (window.len() + 1).saturating_sub(keep);
            let (mut w, mut suffixes) = (Window::new(), Suffixes::new());
            if keep > 0 {
                // `from_slice` copies at once, where `extend_from_slice` goes through a generic insert.
                w = Window::from_slice(&window[from..]);
                w.push(root);
                suffixes = Suffixes::from_slice(&spelled[from..]);
            }
            let end = node.end;
            match self.state(end, w)? {
                (t, false) => self.add(v.id, root, t).map_err(Stop::Overflow)?,
                (t, true) => {
                    v.waiting = Some(root);
                    return Ok(Some(self.visit(t, end, suffixes)));
                }
            }
        }
        Ok(None)
    }

    /// Moves an explored state's edges into the graph.
    fn finish(&mut self, done: &Visit) {
        let start = self.graph.edges.len() as u32;
        self.graph.edges.extend_from_slice(&self.pending[done.pending..]);
        self.pending.truncate(done.pending);
        self.graph.states[done.id as usize].edges = start..self.graph.edges.len() as u32;
    }

    /// Counts the covers that continue from state `into` with `root` into state `t`.
    fn add(&mut self, into: u32, root: NodeId, t: u32) -> Result<(), N::Overflow> {
        let sub = &self.tallies[t as usize];
        if sub.count.is_zero() {
            return Ok(());
        }
        let sub = sub.clone();
        let sub_best = self.graph.states[t as usize].best;
        let node = self.table.node(root);
        let (best, tally) = (&mut self.graph.states[into as usize].best, &mut self.tallies[into as usize]);
        let first = tally.count.is_zero();
        for o in OBJECTIVES {
            let k = o.index();
            let v = o.combine(o.root_value(node), sub_best[k]);
            if first || o.better(v, best[k]) {
                best[k] = v;
                tally.best_count[k] = sub.best_count[k].clone();
            } else if v == best[k] {
                tally.best_count[k].add(&sub.best_count[k])?;
            }
        }
        tally.count.add(&sub.count)?;
        self.pending.push((root, t));
        Ok(())
    }

    /// The state at `pos` after `window`, and whether it is new and still to be explored (a
    /// terminal state is complete at once).
    fn state(&mut self, pos: u32, window: Window) -> Result<(u32, bool), Stop<N::Overflow>> {
        let hash = state_hash(pos, &window);
        let states = &self.graph.states;
        let same = |&id: &u32| states[id as usize].pos == pos && states[id as usize].window == window;
        if let Some(&known) = self.graph.index.find(hash, same) {
            return Ok((known, false));
        }
        let id = states.len() as u32;
        self.ticks += 1;
        if self.ticks.is_multiple_of(256) && self.deadline.passed() {
            return Err(Stop::Interrupted(Interrupted::TimedOut));
        }
        let terminal = pos == self.graph.n;
        let count = if terminal { N::ONE } else { N::ZERO };
        self.graph.states.push(State {
            pos,
            window,
            edges: 0..0,
            best: OBJECTIVES.map(|o| if terminal { o.identity() } else { 0 }),
        });
        self.tallies.push(Tally { best_count: std::array::from_fn(|_| count.clone()), count });
        let states = &self.graph.states;
        self.graph.index.insert_unique(hash, id, |&s| state_hash(states[s as usize].pos, &states[s as usize].window));
        Ok((id, !terminal))
    }

    /// A new state's exploration.
    fn visit(&self, id: u32, pos: u32, suffixes: Suffixes) -> Visit {
        Visit { id, roots: self.table.starting_at(pos as usize), waiting: None, pending: self.pending.len(), suffixes }
    }

    /// Whether appending `root` to `window` (whose suffixes spell `suffixes`) leaves every
    /// window of ≤ M roots ending at it without a cause; if so, the prefixes that the window's
    /// suffixes followed by `root` spell, by start, then the one `root` alone spells.
    fn mid_level(&self, window: &[NodeId], suffixes: &Suffixes, root: NodeId) -> Option<Spelled> {
        let causes = self.cx.causes;
        let name = self.table.node(root).intention.task;
        // A window that reaches the last observation may be the start of an unfinished
        // parent's children (`--prefix`): any entry that starts with its names counts.
        let to_end = self.table.node(root).end == self.graph.n;
        let mut spelled = Spelled::new();
        let from = suffixes.iter().copied().chain([Some(causes.root())]);
        for (start, prefix) in from.enumerate() {
            // Most windows match no child-name sequence at all: the trie says so without
            // allocating a key.
            let at = prefix.and_then(|p| causes.step(p, name));
            spelled.push(at);
            if at.is_none_or(|p| if to_end { causes.entries_under(p) } else { causes.entries_at(p) }.is_empty()) {
                continue;
            }
            let mut seq: SmallVec<[NodeId; 8]> = SmallVec::from_slice(&window[start..]);
            seq.push(root);
            if self.table.has_cause(&seq) {
                return None;
            }
        }
        Some(spelled)
    }
}
