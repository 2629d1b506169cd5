//! The hooks every registry starts with: arithmetic, comparisons, lists.

use crate::hooks::{Arity, HookError, Hooks};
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

fn compare(args: &[Value], ok: fn(f64, f64) -> bool) -> Result<bool, HookError> {
    Ok(ok(number(&args[0])?, number(&args[1])?))
}

/// Adds the built-in hooks.
pub fn register(hooks: &mut Hooks) {
    hooks
        .function("+", Arity::at_least(1), "sum of numbers", |a| arithmetic(a, i64::checked_add, |x, y| x + y))
        .function("*", Arity::at_least(1), "product of numbers", |a| arithmetic(a, i64::checked_mul, |x, y| x * y))
        .function("-", Arity::at_least(1), "difference of numbers; with one argument, its negation", |a| {
            if a.len() == 1 {
                arithmetic(&[Value::Int(0), a[0].clone()], i64::checked_sub, |x, y| x - y)
            } else {
                arithmetic(a, i64::checked_sub, |x, y| x - y)
            }
        })
        .function("/", Arity::exactly(2), "quotient of two numbers (a float unless it divides exactly)", |a| {
            let d = number(&a[1])?;
            if d == 0.0 {
                return Err(HookError("division by zero".to_string()));
            }
            arithmetic(a, |x, y| (x % y == 0).then(|| x / y), |x, y| x / y)
        })
        .test("<", Arity::exactly(2), "less than", |a| compare(a, |x, y| x < y))
        .test("<=", Arity::exactly(2), "less than or equal", |a| compare(a, |x, y| x <= y))
        .test(">", Arity::exactly(2), "greater than", |a| compare(a, |x, y| x > y))
        .test(">=", Arity::exactly(2), "greater than or equal", |a| compare(a, |x, y| x >= y))
        .test("=", Arity::exactly(2), "equal values (numbers compare by value)", |a| Ok(a[0] == a[1]))
        .function("abs", Arity::exactly(1), "absolute value", |a| match &a[0] {
            Value::Int(i) => i.checked_abs().map(Value::Int).ok_or_else(|| HookError("overflow".to_string())),
            v => Ok(Value::Float(number(v)?.abs())),
        })
        .function("list", Arity::at_least(0), "a list of its arguments", |a| Ok(Value::List(a.to_vec().into())));
}
