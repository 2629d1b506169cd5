//! One predicate's facts: in the order they entered the state, each keeping its position while
//! others come and go, and indexed by each argument once the state asks for it.
//!
//! Positions are slots: deleting a fact empties its slot, so undoing the deletion puts it back
//! where it was and the index (slots by argument value) stays valid without being touched.
//! Undoing an addition frees the last slot. The planner applies and undoes effects in LIFO
//! order, so slots and index stay as small as the facts on the current path.

use std::hash::{BuildHasher, Hash, Hasher};
use std::sync::OnceLock;

use hashbrown::HashTable;
use rustc_hash::{FxBuildHasher, FxHashMap};
use smallvec::SmallVec;

use crate::ir::Value;

/// A fact's arguments, shared: copying a state (EXPLAIN keeps one per observation) or keeping
/// an effect to undo it copies no arguments.
pub type Args = std::sync::Arc<[Value]>;

/// For one argument position, the slots that held each value. Most values are at a position in
/// a few facts: up to four slots fit in the list itself (no bigger than a `Vec`), so building an
/// index allocates once per position rather than once per value.
type ByValue = FxHashMap<Value, SmallVec<[u32; 4]>>;

/// The facts of one predicate.
#[derive(Clone, Debug, Default)]
pub struct Facts {
    /// Facts by position; `None` where a fact was deleted.
    slots: Vec<Option<Args>>,
    /// The occupied slots, by the hash of their fact.
    lookup: HashTable<u32>,
    live: usize,
    /// Per argument position, the slots that held each value, ascending (a slot emptied since
    /// stays listed and is skipped); each position's built when first asked for, so a search
    /// pays only for the positions its literals bind (`OnceLock`, so that states stay `Sync`).
    by_arg: Option<Box<[OnceLock<ByValue>]>>,
}

fn hash(args: &[Value]) -> u64 {
    hash_each(args.iter())
}

/// The hash of a fact's arguments, one by one: a lookup by borrowed values hashes them as the
/// stored fact was hashed, without copying them into a slice first.
fn hash_each<'v>(args: impl Iterator<Item = &'v Value>) -> u64 {
    let mut h = FxBuildHasher.build_hasher();
    args.for_each(|v| v.hash(&mut h));
    h.finish()
}

/// Whether a slot of the lookup holds exactly this fact.
fn holding<'a>(slots: &'a [Option<Args>], args: &'a [Value]) -> impl Fn(&u32) -> bool + 'a {
    move |&s| slots[s as usize].as_deref() == Some(args)
}

impl Facts {
    /// How many facts hold.
    pub fn len(&self) -> usize {
        self.live
    }

    /// Whether none holds.
    pub fn is_empty(&self) -> bool {
        self.live == 0
    }

    fn find(&self, args: &[Value]) -> Option<u32> {
        self.find_hashed(hash(args), args)
    }

    fn find_hashed(&self, h: u64, args: &[Value]) -> Option<u32> {
        self.lookup.find(h, holding(&self.slots, args)).copied()
    }

    /// Puts a fact that does not hold into `slot` (an empty one, or the next).
    fn occupy(&mut self, slot: u32, h: u64, args: Args) {
        match self.slots.get_mut(slot as usize) {
            Some(empty) => *empty = Some(args),
            None => self.slots.push(Some(args)),
        }
        let slots = &self.slots;
        self.lookup.insert_unique(h, slot, |&s| slots[s as usize].as_deref().map_or(0, hash));
        self.live += 1;
    }

    /// The built positions' indexes, each with this fact's value at that position.
    fn built<'a>(&'a mut self, args: &'a [Value]) -> impl Iterator<Item = (&'a mut ByValue, &'a Value)> {
        let index = self.by_arg.iter_mut().flat_map(|i| i.iter_mut());
        index.zip(args).filter_map(|(i, v)| Some((i.get_mut()?, v)))
    }

    /// Makes room for `n` more facts.
    pub fn reserve(&mut self, n: usize) {
        self.slots.reserve(n);
        let slots = &self.slots;
        self.lookup.reserve(n, |&s| slots[s as usize].as_deref().map_or(0, hash));
    }

    /// This fact's shared arguments, if it holds.
    pub fn shared(&self, args: &[Value]) -> Option<Args> {
        self.find(args).and_then(|s| self.slots[s as usize].clone())
    }

    /// Whether this fact holds.
    pub fn contains(&self, args: &[Value]) -> bool {
        self.find(args).is_some()
    }

    /// Whether the fact with these arguments, borrowed one by one, holds.
    pub fn contains_each<'v, I>(&self, args: I) -> bool
    where
        I: Iterator<Item = &'v Value> + Clone,
    {
        let slots = &self.slots;
        let same = |&s: &u32| slots[s as usize].as_deref().is_some_and(|fact| fact.iter().eq(args.clone()));
        self.lookup.find(hash_each(args.clone()), same).is_some()
    }

    /// The facts in state order.
    pub fn iter(&self) -> impl Iterator<Item = &Args> {
        self.into_iter()
    }

    /// Adds a fact after the others; false if it holds already.
    pub fn insert(&mut self, args: Args) -> bool {
        let h = hash(&args);
        if self.find_hashed(h, &args).is_some() {
            return false;
        }
        let slot = self.slots.len() as u32;
        for (by_value, v) in self.built(&args) {
            by_value.entry(v.clone()).or_default().push(slot);
        }
        self.occupy(slot, h, args);
        true
    }

    /// Deletes a fact; the slot it held, if it held (for [`Facts::restore`]).
    pub fn remove(&mut self, args: &[Value]) -> Option<u32> {
        let slots = &self.slots;
        let entry = self.lookup.find_entry(hash(args), holding(slots, args)).ok()?;
        let (slot, _) = entry.remove();
        self.slots[slot as usize] = None;
        self.live -= 1;
        Some(slot)
    }

    /// Puts a deleted fact back in the slot it held; false if it holds already. Should that
    /// slot be taken or gone (the effects were not undone in order), the fact goes after the
    /// others instead.
    pub fn restore(&mut self, slot: u32, args: Args) -> bool {
        let free = self.slots.get(slot as usize).is_some_and(Option::is_none);
        if !free || self.contains(&args) {
            return self.insert(args);
        }
        self.occupy(slot, hash(&args), args);
        true
    }

    /// Deletes the fact added last (undoing [`Facts::insert`]), freeing its slot.
    pub fn remove_added(&mut self, args: &[Value]) -> bool {
        let Some(slot) = self.remove(args) else { return false };
        if slot as usize + 1 == self.slots.len() {
            self.slots.pop();
            for (by_value, v) in self.built(args) {
                if let Some(listed) = by_value.get_mut(v)
                    && listed.last() == Some(&slot)
                {
                    listed.pop();
                }
            }
        }
        true
    }

    /// Indexes the facts by each argument (each position when first asked for), dropping
    /// emptied slots first (slots handed out before are not valid after). Later changes keep
    /// the index.
    pub fn index(&mut self, arity: usize) {
        if self.slots.len() > self.live {
            let facts: Vec<Args> = self.slots.drain(..).flatten().collect();
            self.lookup.clear();
            self.live = 0;
            self.by_arg = None;
            for args in facts {
                self.insert(args);
            }
        }
        self.by_arg = Some((0..arity).map(|_| OnceLock::new()).collect());
    }

    /// The slots listed for argument `at` equal to `value` (emptied ones included), when the
    /// facts are indexed.
    pub fn listed(&self, at: usize, value: &Value) -> Option<&[u32]> {
        let index = self.by_arg.as_ref()?.get(at)?.get_or_init(|| {
            let mut by_value = ByValue::default();
            for (slot, args) in self.slots.iter().enumerate() {
                if let Some(v) = args.as_ref().and_then(|a| a.get(at)) {
                    by_value.entry(v.clone()).or_default().push(slot as u32);
                }
            }
            by_value
        });
        Some(index.get(value).map_or(&[][..], SmallVec::as_slice))
    }

    /// The facts in these slots, in order, skipping emptied ones.
    pub fn in_slots<'a>(&'a self, slots: &'a [u32]) -> impl Iterator<Item = &'a Args> {
        slots.iter().filter_map(|&s| self.slots.get(s as usize)?.as_ref())
    }
}

impl PartialEq for Facts {
    /// The same set of facts, whatever their order.
    fn eq(&self, other: &Facts) -> bool {
        self.live == other.live && self.iter().all(|a| other.contains(a))
    }
}

impl<'a> IntoIterator for &'a Facts {
    type Item = &'a Args;
    type IntoIter = std::iter::Flatten<std::slice::Iter<'a, Option<Args>>>;

    fn into_iter(self) -> Self::IntoIter {
        self.slots.iter().flatten()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Symbol;

    fn fact(names: &[&str]) -> Args {
        names.iter().map(|n| Value::Sym(Symbol::intern(n))).collect()
    }

    fn order(facts: &Facts) -> Vec<Args> {
        facts.iter().cloned().collect()
    }

    #[test]
    fn undoing_in_order_restores_positions_and_index() {
        let mut facts = Facts::default();
        for f in [["a", "x"], ["b", "y"], ["c", "x"]] {
            assert!(facts.insert(fact(&f)));
        }
        facts.index(2);
        let x = Value::Sym(Symbol::intern("x"));
        assert_eq!(facts.listed(1, &x), Some(&[0, 2][..]), "built when first asked for, then kept up to date");
        let before = order(&facts);
        let removed = facts.remove(&fact(&["b", "y"])).expect("held");
        assert!(facts.insert(fact(&["d", "x"])));
        assert!(!facts.insert(fact(&["d", "x"])));
        assert!(facts.insert(fact(&["b", "y"])), "a deleted fact added again goes last");
        assert_eq!(order(&facts), vec![fact(&["a", "x"]), fact(&["c", "x"]), fact(&["d", "x"]), fact(&["b", "y"])]);
        let with_x: Vec<Args> = facts.in_slots(facts.listed(1, &x).expect("indexed")).cloned().collect();
        assert_eq!(with_x, vec![fact(&["a", "x"]), fact(&["c", "x"]), fact(&["d", "x"])]);
        assert!(facts.remove_added(&fact(&["b", "y"])));
        assert!(facts.remove_added(&fact(&["d", "x"])));
        facts.restore(removed, fact(&["b", "y"]));
        assert_eq!(order(&facts), before);
        assert_eq!(facts.listed(1, &x).map(<[u32]>::len), Some(2));
        assert_eq!(facts.len(), 3);
    }

    #[test]
    fn indexing_drops_emptied_slots() {
        let mut facts = Facts::default();
        for f in [["a"], ["b"], ["c"]] {
            facts.insert(fact(&f));
        }
        facts.remove(&fact(&["a"]));
        facts.index(1);
        assert_eq!(facts.slots.len(), 2);
        assert!(facts.contains(&fact(&["b"])) && !facts.contains(&fact(&["a"])));
        let b = Value::Sym(Symbol::intern("b"));
        assert_eq!(facts.listed(0, &b), Some(&[0][..]));
    }
}
