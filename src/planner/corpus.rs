//! Random plan-recognition corpora: sample a candidate goal, plan it with random choices.

use std::time::Duration;

use rand::{Rng, RngCore, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::reductions::reductions;
use super::{Options, Ordering, Plan, PlanError, Status, plan};
use crate::ir::{Domain, GroundTask, Problem};
use crate::logic::{Env, EvalError, Evaluator, SatisfierOrder, State};
use crate::tree::{Intention, Tree};

/// One generated session.
#[derive(Clone, Debug)]
pub struct Session {
    /// 1-based number.
    pub number: usize,
    /// Index of the candidate problem used.
    pub problem: usize,
    /// The plan found.
    pub plan: Plan,
    /// Whether the actions of some node are not one contiguous run.
    pub interleaved: bool,
    /// Whether the tree reads strictly left to right with every branch's precondition
    /// holding, as the first applicable one, in the state before the node's first action
    /// (the covering model's reading); `false` when interleaved.
    pub sequential: bool,
}

/// Limits of each planning attempt.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    /// Time limit of one attempt.
    pub timeout: Option<Duration>,
    /// Depth limit of one attempt (else the planner's own).
    pub max_depth: Option<usize>,
    /// Whether unordered subtasks may interleave (else the domain's default).
    pub ordering: Option<Ordering>,
    /// The order of satisfiers (else the domain's own).
    pub satisfiers: Option<SatisfierOrder>,
    /// The loop check (else the domain's default).
    pub loop_check: Option<bool>,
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
            ordering: limits.ordering,
            satisfiers: limits.satisfiers,
            loop_check: limits.loop_check,
            ..Options::default()
        };
        let problem = candidates[which];
        let init = State::from_facts(domain, &problem.facts);
        let outcome = plan(domain, init.clone(), &problem.tasks, &options)?;
        let status = outcome.status;
        match outcome.plans.into_iter().next() {
            Some(plan) => {
                in_a_row = Misses::default();
                let interleaved = plan.trees.iter().any(Tree::is_interleaved);
                let order = limits.satisfiers.unwrap_or_else(|| SatisfierOrder::of(domain));
                let sequential = !interleaved && reads_in_order(domain, init, &plan, order)?;
                let number = sessions.len() + 1;
                sessions.push(Session { number, problem: which, plan, interleaved, sequential });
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

/// Whether every node's branch is the first applicable one, with these children, in the state
/// before the node's first action (for an empty node, where it was reduced).
fn reads_in_order(domain: &Domain, init: State, plan: &Plan, order: SatisfierOrder) -> Result<bool, PlanError> {
    let mut states = vec![init];
    for a in &plan.actions {
        let last = states.last().unwrap_or_else(|| unreachable!("states start with the initial one"));
        let crate::ir::TaskKind::Primitive(op) = domain.tasks[a.task.index()].kind else { return Ok(false) };
        let Some(effects) = crate::logic::effects_in(&Evaluator::in_order(domain, last, order), op, &a.args)? else {
            return Ok(false);
        };
        let mut next = last.clone();
        next.apply(&effects);
        states.push(next);
    }
    let mut stack: Vec<&Tree> = plan.trees.iter().collect();
    while let Some(t) = stack.pop() {
        let Tree::Task { task, branch, children, .. } = t else { continue };
        let eval = Evaluator::in_order(domain, &states[t.start() as usize], order);
        if !first_applicable(domain, &eval, task, branch, children)? {
            return Ok(false);
        }
        stack.extend(children);
    }
    Ok(true)
}

/// Whether the first reduction of `task` in this state is `branch` with these children.
fn first_applicable(
    domain: &Domain,
    eval: &Evaluator<'_>,
    task: &Intention,
    branch: &str,
    children: &[Tree],
) -> Result<bool, EvalError> {
    let ground = |i: &Intention| {
        let args: Option<Box<[_]>> = i.args.iter().cloned().collect();
        args.map(|args| GroundTask { task: i.task, args })
    };
    let Some(task) = ground(task) else { return Ok(false) };
    let shown: Vec<Option<GroundTask>> = children
        .iter()
        .map(|c| match c {
            Tree::Action { task, .. } | Tree::Task { task, .. } => ground(task),
        })
        .collect();
    // Each method's reductions come from its first branch that holds (if-then-else).
    let found = reductions(domain, eval, &mut Env::new(), &task)?;
    Ok(found.iter().any(|r| {
        let mut left = shown.clone();
        domain.branch_label(r.method, r.branch) == branch
            && r.children.len() == left.len()
            && r.children.iter().all(|c| left.iter_mut().find(|s| s.as_ref() == Some(c)).map(Option::take).is_some())
    }))
}
