//! World states: sets of ground facts, grouped by predicate, in a defined order.

use indexmap::IndexMap;

use super::facts::{Args, Facts};
use crate::ir::{Domain, Fact, PredId, Symbol, Value};

/// A state. Facts of one predicate are tried in the order they entered the state: the initial
/// facts in file order, then added facts at the end. Deleting keeps the order of the rest.
#[derive(Clone, Debug, Default)]
pub struct State {
    by_pred: Vec<Facts>,
    /// Facts whose predicate the domain never mentions: kept so nothing the user gave is lost.
    other: IndexMap<(Symbol, usize), Facts>,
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
        State { by_pred: vec![Facts::default(); domain.predicates.len()], other: IndexMap::new(), hash: 0 }
    }

    /// A state holding these facts, in order.
    pub fn from_facts(domain: &Domain, facts: &[Fact]) -> State {
        State::from_facts_like(domain, facts, None)
    }

    /// A state holding these facts, in order, sharing the arguments of those that `like` holds
    /// too (a demonstration's states differ by a few facts from one step to the next).
    pub fn from_facts_like(domain: &Domain, facts: &[Fact], like: Option<&State>) -> State {
        let mut state = State::new(domain);
        // Each predicate's table gets its room first: filled one fact at a time, it would be
        // reallocated and rehashed at every doubling.
        let preds: Vec<Option<PredId>> = facts.iter().map(|f| domain.predicate(f.pred, f.args.len())).collect();
        let mut counts = vec![0; domain.predicates.len()];
        preds.iter().flatten().for_each(|p| counts[p.index()] += 1);
        state.by_pred.iter_mut().zip(counts).for_each(|(facts, n)| facts.reserve(n));
        for (fact, pred) in facts.iter().zip(preds) {
            let shared = |p: PredId| like.and_then(|l| l.by_pred[p.index()].shared(&fact.args));
            match pred {
                Some(p) => state.insert(p, shared(p).unwrap_or_else(|| Args::from(&*fact.args))),
                None => state.other.entry((fact.pred, fact.args.len())).or_default().insert(Args::from(&*fact.args)),
            };
        }
        state
    }

    /// Indexes every predicate's facts by each argument, so that a literal with a bound
    /// argument finds its facts without a scan; changes keep the index. For states that are
    /// queried often (the planner's, EXPLAIN's); a state stepped through once needs none.
    pub fn index_arguments(&mut self, domain: &Domain) {
        for (facts, p) in self.by_pred.iter_mut().zip(&domain.predicates) {
            facts.index(p.arity);
        }
    }

    /// The facts of a predicate, in order.
    pub fn facts_of(&self, pred: PredId) -> &Facts {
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
        let h = fact_hash(pred, &args);
        let added = self.by_pred[pred.index()].insert(args);
        if added {
            self.hash ^= h;
        }
        added
    }

    /// Removes a fact; its former position, if it was there (for undoing).
    pub fn remove(&mut self, pred: PredId, args: &[Value]) -> Option<u32> {
        let at = self.by_pred[pred.index()].remove(args);
        if at.is_some() {
            self.hash ^= fact_hash(pred, args);
        }
        at
    }

    /// Puts a removed fact back at its former position.
    pub fn restore(&mut self, pred: PredId, at: u32, args: Args) {
        let h = fact_hash(pred, &args);
        if self.by_pred[pred.index()].restore(at, args) {
            self.hash ^= h;
        }
    }

    /// Removes the fact added last (for undoing an add).
    pub fn remove_added(&mut self, pred: PredId, args: &[Value]) {
        if self.by_pred[pred.index()].remove_added(args) {
            self.hash ^= fact_hash(pred, args);
        }
    }

    /// Every fact, domain predicates first in predicate order, each in state order.
    pub fn facts(&self, domain: &Domain) -> Vec<Fact> {
        let mut out = Vec::new();
        for (i, set) in self.by_pred.iter().enumerate() {
            for args in set {
                out.push(Fact { pred: domain.predicates[i].name, args: Box::from(&**args) });
            }
        }
        for ((pred, _), set) in &self.other {
            for args in set {
                out.push(Fact { pred: *pred, args: Box::from(&**args) });
            }
        }
        out
    }
}
