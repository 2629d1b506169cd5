//! The HTN planner: SHOP2's ordered task decomposition over the decomposition table.
//!
//! Tasks are decomposed in the current state, each task's subtree kept contiguous: the next
//! task is one whose predecessors are done among the subtasks of the innermost task being
//! decomposed (for a totally ordered network, simply the next one). There is one state,
//! changed by applying effects and restored from an undo record on backtracking; the plan's
//! tree is an arena that is also the agenda (`agenda`), and the search (`search`) keeps its
//! choice points on an explicit stack, so nothing is cloned per step and nothing recurses.

use std::time::{Duration, Instant};

mod agenda;
pub mod corpus;
pub use agenda::Ordering;

impl Ordering {
    /// A domain's default: SHOP2's interleaving in SHOP3's order, or for an HDDL domain
    /// subtrees first (the partial-order benchmarks are searched far faster that way).
    pub fn of(domain: &Domain) -> Ordering {
        match domain.language {
            crate::source::Language::Hddl => Ordering::SubtreeFirst,
            _ => Ordering::Interleaved,
        }
    }
}
mod reductions;
mod search;

use miette::Diagnostic;
use thiserror::Error;

use crate::deadline::Deadline;
use crate::ir::{Domain, Fact, GroundTask, Network, Problem};
use crate::logic::{Env, EvalError, Evaluator, SatisfierOrder, State};
use crate::tree::Tree;

/// How much a caller prefers reducing `task` to these `children`: reductions are tried in
/// decreasing preference, ties in the usual order (imitation prefers what was demonstrated).
pub type Preference = std::sync::Arc<dyn Fn(&GroundTask, &[GroundTask]) -> usize + Send + Sync>;

/// Options of one planning run.
#[derive(Clone)]
pub struct Options {
    /// Find up to this many plans (1: the first).
    pub plans: usize,
    /// Choose among applicable alternatives uniformly at random with this seed.
    pub random: Option<u64>,
    /// Do not refine compound tasks deeper than this in the tree.
    pub max_depth: Option<usize>,
    /// Give up after this long.
    pub timeout: Option<Duration>,
    /// Keep each plan's final state.
    pub final_state: bool,
    /// Which reductions to try first.
    pub prefer: Option<Preference>,
    /// Whether the subtrees of unordered subtasks may interleave, and which ready task is
    /// tried first; `None`: the domain's default (`SubtreeFirst` for HDDL, SHOP3's
    /// `Interleaved` otherwise).
    pub ordering: Option<Ordering>,
    /// The order in which a condition's satisfiers are tried; `None`: the domain's default
    /// (SHOP3's for a SHOP2 file read as it is, declaration order otherwise).
    pub satisfiers: Option<SatisfierOrder>,
    /// Prune a compound task that recurs below itself with the same arguments in the same
    /// state; `None`: on for HDDL domains, off otherwise.
    pub loop_check: Option<bool>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            plans: 1,
            random: None,
            max_depth: None,
            timeout: None,
            final_state: false,
            prefer: None,
            ordering: None,
            satisfiers: None,
            loop_check: None,
        }
    }
}

impl std::fmt::Debug for Options {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Options")
            .field("plans", &self.plans)
            .field("random", &self.random)
            .field("max_depth", &self.max_depth)
            .field("timeout", &self.timeout)
            .field("final_state", &self.final_state)
            .field("prefer", &self.prefer.is_some())
            .field("ordering", &self.ordering)
            .field("satisfiers", &self.satisfiers)
            .field("loop_check", &self.loop_check)
            .finish()
    }
}

/// How planning ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Status {
    /// At least one plan was found (and the search ended normally).
    Found,
    /// The search space holds no plan.
    NoPlan,
    /// The time limit passed; plans found so far are returned.
    TimedOut,
    /// No plan was found, and the depth limit cut off some part of the search.
    DepthLimit,
}

/// A plan.
#[derive(Clone, Debug)]
pub struct Plan {
    /// The ground primitive tasks, in order.
    pub actions: Vec<GroundTask>,
    /// One decomposition tree per top-level task.
    pub trees: Vec<Tree>,
    /// Sum of the operators' costs.
    pub cost: f64,
    /// The state after the last action, when asked for.
    pub final_state: Option<Vec<Fact>>,
}

/// Why a task could not be accomplished where it was tried.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Reason {
    /// The operator's precondition did not hold.
    NotApplicable,
    /// No branch of any method applied.
    NoMethod,
    /// The depth limit was reached.
    DepthLimit,
    /// The task recurs, with the same arguments and in the same state, below itself.
    Loop,
    /// Every task was accomplished, but the problem's goal does not hold at the end.
    GoalNotReached,
}

/// The deepest point the search reached without a plan.
#[derive(Clone, Debug)]
pub struct Failure {
    /// Which top-level task (in the order tried) it was decomposing.
    pub top_level: GroundTask,
    /// The task that could not be accomplished there.
    pub task: GroundTask,
    /// How many actions were planned before it.
    pub actions: usize,
    /// Why.
    pub reason: Reason,
}

/// The result of planning.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// How it ended.
    pub status: Status,
    /// Plans found, in the order found.
    pub plans: Vec<Plan>,
    /// The deepest failure, when no plan was found.
    pub failure: Option<Failure>,
    /// Wall time spent.
    pub elapsed: Duration,
    /// What the search did.
    pub stats: Stats,
}

/// What a search did (`htnc plan --stats`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Steps forward: actions applied and compound tasks reduced.
    pub nodes_expanded: u64,
    /// Steps taken back.
    pub backtracks: u64,
    /// Reductions pruned by the loop check.
    pub loops_pruned: u64,
}

impl Stats {
    fn add(self, o: Stats) -> Stats {
        Stats {
            nodes_expanded: self.nodes_expanded + o.nodes_expanded,
            backtracks: self.backtracks + o.backtracks,
            loops_pruned: self.loops_pruned + o.loops_pruned,
        }
    }
}

/// Why planning could not run to an answer.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum PlanError {
    /// A condition or hook failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Eval(#[from] EvalError),
}

/// Decompositions nested deeper than this end the search of that branch with `DepthLimit`
/// (reported), so that a recursion that only deepens stops; `Options::max_depth` can lower it.
pub const MAX_DEPTH: u32 = 100_000;

/// Plans a task network from a state.
pub fn plan(domain: &Domain, init: State, tasks: &Network, options: &Options) -> Result<Outcome, PlanError> {
    let started = Instant::now();
    let eval_state = State::new(domain);
    let eval = Evaluator::new(domain, &eval_state);
    let roots = reductions::ground_all(&eval, &Env::new(), 0, tasks.tasks())?;
    let deadline = Deadline::after(started, options.timeout);
    run(domain, init, roots, tasks, None, options, deadline, started)
}

/// Searches, and for `SubtreeFirst` searches contiguously first, then interleaved (without
/// repeating the plans found).
#[allow(clippy::too_many_arguments)]
fn run(
    domain: &Domain,
    init: State,
    roots: Vec<GroundTask>,
    network: &Network,
    goal: Option<&crate::ir::Clause>,
    options: &Options,
    deadline: Deadline,
    started: Instant,
) -> Result<Outcome, PlanError> {
    let two_phases = options.ordering.unwrap_or_else(|| Ordering::of(domain)) == Ordering::SubtreeFirst;
    // Only the two-phase search needs the start again.
    let again = two_phases.then(|| (init.clone(), roots.clone()));
    let mut search = search::Search::new(domain, init, roots, network, goal, options, deadline);
    let halted = search.run().err();
    let first = finish(search, halted, started)?;
    let Some((init, roots)) = again else { return Ok(first) };
    if first.plans.len() >= options.plans || first.status == Status::TimedOut {
        return Ok(first);
    }
    let interleaved = Options { ordering: Some(Ordering::Interleaved), ..options.clone() };
    let mut search = search::Search::new(domain, init, roots, network, goal, &interleaved, deadline);
    search.plans = first.plans.clone();
    let halted = search.run().err();
    let second = finish(search, halted, started)?;
    let stats = first.stats.add(second.stats);
    Ok(if second.plans.is_empty() && first.failure.is_some() {
        Outcome { elapsed: second.elapsed, stats, ..first }
    } else {
        Outcome { stats, ..second }
    })
}

/// Plans a problem: its network from its initial state, so that its goal holds at the end.
/// When the network has parameters (HDDL's `:htn :parameters`), each satisfier of their
/// bindings in the initial state is tried in turn until one has a plan.
pub fn plan_problem(domain: &Domain, problem: &Problem, options: &Options) -> Result<Outcome, PlanError> {
    let started = Instant::now();
    let deadline = Deadline::after(started, options.timeout);
    let init = State::from_facts(domain, &problem.facts);
    let goal = problem.goal.as_ref();
    let Some(bindings) = &problem.bindings else {
        let eval = Evaluator::new(domain, &init);
        let roots = reductions::ground_all(&eval, &Env::new(), 0, problem.tasks.tasks())?;
        return run(domain, init, roots, &problem.tasks, goal, options, deadline, started);
    };
    let eval = Evaluator::new(domain, &init);
    let mut env = Env::new();
    let base = env.push_frame(bindings.vars.len());
    let mut last: Option<Outcome> = None;
    let mut stats = Stats::default();
    let mut error = None;
    let flow = eval.satisfy(&mut env, &bindings.cond, base, &mut |env| {
        let roots = match reductions::ground_all(&eval, env, base, problem.tasks.tasks()) {
            Ok(r) => r,
            Err(e) => return crate::logic::Stop::fail(e),
        };
        match run(domain, init.clone(), roots, &problem.tasks, goal, options, deadline, started) {
            Ok(mut outcome) => {
                let done = matches!(outcome.status, Status::Found | Status::TimedOut);
                stats = stats.add(outcome.stats);
                outcome.stats = stats;
                last = Some(outcome);
                if done {
                    std::ops::ControlFlow::Break(crate::logic::Stop::Done)
                } else {
                    std::ops::ControlFlow::Continue(())
                }
            }
            Err(e) => {
                error = Some(e);
                std::ops::ControlFlow::Break(crate::logic::Stop::Done)
            }
        }
    });
    if let std::ops::ControlFlow::Break(crate::logic::Stop::Error(e)) = flow {
        return Err((*e).into());
    }
    if let Some(e) = error {
        return Err(e);
    }
    Ok(last.unwrap_or(Outcome {
        status: Status::NoPlan,
        plans: Vec::new(),
        failure: None,
        elapsed: started.elapsed(),
        stats,
    }))
}

fn finish(
    mut search: search::Search<'_>,
    halted: Option<search::Halt>,
    started: Instant,
) -> Result<Outcome, PlanError> {
    let status = match halted {
        Some(search::Halt::Error(e)) => return Err(e.into()),
        Some(search::Halt::TimedOut) => Status::TimedOut,
        _ if !search.plans.is_empty() => Status::Found,
        _ if search.depth_cut => Status::DepthLimit,
        _ => Status::NoPlan,
    };
    let failure = if search.plans.is_empty() { search.failure.take() } else { None };
    let stats = search.stats;
    Ok(Outcome { status, plans: std::mem::take(&mut search.plans), failure, elapsed: started.elapsed(), stats })
}
