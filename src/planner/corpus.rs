//! Random plan-recognition corpora: sample a candidate goal, plan it with random choices.

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{Options, Plan, PlanError, plan};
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

/// Why a corpus could not be generated.
#[derive(Debug, thiserror::Error, miette::Diagnostic)]
pub enum CorpusError {
    /// Planning failed outright.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// No candidate is plannable.
    #[error("{attempts} candidate goals in a row had no plan")]
    #[diagnostic(
        code(htnc::generate::no_plans),
        help("check that the candidate problems are solvable with `htnc plan`")
    )]
    NoPlans {
        /// How many were tried.
        attempts: usize,
    },
}

/// Draws candidates this many times in a row without a plan before giving up.
const MAX_ATTEMPTS: usize = 1000;

/// Generates `count` sessions. The same seed gives the same sessions.
pub fn generate(
    domain: &Domain,
    candidates: &[&Problem],
    count: usize,
    seed: u64,
) -> Result<Vec<Session>, CorpusError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut sessions = Vec::with_capacity(count);
    let mut failures = 0;
    while sessions.len() < count && !candidates.is_empty() {
        let which = rng.random_range(0..candidates.len());
        let options = Options { random: Some(rng.next_u64()), ..Options::default() };
        let problem = candidates[which];
        let outcome = plan(domain, State::from_facts(domain, &problem.facts), &problem.tasks, &options)?;
        match outcome.plans.into_iter().next() {
            Some(plan) => {
                failures = 0;
                sessions.push(Session { number: sessions.len() + 1, problem: which, plan });
            }
            None => {
                failures += 1;
                if failures >= MAX_ATTEMPTS {
                    return Err(CorpusError::NoPlans { attempts: failures });
                }
            }
        }
    }
    Ok(sessions)
}
