//! Observed action sequences and the state before each action.
//!
//! Three input forms (see the README): JSON `{"init": [FACT…], "actions": [[name, arg…], …]}`
//! with states computed by the operators, JSON `{"steps": [{"state": [FACT…], "action": […]}, …]}`
//! with a given state per step, and the s-expression form
//! `(observations (init FACT…) (actions TASK…))`; and SMILE demonstrations (see `smile`).

use miette::Diagnostic;
use thiserror::Error;

use crate::ir::print;
use crate::ir::{Domain, Fact, GroundTask, Symbol, TaskKind, Value};
use crate::logic::{self, EvalError, State};
use crate::source::{Source, Span};
use crate::syntax::{self, SyntaxError, ast};

/// An observed action sequence with the state before each action.
#[derive(Clone, Debug)]
pub struct Observations {
    /// The observed primitive tasks w1…wN.
    pub actions: Vec<GroundTask>,
    /// `states[j]` holds before action `j`; `states[N]` after the last one.
    pub states: Vec<State>,
}

impl Observations {
    /// N, the number of observed actions.
    pub fn len(&self) -> usize {
        self.actions.len()
    }

    /// Whether nothing was observed.
    pub fn is_empty(&self) -> bool {
        self.actions.is_empty()
    }
}

/// Why an observation file cannot be used.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum ObservationError {
    /// Not JSON.
    #[error("not valid JSON: {message} (line {line}, column {column})")]
    #[diagnostic(code(htnc::observations::json))]
    Json {
        /// The parser's message.
        message: String,
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// JSON of the wrong shape.
    #[error("{at}: expected {expected}")]
    #[diagnostic(code(htnc::observations::shape), help("{help}"))]
    Shape {
        /// Where in the document (a JSON path).
        at: String,
        /// What belongs there.
        expected: String,
        /// How to fix it.
        help: String,
    },
    /// The s-expression form could not be read.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Syntax(#[from] SyntaxError),
    /// An action that is not a primitive task of the domain.
    #[error("action {step}: `{name}` is not a primitive task of this domain")]
    #[diagnostic(code(htnc::observations::unknown_action))]
    UnknownAction {
        /// 0-based position.
        step: usize,
        /// The name.
        name: String,
        /// Where (s-expression form only).
        #[label("unknown action")]
        span: Option<Span>,
        /// Suggestion.
        #[help]
        help: String,
    },
    /// An action with the wrong number of arguments.
    #[error("action {step}: `{name}` takes {expected} argument(s), {found} given")]
    #[diagnostic(code(htnc::observations::arity), help("the operator's head fixes its parameters"))]
    Arity {
        /// 0-based position.
        step: usize,
        /// The name.
        name: String,
        /// Operator arity.
        expected: usize,
        /// Given.
        found: usize,
        /// Where (s-expression form only).
        #[label("here")]
        span: Option<Span>,
    },
    /// An action whose operator does not apply in the replayed state.
    #[error("action {step} `{action}` is not applicable: its precondition `{literal}` does not hold")]
    #[diagnostic(
        code(htnc::observations::not_applicable),
        help(
            "the state before this action is the initial state with every earlier action applied; check the initial facts, or give the state of each step with the `steps` form"
        )
    )]
    NotApplicable {
        /// 0-based position.
        step: usize,
        /// The action.
        action: String,
        /// The first failing literal.
        literal: String,
        /// Where (s-expression form only).
        #[label("not applicable")]
        span: Option<Span>,
    },
    /// Evaluating an operator failed.
    #[error("action {step}: {source}")]
    #[diagnostic(code(htnc::observations::eval))]
    Eval {
        /// 0-based position.
        step: usize,
        /// The failure.
        #[source]
        source: EvalError,
    },
}

/// Reads observations from a source, choosing the form by its first character.
pub fn read(source: &Source, domain: &Domain) -> Result<Observations, Vec<ObservationError>> {
    if source.text.trim_start().starts_with('(') || source.text.trim_start().starts_with(';') {
        read_sexp(source, domain)
    } else {
        let json: serde_json::Value = serde_json::from_str(&source.text)
            .map_err(|e| vec![ObservationError::Json { message: e.to_string(), line: e.line(), column: e.column() }])?;
        let read = if super::smile::is_smile(&json) {
            super::smile::observations(&json, domain)
        } else {
            from_json(&json, domain)
        };
        read.map_err(|e| vec![e])
    }
}

fn shape(at: impl Into<String>, expected: &str, help: &str) -> ObservationError {
    ObservationError::Shape { at: at.into(), expected: expected.to_string(), help: help.to_string() }
}

const SCHEMA_HELP: &str = "observations are {\"init\": [FACT…], \"actions\": [[NAME, ARG…], …]} or {\"steps\": [{\"state\": [FACT…], \"action\": [NAME, ARG…]}, …]}; a FACT is [PREDICATE, ARG…]";

/// Reads the JSON forms.
pub fn from_json(json: &serde_json::Value, domain: &Domain) -> Result<Observations, ObservationError> {
    let Some(object) = json.as_object() else {
        return Err(shape("$", "an object", SCHEMA_HELP));
    };
    for key in object.keys() {
        if !["init", "actions", "steps"].contains(&key.as_str()) {
            let help = match crate::suggest::closest(key, ["init", "actions", "steps"]) {
                Some(s) => format!("did you mean `{s}`?"),
                None => SCHEMA_HELP.to_string(),
            };
            return Err(shape(format!("$.{key}"), "one of the keys `init`, `actions`, `steps`", &help));
        }
    }
    match (object.get("actions"), object.get("steps")) {
        (Some(actions), None) => {
            let init = match object.get("init") {
                Some(init) => facts(init, "$.init")?,
                None => Vec::new(),
            };
            let items = actions.as_array().ok_or_else(|| shape("$.actions", "an array of actions", SCHEMA_HELP))?;
            let actions = items
                .iter()
                .enumerate()
                .map(|(i, a)| json_task(a, &format!("$.actions[{i}]")))
                .collect::<Result<Vec<_>, _>>()?;
            replay(domain, &init, actions.into_iter().map(|(n, args)| (n, args, None)).collect())
        }
        (None, Some(steps)) => {
            if object.contains_key("init") {
                return Err(shape("$.init", "no `init` beside `steps`", "each step gives its own state"));
            }
            let items = steps.as_array().ok_or_else(|| shape("$.steps", "an array of steps", SCHEMA_HELP))?;
            let mut given = Vec::with_capacity(items.len());
            for (i, step) in items.iter().enumerate() {
                let at = format!("$.steps[{i}]");
                let obj =
                    step.as_object().ok_or_else(|| shape(&at, "an object with `state` and `action`", SCHEMA_HELP))?;
                let state = facts(
                    obj.get("state").ok_or_else(|| shape(&at, "a `state`", SCHEMA_HELP))?,
                    &format!("{at}.state"),
                )?;
                let action = json_task(
                    obj.get("action").ok_or_else(|| shape(&at, "an `action`", SCHEMA_HELP))?,
                    &format!("{at}.action"),
                )?;
                given.push((state, action));
            }
            with_states(domain, given)
        }
        _ => Err(shape("$", "exactly one of `actions` and `steps`", SCHEMA_HELP)),
    }
}

fn facts(json: &serde_json::Value, at: &str) -> Result<Vec<Fact>, ObservationError> {
    let items = json.as_array().ok_or_else(|| shape(at, "an array of facts", SCHEMA_HELP))?;
    items
        .iter()
        .enumerate()
        .map(|(i, f)| json_task(f, &format!("{at}[{i}]")).map(|(pred, args)| Fact { pred, args }))
        .collect()
}

fn json_task(json: &serde_json::Value, at: &str) -> Result<(Symbol, Box<[Value]>), ObservationError> {
    let items = json.as_array().ok_or_else(|| shape(at, "an array [NAME, ARG…]", SCHEMA_HELP))?;
    let name = items
        .first()
        .and_then(|n| n.as_str())
        .ok_or_else(|| shape(format!("{at}[0]"), "a name (a string)", SCHEMA_HELP))?;
    let args = items[1..]
        .iter()
        .enumerate()
        .map(|(i, a)| Value::from_json(a).map_err(|e| shape(format!("{at}[{}]", i + 1), "a value", &e.to_string())))
        .collect::<Result<Box<[Value]>, _>>()?;
    Ok((Symbol::intern(&syntax::canonical(name)), args))
}

/// Reads the s-expression form `(observations (init FACT…) (actions TASK…))`.
pub fn read_sexp(source: &Source, domain: &Domain) -> Result<Observations, Vec<ObservationError>> {
    let (sexps, syntax_errors) = syntax::parse_sexps(source);
    let mut errors: Vec<SyntaxError> = syntax_errors;
    let form_help = "write `(observations (init FACT …) (actions TASK …))`";
    let mut init = Vec::new();
    let mut actions = Vec::new();
    match sexps.as_slice() {
        [form] if form.as_list().and_then(|l| l.first()).and_then(|h| h.as_symbol()) == Some("observations") => {
            for part in &form.as_list().expect("a list")[1..] {
                let items = part.as_list().unwrap_or(&[]);
                let (head, rest) = match items.split_first() {
                    Some((h, r)) => (h.as_symbol(), r),
                    None => (None, items),
                };
                match head {
                    Some("init") => {
                        for f in rest {
                            if let Some(a) = syntax::read_atom(f, "a fact `(PREDICATE ARG …)`", &mut errors) {
                                match ground(&a) {
                                    Some(args) => init.push(Fact { pred: Symbol::intern(&a.name.text), args }),
                                    None => errors.push(not_ground(&a)),
                                }
                            }
                        }
                    }
                    Some("actions") => {
                        for t in rest {
                            if let Some(a) = syntax::read_atom(t, "an action `(!NAME ARG …)`", &mut errors) {
                                match ground(&a) {
                                    Some(args) => actions.push((Symbol::intern(&a.name.text), args, Some(a.span))),
                                    None => errors.push(not_ground(&a)),
                                }
                            }
                        }
                    }
                    _ => errors.push(SyntaxError::Unexpected {
                        expected: "`(init …)` or `(actions …)`".to_string(),
                        found: part.describe().to_string(),
                        span: part.span,
                        help: Some(form_help.to_string()),
                    }),
                }
            }
        }
        _ => errors.push(SyntaxError::Unexpected {
            expected: "one `(observations …)` form".to_string(),
            found: format!("{} form(s)", sexps.len()),
            span: Span::new(0, source.text.len().min(1)),
            help: Some(form_help.to_string()),
        }),
    }
    if !errors.is_empty() {
        return Err(errors.into_iter().map(ObservationError::Syntax).collect());
    }
    replay(domain, &init, actions).map_err(|e| vec![e])
}

fn ground(atom: &ast::Atom) -> Option<Box<[Value]>> {
    atom.args
        .iter()
        .map(|t| match t {
            ast::Term::Symbol(n) => Some(Value::sym(&n.text)),
            ast::Term::Int(i, _) => Some(Value::Int(*i)),
            ast::Term::Float(f, _) => Some(Value::Float(*f)),
            _ => None,
        })
        .collect()
}

fn not_ground(atom: &ast::Atom) -> SyntaxError {
    SyntaxError::Unexpected {
        expected: "constants".to_string(),
        found: "a variable or call".to_string(),
        span: atom.span,
        help: Some("observed facts and actions are ground".to_string()),
    }
}

type Action = (Symbol, Box<[Value]>, Option<Span>);

/// A given state and the action observed in it.
pub type Step = (Vec<Fact>, (Symbol, Box<[Value]>));

fn resolve(domain: &Domain, step: usize, (name, args, span): &Action) -> Result<GroundTask, ObservationError> {
    let task = domain.task(*name).filter(|t| matches!(domain.tasks[t.index()].kind, TaskKind::Primitive(_)));
    let Some(task) = task else {
        let primitives =
            domain.tasks.iter().filter(|t| matches!(t.kind, TaskKind::Primitive(_))).map(|t| t.name.as_str());
        let help = match crate::suggest::closest(name.as_str(), primitives) {
            Some(s) => format!("did you mean `{s}`?"),
            None => "observed actions are primitive tasks (`!name`) with an operator in the domain".to_string(),
        };
        return Err(ObservationError::UnknownAction { step, name: name.to_string(), span: *span, help });
    };
    let arity = domain.tasks[task.index()].arity;
    if arity != args.len() {
        return Err(ObservationError::Arity {
            step,
            name: name.to_string(),
            expected: arity,
            found: args.len(),
            span: *span,
        });
    }
    Ok(GroundTask { task, args: args.clone() })
}

/// Computes the states by applying each action's operator from `init`.
pub fn replay(domain: &Domain, init: &[Fact], actions: Vec<Action>) -> Result<Observations, ObservationError> {
    let mut states = vec![State::from_facts(domain, init)];
    let mut tasks = Vec::with_capacity(actions.len());
    for (step, action) in actions.iter().enumerate() {
        let task = resolve(domain, step, action)?;
        let TaskKind::Primitive(op) = domain.tasks[task.task.index()].kind else {
            unreachable!("resolved to a primitive")
        };
        let state = states.last().expect("at least the initial state");
        let eval_err = |source| ObservationError::Eval { step, source };
        match logic::effects(domain, state, op, &task.args).map_err(eval_err)? {
            Some(effects) => {
                let mut next = state.clone();
                next.apply(&effects);
                states.push(next);
            }
            None => {
                let literal = failing_literal(domain, state, op, &task.args).map_err(eval_err)?;
                return Err(ObservationError::NotApplicable {
                    step,
                    action: print::ground(action.0, &action.1),
                    literal,
                    span: action.2,
                });
            }
        }
        tasks.push(task);
    }
    states.iter_mut().for_each(State::freeze);
    Ok(Observations { actions: tasks, states })
}

fn failing_literal(
    domain: &Domain,
    state: &State,
    op: crate::ir::OperatorId,
    args: &[Value],
) -> Result<String, EvalError> {
    let operator = &domain.operators[op.index()];
    let printer = print::Printer { domain, vars: &operator.vars };
    let literal = match logic::failing_conjunct(domain, state, op, args)? {
        Some(i) => match &operator.pre {
            crate::ir::Cond::And(items) => printer.cond(&items[i]),
            other => printer.cond(other),
        },
        None => printer.cond(&operator.pre),
    };
    let bindings: Vec<String> = operator
        .head
        .iter()
        .zip(args)
        .filter_map(|(t, v)| match t {
            crate::ir::Term::Var(var) => Some(format!("?{} = {v}", operator.vars.names[var.0 as usize])),
            _ => None,
        })
        .collect();
    Ok(if bindings.is_empty() { literal } else { format!("{literal}` with `{}", bindings.join(", ")) })
}

/// Uses the given state of each step; the state after the last action is that action's
/// result when its operator applies, else the last given state.
pub fn with_states(domain: &Domain, steps: Vec<Step>) -> Result<Observations, ObservationError> {
    let mut states = Vec::with_capacity(steps.len() + 1);
    let mut tasks = Vec::with_capacity(steps.len());
    for (step, (facts, (name, args))) in steps.into_iter().enumerate() {
        tasks.push(resolve(domain, step, &(name, args, None))?);
        states.push(State::from_facts(domain, &facts));
    }
    let last = match (tasks.last(), states.last()) {
        (Some(task), Some(state)) => {
            let TaskKind::Primitive(op) = domain.tasks[task.task.index()].kind else {
                unreachable!("resolved to a primitive")
            };
            let mut next = state.clone();
            if let Ok(Some(effects)) = logic::effects(domain, state, op, &task.args) {
                next.apply(&effects);
            }
            next
        }
        _ => State::new(domain),
    };
    states.push(last);
    states.iter_mut().for_each(State::freeze);
    Ok(Observations { actions: tasks, states })
}
