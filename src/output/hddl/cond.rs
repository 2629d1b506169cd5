//! Conditions as HDDL: SHOP's variables that a literal leaves unbound become quantified
//! variables (`(not (on ?above ?x))` with `?above` unbound is `(not (exists (?above) …))`),
//! and axioms that do not recurse are inlined as the disjunction of their tails.

use std::collections::BTreeSet;

use super::ExportError;
use crate::ir::names::is_hddl_name;
use crate::ir::{Atom, Cond, Domain, Term, Value, VarId, Vars};
use crate::source::Span;

/// How each variable of one clause is written, and which are bound at this point.
#[derive(Clone, Debug)]
pub(super) struct Frame {
    /// Per variable: its HDDL text (a variable, or for an inlined axiom the caller's term).
    pub names: Vec<String>,
    /// Per variable: bound by what came before.
    pub bound: Vec<bool>,
}

impl Frame {
    /// A frame for a clause's variables, none bound; names made HDDL names, distinct.
    pub fn new(vars: &Vars, taken: &mut BTreeSet<String>) -> Frame {
        let names = vars.names.iter().map(|n| fresh(&n.as_str(), taken)).collect();
        Frame { names, bound: vec![false; vars.len()] }
    }
}

/// `?NAME` for a variable named `name`: an HDDL name (`?_above` is `?above`), not yet taken.
pub(super) fn fresh(name: &str, taken: &mut BTreeSet<String>) -> String {
    let mut base: String = name
        .trim_start_matches('_')
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '-' })
        .collect();
    if !base.starts_with(|c: char| c.is_ascii_alphabetic()) {
        base.insert(0, 'v');
    }
    let mut candidate = base.clone();
    let mut k = 2;
    while taken.contains(&candidate) {
        candidate = format!("{base}-{k}");
        k += 1;
    }
    taken.insert(candidate.clone());
    format!("?{candidate}")
}

/// Writes the conditions of a domain's clauses.
pub(super) struct Writer<'a> {
    pub domain: &'a Domain,
    /// Per predicate: defined by axioms that (directly or not) use themselves.
    pub recursive: &'a [bool],
    /// Per predicate: may hold as a fact (an effect adds it or an initial state states it).
    pub stated: &'a [bool],
    /// Symbols written as constants.
    pub constants: BTreeSet<String>,
    /// What cannot be written.
    pub errors: Vec<ExportError>,
}

impl Writer<'_> {
    /// A term; `at` locates diagnostics.
    pub fn term(&mut self, t: &Term, frame: &Frame, at: Span) -> String {
        match t {
            Term::Var(v) => frame.names[v.0 as usize].clone(),
            Term::Const(c) => self.constant(c, at),
            Term::Call(call) => {
                let name = self.domain.hooks[call.hook.index()].name.to_string();
                self.errors.push(ExportError::Unsupported {
                    construct: format!("the hook call `({name} …)`"),
                    span: call.span,
                    help: "HDDL has no functions: compute the value into the initial state as facts".into(),
                });
                "()".into()
            }
        }
    }

    /// A constant: a symbol with an HDDL name.
    pub fn constant(&mut self, c: &Value, at: Span) -> String {
        match c {
            Value::Sym(s) if is_hddl_name(&s.as_str()) => {
                self.constants.insert(s.to_string());
                s.to_string()
            }
            other => {
                self.errors.push(ExportError::NotAName { what: "the constant", name: other.to_string(), span: at });
                "()".into()
            }
        }
    }

    /// The conjuncts of a condition, each written.
    pub fn conjuncts(&mut self, c: &Cond, frame: &mut Frame, at: Span) -> Vec<String> {
        match c {
            Cond::And(items) => items.iter().map(|i| self.cond(i, frame, at)).collect(),
            other => vec![self.cond(other, frame, at)],
        }
    }

    /// A condition, with `frame.bound` updated as SHOP binds variables left to right.
    pub fn cond(&mut self, c: &Cond, frame: &mut Frame, at: Span) -> String {
        match c {
            Cond::And(items) if items.is_empty() => "(and)".into(),
            Cond::And(items) => {
                let parts: Vec<String> = items.iter().map(|i| self.cond(i, frame, at)).collect();
                format!("(and {})", parts.join(" "))
            }
            Cond::Or(items) => {
                let before = frame.bound.clone();
                let mut after: Option<Vec<bool>> = None;
                let mut parts = Vec::new();
                for i in items.iter() {
                    frame.bound.clone_from(&before);
                    parts.push(self.cond(i, frame, at));
                    let b = frame.bound.clone();
                    after = Some(match after {
                        None => b,
                        Some(a) => a.iter().zip(&b).map(|(x, y)| *x && *y).collect(),
                    });
                }
                frame.bound = after.unwrap_or(before);
                format!("(or {})", parts.join(" "))
            }
            Cond::Not(inner) => {
                let mut local = frame.clone();
                let free = self.unbound(inner, &mut local);
                let body = self.cond(inner, &mut local, at);
                format!("(not {})", quantify("exists", &free, body))
            }
            Cond::Forall(a, b) => {
                let mut local = frame.clone();
                let mut free = self.unbound(a, &mut local);
                free.extend(self.unbound(b, &mut local));
                let (a, b) = (self.cond(a, &mut local, at), self.cond(b, &mut local, at));
                quantify("forall", &free, format!("(imply {a} {b})"))
            }
            Cond::Atom(atom) => self.atom(atom, frame),
            Cond::Equal(a, b) => {
                let s = format!("(= {} {})", self.term(a, frame, at), self.term(b, frame, at));
                bind(&[a, b], frame);
                s
            }
            Cond::Assign(_, _, span) => self.unsupported("`assign`", *span, "HDDL cannot compute values"),
            Cond::Bound(_) => self.unsupported("`bound`", at, "HDDL variables are always bound"),
            Cond::Test(call) => {
                let name = self.domain.hooks[call.hook.index()].name;
                let help = "HDDL has no tests but literals: state their outcome as facts in the initial state";
                self.unsupported(&format!("the hook test `({name} …)`"), call.span, help)
            }
        }
    }

    fn unsupported(&mut self, construct: &str, span: Span, help: &str) -> String {
        self.errors.push(ExportError::Unsupported { construct: construct.into(), span, help: help.into() });
        "(and)".into()
    }

    /// The variables of `c` that are not bound in `frame`, now marked bound (they are the
    /// ones a quantifier around `c` introduces).
    fn unbound(&self, c: &Cond, frame: &mut Frame) -> Vec<String> {
        let mut vars = Vec::new();
        vars_of(c, &mut vars);
        let mut out = Vec::new();
        for v in vars {
            let i = v.0 as usize;
            if !frame.bound[i] {
                frame.bound[i] = true;
                out.push(frame.names[i].clone());
            }
        }
        out
    }

    fn atom(&mut self, atom: &Atom, frame: &mut Frame) -> String {
        let p = atom.pred.index();
        let name = self.domain.predicates[p].name.to_string();
        let args: Vec<String> = atom.args.iter().map(|t| self.term(t, frame, atom.span)).collect();
        let plain = format!("({name}{})", args.iter().map(|a| format!(" {a}")).collect::<String>());
        let refs: Vec<&Term> = atom.args.iter().collect();
        if self.domain.axioms_of[p].is_empty() {
            bind(&refs, frame);
            return plain;
        }
        if self.recursive[p] {
            let help = "HDDL has no derived predicates; htnc inlines axioms that do not recurse";
            let construct = format!("the recursive axiom `{name}`");
            self.errors.push(ExportError::Unsupported { construct, span: atom.span, help: help.into() });
            return plain;
        }
        let mut alternatives = Vec::new();
        if self.stated[p] {
            alternatives.push(plain);
        }
        for &a in &self.domain.axioms_of[p] {
            let axiom = &self.domain.axioms[a.index()];
            let mut taken: BTreeSet<String> =
                frame.names.iter().map(|n| n.trim_start_matches('?').to_string()).collect();
            let mut inner = Frame::new(&axiom.vars, &mut taken);
            let mut equalities = Vec::new();
            let mut from_head = vec![false; axiom.vars.len()];
            for (h, arg) in axiom.head.iter().zip(&args) {
                match h {
                    Term::Var(v) if !from_head[v.0 as usize] => {
                        from_head[v.0 as usize] = true;
                        inner.names[v.0 as usize] = arg.clone();
                        inner.bound[v.0 as usize] = true;
                    }
                    other => equalities.push(format!("(= {} {arg})", self.term(other, &inner, axiom.span))),
                }
            }
            for (_, tail) in &axiom.branches {
                let mut local = inner.clone();
                let body = self.cond(tail, &mut local, axiom.span);
                let locals: Vec<String> = (0..axiom.vars.len())
                    .filter(|&v| local.bound[v] && !from_head[v])
                    .map(|v| local.names[v].clone())
                    .collect();
                let body = if equalities.is_empty() { body } else { format!("(and {} {body})", equalities.join(" ")) };
                alternatives.push(quantify("exists", &locals, body));
            }
        }
        bind(&refs, frame);
        match &alternatives[..] {
            [one] => one.clone(),
            _ => format!("(or {})", alternatives.join(" ")),
        }
    }
}

pub(super) fn quantify(q: &str, vars: &[String], body: String) -> String {
    if vars.is_empty() { body } else { format!("({q} ({}) {body})", vars.join(" ")) }
}

fn bind(terms: &[&Term], frame: &mut Frame) {
    for t in terms {
        if let Term::Var(v) = t {
            frame.bound[v.0 as usize] = true;
        }
    }
}

/// The variables a condition mentions, in order of first mention.
pub(super) fn vars_of(c: &Cond, out: &mut Vec<VarId>) {
    let term = |t: &Term, out: &mut Vec<VarId>| {
        if let Term::Var(v) = t
            && !out.contains(v)
        {
            out.push(*v);
        }
    };
    match c {
        Cond::And(items) | Cond::Or(items) => items.iter().for_each(|i| vars_of(i, out)),
        Cond::Not(inner) => vars_of(inner, out),
        Cond::Forall(a, b) => {
            vars_of(a, out);
            vars_of(b, out);
        }
        Cond::Atom(a) => a.args.iter().for_each(|t| term(t, out)),
        Cond::Equal(a, b) => {
            term(a, out);
            term(b, out);
        }
        Cond::Assign(v, t, _) => {
            term(&Term::Var(*v), out);
            term(t, out);
        }
        Cond::Bound(v) => term(&Term::Var(*v), out),
        Cond::Test(call) => call.args.iter().for_each(|t| term(t, out)),
    }
}
