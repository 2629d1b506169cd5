//! The hooks every registry starts with: arithmetic, comparisons, lists.
//!
//! Arithmetic is exact on integers while every operand is an integer and no step overflows;
//! an operation that would overflow `i64` (`(* 4611686018427387904 4)`,
//! `(/ -9223372036854775808 -1)`) is done in floating point instead, and a result that is not
//! finite is an error. Comparisons compare numbers by their exact values, integers and floats
//! alike, so `(< 9007199254740993 9007199254740992.0)` is false.

use std::cmp::Ordering;

use crate::hooks::{Arity, DuplicateHook, HookError, Hooks};
use crate::ir::Value;

fn number(v: &Value) -> Result<f64, HookError> {
    v.as_f64().ok_or_else(|| HookError(format!("expected a number, got the {} `{v}`", v.type_name())))
}

/// Integer arithmetic while every operand is an integer and nothing overflows, else floats.
fn arithmetic(
    args: &[Value],
    int: fn(i64, i64) -> Option<i64>,
    float: fn(f64, f64) -> f64,
) -> Result<Value, HookError> {
    let mut acc = args[0].clone();
    number(&acc)?;
    for arg in &args[1..] {
        acc = match (&acc, arg) {
            (Value::Int(a), Value::Int(b)) => match int(*a, *b) {
                Some(r) => Value::Int(r),
                None => Value::Float(float(*a as f64, *b as f64)),
            },
            _ => Value::Float(float(number(&acc)?, number(arg)?)),
        };
    }
    match acc {
        Value::Float(f) if !f.is_finite() => Err(HookError(format!("the result is not a finite number ({f})"))),
        v => Ok(v),
    }
}

/// The exact quotient of two integers, when there is one that fits.
fn exact_quotient(x: i64, y: i64) -> Option<i64> {
    (x.checked_rem(y)? == 0).then(|| x.checked_div(y)).flatten()
}

/// Two numbers by their exact values (both finite).
pub fn compare_numbers(a: &Value, b: &Value) -> Result<Ordering, HookError> {
    Ok(match (a, b) {
        (Value::Int(x), Value::Int(y)) => x.cmp(y),
        (Value::Int(x), Value::Float(y)) => int_vs_float(*x, *y),
        (Value::Float(x), Value::Int(y)) => int_vs_float(*y, *x).reverse(),
        _ => number(a)?.total_cmp(&number(b)?),
    })
}

/// An integer against a finite float, without rounding the integer.
fn int_vs_float(i: i64, f: f64) -> Ordering {
    // 2^63 is exact as a float: beyond it (either way) no i64 lies.
    const LIMIT: f64 = 9_223_372_036_854_775_808.0;
    if f >= LIMIT {
        return Ordering::Less;
    }
    if f < -LIMIT {
        return Ordering::Greater;
    }
    let whole = f.trunc();
    // Exact: `whole` is integral and within range.
    match i.cmp(&(whole as i64)) {
        Ordering::Equal => 0.0_f64.total_cmp(&(f - whole)),
        other => other,
    }
}

fn compare(args: &[Value], ok: fn(Ordering) -> bool) -> Result<bool, HookError> {
    Ok(ok(compare_numbers(&args[0], &args[1])?))
}

/// The sum of numbers, as the `+` hook computes it.
pub fn add(args: &[Value]) -> Result<Value, HookError> {
    arithmetic(args, i64::checked_add, |x, y| x + y)
}

/// Adds the built-in hooks.
pub fn register(hooks: &mut Hooks) -> Result<(), DuplicateHook> {
    hooks
        .function("+", Arity::at_least(1), "sum of numbers", add)?
        .function("*", Arity::at_least(1), "product of numbers", |a| arithmetic(a, i64::checked_mul, |x, y| x * y))?
        .function("-", Arity::at_least(1), "difference of numbers; with one argument, its negation", |a| {
            if a.len() == 1 {
                arithmetic(&[Value::Int(0), a[0].clone()], i64::checked_sub, |x, y| x - y)
            } else {
                arithmetic(a, i64::checked_sub, |x, y| x - y)
            }
        })?
        .function("/", Arity::exactly(2), "quotient of two numbers (a float unless it divides exactly)", |a| {
            if number(&a[1])? == 0.0 {
                return Err(HookError("division by zero".to_string()));
            }
            arithmetic(a, exact_quotient, |x, y| x / y)
        })?
        .test("<", Arity::exactly(2), "less than", |a| compare(a, Ordering::is_lt))?
        .test("<=", Arity::exactly(2), "less than or equal", |a| compare(a, Ordering::is_le))?
        .test(">", Arity::exactly(2), "greater than", |a| compare(a, Ordering::is_gt))?
        .test(">=", Arity::exactly(2), "greater than or equal", |a| compare(a, Ordering::is_ge))?
        .function("abs", Arity::exactly(1), "absolute value", |a| match &a[0] {
            // |i64::MIN| does not fit: a float, like every other overflow.
            Value::Int(i) => Ok(i.checked_abs().map_or(Value::Float((*i as f64).abs()), Value::Int)),
            v => Ok(Value::Float(number(v)?.abs())),
        })?
        .function("list", Arity::at_least(0), "a list of its arguments", |a| Ok(Value::List(a.to_vec().into())))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn built_in_names_are_distinct() {
        let mut hooks = Hooks::empty();
        register(&mut hooks).expect("arithmetic");
        crate::geometry::register(&mut hooks).expect("geometry");
        assert!(register(&mut hooks).is_err(), "registering twice is refused");
    }

    #[test]
    fn integers_and_floats_compare_exactly() {
        let big = Value::Int(9_007_199_254_740_993);
        assert_eq!(compare_numbers(&big, &Value::Float(9_007_199_254_740_992.0)), Ok(Ordering::Greater));
        assert_eq!(compare_numbers(&Value::Int(i64::MAX), &Value::Float(9.3e18)), Ok(Ordering::Less));
        assert_eq!(compare_numbers(&Value::Int(i64::MIN), &Value::Float(-9.3e18)), Ok(Ordering::Greater));
        assert_eq!(compare_numbers(&Value::Int(2), &Value::Float(2.5)), Ok(Ordering::Less));
        assert_eq!(compare_numbers(&Value::Int(-2), &Value::Float(-2.5)), Ok(Ordering::Greater));
        assert_eq!(compare_numbers(&Value::Int(3), &Value::Float(3.0)), Ok(Ordering::Equal));
    }
}
