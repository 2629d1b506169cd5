//! Number semantics, defined once: equal values hash equally, over every kind of value.

use std::hash::{Hash, Hasher};
use std::sync::Arc;

use htnc::ir::{Symbol, Value};
use proptest::prelude::*;

fn hash(v: &Value) -> u64 {
    let mut hasher = std::collections::hash_map::DefaultHasher::new();
    v.hash(&mut hasher);
    hasher.finish()
}

/// Floats that make equal-but-different-bits pairs likely: signed zeros, integral values,
/// the edges of the integer range.
fn float() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        Just(-0.0),
        Just(2.0),
        Just(-2.0),
        Just(9_223_372_036_854_775_808.0),
        Just(-9_223_372_036_854_775_808.0),
        Just(9_007_199_254_740_992.0),
        (-1.0e6f64..1.0e6).prop_map(|x| x.round()),
        any::<f64>().prop_filter("finite", |x| x.is_finite()),
    ]
}

fn value() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        prop_oneof![Just("a"), Just("b"), Just("nothing")].prop_map(|s| Value::Sym(Symbol::intern(s))),
        prop_oneof![Just(0i64), Just(2), Just(-2), Just(i64::MIN), Just(i64::MAX), any::<i64>()].prop_map(Value::Int),
        float().prop_map(Value::Float),
        any::<bool>().prop_map(Value::Bool),
        prop::collection::vec(float(), 1..7).prop_map(|xs| {
            let n = xs.len();
            Value::Matrix(Arc::new(nalgebra::DMatrix::from_vec(n, 1, xs)))
        }),
        (float(), float(), -3.2f64..3.2).prop_map(|(x, y, angle)| {
            let rotation = nalgebra::UnitQuaternion::from_axis_angle(&nalgebra::Vector3::z_axis(), angle);
            let translation = nalgebra::Translation3::new(x.clamp(-1e9, 1e9), y.clamp(-1e9, 1e9), 0.0);
            Value::Pose(Arc::new(nalgebra::Isometry3::from_parts(translation, rotation)))
        }),
    ];
    leaf.prop_recursive(3, 16, 4, |inner| prop::collection::vec(inner, 0..4).prop_map(|v| Value::List(v.into())))
}

/// A value equal to `v` written differently: integral floats as integers and back, zeros with
/// the other sign, a pose's quaternion negated.
fn twin(v: &Value) -> Value {
    match v {
        Value::Int(i) if i.unsigned_abs() < (1 << 53) => Value::Float(*i as f64),
        Value::Float(f) if *f == 0.0 => Value::Float(-f),
        Value::Float(f) if f.fract() == 0.0 && f.abs() < 9.2e18 => Value::Int(*f as i64),
        Value::Matrix(m) => Value::Matrix(Arc::new(m.map(|x| if x == 0.0 { -x } else { x }))),
        Value::Pose(p) => {
            let q = p.rotation.into_inner();
            let flipped = nalgebra::UnitQuaternion::new_unchecked(-q);
            Value::Pose(Arc::new(nalgebra::Isometry3::from_parts(p.translation, flipped)))
        }
        Value::List(items) => Value::List(items.iter().map(twin).collect::<Vec<_>>().into()),
        other => other.clone(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn equal_values_hash_equally(a in value(), b in value()) {
        if a == b {
            prop_assert_eq!(hash(&a), hash(&b), "{} == {}", a, b);
        }
        let t = twin(&a);
        prop_assert_eq!(&t, &a, "a value equals its twin");
        prop_assert_eq!(hash(&t), hash(&a), "{} and its twin {}", a, t);
    }
}

#[test]
fn a_fact_with_negative_zero_is_found_by_its_positive_twin() {
    let src = "(defdomain d ((:operator (!put ?t) () () ((at ?t))) (:method (m) ((at ?x)) ((!put ?x)))))";
    let loaded = htnc::load(vec![htnc::Source::new("d.htn", src)], &htnc::Hooks::builtin());
    let d = &loaded.domains[0].domain;
    let at = d.predicate(Symbol::intern("at"), 1).expect("at/1");
    let mut state = htnc::logic::State::new(d);
    let m = |z: f64| Value::Matrix(Arc::new(nalgebra::DMatrix::from_vec(3, 1, vec![1.0, z, 2.0])));
    state.insert(at, vec![m(-0.0)].into());
    assert!(state.contains(at, &[m(0.0)]));
    assert!(state.remove(at, &[m(0.0)]).is_some());
}
