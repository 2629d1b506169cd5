//! HDDL goal descriptions, effects, task networks and ordering constraints.

use super::super::ast::{Atom, Cond, Name, Network, Term, Typed};
use super::super::sexp::{Sexp, SexpKind};
use super::{Namespace, Reader, conjuncts};
use crate::source::{Span, TYPE_PREDICATE};
use smol_str::SmolStr;

/// The variables visible in a form: parameters, then `forall`/`exists` variables.
pub(super) type Scope = Vec<SmolStr>;

/// `(:type ?VAR TYPE)`.
pub(super) fn type_literal(t: &Typed) -> Cond {
    let span = t.name.span;
    Cond::Atom(Atom {
        name: Name { text: SmolStr::new_static(TYPE_PREDICATE), span: t.ty.span },
        args: vec![Term::Var(t.name.clone()), Term::Symbol(t.ty.clone())],
        span,
    })
}

/// A precondition for a clause with these typed parameters, `known` of them bound when it is
/// evaluated (a method's task arguments; all of an action's). The order fixes how satisfiers
/// are searched, so it is chosen for selectivity: the positive literals, each in turn the one
/// with the most arguments already known (constants, known parameters, variables an earlier
/// literal binds), ties in written order; the type checks of known parameters before them (they
/// reject a method at once), of the others after them (checking a literal's binding there
/// costs less than checking it before a later literal rejects it, and a parameter no literal
/// binds is enumerated from its type); then the rest of `pre` (negations, comparisons,
/// `forall`) and `constraints`, whose variables are bound by then.
pub(super) fn precondition(
    params: &[Typed],
    known: &[SmolStr],
    pre: Option<Cond>,
    constraints: Option<Cond>,
    span: Span,
) -> Cond {
    let mut positive = Vec::new();
    let mut rest = Vec::new();
    let mut split = |c: Cond| {
        let mut stack = vec![c];
        while let Some(c) = stack.pop() {
            match c {
                Cond::And(items, _) => stack.extend(items.into_iter().rev()),
                Cond::Atom(a) => positive.push(a),
                other => rest.push(other),
            }
        }
    };
    if let Some(pre) = pre {
        split(pre);
    }
    let mut bound: Vec<SmolStr> = known.to_vec();
    let mut typed = vec![false; params.len()];
    let mut all = Vec::new();
    type_checks(params, &bound, &mut typed, &mut all);
    while !positive.is_empty() {
        let score = |a: &Atom| a.args.iter().filter(|t| !matches!(t, Term::Var(v) if !bound.contains(&v.text))).count();
        let best = (0..positive.len()).max_by_key(|&i| (score(&positive[i]), std::cmp::Reverse(i))).unwrap_or(0);
        let atom = positive.remove(best);
        bound.extend(atom.args.iter().filter_map(|t| match t {
            Term::Var(v) => Some(v.text.clone()),
            _ => None,
        }));
        all.push(Cond::Atom(atom));
    }
    all.extend(params.iter().zip(&typed).filter(|(_, done)| !**done).map(|(p, _)| type_literal(p)));
    all.extend(rest);
    all.extend(constraints);
    Cond::And(all, span)
}

/// Appends the type checks of the parameters bound so far.
fn type_checks(params: &[Typed], bound: &[SmolStr], typed: &mut [bool], out: &mut Vec<Cond>) {
    for (p, done) in params.iter().zip(typed.iter_mut()) {
        if !*done && bound.contains(&p.name.text) {
            *done = true;
            out.push(type_literal(p));
        }
    }
}

impl Reader<'_> {
    /// A goal description (precondition, constraint or goal) over the variables in `scope`.
    pub(super) fn gd(&mut self, sexp: &Sexp, scope: &mut Scope) -> Option<Cond> {
        let span = sexp.span;
        let Some(items) = sexp.as_list() else {
            self.unexpected("a condition", sexp, "conditions are lists: `(and …)`, `(not …)`, `(PREDICATE ARG …)`");
            return None;
        };
        let Some(head) = items.first() else { return Some(Cond::And(Vec::new(), span)) };
        let args = &items[1..];
        let keyword = head.as_symbol().unwrap_or_default();
        let arity = |r: &mut Self, n: usize, form: &str| {
            if args.len() != n {
                r.errors.push(super::super::error::SyntaxError::Unexpected {
                    expected: format!("{n} argument{}", if n == 1 { "" } else { "s" }),
                    found: format!("{}", args.len()),
                    span,
                    help: Some(format!("write it as `{form}`")),
                });
                return false;
            }
            true
        };
        match keyword {
            "and" | "or" => {
                let items: Vec<Option<Cond>> = args.iter().map(|a| self.gd(a, scope)).collect();
                let items: Vec<Cond> = items.into_iter().collect::<Option<_>>()?;
                Some(if keyword == "and" { Cond::And(items, span) } else { Cond::Or(items, span) })
            }
            "not" => {
                if !arity(self, 1, "(not CONDITION)") {
                    return None;
                }
                Some(Cond::Not(Box::new(self.gd(&args[0], scope)?), span))
            }
            "imply" => {
                if !arity(self, 2, "(imply CONDITION CONDITION)") {
                    return None;
                }
                let a = self.gd(&args[0], scope);
                let b = self.gd(&args[1], scope);
                Some(Cond::Imply(Box::new(a?), Box::new(b?), span))
            }
            "forall" | "exists" => {
                let form = format!("({keyword} (?VAR - TYPE …) CONDITION)");
                if !arity(self, 2, &form) {
                    return None;
                }
                let vars = self.typed_list(&args[0], true, None)?;
                let depth = scope.len();
                scope.extend(vars.iter().map(|v| v.name.text.clone()));
                let body = self.gd(&args[1], scope);
                scope.truncate(depth);
                let names: Vec<Name> = vars.iter().map(|v| v.name.clone()).collect();
                let types = Cond::And(vars.iter().map(type_literal).collect(), args[0].span);
                Some(if keyword == "forall" {
                    Cond::Forall(names, Box::new(types), Box::new(body?), span)
                } else {
                    // Some binding of the types satisfies the body: not every binding fails it.
                    let none = Cond::Forall(names, Box::new(types), Box::new(Cond::Not(Box::new(body?), span)), span);
                    Cond::Not(Box::new(none), span)
                })
            }
            "=" => {
                if !arity(self, 2, "(= TERM TERM)") {
                    return None;
                }
                let a = self.term(&args[0], scope);
                let b = self.term(&args[1], scope);
                Some(Cond::Equal(a?, b?, span))
            }
            "when" => {
                self.unsupported(
                    "`when` in a condition",
                    head.span,
                    "`when` belongs in effects, and htnc does not read conditional effects",
                );
                None
            }
            "<" | ">" | "<=" | ">=" => {
                self.unsupported("numeric comparisons", head.span, "htnc reads HDDL without numeric fluents");
                None
            }
            _ => self.atom(sexp, scope, "a literal `(PREDICATE ARG …)`").map(Cond::Atom),
        }
    }

    /// `(NAME ARG …)` with arguments over `scope`.
    pub(super) fn atom(&mut self, sexp: &Sexp, scope: &Scope, what: &str) -> Option<Atom> {
        let items = sexp.as_list().unwrap_or_default();
        let Some(first) = items.first() else {
            self.unexpected(what, sexp, "write `(NAME ARG …)`");
            return None;
        };
        let name = self.name(first, what)?;
        self.atom_args(name, items, sexp.span, scope)
    }

    fn atom_args(&mut self, name: Name, items: &[Sexp], span: Span, scope: &Scope) -> Option<Atom> {
        let args: Vec<Option<Term>> = items[1..].iter().map(|a| self.term(a, scope)).collect();
        Some(Atom { name, args: args.into_iter().collect::<Option<_>>()?, span })
    }

    /// A variable of `scope` or a constant.
    pub(super) fn term(&mut self, sexp: &Sexp, scope: &Scope) -> Option<Term> {
        match sexp.kind {
            SexpKind::Variable(v) => {
                if !scope.iter().any(|s| s == v) {
                    self.errors.push(super::super::error::SyntaxError::Undeclared {
                        what: "variable",
                        name: format!("?{v}"),
                        span: sexp.span,
                        help: "declare it in the `:parameters` (or a `forall`/`exists`) of this form".to_string(),
                    });
                    return None;
                }
                Some(Term::Var(Name { text: v.into(), span: sexp.span }))
            }
            SexpKind::Symbol(_) => self.spelled(Namespace::Object, sexp, "a constant").map(Term::Symbol),
            SexpKind::Int(_) | SexpKind::Float(_) => {
                self.unsupported("numbers", sexp.span, "htnc reads HDDL without numeric fluents; objects are names");
                None
            }
            _ => {
                self.unexpected("a variable or a constant", sexp, "arguments are `?VARIABLE`s or object names");
                None
            }
        }
    }

    /// An action's effect: atoms added, atoms deleted (`(not …)`).
    pub(super) fn effect(&mut self, sexp: &Sexp, scope: &Scope, add: &mut Vec<Atom>, delete: &mut Vec<Atom>) -> bool {
        let mut ok = true;
        for e in conjuncts(sexp) {
            let head = e.as_list().and_then(|l| l.first()).and_then(Sexp::as_symbol);
            match head {
                Some("not") => {
                    match e.as_list().and_then(|l| l.get(1)).filter(|_| e.as_list().is_some_and(|l| l.len() == 2)) {
                        Some(inner) => match self.atom(inner, scope, "an atom to delete") {
                            Some(a) => delete.push(a),
                            None => ok = false,
                        },
                        None => {
                            self.unexpected("`(not ATOM)`", e, "a negative effect deletes one atom");
                            ok = false;
                        }
                    }
                }
                Some(kw @ ("forall" | "when")) => {
                    let what = if kw == "when" { "conditional effects (`when`)" } else { "`forall` effects" };
                    self.unsupported(
                        what,
                        e.span,
                        "htnc's operators add and delete atoms; split the action into actions per case",
                    );
                    ok = false;
                }
                Some(kw @ ("increase" | "decrease" | "assign" | "scale-up" | "scale-down")) => {
                    self.unsupported(
                        format!("numeric effects (`{kw}`)"),
                        e.span,
                        "htnc reads HDDL without numeric fluents or action costs",
                    );
                    ok = false;
                }
                Some("and") => ok &= self.effect(e, scope, add, delete),
                _ => match self.atom(e, scope, "an effect atom") {
                    Some(a) => add.push(a),
                    None => ok = false,
                },
            }
        }
        ok
    }

    /// The subtasks of a method or of a problem's network: `(and (ID (TASK ARG …)) …)`, ids
    /// optional.
    pub(super) fn subtasks(&mut self, sexp: &Sexp, scope: &Scope) -> Option<Vec<(Option<Name>, Atom)>> {
        let mut out = Vec::new();
        let mut ok = true;
        let mut ids: Vec<Name> = Vec::new();
        for item in conjuncts(sexp) {
            let items = item.as_list().unwrap_or_default();
            let (id, task) = match items {
                [id, task] if id.as_symbol().is_some() && task.as_list().is_some() => {
                    (self.name(id, "a subtask id"), task)
                }
                _ => (None, item),
            };
            if let Some(id) = &id {
                if let Some(first) = ids.iter().find(|i| i.text == id.text) {
                    self.errors.push(super::super::error::SyntaxError::Duplicate {
                        what: "subtask id",
                        name: id.text.to_string(),
                        span: id.span,
                        first: first.span,
                    });
                    ok = false;
                }
                ids.push(id.clone());
            }
            let task_items = task.as_list().unwrap_or_default();
            let name = match task_items.first() {
                Some(first) => self.spelled(Namespace::Task, first, "a task name"),
                None => {
                    self.unexpected(
                        "a task `(NAME ARG …)`",
                        task,
                        "a subtask is `(ID (NAME ARG …))` or `(NAME ARG …)`",
                    );
                    None
                }
            };
            match name.and_then(|n| self.atom_args(n, task_items, task.span, scope)) {
                Some(atom) => out.push((id, atom)),
                None => ok = false,
            }
        }
        ok.then_some(out)
    }

    /// A network of subtasks: totally ordered, unordered, or ordered by `(< ID ID)` constraints.
    pub(super) fn network(
        &mut self,
        tasks: Vec<(Option<Name>, Atom)>,
        ordered: bool,
        ordering: Option<&Sexp>,
        span: Span,
    ) -> Option<Network> {
        let before = match ordering {
            Some(o) => self.ordering(o, &tasks)?,
            None => Vec::new(),
        };
        let atoms: Vec<Atom> = tasks.into_iter().map(|(_, a)| a).collect();
        Some(if ordered && before.is_empty() {
            Network::Ordered(atoms.into_iter().map(Network::Task).collect(), span)
        } else if ordered {
            // A total order with extra constraints: the chain and the constraints together.
            let mut chain: Vec<(usize, usize, Span)> = (1..atoms.len()).map(|i| (i - 1, i, span)).collect();
            chain.extend(before);
            Network::Partial { tasks: atoms, before: chain, span }
        } else if before.is_empty() {
            Network::Unordered(atoms.into_iter().map(Network::Task).collect(), span)
        } else {
            Network::Partial { tasks: atoms, before, span }
        })
    }

    fn ordering(&mut self, sexp: &Sexp, tasks: &[(Option<Name>, Atom)]) -> Option<Vec<(usize, usize, Span)>> {
        let mut out = Vec::new();
        let mut ok = true;
        for c in conjuncts(sexp) {
            let items = c.as_list().unwrap_or_default();
            let is_order = |s: &Sexp| matches!(s.as_symbol(), Some("<" | ">"));
            // Prefix as the HDDL grammar has it, or infix as some IPC 2020 problems write it
            // (the learned Logistics and Elevator ones: `(task3 < task2)`).
            let (op, a, b) = match items {
                [op, a, b] if is_order(op) || !is_order(a) && !is_order(b) => (op.as_symbol(), a, b),
                [a, op, b] if is_order(op) => (op.as_symbol(), a, b),
                _ => (None, c, c),
            };
            let flip = match op {
                Some("<") => false,
                Some(">") => true,
                _ => {
                    self.unexpected(
                        "an ordering constraint `(< ID ID)`",
                        c,
                        "order subtasks by their ids: `(< task0 task1)` (or `(task0 < task1)`)",
                    );
                    ok = false;
                    continue;
                }
            };
            let (Some(i), Some(j)) = (self.subtask_index(a, tasks), self.subtask_index(b, tasks)) else {
                ok = false;
                continue;
            };
            out.push(if flip { (j, i, c.span) } else { (i, j, c.span) });
        }
        ok.then_some(out)
    }

    fn subtask_index(&mut self, sexp: &Sexp, tasks: &[(Option<Name>, Atom)]) -> Option<usize> {
        let id = self.name(sexp, "a subtask id")?;
        let found = tasks.iter().position(|(i, _)| i.as_ref().is_some_and(|i| i.text == id.text));
        if found.is_none() {
            let ids: Vec<&str> = tasks.iter().filter_map(|(i, _)| i.as_ref().map(|i| i.text.as_str())).collect();
            let help = match crate::suggest::closest(&id.text, ids.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => "give the subtask an id: `(ID (TASK ARG …))`".to_string(),
            };
            self.errors.push(super::super::error::SyntaxError::Undeclared {
                what: "subtask id",
                name: id.text.to_string(),
                span: sexp.span,
                help,
            });
        }
        found
    }
}
