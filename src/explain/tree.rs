//! Covering trees: a node's first derivation followed down to the observations, with the
//! empty decompositions of elided nullable children put back where they stand.

use std::ops::ControlFlow;

use super::Observations;
use super::table::{MAX_EMPTY_DEPTH, NodeId, Table};
use crate::causes::Causes;
use crate::ir::{Domain, TaskKind};
use crate::logic::{Env, Evaluator, State, Stop};
use crate::tree::{Intention, Tree};

/// The covering tree of a node.
pub fn tree(domain: &Domain, causes: &Causes, obs: &Observations, table: &Table, node: NodeId) -> Tree {
    let n = table.node(node);
    let Some(d) = n.derivations.first() else {
        return Tree::Action { task: n.intention.clone(), at: n.start };
    };
    let entry = &causes.entries[d.entry as usize];
    let mut children = Vec::with_capacity(d.children.len() + d.empty.len());
    let mut elided = entry.elided.iter().zip(d.empty.iter()).peekable();
    for i in 0..=d.children.len() {
        let at = d.children.get(i).map_or(n.end, |&c| table.node(c).start);
        while let Some(((_, template), args)) = elided.next_if(|((before, _), _)| *before == i) {
            let task = Intention { task: template.task, args: args.clone() };
            children.push(empty_tree(domain, &obs.states[at as usize], task, at, 0));
        }
        if let Some(&c) = d.children.get(i) {
            children.push(tree(domain, causes, obs, table, c));
        }
    }
    Tree::Task {
        task: n.intention.clone(),
        branch: domain.branch_label(entry.method, entry.branch),
        start: n.start,
        end: n.end,
        children,
    }
}

/// The empty decomposition of a nullable task in a state: the first method whose first
/// applicable branch (if-then-else) has only empty children.
fn empty_tree(domain: &Domain, state: &State, task: Intention, at: u32, depth: usize) -> Tree {
    let found = find_empty(domain, state, &task, at, depth);
    let (branch, children) = found.unwrap_or_else(|| ("(empty)".to_string(), Vec::new()));
    Tree::Task { task, branch, start: at, end: at, children }
}

fn find_empty(domain: &Domain, state: &State, task: &Intention, at: u32, depth: usize) -> Option<(String, Vec<Tree>)> {
    if depth > MAX_EMPTY_DEPTH {
        return None;
    }
    if !matches!(domain.tasks[task.task.index()].kind, TaskKind::Compound(_)) {
        return None;
    }
    let eval = Evaluator::new(domain, state);
    for &m in domain.methods_of(task.task) {
        let method = &domain.methods[m.index()];
        let mut env = Env::new();
        let base = env.push_frame(method.vars.len());
        let head_ok = method.head.iter().zip(task.args.iter()).all(|(t, a)| match a {
            Some(v) => eval.unify_with(&mut env, t, base, v).unwrap_or(false),
            None => true,
        });
        if !head_ok {
            continue;
        }
        for (b, branch) in method.branches.iter().enumerate() {
            let templates = branch.subtasks.templates();
            let mut any = false;
            let mut result = None;
            let _ = eval.satisfy(&mut env, &branch.pre, base, &mut |env| {
                any = true;
                let kids: Vec<Intention> = templates
                    .iter()
                    .map(|t| Intention {
                        task: t.task,
                        args: t.args.iter().map(|a| eval.try_value(env, a, base).ok().flatten()).collect(),
                    })
                    .collect();
                let trees: Option<Vec<Tree>> = kids
                    .into_iter()
                    .map(|k| {
                        find_empty(domain, state, &k, at, depth + 1).map(|(branch, children)| Tree::Task {
                            task: k,
                            branch,
                            start: at,
                            end: at,
                            children,
                        })
                    })
                    .collect();
                match trees {
                    Some(trees) => {
                        result = Some((domain.branch_label(m, b), trees));
                        ControlFlow::Break(Stop::Done)
                    }
                    None => ControlFlow::Continue(()),
                }
            });
            if result.is_some() {
                return result;
            }
            if any {
                break;
            }
        }
    }
    None
}
