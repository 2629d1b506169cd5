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
use super::observations::json::Shapes;
use super::observations::{ObservationError, Step, with_states};
use crate::ir::{Domain, Fact, Symbol, Value};
use crate::json::{JsonPath, Locator};
use crate::source::canonical;
use crate::tree::Intention;

/// Whether a JSON document looks like a SMILE demonstration.
pub fn is_smile(json: &serde_json::Value) -> bool {
    json.get("steps")
        .and_then(|s| s.as_array())
        .and_then(|s| s.first())
        .is_some_and(|s| s.get("task").is_some() && s.get("state").is_some_and(|st| st.is_object()))
}

const STEP_HELP: &str = "a SMILE step is {\"state\": {\"objects\": {ID: TYPE, …}, \"gripping\": [LEFT, RIGHT]}, \"task\": NAME, \"args\": [ARG, …]}";

/// The symbol of a SMILE task name (`!`-prefixed for observed actions).
pub fn task_symbol(name: &str, action: bool) -> Symbol {
    let base = canonical(name).split_whitespace().collect::<Vec<_>>().join("-");
    Symbol::intern(&if action { format!("!{base}") } else { base })
}

fn state_facts(state: &serde_json::Value, shapes: &mut Shapes<'_, '_>, at: &JsonPath) -> Option<Vec<Fact>> {
    let objects = match state.get("objects").and_then(|o| o.as_object()) {
        Some(o) => o,
        None => return shapes.expect(&at.key("objects"), "an object of id → type"),
    };
    let mut facts = Vec::with_capacity(objects.len() + 2);
    let mut ok = true;
    let type_pred = Symbol::intern("type");
    for (id, ty) in objects {
        match ty.as_str() {
            Some(ty) => facts.push(Fact {
                pred: type_pred,
                args: Box::new([Value::Sym(Symbol::intern_canonical(id)), Value::Sym(Symbol::intern_canonical(ty))]),
            }),
            None => ok = shapes.expect::<()>(&at.key("objects").key(id), "a type name (a string)").is_some(),
        }
    }
    let gripping = match state.get("gripping").and_then(|g| g.as_array()).filter(|g| g.len() == 2) {
        Some(g) => g,
        None => return shapes.expect(&at.key("gripping"), "[LEFT, RIGHT]"),
    };
    for (arm, held) in gripping.iter().enumerate() {
        match held.as_str() {
            Some(held) => facts.push(Fact {
                pred: Symbol::intern("gripping"),
                args: Box::new([Value::Float(arm as f64 + 1.0), Value::Sym(Symbol::intern_canonical(held))]),
            }),
            None => ok = shapes.expect::<()>(&at.key("gripping").index(arm), "an object id or \"nothing\"").is_some(),
        }
    }
    ok.then_some(facts)
}

fn args(step: &serde_json::Value, shapes: &mut Shapes<'_, '_>, at: &JsonPath) -> Option<Box<[Value]>> {
    let Some(items) = step.get("args").and_then(|a| a.as_array()) else {
        return shapes.expect(&at.key("args"), "an array of arguments");
    };
    shapes.values_with(items, &at.key("args"), 0, Value::from_json_with_matrices)
}

fn name(step: &serde_json::Value, shapes: &mut Shapes<'_, '_>, at: &JsonPath) -> Option<String> {
    match step.get("task").and_then(|t| t.as_str()) {
        Some(n) => Some(n.to_string()),
        None => shapes.expect(&at.key("task"), "a task name"),
    }
}

/// The observations of a demonstration, with its given states (errors without spans).
pub fn observations(json: &serde_json::Value, domain: &Domain) -> Result<Observations, Vec<ObservationError>> {
    read(json, domain, &Locator::none(), &[])
}

/// The observations of a demonstration, every shape error collected and located.
pub(crate) fn read(
    json: &serde_json::Value,
    domain: &Domain,
    locator: &Locator<'_>,
    background: &[Fact],
) -> Result<Observations, Vec<ObservationError>> {
    let mut shapes = Shapes::new(locator, STEP_HELP);
    let at = JsonPath::root().key("steps");
    let Some(steps) = json.get("steps").and_then(|s| s.as_array()) else {
        return Err(shapes.expect::<()>(&at, "an array of steps").map_or(shapes.errors, |_| Vec::new()));
    };
    let mut given: Vec<Option<Step>> = Vec::with_capacity(steps.len());
    for (i, step) in steps.iter().enumerate() {
        let at = at.index(i);
        let state = match step.get("state") {
            Some(state) => state_facts(state, &mut shapes, &at.key("state")),
            None => shapes.expect(&at.key("state"), "a state"),
        };
        let name = name(step, &mut shapes, &at);
        let args = args(step, &mut shapes, &at);
        given.push(
            state.zip(name.zip(args)).map(|(state, (name, args))| (state, (task_symbol(&name, true), args, None))),
        );
    }
    match given.into_iter().collect::<Option<Vec<Step>>>() {
        Some(steps) if shapes.errors.is_empty() => {
            let steps = steps
                .into_iter()
                .map(|(facts, action)| (super::observations::with_background(background, facts), action));
            let step_at = |i: usize| locator.span(&JsonPath::root().key("steps").index(i));
            with_states(domain, steps.collect()).map_err(|e| super::observations::locate_actions(e, &step_at))
        }
        _ => Err(shapes.errors),
    }
}

/// The demonstration's ground truth as intentions of the domain: an element names an action
/// if the domain has it as a primitive task (`press dock toggle`), else a compound task. Extra
/// arguments beyond the task's arity (the state copct gives `open dock drawer`, which the span
/// determines) are left out.
pub fn ground_truth(json: &serde_json::Value, domain: &Domain) -> Result<Vec<Intention>, Vec<ObservationError>> {
    let Some(items) = json.get("ground_truth").and_then(|g| g.as_array()) else { return Ok(Vec::new()) };
    let locator = Locator::none();
    let mut shapes = Shapes::new(&locator, STEP_HELP);
    let mut out = Vec::with_capacity(items.len());
    for (i, step) in items.iter().enumerate() {
        let at = JsonPath::root().key("ground_truth").index(i);
        let (Some(n), Some(values)) = (name(step, &mut shapes, &at), args(step, &mut shapes, &at)) else { continue };
        let task = domain.task(task_symbol(&n, true)).or_else(|| domain.task(task_symbol(&n, false)));
        let Some(task) = task else {
            shapes.expect::<()>(&at.key("task"), &format!("a task of the domain (`{n}` is not)"));
            continue;
        };
        let arity = domain.tasks[task.index()].arity;
        if values.len() < arity {
            shapes.expect::<()>(&at.key("args"), &format!("{arity} arguments"));
            continue;
        }
        out.push(Intention { task, args: values.iter().take(arity).cloned().map(Some).collect() });
    }
    if shapes.errors.is_empty() { Ok(out) } else { Err(shapes.errors) }
}
