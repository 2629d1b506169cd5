//! Online goal recognition: from a plan prefix, the goals the actor may be pursuing, each with
//! its probability under a method-choice model and one way to finish it.
//!
//! The candidates are the last roots of the minimum-cardinality prefix covers (`explain
//! --prefix`): the intention the latest actions serve, finished or not. A candidate's weight
//! is the total probability of the minimum-cardinality prefix covers that end with it (a
//! cover weighs the product of its roots' priors and inside probabilities), summed over the
//! cover graph without listing covers; weights are normalised over the candidates.

use std::time::Duration;

use rustc_hash::FxHashMap;

use crate::causes::Causes;
use crate::explain::complete::Completion;
use crate::explain::probability::{self, Model};
use crate::explain::{self, ExplainError, NodeId, Objective, Observations, Options, Parsimony};
use crate::ir::Domain;
use crate::tree::Intention;

/// Options of one recognition.
#[derive(Clone, Copy, Debug, Default)]
pub struct RecognizeOptions {
    /// Give up after this long (the completion searches included).
    pub timeout: Option<Duration>,
    /// In a partially ordered domain, the bound on interleaving (see `explain::Options`).
    pub max_interleave: Option<usize>,
}

/// How a recognition ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Every candidate and probability is exact.
    Complete,
    /// The time limit passed before the covers were known: no candidates.
    TimedOut,
    /// `max_interleave` left out combinations the domain allows (see `explain::Status`).
    InterleaveBound,
}

/// A candidate goal.
#[derive(Clone, Debug)]
pub struct Goal {
    /// The task, with the arguments the observations and states fix (the others `None`).
    pub intention: Intention,
    /// Its probability given the prefix.
    pub probability: f64,
    /// Whether its tree is unfinished (else the prefix already accomplishes it).
    pub unfinished: bool,
    /// How it goes on: the completion of its most probable unfinished tree that has one.
    pub completion: Completion,
}

/// The result of a recognition.
#[derive(Clone, Debug)]
pub struct Recognition {
    /// How it ended.
    pub status: Status,
    /// Number of observed actions.
    pub observations: usize,
    /// Every candidate, in decreasing probability.
    pub goals: Vec<Goal>,
}

/// A candidate's total weight, and its nodes with their weights.
type Candidate = (f64, Vec<(f64, NodeId)>);

/// Recognises the goals a prefix of observations may serve.
pub fn recognize(
    domain: &Domain,
    causes: &Causes,
    obs: &Observations,
    model: &Model,
    options: &RecognizeOptions,
) -> Result<Recognition, ExplainError> {
    let explain_options = Options {
        parsimony: Parsimony::MinCardinality,
        max_covers: 1,
        timeout: options.timeout,
        max_interleave: options.max_interleave,
        prefix: true,
        complete_last_roots_only: true,
        ..Options::default()
    };
    let e = explain::explain(domain, causes, obs, &explain_options)?;
    let status = match e.status {
        explain::Status::TimedOut => Status::TimedOut,
        explain::Status::InterleaveBound => Status::InterleaveBound,
        explain::Status::Complete | explain::Status::CoverLimit => Status::Complete,
    };
    let mut recognition = Recognition { status, observations: obs.len(), goals: Vec::new() };
    let Some(graph) = &e.graph else { return Ok(recognition) };
    let table = &e.table;
    let inside = probability::inside(table, causes, model);
    let weight = |id: NodeId| model.root_weight(table, &inside, id);
    let last = graph.last_roots(table, Some(Objective::Cardinality), &weight);
    // One candidate per intention: the weights of its nodes add up, the heaviest node that
    // can be finished speaks for it.
    let mut by_intention: FxHashMap<&Intention, Candidate> = FxHashMap::default();
    for &(id, w) in &last {
        let entry = by_intention.entry(&table.node(id).intention).or_default();
        entry.0 += w;
        entry.1.push((w, id));
    }
    let total: f64 = by_intention.values().map(|(w, _)| w).sum();
    let share = |w: f64, n: usize| if total > 0.0 { w / total } else { 1.0 / n as f64 };
    let n = by_intention.len();
    for (intention, (w, mut nodes)) in by_intention {
        nodes.sort_by(|a, b| b.0.total_cmp(&a.0));
        let completion_of = |id: NodeId| match table.completions.get(&id) {
            Some(c) => c.clone(),
            None => Completion::Found(Vec::new()),
        };
        let best = nodes
            .iter()
            .find(|&&(_, id)| matches!(completion_of(id), Completion::Found(_)))
            .or(nodes.first())
            .map(|&(_, id)| id)
            .expect("a candidate has a node");
        recognition.goals.push(Goal {
            intention: intention.clone(),
            probability: share(w, n),
            unfinished: table.node(best).unfinished,
            completion: completion_of(best),
        });
    }
    let text = |g: &Goal| format!("{:?}", g.intention);
    recognition.goals.sort_by(|a, b| b.probability.total_cmp(&a.probability).then_with(|| text(a).cmp(&text(b))));
    Ok(recognition)
}
