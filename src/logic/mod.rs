//! The logic shared by planning and explaining: states, bindings, condition evaluation.

mod env;
mod eval;
mod facts;
pub mod instance;
mod operator;
mod state;

pub use env::{Env, Mark};
pub use eval::{Evaluator, Flow, MAX_AXIOM_DEPTH, SatisfierOrder, Stop, mentions_unbound};
pub use facts::Facts;
pub use operator::{Effects, Undo, effects, effects_in, failing_conjunct, failing_literal};
pub use state::State;

use miette::Diagnostic;
use thiserror::Error;

use crate::source::Span;

/// A run-time failure while evaluating a condition or term.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum EvalError {
    /// A hook reported an error or returned something unusable.
    #[error("hook `{hook}` failed on ({args}): {message}")]
    #[diagnostic(
        code(htnc::eval::hook_failed),
        help("check the values this call receives; a hook must return a finite result")
    )]
    Hook {
        /// The hook.
        hook: String,
        /// The call site.
        #[label("called here")]
        span: Span,
        /// The argument values.
        args: String,
        /// The hook's explanation.
        message: String,
    },
    /// A hook called while one of its arguments was unbound.
    #[error("hook `{hook}` was called with an unbound argument")]
    #[diagnostic(
        code(htnc::eval::unbound_hook_argument),
        help("bind every argument before the call: move the literal that binds it to the left")
    )]
    UnboundHookArgument {
        /// The hook.
        hook: String,
        /// The call site.
        #[label("called here")]
        span: Span,
    },
    /// An `assign` of an unbound term.
    #[error("the value to assign is not bound")]
    #[diagnostic(code(htnc::eval::unbound), help("bind the variables of the assigned term first"))]
    Unbound {
        /// Where.
        #[label("unbound here")]
        span: Span,
    },
    /// An operator cost that is not a number.
    #[error("the cost of this operator is `{value}`, not a number")]
    #[diagnostic(
        code(htnc::eval::cost_not_number),
        help("an operator's cost (its last form) must evaluate to a finite number")
    )]
    NotNumber {
        /// The operator.
        #[label("this operator")]
        span: Span,
        /// What the cost evaluated to.
        value: String,
    },
    /// Axioms calling each other without end.
    #[error("axioms for `{pred}` recurse more than {limit} deep")]
    #[diagnostic(
        code(htnc::eval::axiom_recursion),
        help("an axiom that calls itself needs a base case that is tried first, and arguments that shrink")
    )]
    AxiomDepth {
        /// The predicate.
        pred: String,
        /// The depth limit.
        limit: usize,
        /// The literal being proved.
        #[label(primary, "while proving this")]
        span: Span,
        /// The axiom.
        #[label("through this axiom")]
        axiom: Span,
    },
}
