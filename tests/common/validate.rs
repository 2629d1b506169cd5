//! An independent check of covering trees: each parent's branch must apply in the state before
//! its first child (with SHOP's if-then-else) and produce exactly its children.

use htnc::CompiledDomain;
use htnc::explain::{Intention, Observations, Tree};
use htnc::ir::{Term, Value};
use htnc::logic::{Env, Evaluator};

/// Panics with a description of the first invalid node.
pub fn validate(d: &CompiledDomain, obs: &Observations, tree: &Tree) {
    match tree {
        Tree::Action { task, at } => {
            let w = &obs.actions[*at as usize];
            assert_eq!(task.task, w.task, "leaf {at} is not the observed action");
            assert!(task.args.iter().zip(w.args.iter()).all(|(a, b)| a.as_ref() == Some(b)), "leaf {at} arguments");
        }
        Tree::Task { task, branch, start, end, children } => {
            let mut pos = *start;
            for c in children {
                let (s, e) = span(c);
                assert_eq!(s, pos, "children of {branch} are not contiguous");
                pos = e;
            }
            assert_eq!(pos, *end, "children of {branch} do not end at the parent's end");
            assert!(
                applies(d, obs, task, branch, *start, children),
                "branch {branch} does not produce these children at {start}"
            );
            children.iter().for_each(|c| validate(d, obs, c));
        }
    }
}

fn span(t: &Tree) -> (u32, u32) {
    match t {
        Tree::Action { at, .. } => (*at, at + 1),
        Tree::Task { start, end, .. } => (*start, *end),
    }
}

fn intention(t: &Tree) -> &Intention {
    match t {
        Tree::Action { task, .. } | Tree::Task { task, .. } => task,
    }
}

fn applies(
    d: &CompiledDomain,
    obs: &Observations,
    task: &Intention,
    label: &str,
    start: u32,
    children: &[Tree],
) -> bool {
    let domain = &d.domain;
    let eval = Evaluator::new(domain, &obs.states[start as usize]);
    for &m in domain.methods_of(task.task) {
        let method = &domain.methods[m.index()];
        for (b, branch) in method.branches.iter().enumerate() {
            if domain.branch_label(m, b) != label {
                continue;
            }
            let mut env = Env::new();
            let base = env.push_frame(method.vars.len());
            let head_ok = method.head.iter().zip(task.args.iter()).all(|(t, a)| match a {
                Some(v) => eval.unify_with(&mut env, t, base, v).expect("head"),
                None => true,
            });
            if !head_ok {
                continue;
            }
            let earlier = method.branches[..b].iter().any(|e| eval.holds(&mut env, &e.pre, base).expect("pre"));
            if earlier {
                continue;
            }
            let mut ok = false;
            let _ = eval.satisfy(&mut env, &branch.pre, base, &mut |env| {
                let (orders, _) = branch.subtasks.linearizations(10_000);
                ok = orders.iter().any(|order| {
                    order.len() == children.len()
                        && order.iter().zip(children).all(|(&t, c)| {
                            let t = &branch.subtasks.tasks()[t];
                            let ci = intention(c);
                            t.task == ci.task
                                && t.args
                                    .iter()
                                    .zip(ci.args.iter())
                                    .all(|(a, v)| matches(&eval, env, a, base, v.as_ref()))
                        })
                });
                if ok {
                    std::ops::ControlFlow::Break(htnc::logic::Stop::Done)
                } else {
                    std::ops::ControlFlow::Continue(())
                }
            });
            if ok {
                return true;
            }
        }
    }
    false
}

fn matches(eval: &Evaluator<'_>, env: &Env, t: &Term, base: usize, v: Option<&Value>) -> bool {
    match (eval.try_value(env, t, base).expect("term"), v) {
        (Some(x), Some(y)) => &x == y,
        // An unknown argument (or a template variable the precondition leaves free) matches.
        _ => true,
    }
}
