//! Reads s-expressions as domain and problem forms, collecting every shape error.

use smol_str::SmolStr;

use super::ast::*;
use super::error::SyntaxError;
use super::sexp::{Sexp, SexpKind};
use crate::source::Language;

/// Reads the top-level forms of a file.
pub fn read_file(sexps: &[Sexp], language: Language, errors: &mut Vec<SyntaxError>) -> File {
    let mut file = File::default();
    for sexp in sexps {
        let head = sexp.as_list().and_then(|items| items.first()).and_then(Sexp::as_symbol);
        match head {
            Some("defdomain") => {
                if let Some(d) = read_domain(sexp, language, errors) {
                    file.domains.push(d);
                }
            }
            Some("defproblem") => {
                if let Some(p) = read_problem(sexp, language, errors) {
                    file.problems.push(p);
                }
            }
            _ => errors.push(unexpected("`(defdomain …)` or `(defproblem …)`", sexp, None)),
        }
    }
    file
}

fn unexpected(expected: &str, found: &Sexp, help: Option<&str>) -> SyntaxError {
    SyntaxError::Unexpected {
        expected: expected.to_string(),
        found: found.describe().to_string(),
        span: found.span,
        help: help.map(str::to_string),
    }
}

fn missing(expected: &str, form: &Sexp, help: &str) -> SyntaxError {
    SyntaxError::Unexpected {
        expected: expected.to_string(),
        found: "the end of the form".to_string(),
        span: form.span,
        help: Some(help.to_string()),
    }
}

fn name(sexp: &Sexp, what: &str, errors: &mut Vec<SyntaxError>) -> Option<Name> {
    match sexp.as_symbol() {
        Some(text) => Some(Name { text: SmolStr::new(text), span: sexp.span }),
        None => {
            errors.push(unexpected(what, sexp, None));
            None
        }
    }
}

/// `nil` is SHOP's empty list.
fn is_nil(sexp: &Sexp) -> bool {
    matches!(sexp.kind, SexpKind::Symbol(s) if s == "nil")
}

fn list_items<'a>(sexp: &Sexp<'a>) -> Option<&'a [Sexp<'a>]> {
    if is_nil(sexp) { Some(&[]) } else { sexp.as_list() }
}

fn read_domain(form: &Sexp, language: Language, errors: &mut Vec<SyntaxError>) -> Option<Domain> {
    let items = form.as_list()?;
    let help = "a domain is written `(defdomain NAME (ITEM …))`";
    let Some(name_sexp) = items.get(1) else {
        errors.push(missing("the domain's name", form, help));
        return None;
    };
    let name = name(name_sexp, "the domain's name (a symbol)", errors)?;
    let Some(body) = items.get(2) else {
        errors.push(missing("the list of operators, methods and axioms", form, help));
        return None;
    };
    for extra in &items[3..] {
        errors.push(unexpected("the end of the domain", extra, Some("all items go inside the one item list")));
    }
    let Some(body_items) = list_items(body) else {
        errors.push(unexpected("the list of operators, methods and axioms", body, Some(help)));
        return None;
    };
    let items = body_items.iter().filter_map(|item| read_item(item, errors)).collect();
    Some(Domain {
        name,
        items,
        written_items: body_items.len(),
        span: form.span,
        language,
        declarations: Declarations::default(),
        spellings: Spellings::default(),
    })
}

fn read_item(form: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Item> {
    let head = form.as_list().and_then(|items| items.first()).and_then(Sexp::as_symbol);
    match head {
        Some(":operator") => read_operator(form, errors).map(|o| Item::Operator(Box::new(o))),
        Some(":method") => read_method(form, errors).map(|m| Item::Method(Box::new(m))),
        Some(":-") => read_axiom(form, errors).map(|a| Item::Axiom(Box::new(a))),
        Some(other) => {
            let suggestion = crate::suggest::closest(other, [":operator", ":method", ":-"]);
            let help = match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => "domain items are `(:operator …)`, `(:method …)` and `(:- …)`".to_string(),
            };
            errors.push(SyntaxError::Unexpected {
                expected: "`:operator`, `:method` or `:-`".to_string(),
                found: format!("`{other}`"),
                span: form.as_list().map_or(form.span, |items| items[0].span),
                help: Some(help),
            });
            None
        }
        None => {
            errors.push(unexpected("a domain item `(:operator …)`, `(:method …)` or `(:- …)`", form, None));
            None
        }
    }
}

fn read_operator(form: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Operator> {
    let items = form.as_list()?;
    let help = "an operator is written `(:operator (!NAME ?PARAM …) PRECONDITION DELETE-LIST ADD-LIST [COST])`";
    if items.len() < 5 {
        errors.push(missing("a head, a precondition, a delete list and an add list", form, help));
        return None;
    }
    for extra in items.iter().skip(6) {
        errors.push(unexpected("the end of the operator", extra, Some(help)));
    }
    let head = read_atom(&items[1], "the operator's head `(!NAME ?PARAM …)`", errors);
    let pre = read_cond(&items[2], errors);
    let delete = read_effects(&items[3], errors);
    let add = read_effects(&items[4], errors);
    let cost = items.get(5).and_then(|c| read_term(c, errors));
    Some(Operator { head: head?, pre: pre?, delete: delete?, add: add?, cost, span: form.span })
}

fn read_effects(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Vec<Atom>> {
    let Some(items) = list_items(sexp) else {
        errors.push(unexpected("a list of effects", sexp, None));
        return None;
    };
    if items.first().and_then(Sexp::as_symbol).is_some() {
        // A single atom written where a list of atoms belongs.
        return read_effect(sexp, errors).map(|a| vec![a]);
    }
    let mut ok = true;
    let mut out = Vec::new();
    for item in items {
        match read_effect(item, errors) {
            Some(a) => out.push(a),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn read_effect(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Atom> {
    let head = sexp.as_list().and_then(|items| items.first()).and_then(Sexp::as_symbol);
    if let Some(kw @ ("forall" | "and" | "not" | "or")) = head {
        errors.push(SyntaxError::Unexpected {
            expected: "an atom".to_string(),
            found: format!("a `{kw}` effect"),
            span: sexp.span,
            help: Some("effects are plain atoms; conditional (`forall`) effects are not supported yet".to_string()),
        });
        return None;
    }
    read_atom(sexp, "an effect atom `(PREDICATE ARG …)`", errors)
}

fn read_method(form: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Method> {
    let items = form.as_list()?;
    let help = "a method is written `(:method (NAME ?PARAM …) [LABEL] PRECONDITION SUBTASKS …)`";
    let Some(head_sexp) = items.get(1) else {
        errors.push(missing("the method's head", form, help));
        return None;
    };
    let head = read_atom(head_sexp, "the method's head `(NAME ?PARAM …)`", errors);
    let branches = read_branches(
        form,
        &items[2..],
        errors,
        |label, rest, errors| {
            let [pre, subtasks] = rest else { unreachable!("read_branches hands over two forms") };
            let span = label.as_ref().map_or(pre.span, |l| l.span).to(subtasks.span);
            let pre = read_cond(pre, errors);
            let subtasks = read_network(subtasks, errors);
            Some(Branch { label, pre: pre?, subtasks: subtasks?, span })
        },
        2,
        "a precondition and a subtask list",
        help,
    )?;
    Some(Method { head: head?, branches, span: form.span })
}

fn read_axiom(form: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Axiom> {
    let items = form.as_list()?;
    let help = "an axiom is written `(:- (PREDICATE ?PARAM …) [LABEL] TAIL …)`";
    let Some(head_sexp) = items.get(1) else {
        errors.push(missing("the axiom's head", form, help));
        return None;
    };
    let head = read_atom(head_sexp, "the axiom's head `(PREDICATE ?PARAM …)`", errors);
    let branches = read_branches(
        form,
        &items[2..],
        errors,
        |label, rest, errors| {
            let tail = read_cond(&rest[0], errors)?;
            Some(AxiomBranch { label, tail })
        },
        1,
        "a tail",
        help,
    )?;
    Some(Axiom { head: head?, branches, span: form.span })
}

/// Splits `[LABEL] FORM… [LABEL] FORM…` into branches of `width` forms each.
fn read_branches<B>(
    form: &Sexp,
    mut rest: &[Sexp],
    errors: &mut Vec<SyntaxError>,
    mut read: impl FnMut(Option<Name>, &[Sexp], &mut Vec<SyntaxError>) -> Option<B>,
    width: usize,
    what: &str,
    help: &str,
) -> Option<Vec<B>> {
    let mut branches = Vec::new();
    let mut ok = true;
    if rest.is_empty() {
        errors.push(missing(what, form, help));
        return None;
    }
    while !rest.is_empty() {
        let label = match rest[0].kind {
            SexpKind::Symbol(s) if s != "nil" => {
                let l = Name { text: s.into(), span: rest[0].span };
                rest = &rest[1..];
                Some(l)
            }
            _ => None,
        };
        if rest.len() < width {
            let at = rest.first().map_or(form.span, |s| s.span);
            errors.push(SyntaxError::Unexpected {
                expected: what.to_string(),
                found: "the end of the form".to_string(),
                span: label.as_ref().map_or(at, |l| l.span),
                help: Some(help.to_string()),
            });
            return None;
        }
        match read(label, &rest[..width], errors) {
            Some(b) => branches.push(b),
            None => ok = false,
        }
        rest = &rest[width..];
    }
    ok.then_some(branches)
}

/// Reads `(name ARG …)`.
pub(crate) fn read_atom(sexp: &Sexp, what: &str, errors: &mut Vec<SyntaxError>) -> Option<Atom> {
    let Some(items) = sexp.as_list() else {
        errors.push(unexpected(what, sexp, None));
        return None;
    };
    let Some(first) = items.first() else {
        errors.push(unexpected(what, sexp, None));
        return None;
    };
    let name = name(first, what, errors)?;
    let args = read_terms(&items[1..], errors)?;
    Some(Atom { name, args, span: sexp.span })
}

fn read_terms(sexps: &[Sexp], errors: &mut Vec<SyntaxError>) -> Option<Vec<Term>> {
    let mut ok = true;
    let mut out = Vec::with_capacity(sexps.len());
    for s in sexps {
        match read_term(s, errors) {
            Some(t) => out.push(t),
            None => ok = false,
        }
    }
    ok.then_some(out)
}

fn read_term(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Term> {
    Some(match sexp.kind {
        SexpKind::Variable(v) => Term::Var(Name { text: v.into(), span: sexp.span }),
        SexpKind::Symbol(s) | SexpKind::String(s) => Term::Symbol(Name { text: s.into(), span: sexp.span }),
        SexpKind::Int(i) => Term::Int(i, sexp.span),
        SexpKind::Float(f) => Term::Float(f, sexp.span),
        SexpKind::List(_) => Term::Call(read_call(sexp, errors)?),
    })
}

/// Reads `(f ARG …)` or SHOP's `(call f ARG …)`.
fn read_call(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Call> {
    let items = sexp.as_list()?;
    let what = "a hook call `(HOOK ARG …)`";
    let mut items = items;
    match (items.first().and_then(Sexp::as_symbol), items.get(1)) {
        // SHOP2's `(eval (f ARG …))` evaluates a Lisp call, as `call` does.
        (Some("eval"), Some(inner)) if items.len() == 2 && inner.as_list().is_some() => {
            return read_call(inner, errors);
        }
        (Some("call"), _) => items = &items[1..],
        _ => {}
    }
    let Some(first) = items.first() else {
        errors.push(unexpected(what, sexp, Some("name the hook to call")));
        return None;
    };
    let hook = name(first, "the name of a hook", errors)?;
    let args = read_terms(&items[1..], errors)?;
    Some(Call { hook, args, span: sexp.span })
}

/// Reads a precondition or axiom tail, with SHOP's shorthands.
pub(crate) fn read_cond(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Cond> {
    let Some(items) = list_items(sexp) else {
        errors.push(unexpected(
            "a condition (a list of literals)",
            sexp,
            Some("write `()` for a condition that always holds"),
        ));
        return None;
    };
    match items.first() {
        None => Some(Cond::And(Vec::new(), sexp.span)),
        Some(first) if first.as_list().is_some() || is_nil(first) => {
            let conds: Vec<Option<Cond>> = items.iter().map(|i| read_literal(i, errors)).collect();
            let conds: Option<Vec<Cond>> = conds.into_iter().collect();
            Some(Cond::And(conds?, sexp.span))
        }
        Some(_) => read_literal(sexp, errors),
    }
}

fn read_literal(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Cond> {
    if is_nil(sexp) {
        return Some(Cond::And(Vec::new(), sexp.span));
    }
    let Some(items) = sexp.as_list() else {
        errors.push(unexpected("a literal `(PREDICATE ARG …)`", sexp, None));
        return None;
    };
    let Some(head) = items.first() else {
        return Some(Cond::And(Vec::new(), sexp.span));
    };
    let span = sexp.span;
    let args = &items[1..];
    let arity = |n: usize, form: &str, errors: &mut Vec<SyntaxError>| {
        if args.len() == n {
            true
        } else {
            errors.push(SyntaxError::Unexpected {
                expected: format!("{n} argument{}", if n == 1 { "" } else { "s" }),
                found: format!("{}", args.len()),
                span,
                help: Some(format!("write it as `{form}`")),
            });
            false
        }
    };
    match head.as_symbol() {
        Some("and") => {
            let conds: Option<Vec<Cond>> =
                args.iter().map(|a| read_literal(a, errors)).collect::<Vec<_>>().into_iter().collect();
            Some(Cond::And(conds?, span))
        }
        Some("or") => {
            let conds: Option<Vec<Cond>> =
                args.iter().map(|a| read_literal(a, errors)).collect::<Vec<_>>().into_iter().collect();
            Some(Cond::Or(conds?, span))
        }
        Some("not") => {
            if !arity(1, "(not LITERAL)", errors) {
                return None;
            }
            Some(Cond::Not(Box::new(read_cond(&args[0], errors)?), span))
        }
        Some("imply") => {
            if !arity(2, "(imply CONDITION CONDITION)", errors) {
                return None;
            }
            let a = read_cond(&args[0], errors);
            let b = read_cond(&args[1], errors);
            Some(Cond::Imply(Box::new(a?), Box::new(b?), span))
        }
        Some("forall") => {
            if !arity(3, "(forall (?VAR …) CONDITION CONDITION)", errors) {
                return None;
            }
            let vars = read_var_list(&args[0], errors);
            let a = read_cond(&args[1], errors);
            let b = read_cond(&args[2], errors);
            Some(Cond::Forall(vars?, Box::new(a?), Box::new(b?), span))
        }
        Some("equal" | "=") => {
            if !arity(2, "(equal TERM TERM)", errors) {
                return None;
            }
            let a = read_term(&args[0], errors);
            let b = read_term(&args[1], errors);
            Some(Cond::Equal(a?, b?, span))
        }
        Some("assign") => {
            if !arity(2, "(assign ?VAR TERM)", errors) {
                return None;
            }
            let var = match args[0].kind {
                SexpKind::Variable(v) => Name { text: v.into(), span: args[0].span },
                _ => {
                    errors.push(unexpected("a variable to assign to", &args[0], None));
                    return None;
                }
            };
            Some(Cond::Assign(var, read_term(&args[1], errors)?, span))
        }
        Some("bound") => {
            if !arity(1, "(bound ?VAR)", errors) {
                return None;
            }
            match args[0].kind {
                SexpKind::Variable(v) => Some(Cond::Bound(Name { text: v.into(), span: args[0].span }, span)),
                _ => {
                    errors.push(unexpected(
                        "a variable",
                        &args[0],
                        Some("`bound` tests whether a variable has a value"),
                    ));
                    None
                }
            }
        }
        Some("call" | "eval") => Some(Cond::Call(read_call(sexp, errors)?)),
        Some(kw) if kw.starts_with(':') => {
            errors.push(SyntaxError::Unexpected {
                expected: "a literal".to_string(),
                found: format!("`{kw}`"),
                span: head.span,
                help: Some("SHOP's `:first` and `:sort-by` precondition forms are not supported".to_string()),
            });
            None
        }
        _ => read_atom(sexp, "a literal `(PREDICATE ARG …)`", errors).map(Cond::Atom),
    }
}

fn read_var_list(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Vec<Name>> {
    let Some(items) = list_items(sexp) else {
        errors.push(unexpected("a list of variables", sexp, None));
        return None;
    };
    let mut out = Vec::new();
    for item in items {
        match item.kind {
            SexpKind::Variable(v) => out.push(Name { text: v.into(), span: item.span }),
            _ => {
                errors.push(unexpected("a variable", item, None));
                return None;
            }
        }
    }
    Some(out)
}

/// Reads a task network: a list of tasks, a single task, or `(:ordered …)` / `(:unordered …)`.
pub(crate) fn read_network(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Network> {
    let Some(items) = list_items(sexp) else {
        errors.push(unexpected("a list of subtasks", sexp, Some("write `()` for no subtasks")));
        return None;
    };
    let members = |items: &[Sexp], errors: &mut Vec<SyntaxError>| -> Option<Vec<Network>> {
        let nets: Vec<Option<Network>> = items.iter().map(|i| read_member(i, errors)).collect();
        nets.into_iter().collect()
    };
    match items.first().and_then(Sexp::as_symbol) {
        None => Some(Network::Ordered(members(items, errors)?, sexp.span)),
        Some(":ordered") => Some(Network::Ordered(members(&items[1..], errors)?, sexp.span)),
        Some(":unordered") => Some(Network::Unordered(members(&items[1..], errors)?, sexp.span)),
        Some(_) => read_atom(sexp, "a task", errors).map(Network::Task),
    }
}

fn read_member(sexp: &Sexp, errors: &mut Vec<SyntaxError>) -> Option<Network> {
    match sexp.as_list().and_then(|items| items.first()).and_then(Sexp::as_symbol) {
        Some(":ordered" | ":unordered") => read_network(sexp, errors),
        Some(_) => read_atom(sexp, "a task `(NAME ARG …)`", errors).map(Network::Task),
        None => {
            errors.push(unexpected("a task `(NAME ARG …)`", sexp, None));
            None
        }
    }
}

fn read_problem(form: &Sexp, language: Language, errors: &mut Vec<SyntaxError>) -> Option<Problem> {
    let items = form.as_list()?;
    let help = "a problem is written `(defproblem NAME DOMAIN (FACT …) (TASK …))`";
    if items.len() < 5 {
        errors.push(missing("a name, a domain, the initial facts and the tasks", form, help));
        return None;
    }
    for extra in &items[5..] {
        errors.push(unexpected("the end of the problem", extra, Some(help)));
    }
    let problem_name = name(&items[1], "the problem's name", errors);
    let domain = name(&items[2], "the domain's name", errors);
    let facts = match list_items(&items[3]) {
        Some(facts) => facts
            .iter()
            .map(|f| read_atom(f, "a fact `(PREDICATE ARG …)`", errors))
            .collect::<Vec<_>>()
            .into_iter()
            .collect::<Option<Vec<_>>>(),
        None => {
            errors.push(unexpected("a list of facts", &items[3], Some(help)));
            None
        }
    };
    let tasks = read_network(&items[4], errors);
    Some(Problem {
        name: problem_name?,
        domain: domain?,
        facts: facts?,
        tasks: tasks?,
        span: form.span,
        language,
        objects: Vec::new(),
        params: Vec::new(),
        bindings: None,
        goal: None,
        spellings: Spellings::default(),
    })
}
