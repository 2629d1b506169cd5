//! The reductions of a compound task in a state: for each method, in declaration order, its
//! first branch whose precondition holds (SHOP's if-then-else), once per satisfier.

use std::hash::BuildHasher;
use std::ops::ControlFlow;

use hashbrown::HashTable;
use rustc_hash::FxBuildHasher;

use crate::ir::{Domain, GroundTask, MethodId, Network, TaskTemplate};
use crate::logic::{Env, EvalError, Evaluator, Stop};

/// One way to refine a task: a method's branch and its ground subtasks.
pub struct Reduction<'d> {
    /// The method.
    pub method: MethodId,
    /// Its branch.
    pub branch: usize,
    /// The subtasks, ground, in the order of the network's tasks.
    pub children: Vec<GroundTask>,
    /// Their ordering constraints.
    pub network: &'d Network,
}

/// Every reduction of `task`, methods in declaration order, each method's satisfiers in the
/// order the evaluator finds them; a reduction equal to an earlier one of the same method
/// (another satisfier binding only variables the subtasks do not use) is left out.
pub fn reductions<'d>(
    domain: &'d Domain,
    eval: &Evaluator<'_>,
    env: &mut Env,
    task: &GroundTask,
) -> Result<Vec<Reduction<'d>>, EvalError> {
    let mut out = Vec::new();
    for &m in domain.methods_of(task.task) {
        of_method(domain, eval, env, m, task, &mut out)?;
    }
    Ok(out)
}

fn of_method<'d>(
    domain: &'d Domain,
    eval: &Evaluator<'_>,
    env: &mut Env,
    m: MethodId,
    task: &GroundTask,
    out: &mut Vec<Reduction<'d>>,
) -> Result<(), EvalError> {
    let method = &domain.methods[m.index()];
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut result = Ok(());
    let mut head_ok = true;
    for (t, v) in method.head.iter().zip(task.args.iter()) {
        match eval.unify_in_fresh_frame(env, t, base, v) {
            Ok(true) => {}
            Ok(false) => head_ok = false,
            Err(e) => result = Err(e),
        }
    }
    let mut seen = Seen { first: out.len(), by_hash: HashTable::new() };
    if head_ok && result.is_ok() {
        for (b, branch) in method.branches.iter().enumerate() {
            let mut any = false;
            let flow = eval.satisfy(env, &branch.pre, base, &mut |env| {
                any = true;
                match ground_all(eval, env, base, branch.subtasks.tasks()) {
                    Ok(children) => {
                        if seen.insert(out, &children) {
                            out.push(Reduction { method: m, branch: b, children, network: &branch.subtasks });
                        }
                        ControlFlow::Continue(())
                    }
                    Err(e) => Stop::fail(e),
                }
            });
            if let ControlFlow::Break(Stop::Error(e)) = flow {
                result = Err(*e);
                break;
            }
            if any {
                break;
            }
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result
}

/// The reductions of one method found so far. A task with many satisfiers (free parameters
/// over many objects) has many reductions, each compared with the earlier ones: past a few,
/// they are found by the hash of their subtasks.
struct Seen {
    first: usize,
    by_hash: HashTable<usize>,
}

impl Seen {
    const SCAN: usize = 8;

    /// Whether `children` are new among the method's reductions in `out` (the caller then
    /// pushes them); past the first few, the hash table notes them.
    fn insert(&mut self, out: &[Reduction<'_>], children: &[GroundTask]) -> bool {
        let found = &out[self.first..];
        if found.len() < Self::SCAN {
            return !found.iter().any(|r| r.children == children);
        }
        let hash = |i: &usize| FxBuildHasher.hash_one(out[*i].children.as_slice());
        if found.len() == Self::SCAN {
            for i in self.first..out.len() {
                self.by_hash.insert_unique(hash(&i), i, hash);
            }
        }
        let h = FxBuildHasher.hash_one(children);
        if self.by_hash.find(h, |&i| out[i].children == children).is_some() {
            return false;
        }
        self.by_hash.insert_unique(h, out.len(), hash);
        true
    }
}

/// The tasks with the current bindings.
pub fn ground_all(
    eval: &Evaluator<'_>,
    env: &Env,
    base: usize,
    tasks: &[TaskTemplate],
) -> Result<Vec<GroundTask>, EvalError> {
    tasks.iter().map(|t| ground(eval, env, base, t)).collect()
}

/// One task with the current bindings.
pub fn ground(eval: &Evaluator<'_>, env: &Env, base: usize, t: &TaskTemplate) -> Result<GroundTask, EvalError> {
    Ok(GroundTask { task: t.task, args: t.args.iter().map(|a| eval.value(env, a, base)).collect::<Result<_, _>>()? })
}
