//! Deriving parents: the intentions a CAUSES entry yields for a sequence of child nodes, with
//! the precondition evaluated where the parent was reduced and the elided children checked
//! empty where they stand.

use std::ops::ControlFlow;

use smallvec::SmallVec;

use super::table::{Args, Cx, NodeId, Parent, Table};
use crate::causes::CauseEntry;
use crate::ir::{Term, Value};
use crate::logic::{Env, EvalError, Evaluator, Flow, Stop};
use crate::tree::IntentionArgs;

/// Where a parent found for some children stands.
#[derive(Clone, Copy, Debug)]
pub(super) struct Place<'a> {
    /// Its first leaf.
    pub j: usize,
    /// One past its last leaf.
    pub k: usize,
    /// The states it may have been reduced in: `[j]`, unless actions of other tasks may come
    /// between its reduction and its first leaf (they interleave).
    pub reductions: &'a [usize],
    /// For an unfinished parent, how many of the entry's kept children are observed: the
    /// others, and the elided children after the last of these, are still to be done.
    pub pending_after: Option<usize>,
}

impl Place<'_> {
    /// Whether the entry's elided child standing before kept child `at` is observed empty
    /// (rather than still to be done).
    fn observed(&self, at: usize) -> bool {
        self.pending_after.is_none_or(|i| at < i)
    }
}

/// Every parent intention that the CAUSES entry yields for these children, reduced in one of
/// the place's states. The children are unified with the entry once; only the precondition,
/// the earlier branches and the elided children depend on the state.
pub(super) fn parents(
    cx: &Cx<'_>,
    table: &Table,
    env: &mut Env,
    entry: u32,
    children: &[NodeId],
    place: Place<'_>,
    out: &mut Vec<Parent>,
) -> Result<(), EvalError> {
    let e = &cx.causes.entries[entry as usize];
    let method = &cx.domain.methods[e.method.index()];
    // Unifying reads no facts: any state's evaluator will do.
    let eval = Evaluator::new(cx.domain, &cx.obs.states[place.j]);
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut deferred: Vec<(&Term, &Value)> = Vec::new();
    let mut result = unify_children(&eval, env, e, table, children, base, &mut deferred);
    if let Ok(true) = result {
        // Only an elided child needs to know where the kept ones start.
        let child_starts: SmallVec<[usize; 8]> = if e.elided.is_empty() {
            SmallVec::new()
        } else {
            children.iter().map(|&c| table.node(c).start as usize).collect()
        };
        let (early, late) = elided_order(&eval, env, method, e, base, &place);
        // Only an unfinished parent merges its satisfiers, on the arguments the children leave open.
        let fixed: Vec<bool> = match place.pending_after {
            Some(_) => method.head.iter().map(|h| known(&eval, env, h, base)).collect(),
            None => Vec::new(),
        };
        let matched = Matched { e, deferred: &deferred, early: &early, late: &late, base, fixed: &fixed };
        for &at in place.reductions {
            // An empty subtask of a parent that may interleave stands where the parent was
            // reduced or at its place; otherwise exactly at its place.
            let from = if place.reductions.len() > 1 { at } else { usize::MAX };
            let slots = Slots {
                child_starts: &child_starts,
                k: place.k,
                from,
                head: place.pending_after.map(|_| &method.head[..]),
            };
            if let Err(err) = parents_in(cx, env, &matched, &slots, at, &place, out) {
                result = Err(err);
                break;
            }
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result.map(|_| ())
}

/// Unifies the entry's kept children with the child nodes in the frame at `base`; arguments
/// computed by hooks are left in `deferred` to be compared once the precondition has bound
/// their inputs. Whether they unify.
fn unify_children<'e>(
    eval: &Evaluator<'_>,
    env: &mut Env,
    e: &'e CauseEntry,
    table: &'e Table,
    children: &[NodeId],
    base: usize,
    deferred: &mut Vec<(&'e Term, &'e Value)>,
) -> Result<bool, EvalError> {
    for (template, &child) in e.children.iter().zip(children) {
        for (t, a) in template.args.iter().zip(table.node(child).intention.args.iter()) {
            match (t, a) {
                // An unknown argument constrains nothing.
                (_, None) => {}
                (Term::Call(_), Some(v)) => deferred.push((t, v)),
                (t, Some(v)) => {
                    if !eval.unify_in_fresh_frame(env, t, base, v)? {
                        return Ok(false);
                    }
                }
            }
        }
    }
    Ok(true)
}

/// An entry unified with its children, ready to be checked in a state.
struct Matched<'m> {
    e: &'m CauseEntry,
    deferred: &'m [(&'m Term, &'m Value)],
    /// Elided children checked before the precondition, and after it.
    early: &'m [usize],
    late: &'m [usize],
    base: usize,
    /// For an unfinished parent, which head arguments the children fix (the same in every
    /// satisfier); empty otherwise.
    fixed: &'m [bool],
}

/// The parents reduced in the state before observation `at`: its precondition (and the
/// failure of earlier branches) holds there, and each elided child can be empty where it may
/// stand.
fn parents_in(
    cx: &Cx<'_>,
    env: &mut Env,
    m: &Matched<'_>,
    slots: &Slots<'_>,
    at: usize,
    place: &Place<'_>,
    out: &mut Vec<Parent>,
) -> Result<(), EvalError> {
    let (e, base) = (m.e, m.base);
    let method = &cx.domain.methods[e.method.index()];
    let branch = &method.branches[e.branch];
    let eval = Evaluator::new(cx.domain, &cx.obs.states[at]);
    let eval = if place.pending_after.is_some() { eval.open_head(base, &method.head) } else { eval };
    let mark = env.mark();
    let mut found = |env: &mut Env| add_parent(&eval, env, m, place, out);
    let mut checked = |env: &mut Env| {
        for (t, v) in m.deferred {
            match eval.value(env, t, base) {
                Ok(x) if x == **v => {}
                Ok(_) => return ControlFlow::Continue(()),
                Err(err) => return Stop::fail(err),
            }
        }
        // Most entries have no elided child to check: no detour through `elided` then.
        if m.late.is_empty() { found(env) } else { elided(cx, env, e, slots, m.late, base, 0, &mut found) }
    };
    let flow = if m.early.is_empty() {
        eval.satisfy(env, &branch.pre, base, &mut checked)
    } else {
        elided(cx, env, e, slots, m.early, base, 0, &mut |env| eval.satisfy(env, &branch.pre, base, &mut checked))
    };
    env.undo(mark);
    match flow {
        ControlFlow::Break(Stop::Error(err)) => Err(*err),
        _ => Ok(()),
    }
}

/// Adds the parent the bindings in place give, unless an earlier branch holds for it.
fn add_parent(eval: &Evaluator<'_>, env: &mut Env, m: &Matched<'_>, place: &Place<'_>, out: &mut Vec<Parent>) -> Flow {
    let (e, base) = (m.e, m.base);
    let method = &eval.domain.methods[e.method.index()];
    let mut args = IntentionArgs::with_capacity(method.head.len());
    for t in method.head.iter() {
        match eval.try_value(env, t, base) {
            Ok(v) => args.push(v),
            Err(err) => return Stop::fail(err),
        }
    }
    let empty = match elided_args(eval, env, e, base, place) {
        Ok(empty) => empty,
        Err(err) => return Stop::fail(err),
    };
    match earlier_branch_holds(eval, env, e, &args, place.pending_after.is_some()) {
        Ok(true) => {}
        Ok(false) => {
            let parent = Parent { args, empty };
            if place.pending_after.is_some() {
                // Unfinished: one parent, with the arguments the satisfiers do not agree on
                // unknown; once every argument the children leave open is unknown, further
                // satisfiers change nothing.
                let Some(merged) = out.first_mut() else {
                    out.push(parent);
                    return ControlFlow::Continue(());
                };
                merge(merged, &parent);
                if merged.args.iter().zip(m.fixed).all(|(a, f)| *f || a.is_none()) {
                    merged.empty.iter_mut().flat_map(|a| a.iter_mut()).for_each(|a| *a = None);
                    return ControlFlow::Break(Stop::Done);
                }
            } else if !out.contains(&parent) {
                out.push(parent);
            }
        }
        Err(err) => return Stop::fail(err),
    }
    ControlFlow::Continue(())
}

/// The arguments of the entry's elided children that are observed empty.
fn elided_args(
    eval: &Evaluator<'_>,
    env: &Env,
    e: &CauseEntry,
    base: usize,
    place: &Place<'_>,
) -> Result<Box<[Args]>, EvalError> {
    // Most entries elide nothing: no collecting then.
    if e.elided.is_empty() {
        return Ok(Box::default());
    }
    let observed = e.elided.iter().filter(|(i, _)| place.observed(*i));
    observed.map(|(_, template)| template.args.iter().map(|t| eval.try_value(env, t, base)).collect()).collect()
}

/// Leaves unknown the arguments of `merged` that `other` gives another value.
fn merge(merged: &mut Parent, other: &Parent) {
    let args = merged.args.iter_mut().zip(other.args.iter());
    let empty = merged.empty.iter_mut().zip(other.empty.iter()).flat_map(|(a, b)| a.iter_mut().zip(b.iter()));
    for (a, b) in args.chain(empty) {
        if a != b {
            *a = None;
        }
    }
}

/// SHOP's if-then-else: the branch applies only if no earlier branch's precondition holds
/// for the same (ground) task.
fn earlier_branch_holds(
    eval: &Evaluator<'_>,
    env: &mut Env,
    e: &CauseEntry,
    args: &[Option<Value>],
    unfinished: bool,
) -> Result<bool, EvalError> {
    if e.branch == 0 {
        return Ok(false);
    }
    let method = &eval.domain.methods[e.method.index()];
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut result = Ok(false);
    let mut head_ok = true;
    for (t, a) in method.head.iter().zip(args) {
        if let Some(v) = a {
            match eval.unify_in_fresh_frame(env, t, base, v) {
                Ok(true) => {}
                Ok(false) => head_ok = false,
                Err(err) => result = Err(err),
            }
        }
    }
    if head_ok && result.is_ok() {
        for earlier in &method.branches[..e.branch] {
            // Whether it holds may depend on a parameter not known yet (an unfinished parent):
            // then it does not rule this branch out.
            if unfinished && crate::logic::mentions_unbound(env, &earlier.pre, base, &method.head) {
                continue;
            }
            match eval.holds(env, &earlier.pre, base) {
                Ok(true) => {
                    result = Ok(true);
                    break;
                }
                Ok(false) => {}
                Err(err) => {
                    result = Err(err);
                    break;
                }
            }
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result
}

/// Where the elided children of a derivation stand: before the next kept child, or after the
/// last leaf; with interleaving, in any state from `from` on up to that place.
struct Slots<'a> {
    child_starts: &'a [usize],
    k: usize,
    from: usize,
    /// For an unfinished parent, its head: an elided child that needs a head parameter only
    /// later subtasks fix cannot be checked yet, and is taken to be empty.
    head: Option<&'a [Term]>,
}

/// Which elided children are checked before the precondition, and which after. Top down, a
/// task's parameters are known before its precondition is; bottom up, a parameter that only
/// an elided child passes on (`(get-to ?veh ?place)` left empty) is not, and a negated literal
/// on it would fail for the wrong reason. So a child whose arguments are all known from the
/// kept children, or head parameters not yet known, and that fixes at least one of the
/// latter, comes first; the others need the precondition's bindings and come after it.
fn elided_order(
    eval: &Evaluator<'_>,
    env: &Env,
    method: &crate::ir::Method,
    e: &CauseEntry,
    base: usize,
    place: &Place<'_>,
) -> (SmallVec<[usize; 2]>, SmallVec<[usize; 2]>) {
    if e.elided.is_empty() {
        return Default::default();
    }
    let in_head = |v: &crate::ir::VarId| method.head.iter().any(|h| matches!(h, Term::Var(x) if x == v));
    let known = |t: &Term| known(eval, env, t, base);
    (0..e.elided.len()).filter(|&i| place.observed(e.elided[i].0)).partition(|&i| {
        let args = &e.elided[i].1.args;
        let fixes = args.iter().any(|t| matches!(t, Term::Var(v) if in_head(v)) && !known(t));
        fixes && args.iter().all(|t| known(t) || matches!(t, Term::Var(v) if in_head(v)))
    })
}

/// Whether a term of the frame at `base` has a value: a variable or constant is looked at, not
/// copied; a hook call has to be evaluated.
fn known(eval: &Evaluator<'_>, env: &Env, t: &Term, base: usize) -> bool {
    match t {
        Term::Const(_) => true,
        Term::Var(v) => env.value(base + v.0 as usize).is_some(),
        Term::Call(_) => eval.try_value(env, t, base).is_ok_and(|v| v.is_some()),
    }
}

/// Checks, one after another, that the elided children `which` can decompose to nothing in a
/// state where they may stand.
#[allow(clippy::too_many_arguments)]
fn elided(
    cx: &Cx<'_>,
    env: &mut Env,
    e: &CauseEntry,
    slots: &Slots<'_>,
    which: &[usize],
    base: usize,
    i: usize,
    done: &mut dyn FnMut(&mut Env) -> Flow,
) -> Flow {
    let Some(&index) = which.get(i) else { return done(env) };
    let (at, template) = &e.elided[index];
    let open = |t: &Term| {
        matches!(t, Term::Var(v) if env.value(base + v.0 as usize).is_none()
        && slots.head.is_some_and(|h| h.iter().any(|x| matches!(x, Term::Var(y) if y == v))))
    };
    if template.args.iter().any(open) {
        return elided(cx, env, e, slots, which, base, i + 1, done);
    }
    let place = slots.child_starts.get(*at).copied().unwrap_or(slots.k);
    let positions = [slots.from, place];
    let earliest = usize::from(slots.from >= place);
    for &position in &positions[earliest..] {
        let state = &cx.obs.states[position];
        let tables = (cx.domain, &cx.causes.nullable[..], &cx.empty);
        let flow = super::empty::empty(tables, (state, position as u32), env, template, base, 0, &mut |env| {
            elided(cx, env, e, slots, which, base, i + 1, done)
        });
        if flow.is_break() {
            return flow;
        }
    }
    ControlFlow::Continue(())
}
