//! The SMILE demonstration format of the copct Baxter corpus.
//!
//! A demonstration is `{"name", "source", "steps": [STEP…], "ground_truth": [STEP…]}` with
//! `STEP = {"state": {"objects": {ID: TYPE…}, "gripping": [LEFT, RIGHT]}, "task": NAME,
//! "args": [ARG…]}`. Each state becomes the facts `(type ID TYPE)` for every object and
//! `(gripping 1.0 LEFT)`, `(gripping 2.0 RIGHT)` (arms are numbered as in the args: 1.0 is the
//! left arm, 2.0 the right). A rotation or translation argument (an array of equally long
//! arrays of numbers) becomes a matrix. A task name becomes a symbol by lower-casing it and writing `-`
//! for each space; an observed action also gets the primitive-task `!`:
//! `"move arm and grasp"` is `!move-arm-and-grasp`, `"move object"` is `move-object`.

use super::Observations;
use super::observations::{ObservationError, Step, with_states};
use crate::ir::{Domain, Fact, Symbol, Value};
use crate::source::canonical;
use crate::tree::Intention;

/// Whether a JSON document looks like a SMILE demonstration.
pub fn is_smile(json: &serde_json::Value) -> bool {
    json.get("steps")
        .and_then(|s| s.as_array())
        .and_then(|s| s.first())
        .is_some_and(|s| s.get("task").is_some() && s.get("state").is_some_and(|st| st.is_object()))
}

fn shape(at: String, expected: &str) -> ObservationError {
    ObservationError::Shape {
        at,
        expected: expected.to_string(),
        help: "a SMILE step is {\"state\": {\"objects\": {ID: TYPE, …}, \"gripping\": [LEFT, RIGHT]}, \"task\": NAME, \"args\": [ARG, …]}".to_string(),
    }
}

/// The symbol of a SMILE task name (`!`-prefixed for observed actions).
pub fn task_symbol(name: &str, action: bool) -> Symbol {
    let base = canonical(name).split_whitespace().collect::<Vec<_>>().join("-");
    Symbol::intern(&if action { format!("!{base}") } else { base })
}

fn state_facts(state: &serde_json::Value, at: &str) -> Result<Vec<Fact>, ObservationError> {
    let objects = state
        .get("objects")
        .and_then(|o| o.as_object())
        .ok_or_else(|| shape(format!("{at}.objects"), "an object of id → type"))?;
    let mut facts = Vec::with_capacity(objects.len() + 2);
    for (id, ty) in objects {
        let ty = ty.as_str().ok_or_else(|| shape(format!("{at}.objects.{id}"), "a type name (a string)"))?;
        facts.push(Fact {
            pred: Symbol::intern("type"),
            args: Box::new([Value::sym(&canonical(id)), Value::sym(&canonical(ty))]),
        });
    }
    let gripping = state
        .get("gripping")
        .and_then(|g| g.as_array())
        .filter(|g| g.len() == 2)
        .ok_or_else(|| shape(format!("{at}.gripping"), "[LEFT, RIGHT]"))?;
    for (arm, held) in gripping.iter().enumerate() {
        let held =
            held.as_str().ok_or_else(|| shape(format!("{at}.gripping[{arm}]"), "an object id or \"nothing\""))?;
        facts.push(Fact {
            pred: Symbol::intern("gripping"),
            args: Box::new([Value::Float(arm as f64 + 1.0), Value::sym(&canonical(held))]),
        });
    }
    Ok(facts)
}

fn args(step: &serde_json::Value, at: &str) -> Result<Box<[Value]>, ObservationError> {
    let items = step
        .get("args")
        .and_then(|a| a.as_array())
        .ok_or_else(|| shape(format!("{at}.args"), "an array of arguments"))?;
    items
        .iter()
        .enumerate()
        .map(|(i, a)| value(a).map_err(|e| shape(format!("{at}.args[{i}]"), &e.to_string())))
        .collect()
}

/// An argument: a non-empty array of equally long arrays of numbers (a rotation R, a
/// translation t) becomes a matrix; anything else converts as usual.
pub(crate) fn value(json: &serde_json::Value) -> Result<Value, crate::ir::JsonValueError> {
    let rows: Option<Vec<Vec<f64>>> = json.as_array().filter(|r| !r.is_empty()).and_then(|rows| {
        rows.iter()
            .map(|r| r.as_array().filter(|r| !r.is_empty()).and_then(|r| r.iter().map(|x| x.as_f64()).collect()))
            .collect()
    });
    match rows {
        Some(rows) if rows.iter().all(|r| r.len() == rows[0].len()) => {
            let m = nalgebra::DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j]);
            Ok(Value::Matrix(std::sync::Arc::new(m)))
        }
        _ => Value::from_json(json),
    }
}

fn name(step: &serde_json::Value, at: &str) -> Result<String, ObservationError> {
    step.get("task")
        .and_then(|t| t.as_str())
        .map(str::to_string)
        .ok_or_else(|| shape(format!("{at}.task"), "a task name"))
}

/// The observations of a demonstration, with its given states.
pub fn observations(json: &serde_json::Value, domain: &Domain) -> Result<Observations, ObservationError> {
    let steps = json
        .get("steps")
        .and_then(|s| s.as_array())
        .ok_or_else(|| shape("$.steps".to_string(), "an array of steps"))?;
    let mut given: Vec<Step> = Vec::with_capacity(steps.len());
    for (i, step) in steps.iter().enumerate() {
        let at = format!("$.steps[{i}]");
        let state = step.get("state").ok_or_else(|| shape(format!("{at}.state"), "a state"))?;
        given.push((
            state_facts(state, &format!("{at}.state"))?,
            (task_symbol(&name(step, &at)?, true), args(step, &at)?),
        ));
    }
    with_states(domain, given)
}

/// The demonstration's ground truth as intentions of the domain: an element names an action
/// if the domain has it as a primitive task (`press dock toggle`), else a compound task. Extra
/// arguments beyond the task's arity (the state copct gives `open dock drawer`, which the span
/// determines) are left out.
pub fn ground_truth(json: &serde_json::Value, domain: &Domain) -> Result<Vec<Intention>, ObservationError> {
    let Some(items) = json.get("ground_truth").and_then(|g| g.as_array()) else { return Ok(Vec::new()) };
    items
        .iter()
        .enumerate()
        .map(|(i, step)| {
            let at = format!("$.ground_truth[{i}]");
            let n = name(step, &at)?;
            let task = domain
                .task(task_symbol(&n, true))
                .or_else(|| domain.task(task_symbol(&n, false)))
                .ok_or_else(|| shape(format!("{at}.task"), &format!("a task of the domain (`{n}` is not)")))?;
            let arity = domain.tasks[task.index()].arity;
            let values = args(step, &at)?;
            if values.len() < arity {
                return Err(shape(format!("{at}.args"), &format!("{arity} arguments")));
            }
            Ok(Intention { task, args: values.iter().take(arity).cloned().map(Some).collect() })
        })
        .collect()
}
