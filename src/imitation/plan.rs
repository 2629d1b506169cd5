//! Step C of imitation: the chosen cover's intentions with the scene's objects substituted,
//! planned in the scene, preferring what the demonstration did.
//!
//! Two rules of embodiment, both stated in the README: where the robot could do a step as the
//! demonstrator did (the same method, the same arm), that reduction is tried first; and a
//! top-level *action* of the cover (one that nothing causes, so nothing chooses its arm) may be
//! done by any agent of the profile, the demonstrated one first.

use std::collections::HashSet;
use std::sync::Arc;

use super::matching::{Matching, match_scenes};
use super::profile::Profile;
use super::scene::Scene;
use super::{Chosen, ImitationError, choose_cover, demo_objects, intention_text};
use crate::explain::Observations;
use crate::ir::{Cond, Domain, GroundTask, Network, OperatorId, Symbol, TaskKind, TaskTemplate, Term, Value};
use crate::logic::State;
use crate::pipeline::CompiledDomain;
use crate::planner::{self, Outcome};
use crate::source::Span;
use crate::tree::{Intention, Tree};

/// What imitating a demonstration in a scene produced.
#[derive(Clone, Debug)]
pub struct Imitation {
    /// Demo objects matched to scene objects.
    pub matching: Matching,
    /// The chosen cover of the demonstration.
    pub chosen: Chosen,
    /// Its intentions with the scene's objects substituted: the task network planned.
    pub intentions: Vec<Intention>,
    /// The planner's outcome (at most one plan).
    pub outcome: Outcome,
}

/// Whether a symbol names an object of the demonstration (in its states or its scene).
fn is_demo_object(s: Symbol, objects: &HashSet<Symbol>, demo: &Scene) -> bool {
    objects.contains(&s) || demo.object(&s.as_str()).is_some()
}

/// Replaces matched demo objects in each intention; a demo object without counterpart fails.
pub fn substitute(
    d: &CompiledDomain,
    intentions: &[Intention],
    objects: &HashSet<Symbol>,
    demo: &Scene,
    matching: &Matching,
) -> Result<Vec<Intention>, ImitationError> {
    intentions
        .iter()
        .map(|i| {
            let args = i
                .args
                .iter()
                .map(|a| match a {
                    Some(Value::Sym(s)) if is_demo_object(*s, objects, demo) => {
                        match matching.pairs.get(&*s.as_str()) {
                            Some(to) => Ok(Some(Value::sym(to))),
                            None => Err(ImitationError::MissingCounterpart {
                                object: s.to_string(),
                                kind: demo.object(&s.as_str()).map_or("unknown".to_string(), |o| o.kind.clone()),
                                intention: intention_text(d, i),
                            }),
                        }
                    }
                    Some(v) => Ok(Some(v.clone())),
                    None => Err(ImitationError::UnknownArgument { intention: intention_text(d, i) }),
                })
                .collect::<Result<_, _>>()?;
            Ok(Intention { task: i.task, args })
        })
        .collect()
}

/// The task network of intentions, in order; every argument must be known.
pub fn network(d: &CompiledDomain, intentions: &[Intention]) -> Result<Network, ImitationError> {
    let tasks = intentions
        .iter()
        .map(|i| {
            let args = i.args.iter().map(|a| a.clone().map(Term::Const)).collect::<Option<_>>();
            let args = args.ok_or_else(|| ImitationError::UnknownArgument { intention: intention_text(d, i) })?;
            Ok(TaskTemplate { task: i.task, args, span: Span::new(0, 0) })
        })
        .collect::<Result<_, ImitationError>>()?;
    Ok(Network::sequence(tasks))
}

/// Every symbol the domain writes as a constant (in any condition, effect, head or subtask).
pub fn constants(domain: &Domain) -> HashSet<Symbol> {
    let mut out = HashSet::new();
    let mut term = |t: &Term| {
        if let Term::Const(Value::Sym(s)) = t {
            out.insert(*s);
        }
    };
    domain.visit_terms(&mut term);
    out
}

/// A demonstrated step: a compound task and the children it had, objects substituted.
struct Shown {
    task: GroundTask,
    children: Vec<GroundTask>,
}

/// Whether two argument lists agree where it matters for preferring a reduction: symbols and
/// numbers equal, other values (poses, lists) free.
fn agrees(a: &[Value], b: &[Value]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| match (x, y) {
            (Value::Sym(_) | Value::Int(_) | Value::Float(_), _)
            | (_, Value::Sym(_) | Value::Int(_) | Value::Float(_)) => x == y,
            _ => true,
        })
}

/// The demonstration's compound steps with the scene's objects, for the planner's preference.
fn shown(trees: &[Tree], rename: &dyn Fn(&Value) -> Value) -> Vec<Shown> {
    let ground = |i: &Intention| GroundTask {
        task: i.task,
        args: i.args.iter().map(|a| a.as_ref().map_or(Value::Bool(false), rename)).collect(),
    };
    let mut out = Vec::new();
    let mut stack: Vec<&Tree> = trees.iter().collect();
    while let Some(t) = stack.pop() {
        if let Tree::Task { task, children, .. } = t {
            let kids = children
                .iter()
                .map(|c| match c {
                    Tree::Action { task, .. } | Tree::Task { task, .. } => ground(task),
                })
                .collect();
            out.push(Shown { task: ground(task), children: kids });
            stack.extend(children);
        }
    }
    out
}

/// The planner's preference: how many children of a reduction agree with a demonstrated
/// reduction of the same task.
fn preference(shown: Vec<Shown>) -> planner::Preference {
    Arc::new(move |task: &GroundTask, children: &[GroundTask]| {
        shown
            .iter()
            .filter(|s| {
                s.task.task == task.task && agrees(&s.task.args, &task.args) && s.children.len() == children.len()
            })
            .map(|s| {
                s.children.iter().zip(children).filter(|(a, b)| a.task == b.task && agrees(&a.args, &b.args)).count()
            })
            .max()
            .unwrap_or(0)
    })
}

/// The positions of an operator's parameters that name an agent: those its precondition uses
/// as the agent of the profile's holding or reach predicate.
fn agent_positions(domain: &Domain, op: OperatorId, profile: &Profile) -> Vec<usize> {
    let op = &domain.operators[op.index()];
    let preds: Vec<Symbol> = [&profile.agents.holding, &profile.agents.reach]
        .into_iter()
        .map(|p| Symbol::intern(&crate::source::canonical(p)))
        .collect();
    let mut agents = Vec::new();
    let mut stack = vec![&op.pre];
    while let Some(c) = stack.pop() {
        match c {
            Cond::And(items) | Cond::Or(items) => stack.extend(items.iter()),
            Cond::Atom(a) if preds.contains(&domain.predicates[a.pred.index()].name) => {
                if let Some(Term::Var(v)) = a.args.first() {
                    agents.push(*v);
                }
            }
            _ => {}
        }
    }
    op.head
        .iter()
        .enumerate()
        .filter(|(_, t)| matches!(t, Term::Var(v) if agents.contains(v)))
        .map(|(j, _)| j)
        .collect()
}

/// The intentions to try, in order: as demonstrated first, then, for each top-level action's
/// agent, every other agent in its place (an odometer over those positions).
fn variants(d: &CompiledDomain, intentions: &[Intention], profile: &Profile) -> Vec<Vec<Intention>> {
    let agents = profile.agents.values();
    let slots: Vec<(usize, usize)> = intentions
        .iter()
        .enumerate()
        .filter_map(|(k, i)| match d.domain.tasks[i.task.index()].kind {
            TaskKind::Primitive(op) => Some((k, agent_positions(&d.domain, op, profile))),
            TaskKind::Compound(_) => None,
        })
        .flat_map(|(k, positions)| positions.into_iter().map(move |j| (k, j)))
        .filter(|&(k, j)| intentions[k].args[j].as_ref().is_some_and(|v| agents.contains(v)))
        .collect();
    let agents = &agents;
    let choices: Vec<Vec<Value>> = slots
        .iter()
        .map(|&(k, j)| {
            let shown = intentions[k].args[j].clone().unwrap_or(Value::Bool(false));
            std::iter::once(shown.clone()).chain(agents.iter().filter(|a| **a != shown).cloned()).collect()
        })
        .collect();
    let mut out = Vec::new();
    let mut digits = vec![0usize; slots.len()];
    loop {
        let mut v = intentions.to_vec();
        for ((&(k, j), c), &n) in slots.iter().zip(&choices).zip(&digits) {
            v[k].args[j] = Some(c[n].clone());
        }
        out.push(v);
        // The next combination; done when every position has wrapped.
        let Some(p) = (0..digits.len()).rev().find(|&p| digits[p] + 1 < choices[p].len()) else { break };
        digits[p] += 1;
        digits[p + 1..].iter_mut().for_each(|x| *x = 0);
    }
    out
}

/// Explains `obs`, matches `demo` to `scene`, and plans the chosen cover's intentions in `scene`,
/// preferring the demonstrated way.
pub fn imitate(
    d: &CompiledDomain,
    obs: &Observations,
    demo: &Scene,
    scene: &Scene,
    profile: &Profile,
    options: &planner::Options,
) -> Result<Imitation, ImitationError> {
    let chosen = choose_cover(d, obs, options.timeout)?;
    let objects = demo_objects(d, obs, profile);
    let named: HashSet<String> = chosen
        .intentions
        .iter()
        .flat_map(|i| i.args.iter().flatten())
        .filter_map(|a| match a {
            Value::Sym(s) if is_demo_object(*s, &objects, demo) => Some(s.to_string()),
            _ => None,
        })
        .collect();
    let constants: HashSet<String> = constants(&d.domain).into_iter().map(|s| s.to_string()).collect();
    let matching = match_scenes(demo, scene, &named, &constants);
    let intentions = substitute(d, &chosen.intentions, &objects, demo, &matching)?;
    let rename = |v: &Value| match v {
        Value::Sym(s) => matching.pairs.get(&*s.as_str()).map_or_else(|| v.clone(), |to| Value::sym(to)),
        other => other.clone(),
    };
    let init = State::from_facts(&d.domain, &scene.facts(profile));
    let options =
        planner::Options { plans: 1, prefer: Some(preference(shown(&chosen.trees, &rename))), ..options.clone() };
    // The demonstrated variant's outcome is kept when no variant has a plan: its failure is
    // the one to report.
    let mut demonstrated: Option<(Vec<Intention>, Outcome)> = None;
    for variant in variants(d, &intentions, profile) {
        let outcome = planner::plan(&d.domain, init.clone(), &network(d, &variant)?, &options)?;
        if outcome.status == planner::Status::Found || outcome.status == planner::Status::TimedOut {
            return Ok(Imitation { matching, chosen, intentions: variant, outcome });
        }
        demonstrated.get_or_insert((variant, outcome));
    }
    let (intentions, outcome) = demonstrated.ok_or(ImitationError::NoCover)?;
    Ok(Imitation { matching, chosen, intentions, outcome })
}
