//! Lowering: names become ids, conditions and networks are compiled, variables get slots.

use crate::ir::SymbolName;
use std::sync::Arc;

use indexmap::IndexMap;
use rustc_hash::FxHashMap;

use super::{CheckError, Checked};
use crate::hooks::{Hook, HookKind, Hooks};
use crate::ir::{self, HookId, PredId, Symbol, TaskId, TaskKind, Term, VarId, Vars};
use crate::source::{Language, Span, TYPE_PREDICATE};
use crate::suggest::{Candidates, closest};
use crate::syntax::ast;

/// Checks a domain and lowers it to IR. `facts` are the (predicate, arity) pairs of the
/// initial states checked alongside it, for the "can never hold" warning; `None` when no
/// problem is checked with the domain, so that initial states are unknown.
pub fn lower(domain: &ast::Domain, hooks: &Hooks, facts: Option<&[(Symbol, usize)]>) -> Checked {
    let mut cx = Lowerer::new(hooks, domain.language);
    if domain.written_items == 0 {
        cx.errors.push(CheckError::EmptyDomain { name: domain.name.text.to_string(), span: domain.span });
    }
    cx.declare_tasks(domain);
    cx.declare_predicates(&domain.declarations);
    let types = super::types::lower(&domain.declarations, &mut cx.errors);
    for item in &domain.items {
        match item {
            ast::Item::Operator(op) => cx.lower_operator(op),
            ast::Item::Method(m) => cx.lower_method(m),
            ast::Item::Axiom(a) => cx.lower_axiom(a),
        }
    }
    for &(name, arity) in facts.unwrap_or_default() {
        let p = cx.pred(name, arity, Span::default());
        cx.produced[p.index()] = true;
    }
    cx.hooks_shadowing_predicates(facts.unwrap_or_default(), domain);
    cx.warn_unproduced(facts.is_some(), domain);
    cx.errors.sort_by_key(first_offset);
    let failed = cx.errors.iter().any(|e| !e.is_warning());
    let diagnostics = std::mem::take(&mut cx.errors);
    let spelling = ir::Spelling {
        tasks: spellings(&domain.spellings.tasks),
        methods: spellings(&domain.spellings.methods),
        objects: spellings(&domain.spellings.objects),
    };
    let domain = (!failed).then(|| {
        let mut d = cx.finish(Symbol::intern(&domain.name.text));
        d.types = types;
        d.spelling = spelling;
        d
    });
    Checked { domain, diagnostics }
}

/// A spelling table from the reader's (canonical, written) pairs.
pub(super) fn spellings(pairs: &[(String, String)]) -> FxHashMap<Symbol, Arc<str>> {
    pairs.iter().map(|(c, w)| (Symbol::intern(c), Arc::from(w.as_str()))).collect()
}

pub(super) fn hook_kind(name: &str, kind: HookKind, span: Span) -> CheckError {
    match kind {
        HookKind::Test => CheckError::HookKind {
            name: name.to_string(),
            kind: "test",
            used_as: "a value",
            span,
            help: format!("a test holds or not: write it as a condition, `({name} …)` in a precondition"),
        },
        HookKind::Function => CheckError::HookKind {
            name: name.to_string(),
            kind: "function",
            used_as: "a condition",
            span,
            help: format!(
                "a function computes a value: compare it, e.g. `(> ({name} …) 0)`, or bind it, `(assign ?v ({name} …))`"
            ),
        },
    }
}

fn first_offset(e: &CheckError) -> usize {
    miette::Diagnostic::labels(e).and_then(|mut l| l.next()).map_or(0, |l| l.offset())
}

pub(super) fn constant(term: &ast::Term) -> Option<ir::Value> {
    match term {
        ast::Term::Symbol(n) => Some(ir::Value::sym(&n.text)),
        ast::Term::Int(i, _) => Some(ir::Value::Int(*i)),
        ast::Term::Float(f, _) => Some(ir::Value::Float(*f)),
        ast::Term::Var(_) | ast::Term::Call(_) => None,
    }
}

pub(super) fn unknown_task<S: AsRef<str>>(name: &ast::Name, known: impl IntoIterator<Item = S>) -> CheckError {
    let help = match closest(&name.text, known).as_ref().map(AsRef::as_ref) {
        Some(s) => format!("did you mean `{s}`?"),
        None if name.text.starts_with('!') => format!("define it with `(:operator ({} …) PRE DELETE ADD)`", name.text),
        None => format!("define it with `(:method ({} …) PRE SUBTASKS)`", name.text),
    };
    CheckError::UnknownTask { name: name.text.to_string(), span: name.span, help }
}

pub(super) struct Lowerer<'a> {
    pub(super) hooks: &'a Hooks,
    pub(super) language: Language,
    pub(super) errors: Vec<CheckError>,
    pub(super) tasks: Vec<ir::Task>,
    pub(super) task_index: FxHashMap<Symbol, TaskId>,
    pub(super) predicates: Vec<ir::Predicate>,
    pub(super) pred_index: FxHashMap<(Symbol, usize), PredId>,
    /// Whether some fact, axiom or add effect can make the predicate true.
    pub(super) produced: Vec<bool>,
    /// The first use of each predicate in a condition.
    pub(super) used_at: Vec<Option<Span>>,
    pub(super) hook_ids: IndexMap<Symbol, HookId>,
    pub(super) domain_hooks: Vec<Arc<Hook>>,
    /// Literals that call a test hook, to check that no predicate shares its name.
    pub(super) hook_literals: Vec<(Symbol, Span)>,
    /// Where each predicate is first produced (by an effect or an axiom head).
    pub(super) produced_at: Vec<Option<Span>>,
    pub(super) operators: Vec<ir::Operator>,
    pub(super) methods: Vec<ir::Method>,
    pub(super) axioms: Vec<ir::Axiom>,
}

/// Variables of one clause, with `forall` scopes.
pub(super) struct Scope {
    pub(super) vars: Vars,
    /// Visible names, innermost last.
    pub(super) visible: Vec<(Symbol, VarId)>,
    pub(super) bound: Vec<bool>,
}

impl Scope {
    pub(super) fn new() -> Scope {
        // Room for a clause's usual variables, so that each list is allocated once.
        const ROOM: usize = 8;
        let vars = Vars { names: Vec::with_capacity(ROOM), spans: Vec::with_capacity(ROOM) };
        Scope { vars, visible: Vec::with_capacity(ROOM), bound: Vec::with_capacity(ROOM) }
    }

    pub(super) fn lookup(&self, name: Symbol) -> Option<VarId> {
        self.visible.iter().rev().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    pub(super) fn fresh(&mut self, name: Symbol, span: Span) -> VarId {
        let v = VarId(self.vars.names.len() as u16);
        self.vars.names.push(name);
        self.vars.spans.push(span);
        self.bound.resize(self.vars.names.len(), false);
        self.visible.push((name, v));
        v
    }

    /// Snapshots of `bound` may predate variables created since; both helpers allow for that.
    pub(super) fn is_bound(&self, v: VarId) -> bool {
        self.bound.get(v.0 as usize).copied().unwrap_or(false)
    }

    pub(super) fn set_bound(&mut self, v: VarId) {
        if self.bound.len() <= v.0 as usize {
            self.bound.resize(v.0 as usize + 1, false);
        }
        self.bound[v.0 as usize] = true;
    }

    pub(super) fn var(&mut self, name: &ast::Name) -> VarId {
        let sym = Symbol::intern(&name.text);
        self.lookup(sym).unwrap_or_else(|| self.fresh(sym, name.span))
    }
}

impl<'a> Lowerer<'a> {
    fn new(hooks: &'a Hooks, language: Language) -> Self {
        Lowerer {
            hooks,
            language,
            errors: Vec::new(),
            tasks: Vec::new(),
            task_index: FxHashMap::default(),
            predicates: Vec::new(),
            pred_index: FxHashMap::default(),
            produced: Vec::new(),
            used_at: Vec::new(),
            hook_ids: IndexMap::new(),
            domain_hooks: Vec::new(),
            hook_literals: Vec::new(),
            produced_at: Vec::new(),
            operators: Vec::new(),
            methods: Vec::new(),
            axioms: Vec::new(),
        }
    }

    /// A lowerer over a checked domain, for a problem's conditions: it knows the domain's tasks,
    /// predicates and hooks (`added` tells whether a condition needed more).
    pub(super) fn over(domain: &ir::Domain, hooks: &'a Hooks) -> Self {
        // A problem's tasks must be the domain's, whatever its language.
        let mut cx = Lowerer::new(hooks, Language::Htn);
        cx.tasks = domain.tasks.clone();
        cx.task_index = domain.task_index.clone();
        for p in &domain.predicates {
            cx.pred(p.name, p.arity, Span::default());
        }
        for h in &domain.hooks {
            cx.hook_ids.insert(h.name, HookId(cx.domain_hooks.len() as u32));
            cx.domain_hooks.push(h.clone());
        }
        cx
    }

    /// Predicates and hooks a condition lowered by `over` needed beyond the domain's.
    pub(super) fn added(&self, domain: &ir::Domain) -> (Vec<(&ir::Predicate, Option<Span>)>, bool) {
        let preds = self.predicates[domain.predicates.len()..].iter().zip(&self.used_at[domain.predicates.len()..]);
        (preds.map(|(p, at)| (p, *at)).collect(), self.domain_hooks.len() > domain.hooks.len())
    }

    /// HDDL's declared predicates (and the type predicate) hold in states: none is reported
    /// as unproduced.
    fn declare_predicates(&mut self, decls: &ast::Declarations) {
        if self.language != Language::Hddl {
            return;
        }
        let declared = decls.predicates.iter().map(|p| (Symbol::intern(&p.name.text), p.args.len(), p.span));
        for (name, arity, span) in declared.chain([(Symbol::intern(TYPE_PREDICATE), 2, Span::default())]) {
            let p = self.pred(name, arity, span);
            self.produced[p.index()] = true;
        }
    }

    /// Declares every task first, so that subtasks may refer to tasks defined later.
    fn declare_tasks(&mut self, domain: &ast::Domain) {
        let mut operator_at: FxHashMap<Symbol, Span> = FxHashMap::default();
        // HDDL's declared tasks come first, so their parameters fix the arity; in SHOP's
        // languages the `!` prefix, not the item, makes a task primitive.
        let declared = domain.declarations.tasks.iter().map(|t| (t, false));
        let items = domain.items.iter().filter_map(|item| match item {
            ast::Item::Operator(op) => Some((&op.head, true)),
            ast::Item::Method(m) => Some((&m.head, false)),
            ast::Item::Axiom(_) => None,
        });
        let hddl = self.language == Language::Hddl;
        for (head, is_operator) in declared.chain(items) {
            let name = Symbol::intern(&head.name.text);
            if is_operator && !hddl && !name.is_primitive() {
                self.errors.push(CheckError::OperatorName { name: head.name.text.to_string(), span: head.name.span });
            }
            if !is_operator && !hddl && name.is_primitive() {
                self.errors.push(CheckError::MethodName { name: head.name.text.to_string(), span: head.name.span });
            }
            if is_operator {
                if let Some(&first) = operator_at.get(&name) {
                    self.errors.push(CheckError::DuplicateOperator {
                        name: head.name.text.to_string(),
                        span: head.name.span,
                        first,
                    });
                    continue;
                }
                operator_at.insert(name, head.name.span);
            }
            match self.task_index.get(&name) {
                Some(&id) => {
                    let task = &self.tasks[id.index()];
                    if hddl && is_operator != matches!(task.kind, TaskKind::Primitive(_)) {
                        self.errors.push(CheckError::TaskKindClash {
                            name: head.name.text.to_string(),
                            span: head.name.span,
                            first: task.span,
                        });
                    } else if task.arity != head.args.len() {
                        self.errors.push(CheckError::ArityMismatch {
                            name: head.name.text.to_string(),
                            expected: task.arity,
                            found: head.args.len(),
                            span: head.span,
                            defined: task.span,
                        });
                    }
                }
                None => {
                    let id = TaskId(self.tasks.len() as u32);
                    let kind = if is_operator || !hddl && name.is_primitive() {
                        TaskKind::Primitive(ir::OperatorId(u32::MAX))
                    } else {
                        TaskKind::Compound(Vec::new())
                    };
                    self.tasks.push(ir::Task { name, arity: head.args.len(), kind, span: head.span });
                    self.task_index.insert(name, id);
                }
            }
        }
    }

    pub(super) fn pred(&mut self, name: Symbol, arity: usize, span: Span) -> PredId {
        if let Some(&p) = self.pred_index.get(&(name, arity)) {
            return p;
        }
        let p = PredId(self.predicates.len() as u32);
        self.predicates.push(ir::Predicate { name, arity });
        self.pred_index.insert((name, arity), p);
        self.produced.push(false);
        self.used_at.push(None);
        self.produced_at.push(None);
        let _ = span;
        p
    }

    fn lower_operator(&mut self, op: &ast::Operator) {
        let Some(&task) = self.task_index.get(&Symbol::intern(&op.head.name.text)) else {
            return;
        };
        let mut scope = Scope::new();
        let head = self.head(&op.head, &mut scope);
        let pre = self.cond(&op.pre, &mut scope);
        let effects =
            |cx: &mut Self, atoms: &[ast::Atom], scope: &mut Scope, produce: bool| -> Option<Box<[ir::Atom]>> {
                let lowered: Vec<Option<ir::Atom>> = atoms
                    .iter()
                    .map(|a| {
                        let args: Vec<Option<Term>> =
                            a.args.iter().map(|t| cx.term(t, scope, Some("used in an effect"))).collect();
                        let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
                        let pred = cx.pred(Symbol::intern(&a.name.text), args.len(), a.span);
                        if produce {
                            cx.produced[pred.index()] = true;
                        }
                        cx.produced_at[pred.index()].get_or_insert(a.span);
                        Some(ir::Atom { pred, args, span: a.span })
                    })
                    .collect();
                lowered.into_iter().collect()
            };
        let delete = effects(self, &op.delete, &mut scope, false);
        let add = effects(self, &op.add, &mut scope, true);
        let cost = match &op.cost {
            Some(c) => self.term(c, &mut scope, Some("used in the cost")),
            None => Some(Term::Const(ir::Value::Int(1))),
        };
        let (Some(head), Some(pre), Some(delete), Some(add), Some(cost)) = (head, pre, delete, add, cost) else {
            return;
        };
        let id = ir::OperatorId(self.operators.len() as u32);
        if let TaskKind::Primitive(slot) = &mut self.tasks[task.index()].kind
            && slot.0 == u32::MAX
        {
            *slot = id;
        }
        self.operators.push(ir::Operator { task, head, vars: scope.vars, pre, delete, add, cost, span: op.span });
    }

    fn lower_method(&mut self, m: &ast::Method) {
        let Some(&task) = self.task_index.get(&Symbol::intern(&m.head.name.text)) else {
            return;
        };
        let mut scope = Scope::new();
        let Some(head) = self.head(&m.head, &mut scope) else {
            return;
        };
        let head_bound = scope.bound.clone();
        let mut branches = Vec::new();
        let mut ok = true;
        for b in &m.branches {
            // Each branch starts from the head's bindings only.
            scope.bound.clone_from(&head_bound);
            scope.bound.resize(scope.vars.len(), false);
            let pre = self.cond(&b.pre, &mut scope);
            let subtasks = self.network(&b.subtasks, &mut scope);
            match (pre, subtasks) {
                (Some(pre), Some(subtasks)) => branches.push(ir::Branch {
                    label: b.label.as_ref().map(|l| Symbol::intern(&l.text)),
                    pre,
                    subtasks,
                    span: b.span,
                }),
                _ => ok = false,
            }
        }
        if !ok {
            return;
        }
        let id = ir::MethodId(self.methods.len() as u32);
        if let TaskKind::Compound(ms) = &mut self.tasks[task.index()].kind {
            ms.push(id);
        }
        self.methods.push(ir::Method { task, head, vars: scope.vars, branches, span: m.span });
    }

    fn network(&mut self, net: &ast::Network, scope: &mut Scope) -> Option<ir::Network> {
        let lowered = super::network::lower(net, &mut |atom| self.subtask(atom, scope));
        lowered.unwrap_or_else(|e| {
            self.errors.push(e);
            None
        })
    }

    pub(super) fn subtask(&mut self, atom: &ast::Atom, scope: &mut Scope) -> Option<ir::TaskTemplate> {
        let name = Symbol::intern(&atom.name.text);
        let task = match self.task_index.get(&name) {
            Some(&task) => task,
            // SHOP2 reads a subtask nothing defines as one that always fails.
            None if self.language == Language::Shop2 => {
                self.errors.push(CheckError::UndefinedTask { name: atom.name.text.to_string(), span: atom.name.span });
                let id = TaskId(self.tasks.len() as u32);
                let kind = TaskKind::Compound(Vec::new());
                self.tasks.push(ir::Task { name, arity: atom.args.len(), kind, span: atom.span });
                self.task_index.insert(name, id);
                id
            }
            None => {
                let known: Vec<SymbolName> = self.tasks.iter().map(|t| t.name.as_str()).collect();
                self.errors.push(unknown_task(&atom.name, known));
                return None;
            }
        };
        let def = &self.tasks[task.index()];
        if def.arity != atom.args.len() {
            let (expected, defined) = (def.arity, def.span);
            self.errors.push(CheckError::ArityMismatch {
                name: atom.name.text.to_string(),
                expected,
                found: atom.args.len(),
                span: atom.span,
                defined,
            });
            return None;
        }
        let args: Vec<Option<Term>> =
            atom.args.iter().map(|a| self.term(a, scope, Some("used in a subtask"))).collect();
        let args: Box<[Term]> = args.into_iter().collect::<Option<_>>()?;
        Some(ir::TaskTemplate { task, args, span: atom.span })
    }

    fn lower_axiom(&mut self, a: &ast::Axiom) {
        let mut scope = Scope::new();
        let Some(head) = self.head(&a.head, &mut scope) else {
            return;
        };
        let pred = self.pred(Symbol::intern(&a.head.name.text), head.len(), a.head.span);
        self.produced[pred.index()] = true;
        self.produced_at[pred.index()].get_or_insert(a.head.span);
        let head_bound = scope.bound.clone();
        let mut branches = Vec::new();
        for b in &a.branches {
            scope.bound.clone_from(&head_bound);
            scope.bound.resize(scope.vars.len(), false);
            branches.push((b.label.as_ref().map(|l| Symbol::intern(&l.text)), self.cond(&b.tail, &mut scope)));
        }
        let Some(branches) = branches.into_iter().map(|(l, c)| c.map(|c| (l, c))).collect::<Option<Vec<_>>>() else {
            return;
        };
        self.axioms.push(ir::Axiom { pred, head, vars: scope.vars, branches, span: a.span });
    }

    /// A literal that calls a test hook whose name a predicate also has: the predicate's
    /// facts would never be read.
    fn hooks_shadowing_predicates(&mut self, facts: &[(Symbol, usize)], domain: &ast::Domain) {
        for &(name, span) in &self.hook_literals {
            let produced = self
                .predicates
                .iter()
                .zip(&self.produced_at)
                .find_map(|(p, at)| (p.name == name).then_some(*at).flatten())
                .or_else(|| facts.iter().any(|(f, _)| *f == name).then_some(domain.name.span));
            if let Some(produced) = produced {
                self.errors.push(CheckError::HookShadowsPredicate { name: name.to_string(), span, produced });
            }
        }
    }

    /// With initial states known, every predicate nothing produces is a warning. Without them,
    /// only likely misspellings of produced predicates are; the rest are listed in one note,
    /// since they may well come from the initial states.
    fn warn_unproduced(&mut self, states_known: bool, domain: &ast::Domain) {
        let mut from_states = Vec::new();
        let produced = self.predicates.iter().zip(&self.produced).filter(|&(_, &produced)| produced);
        // The name itself is never suggested (`closest` wants an edit at least).
        let produced = Candidates::new(produced.map(|(q, _)| q.name.as_str()));
        for (i, p) in self.predicates.iter().enumerate() {
            if self.produced[i] {
                continue;
            }
            let Some(span) = self.used_at[i] else { continue };
            let help = match produced.closest(&p.name.as_str()) {
                Some(s) => format!("did you mean `{s}`?"),
                None if !states_known => {
                    from_states.push(format!("{}/{}", p.name, p.arity));
                    continue;
                }
                None => "no problem checked with this domain states it; add it to the initial facts, or produce it by an effect or axiom".to_string(),
            };
            self.errors.push(CheckError::UndefinedPredicate {
                name: p.name.as_str().to_string(),
                arity: p.arity,
                span,
                help,
            });
        }
        if !from_states.is_empty() {
            self.errors.push(CheckError::StatePredicates {
                count: from_states.len(),
                names: from_states.join(" "),
                span: domain.name.span,
            });
        }
    }

    fn finish(self, name: Symbol) -> ir::Domain {
        let mut axioms_of = vec![Vec::new(); self.predicates.len()];
        for (i, a) in self.axioms.iter().enumerate() {
            axioms_of[a.pred.index()].push(ir::AxiomId(i as u32));
        }
        ir::Domain {
            name,
            language: self.language,
            types: ir::Types::default(),
            spelling: ir::Spelling::default(),
            tasks: self.tasks,
            predicates: self.predicates,
            operators: self.operators,
            methods: self.methods,
            axioms: self.axioms,
            axioms_of,
            hooks: self.domain_hooks,
            task_index: self.task_index,
            pred_index: self.pred_index,
        }
    }
}
