//! Method instances: one binding of a method's variables that makes its head the decomposed
//! task and its subtask templates the given children. Plans in the IPC format list children in
//! the method's order, and a verifier checks that an instance exists.

use super::{Env, EvalError, Evaluator};
use crate::ir::{GroundTask, Network, Term, Value};

/// What a decomposition instantiates: a method's head with the task's arguments and its
/// subtasks, or a problem's network (no head; variables of its parameters).
#[derive(Clone, Copy)]
pub struct Template<'a> {
    /// Variables of the frame.
    pub vars: usize,
    /// The head's terms…
    pub head: &'a [Term],
    /// …and the values they must take.
    pub args: &'a [Value],
    /// The subtasks.
    pub subtasks: &'a Network,
}

/// Unifies, in the frame at `base` (opened for the template's variables, nothing bound yet),
/// the head with its arguments and each subtask with the child at the same position.
pub fn bind(
    eval: &Evaluator<'_>,
    env: &mut Env,
    template: Template<'_>,
    children: &[&GroundTask],
    base: usize,
) -> Result<bool, EvalError> {
    let subtasks = template.subtasks;
    if subtasks.tasks().len() != children.len() || template.head.len() != template.args.len() {
        return Ok(false);
    }
    for (t, v) in template.head.iter().zip(template.args) {
        if !eval.unify_with(env, t, base, v)? {
            return Ok(false);
        }
    }
    for (template, child) in subtasks.tasks().iter().zip(children) {
        if template.task != child.task || template.args.len() != child.args.len() {
            return Ok(false);
        }
        for (t, v) in template.args.iter().zip(child.args.iter()) {
            if !eval.unify_with(env, t, base, v)? {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

/// The child of each subtask template: an assignment under one binding of the template's
/// variables; with `in_order` (children listed as they were done), one in which every
/// template's predecessors in the network come before it. `None` when there is none.
pub fn assign(
    eval: &Evaluator<'_>,
    template: Template<'_>,
    children: &[&GroundTask],
    in_order: bool,
) -> Result<Option<Vec<usize>>, EvalError> {
    let subtasks = template.subtasks;
    let n = subtasks.tasks().len();
    if n != children.len() || template.head.len() != template.args.len() {
        return Ok(None);
    }
    let mut env = Env::new();
    let base = env.push_frame(template.vars);
    for (t, v) in template.head.iter().zip(template.args) {
        if !eval.unify_with(&mut env, t, base, v)? {
            return Ok(None);
        }
    }
    let mut preds = vec![Vec::new(); n];
    for &(a, b) in subtasks.edges() {
        preds[b as usize].push(a as usize);
    }
    // template_of[i]: the template child i makes; each choice point keeps the undo mark.
    let mut template_of: Vec<usize> = Vec::with_capacity(n);
    let mut marks = Vec::with_capacity(n);
    let mut next_try = 0;
    let mut used = vec![false; n];
    loop {
        let i = template_of.len();
        if i == n {
            let mut child_of = vec![0; n];
            for (child, &t) in template_of.iter().enumerate() {
                child_of[t] = child;
            }
            return Ok(Some(child_of));
        }
        let mut chosen = None;
        for j in next_try..n {
            if used[j] || in_order && !preds[j].iter().all(|&p| used[p]) {
                continue;
            }
            let template = &subtasks.tasks()[j];
            let child = children[i];
            if template.task != child.task || template.args.len() != child.args.len() {
                continue;
            }
            let mark = env.mark();
            let mut ok = true;
            for (t, v) in template.args.iter().zip(child.args.iter()) {
                if !eval.unify_with(&mut env, t, base, v)? {
                    ok = false;
                    break;
                }
            }
            if ok {
                chosen = Some((j, mark));
                break;
            }
            env.undo(mark);
        }
        match chosen {
            Some((j, mark)) => {
                used[j] = true;
                template_of.push(j);
                marks.push(mark);
                next_try = 0;
            }
            None => {
                // Backtrack: the previous child tries its next template.
                let (Some(j), Some(mark)) = (template_of.pop(), marks.pop()) else { return Ok(None) };
                env.undo(mark);
                used[j] = false;
                next_try = j + 1;
            }
        }
    }
}
