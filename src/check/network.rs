//! Task networks: SHOP2's nested `(:ordered …)` / `(:unordered …)` lists become subtasks in
//! declaration order and the ordering constraints the nesting states.

use crate::ir::{Network, TaskTemplate};
use crate::syntax::ast;

/// Lowers a network, each task with `task` (which reports its own errors); `None` if any
/// task could not be lowered.
pub fn lower(net: &ast::Network, task: &mut dyn FnMut(&ast::Atom) -> Option<TaskTemplate>) -> Option<Network> {
    let mut tasks = Vec::new();
    let mut constraints = Vec::new();
    collect(net, task, &mut tasks, &mut constraints);
    let tasks: Vec<TaskTemplate> = tasks.into_iter().collect::<Option<_>>()?;
    // Members of an ordered list come after the ones before them: every constraint points
    // forward in declaration order.
    Some(Network::forward(tasks, &constraints))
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
