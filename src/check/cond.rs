//! Conditions and terms: names resolved to predicates, hooks and variable slots; which
//! variables are bound where (a hook's arguments and an effect's must be).

use super::CheckError;
use super::lower::{Lowerer, Scope, constant, hook_kind};
use crate::hooks::HookKind;
use crate::ir::SymbolName;
use crate::ir::{self, HookId, Symbol, Term};
use crate::source::Span;
use crate::suggest::closest;
use crate::syntax::ast;

impl Lowerer<'_> {
    pub(super) fn hook(&mut self, name: &ast::Name, nargs: usize, span: Span, kind: HookKind) -> Option<HookId> {
        let sym = Symbol::intern(&name.text);
        let Some(hook) = self.hooks.get(sym) else {
            let known: Vec<SymbolName> = self.hooks.iter().map(|h| h.name.as_str()).collect();
            let help = match closest(&name.text, known) {
                Some(s) => format!("did you mean `{s}`?"),
                None => "register it with `Hooks::test` or `Hooks::function` before compiling; `htnc hooks` lists the built-in ones".to_string(),
            };
            self.errors.push(CheckError::UnknownHook { name: name.text.to_string(), span: name.span, help });
            return None;
        };
        if !hook.arity.accepts(nargs) {
            self.errors.push(CheckError::HookArity {
                name: name.text.to_string(),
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
    pub(super) fn term(&mut self, t: &ast::Term, scope: &mut Scope, need_bound: Option<&str>) -> Option<Term> {
        Some(match t {
            ast::Term::Var(n) => {
                let v = scope.var(n);
                if let Some(context) = need_bound
                    && !scope.is_bound(v)
                {
                    self.errors.push(CheckError::UnboundVariable {
                            name: n.text.to_string(),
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

    pub(super) fn bind_vars(&self, terms: &[Term], scope: &mut Scope) {
        for t in terms {
            if let Term::Var(v) = t {
                scope.set_bound(*v);
            }
        }
    }

    pub(super) fn cond(&mut self, c: &ast::Cond, scope: &mut Scope) -> Option<ir::Cond> {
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
                        self.errors.push(CheckError::DuplicateVariable { name: v.text.to_string(), span: v.span });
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

    pub(super) fn head(&mut self, head: &ast::Atom, scope: &mut Scope) -> Option<Box<[Term]>> {
        let lowered: Vec<Option<Term>> = head.args.iter().map(|a| self.term(a, scope, None)).collect();
        let terms: Box<[Term]> = lowered.into_iter().collect::<Option<_>>()?;
        self.bind_vars(&terms, scope);
        Some(terms)
    }
}
