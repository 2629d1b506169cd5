//! The semantics of a structurally sound plan: the actions replayed from the initial state,
//! each decomposition an instance of its method with its precondition true where it stands,
//! the ordering constraints kept, and the goal reached.

use super::check::Forest;
use super::{Hierarchy, Violation};
use crate::ir::names::HddlNames;
use crate::ir::{Domain, GroundTask, Method, MethodId, Network, Problem, TaskKind};
use crate::logic::{self, Env, Evaluator, State, instance};

/// Checks the plan; violations go to `out`.
pub(super) fn check(
    domain: &Domain,
    problem: &Problem,
    plan: &Hierarchy,
    tasks: &[GroundTask],
    forest: &Forest,
    names: &HddlNames,
    out: &mut Vec<Violation>,
) {
    let Some(states) = replay(domain, problem, plan, tasks, out) else { return };
    let cx = Cx { domain, plan, tasks, forest, names, states: &states, spans: spans(forest, plan.lines.len()) };
    cx.hierarchy(problem, out);
    if let Some(goal) = &problem.goal {
        let last = &states[states.len() - 1];
        let eval = Evaluator::new(domain, last);
        let mut env = Env::new();
        let base = env.push_frame(goal.vars.len());
        match eval.holds(&mut env, &goal.cond, base) {
            Ok(true) => {}
            Ok(false) => {
                out.push(Violation { line: plan.start, message: "the goal does not hold after the last action".into() })
            }
            Err(e) => out.push(Violation { line: plan.start, message: format!("the goal cannot be evaluated: {e}") }),
        }
    }
}

/// The state before each action and after the last; `None` (with the violation) when an action
/// does not apply.
fn replay(
    domain: &Domain,
    problem: &Problem,
    plan: &Hierarchy,
    tasks: &[GroundTask],
    out: &mut Vec<Violation>,
) -> Option<Vec<State>> {
    let mut state = State::from_facts(domain, &problem.facts);
    let mut states = Vec::with_capacity(plan.actions.len() + 1);
    for (k, &a) in plan.actions.iter().enumerate() {
        let task = &tasks[a];
        let TaskKind::Primitive(op) = domain.tasks[task.task.index()].kind else { return None };
        let line = plan.lines[a].line;
        match logic::effects(domain, &state, op, &task.args) {
            Ok(Some(effects)) => {
                states.push(state.clone());
                state.apply(&effects);
            }
            Ok(None) => {
                let why = logic::failing_literal(domain, &state, op, &task.args).unwrap_or_default();
                let message =
                    format!("action {k} (task {}) is not applicable: `{why}` does not hold", plan.lines[a].id);
                out.push(Violation { line, message });
                return None;
            }
            Err(e) => {
                out.push(Violation { line, message: format!("action {k} cannot be evaluated: {e}") });
                return None;
            }
        }
    }
    states.push(state);
    Some(states)
}

/// Per line, the first and last action positions of its subtree (`None`: empty).
fn spans(forest: &Forest, n: usize) -> Vec<Option<(usize, usize)>> {
    let mut spans: Vec<Option<(usize, usize)>> = forest.position.iter().map(|p| p.map(|k| (k, k))).collect();
    // Post-order without recursion: a line's span once its children's are known.
    let mut order = Vec::with_capacity(n);
    let mut stack: Vec<usize> = forest.roots.clone();
    while let Some(i) = stack.pop() {
        order.push(i);
        stack.extend(&forest.children[i]);
    }
    for &i in order.iter().rev() {
        for &c in &forest.children[i] {
            spans[i] = match (spans[i], spans[c]) {
                (Some((a, b)), Some((x, y))) => Some((a.min(x), b.max(y))),
                (s, None) | (None, s) => s,
            };
        }
    }
    spans
}

struct Cx<'a> {
    domain: &'a Domain,
    plan: &'a Hierarchy,
    tasks: &'a [GroundTask],
    forest: &'a Forest,
    names: &'a HddlNames,
    states: &'a [State],
    spans: Vec<Option<(usize, usize)>>,
}

/// The states where a task's method precondition may be evaluated: from `lo` (after every
/// action that must precede it) to `hi` (its first action, or the first action that must
/// follow it).
#[derive(Clone, Copy)]
struct Window {
    lo: usize,
    hi: usize,
}

impl Cx<'_> {
    /// Walks the trees from the problem's network down, checking each decomposition.
    fn hierarchy(&self, problem: &Problem, out: &mut Vec<Violation>) {
        let roots: Vec<&GroundTask> = self.forest.roots.iter().map(|&r| &self.tasks[r]).collect();
        let (vars, cond) = match &problem.bindings {
            Some(b) => (b.vars.len(), Some(&b.cond)),
            None => (0, None),
        };
        let template = instance::Template { vars, head: &[], args: &[], subtasks: &problem.tasks };
        let root_line = self.plan.roots.as_ref().map_or(self.plan.start, |(_, l)| *l);
        let eval = Evaluator::new(self.domain, &self.states[0]);
        let Some((order, mut env)) = self.instance(template, &roots, false, &eval) else {
            let message = "the root tasks are not the tasks of the problem's network".to_string();
            out.push(Violation { line: root_line, message });
            return;
        };
        if let Some(cond) = cond
            && !eval.holds(&mut env, cond, 0).unwrap_or(false)
        {
            out.push(Violation {
                line: root_line,
                message: "the problem's parameters do not satisfy its constraints".into(),
            });
        }
        let whole = Window { lo: 0, hi: self.plan.actions.len() };
        let mut stack = self.children_windows(&problem.tasks, &self.forest.roots, &order, whole, root_line, out);
        while let Some((line, window)) = stack.pop() {
            if self.forest.position[line].is_some() {
                continue;
            }
            stack.extend(self.decomposition(line, window, out));
        }
    }

    /// Checks one decomposition; returns its children with their windows.
    fn decomposition(&self, line: usize, window: Window, out: &mut Vec<Violation>) -> Vec<(usize, Window)> {
        let l = &self.plan.lines[line];
        let Some(d) = &l.decomposition else { return Vec::new() };
        let task = &self.tasks[line];
        let children: Vec<&GroundTask> = self.forest.children[line].iter().map(|&c| &self.tasks[c]).collect();
        let name = self.names.task(task.task);
        let candidates = self.methods(task, &d.method);
        if candidates.is_empty() {
            let known: Vec<String> =
                self.all_methods(task).into_iter().map(|(m, b)| self.names.branch(m, b).to_string()).collect();
            let message = format!(
                "task {} `{name}` is decomposed with `{}`, which is not a method of `{name}` (its methods: {})",
                l.id,
                d.method,
                known.join(", ")
            );
            out.push(Violation { line: l.line, message });
            return Vec::new();
        }
        let state0 = State::new(self.domain);
        let eval = Evaluator::new(self.domain, &state0);
        let mut matched = false;
        for (m, b) in candidates {
            let method = &self.domain.methods[m.index()];
            let subtasks = &method.branches[b].subtasks;
            let template =
                instance::Template { vars: method.vars.len(), head: &method.head, args: &task.args, subtasks };
            let Some((order, env)) = self.instance(template, &children, d.in_method_order, &eval) else {
                continue;
            };
            matched = true;
            let own = match self.spans[line] {
                Some((first, _)) => Window { lo: window.lo, hi: first },
                None => window,
            };
            if !self.precondition_holds(method, task, b, env, own) {
                continue;
            }
            return self.children_windows(subtasks, &self.forest.children[line], &order, window, l.line, out);
        }
        let method = &d.method;
        let message = if matched {
            let n = self.plan.actions.len();
            let at = match self.spans[line] {
                Some((first, _)) => format!("before its first action ({first})"),
                None if window.lo >= window.hi => format!("where it stands, {}", state_text(window.lo, n)),
                None => format!("anywhere from {} to {}", state_text(window.lo, n), state_text(window.hi, n)),
            };
            format!("the precondition of method `{method}` of task {} `{name}` does not hold {at}", l.id)
        } else {
            let ids: Vec<String> =
                self.forest.children[line].iter().map(|&c| self.plan.lines[c].id.to_string()).collect();
            format!("the subtasks {} of task {} do not match the subtasks of method `{method}`", ids.join(" "), l.id)
        };
        out.push(Violation { line: l.line, message });
        Vec::new()
    }

    /// The branches of `task`'s methods named `written` (by HDDL name or label).
    fn methods(&self, task: &GroundTask, written: &str) -> Vec<(MethodId, usize)> {
        let wanted = crate::source::canonical(written);
        let strict = self.plan.strict && self.domain.language == crate::source::Language::Hddl;
        self.all_methods(task)
            .into_iter()
            .filter(|&(m, b)| {
                let hddl = self.names.branch(m, b);
                hddl == written
                    || !strict && (crate::source::canonical(hddl) == wanted || self.domain.branch_label(m, b) == wanted)
            })
            .collect()
    }

    fn all_methods(&self, task: &GroundTask) -> Vec<(MethodId, usize)> {
        let ms = self.domain.methods_of(task.task).iter();
        ms.flat_map(|&m| (0..self.domain.methods[m.index()].branches.len()).map(move |b| (m, b))).collect()
    }

    /// The subtasks' assignment (per template, the index of its child) under one binding, and
    /// that binding (frame at 0).
    fn instance(
        &self,
        template: instance::Template<'_>,
        children: &[&GroundTask],
        in_method_order: bool,
        eval: &Evaluator<'_>,
    ) -> Option<(Vec<usize>, Env)> {
        // The IPC format lists a totally ordered method's subtasks in that order; anything
        // else is matched whatever the listing (ordering is checked on the actions).
        let total = template.subtasks.total_order().filter(|_| in_method_order);
        let order: Vec<usize> = match total {
            Some(linear) if linear.len() == children.len() => {
                let mut order = vec![0; linear.len()];
                for (i, &t) in linear.iter().enumerate() {
                    order[t] = i;
                }
                order
            }
            Some(_) => return None,
            None => instance::assign(eval, template, children, false).ok()??,
        };
        let ordered: Vec<&GroundTask> = order.iter().map(|&i| children[i]).collect();
        let mut env = Env::new();
        let base = env.push_frame(template.vars);
        instance::bind(eval, &mut env, template, &ordered, base).ok()?.then_some((order, env))
    }

    /// Whether the branch's precondition (and, for SHOP's if-then-else, no earlier branch's)
    /// holds in some state of the window.
    fn precondition_holds(&self, method: &Method, task: &GroundTask, b: usize, mut env: Env, window: Window) -> bool {
        // Earlier branches are evaluated with the head's bindings only, as SHOP does.
        let head_only = |eval: &Evaluator<'_>| -> Option<Env> {
            let mut e = Env::new();
            let base = e.push_frame(method.vars.len());
            for (t, v) in method.head.iter().zip(task.args.iter()) {
                if !eval.unify_with(&mut e, t, base, v).ok()? {
                    return None;
                }
            }
            Some(e)
        };
        (window.lo..=window.hi.min(self.states.len() - 1)).any(|k| {
            let eval = Evaluator::new(self.domain, &self.states[k]);
            let earlier_fail = method.branches[..b].iter().all(|earlier| {
                head_only(&eval).is_some_and(|mut e| !eval.holds(&mut e, &earlier.pre, 0).unwrap_or(true))
            });
            earlier_fail && eval.holds(&mut env, &method.branches[b].pre, 0).unwrap_or(false)
        })
    }

    /// Checks that ordering constraints order the children's actions; returns each child with
    /// its window.
    fn children_windows(
        &self,
        network: &Network,
        lines: &[usize],
        order: &[usize],
        window: Window,
        at: usize,
        out: &mut Vec<Violation>,
    ) -> Vec<(usize, Window)> {
        let n = network.tasks().len();
        // child_of[template] = line of the child that makes it.
        let child_of: Vec<usize> = order.iter().map(|&i| lines[i]).collect();
        let after = closure(network);
        let mut windows: Vec<Window> = vec![window; n];
        for a in 0..n {
            for &b in &after[a] {
                let (sa, sb) = (self.spans[child_of[a]], self.spans[child_of[b]]);
                if let (Some((_, last_a)), Some((first_b, _))) = (sa, sb)
                    && last_a >= first_b
                {
                    let (ia, ib) = (self.plan.lines[child_of[a]].id, self.plan.lines[child_of[b]].id);
                    let message = format!(
                        "task {ia} must be done before task {ib}, but action {last_a} of {ia} comes after action {first_b} of {ib}"
                    );
                    out.push(Violation { line: at, message });
                }
                if let Some((_, last_a)) = sa {
                    windows[b].lo = windows[b].lo.max(last_a + 1);
                }
                if let Some((first_b, _)) = sb {
                    windows[a].hi = windows[a].hi.min(first_b);
                }
            }
        }
        (0..n).map(|t| (child_of[t], windows[t])).collect()
    }
}

/// The state before action `k` (after the last, at `k == n`), in words.
fn state_text(k: usize, n: usize) -> String {
    if k >= n { "at the end of the plan".to_string() } else { format!("before action {k}") }
}

/// Per task of a network, every task that must come after it (the transitive closure).
fn closure(network: &Network) -> Vec<Vec<usize>> {
    let n = network.tasks().len();
    (0..n)
        .map(|a| {
            let mut seen = vec![false; n];
            let mut stack: Vec<usize> = network.successors(a).collect();
            let mut out = Vec::new();
            while let Some(b) = stack.pop() {
                if !seen[b] {
                    seen[b] = true;
                    out.push(b);
                    stack.extend(network.successors(b));
                }
            }
            out
        })
        .collect()
}
