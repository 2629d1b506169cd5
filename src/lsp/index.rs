//! Where every name of a file is defined and used, read from its AST: what definition,
//! references, rename, hover and semantic colouring look up.
//!
//! A task is defined by its operator or by each of its methods; a predicate by the axioms that
//! prove it and the effects that add it (facts of a problem and conditions use it); a variable
//! belongs to the clause (operator, method or axiom) it is written in.

use rustc_hash::FxHashSet;

use crate::hooks::Hooks;
use crate::source::Span;
use crate::syntax::ast::{self, Cond, Item, Network, Term};

/// What a name names.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NameKind {
    /// A primitive or compound task.
    Task,
    /// A predicate.
    Predicate,
    /// A variable of a clause.
    Variable,
    /// A registered hook.
    Hook,
}

/// How an occurrence uses its name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// An operator's or method's head; an axiom's head or an add effect for a predicate; a
    /// variable's first occurrence in its clause.
    Definition,
    /// Any other occurrence.
    Reference,
}

/// One occurrence of a name.
#[derive(Clone, Debug)]
pub struct Occurrence {
    /// What it names.
    pub kind: NameKind,
    /// The canonical name (a variable's without `?`).
    pub name: String,
    /// The name as written.
    pub span: Span,
    /// Definition or reference.
    pub role: Role,
    /// For a variable, the clause it belongs to.
    pub scope: Option<Span>,
}

/// A definition's outline entry: an operator, method (its branches as children), axiom,
/// domain or problem.
#[derive(Clone, Debug)]
pub struct Outline {
    /// What the editor shows.
    pub name: String,
    /// `operator`, `method`, `branch`, `axiom`, `domain` or `problem`.
    pub what: &'static str,
    /// The whole form.
    pub span: Span,
    /// The name to select.
    pub name_span: Span,
    /// Its parts.
    pub children: Vec<Outline>,
}

/// Every occurrence and the outline of one file.
#[derive(Clone, Debug, Default)]
pub struct FileIndex {
    /// In source order.
    pub occurrences: Vec<Occurrence>,
    /// Domains (with their items) and problems.
    pub outline: Vec<Outline>,
}

impl FileIndex {
    /// Indexes a parsed file; `hooks` tells hook tests from predicates.
    pub fn new(file: &ast::File, hooks: &Hooks) -> FileIndex {
        let hook_names: Vec<String> = hooks.iter().map(|h| h.name.as_str().to_string()).collect();
        let mut ix = Indexer { out: FileIndex::default(), hooks: &hook_names, scope: None, seen: FxHashSet::default() };
        for d in &file.domains {
            let children = d.items.iter().map(|item| ix.item(item)).collect();
            ix.out.outline.push(Outline {
                name: d.name.text.to_string(),
                what: "domain",
                span: d.span,
                name_span: d.name.span,
                children,
            });
        }
        for p in &file.problems {
            ix.scope = Some(p.span);
            p.facts.iter().for_each(|f| ix.atom(NameKind::Predicate, f, Role::Reference));
            ix.network(&p.tasks);
            if let Some(goal) = &p.goal {
                ix.cond(goal);
            }
            ix.out.outline.push(Outline {
                name: p.name.text.to_string(),
                what: "problem",
                span: p.span,
                name_span: p.name.span,
                children: Vec::new(),
            });
        }
        ix.out.occurrences.sort_by_key(|o| o.span.start);
        ix.out
    }

    /// The occurrence whose name covers a byte offset (its end included, where a cursor
    /// after the last character stands).
    pub fn at(&self, offset: u32) -> Option<&Occurrence> {
        self.occurrences.iter().find(|o| o.span.start <= offset && offset <= o.span.end)
    }
}

struct Indexer<'h> {
    out: FileIndex,
    hooks: &'h [String],
    scope: Option<Span>,
    /// The variables met so far, by clause.
    seen: FxHashSet<(u32, String)>,
}

impl Indexer<'_> {
    fn push(&mut self, kind: NameKind, name: &ast::Name, role: Role) {
        let scope = if kind == NameKind::Variable { self.scope } else { None };
        let role = match kind {
            // A variable's first occurrence in its clause is where it is introduced.
            NameKind::Variable if self.seen.insert((scope.map_or(0, |s| s.start), name.text.to_string())) => {
                Role::Definition
            }
            NameKind::Variable => Role::Reference,
            _ => role,
        };
        self.out.occurrences.push(Occurrence { kind, name: name.text.to_string(), span: name.span, role, scope });
    }

    fn item(&mut self, item: &Item) -> Outline {
        match item {
            Item::Operator(op) => {
                self.scope = Some(op.span);
                self.atom(NameKind::Task, &op.head, Role::Definition);
                self.cond(&op.pre);
                op.delete.iter().for_each(|a| self.atom(NameKind::Predicate, a, Role::Reference));
                op.add.iter().for_each(|a| self.atom(NameKind::Predicate, a, Role::Definition));
                if let Some(cost) = &op.cost {
                    self.term(cost);
                }
                leaf(&op.head, "operator", op.span)
            }
            Item::Method(m) => {
                self.scope = Some(m.span);
                self.atom(NameKind::Task, &m.head, Role::Definition);
                let mut outline = leaf(&m.head, "method", m.span);
                for (i, b) in m.branches.iter().enumerate() {
                    self.cond(&b.pre);
                    self.network(&b.subtasks);
                    let name = b.label.as_ref().map_or_else(|| format!("branch {}", i + 1), |l| l.text.to_string());
                    let name_span = b.label.as_ref().map_or(b.span, |l| l.span);
                    outline.children.push(Outline {
                        name,
                        what: "branch",
                        span: b.span,
                        name_span,
                        children: Vec::new(),
                    });
                }
                outline
            }
            Item::Axiom(ax) => {
                self.scope = Some(ax.span);
                self.atom(NameKind::Predicate, &ax.head, Role::Definition);
                ax.branches.iter().for_each(|b| self.cond(&b.tail));
                leaf(&ax.head, "axiom", ax.span)
            }
        }
    }

    fn atom(&mut self, kind: NameKind, atom: &ast::Atom, role: Role) {
        self.push(kind, &atom.name, role);
        atom.args.iter().for_each(|t| self.term(t));
    }

    fn term(&mut self, term: &Term) {
        match term {
            Term::Var(name) => self.push(NameKind::Variable, name, Role::Reference),
            Term::Call(call) => self.call(call),
            Term::Symbol(_) | Term::Int(..) | Term::Float(..) => {}
        }
    }

    fn call(&mut self, call: &ast::Call) {
        self.push(NameKind::Hook, &call.hook, Role::Reference);
        call.args.iter().for_each(|t| self.term(t));
    }

    fn cond(&mut self, cond: &Cond) {
        match cond {
            Cond::And(items, _) | Cond::Or(items, _) => items.iter().for_each(|c| self.cond(c)),
            Cond::Not(inner, _) => self.cond(inner),
            Cond::Imply(a, b, _) => {
                self.cond(a);
                self.cond(b);
            }
            Cond::Forall(vars, a, b, _) => {
                vars.iter().for_each(|v| self.push(NameKind::Variable, v, Role::Reference));
                self.cond(a);
                self.cond(b);
            }
            Cond::Equal(a, b, _) => {
                self.term(a);
                self.term(b);
            }
            Cond::Assign(v, t, _) => {
                self.push(NameKind::Variable, v, Role::Reference);
                self.term(t);
            }
            Cond::Bound(v, _) => self.push(NameKind::Variable, v, Role::Reference),
            Cond::Call(call) => self.call(call),
            Cond::Atom(atom) if self.hooks.iter().any(|h| *h == atom.name.text) => {
                self.push(NameKind::Hook, &atom.name, Role::Reference);
                atom.args.iter().for_each(|t| self.term(t));
            }
            Cond::Atom(atom) => self.atom(NameKind::Predicate, atom, Role::Reference),
        }
    }

    fn network(&mut self, network: &Network) {
        match network {
            Network::Task(atom) => self.atom(NameKind::Task, atom, Role::Reference),
            Network::Ordered(items, _) | Network::Unordered(items, _) => items.iter().for_each(|n| self.network(n)),
            Network::Partial { tasks, .. } => tasks.iter().for_each(|a| self.atom(NameKind::Task, a, Role::Reference)),
        }
    }
}

fn leaf(head: &ast::Atom, what: &'static str, span: Span) -> Outline {
    Outline { name: head.name.text.to_string(), what, span, name_span: head.name.span, children: Vec::new() }
}
