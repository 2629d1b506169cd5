//! Plan verification: is a plan with its hierarchy a solution of a problem?
//!
//! A plan (in the IPC 2020 format, or htnc's JSON) is valid when every line names a task of
//! the domain with objects of the problem; the lines form one tree per task of the problem's
//! network (each task decomposed once, no orphans, no cycles); every decomposition is an
//! instance of the method it names, whose precondition holds in a state before its first
//! action (for an empty decomposition, a state between its neighbours' actions) and, for
//! SHOP's if-then-else, whose earlier branches do not; the actions are applicable in turn;
//! every ordering constraint of a method and of the problem's network orders the actions of
//! the subtasks it relates; and the goal holds at the end.

mod check;
mod read;
mod replay;

pub use check::verify;
pub use read::{Unreadable, plans};

use crate::ir::Value;

/// One line of a plan: an action, or a task decomposed by a method.
#[derive(Clone, Debug)]
pub struct Line {
    /// The plan's id of this task.
    pub id: usize,
    /// The task's name, as written.
    pub name: String,
    /// Its arguments.
    pub args: Vec<Arg>,
    /// Where (1-based line of the plan file).
    pub line: usize,
    /// For a compound task: how it is decomposed.
    pub decomposition: Option<Decomposition>,
}

/// An argument as the plan gives it.
#[derive(Clone, Debug)]
pub enum Arg {
    /// A name as written (the IPC format).
    Text(String),
    /// A value (JSON plans).
    Value(Value),
}

/// How a compound task is decomposed.
#[derive(Clone, Debug)]
pub struct Decomposition {
    /// The method's name.
    pub method: String,
    /// The subtasks' ids.
    pub subtasks: Vec<usize>,
    /// Whether the subtasks are listed in the method's order (the IPC format) rather than in
    /// the order they were done (htnc's JSON trees).
    pub in_method_order: bool,
}

/// One plan of a file.
#[derive(Clone, Debug)]
pub struct Hierarchy {
    /// Every task line.
    pub lines: Vec<Line>,
    /// The actions (indices into `lines`), in execution order.
    pub actions: Vec<usize>,
    /// The ids of the problem's tasks, and the line that lists them.
    pub roots: Option<(Vec<usize>, usize)>,
    /// Where the plan starts.
    pub start: usize,
    /// Whether names must be spelled as the domain's file spells them (the IPC format is
    /// case-sensitive).
    pub strict: bool,
    /// Lines that could not be read.
    pub violations: Vec<Violation>,
}

impl Hierarchy {
    fn new(start: usize, strict: bool) -> Hierarchy {
        Hierarchy { lines: Vec::new(), actions: Vec::new(), roots: None, start, strict, violations: Vec::new() }
    }
}

/// A condition of validity the plan breaks.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize)]
pub struct Violation {
    /// The line of the plan it concerns.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}
