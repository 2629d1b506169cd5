//! The built-in hooks, called the way domains call them: from conditions, in a state.

mod common;

use htnc::hooks::Hooks;
use htnc::ir::{Symbol, Value};
use htnc::logic::{Env, Evaluator, State};

/// Evaluates `(assign ?out TERM)` in an empty state and returns `?out`, or the error text.
fn eval(term: &str) -> Result<Value, String> {
    let src = format!("(defdomain t ((:operator (!go) () () ()) (:method (m) ((assign ?out {term})) ((!go)))))");
    let loaded = htnc::load(vec![htnc::Source::new("t.htn", src)], &Hooks::builtin());
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    let d = &loaded.domains[0].domain;
    let method = &d.methods[0];
    let state = State::new(d);
    let eval = Evaluator::new(d, &state);
    let mut env = Env::new();
    let base = env.push_frame(method.vars.len());
    let mut out = None;
    let mut err = None;
    let _ = eval.satisfy(&mut env, &method.branches[0].pre, base, &mut |env| {
        out = env.value(base).cloned();
        std::ops::ControlFlow::Break(htnc::logic::Stop::Done)
    });
    if out.is_none() {
        let flow = eval.satisfy(&mut env, &method.branches[0].pre, base, &mut |_| std::ops::ControlFlow::Continue(()));
        if let std::ops::ControlFlow::Break(htnc::logic::Stop::Error(e)) = flow {
            err = Some(e.to_string());
        }
    }
    out.ok_or_else(|| err.unwrap_or_default())
}

fn number(v: Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn arithmetic_keeps_integers_exact() {
    assert_eq!(eval("(+ 1 2 3)"), Ok(Value::Int(6)));
    assert_eq!(eval("(/ 6 3)"), Ok(Value::Int(2)));
    assert_eq!(eval("(/ 7 2)"), Ok(Value::Float(3.5)));
    assert_eq!(eval("(- 4)"), Ok(Value::Int(-4)));
    assert!(eval("(/ 1 0)").unwrap_err().contains("division by zero"));
}

#[test]
fn norms_and_distances() {
    assert!((number(eval("(norm (vector 3 4 0))").unwrap()) - 5.0).abs() < 1e-12);
    // A 3x1 translation as the SMILE files write it.
    assert!((number(eval("(norm (list (list 3) (list 4) (list 12)))").unwrap()) - 13.0).abs() < 1e-12);
    assert!((number(eval("(distance (vector 1 1 1) (vector 4 5 1))").unwrap()) - 5.0).abs() < 1e-12);
    assert!(eval("(distance (vector 1 2) (vector 1 2 3))").unwrap_err().contains("sizes 2 and 3"));
    let err = eval("(norm nowhere)").unwrap_err();
    assert!(err.contains("hook `norm` failed on (nowhere)") && err.contains("symbol"), "{err}");
}

#[test]
fn poses_compose_and_invert() {
    let quarter = "(matrix (list (list 0 -1 0) (list 1 0 0) (list 0 0 1)))";
    let p = format!("(pose {quarter} (vector 1 0 0))");
    // Rotating (1, 0, 0) a quarter turn about z and moving it by (1, 0, 0) gives (1, 1, 0).
    let moved = eval(&format!("(transform {p} (vector 1 0 0))")).unwrap();
    let Value::Matrix(m) = &moved else { panic!("a vector expected: {moved}") };
    assert!((m.as_slice().iter().zip([1.0, 1.0, 0.0]).map(|(x, y)| (x - y).abs()).sum::<f64>()) < 1e-9, "{moved}");
    let back = eval(&format!("(transform (compose (inverse {p}) {p}) (vector 2 3 4))")).unwrap();
    let expected = eval("(vector 2 3 4)").unwrap();
    let (Value::Matrix(a), Value::Matrix(b)) = (&back, &expected) else {
        panic!("vectors expected: {back} {expected}")
    };
    assert!((a.as_ref() - b.as_ref()).norm() < 1e-9, "{back}");
    assert_eq!(eval(&format!("(translation {p})")).unwrap(), eval("(vector 1 0 0)").unwrap());
    let r = eval(&format!("(rotation {p})")).unwrap();
    assert!(matches!(r, Value::Matrix(ref m) if m.shape() == (3, 3)));
    assert!(eval("(pose (matrix (list (list 1 0) (list 0 1))) (vector 0 0 0))").unwrap_err().contains("3x3"));
}

#[test]
fn a_predicate_may_share_a_function_hooks_name() {
    // `distance` is a function hook, so a `(distance a b km)` literal is a fact, not a call.
    let src = "(defdomain t ((:operator (!fly ?a ?b) ((distance ?a ?b ?km) (< ?km 10)) () ())))";
    let loaded = htnc::load(vec![htnc::Source::new("t.htn", src)], &Hooks::builtin());
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
}

#[test]
fn a_hook_name_is_registered_once_unless_replaced() {
    let mut hooks = Hooks::builtin();
    let err = hooks.function("+", htnc::hooks::Arity::exactly(2), "mine", |_| Ok(Value::Int(0))).err();
    assert!(err.is_some_and(|e| e.to_string().contains("already registered")));
    hooks.replace_function("+", htnc::hooks::Arity::exactly(2), "mine", |_| Ok(Value::Int(0)));
    assert_eq!(hooks.get(Symbol::intern("+")).map(|h| h.doc), Some("mine"));
}

/// The value of an arithmetic or comparison hook on two integers, computed through a domain.
fn apply(hook: &str, a: i64, b: i64) -> Result<Value, String> {
    eval(&format!("({hook} {a} {b})"))
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig { cases: 300, ..Default::default() })]

    /// Every integer operation is checked: exact where the result fits, a float where it does
    /// not, and never a panic (`(/ i64::MIN -1)` among the cases).
    #[test]
    fn integer_arithmetic_never_panics(
        a in proptest::prop_oneof![proptest::prelude::any::<i64>(), proptest::strategy::Just(i64::MIN), -3i64..3],
        b in proptest::prop_oneof![proptest::prelude::any::<i64>(), proptest::strategy::Just(-1i64), -3i64..3],
    ) {
        let exact = [("+", a.checked_add(b)), ("-", a.checked_sub(b)), ("*", a.checked_mul(b))];
        for (hook, want) in exact {
            let got = apply(hook, a, b).expect(hook);
            match want {
                Some(w) => proptest::prop_assert_eq!(got, Value::Int(w)),
                None => proptest::prop_assert!(matches!(got, Value::Float(_)), "{hook} {a} {b}: {got}"),
            }
        }
        if b == 0 {
            proptest::prop_assert!(apply("/", a, b).unwrap_err().contains("division by zero"));
        } else {
            let got = apply("/", a, b).expect("/");
            match (a.checked_rem(b), a.checked_div(b)) {
                (Some(0), Some(q)) => proptest::prop_assert_eq!(got, Value::Int(q)),
                _ => proptest::prop_assert!(matches!(got, Value::Float(_))),
            }
        }
        for (hook, holds) in [("<", a < b), ("<=", a <= b), (">", a > b), (">=", a >= b)] {
            let src = format!("(assign ?out (list)) ({hook} {a} {b})");
            proptest::prop_assert_eq!(eval_condition(&src), holds, "{} {} {}", hook, a, b);
        }
    }
}

/// Whether a precondition holds in the empty state.
fn eval_condition(pre: &str) -> bool {
    let src = format!("(defdomain t ((:operator (!go) () () ()) (:method (m) ({pre}) ((!go)))))");
    let loaded = htnc::load(vec![htnc::Source::new("t.htn", src)], &Hooks::builtin());
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    let d = &loaded.domains[0].domain;
    let state = State::new(d);
    let mut env = Env::new();
    let base = env.push_frame(d.methods[0].vars.len());
    Evaluator::new(d, &state).holds(&mut env, &d.methods[0].branches[0].pre, base).expect("evaluates")
}

#[test]
fn poses_accept_rotations_only() {
    let pose = |rows: &str| eval(&format!("(pose (matrix (list {rows})) (vector 0 0 0))"));
    // Rounded to six decimals, as the SMILE files are: still a rotation.
    assert!(pose("(list 1.0 -1.3e-05 0.000102) (list 1.3e-05 1.0 -7e-06) (list -0.000102 7e-06 1.0)").is_ok());
    for (rows, why) in [
        ("(list 1e308 0 0) (list 0 1 0) (list 0 0 1)", "identity"),
        ("(list 0 0 0) (list 0 0 0) (list 0 0 0)", "identity"),
        ("(list 2 0 0) (list 0 1 0) (list 0 0 1)", "identity"),
        ("(list -1 0 0) (list 0 1 0) (list 0 0 1)", "determinant"),
    ] {
        let err = pose(rows).expect_err(rows);
        assert!(err.contains("hook `pose` failed") && err.contains(why), "{rows}: {err}");
    }
    let err = eval("(pose (matrix (list (list 1 0 0) (list 0 1 0) (list 0 0 1))) (vector 1e308 1e308 0))");
    assert!(err.is_ok(), "a large finite translation is a translation");
}
