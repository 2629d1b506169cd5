//! Problems checked against a compiled domain: the initial state (for HDDL, the objects' types
//! first), the initial network with its parameters, and the goal.

use rustc_hash::FxHashSet;

use super::CheckError;
use super::lower::{Lowerer, Scope, constant, hook_kind, spellings, unknown_task};
use crate::hooks::Hooks;
use crate::ir::{self, Symbol, Term};
use crate::source::TYPE_PREDICATE;
use crate::suggest::closest;
use crate::syntax::ast;

/// Checks a problem against its (checked) domain. Hook calls with constant arguments in facts
/// and tasks (`(vector 1 2 3)`) are computed here, once.
pub fn lower_problem(
    problem: &ast::Problem,
    domain: &ir::Domain,
    hooks: &Hooks,
) -> Result<ir::Problem, Vec<CheckError>> {
    let mut errors = Vec::new();
    let mut facts = type_facts(problem, domain, &mut errors);
    for fact in &problem.facts {
        if let Some(args) = ground_args(&fact.args, "facts", hooks, &mut errors) {
            facts.push(ir::Fact { pred: Symbol::intern(&fact.name.text), args });
        }
    }
    let mut cx = Lowerer::over(domain, hooks);
    let (tasks, bindings) = if problem.params.is_empty() {
        (lower_ground_network(&problem.tasks, domain, hooks, &mut errors), None)
    } else {
        let mut scope = Scope::new();
        for p in &problem.params {
            scope.var(p);
        }
        let cond = problem.bindings.as_ref().map_or(Some(ir::Cond::And(Box::new([]))), |c| cx.cond(c, &mut scope));
        let tasks = super::network::lower(&problem.tasks, &mut |atom| cx.subtask(atom, &mut scope));
        let tasks = tasks.unwrap_or_else(|e| {
            errors.push(e);
            None
        });
        (tasks, cond.map(|cond| ir::Clause { vars: scope.vars, cond }))
    };
    let goal = problem.goal.as_ref().and_then(|g| {
        let mut scope = Scope::new();
        let cond = cx.cond(g, &mut scope)?;
        Some(ir::Clause { vars: scope.vars, cond })
    });
    let (added, hooks_added) = cx.added(domain);
    for (p, at) in added {
        errors.push(CheckError::UnknownPredicate {
            name: p.name.to_string(),
            arity: p.arity,
            domain: domain.name.to_string(),
            span: at.unwrap_or(problem.span),
        });
    }
    debug_assert!(!hooks_added, "HDDL conditions call no hooks");
    errors.append(&mut cx.errors);
    match tasks {
        Some(tasks) if errors.is_empty() => Ok(ir::Problem {
            name: Symbol::intern(&problem.name.text),
            facts,
            tasks,
            bindings,
            goal,
            spelling: spellings(&problem.spellings.objects),
        }),
        _ => Err(errors),
    }
}

/// `(:type OBJECT T)` for the domain's constants and the problem's objects, for each type T of
/// theirs and its ancestors; an object that repeats a constant (IPC files do) adds nothing new.
fn type_facts(problem: &ast::Problem, domain: &ir::Domain, errors: &mut Vec<CheckError>) -> Vec<ir::Fact> {
    let pred = Symbol::intern(TYPE_PREDICATE);
    let mut seen: FxHashSet<(Symbol, Symbol)> = FxHashSet::default();
    let mut facts = Vec::new();
    let mut add = |object: Symbol, ty: Symbol, facts: &mut Vec<ir::Fact>| {
        for &a in domain.types.ancestors.get(&ty).into_iter().flatten() {
            if seen.insert((object, a)) {
                facts.push(ir::Fact { pred, args: Box::new([ir::Value::Sym(object), ir::Value::Sym(a)]) });
            }
        }
    };
    for &(c, t) in &domain.types.constants {
        add(c, t, &mut facts);
    }
    for o in &problem.objects {
        let ty = Symbol::intern(&o.ty.text);
        if !domain.types.ancestors.contains_key(&ty) {
            let help = match closest(&o.ty.text, domain.types.ancestors.keys().map(|t| t.as_str())) {
                Some(s) => format!("did you mean `{s}`?"),
                None => "declare it in the domain's `(:types …)`".to_string(),
            };
            errors.push(CheckError::UnknownType {
                name: o.ty.text.to_string(),
                domain: domain.name.to_string(),
                span: o.ty.span,
                help,
            });
            continue;
        }
        add(Symbol::intern(&o.name.text), ty, &mut facts);
    }
    facts
}

fn ground_args(
    args: &[ast::Term],
    what: &'static str,
    hooks: &Hooks,
    errors: &mut Vec<CheckError>,
) -> Option<Box<[ir::Value]>> {
    let mut out = Vec::with_capacity(args.len());
    for arg in args {
        if let Some(v) = fold(arg, what, hooks, errors) {
            out.push(v);
        }
    }
    (out.len() == args.len()).then(|| out.into())
}

/// A constant, or a hook call on constants computed now.
fn fold(term: &ast::Term, what: &'static str, hooks: &Hooks, errors: &mut Vec<CheckError>) -> Option<ir::Value> {
    let ast::Term::Call(call) = term else {
        let c = constant(term);
        if c.is_none() {
            errors.push(CheckError::NotGround { what, span: term.span() });
        }
        return c;
    };
    let Some(hook) = hooks.get(Symbol::intern(&call.hook.text)) else {
        let help = match closest(&call.hook.text, hooks.iter().map(|h| h.name.as_str())) {
            Some(s) => format!("did you mean `{s}`?"),
            None => "`htnc hooks` lists the built-in hooks".to_string(),
        };
        errors.push(CheckError::UnknownHook { name: call.hook.text.to_string(), span: call.hook.span, help });
        return None;
    };
    if !hook.arity.accepts(call.args.len()) {
        errors.push(CheckError::HookArity {
            name: call.hook.text.to_string(),
            expected: hook.arity.to_string(),
            found: call.args.len(),
            span: call.span,
        });
        return None;
    }
    let crate::hooks::Implementation::Function(f) = &hook.f else {
        errors.push(hook_kind(&call.hook.text, hook.kind(), call.span));
        return None;
    };
    let args = ground_args(&call.args, what, hooks, errors)?;
    match f(&args) {
        Ok(v) if !v.is_finite() => {
            let message = format!("returned a value with a number that is not finite ({v})");
            errors.push(CheckError::ConstantHookFailed { hook: call.hook.text.to_string(), span: call.span, message });
            None
        }
        Ok(v) => Some(v),
        Err(e) => {
            errors.push(CheckError::ConstantHookFailed {
                hook: call.hook.text.to_string(),
                span: call.span,
                message: e.0,
            });
            None
        }
    }
}

fn lower_ground_network(
    net: &ast::Network,
    domain: &ir::Domain,
    hooks: &Hooks,
    errors: &mut Vec<CheckError>,
) -> Option<ir::Network> {
    let lowered = super::network::lower(net, &mut |atom| {
        let name = Symbol::intern(&atom.name.text);
        let Some(task) = domain.task(name) else {
            errors.push(unknown_task(&atom.name, domain.tasks.iter().map(|t| t.name.as_str())));
            return None;
        };
        let def = &domain.tasks[task.index()];
        if def.arity != atom.args.len() {
            errors.push(CheckError::ArityMismatch {
                name: atom.name.text.to_string(),
                expected: def.arity,
                found: atom.args.len(),
                span: atom.span,
                defined: def.span,
            });
            return None;
        }
        let args = ground_args(&atom.args, "tasks", hooks, errors)?;
        Some(ir::TaskTemplate { task, args: args.iter().cloned().map(Term::Const).collect(), span: atom.span })
    });
    lowered.unwrap_or_else(|e| {
        errors.push(e);
        None
    })
}
