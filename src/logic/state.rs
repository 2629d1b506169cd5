//! World states: sets of ground facts, grouped by predicate, in a defined order.

use indexmap::{IndexMap, IndexSet};
use rustc_hash::{FxBuildHasher, FxHashMap};

use crate::ir::{Domain, Fact, PredId, Symbol, Value};

type Args = Box<[Value]>;
type FactSet = IndexSet<Args, FxBuildHasher>;

/// A state. Facts of one predicate are tried in the order they entered the state: the initial
/// facts in file order, then added facts at the end. Deleting keeps the order of the rest.
#[derive(Clone, Debug, Default)]
pub struct State {
    by_pred: Vec<FactSet>,
    /// Facts whose predicate the domain never mentions: kept so nothing the user gave is lost.
    other: IndexMap<(Symbol, usize), FactSet>,
    /// Per predicate, fact positions by first argument, in state order. Built by `freeze` for
    /// states that no longer change (EXPLAIN's), dropped by any change.
    by_first: Option<Vec<FxHashMap<Value, Vec<u32>>>>,
    /// The XOR of the domain facts' hashes: equal sets of facts hash equally whatever their
    /// order, and each change updates it in constant time (the planner's loop check).
    hash: u64,
}

/// A fact's contribution to a state's hash, well mixed so that XOR-ing many stays uniform.
fn fact_hash(pred: PredId, args: &[Value]) -> u64 {
    use std::hash::{Hash, Hasher};
    let mut h = rustc_hash::FxHasher::default();
    pred.hash(&mut h);
    args.hash(&mut h);
    // SplitMix64's finalizer: FxHash alone leaves low bits correlated.
    let mut z = h.finish().wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

impl PartialEq for State {
    fn eq(&self, other: &State) -> bool {
        self.by_pred == other.by_pred && self.other == other.other
    }
}

impl State {
    /// An empty state for a domain.
    pub fn new(domain: &Domain) -> State {
        State {
            by_pred: vec![FactSet::default(); domain.predicates.len()],
            other: IndexMap::new(),
            by_first: None,
            hash: 0,
        }
    }

    /// A state holding these facts, in order.
    pub fn from_facts<'f>(domain: &Domain, facts: impl IntoIterator<Item = &'f Fact>) -> State {
        let mut state = State::new(domain);
        for fact in facts {
            state.insert_fact(domain, fact.pred, fact.args.clone());
        }
        state
    }

    /// Indexes facts by their first argument, so that a literal whose first argument is bound
    /// finds its facts without a scan. Any later change drops the index.
    pub fn freeze(&mut self) {
        let index = self
            .by_pred
            .iter()
            .map(|set| {
                let mut m: FxHashMap<Value, Vec<u32>> = FxHashMap::default();
                for (i, args) in set.iter().enumerate() {
                    if let Some(first) = args.first() {
                        m.entry(first.clone()).or_default().push(i as u32);
                    }
                }
                m
            })
            .collect();
        self.by_first = Some(index);
    }

    /// The facts of a predicate whose first argument is `first`, in state order, when the
    /// state is frozen; `None` when it is not (then scan `facts_of`).
    pub fn facts_with_first(&self, pred: PredId, first: &Value) -> Option<impl Iterator<Item = &Args>> {
        let index = self.by_first.as_ref()?;
        let set = &self.by_pred[pred.index()];
        let positions = index[pred.index()].get(first).map_or(&[][..], Vec::as_slice);
        Some(positions.iter().filter_map(move |&i| set.get_index(i as usize)))
    }

    /// Adds a fact by name; true if it was not there.
    pub fn insert_fact(&mut self, domain: &Domain, pred: Symbol, args: Args) -> bool {
        self.by_first = None;
        match domain.predicate(pred, args.len()) {
            Some(p) => self.insert(p, args),
            None => self.other.entry((pred, args.len())).or_default().insert(args),
        }
    }

    /// The facts of a predicate, in order.
    pub fn facts_of(&self, pred: PredId) -> &FactSet {
        &self.by_pred[pred.index()]
    }

    /// Whether a ground fact holds (axioms aside).
    pub fn contains(&self, pred: PredId, args: &[Value]) -> bool {
        self.by_pred[pred.index()].contains(args)
    }

    /// The hash of its set of domain facts (see `hash`).
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// Adds a fact; true if it was not there.
    pub fn insert(&mut self, pred: PredId, args: Args) -> bool {
        self.by_first = None;
        let h = fact_hash(pred, &args);
        let added = self.by_pred[pred.index()].insert(args);
        if added {
            self.hash ^= h;
        }
        added
    }

    /// Removes a fact; its former position, if it was there (for undoing).
    pub fn remove(&mut self, pred: PredId, args: &[Value]) -> Option<usize> {
        self.by_first = None;
        let at = self.by_pred[pred.index()].shift_remove_full(args).map(|(i, _)| i);
        if at.is_some() {
            self.hash ^= fact_hash(pred, args);
        }
        at
    }

    /// Puts a removed fact back at its former position.
    pub fn restore(&mut self, pred: PredId, index: usize, args: Args) {
        self.by_first = None;
        let h = fact_hash(pred, &args);
        let set = &mut self.by_pred[pred.index()];
        let (at, added) = set.insert_full(args);
        if added {
            self.hash ^= h;
        }
        set.move_index(at, index.min(set.len() - 1));
    }

    /// Removes the fact added last (for undoing an add).
    pub fn remove_added(&mut self, pred: PredId, args: &[Value]) {
        self.by_first = None;
        if self.by_pred[pred.index()].shift_remove(args) {
            self.hash ^= fact_hash(pred, args);
        }
    }

    /// Every fact, domain predicates first in predicate order, each in state order.
    pub fn facts(&self, domain: &Domain) -> Vec<Fact> {
        let mut out = Vec::new();
        for (i, set) in self.by_pred.iter().enumerate() {
            for args in set {
                out.push(Fact { pred: domain.predicates[i].name, args: args.clone() });
            }
        }
        for ((pred, _), set) in &self.other {
            for args in set {
                out.push(Fact { pred: *pred, args: args.clone() });
            }
        }
        out
    }
}
