//! Observed action sequences and the state before each action.
//!
//! Three input forms (see the README): JSON `{"init": [FACT…], "actions": [[name, arg…], …]}`
//! with states computed by the operators, JSON `{"steps": [{"state": [FACT…], "action": […]}, …]}`
//! with a given state per step, and the s-expression form
//! `(observations (init FACT…) (actions TASK…))`; and SMILE demonstrations (see `smile`).

use miette::Diagnostic;
use thiserror::Error;

pub(crate) mod json;
mod sexp;

pub use json::from_json;
pub use sexp::read_sexp;

use crate::ir::print;
use crate::ir::{Domain, Fact, GroundTask, OperatorId, Symbol, TaskKind, Value};
use crate::logic::{self, EvalError, State};
use crate::source::{Source, Span};
use crate::syntax::SyntaxError;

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
    #[error("not valid JSON: {message}")]
    #[diagnostic(code(htnc::observations::json), help("fix the JSON syntax; observations are described in the README"))]
    Json {
        /// The parser's message.
        message: String,
        /// Where the parser stopped.
        #[label("here")]
        span: Span,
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
        /// The value at that path (or the nearest one that exists).
        #[label("here")]
        span: Option<Span>,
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
        /// Where.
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
        /// Where.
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
        /// Where.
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

/// Reads observations from a source, choosing the form by its first character. Every error
/// of the file that does not depend on another one is reported (all shape errors, every
/// unknown action); replaying stops at the first action that does not apply.
pub fn read(source: &Source, domain: &Domain) -> Result<Observations, Vec<ObservationError>> {
    read_in(source, domain, &[])
}

/// Reads observations made in a world that also holds `background` facts (a problem's initial
/// state, with the objects' HDDL types): they come first in the initial state and in every
/// given state.
pub fn read_in(source: &Source, domain: &Domain, background: &[Fact]) -> Result<Observations, Vec<ObservationError>> {
    if source.text.trim_start().starts_with('(') || source.text.trim_start().starts_with(';') {
        return read_sexp(source, domain, background);
    }
    if let Some(read) = super::smile::read_text(&source.text, domain, background) {
        return read;
    }
    let json: serde_json::Value = serde_json::from_str(&source.text).map_err(|e| {
        let at = offset_of(&source.text, e.line(), e.column());
        vec![ObservationError::Json { message: crate::json::message(&e), span: Span::new(at, at) }]
    })?;
    let locator = crate::json::Locator::new(&source.text);
    if super::smile::is_smile(&json) {
        super::smile::read(&json, domain, &locator, background)
    } else {
        json::read(&json, domain, &locator, background)
    }
}

/// The byte offset of a 1-based line and column (characters) in `text`, as serde_json reports
/// positions.
pub(crate) fn offset_of(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum();
    let rest = &text[start.min(text.len())..];
    start + rest.char_indices().nth(column.saturating_sub(1)).map_or(rest.len(), |(i, _)| i)
}

/// An observed action: its name, arguments, and where it was written (JSON readers leave that
/// to [`locate_actions`]: finding spans parses the text a second time, which only a wrong
/// action needs).
pub type Action = (Symbol, Box<[Value]>, Option<Span>);

/// Gives each error about an observed action without a span the span `span_of` its position.
pub(crate) fn locate_actions(
    mut errors: Vec<ObservationError>,
    span_of: &dyn Fn(usize) -> Option<Span>,
) -> Vec<ObservationError> {
    for e in &mut errors {
        match e {
            ObservationError::UnknownAction { step, span, .. }
            | ObservationError::Arity { step, span, .. }
            | ObservationError::NotApplicable { step, span, .. }
                if span.is_none() =>
            {
                *span = span_of(*step)
            }
            _ => {}
        }
    }
    errors
}

/// A given state and the action observed in it.
pub type Step = (Vec<Fact>, Action);

/// The primitive task of an observed action and its operator.
fn resolve(
    domain: &Domain,
    step: usize,
    (name, args, span): &Action,
) -> Result<(GroundTask, OperatorId), ObservationError> {
    let op = domain.task(*name).and_then(|t| match domain.tasks[t.index()].kind {
        TaskKind::Primitive(op) => Some((t, op)),
        TaskKind::Compound(_) => None,
    });
    let Some((task, op)) = op else {
        let primitives =
            domain.tasks.iter().filter(|t| matches!(t.kind, TaskKind::Primitive(_))).map(|t| t.name.as_str());
        let help = match crate::suggest::closest(&name.as_str(), primitives) {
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
    Ok((GroundTask { task, args: args.clone() }, op))
}

/// Every action (with its position) resolved, or every one that cannot be.
fn resolve_all<'a>(
    domain: &Domain,
    actions: impl Iterator<Item = (usize, &'a Action)>,
) -> Result<Vec<(GroundTask, OperatorId)>, Vec<ObservationError>> {
    let (ok, errors): (Vec<_>, Vec<_>) = actions.map(|(i, a)| resolve(domain, i, a)).partition(Result::is_ok);
    if errors.is_empty() {
        Ok(ok.into_iter().flatten().collect())
    } else {
        Err(errors.into_iter().filter_map(Result::err).collect())
    }
}

/// `background` facts followed by `facts`.
pub(crate) fn with_background(background: &[Fact], facts: Vec<Fact>) -> Vec<Fact> {
    if background.is_empty() {
        return facts;
    }
    background.iter().cloned().chain(facts).collect()
}

/// Computes the states by applying each action's operator from `init`.
pub fn replay(domain: &Domain, init: &[Fact], actions: Vec<Action>) -> Result<Observations, Vec<ObservationError>> {
    let resolved = resolve_all(domain, actions.iter().enumerate())?;
    let mut states = Vec::with_capacity(actions.len() + 1);
    let mut state = State::from_facts(domain, init);
    let mut tasks = Vec::with_capacity(actions.len());
    for (step, ((task, op), action)) in resolved.into_iter().zip(&actions).enumerate() {
        let eval_err = |source| vec![ObservationError::Eval { step, source }];
        match logic::effects(domain, &state, op, &task.args).map_err(eval_err)? {
            Some(effects) => {
                let mut next = state.clone();
                next.apply(&effects);
                states.push(std::mem::replace(&mut state, next));
            }
            None => {
                let literal = logic::failing_literal(domain, &state, op, &task.args).map_err(eval_err)?;
                return Err(vec![ObservationError::NotApplicable {
                    step,
                    action: print::ground(action.0, &action.1),
                    literal,
                    span: action.2,
                }]);
            }
        }
        tasks.push(task);
    }
    states.push(state);
    states.iter_mut().for_each(|s| s.index_arguments(domain));
    Ok(Observations { actions: tasks, states })
}

/// Uses the given state of each step; the state after the last action is that action's
/// result when its operator applies, else the last given state.
pub fn with_states(domain: &Domain, steps: Vec<Step>) -> Result<Observations, Vec<ObservationError>> {
    let resolved = resolve_all(domain, steps.iter().map(|(_, action)| action).enumerate())?;
    let mut states: Vec<State> = Vec::with_capacity(steps.len() + 1);
    for (facts, _) in &steps {
        let state = State::from_facts_like(domain, facts, states.last());
        states.push(state);
    }
    let last = match (resolved.last(), states.last()) {
        (Some((task, op)), Some(state)) => {
            let mut next = state.clone();
            let step = resolved.len() - 1;
            let effects = logic::effects(domain, state, *op, &task.args)
                .map_err(|source| vec![ObservationError::Eval { step, source }])?;
            if let Some(effects) = effects {
                next.apply(&effects);
            }
            next
        }
        _ => State::new(domain),
    };
    states.push(last);
    states.iter_mut().for_each(|s| s.index_arguments(domain));
    Ok(Observations { actions: resolved.into_iter().map(|(t, _)| t).collect(), states })
}
