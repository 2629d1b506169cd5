//! `(define (problem NAME) …)`: objects, the initial task network, the initial state, a goal.

use super::super::ast::{Network, Problem};
use super::super::sexp::Sexp;
use super::cond::{Scope, precondition};
use super::domain::SUBTASK_KEYS;
use super::{Namespace, Reader};
use crate::source::Language;

pub(super) fn read(r: &mut Reader<'_>, form: &Sexp, name: &Sexp, body: &[Sexp]) -> Option<Problem> {
    let name = r.name(name, "the problem's name");
    let mut domain = None;
    let mut objects = Vec::new();
    let mut facts = Vec::new();
    let mut tasks = None;
    let mut params = Vec::new();
    let mut bindings = None;
    let mut goal = None;
    let mut ok = true;
    for item in body {
        let parts = item.as_list().unwrap_or_default();
        let Some(head) = parts.first().and_then(Sexp::as_symbol) else {
            r.unexpected("a problem item such as `(:init …)`", item, "HDDL problem items are keyword forms");
            continue;
        };
        match (head, parts.get(1)) {
            (":requirements", _) => {}
            (":domain", Some(d)) => domain = r.name(d, "the domain's name"),
            (":objects", _) => {
                let list = Sexp { kind: super::super::sexp::SexpKind::List(&parts[1..]), span: item.span };
                objects.extend(r.typed_list(&list, false, Some(Namespace::Object)).unwrap_or_default());
            }
            (":init", _) => {
                for fact in &parts[1..] {
                    if fact.as_list().and_then(|l| l.first()).and_then(Sexp::as_symbol) == Some("=") {
                        r.unsupported(
                            "numeric fluents in `:init`",
                            fact.span,
                            "htnc reads HDDL without numeric fluents",
                        );
                        ok = false;
                    } else if let Some(atom) = r.atom(fact, &Scope::new(), "a fact `(PREDICATE OBJECT …)`") {
                        facts.push(atom);
                    } else {
                        ok = false;
                    }
                }
            }
            (":htn", _) => match htn(r, item, &parts[1..]) {
                Some((net, ps, bind)) => {
                    tasks = Some(net);
                    params = ps;
                    bindings = bind;
                }
                None => ok = false,
            },
            (":goal", Some(g)) => {
                goal = r.gd(g, &mut Scope::new());
                ok &= goal.is_some();
            }
            (":domain" | ":goal", None) => {
                r.unexpected(
                    &format!("a value after `{head}`"),
                    item,
                    "write `(:domain NAME)` and `(:goal CONDITION)`",
                );
                ok = false;
            }
            (":metric" | ":constraints", _) => {
                r.unsupported(
                    format!("`{head}` in a problem"),
                    parts[0].span,
                    "htnc plans for the task network and the goal",
                );
                ok = false;
            }
            (other, _) => {
                let known = [":domain", ":requirements", ":objects", ":htn", ":init", ":goal"];
                let help = match crate::suggest::closest(other, known) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "problems have `:domain`, `:objects`, `:htn`, `:init` and `:goal`".to_string(),
                };
                r.unsupported(format!("the problem item `{other}`"), parts[0].span, help);
                ok = false;
            }
        }
    }
    let Some(domain) = domain else {
        r.unexpected("`(:domain NAME)`", form, "a problem names the domain it is for");
        return None;
    };
    let spellings = r.spellings();
    let tasks = tasks.unwrap_or_else(|| Network::Ordered(Vec::new(), form.span));
    ok.then_some(Problem {
        name: name?,
        domain,
        facts,
        tasks,
        span: form.span,
        language: Language::Hddl,
        objects,
        params,
        bindings,
        goal,
        spellings,
    })
}

type Htn = (Network, Vec<super::super::ast::Name>, Option<super::super::ast::Cond>);

/// `(:htn [:parameters (…)] [:ordered-subtasks …] [:ordering …] [:constraints …])`.
fn htn(r: &mut Reader<'_>, form: &Sexp, parts: &[Sexp]) -> Option<Htn> {
    let mut keys: Vec<&str> = vec![":parameters", ":ordering", ":constraints"];
    keys.extend(SUBTASK_KEYS);
    let help = "the initial network is `(:htn :parameters (…) :ordered-subtasks (and …))`";
    let given = r.keywords(parts, &keys, help);
    let params = match given.get(&[":parameters"]) {
        Some((_, p)) => r.typed_list(p, true, None)?,
        None => Vec::new(),
    };
    let mut scope: Scope = params.iter().map(|p| p.name.text.clone()).collect();
    let constraints = match given.get(&[":constraints"]) {
        Some((_, c)) => Some(r.gd(c, &mut scope)?),
        None => None,
    };
    let net = super::domain::network(r, &given, &scope, form.span)?;
    let bindings =
        (!params.is_empty() || constraints.is_some()).then(|| precondition(&params, &[], None, constraints, form.span));
    Some((net, params.into_iter().map(|p| p.name).collect(), bindings))
}
