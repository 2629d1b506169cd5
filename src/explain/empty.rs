//! Empty decompositions: whether a nullable task decomposes to nothing in a state, as EXPLAIN
//! checks for the children a CAUSES entry leaves out.

use std::cell::RefCell;
use std::hash::BuildHasher;
use std::ops::ControlFlow;

use hashbrown::HashTable;
use rustc_hash::FxBuildHasher;
use smallvec::SmallVec;

use crate::ir::{Domain, TaskId, TaskKind, TaskTemplate, Value};
use crate::logic::{Env, Evaluator, Flow, State, Stop};

/// Nullable tasks nested deeper than this are not followed (a cycle of empty decompositions).
pub const MAX_EMPTY_DEPTH: usize = 64;

/// The ground tasks being checked, outermost first. A task that needs itself to be empty
/// has no finite empty decomposition that way: an empty tree that repeats a ground task on a
/// path can be cut short to the inner one (every node of it is evaluated in the same state).
/// Inline for the usual one or two: each check of a ground elided child starts one.
pub type Chain = RefCell<SmallVec<[(TaskId, GroundArgs); 2]>>;

/// A ground task's arguments, inline for the usual few (checks are made per derivation).
pub type GroundArgs = SmallVec<[Value; 4]>;

/// A ground task in the state before an observation, by that position.
type MemoKey = (u32, TaskId, GroundArgs);

/// Whether a ground task is empty in the state before an observation. Keyed by the hash, so
/// that a miss, checked and then filled in, hashes its key once.
#[derive(Default)]
pub struct Memo(RefCell<HashTable<(MemoKey, bool)>>);

fn memo_hash(key: &MemoKey) -> u64 {
    FxBuildHasher.hash_one(key)
}

impl Memo {
    fn get(&self, h: u64, key: &MemoKey) -> Option<bool> {
        self.0.borrow().find(h, |(k, _)| k == key).map(|&(_, found)| found)
    }

    fn insert(&self, h: u64, key: MemoKey, found: bool) {
        let mut table = self.0.borrow_mut();
        // A derivation checks a few elided children: room for some at once, not one by one.
        if table.capacity() == 0 {
            table.reserve(16, |(k, _)| memo_hash(k));
        }
        table.insert_unique(h, (key, found), |(k, _)| memo_hash(k));
    }
}

/// Whether a task is not followed down when looking for an empty decomposition: a primitive
/// (never empty), or nested past [`MAX_EMPTY_DEPTH`].
pub fn not_followed(domain: &Domain, task: TaskId, depth: usize) -> bool {
    depth > MAX_EMPTY_DEPTH || !matches!(domain.tasks[task.index()].kind, TaskKind::Compound(_))
}

/// Whether a branch can be empty at all: every child is a task that has an empty
/// decomposition in some state (`nullable`, from the CAUSES analysis).
pub fn may_be_empty(children: &[TaskTemplate], nullable: &[bool]) -> bool {
    children.iter().all(|c| nullable[c.task.index()])
}

/// Whether a task can decompose to nothing in the state before observation `at`: some
/// method's first applicable branch (if-then-else) has a precondition that holds and only
/// children that are empty too. Answers for ground tasks are kept in `memo`.
#[allow(clippy::too_many_arguments)]
pub fn empty(
    (domain, nullable, memo): (&Domain, &[bool], &Memo),
    (state, at): (&State, u32),
    env: &mut Env,
    task: &TaskTemplate,
    caller: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    empty_in(&Search { domain, nullable, state, chain: Chain::default(), memo, at }, env, task, caller, depth, k)
}

/// What one emptiness check shares down its recursion.
struct Search<'a> {
    domain: &'a Domain,
    nullable: &'a [bool],
    state: &'a State,
    chain: Chain,
    memo: &'a Memo,
    at: u32,
}

fn empty_in(
    s: &Search<'_>,
    env: &mut Env,
    task: &TaskTemplate,
    caller: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    let domain = s.domain;
    if not_followed(domain, task.task, depth) {
        return ControlFlow::Continue(());
    }
    let eval = Evaluator::new(domain, s.state);
    // A ground task is empty or not: one way suffices, and looking for more would follow every
    // way a recursive task can be empty (exponentially many).
    let args: Option<GroundArgs> = task.args.iter().map(|a| eval.try_value(env, a, caller).ok().flatten()).collect();
    let Some(args) = args else { return ways_empty(s, env, task, caller, depth, k) };
    let memo_key = (s.at, task.task, args);
    let h = memo_hash(&memo_key);
    if let Some(found) = s.memo.get(h, &memo_key) {
        return if found { k(env) } else { ControlFlow::Continue(()) };
    }
    let key = (task.task, memo_key.2.clone());
    if s.chain.borrow().contains(&key) {
        return ControlFlow::Continue(());
    }
    s.chain.borrow_mut().push(key);
    let mut found = false;
    let flow = ways_empty(s, env, task, caller, depth, &mut |_| {
        found = true;
        ControlFlow::Break(Stop::Done)
    });
    s.chain.borrow_mut().pop();
    if let ControlFlow::Break(Stop::Error(e)) = flow {
        return ControlFlow::Break(Stop::Error(e));
    }
    // A task cut off as a cycle on this chain may be empty by another: only answers reached
    // without the chain's help are kept.
    if found || s.chain.borrow().is_empty() {
        s.memo.insert(h, memo_key, found);
    }
    if found { k(env) } else { ControlFlow::Continue(()) }
}

/// Each way a compound task can be empty, with the caller's variables bound accordingly.
fn ways_empty(
    s: &Search<'_>,
    env: &mut Env,
    task: &TaskTemplate,
    caller: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    let domain = s.domain;
    let eval = Evaluator::new(domain, s.state);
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
                let possible = may_be_empty(children, s.nullable);
                flow = eval.satisfy(env, &branch.pre, base, &mut |env| {
                    any = true;
                    if !possible {
                        // The first applicable branch decides; this one cannot be empty.
                        return ControlFlow::Break(Stop::Done);
                    }
                    all_empty(s, env, children, base, depth + 1, k)
                });
                if !possible && flow.is_break() && !matches!(flow, ControlFlow::Break(Stop::Error(_))) {
                    flow = ControlFlow::Continue(());
                    break;
                }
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
    s: &Search<'_>,
    env: &mut Env,
    tasks: &[TaskTemplate],
    base: usize,
    depth: usize,
    k: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    match tasks.split_first() {
        None => k(env),
        Some((first, rest)) => empty_in(s, env, first, base, depth, &mut |env| all_empty(s, env, rest, base, depth, k)),
    }
}
