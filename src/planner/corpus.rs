//! Random plan-recognition corpora: sample a candidate goal, plan it with random choices.

use std::time::Duration;

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Options, Plan, PlanError, Status, plan};
use crate::ir::{Domain, Problem};
use crate::logic::State;

/// One generated session.
#[derive(Clone, Debug)]
pub struct Session {
    /// 1-based number.
    pub number: usize,
    /// Index of the candidate problem used.
    pub problem: usize,
    /// The plan found.
    pub plan: Plan,
}

/// Limits of each planning attempt.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    /// Time limit of one attempt.
    pub timeout: Option<Duration>,
    /// Depth limit of one attempt (else the planner's own).
    pub max_depth: Option<usize>,
}

/// How the attempts without a plan ended.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Misses {
    /// The search space held no plan.
    pub no_plan: usize,
    /// The depth limit cut the search.
    pub depth_limit: usize,
    /// The time limit passed.
    pub timed_out: usize,
}

impl Misses {
    /// All attempts without a plan.
    pub fn total(&self) -> usize {
        self.no_plan + self.depth_limit + self.timed_out
    }
}

/// Why a corpus could not be generated.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum CorpusError {
    /// Planning failed outright.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// No candidate is plannable.
    #[error(
        "{} candidate goals in a row had no plan ({} without one, {} cut by the depth limit, {} out of time)",
        .misses.total(), .misses.no_plan, .misses.depth_limit, .misses.timed_out
    )]
    #[diagnostic(
        code(htnc::generate::no_plans),
        help(
            "check that the candidate problems are solvable with `htnc plan`; raise --max-depth or --timeout if the limits cut them"
        )
    )]
    NoPlans {
        /// How the attempts in a row ended.
        misses: Misses,
    },
}

/// Draws candidates this many times in a row without a plan before giving up.
pub const MAX_ATTEMPTS: usize = 1000;

/// The generated sessions, and how the attempts without a plan ended.
#[derive(Clone, Debug)]
pub struct Generated {
    /// The sessions.
    pub sessions: Vec<Session>,
    /// Attempts that found no plan, over the whole run.
    pub misses: Misses,
}

/// Generates `count` sessions. The same seed gives the same sessions.
pub fn generate(
    domain: &Domain,
    candidates: &[&Problem],
    count: usize,
    seed: u64,
    limits: Limits,
) -> Result<Generated, CorpusError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sessions = Vec::with_capacity(count);
    let (mut misses, mut in_a_row) = (Misses::default(), Misses::default());
    while sessions.len() < count && !candidates.is_empty() {
        let which = rng.random_range(0..candidates.len());
        let options = Options {
            random: Some(rng.next_u64()),
            timeout: limits.timeout,
            max_depth: limits.max_depth,
            ..Options::default()
        };
        let problem = candidates[which];
        let outcome = plan(domain, State::from_facts(domain, &problem.facts), &problem.tasks, &options)?;
        let status = outcome.status;
        match outcome.plans.into_iter().next() {
            Some(plan) => {
                in_a_row = Misses::default();
                sessions.push(Session { number: sessions.len() + 1, problem: which, plan });
            }
            None => {
                for m in [&mut misses, &mut in_a_row] {
                    match status {
                        Status::DepthLimit => m.depth_limit += 1,
                        Status::TimedOut => m.timed_out += 1,
                        Status::NoPlan | Status::Found => m.no_plan += 1,
                    }
                }
                if in_a_row.total() >= MAX_ATTEMPTS {
                    return Err(CorpusError::NoPlans { misses: in_a_row });
                }
            }
        }
    }
    Ok(Generated { sessions, misses })
}
