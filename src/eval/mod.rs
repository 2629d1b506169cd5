//! Plan recognition at corpus scale: explain every session of a corpus and score the result
//! against its ground-truth goal.

mod corpus;
pub mod curve;
pub mod priors;
mod report;
mod truth;

use std::time::{Duration, Instant};

use rayon::prelude::*;

pub use corpus::{CorpusError, Session, TrueTree, parse_corpus, read_corpus, read_corpus_from, read_facts};
pub use report::{Histogram, Report, TimeStats, peak_memory};
pub use truth::Missed;

use crate::causes::Causes;
use crate::explain::{self, Count, Options, Parsimony};
use crate::ir::{Domain, Fact};

/// How one session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// Explained completely.
    Complete,
    /// Hit the per-session time limit.
    TimedOut,
    /// Could not be explained (see the reason).
    Error,
}

/// Why the ground truth is not among the top-level covers.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Miss {
    /// A node of the true tree has actions that are not contiguous: sibling subtasks
    /// interleave (the covering model needs contiguous spans).
    Interleaved,
    /// A node of the true tree, with contiguous actions, has no cause in the state before its
    /// first action (its method's precondition held only earlier, or a branch before it holds).
    NoCause,
    /// The goal is a top-level cover only with some arguments EXPLAIN left unknown.
    UnknownArguments,
    /// An action is not applicable in the replayed state.
    NotApplicable,
    /// The goal is not a task of the domain, or has the wrong arity.
    UnknownGoal,
    /// The session hit its time limit.
    TimedOut,
    /// The goal covers the actions, but a cover of which it is part has a cause: it is
    /// mid-level.
    MidLevel,
    /// No covering tree of the goal has these actions as its leaves (the session gives no
    /// true tree to say which part has no cause).
    NoCover,
    /// Evaluating a condition failed.
    EvalFailed,
}

/// The result of one session.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Outcome {
    /// The session's id.
    pub id: String,
    /// How it ended.
    pub status: Status,
    /// Number of observed actions.
    pub actions: usize,
    /// Exact number of top-level covers (complete sessions).
    pub top_level: Option<Count>,
    /// Exact number of minimum-cardinality covers (complete sessions).
    pub min_cardinality: Option<Count>,
    /// The ground-truth goal, with every argument, is a top-level cover.
    pub truth_in_top_level: bool,
    /// The ground-truth goal, with every argument, is a minimum-cardinality cover.
    pub truth_in_min_cardinality: bool,
    /// The ground-truth goal is a top-level cover where EXPLAIN determined its arguments
    /// (the others left unknown).
    pub truth_in_top_level_up_to_unknown: bool,
    /// Wall time of this session.
    pub seconds: f64,
    /// Why the truth is not a top-level cover.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub miss: Option<Miss>,
    /// The node of the true tree the explanation lacks, deepest first.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub missed: Option<Missed>,
    /// The corpus' `sequential` flag, when given.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sequential: Option<bool>,
    /// A message for errors.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// Options of an evaluation.
#[derive(Clone, Copy, Debug)]
pub struct EvalOptions {
    /// Time limit per session.
    pub timeout: Option<Duration>,
    /// Worker threads (0: all cores).
    pub jobs: usize,
}

/// Explains every session in parallel; `progress` is called once per finished session.
pub fn evaluate(
    domain: &Domain,
    causes: &Causes,
    common: &[Fact],
    sessions: &[Session],
    options: &EvalOptions,
    progress: &(dyn Fn() + Sync),
) -> Vec<Outcome> {
    in_parallel(sessions, options.jobs, progress, &|s| score(domain, causes, common, s, options.timeout))
}

/// `f` of every session on `jobs` threads (0: all cores) with deep stacks; `progress` is
/// called once per finished session.
pub(crate) fn in_parallel<T: Send>(
    sessions: &[Session],
    jobs: usize,
    progress: &(dyn Fn() + Sync),
    f: &(dyn Fn(&Session) -> T + Sync),
) -> Vec<T> {
    let run = || {
        sessions
            .par_iter()
            .map(|s| {
                let out = f(s);
                progress();
                out
            })
            .collect()
    };
    match rayon::ThreadPoolBuilder::new().num_threads(jobs).stack_size(64 << 20).build() {
        Ok(pool) => pool.install(run),
        Err(_) => run(),
    }
}

/// Explains one session and scores it.
pub fn score(domain: &Domain, causes: &Causes, common: &[Fact], s: &Session, timeout: Option<Duration>) -> Outcome {
    let started = Instant::now();
    let mut out = Outcome {
        id: s.id.clone(),
        status: Status::Error,
        actions: s.actions.len(),
        top_level: None,
        min_cardinality: None,
        truth_in_top_level: false,
        truth_in_min_cardinality: false,
        truth_in_top_level_up_to_unknown: false,
        seconds: 0.0,
        miss: None,
        missed: None,
        sequential: s.sequential,
        error: None,
    };
    let finish = |mut out: Outcome| {
        out.seconds = started.elapsed().as_secs_f64();
        out
    };
    let Some(goal) = s.goal(domain) else {
        out.miss = Some(Miss::UnknownGoal);
        out.error = Some(format!("goal {} is not a task of the domain", s.goal_text()));
        return finish(out);
    };
    // The session's own facts come first, then the shared ones, as the corpus prescribes.
    let obs = match s.replay(domain, common) {
        Ok(o) => o,
        Err(e) => {
            out.miss = Some(Miss::NotApplicable);
            out.error = Some(e.iter().map(ToString::to_string).collect::<Vec<_>>().join("; "));
            return finish(out);
        }
    };
    let options = Options { parsimony: Parsimony::MinCardinality, max_covers: 0, timeout, ..Options::default() };
    let e = match explain::explain(domain, causes, &obs, &options) {
        Ok(e) => e,
        Err(err) => {
            out.miss = Some(Miss::EvalFailed);
            out.error = Some(err.to_string());
            return finish(out);
        }
    };
    let Some(graph) = &e.graph else {
        out.status = Status::TimedOut;
        out.miss = Some(Miss::TimedOut);
        return finish(out);
    };
    out.status = Status::Complete;
    out.top_level = e.counts.top_level;
    out.min_cardinality = e.counts.min_cardinality;
    let found = truth::find(&e.table, graph, &goal, obs.len() as u32);
    out.truth_in_top_level = found.exact;
    out.truth_in_top_level_up_to_unknown = found.up_to_unknown;
    out.truth_in_min_cardinality = found.exact && e.counts.cardinality == Some(1);
    if !found.exact {
        // Which part of the true tree has no cause, read from the explanation's table.
        let missed = s.tree.as_ref().and_then(|t| truth::missed(domain, &e.table, t, &s.actions));
        out.miss = Some(match &missed {
            Some(m) if m.interleaved => Miss::Interleaved,
            Some(_) => Miss::NoCause,
            None if found.up_to_unknown => Miss::UnknownArguments,
            None if s.tree.is_none() && !truth::covers(&e.table, &goal, obs.len() as u32) => Miss::NoCover,
            None => Miss::MidLevel,
        });
        out.missed = missed;
    }
    finish(out)
}
