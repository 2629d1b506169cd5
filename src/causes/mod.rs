//! The CAUSES table: the planner's methods inverted, indexed by child task-name sequence.
//!
//! Given observed children, one lookup yields every (method, branch) that could have caused
//! them, with the templates that bind the parent's parameters from the children's arguments.

mod analysis;
mod interleave;

use std::sync::OnceLock;

use indexmap::IndexMap;
use miette::Diagnostic;
use thiserror::Error;

use crate::ir::{Domain, MethodId, TaskId, TaskTemplate, VarId};
use crate::source::Span;

pub use analysis::binds;
pub use interleave::{Interleaving, Step};

/// Orders of one branch's `:unordered` subtasks indexed at most; beyond this only the first
/// orders (in lexicographic order of positions) are recognised, and a warning says so.
pub const MAX_ORDERS: usize = 720;

/// Nullable children of one order that may be left out, at most: every subset of them gets
/// an entry (2^16 of them here); later nullable children are always kept, and a warning says
/// so.
pub const MAX_ELIDED: usize = 16;

/// One way a parent can cause a child sequence.
#[derive(Clone, Debug)]
pub struct CauseEntry {
    /// The parent task.
    pub parent: TaskId,
    /// The method.
    pub method: MethodId,
    /// The branch within the method.
    pub branch: usize,
    /// The children that cover observations, in order.
    pub children: Box<[TaskTemplate]>,
    /// Nullable children left out: each with the number of kept children before it.
    pub elided: Box<[(usize, TaskTemplate)]>,
}

/// How EXPLAIN learns each head parameter of a branch.
#[derive(Clone, Debug, Default)]
pub struct BranchParams {
    /// Fixed by unifying the children's arguments.
    pub from_children: Vec<VarId>,
    /// Bound by the precondition, evaluated in the state before the first child.
    pub from_precondition: Vec<VarId>,
    /// Ignorable (`?_x`) parameters that nothing fixes: unknown (`_`) in explanations.
    pub unknown: Vec<VarId>,
}

/// The compiled CAUSES table of a domain.
#[derive(Clone, Debug)]
pub struct Causes {
    /// Every entry.
    pub entries: Vec<CauseEntry>,
    /// Entries by child task-name sequence, in the order the domain declares them.
    pub by_children: IndexMap<Box<[TaskId]>, Vec<u32>>,
    /// Prefix trie over child names: node 0 is the root.
    trie: Vec<TrieNode>,
    /// Per task: can it decompose to nothing?
    pub nullable: Vec<bool>,
    /// M: the longest child sequence of any entry.
    pub max_len: usize,
    /// Per method, per branch.
    pub params: Vec<Vec<BranchParams>>,
    /// Per task, per parameter: may EXPLAIN leave it unknown?
    pub may_be_unknown: Vec<Vec<bool>>,
    /// Per entry, which subtasks of its branch its children are: what the interleaving index
    /// is built from.
    subtasks: Vec<interleave::EntrySubtasks>,
    /// The interleaving index, built on first use: only EXPLAIN on a partially ordered domain
    /// reads it, and building it was 13% of checking Monroe.
    interleaving: OnceLock<Option<Interleaving>>,
}

#[derive(Clone, Debug, Default)]
struct TrieNode {
    /// The children, sorted by name: a prefix is followed by few names, and a binary search
    /// over them is cheaper than hashing one (phase 1 steps once per candidate child).
    next: Vec<(TaskId, u32)>,
    entries: Vec<u32>,
    /// Entries whose child sequence starts with this prefix (or is it), for unfinished nodes.
    under: Vec<u32>,
}

/// A trie position: the child names read so far.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Prefix(u32);

impl Causes {
    /// What EXPLAIN needs to let subtrees interleave, for the domain the table was compiled
    /// from; `None` for a totally ordered domain, where no covering tree can interleave.
    pub fn interleaving(&self, domain: &Domain) -> Option<&Interleaving> {
        self.interleaving.get_or_init(|| Interleaving::build(domain, &self.entries, &self.subtasks)).as_ref()
    }

    /// The empty prefix.
    pub fn root(&self) -> Prefix {
        Prefix(0)
    }

    /// The prefix extended by one more child name, if any entry starts so.
    pub fn step(&self, at: Prefix, child: TaskId) -> Option<Prefix> {
        let next = &self.trie[at.0 as usize].next;
        next.binary_search_by_key(&child, |&(name, _)| name).ok().map(|i| Prefix(next[i].1))
    }

    /// The entries whose child sequence is exactly this prefix.
    pub fn entries_at(&self, at: Prefix) -> &[u32] {
        &self.trie[at.0 as usize].entries
    }

    /// The entries whose child sequence starts with this prefix, itself included: the ways a
    /// parent may go on after these children (`explain --prefix`).
    pub fn entries_under(&self, at: Prefix) -> &[u32] {
        &self.trie[at.0 as usize].under
    }

    /// Whether any longer child sequence starts with this prefix.
    pub fn extends(&self, at: Prefix) -> bool {
        !self.trie[at.0 as usize].next.is_empty()
    }

    /// The entries for an exact child-name sequence.
    pub fn lookup(&self, children: &[TaskId]) -> &[u32] {
        let mut at = self.root();
        for &c in children {
            match self.step(at, c) {
                Some(next) => at = next,
                None => return &[],
            }
        }
        self.entries_at(at)
    }
}

/// Why the CAUSES table cannot serve EXPLAIN for part of a domain.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum CausesError {
    /// A head parameter that neither the children nor the precondition determine.
    #[error("EXPLAIN cannot determine parameter `?{param}` of `{task}` from this branch")]
    #[diagnostic(
        code(htnc::causes::unfixed_parameter),
        help(
            "bind `?{param}` in the branch's precondition (it is evaluated in the state before the first child), pass it to a subtask, or rename it `?_{param}` to mark it deliberately unknown"
        )
    )]
    UnfixedParameter {
        /// The task.
        task: String,
        /// The parameter.
        param: String,
        /// The parameter in the head.
        #[label(primary, "not fixed by any subtask or precondition literal")]
        span: Span,
        /// The branch.
        #[label("in this branch")]
        branch: Span,
    },
    /// In a file read as it is, a head parameter nothing determines: EXPLAIN leaves it unknown.
    #[error("EXPLAIN leaves parameter `?{param}` of `{task}` unknown: nothing in this branch determines it")]
    #[diagnostic(
        code(htnc::causes::unknown_parameter),
        severity(Warning),
        help(
            "{language} files are read as they are, so explanations show it as `_`; in htnc's own language, write `?_{param}` to say so"
        )
    )]
    UnknownParameter {
        /// The task.
        task: String,
        /// The parameter.
        param: String,
        /// The file's language.
        language: &'static str,
        /// The parameter in the head.
        #[label("not fixed by any subtask or precondition literal")]
        span: Span,
    },
    /// More nullable subtasks in one branch than may be left out.
    #[error("this branch has {count} subtasks that can be empty; EXPLAIN leaves out at most {limit} of them")]
    #[diagnostic(
        code(htnc::causes::too_many_nullable),
        severity(Warning),
        help(
            "an explanation must show each subtask after the first {limit} empty-able ones with some action; group them under a task of their own"
        )
    )]
    TooManyNullable {
        /// How many of its subtasks can be empty.
        count: usize,
        /// The bound.
        limit: usize,
        /// The branch.
        #[label("only partly indexed")]
        span: Span,
    },
    /// More orders of `:unordered` subtasks than are indexed.
    #[error("this branch has more than {limit} orders of its unordered subtasks")]
    #[diagnostic(
        code(htnc::causes::too_many_orders),
        severity(Warning),
        help("EXPLAIN recognises only the first {limit} orders; split the unordered group into smaller ones")
    )]
    TooManyOrders {
        /// The bound.
        limit: usize,
        /// The branch.
        #[label("only partly indexed")]
        span: Span,
    },
}

impl CausesError {
    /// True for diagnostics that do not stop compilation.
    pub fn is_warning(&self) -> bool {
        matches!(
            self,
            CausesError::TooManyOrders { .. }
                | CausesError::TooManyNullable { .. }
                | CausesError::UnknownParameter { .. }
        )
    }
}

/// The compiled CAUSES table and its diagnostics.
#[derive(Debug)]
pub struct Compiled {
    /// The table (complete even when some branch has an unfixed parameter).
    pub causes: Causes,
    /// Errors and warnings.
    pub diagnostics: Vec<CausesError>,
}

/// Compiles the CAUSES table of a checked domain.
pub fn compile(domain: &Domain) -> Compiled {
    let lenient = domain.language.lenient_parameters();
    let nullable = analysis::nullable(domain);
    let may_be_unknown = analysis::may_be_unknown(domain);
    let mut diagnostics = Vec::new();
    let mut entries = Vec::new();
    let mut by_children: IndexMap<Box<[TaskId]>, Vec<u32>> = IndexMap::new();
    let mut params = Vec::with_capacity(domain.methods.len());
    // Per entry, which subtask of its branch each kept child is.
    let mut subtasks: Vec<interleave::EntrySubtasks> = Vec::new();
    for (mi, method) in domain.methods.iter().enumerate() {
        let mid = MethodId(mi as u32);
        let mut per_branch = Vec::new();
        for (bi, branch) in method.branches.iter().enumerate() {
            let (orders, cut) = branch.subtasks.linearizations(MAX_ORDERS);
            if cut {
                diagnostics.push(CausesError::TooManyOrders { limit: MAX_ORDERS, span: branch.span });
            }
            let info = analysis::branch_params(method, branch, &may_be_unknown, lenient);
            // A branch without subtasks yields no entry: EXPLAIN only ever checks it as an
            // empty decomposition, with the parameters its caller already knows.
            let explained = !orders.iter().all(|o| o.is_empty());
            for &v in info.lenient.iter().filter(|_| explained) {
                diagnostics.push(CausesError::UnknownParameter {
                    task: domain.tasks[method.task.index()].name.to_string(),
                    param: method.vars.names[v.0 as usize].to_string(),
                    language: domain.language.name(),
                    span: method.vars.spans[v.0 as usize],
                });
            }
            for &v in info.missing.iter().filter(|_| explained) {
                diagnostics.push(CausesError::UnfixedParameter {
                    task: domain.tasks[method.task.index()].name.to_string(),
                    param: method.vars.names[v.0 as usize].to_string(),
                    span: method.vars.spans[v.0 as usize],
                    branch: branch.span,
                });
            }
            per_branch.push(info.params);
            let nullable_children = branch.subtasks.tasks().iter().filter(|t| nullable[t.task.index()]).count();
            if nullable_children > MAX_ELIDED {
                diagnostics.push(CausesError::TooManyNullable {
                    count: nullable_children,
                    limit: MAX_ELIDED,
                    span: branch.span,
                });
            }
            let tasks = branch.subtasks.tasks();
            for order in orders {
                let mut nullable_at: Vec<usize> =
                    (0..order.len()).filter(|&i| nullable[tasks[order[i]].task.index()]).collect();
                nullable_at.truncate(MAX_ELIDED);
                // Every subset of the nullable children may be empty; eliding all of them at
                // once leaves nothing to observe (that case makes the parent nullable instead).
                for mask in 0u64..(1u64 << nullable_at.len()) {
                    let elide =
                        |i: usize| nullable_at.iter().position(|&p| p == i).is_some_and(|bit| mask & (1 << bit) != 0);
                    // Exact room: the lists become boxed slices without a reallocation.
                    let eliding = mask.count_ones() as usize;
                    let mut children = Vec::with_capacity(order.len() - eliding);
                    let mut elided = Vec::with_capacity(eliding);
                    let mut kept = Vec::with_capacity(order.len() - eliding);
                    let mut elided_subtasks = Vec::with_capacity(eliding);
                    for (i, &t) in order.iter().enumerate() {
                        if elide(i) {
                            elided.push((children.len(), tasks[t].clone()));
                            elided_subtasks.push(t);
                        } else {
                            children.push(tasks[t].clone());
                            kept.push(t);
                        }
                    }
                    if children.is_empty() {
                        continue;
                    }
                    let key: Box<[TaskId]> = children.iter().map(|t| t.task).collect();
                    let id = entries.len() as u32;
                    entries.push(CauseEntry {
                        parent: method.task,
                        method: mid,
                        branch: bi,
                        children: children.into(),
                        elided: elided.into(),
                    });
                    by_children.entry(key).or_default().push(id);
                    subtasks.push(interleave::EntrySubtasks { kept: kept.into(), elided: elided_subtasks.into() });
                }
            }
        }
        params.push(per_branch);
    }
    let mut trie = vec![TrieNode::default()];
    for (key, ids) in &by_children {
        let mut at = 0usize;
        for &c in key.iter() {
            at = match trie[at].next.binary_search_by_key(&c, |&(name, _)| name) {
                Ok(i) => trie[at].next[i].1 as usize,
                Err(i) => {
                    let n = trie.len();
                    trie[at].next.insert(i, (c, n as u32));
                    trie.push(TrieNode::default());
                    n
                }
            };
            trie[at].under.extend_from_slice(ids);
        }
        trie[at].entries.extend_from_slice(ids);
    }
    let max_len = by_children.keys().map(|k| k.len()).max().unwrap_or(0);
    Compiled {
        causes: Causes {
            entries,
            by_children,
            trie,
            nullable,
            max_len,
            params,
            may_be_unknown,
            subtasks,
            interleaving: OnceLock::new(),
        },
        diagnostics,
    }
}
