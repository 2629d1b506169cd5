//! Condition evaluation: SHOP-style backtracking over bindings, axioms by backward chaining.
//!
//! Evaluation is continuation-passing: each solution is handed to a continuation while its
//! bindings are in place, and undone afterwards, so no binding set or state is ever copied.

use std::ops::ControlFlow;

use smallvec::SmallVec;

use super::EvalError;
use super::env::Env;
use super::state::State;
use crate::hooks::Implementation;
use crate::ir::{Atom, Axiom, Cond, Domain, HookCall, Term, Value};

/// Axiom calls nested deeper than this are taken to be an infinite recursion.
pub const MAX_AXIOM_DEPTH: usize = 512;

/// Why evaluation stopped early.
#[derive(Debug)]
pub enum Stop {
    /// The continuation asked to stop (e.g. the first solution was enough).
    Done,
    /// Evaluation failed. Boxed: every continuation returns a `Flow`, and a small one comes
    /// back in registers.
    Error(Box<EvalError>),
}

impl Stop {
    /// Stops evaluation with an error.
    pub fn fail(e: EvalError) -> Flow {
        ControlFlow::Break(Stop::Error(Box::new(e)))
    }
}

/// What a continuation returns.
pub type Flow = ControlFlow<Stop>;

/// A term resolved in a frame: a value, or an unbound variable's cell.
#[derive(Clone, Debug)]
enum Resolved {
    Val(Value),
    Var(usize),
}

/// The order in which the satisfiers of an atom are tried: facts in the state's order, then
/// what its axioms prove.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SatisfierOrder {
    /// Axioms in declaration order.
    #[default]
    Declaration,
    /// Axioms last declared first, as SHOP3's theorem prover returns them
    /// (`do-conjunct-from-axioms` puts each axiom's answers before the earlier axioms').
    Shop3,
}

impl SatisfierOrder {
    /// A domain's own order: SHOP3's for a SHOP2 file read as it is, declaration otherwise.
    pub fn of(domain: &Domain) -> SatisfierOrder {
        match domain.language {
            crate::source::Language::Shop2 => SatisfierOrder::Shop3,
            _ => SatisfierOrder::Declaration,
        }
    }
}

/// Evaluates conditions of one domain in one state.
#[derive(Clone, Copy)]
pub struct Evaluator<'a> {
    /// The domain (axioms, hooks).
    pub domain: &'a Domain,
    /// The state.
    pub state: &'a State,
    order: SatisfierOrder,
    /// A clause frame and its head: a negation over a head parameter still unbound there
    /// holds (see [`Evaluator::open_head`]).
    open: Option<(usize, &'a [Term])>,
}

impl<'a> Evaluator<'a> {
    /// An evaluator for a state, trying satisfiers in the domain's own order.
    pub fn new(domain: &'a Domain, state: &'a State) -> Self {
        Evaluator { domain, state, order: SatisfierOrder::of(domain), open: None }
    }

    /// The same evaluator, reading a negation that mentions a head parameter of the clause at
    /// `base` not yet bound as holding: some value of it may make the negated condition false.
    /// Bottom up, a task whose later subtasks are not observed yet (`explain --prefix`) has
    /// parameters only those subtasks fix; top down they would be known, so a literal such as
    /// `(not (atloc ?obj ?place))` must not fail merely for the lack of `?place`.
    pub fn open_head(self, base: usize, head: &'a [Term]) -> Self {
        Evaluator { open: Some((base, head)), ..self }
    }

    /// Whether a condition mentions a head parameter left open (see `open_head`), also from
    /// inside an axiom it was passed to: `(can-lift ?person ?obj)` with `?obj` open must not
    /// fail on the axiom's `(not (equal ?person ?obj))`.
    fn mentions_open(&self, env: &Env, cond: &Cond, base: usize) -> bool {
        self.open.is_some_and(|open| mentions_open_in(env, cond, base, open))
    }

    /// An evaluator for a state, trying satisfiers in `order`.
    pub fn in_order(domain: &'a Domain, state: &'a State, order: SatisfierOrder) -> Self {
        Evaluator { domain, state, order, open: None }
    }

    /// Calls `k` once per solution of `cond`, with the frame at `base` bound accordingly.
    pub fn satisfy(&self, env: &mut Env, cond: &Cond, base: usize, k: &mut dyn FnMut(&mut Env) -> Flow) -> Flow {
        self.cond(env, cond, base, 0, k)
    }

    /// Whether `cond` has at least one solution (bindings are undone either way).
    pub fn holds(&self, env: &mut Env, cond: &Cond, base: usize) -> Result<bool, EvalError> {
        let mark = env.mark();
        let flow = self.satisfy(env, cond, base, &mut |_| ControlFlow::Break(Stop::Done));
        env.undo(mark);
        match flow {
            ControlFlow::Continue(()) => Ok(false),
            ControlFlow::Break(Stop::Done) => Ok(true),
            ControlFlow::Break(Stop::Error(e)) => Err(*e),
        }
    }

    /// Whether two variable-or-constant terms are equal, when both have values (without
    /// cloning them); `None` when either is unbound or a call.
    fn known_equal(&self, env: &Env, a: &Term, b: &Term, base: usize) -> Option<bool> {
        let (x, y) = match (a, b) {
            (Term::Var(va), Term::Var(vb)) => (env.value(base + va.0 as usize)?, env.value(base + vb.0 as usize)?),
            (Term::Var(va), c) | (c, Term::Var(va)) => (env.value(base + va.0 as usize)?, constant(c)?),
            (c, d) => (constant(c)?, constant(d)?),
        };
        Some(x == y)
    }

    /// Unifies a term of the frame at `a_base` with a term of the frame at `b_base`.
    pub fn unify(&self, env: &mut Env, a: &Term, a_base: usize, b: &Term, b_base: usize) -> Result<bool, EvalError> {
        let ra = self.resolve(env, a, a_base)?;
        let rb = self.resolve(env, b, b_base)?;
        Ok(unify_resolved(env, &ra, &rb))
    }

    /// Unifies a term with a value.
    pub fn unify_with(&self, env: &mut Env, t: &Term, base: usize, v: &Value) -> Result<bool, EvalError> {
        // Compare in place; only a binding needs a copy of the value.
        Ok(match t {
            Term::Const(c) => c == v,
            Term::Var(var) => env.unify_value(base + var.0 as usize, v),
            Term::Call(call) => self.call(env, call, base)? == *v,
        })
    }

    /// Unifies a term of a frame just opened (nothing marked since) with a value: like
    /// `unify_with`, but the frame's own bindings leave no trail entry.
    pub fn unify_in_fresh_frame(&self, env: &mut Env, t: &Term, base: usize, v: &Value) -> Result<bool, EvalError> {
        match t {
            Term::Var(var) => Ok(env.bind_in_fresh_frame(base + var.0 as usize, v)),
            _ => self.unify_with(env, t, base, v),
        }
    }

    /// The value of a term if it is bound, `None` if it is an unbound variable.
    pub fn try_value(&self, env: &Env, term: &Term, base: usize) -> Result<Option<Value>, EvalError> {
        Ok(match self.resolve(env, term, base)? {
            Resolved::Val(v) => Some(v),
            Resolved::Var(_) => None,
        })
    }

    /// Evaluates a term to a value; every variable in it must be bound.
    pub fn value(&self, env: &Env, term: &Term, base: usize) -> Result<Value, EvalError> {
        match self.resolve(env, term, base)? {
            Resolved::Val(v) => Ok(v),
            Resolved::Var(_) => Err(EvalError::Unbound { span: term_span(term) }),
        }
    }

    fn resolve(&self, env: &Env, term: &Term, base: usize) -> Result<Resolved, EvalError> {
        Ok(match term {
            Term::Const(v) => Resolved::Val(v.clone()),
            Term::Var(v) => {
                let cell = env.deref(base + v.0 as usize);
                match env.value(cell) {
                    Some(v) => Resolved::Val(v.clone()),
                    None => Resolved::Var(cell),
                }
            }
            Term::Call(call) => Resolved::Val(self.call(env, call, base)?),
        })
    }

    /// The values of a hook call's arguments, all of which must be bound.
    fn arguments(&self, env: &Env, call: &HookCall, base: usize) -> Result<SmallVec<[Value; 4]>, EvalError> {
        let mut args: SmallVec<[Value; 4]> = SmallVec::with_capacity(call.args.len());
        for a in call.args.iter() {
            match self.resolve(env, a, base)? {
                Resolved::Val(v) => args.push(v),
                Resolved::Var(_) => {
                    let hook = self.domain.hooks[call.hook.index()].name.to_string();
                    return Err(EvalError::UnboundHookArgument { hook, span: call.span });
                }
            }
        }
        Ok(args)
    }

    fn hook_error(&self, call: &HookCall, args: &[Value], message: String) -> EvalError {
        let hook = self.domain.hooks[call.hook.index()].name.to_string();
        EvalError::Hook { hook, span: call.span, args: render(args), message }
    }

    /// Calls a hook on the values of its arguments (a test's answer is a boolean value).
    pub fn call(&self, env: &Env, call: &HookCall, base: usize) -> Result<Value, EvalError> {
        let args = self.arguments(env, call, base)?;
        let result = match &self.domain.hooks[call.hook.index()].f {
            Implementation::Function(f) => f(&args),
            Implementation::Test(t) => t(&args).map(Value::Bool),
        };
        match result {
            Ok(v) if !v.is_finite() => {
                Err(self.hook_error(call, &args, format!("returned a value with a number that is not finite ({v})")))
            }
            Ok(v) => Ok(v),
            Err(e) => Err(self.hook_error(call, &args, e.0)),
        }
    }

    /// Runs a test hook.
    fn test(&self, env: &Env, call: &HookCall, base: usize) -> Result<bool, EvalError> {
        let args = self.arguments(env, call, base)?;
        match &self.domain.hooks[call.hook.index()].f {
            Implementation::Test(t) => t(&args).map_err(|e| self.hook_error(call, &args, e.0)),
            // The checker only compiles test hooks as conditions.
            Implementation::Function(_) => Err(self.hook_error(call, &args, "is a function, not a test".to_string())),
        }
    }

    fn cond(&self, env: &mut Env, cond: &Cond, base: usize, depth: usize, k: &mut dyn FnMut(&mut Env) -> Flow) -> Flow {
        match cond {
            Cond::And(items) => self.and(env, items, base, depth, k),
            Cond::Or(items) => {
                for item in items.iter() {
                    self.cond(env, item, base, depth, k)?;
                }
                ControlFlow::Continue(())
            }
            Cond::Not(inner) => {
                // `(not (equal a b))` on two known values is a comparison: no trail, no closure.
                if let Cond::Equal(a, b) = inner.as_ref()
                    && let Some(same) = self.known_equal(env, a, b, base)
                {
                    return if same { ControlFlow::Continue(()) } else { k(env) };
                }
                if self.mentions_open(env, inner, base) {
                    return k(env);
                }
                let mark = env.mark();
                let flow = self.cond(env, inner, base, depth, &mut |_| ControlFlow::Break(Stop::Done));
                env.undo(mark);
                match flow {
                    ControlFlow::Continue(()) => k(env),
                    ControlFlow::Break(Stop::Done) => ControlFlow::Continue(()),
                    err => err,
                }
            }
            Cond::Forall(a, b) => {
                let mark = env.mark();
                let flow = self.cond(env, a, base, depth, &mut |env| {
                    let inner = env.mark();
                    let found = self.cond(env, b, base, depth, &mut |_| ControlFlow::Break(Stop::Done));
                    env.undo(inner);
                    match found {
                        // A binding of `a` without `b`: the forall fails.
                        ControlFlow::Continue(()) => ControlFlow::Break(Stop::Done),
                        ControlFlow::Break(Stop::Done) => ControlFlow::Continue(()),
                        err => err,
                    }
                });
                env.undo(mark);
                match flow {
                    ControlFlow::Continue(()) => k(env),
                    ControlFlow::Break(Stop::Done) => ControlFlow::Continue(()),
                    err => err,
                }
            }
            Cond::Atom(atom) => self.atom(env, atom, base, depth, k),
            Cond::Equal(a, b) => {
                // Two known values: a comparison, without trail or copies.
                match self.known_equal(env, a, b, base) {
                    Some(true) => return k(env),
                    Some(false) => return ControlFlow::Continue(()),
                    None => {}
                }
                let (ra, rb) = match (self.resolve(env, a, base), self.resolve(env, b, base)) {
                    (Ok(ra), Ok(rb)) => (ra, rb),
                    (Err(e), _) | (_, Err(e)) => return Stop::fail(e),
                };
                let mark = env.mark();
                let ok = unify_resolved(env, &ra, &rb);
                let flow = if ok { k(env) } else { ControlFlow::Continue(()) };
                env.undo(mark);
                flow
            }
            Cond::Assign(var, term, span) => {
                let v = match self.resolve(env, term, base) {
                    Ok(Resolved::Val(v)) => v,
                    Ok(Resolved::Var(_)) => {
                        return Stop::fail(EvalError::Unbound { span: *span });
                    }
                    Err(e) => return Stop::fail(e),
                };
                let mark = env.mark();
                let flow = if env.unify_value(base + var.0 as usize, &v) { k(env) } else { ControlFlow::Continue(()) };
                env.undo(mark);
                flow
            }
            Cond::Bound(var) => {
                if env.value(base + var.0 as usize).is_some() {
                    k(env)
                } else {
                    ControlFlow::Continue(())
                }
            }
            Cond::Test(call) => match self.test(env, call, base) {
                Ok(true) => k(env),
                Ok(false) => ControlFlow::Continue(()),
                Err(e) => Stop::fail(e),
            },
        }
    }

    fn and(
        &self,
        env: &mut Env,
        items: &[Cond],
        base: usize,
        depth: usize,
        k: &mut dyn FnMut(&mut Env) -> Flow,
    ) -> Flow {
        match items {
            [] => k(env),
            [only] => self.cond(env, only, base, depth, k),
            [first, rest @ ..] => self.cond(env, first, base, depth, &mut |env| self.and(env, rest, base, depth, k)),
        }
    }

    fn atom(&self, env: &mut Env, atom: &Atom, base: usize, depth: usize, k: &mut dyn FnMut(&mut Env) -> Flow) -> Flow {
        // Literals rarely have more than a few arguments: keep them off the heap.
        let mut args: SmallVec<[Resolved; 6]> = SmallVec::with_capacity(atom.args.len());
        for t in atom.args.iter() {
            match self.resolve(env, t, base) {
                Ok(r) => args.push(r),
                Err(e) => return Stop::fail(e),
            }
        }
        let facts = self.state.facts_of(atom.pred);
        if facts.is_empty() {
            // Only axioms can prove it (no copies of the arguments for a lookup).
        } else if args.iter().all(|a| matches!(a, Resolved::Val(_))) {
            // Ground: one hash lookup instead of a scan, by the values themselves.
            let ground = args.iter().map(|a| match a {
                Resolved::Val(v) => v,
                Resolved::Var(_) => unreachable!("checked ground above"),
            });
            if facts.contains_each(ground) {
                k(env)?;
            }
        } else {
            let each = |env: &mut Env, fact: &[Value], k: &mut dyn FnMut(&mut Env) -> Flow| {
                let mark = env.mark();
                let ok = args.iter().zip(fact.iter()).all(|(a, v)| match a {
                    Resolved::Val(x) => x == v,
                    Resolved::Var(c) => env.unify_value(*c, v),
                });
                let flow = if ok { k(env) } else { ControlFlow::Continue(()) };
                env.undo(mark);
                flow
            };
            match most_selective(facts, &args) {
                Some(slots) => facts.in_slots(slots).try_for_each(|f| each(env, f, k))?,
                None => facts.iter().try_for_each(|f| each(env, f, k))?,
            }
        }
        let axioms = &self.domain.axioms_of[atom.pred.index()];
        let mut prove =
            |ax: &crate::ir::AxiomId| self.axiom(env, &self.domain.axioms[ax.index()], &args, atom, depth + 1, k);
        match self.order {
            SatisfierOrder::Declaration => axioms.iter().try_for_each(&mut prove),
            SatisfierOrder::Shop3 => axioms.iter().rev().try_for_each(&mut prove),
        }
    }

    fn axiom(
        &self,
        env: &mut Env,
        ax: &Axiom,
        args: &[Resolved],
        call: &Atom,
        depth: usize,
        k: &mut dyn FnMut(&mut Env) -> Flow,
    ) -> Flow {
        // Each level of axiom recursion nests the continuations of the one above.
        crate::stack::deep(|| self.axiom_at(env, ax, args, call, depth, k))
    }

    fn axiom_at(
        &self,
        env: &mut Env,
        ax: &Axiom,
        args: &[Resolved],
        call: &Atom,
        depth: usize,
        k: &mut dyn FnMut(&mut Env) -> Flow,
    ) -> Flow {
        if depth > MAX_AXIOM_DEPTH {
            let pred = self.domain.predicates[ax.pred.index()].name.to_string();
            return Stop::fail(EvalError::AxiomDepth { pred, limit: MAX_AXIOM_DEPTH, span: call.span, axiom: ax.span });
        }
        let mark = env.mark();
        let frame = env.push_frame(ax.vars.len());
        let mut unified = true;
        for (t, a) in ax.head.iter().zip(args) {
            let head = match self.resolve(env, t, frame) {
                Ok(h) => h,
                Err(e) => {
                    env.undo(mark);
                    env.pop_frame(frame);
                    return Stop::fail(e);
                }
            };
            unified = match (&head, a) {
                // A variable of the axiom's new frame takes the caller's value.
                (Resolved::Var(c), Resolved::Val(v)) if *c >= frame => env.bind_in_fresh_frame(*c, v),
                _ => unify_resolved(env, &head, a),
            };
            if !unified {
                break;
            }
        }
        let mut flow = ControlFlow::Continue(());
        if unified {
            // If-then-else: the first tail with a solution is the only one used.
            for (_, tail) in &ax.branches {
                let mut any = false;
                flow = self.cond(env, tail, frame, depth, &mut |env| {
                    any = true;
                    k(env)
                });
                if flow.is_break() || any {
                    break;
                }
            }
        }
        env.undo(mark);
        env.pop_frame(frame);
        flow
    }
}

fn constant(t: &Term) -> Option<&Value> {
    match t {
        Term::Const(v) => Some(v),
        _ => None,
    }
}

fn unify_resolved(env: &mut Env, a: &Resolved, b: &Resolved) -> bool {
    match (a, b) {
        (Resolved::Val(x), Resolved::Val(y)) => x == y,
        (Resolved::Var(c), Resolved::Val(v)) | (Resolved::Val(v), Resolved::Var(c)) => env.unify_value(*c, v),
        (Resolved::Var(c), Resolved::Var(d)) => env.unify_cells(*c, *d),
    }
}

fn term_span(term: &Term) -> crate::source::Span {
    match term {
        Term::Call(c) => c.span,
        _ => crate::source::Span::default(),
    }
}

fn render(args: &[Value]) -> String {
    args.iter().map(Value::to_string).collect::<Vec<_>>().join(" ")
}

/// Whether a condition of the clause at `base` mentions one of its head parameters (`head`)
/// that is not bound.
pub fn mentions_unbound(env: &Env, cond: &Cond, base: usize, head: &[Term]) -> bool {
    mentions_open_in(env, cond, base, (base, head))
}

/// Whether a condition of the frame at `base` mentions, directly or through an alias (an
/// axiom's variable bound to its caller's), an unbound head parameter of the clause `open`.
fn mentions_open_in(env: &Env, cond: &Cond, base: usize, open: (usize, &[Term])) -> bool {
    let (open_base, head) = open;
    let is_open = |t: &Term| match t {
        Term::Var(v) => {
            let cell = env.deref(base + v.0 as usize);
            env.value(cell).is_none()
                && head.iter().any(|h| matches!(h, Term::Var(x) if env.deref(open_base + x.0 as usize) == cell))
        }
        _ => false,
    };
    let within = |c: &Cond| mentions_open_in(env, c, base, open);
    match cond {
        Cond::And(items) | Cond::Or(items) => items.iter().any(within),
        Cond::Not(inner) => within(inner),
        Cond::Forall(a, b) => within(a) || within(b),
        Cond::Atom(a) => a.args.iter().any(is_open),
        Cond::Equal(a, b) => is_open(a) || is_open(b),
        Cond::Assign(_, t, _) => is_open(t),
        Cond::Test(call) => call.args.iter().any(is_open),
        Cond::Bound(_) => false,
    }
}

/// Of the bound arguments of a literal, the one whose value the fewest facts share: those
/// facts, by slot (`None` when the facts are not indexed, or no argument is bound).
fn most_selective<'f>(facts: &'f crate::logic::Facts, args: &[Resolved]) -> Option<&'f [u32]> {
    // A few facts are scanned faster than looked up.
    if facts.len() <= 8 {
        return None;
    }
    let bound = args.iter().enumerate().filter_map(|(i, a)| match a {
        Resolved::Val(v) => facts.listed(i, v),
        Resolved::Var(_) => None,
    });
    bound.min_by_key(|slots| slots.len())
}
