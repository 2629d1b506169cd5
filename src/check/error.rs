//! Semantic diagnostics of the check stage, each with a stable code.

use miette::Diagnostic;
use thiserror::Error;

use crate::source::Span;

/// One problem found while checking a domain or problem.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum CheckError {
    /// A subtask names a task nothing defines.
    #[error("unknown task `{name}`")]
    #[diagnostic(code(htnc::check::unknown_task))]
    UnknownTask {
        /// The name.
        name: String,
        /// Where it is used.
        #[label("no operator or method defines this")]
        span: Span,
        /// A suggestion or how to fix it.
        #[help]
        help: String,
    },
    /// A task used or defined with the wrong number of arguments.
    #[error("`{name}` takes {expected} argument{}, but {found} {} given", if *expected == 1 { "" } else { "s" }, if *found == 1 { "is" } else { "are" })]
    #[diagnostic(
        code(htnc::check::arity_mismatch),
        help("make every use and definition of `{name}` agree on its parameters")
    )]
    ArityMismatch {
        /// The task.
        name: String,
        /// Its arity where first defined.
        expected: usize,
        /// The arity here.
        found: usize,
        /// Where.
        #[label(primary, "{found} here")]
        span: Span,
        /// The first definition.
        #[label("defined with {expected} here")]
        defined: Span,
    },
    /// An operator whose task is not `!`-prefixed.
    #[error("operator `{name}` must be named `!{name}`")]
    #[diagnostic(
        code(htnc::check::operator_name),
        help("primitive tasks start with `!`: write `(:operator (!{name} …) …)`")
    )]
    OperatorName {
        /// The name.
        name: String,
        /// The head's name.
        #[label("not a primitive task name")]
        span: Span,
    },
    /// A method for a `!`-prefixed task.
    #[error("method for primitive task `{name}`")]
    #[diagnostic(
        code(htnc::check::method_name),
        help("`!` marks primitive tasks, which only operators implement; drop the `!` to make it a compound task")
    )]
    MethodName {
        /// The name.
        name: String,
        /// The head's name.
        #[label("methods decompose compound tasks")]
        span: Span,
    },
    /// Two operators for one primitive task.
    #[error("operator `{name}` is defined twice")]
    #[diagnostic(
        code(htnc::check::duplicate_operator),
        help("a primitive task has exactly one operator; remove or rename one of them")
    )]
    DuplicateOperator {
        /// The name.
        name: String,
        /// The second definition.
        #[label(primary, "defined again here")]
        span: Span,
        /// The first definition.
        #[label("first defined here")]
        first: Span,
    },
    /// A variable in effects, subtasks or a hook call that nothing binds.
    #[error("variable `?{name}` is not bound here")]
    #[diagnostic(code(htnc::check::unbound_variable))]
    UnboundVariable {
        /// The variable.
        name: String,
        /// The use.
        #[label("{context}")]
        span: Span,
        /// Where it occurs.
        context: String,
        /// How to fix.
        #[help]
        help: String,
    },
    /// A call of a hook that is not registered.
    #[error("unknown hook `{name}`")]
    #[diagnostic(code(htnc::check::unknown_hook))]
    UnknownHook {
        /// The name.
        name: String,
        /// The call.
        #[label("no hook of this name is registered")]
        span: Span,
        /// Suggestion.
        #[help]
        help: String,
    },
    /// A hook called with the wrong number of arguments.
    #[error("hook `{name}` takes {expected} argument(s), but {found} are given")]
    #[diagnostic(code(htnc::check::hook_arity), help("see `htnc hooks` for every hook and its arguments"))]
    HookArity {
        /// The hook.
        name: String,
        /// What it accepts.
        expected: String,
        /// What is given.
        found: usize,
        /// The call.
        #[label("called here")]
        span: Span,
    },
    /// A test hook where a value is needed, or a function hook where a condition is.
    #[error("hook `{name}` is a {kind} hook, so it cannot be used as {used_as}")]
    #[diagnostic(code(htnc::check::hook_kind))]
    HookKind {
        /// The hook.
        name: String,
        /// `test` or `function`.
        kind: &'static str,
        /// `a condition` or `a value`.
        used_as: &'static str,
        /// The call.
        #[label("used as {used_as} here")]
        span: Span,
        /// How to fix it.
        #[help]
        help: String,
    },
    /// A test hook whose name is also a predicate that facts, effects or axioms make true.
    #[error("`{name}` names both a test hook and a predicate of this domain")]
    #[diagnostic(
        code(htnc::check::hook_shadows_predicate),
        help(
            "a literal `({name} …)` calls the hook, so the facts of the predicate would never be read: rename the predicate, or register the hook under another name"
        )
    )]
    HookShadowsPredicate {
        /// The name.
        name: String,
        /// A literal that calls the hook.
        #[label(primary, "this calls the hook")]
        span: Span,
        /// Where the predicate is produced.
        #[label("but `{name}` is a predicate here")]
        produced: Span,
    },
    /// Two domains of the same name among the files checked together.
    #[error("domain `{name}` is defined twice")]
    #[diagnostic(
        code(htnc::check::duplicate_domain),
        help("it is first defined in {first_file}; problems name their domain, so each needs a name of its own")
    )]
    DuplicateDomain {
        /// The name.
        name: String,
        /// The second definition's name.
        #[label(primary, "defined again here")]
        span: Span,
        /// The first definition (in the file named).
        first_file: String,
    },
    /// A domain with no operators, methods or axioms.
    #[error("domain `{name}` is empty")]
    #[diagnostic(
        code(htnc::check::empty_domain),
        help("add operators and methods inside the item list: `(defdomain {name} ((:operator …) (:method …)))`")
    )]
    EmptyDomain {
        /// The domain.
        name: String,
        /// Its form.
        #[label("no operators, methods or axioms")]
        span: Span,
    },
    /// A predicate no fact, axiom or effect can make true.
    #[error("predicate `{name}`/{arity} can never hold")]
    #[diagnostic(code(htnc::check::undefined_predicate), severity(Warning))]
    UndefinedPredicate {
        /// The predicate.
        name: String,
        /// Its arity.
        arity: usize,
        /// A use.
        #[label("no fact, axiom head or add effect has this predicate")]
        span: Span,
        /// Suggestion.
        #[help]
        help: String,
    },
    /// Predicates only an initial state can supply (a note when no problem is checked).
    #[error("{count} predicate(s) must come from initial states: {names}")]
    #[diagnostic(
        code(htnc::check::state_predicates),
        severity(Advice),
        help(
            "no effect or axiom produces them; check a problem file together with the domain to verify that its facts do"
        )
    )]
    StatePredicates {
        /// How many.
        count: usize,
        /// `name/arity` list.
        names: String,
        /// The domain's name.
        #[label("in this domain")]
        span: Span,
    },
    /// A problem for a domain that is not among the files checked.
    #[error("problem `{problem}` is for domain `{name}`, which is not given")]
    #[diagnostic(code(htnc::check::unknown_domain))]
    UnknownDomain {
        /// The problem.
        problem: String,
        /// The domain named.
        name: String,
        /// Where.
        #[label("no such domain")]
        span: Span,
        /// Suggestion.
        #[help]
        help: String,
    },
    /// A problem fact or task that is not ground.
    #[error("problem {what} must be ground")]
    #[diagnostic(
        code(htnc::check::not_ground),
        help(
            "facts and top-level tasks take constants (and hook calls on constants): replace the variable by a value"
        )
    )]
    NotGround {
        /// "facts" or "tasks".
        what: &'static str,
        /// The offending term.
        #[label("not a constant")]
        span: Span,
    },
    /// A hook call on constants in a problem failed.
    #[error("hook `{hook}` failed here: {message}")]
    #[diagnostic(
        code(htnc::check::constant_hook_failed),
        help("a call in a fact or task is computed when the problem is loaded; give it arguments it accepts")
    )]
    ConstantHookFailed {
        /// The hook.
        hook: String,
        /// The call.
        #[label("computed when the problem is loaded")]
        span: Span,
        /// The hook's explanation.
        message: String,
    },
    /// The same variable bound twice in one `forall` list.
    #[error("variable `?{name}` is listed twice")]
    #[diagnostic(code(htnc::check::duplicate_variable), help("list each variable of a `forall` once"))]
    DuplicateVariable {
        /// The variable.
        name: String,
        /// The second listing.
        #[label("again here")]
        span: Span,
    },
    /// A subtask no operator or method defines, in a SHOP2 file (SHOP's reading: a warning).
    #[error("no operator or method defines `{name}`; the branch fails where it is reached")]
    #[diagnostic(
        code(htnc::check::undefined_task),
        severity(Warning),
        help("SHOP2 accepts this; define the task, or remove the branch if it is never meant to apply")
    )]
    UndefinedTask {
        /// The task.
        name: String,
        /// Its first use.
        #[label("never defined")]
        span: Span,
    },
    /// An HDDL name that is both an action and a compound task.
    #[error("`{name}` is both an action and a compound task")]
    #[diagnostic(
        code(htnc::check::task_kind_clash),
        help("actions and compound tasks share one namespace; rename one")
    )]
    TaskKindClash {
        /// The name.
        name: String,
        /// The second definition.
        #[label(primary, "defined again here")]
        span: Span,
        /// The first.
        #[label("first defined here")]
        first: Span,
    },
    /// A type among its own ancestors.
    #[error("type `{name}` is its own ancestor")]
    #[diagnostic(code(htnc::check::type_cycle), help("the `:types` declarations must form a hierarchy without cycles"))]
    TypeCycle {
        /// The type.
        name: String,
        /// Its declaration.
        #[label("declared here")]
        span: Span,
    },
    /// Ordering constraints that contradict each other.
    #[error("these ordering constraints form a cycle")]
    #[diagnostic(code(htnc::check::ordering_cycle), help("no order of the subtasks satisfies them all; remove one"))]
    OrderingCycle {
        /// A constraint on the cycle.
        #[label("on a cycle")]
        span: Span,
    },
    /// An object of a type the domain does not declare.
    #[error("type `{name}` is not a type of domain `{domain}`")]
    #[diagnostic(code(htnc::check::unknown_type))]
    UnknownType {
        /// The type.
        name: String,
        /// The domain.
        domain: String,
        /// Where.
        #[label("unknown type")]
        span: Span,
        /// A suggestion.
        #[help]
        help: String,
    },
    /// A goal or constraint of a problem about a predicate its domain does not have.
    #[error("predicate `{name}/{arity}` is not a predicate of domain `{domain}`")]
    #[diagnostic(code(htnc::check::unknown_predicate), help("declare it in the domain's `:predicates`"))]
    UnknownPredicate {
        /// The predicate.
        name: String,
        /// Its arity here.
        arity: usize,
        /// The domain.
        domain: String,
        /// Where.
        #[label("not in the domain")]
        span: Span,
    },
    /// An HDDL problem naming a domain other than the one given (IPC files do this).
    #[error("problem `{problem}` says it is for domain `{named}`; checking it against `{domain}`, the domain given")]
    #[diagnostic(
        code(htnc::check::problem_domain_name),
        severity(Warning),
        help("HDDL problems of the IPC sometimes name another domain; correct `(:domain …)` to silence this")
    )]
    ProblemDomainName {
        /// The problem.
        problem: String,
        /// The domain it names.
        named: String,
        /// The domain used.
        domain: String,
        /// The `(:domain …)` name.
        #[label("names `{named}`")]
        span: Span,
    },
}

impl CheckError {
    /// True for diagnostics that do not stop compilation.
    pub fn is_warning(&self) -> bool {
        matches!(
            self,
            CheckError::UndefinedPredicate { .. }
                | CheckError::StatePredicates { .. }
                | CheckError::UndefinedTask { .. }
                | CheckError::ProblemDomainName { .. }
        )
    }
}
