//! The checked intermediate form: a domain as flat tables indexed by ids.
//!
//! This is also the planner table: per task, its methods and branches in declaration order
//! with compiled preconditions and subtask templates; per primitive, its operator. Spans stay
//! on items for diagnostics only; nothing here refers to the AST.

pub mod names;
mod network;
pub mod print;
mod symbol;
mod value;
mod walk;

use std::sync::Arc;

use rustc_hash::FxHashMap;

pub use network::{Cycle, Network, Precedence, Shape};
pub use symbol::{Symbol, SymbolName, SymbolScope};
pub use value::{JsonValueError, Value};

use crate::hooks::Hook;
use crate::source::{Language, Span};

macro_rules! id {
    ($(#[$doc:meta] $name:ident),*) => {$(
        #[$doc]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub struct $name(pub u32);
        impl $name {
            /// The index into its table.
            pub fn index(self) -> usize { self.0 as usize }
        }
    )*};
}

id!(
    /// A task (primitive or compound) of a domain.
    TaskId,
    /// A predicate (name and arity) of a domain.
    PredId,
    /// An operator of a domain.
    OperatorId,
    /// A method of a domain.
    MethodId,
    /// An axiom of a domain.
    AxiomId,
    /// A hook used by a domain.
    HookId
);

/// A variable slot in the frame of one operator, method or axiom.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct VarId(pub u16);

/// The variables of one clause (operator, method or axiom), by slot.
#[derive(Clone, Debug, Default)]
pub struct Vars {
    /// Each slot's name (without `?`).
    pub names: Vec<Symbol>,
    /// Where each was first written.
    pub spans: Vec<Span>,
}

impl Vars {
    /// Number of slots.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when there are no variables.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// `?_x` variables are ignorable: SHOP's marker for "deliberately unconstrained".
    pub fn is_ignorable(&self, v: VarId) -> bool {
        self.names[v.0 as usize].as_str().starts_with('_')
    }
}

/// A compiled term.
#[derive(Clone, Debug)]
pub enum Term {
    /// A variable of the enclosing clause.
    Var(VarId),
    /// A constant.
    Const(Value),
    /// A hook computing a value from ground arguments.
    Call(Box<HookCall>),
}

/// A call of a registered hook.
#[derive(Clone, Debug)]
pub struct HookCall {
    /// Which hook.
    pub hook: HookId,
    /// Arguments.
    pub args: Box<[Term]>,
    /// The call site.
    pub span: Span,
}

/// A logical atom `(pred term …)`.
#[derive(Clone, Debug)]
pub struct Atom {
    /// Predicate.
    pub pred: PredId,
    /// Arguments.
    pub args: Box<[Term]>,
    /// Where it was written.
    pub span: Span,
}

/// A compiled condition.
#[derive(Clone, Debug)]
pub enum Cond {
    /// All of these, left to right (empty: true).
    And(Box<[Cond]>),
    /// Any of these, tried left to right.
    Or(Box<[Cond]>),
    /// Negation as failure.
    Not(Box<Cond>),
    /// Every binding of the first satisfies the second (`imply` is lowered to `or`/`not`).
    Forall(Box<Cond>, Box<Cond>),
    /// A fact or axiom-derived atom.
    Atom(Atom),
    /// Unification of two terms.
    Equal(Term, Term),
    /// Binds (or checks) a variable to a computed value.
    Assign(VarId, Term, Span),
    /// A hook test.
    Test(HookCall),
    /// Whether a variable has a value.
    Bound(VarId),
}

/// A task with argument terms, as written in a subtask list or a problem.
#[derive(Clone, Debug)]
pub struct TaskTemplate {
    /// Which task.
    pub task: TaskId,
    /// Arguments.
    pub args: Box<[Term]>,
    /// Where it was written.
    pub span: Span,
}

/// What kind of task a task is.
#[derive(Clone, Debug)]
pub enum TaskKind {
    /// Carried out by an operator.
    Primitive(OperatorId),
    /// Decomposed by methods, tried in declaration order.
    Compound(Vec<MethodId>),
}

/// A task name with its arity and how it is accomplished.
#[derive(Clone, Debug)]
pub struct Task {
    /// The name (`!`-prefixed for primitives).
    pub name: Symbol,
    /// Number of parameters.
    pub arity: usize,
    /// Operator or methods.
    pub kind: TaskKind,
    /// Where it was first defined.
    pub span: Span,
}

/// A predicate: a name at one arity.
#[derive(Clone, Debug)]
pub struct Predicate {
    /// Name.
    pub name: Symbol,
    /// Arity.
    pub arity: usize,
}

/// An operator.
#[derive(Clone, Debug)]
pub struct Operator {
    /// The primitive task.
    pub task: TaskId,
    /// Head parameters.
    pub head: Box<[Term]>,
    /// Variables.
    pub vars: Vars,
    /// Precondition; its first satisfier is used, as in SHOP.
    pub pre: Cond,
    /// Deleted first…
    pub delete: Box<[Atom]>,
    /// …then added.
    pub add: Box<[Atom]>,
    /// Cost.
    pub cost: Term,
    /// The whole form.
    pub span: Span,
}

/// A method.
#[derive(Clone, Debug)]
pub struct Method {
    /// The compound task.
    pub task: TaskId,
    /// Head parameters.
    pub head: Box<[Term]>,
    /// Variables.
    pub vars: Vars,
    /// Branches: branch k applies only where branches 1…k-1 do not.
    pub branches: Vec<Branch>,
    /// The whole form.
    pub span: Span,
}

/// One branch of a method.
#[derive(Clone, Debug)]
pub struct Branch {
    /// Label as written, if any.
    pub label: Option<Symbol>,
    /// Precondition.
    pub pre: Cond,
    /// Subtasks.
    pub subtasks: Network,
    /// Where it was written.
    pub span: Span,
}

/// An axiom.
#[derive(Clone, Debug)]
pub struct Axiom {
    /// The predicate it proves.
    pub pred: PredId,
    /// Head arguments.
    pub head: Box<[Term]>,
    /// Variables.
    pub vars: Vars,
    /// Tails with the if-then-else reading.
    pub branches: Vec<(Option<Symbol>, Cond)>,
    /// The whole form.
    pub span: Span,
}

/// HDDL's types: each type's ancestors, and the domain's typed constants. Objects of a type
/// satisfy `(:type OBJECT T)` for T and each ancestor (`source::TYPE_PREDICATE`).
#[derive(Clone, Debug, Default)]
pub struct Types {
    /// Per declared type (and `object`): itself and its ancestors, nearest first.
    pub ancestors: FxHashMap<Symbol, Box<[Symbol]>>,
    /// The domain's constants with their types, in declaration order.
    pub constants: Vec<(Symbol, Symbol)>,
}

impl Types {
    /// Whether the domain declares types (it was read from HDDL).
    pub fn is_empty(&self) -> bool {
        self.ancestors.is_empty()
    }
}

/// How a case-preserving file spells names whose canonical form is lower case (only those
/// that differ): plans in the IPC format use these spellings.
#[derive(Clone, Debug, Default)]
pub struct Spelling {
    /// Task names.
    pub tasks: FxHashMap<Symbol, Arc<str>>,
    /// Method (branch label) names.
    pub methods: FxHashMap<Symbol, Arc<str>>,
    /// Objects and constants.
    pub objects: FxHashMap<Symbol, Arc<str>>,
}

/// A condition with variables of its own: a problem's goal, or what its parameters satisfy.
#[derive(Clone, Debug)]
pub struct Clause {
    /// Its variables.
    pub vars: Vars,
    /// The condition.
    pub cond: Cond,
}

/// A checked domain: the planner table and everything the backends need.
#[derive(Clone, Debug)]
pub struct Domain {
    /// Its name.
    pub name: Symbol,
    /// The language of its file.
    pub language: Language,
    /// HDDL's types (empty for other languages).
    pub types: Types,
    /// The file's spelling of names.
    pub spelling: Spelling,
    /// Tasks by id.
    pub tasks: Vec<Task>,
    /// Predicates by id.
    pub predicates: Vec<Predicate>,
    /// Operators by id.
    pub operators: Vec<Operator>,
    /// Methods by id, in declaration order.
    pub methods: Vec<Method>,
    /// Axioms by id, in declaration order.
    pub axioms: Vec<Axiom>,
    /// Per predicate, its axioms in declaration order.
    pub axioms_of: Vec<Vec<AxiomId>>,
    /// Hooks the domain calls, by id.
    pub hooks: Vec<Arc<Hook>>,
    /// Tasks by name.
    pub task_index: FxHashMap<Symbol, TaskId>,
    /// Predicates by name and arity.
    pub pred_index: FxHashMap<(Symbol, usize), PredId>,
}

impl Domain {
    /// The task of this name, if any.
    pub fn task(&self, name: Symbol) -> Option<TaskId> {
        self.task_index.get(&name).copied()
    }

    /// The predicate of this name and arity, if the domain mentions it.
    pub fn predicate(&self, name: Symbol, arity: usize) -> Option<PredId> {
        self.pred_index.get(&(name, arity)).copied()
    }

    /// The methods of a compound task (empty for a primitive).
    pub fn methods_of(&self, task: TaskId) -> &[MethodId] {
        match &self.tasks[task.index()].kind {
            TaskKind::Compound(ms) => ms,
            TaskKind::Primitive(_) => &[],
        }
    }

    /// How the domain's file spells a task's name.
    pub fn task_spelling(&self, task: TaskId) -> std::borrow::Cow<'_, str> {
        let name = self.tasks[task.index()].name;
        self.spelling.tasks.get(&name).map_or_else(|| name.as_str().into_cow(), |s| (**s).into())
    }

    /// A branch's label, or `NAME-M.B` (1-based) when the source gives none.
    pub fn branch_label(&self, method: MethodId, branch: usize) -> String {
        let m = &self.methods[method.index()];
        match m.branches[branch].label {
            Some(l) => l.as_str().to_string(),
            None => {
                let task = &self.tasks[m.task.index()];
                let nth = self.methods_of(m.task).iter().position(|&x| x == method).unwrap_or(0);
                format!("{}-{}.{}", task.name.as_str(), nth + 1, branch + 1)
            }
        }
    }
}

/// A ground fact.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Fact {
    /// Predicate name.
    pub pred: Symbol,
    /// Arguments.
    pub args: Box<[Value]>,
}

/// A ground task `(name value …)`.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct GroundTask {
    /// Which task.
    pub task: TaskId,
    /// Arguments.
    pub args: Box<[Value]>,
}

/// A checked problem: an initial state and the tasks to accomplish.
#[derive(Clone, Debug)]
pub struct Problem {
    /// Its name.
    pub name: Symbol,
    /// The initial state, in order (for HDDL, the objects' types first).
    pub facts: Vec<Fact>,
    /// The task network: its terms are constants, or variables of `bindings`.
    pub tasks: Network,
    /// HDDL `:htn :parameters`: the variables of the network and what they satisfy in the
    /// initial state (any satisfier will do).
    pub bindings: Option<Clause>,
    /// HDDL `:goal`: what must hold after the plan.
    pub goal: Option<Clause>,
    /// The file's spelling of its objects.
    pub spelling: FxHashMap<Symbol, Arc<str>>,
}

impl Problem {
    /// A problem of an initial state and a ground network, with no goal.
    pub fn new(name: Symbol, facts: Vec<Fact>, tasks: Network) -> Problem {
        Problem { name, facts, tasks, bindings: None, goal: None, spelling: FxHashMap::default() }
    }
}
