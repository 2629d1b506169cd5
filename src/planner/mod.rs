//! The HTN planner: SHOP2's ordered task decomposition over the decomposition table.
//!
//! Tasks are decomposed left to right in the current state. The search is two mutually
//! recursive steps: *apply an action and continue* (`action`) and *refine a compound task and
//! continue* (`refine`). There is one state, changed by applying effects and restored from an
//! undo record on backtracking; the plan's tree lives in an arena of slots that is truncated
//! on backtracking, so nothing is cloned per search step.

use std::ops::ControlFlow;
use std::time::{Duration, Instant};

pub mod corpus;

use miette::Diagnostic;
use rand::SeedableRng;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use thiserror::Error;

use crate::causes::MAX_ORDERS;
use crate::deadline::Deadline;
use crate::ir::{Domain, Fact, GroundTask, MethodId, Network, OperatorId, TaskKind, Term};
use crate::logic::{self, Env, EvalError, Evaluator, State, Stop};
use crate::tree::{Intention, Tree};

/// Options of one planning run.
#[derive(Clone, Copy, Debug)]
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
}

impl Default for Options {
    fn default() -> Self {
        Options { plans: 1, random: None, max_depth: None, timeout: None, final_state: false }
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
}

/// Why planning could not run to an answer.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum PlanError {
    /// A condition or hook failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Eval(#[from] EvalError),
}

/// Plans a task network from a state.
pub fn plan(domain: &Domain, init: State, tasks: &Network, options: &Options) -> Result<Outcome, PlanError> {
    let started = Instant::now();
    let mut search = Search {
        domain,
        state: init,
        env: Env::new(),
        arena: Vec::new(),
        actions: Vec::new(),
        cost: 0.0,
        roots: Vec::new(),
        plans: Vec::new(),
        options,
        rng: options.random.map(ChaCha8Rng::seed_from_u64),
        deadline: Deadline::after(started, options.timeout),
        ticks: 0,
        depth_cut: false,
        failure: None,
    };
    let (mut orders, _) = tasks.linearizations(MAX_ORDERS);
    if let Some(rng) = &mut search.rng {
        orders.shuffle(rng);
    }
    let mut halted = None;
    for order in orders {
        let mut roots = Vec::with_capacity(order.len());
        for t in &order {
            let task = ground(&Evaluator::new(domain, &search.state), &Env::new(), 0, &t.task, &t.args)?;
            search.arena.push(Slot::Pending { task: task.clone(), depth: 0, top_level: task });
            roots.push(search.arena.len() - 1);
        }
        search.roots = roots.clone();
        let mut agenda: Vec<usize> = roots.into_iter().rev().collect();
        let flow = search.seek(&mut agenda);
        search.arena.clear();
        if let ControlFlow::Break(h) = flow {
            halted = Some(h);
            break;
        }
    }
    let status = match halted {
        Some(Halt::Error(e)) => return Err(e.into()),
        Some(Halt::TimedOut) => Status::TimedOut,
        _ if !search.plans.is_empty() => Status::Found,
        _ if search.depth_cut => Status::DepthLimit,
        _ => Status::NoPlan,
    };
    let failure = if search.plans.is_empty() { search.failure } else { None };
    Ok(Outcome { status, plans: search.plans, failure, elapsed: started.elapsed() })
}

fn ground(
    eval: &Evaluator<'_>,
    env: &Env,
    base: usize,
    task: &crate::ir::TaskId,
    args: &[Term],
) -> Result<GroundTask, EvalError> {
    Ok(GroundTask { task: *task, args: args.iter().map(|t| eval.value(env, t, base)).collect::<Result<_, _>>()? })
}

enum Halt {
    Enough,
    TimedOut,
    Error(EvalError),
}

type Flow = ControlFlow<Halt>;

/// A node of the plan's tree under construction.
#[derive(Clone, Debug)]
enum Slot {
    Pending { task: GroundTask, depth: usize, top_level: GroundTask },
    Action { task: GroundTask, at: u32 },
    Compound { task: GroundTask, method: MethodId, branch: usize, at: u32, children: std::ops::Range<usize> },
}

struct Search<'a> {
    domain: &'a Domain,
    state: State,
    env: Env,
    arena: Vec<Slot>,
    actions: Vec<GroundTask>,
    cost: f64,
    roots: Vec<usize>,
    plans: Vec<Plan>,
    options: &'a Options,
    rng: Option<ChaCha8Rng>,
    deadline: Deadline,
    ticks: u32,
    depth_cut: bool,
    failure: Option<Failure>,
}

/// One way to refine a task: a method's branch and the ground children.
struct Reduction {
    method: MethodId,
    branch: usize,
    children: Vec<GroundTask>,
}

impl Search<'_> {
    /// Accomplishes the agenda (last element first) from the current state.
    fn seek(&mut self, agenda: &mut Vec<usize>) -> Flow {
        self.ticks += 1;
        if self.ticks % 256 == 0 && self.deadline.passed() {
            return ControlFlow::Break(Halt::TimedOut);
        }
        let Some(slot) = agenda.pop() else {
            self.record();
            return if self.plans.len() >= self.options.plans {
                ControlFlow::Break(Halt::Enough)
            } else {
                ControlFlow::Continue(())
            };
        };
        let Slot::Pending { task, depth, top_level } = self.arena[slot].clone() else {
            unreachable!("only pending slots are on the agenda")
        };
        let flow = match self.domain.tasks[task.task.index()].kind {
            TaskKind::Primitive(op) => self.action(slot, task, op, top_level, agenda),
            TaskKind::Compound(_) => self.refine(slot, task, depth, top_level, agenda),
        };
        agenda.push(slot);
        flow
    }

    /// Applies an action and continues with the rest of the agenda.
    fn action(
        &mut self,
        slot: usize,
        task: GroundTask,
        op: OperatorId,
        top_level: GroundTask,
        agenda: &mut Vec<usize>,
    ) -> Flow {
        let effects = match logic::effects(self.domain, &self.state, op, &task.args) {
            Ok(Some(e)) => e,
            Ok(None) => {
                self.fail(&top_level, &task, Reason::NotApplicable);
                return ControlFlow::Continue(());
            }
            Err(e) => return ControlFlow::Break(Halt::Error(e)),
        };
        let undo = self.state.apply(&effects);
        let at = self.actions.len() as u32;
        self.actions.push(task.clone());
        self.cost += effects.cost;
        let pending = std::mem::replace(&mut self.arena[slot], Slot::Action { task, at });
        let flow = self.seek(agenda);
        self.arena[slot] = pending;
        self.cost -= effects.cost;
        self.actions.pop();
        self.state.undo(undo);
        flow
    }

    /// Refines a compound task by each applicable reduction in turn and continues.
    fn refine(
        &mut self,
        slot: usize,
        task: GroundTask,
        depth: usize,
        top_level: GroundTask,
        agenda: &mut Vec<usize>,
    ) -> Flow {
        if self.options.max_depth.is_some_and(|d| depth >= d) {
            self.depth_cut = true;
            self.fail(&top_level, &task, Reason::DepthLimit);
            return ControlFlow::Continue(());
        }
        let mut reductions = Vec::new();
        for &m in self.domain.methods_of(task.task) {
            if let Err(e) = reductions_of(self.domain, &self.state, &mut self.env, m, &task, &mut reductions) {
                return ControlFlow::Break(Halt::Error(e));
            }
        }
        if reductions.is_empty() {
            self.fail(&top_level, &task, Reason::NoMethod);
            return ControlFlow::Continue(());
        }
        if let Some(rng) = &mut self.rng {
            reductions.shuffle(rng);
        }
        for r in reductions {
            let first = self.arena.len();
            for c in r.children {
                self.arena.push(Slot::Pending { task: c, depth: depth + 1, top_level: top_level.clone() });
            }
            let children = first..self.arena.len();
            let at = self.actions.len() as u32;
            let compound = Slot::Compound {
                task: task.clone(),
                method: r.method,
                branch: r.branch,
                at,
                children: children.clone(),
            };
            let pending = std::mem::replace(&mut self.arena[slot], compound);
            let before = agenda.len();
            agenda.extend(children.rev());
            let flow = self.seek(agenda);
            agenda.truncate(before);
            self.arena.truncate(first);
            self.arena[slot] = pending;
            flow?;
        }
        ControlFlow::Continue(())
    }

    fn fail(&mut self, top_level: &GroundTask, task: &GroundTask, reason: Reason) {
        if self.failure.as_ref().is_none_or(|f| self.actions.len() > f.actions) {
            self.failure =
                Some(Failure { top_level: top_level.clone(), task: task.clone(), actions: self.actions.len(), reason });
        }
    }

    fn record(&mut self) {
        let trees = self.roots.iter().map(|&r| self.tree(r)).collect();
        let final_state = self.options.final_state.then(|| self.state.facts(self.domain));
        self.plans.push(Plan { actions: self.actions.clone(), trees, cost: self.cost, final_state });
    }

    fn tree(&self, slot: usize) -> Tree {
        let known = |t: &GroundTask| Intention { task: t.task, args: t.args.iter().cloned().map(Some).collect() };
        match &self.arena[slot] {
            Slot::Action { task, at } => Tree::Action { task: known(task), at: *at },
            Slot::Compound { task, method, branch, at, children } => {
                let children: Vec<Tree> = children.clone().map(|c| self.tree(c)).collect();
                let span = |t: &Tree| match t {
                    Tree::Action { at, .. } => (*at, at + 1),
                    Tree::Task { start, end, .. } => (*start, *end),
                };
                let start = children.first().map_or(*at, |c| span(c).0);
                let end = children.last().map_or(*at, |c| span(c).1);
                Tree::Task {
                    task: known(task),
                    branch: self.domain.branch_label(*method, *branch),
                    start,
                    end,
                    children,
                }
            }
            Slot::Pending { .. } => unreachable!("a recorded plan has no pending task"),
        }
    }
}

/// The reductions of a task by one method: its first branch whose precondition holds (SHOP's
/// if-then-else), with every satisfier of that precondition and every order of the subtasks.
fn reductions_of(
    domain: &Domain,
    state: &State,
    env: &mut Env,
    m: MethodId,
    task: &GroundTask,
    out: &mut Vec<Reduction>,
) -> Result<(), EvalError> {
    let method = &domain.methods[m.index()];
    let eval = Evaluator::new(domain, state);
    let mark = env.mark();
    let base = env.push_frame(method.vars.len());
    let mut result = Ok(());
    let mut head_ok = true;
    for (t, v) in method.head.iter().zip(task.args.iter()) {
        match eval.unify_in_fresh_frame(env, t, base, v) {
            Ok(true) => {}
            Ok(false) => head_ok = false,
            Err(e) => result = Err(e),
        }
    }
    if head_ok && result.is_ok() {
        for (b, branch) in method.branches.iter().enumerate() {
            let (orders, _) = branch.subtasks.linearizations(MAX_ORDERS);
            let mut any = false;
            let flow = eval.satisfy(env, &branch.pre, base, &mut |env| {
                any = true;
                for order in &orders {
                    let children: Result<Vec<GroundTask>, EvalError> =
                        order.iter().map(|t| ground(&eval, env, base, &t.task, &t.args)).collect();
                    match children {
                        Ok(children) => {
                            if !out.iter().any(|r| r.method == m && r.children == children) {
                                out.push(Reduction { method: m, branch: b, children });
                            }
                        }
                        Err(e) => return Stop::fail(e),
                    }
                }
                ControlFlow::Continue(())
            });
            if let ControlFlow::Break(Stop::Error(e)) = flow {
                result = Err(*e);
                break;
            }
            if any {
                break;
            }
        }
    }
    env.undo(mark);
    env.pop_frame(base);
    result
}
