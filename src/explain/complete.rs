//! Completing unfinished nodes: whether the subtasks an unfinished covering tree has not yet
//! done can be done from the state after the last observation, and one plan that does them.
//!
//! The subtasks left are, for each unfinished node of the partial tree, those of its
//! unfinished children (in the order of their first leaves, each done in turn) and then its
//! own after its observed children, with the bindings the observations gave each method's
//! variables; a
//! parameter nothing has fixed yet (one only a later subtask determines) stays a variable,
//! shared by every subtask that uses it, and the search binds it. The search is SHOP's ordered
//! task decomposition (methods in declaration order, the first branch whose precondition holds,
//! each network's subtasks in their written order), depth first, bounded in steps and depth.

use std::ops::ControlFlow;

use smallvec::SmallVec;

use super::observations::Observations;
use super::table::{Derivation, NodeId, Table};
use crate::causes::{CauseEntry, Causes, Interleaving};
use crate::deadline::Deadline;
use crate::ir::{Domain, GroundTask, TaskKind, TaskTemplate, Term, Value};
use crate::logic::{Env, EvalError, Evaluator, Flow, State, Stop, effects_in};

/// Steps (actions tried and reductions) the completion searches of one node may take.
pub const MAX_STEPS: u64 = 1_000;
/// Reductions nested deeper than this are not followed.
pub const MAX_DEPTH: usize = 256;
/// How many times one unfinished node with unknown arguments may stand on one chain of
/// partial derivations (a ground one, once).
pub const SPINE_REPEATS: usize = 2;

/// Whether and how an unfinished node's remaining subtasks can be done.
#[derive(Clone, Debug, PartialEq)]
pub enum Completion {
    /// These actions, from the state after the last observation, do them.
    Found(Vec<GroundTask>),
    /// No completion exists: the search was exhaustive.
    Impossible,
    /// The search stopped (time, steps or depth) before finding one.
    CutShort,
}

/// Searches a completion of an unfinished node, trying the partial trees it stands for in
/// turn until one can be completed, from the state after the observations; `objects` the
/// values a parameter nothing has fixed may take (those of the last state's facts).
pub fn complete(
    domain: &Domain,
    causes: &Causes,
    table: &Table,
    obs: &Observations,
    objects: &[Value],
    node: NodeId,
    deadline: Deadline,
) -> Result<Completion, EvalError> {
    let mut search = Search {
        domain,
        deadline,
        objects,
        steps: 0,
        cut: false,
        stopped: false,
        actions: Vec::new(),
        checks: Vec::new(),
        deferred: Vec::new(),
        path: Vec::new(),
        reduced_at: Vec::new(),
    };
    let last = obs.states.last().expect("a state after the last observation");
    let mut state = last.clone();
    let mut found = None;
    let mut error = None;
    let cx = Spine { causes, interleaving: causes.interleaving(domain), table, obs };
    partial_trees(table, &mut Vec::new(), &mut vec![(node, None)], &mut |levels| {
        match search.spine(&cx, &mut state, levels) {
            Ok(true) => found = Some(search.actions.clone()),
            Ok(false) => {}
            Err(e) => error = Some(e),
        }
        found.is_some() || error.is_some() || search.stopped
    });
    if let Some(e) = error {
        return Err(e);
    }
    Ok(match found {
        Some(actions) => Completion::Found(actions),
        None if search.cut => Completion::CutShort,
        None => Completion::Impossible,
    })
}

/// What partial trees are read from.
struct Spine<'d> {
    causes: &'d Causes,
    interleaving: Option<&'d Interleaving>,
    table: &'d Table,
    obs: &'d Observations,
}

impl Spine<'_> {
    /// The observations before whose state the node at this level may have been reduced:
    /// the one before its first leaf, or, where other tasks' actions may interleave with it,
    /// any of those just before that as well.
    fn reductions(&self, level: &Level<'_>) -> SmallVec<[usize; 4]> {
        let node = self.table.node(level.0);
        match self.interleaving {
            Some(po) => super::interleave::reduction_points(po, self.obs, node.intention.task, node.start as usize),
            None => SmallVec::from_slice(&[node.start as usize]),
        }
    }
}

/// One level of a partial tree: an unfinished node, the derivation followed, and which
/// level's child it is (that level, the child's index); levels come parents first.
type Level<'t> = (NodeId, &'t Derivation, Option<(usize, usize)>);

/// A precondition to check again once every parameter is bound: the condition, its frame, the
/// state it was reduced in.
type Check<'d> = (&'d crate::ir::Cond, usize, &'d State);

/// The distinct values in a state's facts, in a fixed order.
pub fn objects(domain: &Domain, state: &State) -> Vec<Value> {
    let mut seen = rustc_hash::FxHashSet::default();
    let mut out = Vec::new();
    for fact in state.facts(domain) {
        for v in fact.args.iter() {
            if seen.insert(v.clone()) {
                out.push(v.clone());
            }
        }
    }
    out
}

/// Calls `f` on each partial tree of unfinished derivations: one derivation for each node on
/// `open` (the next last, with the level it is a child of) and, in turn, for each of its
/// unfinished children, until `f` returns true.
fn partial_trees<'t>(
    table: &'t Table,
    levels: &mut Vec<Level<'t>>,
    open: &mut Vec<(NodeId, Option<(usize, usize)>)>,
    f: &mut dyn FnMut(&[Level<'t>]) -> bool,
) -> bool {
    let Some((node, parent)) = open.pop() else { return f(levels) };
    let stop = crate::stack::deep(|| {
        for d in table.node(node).derivations.iter() {
            if d.children.iter().any(|&c| table.node(c).unfinished && recurs(table, levels, parent, c)) {
                continue;
            }
            let level = levels.len();
            levels.push((node, d, parent));
            let before = open.len();
            for (i, &c) in d.children.iter().enumerate().rev() {
                if table.node(c).unfinished {
                    open.push((c, Some((level, i))));
                }
            }
            let stop = partial_trees(table, levels, open, f);
            open.truncate(before);
            levels.pop();
            if stop {
                return true;
            }
        }
        false
    });
    open.push((node, parent));
    stop
}

/// Whether an unfinished child already stands often enough among the ancestors from `parent`
/// up. A chain of single-child derivations may lead back to a node. For a ground node that is
/// a cycle; but a node whose arguments the observations leave open stands for several
/// intentions, and one may nest in another (the `get-to` of a crew inside the `get-to` of the
/// cargo it loads), so such a node may recur, once.
fn recurs(table: &Table, levels: &[Level<'_>], parent: Option<(usize, usize)>, child: NodeId) -> bool {
    let mut seen = 0;
    let mut at = parent.map(|(l, _)| l);
    while let Some(l) = at {
        seen += usize::from(levels[l].0 == child);
        at = levels[l].2.map(|(p, _)| p);
    }
    let open = table.node(child).intention.args.iter().any(Option::is_none);
    seen >= if open { SPINE_REPEATS } else { 1 }
}

/// The tasks level `l` leaves, in the order they are done: those its unfinished children
/// leave (each child's in turn, in the order of their first leaves), then its own subtasks
/// after its observed children.
fn left_in<'d>(causes: &'d Causes, spine: &[Level<'d>], bases: &[usize], l: usize, out: &mut Vec<Task<'d>>) {
    for c in (l + 1..spine.len()).filter(|&c| spine[c].2.is_some_and(|(p, _)| p == l)) {
        left_in(causes, spine, bases, c, out);
    }
    let d = spine[l].1;
    let e = &causes.entries[d.entry as usize];
    out.extend(pending(e, d.children.len()).map(|t| (t, bases[l], 0)));
}

/// Whether some level's branch is partially ordered and has an unfinished child: the rest of
/// that child's subtree may then be done interleaved with the other work the level leaves.
fn one_order_of_several(domain: &Domain, causes: &Causes, spine: &[Level<'_>]) -> bool {
    spine.iter().enumerate().any(|(l, &(_, d, _))| {
        let e = &causes.entries[d.entry as usize];
        let branch = &domain.methods[e.method.index()].branches[e.branch];
        branch.subtasks.total_order().is_none() && spine.iter().any(|x| x.2.is_some_and(|(p, _)| p == l))
    })
}

/// The subtasks of an entry after its first `i` kept children, in the entry's order.
fn pending(e: &CauseEntry, i: usize) -> impl Iterator<Item = &TaskTemplate> {
    (i..=e.children.len()).flat_map(move |a| {
        let elided = e.elided.iter().filter(move |(at, _)| *at == a).map(|(_, t)| t);
        elided.chain(e.children.get(a))
    })
}

struct Search<'d> {
    domain: &'d Domain,
    deadline: Deadline,
    objects: &'d [Value],
    steps: u64,
    /// Some part of the search was not explored.
    cut: bool,
    /// The budget ran out: nothing more is explored.
    stopped: bool,
    actions: Vec<GroundTask>,
    /// The spine's preconditions, satisfied with parameters open, to check at the end.
    checks: Vec<Check<'d>>,
    /// The same for the search's own reductions, with the state each was made in.
    deferred: Vec<(&'d crate::ir::Cond, usize, State)>,
    /// The compound tasks being reduced, ground, with the state they were reduced in: one
    /// that recurs unchanged below itself is a loop, and pruning it loses no completion.
    /// (`None` for one not ground when reduced).
    path: Vec<Option<(GroundTask, u64)>>,
    /// Per level of the partial tree being completed, the observation before whose state it
    /// was reduced.
    reduced_at: Vec<usize>,
}

/// A task still to do: its template, the frame its variables are in, its depth in the tree.
type Task<'d> = (&'d TaskTemplate, usize, usize);

/// What comes next: a task, or the end of the subtasks of the innermost task being reduced.
#[derive(Clone, Copy)]
enum Todo<'d> {
    Task(Task<'d>),
    Leave,
}

impl<'d> Search<'d> {
    fn exhausted(&mut self) -> bool {
        if self.steps >= MAX_STEPS || self.deadline.passed() {
            (self.cut, self.stopped) = (true, true);
        }
        self.stopped
    }

    /// Whether the subtasks a partial tree leaves can be done; the plan is then in `actions`.
    /// Each level is reduced again top down: its method's head and observed children bound as
    /// observed, its precondition satisfied in the state it was reduced in.
    fn spine(&mut self, cx: &Spine<'d>, state: &mut State, spine: &[Level<'d>]) -> Result<bool, EvalError> {
        self.steps += 1;
        if self.exhausted() {
            return Ok(false);
        }
        let domain = self.domain;
        let eval = Evaluator::new(domain, state);
        let mut env = Env::new();
        let mut bases: Vec<usize> = Vec::with_capacity(spine.len());
        for &(id, d, parent) in spine {
            let e = &cx.causes.entries[d.entry as usize];
            let method = &domain.methods[e.method.index()];
            let base = env.push_frame(method.vars.len());
            let known = method.head.iter().zip(cx.table.node(id).intention.args.iter());
            let children = e
                .children
                .iter()
                .zip(d.children.iter())
                .flat_map(|(t, &c)| t.args.iter().zip(cx.table.node(c).intention.args.iter()));
            for (t, a) in known.chain(children) {
                // Hook-computed arguments are the precondition's to check.
                if let (Some(v), false) = (a, matches!(t, Term::Call(_)))
                    && !eval.unify_with(&mut env, t, base, v)?
                {
                    return Ok(false);
                }
            }
            // The child's head is its parent's subtask: unknown arguments on both sides are one.
            if let Some((l, i)) = parent {
                let pe = &cx.causes.entries[spine[l].1.entry as usize];
                for (h, t) in method.head.iter().zip(pe.children[i].args.iter()) {
                    if !eval.unify(&mut env, h, base, t, bases[l])? {
                        return Ok(false);
                    }
                }
            }
            bases.push(base);
        }
        self.reduced(cx, state, &mut env, spine, &bases, 0)
    }

    /// Satisfies the preconditions of the levels from `l` on, each in a state it may have been
    /// reduced in (recorded in `reduced_at` for the final checks), then searches the subtasks
    /// left.
    fn reduced(
        &mut self,
        cx: &Spine<'d>,
        state: &mut State,
        env: &mut Env,
        spine: &[Level<'d>],
        bases: &[usize],
        l: usize,
    ) -> Result<bool, EvalError> {
        let Some(level) = spine.get(l) else { return self.remaining(cx, state, env, spine, bases) };
        let domain = self.domain;
        let e = &cx.causes.entries[level.1.entry as usize];
        let method = &domain.methods[e.method.index()];
        self.reduced_at.truncate(l);
        self.reduced_at.push(0);
        for at in cx.reductions(level) {
            self.reduced_at[l] = at;
            // A parameter only later subtasks fix is still open: see `Evaluator::open_head`.
            let eval = Evaluator::new(domain, &cx.obs.states[at]).open_head(bases[l], &method.head);
            let mut result = Ok(false);
            let flow = eval.satisfy(env, &method.branches[e.branch].pre, bases[l], &mut |env| {
                self.steps += 1;
                if self.exhausted() {
                    return ControlFlow::Break(Stop::Done);
                }
                match self.reduced(cx, state, env, spine, bases, l + 1) {
                    Ok(false) if !self.stopped => ControlFlow::Continue(()),
                    other => {
                        result = other;
                        ControlFlow::Break(Stop::Done)
                    }
                }
            });
            if let ControlFlow::Break(Stop::Error(e)) = flow {
                return Err(*e);
            }
            match result {
                Ok(false) if !self.stopped => {}
                other => return other,
            }
        }
        Ok(false)
    }

    /// Searches the subtasks the partial tree leaves, deepest first. A parameter nothing observed
    /// has fixed is bound by the search (a precondition, or an action that needs it); the
    /// levels' preconditions, satisfied while it was open, are checked again at the end.
    fn remaining(
        &mut self,
        cx: &Spine<'d>,
        state: &mut State,
        env: &mut Env,
        spine: &[Level<'d>],
        bases: &[usize],
    ) -> Result<bool, EvalError> {
        let domain = self.domain;
        self.checks.clear();
        for ((&(_, d, _), &base), &at) in spine.iter().zip(bases).zip(&self.reduced_at) {
            let e = &cx.causes.entries[d.entry as usize];
            let method = &domain.methods[e.method.index()];
            self.checks.push((&method.branches[e.branch].pre, base, &cx.obs.states[at]));
        }
        let mut order = Vec::new();
        left_in(cx.causes, spine, bases, 0, &mut order);
        // The next task last.
        let mut todo: Vec<Todo<'d>> = order.into_iter().rev().map(Todo::Task).collect();
        self.actions.clear();
        match self.solve(state, env, &mut todo) {
            ControlFlow::Break(Stop::Error(e)) => Err(*e),
            ControlFlow::Break(Stop::Done) => Ok(!self.stopped),
            ControlFlow::Continue(()) => {
                // Only one order of the work left was searched: where an unfinished child's
                // rest may interleave with its siblings', another order may succeed, so the
                // failure proves nothing.
                self.cut |= one_order_of_several(self.domain, cx.causes, spine);
                Ok(false)
            }
        }
    }

    /// Whether the levels' preconditions hold with the bindings the search made.
    fn checked(&self, env: &mut Env) -> Result<bool, EvalError> {
        let deferred = self.deferred.iter().map(|(pre, base, at)| (*pre, *base, at));
        for (pre, base, at) in self.checks.iter().copied().chain(deferred) {
            if !Evaluator::new(self.domain, at).holds(env, pre, base)? {
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// Does the tasks on `todo` (the next one last), depth first; `Break(Done)` when they are
    /// all done (the plan in `actions`) or the budget ran out (`stopped`).
    fn solve(&mut self, state: &mut State, env: &mut Env, todo: &mut Vec<Todo<'d>>) -> Flow {
        crate::stack::deep(|| {
            let next = match todo.pop() {
                None => {
                    return match self.checked(env) {
                        Ok(true) => ControlFlow::Break(Stop::Done),
                        Ok(false) => ControlFlow::Continue(()),
                        Err(e) => Stop::fail(e),
                    };
                }
                Some(Todo::Leave) => {
                    let left = self.path.pop();
                    let flow = self.solve(state, env, todo);
                    if let Some(left) = left {
                        self.path.push(left);
                    }
                    todo.push(Todo::Leave);
                    return flow;
                }
                Some(Todo::Task(t)) => t,
            };
            let flow = if self.exhausted() {
                ControlFlow::Break(Stop::Done)
            } else if next.2 > MAX_DEPTH {
                self.cut = true;
                ControlFlow::Continue(())
            } else {
                self.steps += 1;
                match &self.domain.tasks[next.0.task.index()].kind {
                    TaskKind::Primitive(_) => self.action(state, env, todo, next),
                    TaskKind::Compound(methods) => self.reduce(state, env, todo, next, methods),
                }
            };
            todo.push(Todo::Task(next));
            flow
        })
    }

    fn action(&mut self, state: &mut State, env: &mut Env, todo: &mut Vec<Todo<'d>>, task: Task<'d>) -> Flow {
        let (t, base, _) = task;
        // An argument nothing bound yet takes each value in turn.
        let open = t.args.iter().find_map(|a| match a {
            Term::Var(v) if env.value(base + v.0 as usize).is_none() => Some(env.deref(base + v.0 as usize)),
            _ => None,
        });
        if let Some(cell) = open {
            for v in self.objects {
                self.steps += 1;
                if self.exhausted() {
                    return ControlFlow::Break(Stop::Done);
                }
                let mark = env.mark();
                env.unify_value(cell, v);
                let flow = self.action(state, env, todo, task);
                if flow.is_break() {
                    return flow;
                }
                env.undo(mark);
            }
            return ControlFlow::Continue(());
        }
        let domain = self.domain;
        let TaskKind::Primitive(op) = domain.tasks[t.task.index()].kind else { unreachable!("a primitive task") };
        let eval = Evaluator::new(domain, state);
        let args: Result<Box<[Value]>, EvalError> = t.args.iter().map(|a| eval.value(env, a, base)).collect();
        let args = match args {
            Ok(a) => a,
            Err(e) => return Stop::fail(e),
        };
        let effects = match effects_in(&eval, op, &args) {
            Ok(Some(e)) => e,
            Ok(None) => return ControlFlow::Continue(()),
            Err(e) => return Stop::fail(e),
        };
        let undo = state.apply(&effects);
        self.actions.push(GroundTask { task: t.task, args });
        let flow = self.solve(state, env, todo);
        if flow.is_continue() {
            self.actions.pop();
        }
        state.undo(undo);
        flow
    }

    /// Tries each method whose head matches, its first branch with a satisfier (SHOP's
    /// if-then-else), once per satisfier.
    fn reduce(
        &mut self,
        state: &mut State,
        env: &mut Env,
        todo: &mut Vec<Todo<'d>>,
        (t, base, depth): Task<'d>,
        methods: &'d [crate::ir::MethodId],
    ) -> Flow {
        let domain = self.domain;
        let eval = Evaluator::new(domain, state);
        let ground: Option<Box<[Value]>> = t.args.iter().map(|a| eval.try_value(env, a, base).ok().flatten()).collect();
        let key = ground.map(|args| (GroundTask { task: t.task, args }, state.hash()));
        if let Some(k) = &key
            && self.path.iter().flatten().any(|p| p == k)
        {
            return ControlFlow::Continue(());
        }
        self.path.push(key);
        let flow = self.methods(state, env, todo, (t, base, depth), methods);
        self.path.pop();
        flow
    }

    fn methods(
        &mut self,
        state: &mut State,
        env: &mut Env,
        todo: &mut Vec<Todo<'d>>,
        (t, base, depth): Task<'d>,
        methods: &'d [crate::ir::MethodId],
    ) -> Flow {
        let domain = self.domain;
        for &m in methods {
            let method = &domain.methods[m.index()];
            let mark = env.mark();
            let mbase = env.push_frame(method.vars.len());
            let flow = self.by_method(state, env, todo, (t, base, depth), method, mbase);
            if flow.is_break() {
                // The bindings stay: the plan found (or the stop) is reported as it is.
                return flow;
            }
            env.undo(mark);
            env.pop_frame(mbase);
        }
        ControlFlow::Continue(())
    }

    fn by_method(
        &mut self,
        state: &mut State,
        env: &mut Env,
        todo: &mut Vec<Todo<'d>>,
        (t, base, depth): Task<'d>,
        method: &'d crate::ir::Method,
        mbase: usize,
    ) -> Flow {
        let eval = Evaluator::new(self.domain, state);
        for (h, a) in method.head.iter().zip(t.args.iter()) {
            match eval.unify(env, h, mbase, a, base) {
                Ok(true) => {}
                Ok(false) => return ControlFlow::Continue(()),
                Err(e) => return Stop::fail(e),
            }
        }
        // A task that arrives with a parameter still open (one only later subtasks fix) is
        // reduced as bottom up: a negation over it holds for now, and the precondition is
        // checked again, in this state, once the search has bound it.
        let open = method.head.iter().any(|h| matches!(h, Term::Var(v) if env.value(mbase + v.0 as usize).is_none()));
        let eval = if open { eval.open_head(mbase, &method.head) } else { eval };
        // The satisfiers are collected first: the state changes while the subtasks are done.
        let n = method.vars.len();
        for branch in &method.branches {
            let mut satisfiers: Vec<Vec<Option<Value>>> = Vec::new();
            eval.satisfy(env, &branch.pre, mbase, &mut |env| {
                satisfiers.push(env.frame_values(mbase, n));
                ControlFlow::Continue(())
            })?;
            if satisfiers.is_empty() {
                continue;
            }
            for values in satisfiers {
                let mark = env.mark();
                for (i, v) in values.iter().enumerate() {
                    if let Some(v) = v {
                        env.unify_value(mbase + i, v);
                    }
                }
                let before = todo.len();
                todo.push(Todo::Leave);
                todo.extend(branch.subtasks.tasks().iter().rev().map(|s| Todo::Task((s, mbase, depth + 1))));
                if open {
                    self.deferred.push((&branch.pre, mbase, state.clone()));
                }
                let flow = self.solve(state, env, todo);
                todo.truncate(before);
                if flow.is_break() {
                    return flow;
                }
                if open {
                    self.deferred.pop();
                }
                env.undo(mark);
            }
            break;
        }
        ControlFlow::Continue(())
    }
}
