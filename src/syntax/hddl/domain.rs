//! `(define (domain NAME) …)`: types, constants, predicates, tasks, methods and actions.

use smol_str::SmolStr;

use super::super::ast::{Atom, Branch, Declarations, Domain, Item, Method, Name, Operator, Term, Typed};
use super::super::error::SyntaxError;
use super::super::sexp::Sexp;
use super::cond::{Scope, precondition};
use super::{Namespace, Reader};
use crate::source::{Language, Span};

const METHOD_KEYS: &[&str] = &[
    ":parameters",
    ":task",
    ":precondition",
    ":ordered-subtasks",
    ":ordered-tasks",
    ":subtasks",
    ":tasks",
    ":ordering",
    ":constraints",
];

/// The keywords that give a network's subtasks; the ordered ones are total orders.
pub(super) const SUBTASK_KEYS: &[&str] = &[":ordered-subtasks", ":ordered-tasks", ":subtasks", ":tasks"];

pub(super) fn read(r: &mut Reader<'_>, form: &Sexp, name: &Sexp, body: &[Sexp]) -> Option<Domain> {
    let name = r.name(name, "the domain's name");
    let mut declarations = Declarations::default();
    let mut items = Vec::new();
    let mut methods: Vec<Name> = Vec::new();
    for item in body {
        let parts = item.as_list().unwrap_or_default();
        let Some(head) = parts.first().and_then(Sexp::as_symbol) else {
            r.unexpected("a domain item such as `(:action …)`", item, "HDDL domain items are keyword forms");
            continue;
        };
        match head {
            ":requirements" => {}
            ":types" => declarations.types.extend(r.typed_list(&list_of(parts), false, None).unwrap_or_default()),
            ":constants" => declarations
                .constants
                .extend(r.typed_list(&list_of(parts), false, Some(Namespace::Object)).unwrap_or_default()),
            ":predicates" => {
                for p in &parts[1..] {
                    if let Some(atom) = predicate(r, p) {
                        declarations.predicates.push(atom);
                    }
                }
            }
            ":task" => {
                if let Some(task) = task(r, item, parts) {
                    declarations.tasks.push(task);
                }
            }
            ":method" => {
                if let Some(m) = method(r, item, parts, &mut methods) {
                    items.push(Item::Method(Box::new(m)));
                }
            }
            ":action" => {
                if let Some(op) = action(r, item, parts) {
                    items.push(Item::Operator(Box::new(op)));
                }
            }
            ":functions" => {
                r.unsupported("`:functions`", parts[0].span, "htnc reads HDDL without numeric fluents or action costs")
            }
            other => {
                let known = [":requirements", ":types", ":constants", ":predicates", ":task", ":method", ":action"];
                let help = match crate::suggest::closest(other, known) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "htnc reads the HDDL of the IPC 2020 HTN tracks".to_string(),
                };
                r.unsupported(format!("the domain item `{other}`"), parts[0].span, help);
            }
        }
    }
    r.check_types(&declarations.types);
    let spellings = r.spellings();
    Some(Domain {
        name: name?,
        written_items: items.len() + declarations.tasks.len(),
        items,
        span: form.span,
        language: Language::Hddl,
        declarations,
        spellings,
    })
}

/// The items after a keyword form's head, as one list.
fn list_of<'a>(parts: &'a [Sexp<'a>]) -> Sexp<'a> {
    let span = match (parts.get(1), parts.last()) {
        (Some(a), Some(b)) => a.span.to(b.span),
        _ => parts.first().map_or(Span::default(), |p| p.span),
    };
    Sexp { kind: super::super::sexp::SexpKind::List(&parts[1..]), span }
}

/// A parameter list as variables in scope and head arguments.
fn parameters(r: &mut Reader<'_>, sexp: Option<&Sexp>) -> Option<Vec<Typed>> {
    let params = match sexp {
        Some(s) => r.typed_list(s, true, None)?,
        None => Vec::new(),
    };
    for (i, p) in params.iter().enumerate() {
        if let Some(first) = params[..i].iter().find(|q| q.name.text == p.name.text) {
            r.errors.push(SyntaxError::Duplicate {
                what: "parameter",
                name: format!("?{}", p.name.text),
                span: p.name.span,
                first: first.name.span,
            });
            return None;
        }
    }
    Some(params)
}

fn vars(params: &[Typed]) -> Vec<Term> {
    params.iter().map(|p| Term::Var(p.name.clone())).collect()
}

fn predicate(r: &mut Reader<'_>, sexp: &Sexp) -> Option<Atom> {
    let items = sexp.as_list().unwrap_or_default();
    let Some(first) = items.first() else {
        r.unexpected("a predicate `(NAME ?PARAM - TYPE …)`", sexp, "declare each predicate with its parameters");
        return None;
    };
    let name = r.name(first, "a predicate name")?;
    let rest = Sexp { kind: super::super::sexp::SexpKind::List(&items[1..]), span: sexp.span };
    let params = r.typed_list(&rest, true, None)?;
    Some(Atom { name, args: vars(&params), span: sexp.span })
}

fn task(r: &mut Reader<'_>, form: &Sexp, parts: &[Sexp]) -> Option<Atom> {
    let help = "a task is declared `(:task NAME :parameters (?P - TYPE …))`";
    let Some(name) = parts.get(1) else {
        r.unexpected("the task's name", form, help);
        return None;
    };
    let name = r.spelled(Namespace::Task, name, "the task's name")?;
    let keys = r.keywords(&parts[2..], &[":parameters"], help);
    let params = parameters(r, keys.get(&[":parameters"]).map(|(_, v)| v))?;
    Some(Atom { name, args: vars(&params), span: form.span })
}

fn method(r: &mut Reader<'_>, form: &Sexp, parts: &[Sexp], seen: &mut Vec<Name>) -> Option<Method> {
    let help = "a method is `(:method NAME :parameters (…) :task (TASK …) [:precondition …] [:ordered-subtasks …])`";
    let Some(name) = parts.get(1) else {
        r.unexpected("the method's name", form, help);
        return None;
    };
    let label = r.spelled(Namespace::Method, name, "the method's name")?;
    if let Some(first) = seen.iter().find(|m| m.text == label.text) {
        r.errors.push(SyntaxError::Duplicate {
            what: "method",
            name: label.text.to_string(),
            span: label.span,
            first: first.span,
        });
        return None;
    }
    seen.push(label.clone());
    let keys = r.keywords(&parts[2..], METHOD_KEYS, help);
    let params = parameters(r, keys.get(&[":parameters"]).map(|(_, v)| v))?;
    let mut scope: Scope = params.iter().map(|p| p.name.text.clone()).collect();
    let Some((_, task_sexp)) = keys.get(&[":task"]) else {
        r.unexpected("`:task (TASK ARG …)`", form, help);
        return None;
    };
    let head = head_task(r, task_sexp, &scope);
    let pre = keys.get(&[":precondition"]).map(|(_, p)| r.gd(p, &mut scope));
    let constraints = keys.get(&[":constraints"]).map(|(_, c)| r.gd(c, &mut scope));
    let subtasks = network(r, &keys, &scope, form.span);
    // Given but unreadable (reported): no method.
    if matches!(pre, Some(None)) || matches!(constraints, Some(None)) {
        return None;
    }
    let (pre, constraints) = (pre.flatten(), constraints.flatten());
    let known: Vec<SmolStr> = head.as_ref().map_or_else(Vec::new, |h| {
        h.args
            .iter()
            .filter_map(|t| match t {
                Term::Var(v) => Some(v.text.clone()),
                _ => None,
            })
            .collect()
    });
    let pre = precondition(&params, &known, pre, constraints, form.span);
    let branch = Branch { label: Some(label), pre, subtasks: subtasks?, span: form.span };
    Some(Method { head: head?, branches: vec![branch], span: form.span })
}

fn head_task(r: &mut Reader<'_>, sexp: &Sexp, scope: &Scope) -> Option<Atom> {
    let items = sexp.as_list().unwrap_or_default();
    let Some(first) = items.first() else {
        r.unexpected("the task `(TASK ARG …)` the method decomposes", sexp, "write `:task (NAME ?P …)`");
        return None;
    };
    let name = r.spelled(Namespace::Task, first, "a task name")?;
    let args: Vec<Option<Term>> = items[1..].iter().map(|a| r.term(a, scope)).collect();
    Some(Atom { name, args: args.into_iter().collect::<Option<_>>()?, span: sexp.span })
}

/// A method's or a problem's network from its keywords (none: no subtasks).
pub(super) fn network(
    r: &mut Reader<'_>,
    keys: &super::Keywords<'_>,
    scope: &Scope,
    span: Span,
) -> Option<super::super::ast::Network> {
    let given = keys.given(SUBTASK_KEYS);
    if let [(_, first), (key, again), ..] = given[..] {
        r.errors.push(SyntaxError::Duplicate { what: "subtask list", name: key.to_string(), span: again, first });
        return None;
    }
    let ordering = keys.get(&[":ordering"]).map(|(_, o)| o);
    let Some((key, tasks)) = keys.get(SUBTASK_KEYS) else {
        return r.network(Vec::new(), true, ordering, span);
    };
    let tasks = r.subtasks(tasks, scope)?;
    let ordered = key.starts_with(":ordered");
    r.network(tasks, ordered, ordering, span)
}

fn action(r: &mut Reader<'_>, form: &Sexp, parts: &[Sexp]) -> Option<Operator> {
    let help = "an action is `(:action NAME :parameters (…) [:precondition …] [:effect …])`";
    let Some(name) = parts.get(1) else {
        r.unexpected("the action's name", form, help);
        return None;
    };
    let name = r.spelled(Namespace::Task, name, "the action's name")?;
    let keys = r.keywords(&parts[2..], &[":parameters", ":precondition", ":effect"], help);
    let params = parameters(r, keys.get(&[":parameters"]).map(|(_, v)| v))?;
    let mut scope: Scope = params.iter().map(|p| p.name.text.clone()).collect();
    let pre = match keys.get(&[":precondition"]) {
        Some((_, p)) => Some(r.gd(p, &mut scope)?),
        None => None,
    };
    let (mut add, mut delete) = (Vec::new(), Vec::new());
    if let Some((_, e)) = keys.get(&[":effect"])
        && !r.effect(e, &scope, &mut add, &mut delete)
    {
        return None;
    }
    // An action's arguments all come from the subtask that calls it.
    let known: Vec<SmolStr> = params.iter().map(|p| p.name.text.clone()).collect();
    let pre = precondition(&params, &known, pre, None, form.span);
    let head = Atom { name, args: vars(&params), span: form.span };
    Some(Operator { head, pre, delete, add, cost: None, span: form.span })
}
