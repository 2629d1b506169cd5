//! EXPLAIN (Katz et al., IEEE TCDS 2017): every top-level cover of an observed action sequence,
//! pruned by a parsimony criterion.
//!
//! Phase 1 (`table`) finds every singleton sub-cover of every span; phase 2 (`covers`) turns
//! the table into a graph whose paths are the top-level covers, counted without enumerating.

pub mod complete;
pub mod count;
pub mod covers;
mod derive;
mod empty;
mod interleave;
pub mod observations;
mod prefix;
pub mod probability;
pub mod smile;
pub mod table;
pub mod tree;

use std::time::{Duration, Instant};

use miette::Diagnostic;
use thiserror::Error;

pub use crate::tree::Tree;
pub use count::Count;
pub use covers::{CoverIter, Graph, Objective};
pub use observations::{ObservationError, Observations};
pub use probability::Model;
pub use table::{Intention, Node, NodeId, Table};
pub use tree::tree;

use crate::causes::Causes;
use crate::deadline::Deadline;
use crate::ir::Domain;
use crate::logic::EvalError;

/// The parsimony criteria of the paper (copct's names in brackets).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "cli", derive(clap::ValueEnum))]
#[serde(rename_all = "kebab-case")]
pub enum Parsimony {
    /// Every top-level cover.
    TopLevel,
    /// Fewest roots (the paper's default).
    MinCardinality,
    /// No other top-level cover is a subsequence of it.
    Irredundancy,
    /// Deepest covering tree.
    MaxDepth,
    /// Largest shortest causal chain among the roots.
    MinimaxDepth,
    /// Fewest nodes in the covering forest.
    MinForestSize,
    /// Most nodes in the covering forest.
    MaxForestSize,
    /// Fewest distinct parameters among the roots' arguments.
    MinParameters,
    /// Highest probability under the method-choice model (`--priors`; uniform without).
    MostProbable,
}

impl Parsimony {
    /// The objective, for criteria the state graph optimises directly.
    pub fn objective(self) -> Option<Objective> {
        match self {
            Parsimony::MinCardinality => Some(Objective::Cardinality),
            Parsimony::MaxDepth => Some(Objective::DepthMax),
            Parsimony::MinimaxDepth => Some(Objective::MinimaxDepth),
            Parsimony::MinForestSize => Some(Objective::ForestSizeMin),
            Parsimony::MaxForestSize => Some(Objective::ForestSizeMax),
            Parsimony::TopLevel | Parsimony::Irredundancy | Parsimony::MinParameters | Parsimony::MostProbable => None,
        }
    }
}

/// How an explanation ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Everything was computed; counts are exact and every selected cover is listed.
    Complete,
    /// The time limit passed; what was found is returned.
    TimedOut,
    /// More covers were selected than `max_covers`; the first ones are listed.
    CoverLimit,
    /// `max_interleave` left out some combination of nodes that the ordering constraints
    /// allow: covers whose trees interleave further may be missing, and counts are of the rest.
    InterleaveBound,
}

/// Options of one explanation.
#[derive(Clone, Copy, Debug)]
pub struct Options {
    /// Which covers to select.
    pub parsimony: Parsimony,
    /// At most this many covers are listed (and enumerated, for criteria that need it).
    pub max_covers: usize,
    /// Give up after this long.
    pub timeout: Option<Duration>,
    /// Refuse tables with more nodes than this (instead of exhausting memory).
    pub max_nodes: usize,
    /// In a partially ordered domain, at most this many other observations between a node's
    /// first and last leaf (`Some(0)`: no covering tree interleaves); `None`: no bound.
    pub max_interleave: Option<usize>,
    /// Prefix covers: the last root may be unfinished (`explain --prefix`).
    pub prefix: bool,
    /// With `prefix`, search completions only of the last roots of minimum-cardinality
    /// covers (all recognition needs); other unfinished roots count as completable.
    pub complete_last_roots_only: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            parsimony: Parsimony::MinCardinality,
            max_covers: 1000,
            timeout: None,
            max_nodes: 20_000_000,
            max_interleave: None,
            prefix: false,
            complete_last_roots_only: false,
        }
    }
}

/// Exact counts (when the status allows).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Distinct top-level covers.
    pub top_level: Option<Count>,
    /// Distinct minimum-cardinality covers.
    pub min_cardinality: Option<Count>,
    /// The minimum cardinality itself.
    pub cardinality: Option<i64>,
    /// Covers the chosen criterion selects.
    pub selected: Option<Count>,
}

/// The result of EXPLAIN.
#[derive(Clone, Debug)]
pub struct Explanation {
    /// How it ended.
    pub status: Status,
    /// N.
    pub observations: usize,
    /// The criterion used.
    pub parsimony: Parsimony,
    /// The bound on interleaving it ran with (`None`: none).
    pub interleave_bound: Option<usize>,
    /// The g table (partial when phase 1 timed out).
    pub table: Table,
    /// The state graph of top-level covers (absent when phase 1 or 2 timed out).
    pub graph: Option<Graph>,
    /// Counts.
    pub counts: Counts,
    /// The selected covers (at most `max_covers`), each its list of roots.
    pub covers: Vec<Vec<NodeId>>,
    /// Wall time spent.
    pub elapsed: Duration,
}

impl Explanation {
    /// A lazy iterator over all top-level covers, or those optimal for an objective.
    pub fn iter(&self, objective: Option<Objective>) -> Option<CoverIter<'_>> {
        self.graph.as_ref().map(|g| g.covers(&self.table, objective))
    }
}

/// Why EXPLAIN could not run to an answer.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum ExplainError {
    /// A precondition could not be evaluated.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Eval(#[from] EvalError),
    /// The table outgrew its node limit.
    #[error("the table of singleton sub-covers exceeds {limit} nodes")]
    #[diagnostic(
        code(htnc::explain::too_large),
        help("explain a shorter observation sequence, or raise the limit if memory allows")
    )]
    TooLarge {
        /// The limit.
        limit: usize,
    },
}

/// Explains observations with a domain's CAUSES table.
pub fn explain(
    domain: &Domain,
    causes: &Causes,
    obs: &Observations,
    options: &Options,
) -> Result<Explanation, ExplainError> {
    explain_with(domain, causes, obs, options, None)
}

/// [`explain`], with a method-choice model for `Parsimony::MostProbable` (uniform if none).
pub fn explain_with(
    domain: &Domain,
    causes: &Causes,
    obs: &Observations,
    options: &Options,
    model: Option<&Model>,
) -> Result<Explanation, ExplainError> {
    let started = Instant::now();
    let deadline = Deadline::after(started, options.timeout);
    let cx = table::Cx::new(domain, causes, obs);
    let mut explanation = Explanation {
        status: Status::Complete,
        observations: obs.len(),
        parsimony: options.parsimony,
        interleave_bound: options.max_interleave,
        table: Table::default(),
        graph: None,
        counts: Counts::default(),
        covers: Vec::new(),
        elapsed: Duration::ZERO,
    };
    let interrupted = |e: &mut Explanation, why: table::Interrupted| -> Result<(), ExplainError> {
        match why {
            table::Interrupted::TimedOut => {
                e.status = Status::TimedOut;
                Ok(())
            }
            table::Interrupted::TooLarge => Err(ExplainError::TooLarge { limit: options.max_nodes }),
            table::Interrupted::Eval(err) => Err(err.into()),
        }
    };
    let budget = table::Budget { deadline, max_nodes: options.max_nodes };
    // A totally ordered domain has no interleaved covering tree: its table is built by spans.
    let (table, why) = match causes.interleaving(domain) {
        Some(po) => interleave::build(&cx, po, budget, options.max_interleave, options.prefix),
        None => table::build(&cx, budget, options.prefix),
    };
    explanation.table = table;
    let objects = std::cell::OnceCell::new();
    let why = match why {
        None if options.prefix && !options.complete_last_roots_only => {
            let all: Vec<NodeId> = (0..explanation.table.nodes.len() as NodeId).collect();
            completions(&cx, &mut explanation.table, &all, &objects, deadline).err()
        }
        why => why,
    };
    // Checked between the phases too: a small input never reaches a phase's own checks.
    let why = why.or_else(|| deadline.passed().then_some(table::Interrupted::TimedOut));
    if let Some(why) = why {
        interrupted(&mut explanation, why)?;
        explanation.elapsed = started.elapsed();
        return Ok(explanation);
    }
    let built = if options.prefix && options.complete_last_roots_only {
        completed_graph(&cx, &mut explanation.table, &objects, deadline)
    } else {
        covers::build(&cx, &explanation.table, deadline)
    };
    match built {
        Ok(g) => explanation.graph = Some(g),
        Err(why) => {
            interrupted(&mut explanation, why)?;
            explanation.elapsed = started.elapsed();
            return Ok(explanation);
        }
    }
    let Some(graph) = explanation.graph.as_ref() else { return Ok(explanation) };
    let top_level = graph.count();
    let min_card = graph.optimum(Objective::Cardinality);
    explanation.counts = Counts {
        top_level: Some(top_level.clone()),
        min_cardinality: Some(min_card.as_ref().map_or(Count::ZERO, |(_, c)| c.clone())),
        cardinality: min_card.map(|(v, _)| v),
        selected: None,
    };
    let table = &explanation.table;
    let limit = options.max_covers;
    let (selected, count, truncated) = match (options.parsimony, options.parsimony.objective()) {
        (Parsimony::TopLevel, _) => {
            let truncated = top_level.exceeds(limit);
            (graph.covers(table, None).take(limit).collect(), Some(top_level), truncated)
        }
        (Parsimony::MostProbable, _) => {
            let uniform;
            let model = match model {
                Some(m) => m,
                None => {
                    uniform = Model::uniform(domain);
                    &uniform
                }
            };
            let inside = probability::inside(table, causes, model);
            let weight = |id: NodeId| model.root_weight(table, &inside, id);
            let (_, n, covers) = graph.heaviest(&weight, limit).unwrap_or((0.0, Count::ZERO, Vec::new()));
            let truncated = n.exceeds(limit);
            (covers, Some(n), truncated)
        }
        (_, Some(o)) => {
            let n = graph.optimum(o).map_or(Count::ZERO, |(_, c)| c);
            let truncated = n.exceeds(limit);
            (graph.covers(table, Some(o)).take(limit).collect(), Some(n), truncated)
        }
        (p, None) => {
            let all: Vec<Vec<NodeId>> = graph.covers(table, None).take(limit).collect();
            let truncated = top_level.exceeds(limit);
            let chosen =
                if p == Parsimony::Irredundancy { irredundant(table, &all) } else { min_parameters(table, &all) };
            let n = Count::from(chosen.len());
            (chosen, (!truncated).then_some(n), truncated)
        }
    };
    explanation.covers = selected;
    explanation.counts.selected = count;
    if explanation.table.interleave_cut {
        explanation.status = Status::InterleaveBound;
    } else if truncated {
        explanation.status = Status::CoverLimit;
    }
    explanation.elapsed = started.elapsed();
    Ok(explanation)
}

/// Searches a completion of each of these nodes that is unfinished, not yet checked, and may
/// be a root (the only observed child of an unfinished parent never is, nor a node with gaps).
/// Whether one was found impossible.
fn completions(
    cx: &table::Cx<'_>,
    table: &mut Table,
    nodes: &[NodeId],
    objects: &std::cell::OnceCell<Vec<crate::ir::Value>>,
    deadline: Deadline,
) -> Result<bool, table::Interrupted> {
    let last = &cx.obs.states[cx.obs.len()];
    let mut impossible = false;
    for &id in nodes {
        let node = table.node(id);
        if !node.unfinished || !node.is_contiguous() || table.has_cause(&[id]) || table.completions.contains_key(&id) {
            continue;
        }
        let objects = objects.get_or_init(|| complete::objects(cx.domain, last));
        let found = complete::complete(cx.domain, cx.causes, table, cx.obs, objects, id, deadline);
        let found = found.map_err(table::Interrupted::Eval)?;
        impossible |= found == complete::Completion::Impossible;
        table.completions.insert(id, found);
    }
    Ok(impossible)
}

/// The state graph once the last roots of its minimum-cardinality covers are known to be
/// completable: a last root that cannot be completed is no root, and the graph is built again
/// without it until every last root has been checked.
fn completed_graph(
    cx: &table::Cx<'_>,
    table: &mut Table,
    objects: &std::cell::OnceCell<Vec<crate::ir::Value>>,
    deadline: Deadline,
) -> Result<Graph, table::Interrupted> {
    let mut graph_deadline = deadline;
    loop {
        let graph = covers::build(cx, table, graph_deadline)?;
        // The searches may use up the time; the graph without the nodes they ruled out is
        // still built (a search the deadline stopped says so in its completion, and its node
        // stays a root).
        graph_deadline = Deadline::NONE;
        let last: Vec<NodeId> =
            graph.last_roots(table, Some(Objective::Cardinality), &|_| 1.0).into_iter().map(|(id, _)| id).collect();
        if !completions(cx, table, &last, objects, deadline)? {
            return Ok(graph);
        }
    }
}

/// Covers no other cover of which is a subsequence (roots compared by intention and start,
/// as copct compares its state-carrying tasks).
fn irredundant(table: &Table, covers: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let key = |n: NodeId| {
        let node = table.node(n);
        (&node.intention, node.start)
    };
    let is_subsequence = |small: &[NodeId], big: &[NodeId]| {
        let mut it = big.iter();
        small.iter().all(|s| it.any(|b| key(*b) == key(*s)))
    };
    covers
        .iter()
        .filter(|u| !covers.iter().any(|other| other != *u && other.len() <= u.len() && is_subsequence(other, u)))
        .cloned()
        .collect()
}

/// Covers with the fewest distinct argument values among their roots.
fn min_parameters(table: &Table, covers: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let params = |u: &[NodeId]| {
        let mut seen = Vec::new();
        for &n in u {
            for a in table.node(n).intention.args.iter().flatten() {
                if !seen.contains(&a) {
                    seen.push(a);
                }
            }
        }
        seen.len()
    };
    let Some(best) = covers.iter().map(|u| params(u)).min() else { return Vec::new() };
    covers.iter().filter(|u| params(u) == best).cloned().collect()
}
