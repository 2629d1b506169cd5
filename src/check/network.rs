//! Task networks: SHOP2's nested `(:ordered …)` / `(:unordered …)` lists become subtasks in
//! declaration order and the ordering constraints the nesting states; HDDL's `:ordering`
//! constraints are taken as they are, and must not contradict each other.

use super::CheckError;
use crate::ir::{Network, TaskTemplate};
use crate::syntax::ast;

/// Lowers a network, each task with `task` (which reports its own errors); `Ok(None)` if any
/// task could not be lowered, an error if its ordering constraints form a cycle.
pub fn lower(
    net: &ast::Network,
    task: &mut dyn FnMut(&ast::Atom) -> Option<TaskTemplate>,
) -> Result<Option<Network>, CheckError> {
    if let ast::Network::Partial { tasks, before, .. } = net {
        let tasks: Vec<Option<TaskTemplate>> = tasks.iter().map(&mut *task).collect();
        let Some(tasks) = tasks.into_iter().collect::<Option<Vec<_>>>() else { return Ok(None) };
        let pairs: Vec<(usize, usize)> = before.iter().map(|&(a, b, _)| (a, b)).collect();
        return match Network::new(tasks, &pairs) {
            Ok(n) => Ok(Some(n)),
            Err(cycle) => {
                let on = |&&(a, b, _): &&(usize, usize, _)| a == cycle.task || b == cycle.task;
                let span = before.iter().find(on).map_or(net_span(net), |&(_, _, s)| s);
                Err(CheckError::OrderingCycle { span })
            }
        };
    }
    let mut tasks = Vec::new();
    let mut constraints = Vec::new();
    collect(net, task, &mut tasks, &mut constraints);
    let Some(tasks) = tasks.into_iter().collect::<Option<Vec<TaskTemplate>>>() else { return Ok(None) };
    // Members of an ordered list come after the ones before them: every constraint points
    // forward in declaration order.
    Ok(Some(Network::forward(tasks, &constraints)))
}

fn net_span(net: &ast::Network) -> crate::source::Span {
    match net {
        ast::Network::Task(a) => a.span,
        ast::Network::Ordered(_, s) | ast::Network::Unordered(_, s) | ast::Network::Partial { span: s, .. } => *s,
    }
}

/// Adds the network's tasks; returns the indices of its first and its last tasks (those no
/// task of the network precedes, and those no task of it follows).
fn collect(
    net: &ast::Network,
    task: &mut dyn FnMut(&ast::Atom) -> Option<TaskTemplate>,
    tasks: &mut Vec<Option<TaskTemplate>>,
    constraints: &mut Vec<(usize, usize)>,
) -> (Vec<usize>, Vec<usize>) {
    match net {
        ast::Network::Task(atom) => {
            tasks.push(task(atom));
            (vec![tasks.len() - 1], vec![tasks.len() - 1])
        }
        ast::Network::Ordered(items, _) => {
            let (mut first, mut last): (Vec<usize>, Vec<usize>) = (Vec::new(), Vec::new());
            for item in items {
                let (f, l) = collect(item, task, tasks, constraints);
                if f.is_empty() {
                    continue;
                }
                constraints.extend(last.iter().flat_map(|&a| f.iter().map(move |&b| (a, b))));
                if first.is_empty() {
                    first = f;
                }
                last = l;
            }
            (first, last)
        }
        ast::Network::Partial { tasks: members, before, .. } => {
            // Only at the top of a network (HDDL does not nest them): read as written.
            let start = tasks.len();
            tasks.extend(members.iter().map(&mut *task));
            constraints.extend(before.iter().map(|&(a, b, _)| (start + a, start + b)));
            let all: Vec<usize> = (start..tasks.len()).collect();
            (all.clone(), all)
        }
        ast::Network::Unordered(items, _) => {
            let (mut first, mut last) = (Vec::new(), Vec::new());
            for item in items {
                let (f, l) = collect(item, task, tasks, constraints);
                first.extend(f);
                last.extend(l);
            }
            (first, last)
        }
    }
}
