//! The Common Lisp functions SHOP2 domains call through `call` and `eval` (`eq`, `member`,
//! `1+`, …), as hooks. They are added for SHOP2 files only, so that htnc's own domains keep
//! these names free for predicates (`(member ?x ?team)`).

use crate::builtins::compare_numbers;
use crate::hooks::{Arity, HookError, Hooks};
use crate::ir::{Symbol, Value};

fn list(v: &Value) -> Result<&[Value], HookError> {
    match v {
        Value::List(items) => Ok(items),
        Value::Sym(s) if s.as_str() == "nil" => Ok(&[]),
        other => Err(HookError(format!("expected a list, got the {} `{other}`", other.type_name()))),
    }
}

fn int(v: &Value) -> Result<i64, HookError> {
    match v {
        Value::Int(i) => Ok(*i),
        other => Err(HookError(format!("expected an integer, got the {} `{other}`", other.type_name()))),
    }
}

fn extreme(args: &[Value], keep: std::cmp::Ordering) -> Result<Value, HookError> {
    let mut best = args[0].clone();
    for a in &args[1..] {
        if compare_numbers(a, &best)? == keep {
            best = a.clone();
        }
    }
    compare_numbers(&best, &best)?;
    Ok(best)
}

/// A hook to register: name, arity, doc, implementation.
type Entry<T> = (&'static str, Arity, &'static str, fn(&[Value]) -> Result<T, HookError>);

fn nil() -> Value {
    Value::Sym(Symbol::intern("nil"))
}

/// Adds the Lisp functions not registered yet (a caller's own hooks of these names win).
pub fn register(hooks: &mut Hooks) {
    let same = |a: &[Value]| Ok(a[0] == a[1]);
    let tests: [Entry<bool>; 8] = [
        ("eq", Arity::exactly(2), "Lisp: the same object (symbols and numbers by value)", same),
        ("eql", Arity::exactly(2), "Lisp: the same object (symbols and numbers by value)", same),
        ("equal", Arity::exactly(2), "Lisp: equal values (lists element by element)", same),
        ("equalp", Arity::exactly(2), "Lisp: equal values", same),
        ("=", Arity::exactly(2), "Lisp: numerically equal", |a| Ok(compare_numbers(&a[0], &a[1])?.is_eq())),
        ("/=", Arity::exactly(2), "Lisp: numerically different", |a| Ok(compare_numbers(&a[0], &a[1])?.is_ne())),
        ("member", Arity::exactly(2), "Lisp: the first argument is an element of the list", |a| {
            Ok(list(&a[1])?.contains(&a[0]))
        }),
        ("null", Arity::exactly(1), "Lisp: the empty list (`nil`)", |a| Ok(list(&a[0]).is_ok_and(<[Value]>::is_empty))),
    ];
    for (name, arity, doc, f) in tests {
        if hooks.get(Symbol::intern(name)).is_none() {
            // Fresh names cannot be refused.
            let _ = hooks.test(name, arity, doc, f);
        }
    }
    let functions: [Entry<Value>; 11] = [
        ("1+", Arity::exactly(1), "Lisp: one more", |a| crate::builtins::add(&[a[0].clone(), Value::Int(1)])),
        ("1-", Arity::exactly(1), "Lisp: one less", |a| crate::builtins::add(&[a[0].clone(), Value::Int(-1)])),
        ("max", Arity::at_least(1), "Lisp: the largest number", |a| extreme(a, std::cmp::Ordering::Greater)),
        ("min", Arity::at_least(1), "Lisp: the smallest number", |a| extreme(a, std::cmp::Ordering::Less)),
        ("mod", Arity::exactly(2), "Lisp: the modulus of two integers (the divisor's sign)", |a| {
            let (x, y) = (int(&a[0])?, int(&a[1])?);
            if y == 0 {
                return Err(HookError("division by zero".to_string()));
            }
            Ok(Value::Int(x.checked_rem_euclid(y).map_or(0, |r| if r != 0 && y < 0 { r + y } else { r })))
        }),
        ("length", Arity::exactly(1), "Lisp: the length of a list", |a| Ok(Value::Int(list(&a[0])?.len() as i64))),
        ("first", Arity::exactly(1), "Lisp: the first element of a list (`nil` when empty)", |a| {
            Ok(list(&a[0])?.first().cloned().unwrap_or_else(nil))
        }),
        ("car", Arity::exactly(1), "Lisp: the first element of a list (`nil` when empty)", |a| {
            Ok(list(&a[0])?.first().cloned().unwrap_or_else(nil))
        }),
        ("rest", Arity::exactly(1), "Lisp: a list without its first element", |a| {
            Ok(Value::List(list(&a[0])?.iter().skip(1).cloned().collect::<Vec<_>>().into()))
        }),
        ("cdr", Arity::exactly(1), "Lisp: a list without its first element", |a| {
            Ok(Value::List(list(&a[0])?.iter().skip(1).cloned().collect::<Vec<_>>().into()))
        }),
        ("nth", Arity::exactly(2), "Lisp: the element at a 0-based index (`nil` past the end)", |a| {
            let i = usize::try_from(int(&a[0])?).map_err(|_| HookError("a negative index".to_string()))?;
            Ok(list(&a[1])?.get(i).cloned().unwrap_or_else(nil))
        }),
    ];
    for (name, arity, doc, f) in functions {
        if hooks.get(Symbol::intern(name)).is_none() {
            let _ = hooks.function(name, arity, doc, f);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn call(hooks: &Hooks, name: &str, args: &[Value]) -> Result<Value, HookError> {
        match &hooks.get(Symbol::intern(name)).expect("registered").f {
            crate::hooks::Implementation::Function(f) => f(args),
            crate::hooks::Implementation::Test(t) => t(args).map(Value::Bool),
        }
    }

    #[test]
    fn lisp_functions_behave_as_in_common_lisp() {
        let mut hooks = Hooks::builtin();
        register(&mut hooks);
        let l = Value::List(vec![Value::sym("a"), Value::Int(2)].into());
        assert_eq!(call(&hooks, "member", &[Value::Int(2), l.clone()]), Ok(Value::Bool(true)));
        assert_eq!(call(&hooks, "member", &[Value::sym("b"), l.clone()]), Ok(Value::Bool(false)));
        assert_eq!(call(&hooks, "null", &[Value::sym("nil")]), Ok(Value::Bool(true)));
        assert_eq!(call(&hooks, "length", std::slice::from_ref(&l)), Ok(Value::Int(2)));
        assert_eq!(call(&hooks, "nth", &[Value::Int(5), l]), Ok(Value::sym("nil")));
        assert_eq!(call(&hooks, "1+", &[Value::Int(i64::MAX)]), Ok(Value::Float(9.223372036854776e18)));
        assert_eq!(call(&hooks, "mod", &[Value::Int(-7), Value::Int(3)]), Ok(Value::Int(2)));
        assert_eq!(call(&hooks, "mod", &[Value::Int(7), Value::Int(-3)]), Ok(Value::Int(-2)));
        assert_eq!(call(&hooks, "max", &[Value::Int(1), Value::Float(2.5), Value::Int(2)]), Ok(Value::Float(2.5)));
        assert_eq!(call(&hooks, "=", &[Value::Int(2), Value::Float(2.0)]), Ok(Value::Bool(true)));
        assert!(call(&hooks, "mod", &[Value::Int(1), Value::Int(0)]).is_err());
    }
}
