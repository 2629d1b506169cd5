//! The depth-first search, with an explicit stack of choice points instead of recursion, so a
//! plan of any length and a decomposition of any depth (up to the depth limit) run on any
//! thread.
//!
//! Going forward, the search takes the next task of the agenda and either *applies an action
//! and continues* or *refines a compound task and continues*; each step that can be taken back
//! pushes a frame. Backtracking pops frames, undoing each step, until a frame has an
//! alternative left: another task to work on first, or another reduction of a compound task.

use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;
use smallvec::SmallVec;

use super::agenda::{Agenda, Kind, Mark, ROOT};
use super::reductions::{Reduction, reductions};
use super::{Failure, Options, Ordering, Plan, Reason};
use crate::deadline::Deadline;
use crate::ir::{Clause, Domain, GroundTask, Network, OperatorId, TaskId, TaskKind};
use crate::logic::{self, Env, EvalError, SatisfierOrder, State, Undo};
use crate::tree::{Intention, Tree};

/// A step that can be taken back.
enum Frame<'d> {
    /// Several tasks could be worked on next; `next` is the one to try after the current,
    /// `blocked` how many tasks waited for an action when the choice was made.
    Pick { candidates: SmallVec<[u32; 4]>, next: usize, blocked: usize },
    /// An action applied, and the tasks that waited for it.
    Apply { slot: u32, undo: Undo, mark: Mark, cost: f64, blocked: Vec<u32> },
    /// A compound task reduced by `reductions[next - 1]`.
    Refine { slot: u32, reductions: Vec<Reduction<'d>>, next: usize, mark: Mark },
}

/// Why the search stopped before exhausting its space.
pub enum Halt {
    /// Enough plans were found.
    Enough,
    /// The deadline passed.
    TimedOut,
    /// A condition could not be evaluated.
    Error(EvalError),
}

/// The state of one search.
pub struct Search<'d> {
    domain: &'d Domain,
    goal: Option<&'d Clause>,
    state: State,
    env: Env,
    agenda: Agenda<'d>,
    frames: Vec<Frame<'d>>,
    actions: Vec<GroundTask>,
    cost: f64,
    options: &'d Options,
    ordering: Ordering,
    order: SatisfierOrder,
    max_depth: u32,
    rng: Option<ChaCha8Rng>,
    /// Compound tasks that may not be reduced before the next action (see `pass_over`).
    blocked: Vec<u32>,
    /// Whether a task reduced in the same state as an ancestor of its own is pruned.
    loop_check: bool,
    /// What the search did.
    pub stats: super::Stats,
    deadline: Deadline,
    steps: u64,
    /// Plans found, in order.
    pub plans: Vec<Plan>,
    /// Whether the depth limit cut off part of the search.
    pub depth_cut: bool,
    /// The deepest failure (the one after the most planned actions).
    pub failure: Option<Failure>,
}

/// What one forward step did.
enum Step {
    /// The plan grew by a step.
    Extended,
    /// This way has no plan: backtrack.
    Failed,
}

impl<'d> Search<'d> {
    /// A search from `state` for the ground `roots` of `network`, reaching `goal` if given.
    pub fn new(
        domain: &'d Domain,
        mut state: State,
        roots: Vec<GroundTask>,
        network: &'d Network,
        goal: Option<&'d Clause>,
        options: &'d Options,
        deadline: Deadline,
    ) -> Self {
        // Every precondition and axiom of the search is evaluated in this state.
        state.index_arguments(domain);
        let root = GroundTask { task: TaskId(u32::MAX), args: Box::new([]) };
        let ordering = match options.ordering.unwrap_or_else(|| Ordering::of(domain)) {
            // The caller runs the two searches; this one is the contiguous.
            Ordering::SubtreeFirst => Ordering::Contiguous,
            o => o,
        };
        let agenda = Agenda::new(root, roots, network, ordering);
        Search {
            domain,
            goal,
            state,
            env: Env::new(),
            agenda,
            frames: Vec::new(),
            actions: Vec::new(),
            cost: 0.0,
            options,
            ordering,
            order: options.satisfiers.unwrap_or_else(|| SatisfierOrder::of(domain)),
            max_depth: options.max_depth.map_or(super::MAX_DEPTH, |d| d.min(super::MAX_DEPTH as usize) as u32),
            rng: options.random.map(rand::SeedableRng::seed_from_u64),
            blocked: Vec::new(),
            loop_check: options.loop_check.unwrap_or(domain.language == crate::source::Language::Hddl),
            stats: super::Stats::default(),
            deadline,
            steps: 0,
            plans: Vec::new(),
            depth_cut: false,
            failure: None,
        }
    }

    /// Searches until enough plans are found, the space is exhausted (`Ok`), or it halts.
    pub fn run(&mut self) -> Result<(), Halt> {
        let mut forward = true;
        loop {
            self.steps += 1;
            if self.steps.is_multiple_of(256) && self.deadline.passed() {
                return Err(Halt::TimedOut);
            }
            if forward {
                if self.agenda.is_done() {
                    if !self.goal_holds()? {
                        forward = false;
                        continue;
                    }
                    self.record();
                    if self.plans.len() >= self.options.plans {
                        return Err(Halt::Enough);
                    }
                    forward = false;
                    continue;
                }
                forward = matches!(self.next_task()?, Step::Extended);
                self.stats.nodes_expanded += u64::from(forward);
            } else if self.retry()? {
                self.stats.nodes_expanded += 1;
                forward = true;
            } else {
                return Ok(());
            }
        }
    }

    /// Chooses the task to work on (remembering the others) and works on it.
    fn next_task(&mut self) -> Result<Step, Halt> {
        let mut candidates = self.agenda.candidates();
        candidates.retain(|c| !self.blocked.contains(c));
        let Some(&first) = candidates.first() else { return Ok(Step::Failed) };
        if candidates.len() == 1 {
            return self.work(first);
        }
        if let Some(rng) = &mut self.rng {
            candidates.shuffle(rng);
        }
        let first = candidates[0];
        let blocked = self.blocked.len();
        self.frames.push(Frame::Pick { candidates, next: 1, blocked });
        self.work(first)
    }

    /// Working on the `k`-th candidate: a compound task reduced after passing over earlier
    /// compound candidates makes those wait for the next action. Reducing two compound tasks
    /// in either order, with no action between, gives the same plans (reductions change no
    /// state), so only the order that reduces the earlier candidate first is searched.
    fn pass_over(&mut self, candidates: &[u32], k: usize) {
        if self.ordering == Ordering::Contiguous || !self.is_compound(candidates[k]) {
            return;
        }
        let skipped: SmallVec<[u32; 4]> = candidates[..k].iter().copied().filter(|&c| self.is_compound(c)).collect();
        self.blocked.extend(skipped);
    }

    fn is_compound(&self, slot: u32) -> bool {
        let task = self.agenda.nodes[slot as usize].task.task;
        matches!(self.domain.tasks[task.index()].kind, TaskKind::Compound(_))
    }

    /// Applies or refines one pending task.
    fn work(&mut self, slot: u32) -> Result<Step, Halt> {
        self.agenda.nodes[slot as usize].started = self.steps;
        let task = self.agenda.nodes[slot as usize].task.task;
        match self.domain.tasks[task.index()].kind {
            TaskKind::Primitive(op) => self.apply(slot, op),
            TaskKind::Compound(_) => self.refine(slot),
        }
    }

    /// Applies an action and continues.
    fn apply(&mut self, slot: u32, op: OperatorId) -> Result<Step, Halt> {
        let node = &self.agenda.nodes[slot as usize];
        let eval = logic::Evaluator::in_order(self.domain, &self.state, self.order);
        let effects = match logic::effects_in(&eval, op, &node.task.args) {
            Ok(Some(e)) => e,
            Ok(None) => {
                self.fail(slot, Reason::NotApplicable);
                return Ok(Step::Failed);
            }
            Err(e) => return Err(Halt::Error(e)),
        };
        let undo = self.state.apply(&effects);
        let mark = self.agenda.mark();
        self.agenda.nodes[slot as usize].kind = Kind::Action { at: self.actions.len() as u32 };
        self.actions.push(self.agenda.nodes[slot as usize].task.clone());
        self.cost += effects.cost;
        self.agenda.finish_action(slot);
        let blocked = std::mem::take(&mut self.blocked);
        self.frames.push(Frame::Apply { slot, undo, mark, cost: effects.cost, blocked });
        Ok(Step::Extended)
    }

    /// Refines a compound task by its first reduction, keeping the others for backtracking.
    fn refine(&mut self, slot: u32) -> Result<Step, Halt> {
        if self.agenda.nodes[slot as usize].depth >= self.max_depth {
            self.depth_cut = true;
            self.fail(slot, Reason::DepthLimit);
            return Ok(Step::Failed);
        }
        if self.loop_check && self.repeats_an_ancestor(slot) {
            self.stats.loops_pruned += 1;
            self.fail(slot, Reason::Loop);
            return Ok(Step::Failed);
        }
        let task = &self.agenda.nodes[slot as usize].task;
        let eval = logic::Evaluator::in_order(self.domain, &self.state, self.order);
        let found = reductions(self.domain, &eval, &mut self.env, task);
        let mut found = found.map_err(Halt::Error)?;
        if found.is_empty() {
            self.fail(slot, Reason::NoMethod);
            return Ok(Step::Failed);
        }
        if let Some(rng) = &mut self.rng {
            found.shuffle(rng);
        }
        if let Some(prefer) = &self.options.prefer {
            let task = &self.agenda.nodes[slot as usize].task;
            // Stable: among equally preferred reductions the order stays.
            found.sort_by_cached_key(|r| std::cmp::Reverse(prefer(task, &r.children)));
        }
        let mark = self.agenda.mark();
        self.reduce(slot, &mut found[0]);
        self.frames.push(Frame::Refine { slot, reductions: found, next: 1, mark });
        Ok(Step::Extended)
    }

    /// Whether an ancestor of `slot` is the same task reduced in the same state: a cycle,
    /// whose plans (if any) the ancestor's other reductions reach without it.
    fn repeats_an_ancestor(&self, slot: u32) -> bool {
        let nodes = &self.agenda.nodes;
        let (task, state) = (&nodes[slot as usize].task, self.state.hash());
        let mut up = nodes[slot as usize].parent;
        while up != ROOT {
            let n = &nodes[up as usize];
            if matches!(n.kind, Kind::Compound { state: s, .. } if s == state) && n.task == *task {
                return true;
            }
            up = n.parent;
        }
        false
    }

    /// Reduces `slot` by `r` (whose children move into the agenda).
    fn reduce(&mut self, slot: u32, r: &mut Reduction<'d>) {
        let at = self.actions.len() as u32;
        let state = self.state.hash();
        self.agenda.nodes[slot as usize].kind = Kind::Compound { method: r.method, branch: r.branch, at, state };
        self.agenda.expand(slot, std::mem::take(&mut r.children), r.network, self.steps);
    }

    /// Backtracks to the most recent alternative and takes it; false when none is left.
    fn retry(&mut self) -> Result<bool, Halt> {
        while let Some(frame) = self.frames.pop() {
            self.stats.backtracks += 1;
            match frame {
                Frame::Apply { slot, undo, mark, cost, blocked } => {
                    self.blocked = blocked;
                    self.agenda.unfinish(mark);
                    self.agenda.nodes[slot as usize].kind = Kind::Pending;
                    self.actions.pop();
                    self.cost -= cost;
                    self.state.undo(undo);
                }
                Frame::Refine { slot, mut reductions, next, mark } => {
                    self.agenda.unexpand(slot, mark);
                    if let Some(r) = reductions.get_mut(next) {
                        self.reduce(slot, r);
                        self.frames.push(Frame::Refine { slot, reductions, next: next + 1, mark });
                        return Ok(true);
                    }
                    self.agenda.nodes[slot as usize].kind = Kind::Pending;
                }
                Frame::Pick { candidates, next, blocked } => {
                    self.blocked.truncate(blocked);
                    if let Some(&slot) = candidates.get(next) {
                        self.pass_over(&candidates, next);
                        // The choice stays below whatever working on this task pushes.
                        self.frames.push(Frame::Pick { candidates, next: next + 1, blocked });
                        if matches!(self.work(slot)?, Step::Extended) {
                            return Ok(true);
                        }
                    }
                }
            }
        }
        Ok(false)
    }

    /// Whether the problem's goal (if any) holds in the current state; when it does not, that
    /// is the failure to report if it is the deepest.
    fn goal_holds(&mut self) -> Result<bool, Halt> {
        let Some(goal) = self.goal else { return Ok(true) };
        let eval = logic::Evaluator::in_order(self.domain, &self.state, self.order);
        let base = self.env.push_frame(goal.vars.len());
        let holds = eval.holds(&mut self.env, &goal.cond, base);
        self.env.pop_frame(base);
        let holds = holds.map_err(Halt::Error)?;
        if !holds {
            let last = self.agenda.nodes[ROOT as usize].children.clone().last();
            if let Some(slot) = last {
                self.fail(slot, Reason::GoalNotReached);
            }
        }
        Ok(holds)
    }

    fn fail(&mut self, slot: u32, reason: Reason) {
        if self.failure.as_ref().is_some_and(|f| self.actions.len() <= f.actions) {
            return;
        }
        let mut top = slot;
        while self.agenda.nodes[top as usize].parent != ROOT {
            top = self.agenda.nodes[top as usize].parent;
        }
        let nodes = &self.agenda.nodes;
        self.failure = Some(Failure {
            top_level: nodes[top as usize].task.clone(),
            task: nodes[slot as usize].task.clone(),
            actions: self.actions.len(),
            reason,
        });
    }

    /// Records the plan just completed, unless an earlier one had the same actions and tree
    /// (the same reductions made in another order, or before another action).
    fn record(&mut self) {
        let roots = self.children_in_order(ROOT);
        let mut trees: Vec<Tree> = roots.into_iter().map(|r| self.tree(r)).collect();
        trees.sort_by_key(Tree::start);
        if self.plans.iter().any(|p| p.actions == self.actions && p.trees == trees) {
            return;
        }
        let final_state = self.options.final_state.then(|| self.state.facts(self.domain));
        self.plans.push(Plan { actions: self.actions.clone(), trees, cost: self.cost, final_state });
    }

    /// A node's children in the order they were worked on.
    fn children_in_order(&self, slot: u32) -> Vec<u32> {
        let mut children: Vec<u32> = self.agenda.nodes[slot as usize].children.clone().collect();
        children.sort_by_key(|&c| self.agenda.nodes[c as usize].started);
        children
    }

    /// The finished subtree at `slot`, built without recursion (trees may be as deep as the
    /// plan is long).
    fn tree(&self, slot: u32) -> Tree {
        let known = |t: &GroundTask| Intention { task: t.task, args: t.args.iter().cloned().map(Some).collect() };
        // Post-order: a node's tree is built once its children's are.
        let mut stack: Vec<(u32, bool)> = vec![(slot, false)];
        let mut built: Vec<Tree> = Vec::new();
        while let Some((s, expanded)) = stack.pop() {
            let node = &self.agenda.nodes[s as usize];
            match node.kind {
                Kind::Action { at } => built.push(Tree::Action { task: known(&node.task), at }),
                Kind::Compound { .. } if !expanded => {
                    stack.push((s, true));
                    stack.extend(self.children_in_order(s).into_iter().rev().map(|c| (c, false)));
                }
                Kind::Compound { method, branch, at, .. } => {
                    let n = node.children.len();
                    let mut children: Vec<Tree> = built.split_off(built.len() - n);
                    // Execution order: by first action; an empty child where it was reduced.
                    children.sort_by_key(Tree::start);
                    // Children are in execution order, so with interleaving the first to
                    // start need not hold the first action; empty children hold none.
                    let covering = children.iter().filter(|c| c.end() > c.start());
                    let start = covering.clone().map(Tree::start).min().unwrap_or(at);
                    let end = covering.map(Tree::end).max().unwrap_or(at);
                    let branch = self.domain.branch_label(method, branch);
                    built.push(Tree::Task { task: known(&node.task), branch, start, end, children });
                }
                Kind::Pending => {}
            }
        }
        built.pop().unwrap_or(Tree::Action { task: known(&self.agenda.nodes[slot as usize].task), at: 0 })
    }
}
