//! Lowering: names become ids, conditions and networks are compiled, variables get slots.

use std::sync::Arc;

use indexmap::IndexMap;
use rustc_hash::FxHashMap;

use super::{CheckError, Checked};
use crate::hooks::{Hook, HookKind, Hooks};
use crate::ir::{self, HookId, PredId, Symbol, TaskId, TaskKind, Term, VarId, Vars};
use crate::source::Span;
use crate::suggest::closest;
use crate::syntax::ast;

/// Checks a domain and lowers it to IR. `facts` are the (predicate, arity) pairs of the
/// initial states checked alongside it, for the "can never hold" warning; `None` when no
/// problem is checked with the domain, so that initial states are unknown.
pub fn lower(domain: &ast::Domain, hooks: &Hooks, facts: Option<&[(Symbol, usize)]>) -> Checked {
    let mut cx = Lowerer::new(hooks);
    if domain.written_items == 0 {
        cx.errors.push(CheckError::EmptyDomain { name: domain.name.text.clone(), span: domain.span });
    }
    cx.declare_tasks(domain);
    for item in &domain.items {
        match item {
            ast::Item::Operator(op) => cx.lower_operator(op),
            ast::Item::Method(m) => cx.lower_method(m),
            ast::Item::Axiom(a) => cx.lower_axiom(a),
        }
    }
    for &(name, arity) in facts.unwrap_or_default() {
        let p = cx.pred(name, arity, Span::default());
        cx.produced[p.index()] = true;
    }
    cx.hooks_shadowing_predicates(facts.unwrap_or_default(), domain);
    cx.warn_unproduced(facts.is_some(), domain);
    cx.errors.sort_by_key(first_offset);
    let failed = cx.errors.iter().any(|e| !e.is_warning());
    let diagnostics = std::mem::take(&mut cx.errors);
    let domain = (!failed).then(|| cx.finish(Symbol::intern(&domain.name.text)));
    Checked { domain, diagnostics }
}

fn hook_kind(name: &str, kind: HookKind, span: Span) -> CheckError {
    match kind {
        HookKind::Test => CheckError::HookKind {
            name: name.to_string(),
            kind: "test",
            used_as: "a value",
            span,
            help: format!("a test holds or not: write it as a condition, `({name} …)` in a precondition"),
        },
        HookKind::Function => CheckError::HookKind {
            name: name.to_string(),
            kind: "function",
            used_as: "a condition",
            span,
            help: format!(
                "a function computes a value: compare it, e.g. `(> ({name} …) 0)`, or bind it, `(assign ?v ({name} …))`"
            ),
        },
    }
}

fn first_offset(e: &CheckError) -> usize {
    miette::Diagnostic::labels(e).and_then(|mut l| l.next()).map_or(0, |l| l.offset())
}

/// Checks a problem against its (checked) domain. Hook calls with constant arguments in facts
/// and tasks (`(vector 1 2 3)`) are computed here, once.
pub fn lower_problem(
    problem: &ast::Problem,
    domain: &ir::Domain,
    hooks: &Hooks,
) -> Result<ir::Problem, Vec<CheckError>> {
    let mut errors = Vec::new();
    let mut facts = Vec::with_capacity(problem.facts.len());
    for fact in &problem.facts {
        if let Some(args) = ground_args(&fact.args, "facts", hooks, &mut errors) {
            facts.push(ir::Fact { pred: Symbol::intern(&fact.name.text), args });
        }
    }
    let tasks = lower_ground_network(&problem.tasks, domain, hooks, &mut errors);
    match tasks {
        Some(tasks) if errors.is_empty() => Ok(ir::Problem { name: Symbol::intern(&problem.name.text), facts, tasks }),
        _ => Err(errors),
    }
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
        errors.push(CheckError::UnknownHook { name: call.hook.text.clone(), span: call.hook.span, help });
        return None;
    };
    if !hook.arity.accepts(call.args.len()) {
        errors.push(CheckError::HookArity {
            name: call.hook.text.clone(),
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
            errors.push(CheckError::ConstantHookFailed { hook: call.hook.text.clone(), span: call.span, message });
            None
        }
        Ok(v) => Some(v),
        Err(e) => {
            errors.push(CheckError::ConstantHookFailed { hook: call.hook.text.clone(), span: call.span, message: e.0 });
            None
        }
    }
}

fn constant(term: &ast::Term) -> Option<ir::Value> {
    match term {
        ast::Term::Symbol(n) => Some(ir::Value::sym(&n.text)),
        ast::Term::Int(i, _) => Some(ir::Value::Int(*i)),
        ast::Term::Float(f, _) => Some(ir::Value::Float(*f)),
        ast::Term::Var(_) | ast::Term::Call(_) => None,
    }
}

fn lower_ground_network(
    net: &ast::Network,
    domain: &ir::Domain,
    hooks: &Hooks,
    errors: &mut Vec<CheckError>,
) -> Option<ir::Network> {
    super::network::lower(net, &mut |atom| {
        let name = Symbol::intern(&atom.name.text);
        let Some(task) = domain.task(name) else {
            errors.push(unknown_task(&atom.name, domain.tasks.iter().map(|t| t.name.as_str())));
            return None;
        };
        let def = &domain.tasks[task.index()];
        if def.arity != atom.args.len() {
            errors.push(CheckError::ArityMismatch {
                name: atom.name.text.clone(),
                expected: def.arity,
                found: atom.args.len(),
                span: atom.span,
                defined: def.span,
            });
            return None;
        }
        let args = ground_args(&atom.args, "tasks", hooks, errors)?;
        Some(ir::TaskTemplate { task, args: args.iter().cloned().map(Term::Const).collect(), span: atom.span })
    })
}

fn unknown_task<'a>(name: &ast::Name, known: impl IntoIterator<Item = &'a str>) -> CheckError {
    let known: Vec<&str> = known.into_iter().collect();
    let help = match closest(&name.text, known.iter().copied()) {
        Some(s) => format!("did you mean `{s}`?"),
        None if name.text.starts_with('!') => format!("define it with `(:operator ({} …) PRE DELETE ADD)`", name.text),
        None => format!("define it with `(:method ({} …) PRE SUBTASKS)`", name.text),
    };
    CheckError::UnknownTask { name: name.text.clone(), span: name.span, help }
}

struct Lowerer<'a> {
    hooks: &'a Hooks,
    errors: Vec<CheckError>,
    tasks: Vec<ir::Task>,
    task_index: FxHashMap<Symbol, TaskId>,
    predicates: Vec<ir::Predicate>,
    pred_index: FxHashMap<(Symbol, usize), PredId>,
    /// Whether some fact, axiom or add effect can make the predicate true.
    produced: Vec<bool>,
    /// The first use of each predicate in a condition.
    used_at: Vec<Option<Span>>,
    hook_ids: IndexMap<Symbol, HookId>,
    domain_hooks: Vec<Arc<Hook>>,
    /// Literals that call a test hook, to check that no predicate shares its name.
    hook_literals: Vec<(Symbol, Span)>,
    /// Where each predicate is first produced (by an effect or an axiom head).
    produced_at: Vec<Option<Span>>,
    operators: Vec<ir::Operator>,
    methods: Vec<ir::Method>,
    axioms: Vec<ir::Axiom>,
}

/// Variables of one clause, with `forall` scopes.
struct Scope {
    vars: Vars,
    /// Visible names, innermost last.
    visible: Vec<(Symbol, VarId)>,
    bound: Vec<bool>,
}

impl Scope {
    fn new() -> Scope {
        Scope { vars: Vars::default(), visible: Vec::new(), bound: Vec::new() }
    }

    fn lookup(&self, name: Symbol) -> Option<VarId> {
        self.visible.iter().rev().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    fn fresh(&mut self, name: Symbol, span: Span) -> VarId {
        let v = VarId(self.vars.names.len() as u16);
        self.vars.names.push(name);
        self.vars.spans.push(span);
        self.bound.resize(self.vars.names.len(), false);
        self.visible.push((name, v));
        v
    }

    /// Snapshots of `bound` may predate variables created since; both helpers allow for that.
    fn is_bound(&self, v: VarId) -> bool {
        self.bound.get(v.0 as usize).copied().unwrap_or(false)
    }

    fn set_bound(&mut self, v: VarId) {
        if self.bound.len() <= v.0 as usize {
            self.bound.resize(v.0 as usize + 1, false);
        }
        self.bound[v.0 as usize] = true;
    }

    fn var(&mut self, name: &ast::Name) -> VarId {
        let sym = Symbol::intern(&name.text);
        self.lookup(sym).unwrap_or_else(|| self.fresh(sym, name.span))
    }
}

impl<'a> Lowerer<'a> {
    fn new(hooks: &'a Hooks) -> Self {
        Lowerer {
            hooks,
            errors: Vec::new(),
            tasks: Vec::new(),
            task_index: FxHashMap::default(),
            predicates: Vec::new(),
            pred_index: FxHashMap::default(),
            produced: Vec::new(),
            used_at: Vec::new(),
            hook_ids: IndexMap::new(),
            domain_hooks: Vec::new(),
            hook_literals: Vec::new(),
            produced_at: Vec::new(),
            operators: Vec::new(),
            methods: Vec::new(),
            axioms: Vec::new(),
        }
    }

    /// Declares every task first, so that subtasks may refer to tasks defined later.
    fn declare_tasks(&mut self, domain: &ast::Domain) {
        let mut operator_at: FxHashMap<Symbol, Span> = FxHashMap::default();
        for item in &domain.items {
            let (head, is_operator) = match item {
                ast::Item::Operator(op) => (&op.head, true),
                ast::Item::Method(m) => (&m.head, false),
                ast::Item::Axiom(_) => continue,
            };
            let name = Symbol::intern(&head.name.text);
            if is_operator && !name.is_primitive() {
                self.errors.push(CheckError::OperatorName { name: head.name.text.clone(), span: head.name.span });
            }
            if !is_operator && name.is_primitive() {
                self.errors.push(CheckError::MethodName { name: head.name.text.clone(), span: head.name.span });
            }
            if is_operator {
                if let Some(&first) = operator_at.get(&name) {
                    self.errors.push(CheckError::DuplicateOperator {
                        name: head.name.text.clone(),
                        span: head.name.span,
                        first,
                    });
                    continue;
                }
                operator_at.insert(name, head.name.span);
            }
            match self.task_index.get(&name) {
                Some(&id) => {
                    let task = &self.tasks[id.index()];
                    if task.arity != head.args.len() {
                        self.errors.push(CheckError::ArityMismatch {
                            name: head.name.text.clone(),
                            expected: task.arity,
                            found: head.args.len(),
                            span: head.span,
                            defined: task.span,
                        });
                    }
                }
                None => {
                    let id = TaskId(self.tasks.len() as u32);
                    let kind = if name.is_primitive() {
                        TaskKind::Primitive(ir::OperatorId(u32::MAX))
                    } else {
                        TaskKind::Compound(Vec::new())
                    };
                    self.tasks.push(ir::Task { name, arity: head.args.len(), kind, span: head.span });
                    self.task_index.insert(name, id);
                }
            }
        }
    }

    fn pred(&mut self, name: Symbol, arity: usize, span: Span) -> PredId {
        if let Some(&p) = self.pred_index.get(&(name, arity)) {
            return p;
        }
        let p = PredId(self.predicates.len() as u32);
        self.predicates.push(ir::Predicate { name, arity });
        self.pred_index.insert((name, arity), p);
        self.produced.push(false);
        self.used_at.push(None);
        self.produced_at.push(None);
        let _ = span;
        p
    }

    fn hook(&mut self, name: &ast::Name, nargs: usize, span: Span, kind: HookKind) -> Option<HookId> {
        let sym = Symbol::intern(&name.text);
        let Some(hook) = self.hooks.get(sym) else {
            let known: Vec<&str> = self.hooks.iter().map(|h| h.name.as_str()).collect();
            let help = match closest(&name.text, known.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => "register it with `Hooks::test` or `Hooks::function` before compiling; `htnc hooks` lists the built-in ones".to_string(),
            };
            self.errors.push(CheckError::UnknownHook { name: name.text.clone(), span: name.span, help });
            return None;
        };
        if !hook.arity.accepts(nargs) {
            self.errors.push(CheckError::HookArity {
                name: name.text.clone(),
                expected: hook.arity.to_string(),
                found: nargs,
                span,
            });
            return None;
        }
        if hook.kind() != kind {
            self.errors.push(hook_kind(&name.text, hook.kind(), span));
            return None;
        }
        if let Some(&id) = self.hook_ids.get(&sym) {
            return Some(id);
        }
        let id = HookId(self.domain_hooks.len() as u32);
        self.domain_hooks.push(hook.clone());
        self.hook_ids.insert(sym, id);
        Some(id)
    }

    /// Lowers a term; `need_bound` names the context when its variables must already be bound.
    fn term(&mut self, t: &ast::Term, scope: &mut Scope, need_bound: Option<&str>) -> Option<Term> {
        Some(match t {
            ast::Term::Var(n) => {
                let v = scope.var(n);
                if let Some(context) = need_bound
                    && !scope.is_bound(v)
                {
                    self.errors.push(CheckError::UnboundVariable {
                            name: n.text.clone(),
                            span: n.span,
                            context: context.to_string(),
                            help: format!("bind `?{}` in the precondition, e.g. with a literal `(PREDICATE ?{} …)` or `(assign ?{} …)`", n.text, n.text, n.text),
                        });
                }
                Term::Var(v)
            }
            ast::Term::Call(call) => {
                let hook = self.hook(&call.hook, call.args.len(), call.span, HookKind::Function);
                let args: Vec<Option<Term>> = call
                    .args
                    .iter()
                    .map(|a| self.term(a, scope, Some("a hook's arguments must be bound when it is called")))
                    .collect();
                let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
                Term::Call(Box::new(ir::HookCall { hook: hook?, args, span: call.span }))
            }
            other => Term::Const(constant(other).expect("symbols and numbers are constants")),
        })
    }

    fn bind_vars(&self, terms: &[Term], scope: &mut Scope) {
        for t in terms {
            if let Term::Var(v) = t {
                scope.set_bound(*v);
            }
        }
    }

    fn cond(&mut self, c: &ast::Cond, scope: &mut Scope) -> Option<ir::Cond> {
        Some(match c {
            ast::Cond::And(items, _) => {
                let lowered: Vec<Option<ir::Cond>> = items.iter().map(|i| self.cond(i, scope)).collect();
                ir::Cond::And(lowered.into_iter().collect::<Option<_>>()?)
            }
            ast::Cond::Or(items, _) => {
                // A variable is bound after `or` only if every alternative binds it.
                let before = scope.bound.clone();
                let mut after: Option<Vec<bool>> = None;
                let mut lowered = Vec::new();
                for item in items {
                    scope.bound.clone_from(&before);
                    lowered.push(self.cond(item, scope));
                    let b = scope.bound.clone();
                    after = Some(match after {
                        None => b,
                        Some(a) => {
                            a.iter().zip(b.iter().chain(std::iter::repeat(&false))).map(|(x, y)| *x && *y).collect()
                        }
                    });
                }
                scope.bound = before;
                scope.bound.resize(scope.vars.len(), false);
                for (i, b) in after.into_iter().flatten().enumerate() {
                    scope.bound[i] |= b;
                }
                ir::Cond::Or(lowered.into_iter().collect::<Option<_>>()?)
            }
            ast::Cond::Not(inner, _) => ir::Cond::Not(Box::new(self.local(scope, |cx, scope| cx.cond(inner, scope))?)),
            ast::Cond::Imply(a, b, _) => {
                let na = self.local(scope, |cx, scope| cx.cond(a, scope));
                let nb = self.local(scope, |cx, scope| cx.cond(b, scope));
                ir::Cond::Or(Box::new([ir::Cond::Not(Box::new(na?)), nb?]))
            }
            ast::Cond::Forall(vars, a, b, _) => {
                let mark = scope.visible.len();
                for (i, v) in vars.iter().enumerate() {
                    if vars[..i].iter().any(|w| w.text == v.text) {
                        self.errors.push(CheckError::DuplicateVariable { name: v.text.clone(), span: v.span });
                    }
                    scope.fresh(Symbol::intern(&v.text), v.span);
                }
                let result = self.local(scope, |cx, scope| {
                    let la = cx.cond(a, scope);
                    let lb = cx.cond(b, scope);
                    Some(ir::Cond::Forall(Box::new(la?), Box::new(lb?)))
                });
                scope.visible.truncate(mark);
                result?
            }
            ast::Cond::Equal(a, b, _) => {
                let ta = self.term(a, scope, None);
                let tb = self.term(b, scope, None);
                let (ta, tb) = (ta?, tb?);
                self.bind_vars(&[ta.clone(), tb.clone()], scope);
                ir::Cond::Equal(ta, tb)
            }
            ast::Cond::Assign(var, t, span) => {
                let value = self.term(t, scope, None)?;
                let v = scope.var(var);
                scope.set_bound(v);
                ir::Cond::Assign(v, value, *span)
            }
            ast::Cond::Call(call) => self.test(&call.hook, &call.args, call.span, scope)?,
            ast::Cond::Bound(var, _) => ir::Cond::Bound(scope.var(var)),
            ast::Cond::Atom(atom) => {
                let name = Symbol::intern(&atom.name.text);
                // Function hooks compute values (terms); a literal is a hook call only for a test
                // hook, so a domain may keep a predicate named like a function (`distance`).
                if self.hooks.get(name).is_some_and(|h| h.kind() == HookKind::Test) {
                    self.hook_literals.push((name, atom.span));
                    return self.test(&atom.name, &atom.args, atom.span, scope);
                }
                let args: Vec<Option<Term>> = atom.args.iter().map(|a| self.term(a, scope, None)).collect();
                let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
                self.bind_vars(&args, scope);
                let pred = self.pred(name, args.len(), atom.span);
                self.used_at[pred.index()].get_or_insert(atom.span);
                ir::Cond::Atom(ir::Atom { pred, args, span: atom.span })
            }
        })
    }

    /// Lowers a sub-condition whose bindings do not escape (inside `not`, `forall`, `imply`).
    fn local<T>(&mut self, scope: &mut Scope, f: impl FnOnce(&mut Self, &mut Scope) -> Option<T>) -> Option<T> {
        let before = scope.bound.clone();
        let out = f(self, scope);
        let n = scope.bound.len();
        scope.bound = before;
        scope.bound.resize(n, false);
        out
    }

    fn test(&mut self, name: &ast::Name, args: &[ast::Term], span: Span, scope: &mut Scope) -> Option<ir::Cond> {
        let hook = self.hook(name, args.len(), span, HookKind::Test);
        let lowered: Vec<Option<Term>> = args
            .iter()
            .map(|a| self.term(a, scope, Some("a hook's arguments must be bound when it is called")))
            .collect();
        let args: Box<[Term]> = lowered.into_iter().collect::<Option<_>>()?;
        Some(ir::Cond::Test(ir::HookCall { hook: hook?, args, span }))
    }

    fn head(&mut self, head: &ast::Atom, scope: &mut Scope) -> Option<Box<[Term]>> {
        let lowered: Vec<Option<Term>> = head.args.iter().map(|a| self.term(a, scope, None)).collect();
        let terms: Box<[Term]> = lowered.into_iter().collect::<Option<_>>()?;
        self.bind_vars(&terms, scope);
        Some(terms)
    }

    fn lower_operator(&mut self, op: &ast::Operator) {
        let Some(&task) = self.task_index.get(&Symbol::intern(&op.head.name.text)) else {
            return;
        };
        let mut scope = Scope::new();
        let head = self.head(&op.head, &mut scope);
        let pre = self.cond(&op.pre, &mut scope);
        let effects =
            |cx: &mut Self, atoms: &[ast::Atom], scope: &mut Scope, produce: bool| -> Option<Box<[ir::Atom]>> {
                let lowered: Vec<Option<ir::Atom>> = atoms
                    .iter()
                    .map(|a| {
                        let args: Vec<Option<Term>> =
                            a.args.iter().map(|t| cx.term(t, scope, Some("used in an effect"))).collect();
                        let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
                        let pred = cx.pred(Symbol::intern(&a.name.text), args.len(), a.span);
                        if produce {
                            cx.produced[pred.index()] = true;
                        }
                        cx.produced_at[pred.index()].get_or_insert(a.span);
                        Some(ir::Atom { pred, args, span: a.span })
                    })
                    .collect();
                lowered.into_iter().collect()
            };
        let delete = effects(self, &op.delete, &mut scope, false);
        let add = effects(self, &op.add, &mut scope, true);
        let cost = match &op.cost {
            Some(c) => self.term(c, &mut scope, Some("used in the cost")),
            None => Some(Term::Const(ir::Value::Int(1))),
        };
        let (Some(head), Some(pre), Some(delete), Some(add), Some(cost)) = (head, pre, delete, add, cost) else {
            return;
        };
        let id = ir::OperatorId(self.operators.len() as u32);
        if let TaskKind::Primitive(slot) = &mut self.tasks[task.index()].kind
            && slot.0 == u32::MAX
        {
            *slot = id;
        }
        self.operators.push(ir::Operator { task, head, vars: scope.vars, pre, delete, add, cost, span: op.span });
    }

    fn lower_method(&mut self, m: &ast::Method) {
        let Some(&task) = self.task_index.get(&Symbol::intern(&m.head.name.text)) else {
            return;
        };
        let mut scope = Scope::new();
        let Some(head) = self.head(&m.head, &mut scope) else {
            return;
        };
        let head_bound = scope.bound.clone();
        let mut branches = Vec::new();
        let mut ok = true;
        for b in &m.branches {
            // Each branch starts from the head's bindings only.
            scope.bound.clone_from(&head_bound);
            scope.bound.resize(scope.vars.len(), false);
            let pre = self.cond(&b.pre, &mut scope);
            let subtasks = self.network(&b.subtasks, &mut scope);
            match (pre, subtasks) {
                (Some(pre), Some(subtasks)) => branches.push(ir::Branch {
                    label: b.label.as_ref().map(|l| Symbol::intern(&l.text)),
                    pre,
                    subtasks,
                    span: b.span,
                }),
                _ => ok = false,
            }
        }
        if !ok {
            return;
        }
        let id = ir::MethodId(self.methods.len() as u32);
        if let TaskKind::Compound(ms) = &mut self.tasks[task.index()].kind {
            ms.push(id);
        }
        self.methods.push(ir::Method { task, head, vars: scope.vars, branches, span: m.span });
    }

    fn network(&mut self, net: &ast::Network, scope: &mut Scope) -> Option<ir::Network> {
        super::network::lower(net, &mut |atom| self.subtask(atom, scope))
    }

    fn subtask(&mut self, atom: &ast::Atom, scope: &mut Scope) -> Option<ir::TaskTemplate> {
        let name = Symbol::intern(&atom.name.text);
        let Some(&task) = self.task_index.get(&name) else {
            let known: Vec<&'static str> = self.tasks.iter().map(|t| t.name.as_str()).collect();
            self.errors.push(unknown_task(&atom.name, known));
            return None;
        };
        let def = &self.tasks[task.index()];
        if def.arity != atom.args.len() {
            let (expected, defined) = (def.arity, def.span);
            self.errors.push(CheckError::ArityMismatch {
                name: atom.name.text.clone(),
                expected,
                found: atom.args.len(),
                span: atom.span,
                defined,
            });
            return None;
        }
        let args: Vec<Option<Term>> =
            atom.args.iter().map(|a| self.term(a, scope, Some("used in a subtask"))).collect();
        let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
        Some(ir::TaskTemplate { task, args, span: atom.span })
    }

    fn lower_axiom(&mut self, a: &ast::Axiom) {
        let mut scope = Scope::new();
        let Some(head) = self.head(&a.head, &mut scope) else {
            return;
        };
        let pred = self.pred(Symbol::intern(&a.head.name.text), head.len(), a.head.span);
        self.produced[pred.index()] = true;
        self.produced_at[pred.index()].get_or_insert(a.head.span);
        let head_bound = scope.bound.clone();
        let mut branches = Vec::new();
        for b in &a.branches {
            scope.bound.clone_from(&head_bound);
            scope.bound.resize(scope.vars.len(), false);
            branches.push((b.label.as_ref().map(|l| Symbol::intern(&l.text)), self.cond(&b.tail, &mut scope)));
        }
        let Some(branches) = branches.into_iter().map(|(l, c)| c.map(|c| (l, c))).collect::<Option<Vec<_>>>() else {
            return;
        };
        self.axioms.push(ir::Axiom { pred, head, vars: scope.vars, branches, span: a.span });
    }

    /// A literal that calls a test hook whose name a predicate also has: the predicate's
    /// facts would never be read.
    fn hooks_shadowing_predicates(&mut self, facts: &[(Symbol, usize)], domain: &ast::Domain) {
        for &(name, span) in &self.hook_literals {
            let produced = self
                .predicates
                .iter()
                .zip(&self.produced_at)
                .find_map(|(p, at)| (p.name == name).then_some(*at).flatten())
                .or_else(|| facts.iter().any(|(f, _)| *f == name).then_some(domain.name.span));
            if let Some(produced) = produced {
                self.errors.push(CheckError::HookShadowsPredicate { name: name.to_string(), span, produced });
            }
        }
    }

    /// With initial states known, every predicate nothing produces is a warning. Without them,
    /// only likely misspellings of produced predicates are; the rest are listed in one note,
    /// since they may well come from the initial states.
    fn warn_unproduced(&mut self, states_known: bool, domain: &ast::Domain) {
        let mut from_states = Vec::new();
        for (i, p) in self.predicates.iter().enumerate() {
            if self.produced[i] {
                continue;
            }
            let Some(span) = self.used_at[i] else { continue };
            let similar = self
                .predicates
                .iter()
                .enumerate()
                .filter(|&(j, q)| self.produced[j] && q.name != p.name)
                .map(|(_, q)| q.name.as_str());
            let help = match closest(p.name.as_str(), similar) {
                Some(s) => format!("did you mean `{s}`?"),
                None if !states_known => {
                    from_states.push(format!("{}/{}", p.name, p.arity));
                    continue;
                }
                None => "no problem checked with this domain states it; add it to the initial facts, or produce it by an effect or axiom".to_string(),
            };
            self.errors.push(CheckError::UndefinedPredicate {
                name: p.name.as_str().to_string(),
                arity: p.arity,
                span,
                help,
            });
        }
        if !from_states.is_empty() {
            self.errors.push(CheckError::StatePredicates {
                count: from_states.len(),
                names: from_states.join(" "),
                span: domain.name.span,
            });
        }
    }

    fn finish(self, name: Symbol) -> ir::Domain {
        let mut axioms_of = vec![Vec::new(); self.predicates.len()];
        for (i, a) in self.axioms.iter().enumerate() {
            axioms_of[a.pred.index()].push(ir::AxiomId(i as u32));
        }
        ir::Domain {
            name,
            tasks: self.tasks,
            predicates: self.predicates,
            operators: self.operators,
            methods: self.methods,
            axioms: self.axioms,
            axioms_of,
            hooks: self.domain_hooks,
            task_index: self.task_index,
            pred_index: self.pred_index,
        }
    }
}
