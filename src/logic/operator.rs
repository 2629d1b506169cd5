//! Applying operators: ground effects from the first satisfier, apply, undo.

use std::ops::ControlFlow;

use super::facts::Args;
use super::{Env, EvalError, Evaluator, State, Stop};
use crate::ir::{Cond, Domain, OperatorId, PredId, Value};

/// The ground effects of one operator application.
#[derive(Clone, Debug, PartialEq)]
pub struct Effects {
    /// Facts to delete (first).
    pub delete: GroundAtoms,
    /// Facts to add (then).
    pub add: GroundAtoms,
    /// The operator's cost for these bindings.
    pub cost: f64,
}

/// Ground atoms by predicate.
pub type GroundAtoms = Vec<(PredId, Args)>;

/// What `State::apply` changed, to put it back exactly.
#[derive(Clone, Debug, Default)]
pub struct Undo {
    removed: Vec<(PredId, u32, Args)>,
    added: Vec<(PredId, Args)>,
}

/// The effects of applying `op` with these head arguments, using the first satisfier of its
/// precondition as SHOP does; `None` when the precondition does not hold.
pub fn effects(domain: &Domain, state: &State, op: OperatorId, args: &[Value]) -> Result<Option<Effects>, EvalError> {
    effects_in(&Evaluator::new(domain, state), op, args)
}

/// `effects` with the evaluator's order of satisfiers.
pub fn effects_in(eval: &Evaluator<'_>, op: OperatorId, args: &[Value]) -> Result<Option<Effects>, EvalError> {
    let op = &eval.domain.operators[op.index()];
    let mut env = Env::new();
    let base = env.push_frame(op.vars.len());
    for (t, v) in op.head.iter().zip(args) {
        if !eval.unify_in_fresh_frame(&mut env, t, base, v)? {
            return Ok(None);
        }
    }
    let mut result: Option<Result<Effects, EvalError>> = None;
    let flow = eval.satisfy(&mut env, &op.pre, base, &mut |env| {
        let ground = |atoms: &[crate::ir::Atom], env: &Env| -> Result<GroundAtoms, EvalError> {
            atoms
                .iter()
                .map(|a| Ok((a.pred, a.args.iter().map(|t| eval.value(env, t, base)).collect::<Result<Args, _>>()?)))
                .collect()
        };
        let cost = eval.value(env, &op.cost, base).and_then(|c| match c.as_f64() {
            Some(c) if c.is_finite() => Ok(c),
            _ => Err(EvalError::NotNumber { span: op.span, value: c.to_string() }),
        });
        result = Some(
            cost.and_then(|cost| Ok(Effects { delete: ground(&op.delete, env)?, add: ground(&op.add, env)?, cost })),
        );
        ControlFlow::Break(Stop::Done)
    });
    if let ControlFlow::Break(Stop::Error(e)) = flow {
        return Err(*e);
    }
    result.transpose()
}

/// The first conjunct of an operator's precondition that fails (for "why not applicable"),
/// as an index into its top-level conjunction.
pub fn failing_conjunct(
    domain: &Domain,
    state: &State,
    op: OperatorId,
    args: &[Value],
) -> Result<Option<usize>, EvalError> {
    let op = &domain.operators[op.index()];
    let eval = Evaluator::new(domain, state);
    let conjuncts: Vec<&Cond> = match &op.pre {
        Cond::And(items) => items.iter().collect(),
        other => vec![other],
    };
    for n in 1..=conjuncts.len() {
        let prefix = Cond::And(conjuncts[..n].iter().map(|c| (*c).clone()).collect());
        let mut env = Env::new();
        let base = env.push_frame(op.vars.len());
        let mut head_ok = true;
        for (t, v) in op.head.iter().zip(args) {
            head_ok &= eval.unify_in_fresh_frame(&mut env, t, base, v)?;
        }
        if !head_ok || !eval.holds(&mut env, &prefix, base)? {
            return Ok(Some(n - 1));
        }
    }
    Ok(None)
}

/// The first failing literal of an operator's precondition, printed, with the head's
/// bindings (`(at ?x)` with `?x = a`), to say why an action does not apply.
pub fn failing_literal(domain: &Domain, state: &State, op: OperatorId, args: &[Value]) -> Result<String, EvalError> {
    let operator = &domain.operators[op.index()];
    let printer = crate::ir::print::Printer { domain, vars: &operator.vars };
    let literal = match failing_conjunct(domain, state, op, args)? {
        Some(i) => match &operator.pre {
            crate::ir::Cond::And(items) => printer.cond(&items[i]),
            other => printer.cond(other),
        },
        None => printer.cond(&operator.pre),
    };
    let bindings: Vec<String> = operator
        .head
        .iter()
        .zip(args)
        .filter_map(|(t, v)| match t {
            crate::ir::Term::Var(var) => Some(format!("?{} = {v}", operator.vars.names[var.0 as usize])),
            _ => None,
        })
        .collect();
    Ok(if bindings.is_empty() { literal } else { format!("{literal}` with `{}", bindings.join(", ")) })
}

impl State {
    /// Applies effects: deletes, then adds. Returns what to undo.
    pub fn apply(&mut self, effects: &Effects) -> Undo {
        let mut undo = Undo::default();
        for (p, args) in &effects.delete {
            if let Some(at) = self.remove(*p, args) {
                undo.removed.push((*p, at, args.clone()));
            }
        }
        for (p, args) in &effects.add {
            if self.insert(*p, args.clone()) {
                undo.added.push((*p, args.clone()));
            }
        }
        undo
    }

    /// Reverts an `apply`.
    pub fn undo(&mut self, undo: Undo) {
        for (p, args) in undo.added.into_iter().rev() {
            self.remove_added(p, &args);
        }
        for (p, at, args) in undo.removed.into_iter().rev() {
            self.restore(p, at, args);
        }
    }
}
