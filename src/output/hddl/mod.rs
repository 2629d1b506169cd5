//! Domains and problems exported to HDDL, for the planners of the IPC HTN tracks.
//!
//! SHOP's if-then-else becomes one HDDL method per branch whose precondition also says that no
//! earlier branch applies; axioms that do not recurse are inlined; names are the HDDL names of
//! `ir::names`, so plans htnc writes in the IPC format verify against the export. What HDDL
//! cannot say (recursive axioms, hooks, `assign`, costs, numbers as objects) is reported, one
//! diagnostic each, and nothing is written.

mod cond;

use std::collections::BTreeSet;

use miette::Diagnostic;
use thiserror::Error;

use crate::ir::names::{HddlNames, is_hddl_name};
use crate::ir::{Domain, Network, Problem, TaskKind, TaskTemplate, Term, Value, VarId};
use crate::source::Span;
use cond::{Frame, Writer};

/// What cannot be exported.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum ExportError {
    /// A construct HDDL cannot express.
    #[error("HDDL cannot express {construct}")]
    #[diagnostic(code(htnc::export::unsupported))]
    Unsupported {
        /// What it is.
        construct: String,
        /// Where.
        #[label("not expressible in HDDL")]
        span: Span,
        /// What to do.
        #[help]
        help: String,
    },
    /// A name that is not an HDDL name.
    #[error("{what} `{name}` is not an HDDL name")]
    #[diagnostic(
        code(htnc::export::not_a_name),
        help("HDDL names start with a letter and hold letters, digits, `-` and `_`; rename it")
    )]
    NotAName {
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
        /// Where.
        #[label("here")]
        span: Span,
    },
}

/// Where a diagnostic of an export points: the domain's file or a problem's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origin {
    /// The domain.
    Domain,
    /// The problem at this index of the list exported.
    Problem(usize),
}

/// An exported domain and its problems.
#[derive(Clone, Debug)]
pub struct Export {
    /// The domain's HDDL text.
    pub domain: String,
    /// Each problem's name and HDDL text.
    pub problems: Vec<(String, String)>,
}

/// Exports a domain with some of its problems.
pub fn export(domain: &Domain, problems: &[&Problem]) -> Result<Export, Vec<(Origin, ExportError)>> {
    let names = HddlNames::of(domain);
    let recursive = recursive_predicates(domain);
    let mut stated = vec![false; domain.predicates.len()];
    for op in &domain.operators {
        op.add.iter().for_each(|a| stated[a.pred.index()] = true);
    }
    for p in problems {
        for f in &p.facts {
            if let Some(id) =
                domain.pred_index.iter().find(|((n, a), _)| *n == f.pred && *a == f.args.len()).map(|(_, id)| id)
            {
                stated[id.index()] = true;
            }
        }
    }
    let mut w =
        Writer { domain, recursive: &recursive, stated: &stated, constants: BTreeSet::new(), errors: Vec::new() };
    let body = items(&mut w, &names);
    check_names(domain, &names, &stated, &mut w.errors);
    let mut errors: Vec<(Origin, ExportError)> = w.errors.drain(..).map(|e| (Origin::Domain, e)).collect();
    let mut texts = Vec::new();
    for (i, p) in problems.iter().enumerate() {
        match problem(domain, p, &names, &w.constants) {
            Ok(text) => texts.push((p.name.to_string(), text)),
            Err(es) => errors.extend(es.into_iter().map(|e| (Origin::Problem(i), e))),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let mut out = format!("(define (domain {})\n", domain.name);
    out.push_str("  (:requirements :hierarchy :method-preconditions :negative-preconditions :equality\n");
    out.push_str("    :disjunctive-preconditions :existential-preconditions :universal-preconditions)\n");
    if !w.constants.is_empty() {
        out.push_str(&format!("  (:constants {})\n", w.constants.iter().cloned().collect::<Vec<_>>().join(" ")));
    }
    out.push_str("  (:predicates");
    for (p, pred) in domain.predicates.iter().enumerate() {
        if domain.axioms_of[p].is_empty() || stated[p] {
            out.push_str(&format!("\n    ({}{})", pred.name, params(pred.arity)));
        }
    }
    out.push_str(")\n");
    out.push_str(&body);
    out.push_str(")\n");
    Ok(Export { domain: out, problems: texts })
}

fn params(n: usize) -> String {
    (1..=n).map(|i| format!(" ?p{i}")).collect()
}

/// Task declarations, methods and actions.
fn items(w: &mut Writer<'_>, names: &HddlNames) -> String {
    let domain = w.domain;
    let mut out = String::new();
    for (t, task) in domain.tasks.iter().enumerate() {
        if matches!(task.kind, TaskKind::Compound(_)) {
            let name = names.task(crate::ir::TaskId(t as u32));
            out.push_str(&format!("  (:task {name} :parameters ({}))\n", params(task.arity).trim_start()));
        }
    }
    for (m, method) in domain.methods.iter().enumerate() {
        for b in 0..method.branches.len() {
            out.push_str(&branch(w, names, m, b));
        }
    }
    for op in &domain.operators {
        out.push_str(&action(w, names, op));
    }
    out
}

/// One branch as an HDDL method: its precondition, and that no earlier branch's holds.
fn branch(w: &mut Writer<'_>, names: &HddlNames, m: usize, b: usize) -> String {
    let method = &w.domain.methods[m];
    let mut taken = BTreeSet::new();
    let mut frame = Frame::new(&method.vars, &mut taken);
    let head_vars: Vec<VarId> = method.head.iter().filter_map(var).collect();
    head_vars.iter().for_each(|v| frame.bound[v.0 as usize] = true);
    let head_frame = frame.clone();
    let mut parts = Vec::new();
    for earlier in &method.branches[..b] {
        // Earlier branches are read with the head's bindings only; the variables they bind
        // themselves are local to them, renamed apart from this branch's parameters.
        let mut local = head_frame.clone();
        for v in 0..local.names.len() {
            if !local.bound[v] {
                local.names[v] = cond::fresh(&method.vars.names[v].as_str(), &mut taken);
            }
        }
        let text = w.cond(&earlier.pre, &mut local, method.span);
        let own = bound_since(&head_frame, &local);
        parts.push(format!("(not {})", cond::quantify("exists", &own, text)));
    }
    let branch = &method.branches[b];
    let own = w.conjuncts(&branch.pre, &mut frame, branch.span);
    parts.splice(0..0, own);
    let mut used = head_vars.clone();
    used.extend(
        (0..method.vars.len()).map(|v| VarId(v as u16)).filter(|v| frame.bound[v.0 as usize] && !head_vars.contains(v)),
    );
    let task = names.task(method.task);
    let head: Vec<String> = method.head.iter().map(|t| w.term(t, &frame, method.span)).collect();
    let params: Vec<String> = used.iter().map(|v| frame.names[v.0 as usize].clone()).collect();
    format!(
        "  (:method {}\n    :parameters ({})\n    :task ({task}{})\n    :precondition {}\n{})\n",
        names.branch(crate::ir::MethodId(m as u32), b),
        params.join(" "),
        head.iter().map(|h| format!(" {h}")).collect::<String>(),
        and(&parts),
        network(w, names, &branch.subtasks, &frame, "    "),
    )
}

/// `:ordered-subtasks` for a total order, else `:subtasks` with `:ordering`.
fn network(w: &mut Writer<'_>, names: &HddlNames, net: &Network, frame: &Frame, indent: &str) -> String {
    let task = |w: &mut Writer<'_>, i: usize, t: &TaskTemplate| {
        let args: String = t.args.iter().map(|a| format!(" {}", w.term(a, frame, t.span))).collect();
        format!("(t{i} ({}{args}))", names.task(t.task))
    };
    let tasks: Vec<String> = net.tasks().iter().enumerate().map(|(i, t)| task(w, i, t)).collect();
    match net.total_order() {
        Some(order) => {
            let listed: Vec<&str> = order.iter().map(|&i| tasks[i].as_str()).collect();
            format!("{indent}:ordered-subtasks {}", and(&listed.iter().map(|s| s.to_string()).collect::<Vec<_>>()))
        }
        None => {
            let edges: Vec<String> = net.edges().iter().map(|(a, b)| format!("(< t{a} t{b})")).collect();
            format!("{indent}:subtasks (and {})\n{indent}:ordering (and {})", tasks.join(" "), edges.join(" "))
        }
    }
}

fn action(w: &mut Writer<'_>, names: &HddlNames, op: &crate::ir::Operator) -> String {
    let mut taken = BTreeSet::new();
    let mut frame = Frame::new(&op.vars, &mut taken);
    let head_vars: Vec<VarId> = op.head.iter().filter_map(var).collect();
    head_vars.iter().for_each(|v| frame.bound[v.0 as usize] = true);
    let pre = and(&w.conjuncts(&op.pre, &mut frame, op.span));
    // Variables the precondition binds beyond the head: existential, unless an effect uses them.
    let extra: Vec<VarId> = (0..op.vars.len())
        .map(|v| VarId(v as u16))
        .filter(|v| frame.bound[v.0 as usize] && !head_vars.contains(v))
        .collect();
    for atom in op.delete.iter().chain(op.add.iter()) {
        if let Some(v) = atom.args.iter().filter_map(var).find(|v| extra.contains(v)) {
            w.errors.push(ExportError::Unsupported {
                construct: format!("an effect on `{}`, which the precondition binds", frame.names[v.0 as usize]),
                span: atom.span,
                help: "an HDDL action's effects use only its parameters: make the variable a parameter of the operator"
                    .into(),
            });
        }
    }
    if !matches!(&op.cost, Term::Const(Value::Int(1))) {
        let help = "the IPC 2020 HTN tracks have no action costs; drop the cost";
        w.errors.push(ExportError::Unsupported {
            construct: "operator costs".into(),
            span: op.span,
            help: help.into(),
        });
    }
    let extra_names: Vec<String> = extra.iter().map(|v| frame.names[v.0 as usize].clone()).collect();
    let pre = cond::quantify("exists", &extra_names, pre);
    let effect = |w: &mut Writer<'_>, atoms: &[crate::ir::Atom], negate: bool| -> Vec<String> {
        atoms
            .iter()
            .map(|a| {
                let args: String = a.args.iter().map(|t| format!(" {}", w.term(t, &frame, a.span))).collect();
                let atom = format!("({}{args})", w.domain.predicates[a.pred.index()].name);
                if negate { format!("(not {atom})") } else { atom }
            })
            .collect()
    };
    let mut effects = effect(w, &op.delete, true);
    effects.extend(effect(w, &op.add, false));
    let params: Vec<String> = head_vars.iter().map(|v| frame.names[v.0 as usize].clone()).collect();
    format!(
        "  (:action {}\n    :parameters ({})\n    :precondition {pre}\n    :effect (and {}))\n",
        names.task(op.task),
        params.join(" "),
        effects.join(" ")
    )
}

/// `(and PART …)`, or the one part.
fn and(parts: &[String]) -> String {
    match parts {
        [] => "(and)".to_string(),
        [one] => one.clone(),
        _ => format!("(and {})", parts.join(" ")),
    }
}

/// The variables `after` has bound that `before` had not, by name.
fn bound_since(before: &Frame, after: &Frame) -> Vec<String> {
    (0..after.bound.len()).filter(|&v| after.bound[v] && !before.bound[v]).map(|v| after.names[v].clone()).collect()
}

fn var(t: &Term) -> Option<VarId> {
    match t {
        Term::Var(v) => Some(*v),
        _ => None,
    }
}

/// Task and predicate names that are not HDDL names, and tasks that would share one.
fn check_names(domain: &Domain, names: &HddlNames, stated: &[bool], errors: &mut Vec<ExportError>) {
    for (t, task) in domain.tasks.iter().enumerate() {
        let name = names.task(crate::ir::TaskId(t as u32));
        if !is_hddl_name(name) {
            errors.push(ExportError::NotAName { what: "the task", name: name.to_string(), span: task.span });
        }
    }
    for (a, b) in names.clashes() {
        let (first, second) = (&domain.tasks[a.index()], &domain.tasks[b.index()]);
        errors.push(ExportError::Unsupported {
            construct: format!("both `{}` and `{}`", first.name, second.name),
            span: second.span,
            help: format!("both would be named `{}` in HDDL, where actions have no `!`; rename one", names.task(a)),
        });
    }
    for (p, pred) in domain.predicates.iter().enumerate() {
        if (domain.axioms_of[p].is_empty() || stated[p]) && !is_hddl_name(&pred.name.as_str()) {
            let span = domain.axioms_of[p].first().map_or(Span::default(), |a| domain.axioms[a.index()].span);
            errors.push(ExportError::NotAName { what: "the predicate", name: pred.name.to_string(), span });
        }
    }
}

/// Per predicate: is it defined by axioms that use it again, directly or through others?
fn recursive_predicates(domain: &Domain) -> Vec<bool> {
    let n = domain.predicates.len();
    let mut uses: Vec<Vec<usize>> = vec![Vec::new(); n];
    for axiom in &domain.axioms {
        let mut atoms = Vec::new();
        for (_, tail) in &axiom.branches {
            atoms_of(tail, &mut atoms);
        }
        uses[axiom.pred.index()].extend(atoms.into_iter().filter(|&q| !domain.axioms_of[q].is_empty()));
    }
    (0..n)
        .map(|p| {
            let mut seen = vec![false; n];
            let mut stack = uses[p].clone();
            while let Some(q) = stack.pop() {
                if q == p {
                    return true;
                }
                if !std::mem::replace(&mut seen[q], true) {
                    stack.extend(&uses[q]);
                }
            }
            false
        })
        .collect()
}

fn atoms_of(c: &crate::ir::Cond, out: &mut Vec<usize>) {
    use crate::ir::Cond;
    match c {
        Cond::And(items) | Cond::Or(items) => items.iter().for_each(|i| atoms_of(i, out)),
        Cond::Not(i) => atoms_of(i, out),
        Cond::Forall(a, b) => {
            atoms_of(a, out);
            atoms_of(b, out);
        }
        Cond::Atom(a) => out.push(a.pred.index()),
        _ => {}
    }
}

/// A problem: its objects (the symbols it uses that are not the domain's constants), its
/// network and its initial state.
fn problem(
    domain: &Domain,
    p: &Problem,
    names: &HddlNames,
    constants: &BTreeSet<String>,
) -> Result<String, Vec<ExportError>> {
    let mut errors = Vec::new();
    let mut objects: BTreeSet<String> = BTreeSet::new();
    let mut name = |v: &Value, errors: &mut Vec<ExportError>| match v {
        Value::Sym(s) if is_hddl_name(&s.as_str()) => {
            if !constants.contains(&*s.as_str()) {
                objects.insert(s.to_string());
            }
            s.to_string()
        }
        other => {
            errors.push(ExportError::NotAName { what: "the object", name: other.to_string(), span: Span::default() });
            "()".into()
        }
    };
    let mut facts = Vec::new();
    for f in &p.facts {
        let args: String = f.args.iter().map(|a| format!(" {}", name(a, &mut errors))).collect();
        facts.push(format!("({}{args})", f.pred));
    }
    let mut tasks = Vec::new();
    for (i, t) in p.tasks.tasks().iter().enumerate() {
        let args: String = t
            .args
            .iter()
            .map(|a| match a {
                Term::Const(v) => format!(" {}", name(v, &mut errors)),
                _ => " ()".into(),
            })
            .collect();
        tasks.push(format!("(t{i} ({}{args}))", names.task(t.task)));
    }
    if p.bindings.is_some() || p.goal.is_some() {
        errors.push(ExportError::Unsupported {
            construct: "a problem read from HDDL".into(),
            span: Span::default(),
            help: "export htnc's own problems; an HDDL problem already is HDDL".into(),
        });
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    let network = match p.tasks.total_order() {
        Some(order) => format!(
            ":ordered-subtasks (and {})",
            order.iter().map(|&i| tasks[i].as_str()).collect::<Vec<_>>().join(" ")
        ),
        None => {
            let edges: Vec<String> = p.tasks.edges().iter().map(|(a, b)| format!("(< t{a} t{b})")).collect();
            format!(":subtasks (and {})\n    :ordering (and {})", tasks.join(" "), edges.join(" "))
        }
    };
    Ok(format!(
        "(define (problem {})\n  (:domain {})\n  (:objects {})\n  (:htn\n    :parameters ()\n    {network})\n  (:init\n    {}))\n",
        p.name,
        domain.name,
        objects.into_iter().collect::<Vec<_>>().join(" "),
        facts.join("\n    ")
    ))
}
