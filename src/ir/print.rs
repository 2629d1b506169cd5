//! IR back to s-expression text, with variable names, for dumps, messages and diagnostics.

use super::{Cond, Domain, Network, Shape, TaskTemplate, Term, Value, Vars};

/// Prints IR items of one clause (its variables give the names).
pub struct Printer<'a> {
    /// The domain (task, predicate and hook names).
    pub domain: &'a Domain,
    /// The clause's variables.
    pub vars: &'a Vars,
}

impl Printer<'_> {
    /// A term.
    pub fn term(&self, t: &Term) -> String {
        match t {
            Term::Var(v) => format!("?{}", self.vars.names[v.0 as usize]),
            Term::Const(c) => value(c),
            Term::Call(call) => {
                let hook = self.domain.hooks[call.hook.index()].name;
                self.form(&hook.to_string(), &call.args)
            }
        }
    }

    fn form(&self, head: &str, args: &[Term]) -> String {
        let mut s = format!("({head}");
        for a in args {
            s.push(' ');
            s.push_str(&self.term(a));
        }
        s.push(')');
        s
    }

    /// A condition, in canonical form (conjunctions as lists).
    pub fn cond(&self, c: &Cond) -> String {
        match c {
            Cond::And(items) => format!("({})", items.iter().map(|i| self.cond(i)).collect::<Vec<_>>().join(" ")),
            Cond::Or(items) => format!("(or {})", items.iter().map(|i| self.cond(i)).collect::<Vec<_>>().join(" ")),
            Cond::Not(inner) => format!("(not {})", self.cond(inner)),
            Cond::Forall(a, b) => format!("(forall {} {})", self.cond(a), self.cond(b)),
            Cond::Atom(a) => self.form(&self.domain.predicates[a.pred.index()].name.to_string(), &a.args),
            Cond::Equal(a, b) => format!("(equal {} {})", self.term(a), self.term(b)),
            Cond::Assign(v, t, _) => format!("(assign ?{} {})", self.vars.names[v.0 as usize], self.term(t)),
            Cond::Bound(v) => format!("(bound ?{})", self.vars.names[v.0 as usize]),
            Cond::Test(call) => self.form(&self.domain.hooks[call.hook.index()].name.to_string(), &call.args),
        }
    }

    /// A task template.
    pub fn task(&self, t: &TaskTemplate) -> String {
        self.form(&self.domain.tasks[t.task.index()].name.to_string(), &t.args)
    }

    /// A task network as SHOP2 writes it, `(A (:unordered B C) D)`; an order that nested
    /// lists cannot express as `(:partial (TASK …) (:ordering (< I J) …))` with task indices.
    pub fn network(&self, n: &Network) -> String {
        match n.shape() {
            Some(Shape::Task(i)) => format!("({})", self.task(&n.tasks()[i])),
            Some(shape) => self.shape(n, &shape),
            None if n.tasks().is_empty() => "()".to_string(),
            None => {
                let tasks: Vec<String> = n.tasks().iter().map(|t| self.task(t)).collect();
                let order: Vec<String> = n.edges().iter().map(|(a, b)| format!("(< {a} {b})")).collect();
                format!("(:partial ({}) (:ordering {}))", tasks.join(" "), order.join(" "))
            }
        }
    }

    fn shape(&self, n: &Network, shape: &Shape) -> String {
        let list = |items: &[Shape]| items.iter().map(|s| self.shape(n, s)).collect::<Vec<_>>().join(" ");
        match shape {
            Shape::Task(i) => self.task(&n.tasks()[*i]),
            Shape::Ordered(items) => format!("({})", list(items)),
            Shape::Unordered(items) => format!("(:unordered {})", list(items)),
        }
    }
}

/// A value as `.htn` text.
pub fn value(v: &Value) -> String {
    match v {
        Value::List(items) => format!("(list {})", items.iter().map(value).collect::<Vec<_>>().join(" ")),
        other => other.to_string(),
    }
}

/// A ground task or fact `(name arg …)`.
pub fn ground(name: impl std::fmt::Display, args: &[Value]) -> String {
    let mut s = format!("({name}");
    for a in args {
        s.push(' ');
        s.push_str(&a.to_string());
    }
    s.push(')');
    s
}
