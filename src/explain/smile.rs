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

use std::borrow::Cow;

use rustc_hash::FxHashMap;
use serde::Deserialize;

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

/// The facts of a document's states, `(type ID TYPE)` and `(gripping ARM HELD)`: every state
/// names the same objects and types again, so each name is interned once per document.
struct StateFacts<'t> {
    type_pred: Symbol,
    gripping_pred: Symbol,
    names: FxHashMap<&'t str, Value>,
}

impl<'t> StateFacts<'t> {
    fn new() -> Self {
        StateFacts {
            type_pred: Symbol::intern("type"),
            gripping_pred: Symbol::intern("gripping"),
            names: FxHashMap::default(),
        }
    }

    fn name(&mut self, name: &'t str) -> Value {
        self.names.entry(name).or_insert_with(|| Value::Sym(Symbol::intern_canonical(name))).clone()
    }

    fn object(&mut self, id: &'t str, ty: &'t str) -> Fact {
        Fact { pred: self.type_pred, args: Box::new([self.name(id), self.name(ty)]) }
    }

    /// Arms are numbered as in the args: 1.0 is the left arm, 2.0 the right.
    fn gripping(&mut self, arm: usize, held: &'t str) -> Fact {
        Fact { pred: self.gripping_pred, args: Box::new([Value::Float(arm as f64 + 1.0), self.name(held)]) }
    }
}

fn state_facts<'t>(
    state: &'t serde_json::Value,
    made: &mut StateFacts<'t>,
    shapes: &mut Shapes<'_, '_>,
    at: &JsonPath,
) -> Option<Vec<Fact>> {
    let objects = match state.get("objects").and_then(|o| o.as_object()) {
        Some(o) => o,
        None => return shapes.expect(&at.key("objects"), "an object of id → type"),
    };
    let mut facts = Vec::with_capacity(objects.len() + 2);
    let mut ok = true;
    for (id, ty) in objects {
        match ty.as_str() {
            Some(ty) => facts.push(made.object(id, ty)),
            None => ok = shapes.expect::<()>(&at.key("objects").key(id), "a type name (a string)").is_some(),
        }
    }
    let gripping = match state.get("gripping").and_then(|g| g.as_array()).filter(|g| g.len() == 2) {
        Some(g) => g,
        None => return shapes.expect(&at.key("gripping"), "[LEFT, RIGHT]"),
    };
    for (arm, held) in gripping.iter().enumerate() {
        match held.as_str() {
            Some(held) => facts.push(made.gripping(arm, held)),
            None => ok = shapes.expect::<()>(&at.key("gripping").index(arm), "an object id or \"nothing\"").is_some(),
        }
    }
    ok.then_some(facts)
}

/// The observations of a demonstration's steps, an action's error located at its step.
fn observe(domain: &Domain, steps: Vec<Step>, locator: &Locator<'_>) -> Result<Observations, Vec<ObservationError>> {
    let step_at = |i: usize| locator.span(&JsonPath::root().key("steps").index(i));
    with_states(domain, steps).map_err(|e| super::observations::locate_actions(e, &step_at))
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
    let mut made = StateFacts::new();
    for (i, step) in steps.iter().enumerate() {
        let at = at.index(i);
        let state = match step.get("state") {
            Some(state) => state_facts(state, &mut made, &mut shapes, &at.key("state")),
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
            observe(domain, steps.collect(), locator)
        }
        _ => Err(shapes.errors),
    }
}

/// A demonstration of the expected shape, as serde reads it straight from the text: names
/// borrowed, no `serde_json::Value` tree. Anything else (a shape error, an empty `steps`, a
/// duplicate field) is read again through the `Value` path, which says what is wrong and where.
#[derive(Deserialize)]
struct Demo<'a> {
    #[serde(borrow)]
    steps: Vec<DemoStep<'a>>,
}

#[derive(Deserialize)]
struct DemoStep<'a> {
    #[serde(borrow)]
    state: DemoState<'a>,
    #[serde(borrow)]
    task: Cow<'a, str>,
    args: Vec<serde_json::Value>,
}

#[derive(Deserialize)]
struct DemoState<'a> {
    #[serde(borrow)]
    objects: Objects<'a>,
    #[serde(borrow)]
    gripping: [Cow<'a, str>; 2],
}

/// A state's objects, id and type, in the order written. A repeated id is refused here (the
/// `Value` path reads it as a JSON object does: first place, last type), which spares hashing
/// every id of every state.
struct Objects<'a>(Vec<(Cow<'a, str>, Cow<'a, str>)>);

impl<'de: 'a, 'a> Deserialize<'de> for Objects<'a> {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Visit<'a>(std::marker::PhantomData<&'a ()>);
        impl<'de: 'a, 'a> serde::de::Visitor<'de> for Visit<'a> {
            type Value = Objects<'a>;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("an object of id -> type")
            }
            fn visit_map<M: serde::de::MapAccess<'de>>(self, mut map: M) -> Result<Objects<'a>, M::Error> {
                let mut pairs = Vec::with_capacity(map.size_hint().unwrap_or(64));
                while let Some((id, ty)) = map.next_entry::<Borrowed<'a>, Borrowed<'a>>()? {
                    pairs.push((id.0, ty.0));
                }
                let mut ids: Vec<&str> = pairs.iter().map(|(id, _)| id.as_ref()).collect();
                ids.sort_unstable();
                match ids.windows(2).find(|w| w[0] == w[1]) {
                    Some(w) => Err(serde::de::Error::custom(format_args!("repeated object id {}", w[0]))),
                    None => Ok(Objects(pairs)),
                }
            }
        }
        deserializer.deserialize_map(Visit(std::marker::PhantomData))
    }
}

/// A string, borrowed from the text unless it has escapes.
#[derive(Deserialize)]
struct Borrowed<'a>(#[serde(borrow)] Cow<'a, str>);

/// The observations of a SMILE demonstration read from its text, if it has exactly the expected
/// shape (`None`: read it as JSON, through [`read`]). Reading the `Value` tree and walking it
/// was most of `htnc explain` on a short demonstration.
pub(crate) fn read_text(
    text: &str,
    domain: &Domain,
    background: &[Fact],
) -> Option<Result<Observations, Vec<ObservationError>>> {
    // Only SMILE has `task` keys: other observation documents skip the attempt.
    if !text.contains("\"task\"") {
        return None;
    }
    let demo: Demo<'_> = serde_json::from_str(text).ok()?;
    if demo.steps.is_empty() {
        return None;
    }
    let mut made = StateFacts::new();
    let mut steps = Vec::with_capacity(demo.steps.len());
    for step in &demo.steps {
        let mut facts = Vec::with_capacity(background.len() + step.state.objects.0.len() + 2);
        facts.extend_from_slice(background);
        facts.extend(step.state.objects.0.iter().map(|(id, ty)| made.object(id, ty)));
        facts.extend(step.state.gripping.iter().enumerate().map(|(arm, held)| made.gripping(arm, held)));
        let args: Box<[Value]> = step.args.iter().map(Value::from_json_with_matrices).collect::<Result<_, _>>().ok()?;
        steps.push((facts, (task_symbol(&step.task, true), args, None)));
    }
    // Spans are found (the text parsed again, with positions) only for an error.
    Some(observe(domain, steps, &Locator::new(text)))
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::source::Source;

    /// The typed reading and the `Value` reading of a text, side by side (`None` when the typed
    /// reading leaves the text to the other).
    fn both(text: &str, domain: &Domain) -> (Option<String>, String) {
        let typed = read_text(text, domain, &[]).map(|r| format!("{r:?}"));
        let json: serde_json::Value = serde_json::from_str(text).expect("JSON");
        (typed, format!("{:?}", read(&json, domain, &Locator::new(text), &[])))
    }

    #[test]
    fn the_typed_reading_gives_what_the_value_reading_gives_or_leaves_the_text_to_it() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
        let domain_text = std::fs::read_to_string(root.join("domains/baxter.htn")).expect("domain");
        let loaded = crate::load(vec![Source::new("baxter.htn", domain_text)], &crate::Hooks::builtin());
        let domain = &loaded.domains[0].domain;
        let mut demos = vec![std::fs::read_to_string(root.join("examples/dock-demo.json")).expect("demo")];
        let corpus = root.join("../shared/corpora/baxter");
        let mut paths: Vec<_> =
            std::fs::read_dir(&corpus).map(|d| d.flatten().map(|e| e.path()).collect()).unwrap_or_default();
        paths.retain(|p| p.extension().is_some_and(|e| e == "json"));
        paths.sort();
        if paths.is_empty() {
            eprintln!("notice: no demonstrations under {}; only the bundled one is read", corpus.display());
        }
        demos.extend(paths.iter().map(|p| std::fs::read_to_string(p).expect("demo")));
        for demo in &demos {
            // As written, with escapes and capitals, with fields of no use, and with an action
            // the domain does not have: the same observations or the same errors.
            let variants = [
                demo.clone(),
                demo.replacen("\"table\"", "\"t\\u0061ble\"", 1).replacen("\"Block\"", "\"BLOCK\"", 3),
                demo.replacen("\"state\": {", "\"state\": {\"more\": [1], ", 2),
                demo.replacen("\"task\": \"", "\"task\": \"fly ", 1),
            ];
            for text in &variants {
                let (typed, value) = both(text, domain);
                assert_eq!(typed.as_ref(), Some(&value));
            }
            // A repeated id, a third arm, a missing task: left to the `Value` reading.
            for text in [
                demo.replacen("\"table\": \"Block\"", "\"table\": \"Block\", \"table\": \"Prism\"", 1),
                demo.replacen("\"gripping\": [", "\"gripping\": [\"nothing\", ", 1),
                demo.replacen("\"task\":", "\"tusk\":", 1),
            ] {
                assert_eq!(both(&text, domain).0, None);
            }
        }
    }
}
