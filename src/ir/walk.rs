//! Walking every term of a domain (for analyses that need all constants it writes).

use super::{Cond, Domain, Term};

impl Domain {
    /// Calls `f` with every term written in the domain: heads, conditions, effects, costs and
    /// subtasks, hook arguments included.
    pub fn visit_terms(&self, f: &mut dyn FnMut(&Term)) {
        for op in &self.operators {
            op.head.iter().for_each(|t| term(t, f));
            cond(&op.pre, f);
            op.delete.iter().chain(op.add.iter()).flat_map(|a| a.args.iter()).for_each(|t| term(t, f));
            term(&op.cost, f);
        }
        for m in &self.methods {
            m.head.iter().for_each(|t| term(t, f));
            for b in &m.branches {
                cond(&b.pre, f);
                b.subtasks.tasks().iter().flat_map(|s| s.args.iter()).for_each(|t| term(t, f));
            }
        }
        for a in &self.axioms {
            a.head.iter().for_each(|t| term(t, f));
            a.branches.iter().for_each(|(_, c)| cond(c, f));
        }
    }
}

fn term(t: &Term, f: &mut dyn FnMut(&Term)) {
    f(t);
    if let Term::Call(call) = t {
        call.args.iter().for_each(|a| term(a, f));
    }
}

fn cond(c: &Cond, f: &mut dyn FnMut(&Term)) {
    match c {
        Cond::And(items) | Cond::Or(items) => items.iter().for_each(|i| cond(i, f)),
        Cond::Not(inner) => cond(inner, f),
        Cond::Forall(a, b) => {
            cond(a, f);
            cond(b, f);
        }
        Cond::Atom(a) => a.args.iter().for_each(|t| term(t, f)),
        Cond::Equal(a, b) => {
            term(a, f);
            term(b, f);
        }
        Cond::Assign(_, t, _) => term(t, f),
        Cond::Test(call) => call.args.iter().for_each(|t| term(t, f)),
        Cond::Bound(_) => {}
    }
}
