//! The abstract syntax tree of `.htn`, SHOP2 and HDDL files: names are still text, every node
//! has a span.

use smol_str::SmolStr;

use crate::source::{Language, Span};

/// A parsed file: any number of domains and problems.
#[derive(Clone, Debug, Default)]
pub struct File {
    /// `(defdomain …)` forms, in file order.
    pub domains: Vec<Domain>,
    /// `(defproblem …)` forms, in file order.
    pub problems: Vec<Problem>,
}

/// A name with the span where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Name {
    /// Canonical text (inline up to 23 bytes: most names are short, and a file has thousands).
    pub text: SmolStr,
    /// Where.
    pub span: Span,
}

/// `(defdomain NAME (ITEM …))`.
#[derive(Clone, Debug)]
pub struct Domain {
    /// The domain's name.
    pub name: Name,
    /// Its operators, methods and axioms that could be read, in declaration order.
    pub items: Vec<Item>,
    /// How many item forms were written (some may not have been readable).
    pub written_items: usize,
    /// The whole form.
    pub span: Span,
    /// The language it was written in.
    pub language: Language,
    /// What an HDDL domain declares besides its items.
    pub declarations: Declarations,
    /// Names whose spelling differs from their canonical form.
    pub spellings: Spellings,
}

/// `NAME - TYPE`: an HDDL constant, object or parameter with its type.
#[derive(Clone, Debug, PartialEq)]
pub struct Typed {
    /// The name (for a parameter, the variable's name without `?`).
    pub name: Name,
    /// Its type (`object` when none is written).
    pub ty: Name,
}

/// What an HDDL domain declares besides its actions and methods.
#[derive(Clone, Debug, Default)]
pub struct Declarations {
    /// `(:types CHILD … - PARENT …)`: each type with a parent it is declared under.
    pub types: Vec<Typed>,
    /// `(:constants …)`.
    pub constants: Vec<Typed>,
    /// `(:predicates …)`, with their parameters.
    pub predicates: Vec<Atom>,
    /// `(:task NAME :parameters …)`: compound tasks (which may have no method).
    pub tasks: Vec<Atom>,
}

/// How a case-preserving file (HDDL) spells names whose canonical form is lower case: plans in
/// the IPC format must use the file's spelling. Each entry is (canonical, as written).
#[derive(Clone, Debug, Default)]
pub struct Spellings {
    /// Task names.
    pub tasks: Vec<(String, String)>,
    /// Method names.
    pub methods: Vec<(String, String)>,
    /// Objects and constants.
    pub objects: Vec<(String, String)>,
}

/// One item of a domain.
#[derive(Clone, Debug)]
pub enum Item {
    /// `(:operator …)`.
    Operator(Box<Operator>),
    /// `(:method …)`.
    Method(Box<Method>),
    /// `(:- …)`.
    Axiom(Box<Axiom>),
}

/// A term: an argument of a task, literal or hook call.
#[derive(Clone, Debug, PartialEq)]
pub enum Term {
    /// `?x` (canonical name without `?`).
    Var(Name),
    /// A symbol or string.
    Symbol(Name),
    /// An integer.
    Int(i64, Span),
    /// A float.
    Float(f64, Span),
    /// `(f ARG …)` or `(call f ARG …)`: a hook computing a value.
    Call(Call),
}

/// A call of a hook by name.
#[derive(Clone, Debug, PartialEq)]
pub struct Call {
    /// The hook's name.
    pub hook: Name,
    /// Its arguments.
    pub args: Vec<Term>,
    /// The whole call.
    pub span: Span,
}

impl Term {
    /// Where the term was written.
    pub fn span(&self) -> Span {
        match self {
            Term::Var(n) | Term::Symbol(n) => n.span,
            Term::Int(_, s) | Term::Float(_, s) => *s,
            Term::Call(c) => c.span,
        }
    }
}

/// `(name ARG …)`: a task, a logical atom, or a fact.
#[derive(Clone, Debug, PartialEq)]
pub struct Atom {
    /// The task or predicate name (`!`-prefixed for primitive tasks).
    pub name: Name,
    /// Arguments.
    pub args: Vec<Term>,
    /// The whole form.
    pub span: Span,
}

/// A logical condition: a precondition, an axiom tail.
#[derive(Clone, Debug, PartialEq)]
pub enum Cond {
    /// A conjunction list `(L …)` or `(and L …)`; empty is true.
    And(Vec<Cond>, Span),
    /// `(or L …)`.
    Or(Vec<Cond>, Span),
    /// `(not L)`.
    Not(Box<Cond>, Span),
    /// `(imply A B)`.
    Imply(Box<Cond>, Box<Cond>, Span),
    /// `(forall (?v …) A B)`: B holds for every binding that satisfies A.
    Forall(Vec<Name>, Box<Cond>, Box<Cond>, Span),
    /// `(equal A B)` or `(= A B)`.
    Equal(Term, Term, Span),
    /// `(assign ?v TERM)`.
    Assign(Name, Term, Span),
    /// `(bound ?v)`: `?v` has a value here (an htnc extension: lets one axiom accept a given
    /// value when explaining and compute one when planning).
    Bound(Name, Span),
    /// `(call f ARG …)`: a hook test.
    Call(Call),
    /// `(pred ARG …)`; a hook test when `pred` names a registered hook.
    Atom(Atom),
}

impl Cond {
    /// Where the condition was written.
    pub fn span(&self) -> Span {
        match self {
            Cond::And(_, s)
            | Cond::Or(_, s)
            | Cond::Not(_, s)
            | Cond::Imply(_, _, s)
            | Cond::Forall(_, _, _, s)
            | Cond::Equal(_, _, s)
            | Cond::Assign(_, _, s)
            | Cond::Bound(_, s) => *s,
            Cond::Call(c) => c.span,
            Cond::Atom(a) => a.span,
        }
    }
}

/// An ordered or unordered task network.
#[derive(Clone, Debug, PartialEq)]
pub enum Network {
    /// One task.
    Task(Atom),
    /// A list or `(:ordered …)`: left to right.
    Ordered(Vec<Network>, Span),
    /// `(:unordered …)`: any order, without interleaving the members' subtrees.
    Unordered(Vec<Network>, Span),
    /// HDDL's `:subtasks` with `:ordering`: tasks and "before" constraints between their
    /// indices, any partial order.
    Partial {
        /// The subtasks, in declaration order.
        tasks: Vec<Atom>,
        /// `(before, after)` index pairs, each with the span of its constraint.
        before: Vec<(usize, usize, Span)>,
        /// The whole network.
        span: Span,
    },
}

/// `(:operator (!name ?p …) PRE DELETE ADD [COST])`.
#[derive(Clone, Debug)]
pub struct Operator {
    /// The primitive task it implements.
    pub head: Atom,
    /// Precondition.
    pub pre: Cond,
    /// Delete list.
    pub delete: Vec<Atom>,
    /// Add list.
    pub add: Vec<Atom>,
    /// Optional cost (default 1).
    pub cost: Option<Term>,
    /// The whole form.
    pub span: Span,
}

/// `(:method (name ?p …) [LABEL] PRE SUBTASKS …)`.
#[derive(Clone, Debug)]
pub struct Method {
    /// The compound task it decomposes.
    pub head: Atom,
    /// Branches with SHOP's if-then-else reading.
    pub branches: Vec<Branch>,
    /// The whole form.
    pub span: Span,
}

/// One branch of a method.
#[derive(Clone, Debug)]
pub struct Branch {
    /// The label, if written.
    pub label: Option<Name>,
    /// Precondition.
    pub pre: Cond,
    /// Subtasks.
    pub subtasks: Network,
    /// From label (or precondition) to subtasks.
    pub span: Span,
}

/// `(:- (head ?x …) [LABEL] TAIL …)`.
#[derive(Clone, Debug)]
pub struct Axiom {
    /// The atom it proves.
    pub head: Atom,
    /// Tails with the if-then-else reading.
    pub branches: Vec<AxiomBranch>,
    /// The whole form.
    pub span: Span,
}

/// One tail of an axiom.
#[derive(Clone, Debug)]
pub struct AxiomBranch {
    /// The label, if written.
    pub label: Option<Name>,
    /// The condition.
    pub tail: Cond,
}

/// `(defproblem NAME DOMAIN (FACT …) (TASK …))`.
#[derive(Clone, Debug)]
pub struct Problem {
    /// The problem's name.
    pub name: Name,
    /// The domain it is for.
    pub domain: Name,
    /// The initial state, in order.
    pub facts: Vec<Atom>,
    /// The tasks to accomplish.
    pub tasks: Network,
    /// The whole form.
    pub span: Span,
    /// The language it was written in.
    pub language: Language,
    /// HDDL `:objects`, each with its type.
    pub objects: Vec<Typed>,
    /// HDDL `:htn :parameters`: variables of the initial network, bound by `bindings`.
    pub params: Vec<Name>,
    /// What the parameters must satisfy (their types and the `:constraints`).
    pub bindings: Option<Cond>,
    /// HDDL `:goal`: a condition that must hold after the plan.
    pub goal: Option<Cond>,
    /// Names whose spelling differs from their canonical form.
    pub spellings: Spellings,
}
