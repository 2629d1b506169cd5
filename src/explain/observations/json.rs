//! The JSON forms of observations: `{"init": [FACT…], "actions": [[NAME, ARG…], …]}` and
//! `{"steps": [{"state": [FACT…], "action": [NAME, ARG…]}, …]}`. Every shape error of the
//! document is collected, each with its JSON path and, when the text is known, its span.

use super::{Action, ObservationError, Observations, replay, with_states};
use crate::ir::{Domain, Fact, Symbol, Value};
use crate::json::{JsonPath, Locator};

const SCHEMA_HELP: &str = "observations are {\"init\": [FACT…], \"actions\": [[NAME, ARG…], …]} or {\"steps\": [{\"state\": [FACT…], \"action\": [NAME, ARG…]}, …]}; a FACT is [PREDICATE, ARG…]";

/// Shape errors of one document, with their places.
pub(crate) struct Shapes<'a, 'l> {
    locator: &'l Locator<'a>,
    help: &'static str,
    /// The errors so far.
    pub errors: Vec<ObservationError>,
}

impl<'a, 'l> Shapes<'a, 'l> {
    /// Collects errors of a document whose format `help` describes.
    pub fn new(locator: &'l Locator<'a>, help: &'static str) -> Self {
        Shapes { locator, help, errors: Vec::new() }
    }

    /// Records that the value at `at` should be `expected`; `None`, for `?`-free chaining.
    pub fn expect<T>(&mut self, at: &JsonPath, expected: &str) -> Option<T> {
        let help = self.help.to_string();
        self.with_help(at, expected, help)
    }

    /// Like `expect`, with a help line of its own.
    pub fn with_help<T>(&mut self, at: &JsonPath, expected: &str, help: String) -> Option<T> {
        let span = self.locator.span(at);
        self.errors.push(ObservationError::Shape { at: at.to_string(), expected: expected.to_string(), help, span });
        None
    }

    /// `[NAME, ARG…]` as a name and values (arrays become lists).
    pub fn task(&mut self, json: &serde_json::Value, at: &JsonPath) -> Option<(Symbol, Box<[Value]>)> {
        self.task_with(json, at, Value::from_json)
    }

    /// An observed action `[NAME, ARG…]`, its span left to [`super::locate_actions`].
    fn action(&mut self, json: &serde_json::Value, at: &JsonPath) -> Option<Action> {
        self.task(json, at).map(|(name, args)| (name, args, None))
    }

    /// `[NAME, ARG…]` as a name and values, converted by `value`.
    pub fn task_with<E: std::fmt::Display>(
        &mut self,
        json: &serde_json::Value,
        at: &JsonPath,
        value: impl Fn(&serde_json::Value) -> Result<Value, E>,
    ) -> Option<(Symbol, Box<[Value]>)> {
        let Some(items) = json.as_array() else { return self.expect(at, "an array [NAME, ARG…]") };
        let name = match items.first().and_then(|n| n.as_str()) {
            Some(n) => Symbol::intern_canonical(n),
            None => return self.expect(&at.index(0), "a name (a string)"),
        };
        Some((name, self.values_with(&items[1..], at, 1, value)?))
    }

    /// Values converted by `value`: `items` stand in the array at `at` from index `first` on.
    pub fn values_with<E: std::fmt::Display>(
        &mut self,
        items: &[serde_json::Value],
        at: &JsonPath,
        first: usize,
        value: impl Fn(&serde_json::Value) -> Result<Value, E>,
    ) -> Option<Box<[Value]>> {
        let mut values = Vec::with_capacity(items.len());
        for (i, a) in items.iter().enumerate() {
            match value(a) {
                Ok(v) => values.push(v),
                Err(e) => return self.with_help(&at.index(first + i), "a value", e.to_string()),
            }
        }
        Some(values.into())
    }

    /// `[FACT…]`.
    pub fn facts(&mut self, json: &serde_json::Value, at: &JsonPath) -> Option<Vec<Fact>> {
        let Some(items) = json.as_array() else { return self.expect(at, "an array of facts") };
        let facts: Vec<Option<Fact>> = items
            .iter()
            .enumerate()
            .map(|(i, f)| self.task(f, &at.index(i)).map(|(pred, args)| Fact { pred, args }))
            .collect();
        facts.into_iter().collect()
    }
}

/// Reads the JSON forms of a document (errors without spans: no text to point into).
pub fn from_json(json: &serde_json::Value, domain: &Domain) -> Result<Observations, Vec<ObservationError>> {
    read(json, domain, &Locator::none(), &[])
}

/// Reads the JSON forms, locating errors in the text.
pub(super) fn read(
    json: &serde_json::Value,
    domain: &Domain,
    locator: &Locator<'_>,
    background: &[Fact],
) -> Result<Observations, Vec<ObservationError>> {
    let mut shapes = Shapes::new(locator, SCHEMA_HELP);
    let root = JsonPath::root();
    let read = parts(json, &mut shapes, &root);
    let mut errors = shapes.errors;
    let steps = matches!(read, Some(Parts { states: Some(_), .. }));
    let action_at = |i: usize| match steps {
        true => root.key("steps").index(i).key("action"),
        false => root.key("actions").index(i),
    };
    let locate = |errors: Vec<ObservationError>| super::locate_actions(errors, &|i| locator.span(&action_at(i)));
    match read {
        Some(Parts { init: Some(init), actions, states: None }) if errors.is_empty() => {
            replay(domain, &super::with_background(background, init), actions.into_iter().flatten().collect())
                .map_err(locate)
        }
        Some(Parts { actions, states: Some(states), .. }) if errors.is_empty() => {
            let states = states.into_iter().flatten().map(|s| super::with_background(background, s));
            with_states(domain, states.zip(actions.into_iter().flatten()).collect()).map_err(locate)
        }
        parts => {
            // The actions that could be read are still checked against the domain.
            let read: Vec<Option<Action>> = parts.map(|p| p.actions).unwrap_or_default();
            let read = read.iter().enumerate().filter_map(|(i, a)| a.as_ref().map(|a| (i, a)));
            if let Err(unknown) = super::resolve_all(domain, read) {
                errors.extend(locate(unknown));
            }
            errors.sort_by_key(|e| miette::Diagnostic::labels(e).and_then(|mut l| l.next()).map(|l| l.offset()));
            Err(errors)
        }
    }
}

/// What could be read: the initial state (or the state of each step) and the actions.
struct Parts {
    init: Option<Vec<Fact>>,
    actions: Vec<Option<Action>>,
    states: Option<Vec<Option<Vec<Fact>>>>,
}

fn parts(json: &serde_json::Value, shapes: &mut Shapes<'_, '_>, root: &JsonPath) -> Option<Parts> {
    let Some(object) = json.as_object() else { return shapes.expect(root, "an object") };
    for key in object.keys() {
        if !["init", "actions", "steps"].contains(&key.as_str()) {
            let help = match crate::suggest::closest(key, ["init", "actions", "steps"]) {
                Some(s) => format!("did you mean `{s}`?"),
                None => SCHEMA_HELP.to_string(),
            };
            shapes.with_help::<()>(&root.key(key), "one of the keys `init`, `actions`, `steps`", help);
        }
    }
    match (object.get("actions"), object.get("steps")) {
        (Some(actions), None) => {
            let init = match object.get("init") {
                Some(init) => shapes.facts(init, &root.key("init")),
                None => Some(Vec::new()),
            };
            let at = root.key("actions");
            let Some(items) = actions.as_array() else { return shapes.expect(&at, "an array of actions") };
            let actions: Vec<Option<Action>> =
                items.iter().enumerate().map(|(i, a)| shapes.action(a, &at.index(i))).collect();
            Some(Parts { init, actions, states: None })
        }
        (None, Some(steps)) => {
            if object.contains_key("init") {
                shapes.with_help::<()>(
                    &root.key("init"),
                    "no `init` beside `steps`",
                    "each step gives its own state".into(),
                );
            }
            let at = root.key("steps");
            let Some(items) = steps.as_array() else { return shapes.expect(&at, "an array of steps") };
            let (states, actions) = items.iter().enumerate().map(|(i, s)| step(s, shapes, &at.index(i))).unzip();
            Some(Parts { init: None, actions, states: Some(states) })
        }
        _ => shapes.expect(root, "exactly one of `actions` and `steps`"),
    }
}

fn step(json: &serde_json::Value, shapes: &mut Shapes<'_, '_>, at: &JsonPath) -> (Option<Vec<Fact>>, Option<Action>) {
    let Some(obj) = json.as_object() else {
        return (shapes.expect(at, "an object with `state` and `action`"), None);
    };
    let state = match obj.get("state") {
        Some(s) => shapes.facts(s, &at.key("state")),
        None => shapes.expect(at, "a `state`"),
    };
    let action = match obj.get("action") {
        Some(a) => shapes.action(a, &at.key("action")),
        None => shapes.expect(at, "an `action`"),
    };
    (state, action)
}
