//! Plans in the IPC 2020 HTN plan format, as pandaPIparser's verifier reads them:
//!
//! ```text
//! ==>
//! ID ACTION ARG…            one line per action, in execution order
//! root ID…                  the problem's tasks
//! ID TASK ARG… -> METHOD ID… one line per compound task, subtasks as they were done
//! <==
//! ```
//!
//! Names are the HDDL names of `ir::names`: an HDDL file's own spelling, so that the
//! case-sensitive verifier accepts them.

use miette::Diagnostic;
use thiserror::Error;

use crate::ir::names::{HddlNames, object_name};
use crate::ir::{Domain, GroundTask, MethodId, Problem, Symbol, Value};
use crate::logic::{Evaluator, State, instance};
use crate::planner::Plan;
use crate::tree::{Intention, Tree};

/// Why a plan cannot be written in the IPC format.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum IpcError {
    /// An argument that is not an object name (a number, a list, a matrix, a pose).
    #[error("`{value}`, an argument of `{task}`, is not an HDDL object name")]
    #[diagnostic(
        code(htnc::output::not_an_object),
        help(
            "the IPC plan format writes only objects named like HDDL names (a letter, then letters, digits, `-`, `_`); use `--format json`"
        )
    )]
    NotAnObject {
        /// The value.
        value: String,
        /// The task it is an argument of.
        task: String,
    },
}

/// Each plan as one `==>` … `<==` block.
pub fn plans(domain: &Domain, problem: &Problem, plans: &[Plan]) -> Result<String, IpcError> {
    let names = HddlNames::of(domain);
    let mut out = String::new();
    for plan in plans {
        out.push_str(&block(domain, problem, &names, plan)?);
    }
    Ok(out)
}

fn block(domain: &Domain, problem: &Problem, names: &HddlNames, plan: &Plan) -> Result<String, IpcError> {
    let mut out = String::from("==>\n");
    for (i, a) in plan.actions.iter().enumerate() {
        out.push_str(&format!("{i} {}\n", task_line(domain, problem, names, a)?));
    }
    let mut next = plan.actions.len();
    let mut lines = Vec::new();
    let mut roots = Vec::new();
    for t in &plan.trees {
        roots.push(node(domain, problem, names, t, &mut next, &mut lines)?);
    }
    out.push_str("root");
    for r in roots {
        out.push_str(&format!(" {r}"));
    }
    out.push('\n');
    for line in lines {
        out.push_str(&line);
    }
    out.push_str("<==\n");
    Ok(out)
}

/// A plan's intention as a ground task (an unknown argument, which plans never have, becomes
/// `_`, which is no object name).
fn ground(i: &Intention) -> GroundTask {
    let unknown = || Value::Sym(Symbol::intern("_"));
    GroundTask { task: i.task, args: i.args.iter().map(|a| a.clone().unwrap_or_else(unknown)).collect() }
}

fn task_line(domain: &Domain, problem: &Problem, names: &HddlNames, t: &GroundTask) -> Result<String, IpcError> {
    let mut line = names.task(t.task).to_string();
    for a in t.args.iter() {
        let Some(name) = object_name(domain, Some(problem), a) else {
            return Err(IpcError::NotAnObject { value: a.to_string(), task: names.task(t.task).to_string() });
        };
        line.push(' ');
        line.push_str(&name);
    }
    Ok(line)
}

/// The id of a tree's root; compound nodes get ids in pre-order after the actions', their lines
/// appended to `lines` (written without recursion: trees may be deep).
fn node(
    domain: &Domain,
    problem: &Problem,
    names: &HddlNames,
    tree: &Tree,
    next: &mut usize,
    lines: &mut Vec<String>,
) -> Result<usize, IpcError> {
    let Tree::Task { .. } = tree else {
        return Ok(tree.start() as usize);
    };
    let root_id = *next;
    let mut stack: Vec<(&Tree, usize)> = vec![(tree, root_id)];
    *next += 1;
    while let Some((t, id)) = stack.pop() {
        let Tree::Task { task, branch, children, .. } = t else { continue };
        let task = ground(task);
        let method = branch_of(domain, &task, branch, children);
        let mut ids = Vec::with_capacity(children.len());
        for child in children {
            match child {
                Tree::Action { at, .. } => ids.push(*at as usize),
                Tree::Task { .. } => {
                    ids.push(*next);
                    stack.push((child, *next));
                    *next += 1;
                }
            }
        }
        let mut line =
            format!("{id} {} -> {}", task_line(domain, problem, names, &task)?, names.branch(method.0, method.1));
        for i in ids {
            line.push_str(&format!(" {i}"));
        }
        line.push('\n');
        lines.push(line);
    }
    Ok(root_id)
}

/// The branch of `task` labelled `label` that these children instantiate (labels of a `.htn`
/// domain need not be unique), else the first so labelled.
fn branch_of(domain: &Domain, task: &GroundTask, label: &str, children: &[Tree]) -> (MethodId, usize) {
    let kids: Vec<GroundTask> = children
        .iter()
        .map(|c| match c {
            Tree::Action { task, .. } | Tree::Task { task, .. } => ground(task),
        })
        .collect();
    let state = State::new(domain);
    let eval = Evaluator::new(domain, &state);
    let mut first = None;
    for &m in domain.methods_of(task.task) {
        let method = &domain.methods[m.index()];
        for (b, branch) in method.branches.iter().enumerate() {
            if domain.branch_label(m, b) != label {
                continue;
            }
            first.get_or_insert((m, b));
            let template = instance::Template {
                vars: method.vars.len(),
                head: &method.head,
                args: &task.args,
                subtasks: &branch.subtasks,
            };
            let kids: Vec<&GroundTask> = kids.iter().collect();
            // Children are listed as they were done: a linearization of the method's order,
            // which for a total order is that order.
            if let Ok(Some(_)) = instance::assign(&eval, template, &kids, true) {
                return (m, b);
            }
        }
    }
    first.unwrap_or((MethodId(0), 0))
}
