//! Empty decompositions: whether a nullable task decomposes to nothing in a state, as EXPLAIN
//! checks for the children a CAUSES entry leaves out.

use std::ops::ControlFlow;

use crate::ir::{Domain, TaskKind, TaskTemplate};
use crate::logic::{Env, Evaluator, Flow, State, Stop};

/// Nullable tasks nested deeper than this are not followed (a cycle of empty decompositions).
pub const MAX_EMPTY_DEPTH: usize = 64;

/// Whether a task can decompose to nothing in `state`: some method's first applicable branch
/// (if-then-else) has a precondition that holds and only children that are empty too.
pub fn empty(
    domain: &Domain,
    state: &State,
    env: &mut Env,
    task: &TaskTemplate,
    caller: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    if depth > MAX_EMPTY_DEPTH || !matches!(domain.tasks[task.task.index()].kind, TaskKind::Compound(_)) {
        return ControlFlow::Continue(());
    }
    let eval = Evaluator::new(domain, state);
    // A ground task is empty or not: one way suffices, and looking for more would follow every
    // way a recursive task can be empty (exponentially many).
    let ground = task.args.iter().all(|a| matches!(eval.try_value(env, a, caller), Ok(Some(_))));
    if ground {
        let mut found = false;
        let flow = ways_empty(domain, state, env, task, caller, depth, &mut |_| {
            found = true;
            ControlFlow::Break(Stop::Done)
        });
        if let ControlFlow::Break(Stop::Error(e)) = flow {
            return ControlFlow::Break(Stop::Error(e));
        }
        return if found { k(env) } else { ControlFlow::Continue(()) };
    }
    ways_empty(domain, state, env, task, caller, depth, k)
}

/// Each way a compound task can be empty, with the caller's variables bound accordingly.
fn ways_empty(
    domain: &Domain,
    state: &State,
    env: &mut Env,
    task: &TaskTemplate,
    caller: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    let eval = Evaluator::new(domain, state);
    for &m in domain.methods_of(task.task) {
        let method = &domain.methods[m.index()];
        let mark = env.mark();
        let base = env.push_frame(method.vars.len());
        let mut flow = ControlFlow::Continue(());
        let mut head_ok = true;
        for (h, a) in method.head.iter().zip(task.args.iter()) {
            match eval.unify(env, h, base, a, caller) {
                Ok(true) => {}
                Ok(false) => head_ok = false,
                Err(err) => flow = Stop::fail(err),
            }
        }
        if head_ok && flow.is_continue() {
            for branch in &method.branches {
                let mut any = false;
                let children = branch.subtasks.tasks();
                flow = eval.satisfy(env, &branch.pre, base, &mut |env| {
                    any = true;
                    all_empty(domain, state, env, children, base, depth + 1, k)
                });
                if flow.is_break() || any {
                    break;
                }
            }
        }
        env.undo(mark);
        env.pop_frame(base);
        flow?;
    }
    ControlFlow::Continue(())
}

fn all_empty(
    domain: &Domain,
    state: &State,
    env: &mut Env,
    tasks: &[TaskTemplate],
    base: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    match tasks.split_first() {
        None => k(env),
        Some((first, rest)) => empty(domain, state, env, first, base, depth, &mut |env| {
            all_empty(domain, state, env, rest, base, depth, k)
        }),
    }
}
