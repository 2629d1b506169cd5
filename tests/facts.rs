//! A predicate's facts against a model set: lookups by a borrowed argument list
//! (`contains_each`, what a ground literal uses) and by a slice agree with the set after any
//! sequence of additions, deletions, undos and indexing.

use std::collections::HashSet;
use std::sync::Arc;

use htnc::ir::{Symbol, Value};
use htnc::logic::Facts;
use proptest::prelude::*;

/// A small universe of values, so that operations hit the same facts often.
fn value() -> impl Strategy<Value = Value> {
    prop_oneof![
        (0..4u8).prop_map(|i| Value::Sym(Symbol::intern(&format!("obj{i}")))),
        (0..3i64).prop_map(Value::Int),
        (0..2i64).prop_map(|i| Value::List(Arc::new(vec![Value::Int(i), Value::Sym(Symbol::intern("pos"))]))),
    ]
}

fn fact() -> impl Strategy<Value = Vec<Value>> {
    proptest::collection::vec(value(), 2)
}

#[derive(Clone, Debug)]
enum Op {
    Insert(Vec<Value>),
    Remove(Vec<Value>),
    /// Deletes a fact and puts it back where it was, as undoing an effect does.
    RemoveRestore(Vec<Value>),
    /// Adds a fact and undoes the addition.
    InsertUndo(Vec<Value>),
    Index,
}

fn op() -> impl Strategy<Value = Op> {
    prop_oneof![
        4 => fact().prop_map(Op::Insert),
        2 => fact().prop_map(Op::Remove),
        1 => fact().prop_map(Op::RemoveRestore),
        1 => fact().prop_map(Op::InsertUndo),
        1 => Just(Op::Index),
    ]
}

fn apply(facts: &mut Facts, model: &mut HashSet<Vec<Value>>, op: Op) {
    match op {
        Op::Insert(f) => {
            assert_eq!(facts.insert(Arc::from(f.clone())), model.insert(f));
        }
        Op::Remove(f) => {
            assert_eq!(facts.remove(&f).is_some(), model.remove(&f));
        }
        Op::RemoveRestore(f) => {
            if let Some(slot) = facts.remove(&f) {
                assert!(facts.restore(slot, Arc::from(f)));
            }
        }
        Op::InsertUndo(f) => {
            if facts.insert(Arc::from(f.clone())) {
                assert!(facts.remove_added(&f));
            }
        }
        Op::Index => facts.index(2),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn lookups_by_borrowed_arguments_agree_with_the_facts_held(
        ops in proptest::collection::vec(op(), 0..40),
        probes in proptest::collection::vec(fact(), 1..20),
    ) {
        let (mut facts, mut model) = (Facts::default(), HashSet::new());
        for op in ops {
            apply(&mut facts, &mut model, op);
        }
        prop_assert_eq!(facts.len(), model.len());
        for probe in probes.iter().chain(model.iter()) {
            let held = model.contains(probe);
            prop_assert_eq!(facts.contains(probe), held, "contains {:?}", probe);
            prop_assert_eq!(facts.contains_each(probe.iter()), held, "contains_each {:?}", probe);
        }
    }
}
