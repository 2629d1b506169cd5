//! Imitation (the paper's Fig. 1): explain a demonstration (A), match its objects to a new
//! scene (B), and plan the inferred top-level intentions there (C); and learning a skill from
//! a demonstration as a new method of the domain.

pub mod demo;
pub mod generate;
mod learn;
pub mod matching;
pub mod scene;

use std::collections::HashSet;

use miette::Diagnostic;
use thiserror::Error;

use crate::explain::{self, Count, ExplainError, Observations, Parsimony};
use crate::ir::{Network, Symbol, TaskTemplate, Term, Value};
use crate::logic::State;
use crate::pipeline::CompiledDomain;
use crate::planner::{self, Outcome, PlanError};
use crate::source::Span;
use crate::tree::{Intention, Tree};
pub use learn::{learn, skill_method};
pub use matching::{Matching, match_scenes};
pub use scene::Scene;

/// Why imitation or learning cannot go on.
#[derive(Clone, Debug, Error, Diagnostic, PartialEq)]
pub enum ImitationError {
    /// A scene file is not JSON of the scene shape.
    #[error("not a scene: {message}")]
    #[diagnostic(
        code(htnc::imitation::scene_json),
        help(
            "a scene is {{\"objects\": [{{\"id\", \"type\", \"parent\"?, \"pose\"?, \"attributes\"?}}…], \"gripping\"?, \"reach\"?, \"relations\"?}}; see the README"
        )
    )]
    SceneJson {
        /// The reader's message.
        message: String,
        /// Where the reader stopped.
        #[label("here")]
        span: Span,
    },
    /// A scene that reads but does not hang together.
    #[error("inconsistent scene: {at}: {message}")]
    #[diagnostic(code(htnc::imitation::scene), help("fix the scene file"))]
    Scene {
        /// Where in the scene (a JSON path).
        at: String,
        /// What is wrong.
        message: String,
        /// The value at that path.
        #[label("here")]
        span: Option<Span>,
    },
    /// A demonstration that cannot be turned into a scene.
    #[error("{0}")]
    #[diagnostic(
        code(htnc::imitation::demo),
        help("give the demonstration's initial scene with --demo-scene, or use a SMILE demonstration")
    )]
    Demo(String),
    /// EXPLAIN failed.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Explain(#[from] ExplainError),
    /// EXPLAIN did not finish, so no cover can be chosen.
    #[error("the explanation is incomplete ({0}), so no minimum-cardinality cover can be chosen")]
    #[diagnostic(code(htnc::imitation::incomplete), help("raise --timeout"))]
    Incomplete(String),
    /// The demonstration has no cover at all.
    #[error("the demonstration has no top-level cover in this domain")]
    #[diagnostic(
        code(htnc::imitation::no_cover),
        help("check that the domain's methods can cause the observed actions")
    )]
    NoCover,
    /// An intention with an argument EXPLAIN could not determine.
    #[error("intention {intention} has an undetermined argument, so it cannot be planned")]
    #[diagnostic(
        code(htnc::imitation::unknown_argument),
        help("the argument is an ignorable `?_x` parameter that no child fixes; give it a value in the domain")
    )]
    UnknownArgument {
        /// The intention, `_` for the unknown argument.
        intention: String,
    },
    /// A manipulated demo object with no counterpart in the scene.
    #[error("demo object `{object}` (type {kind}), which {intention} manipulates, has no counterpart in the scene")]
    #[diagnostic(
        code(htnc::imitation::missing_object),
        help("add an object of type {kind} to the scene, in a place like the demonstration's")
    )]
    MissingCounterpart {
        /// The demo object.
        object: String,
        /// Its type.
        kind: String,
        /// The intention naming it.
        intention: String,
    },
    /// Planning failed to run.
    #[error(transparent)]
    #[diagnostic(transparent)]
    Plan(#[from] PlanError),
    /// The skill's name cannot name a compound task.
    #[error("`{0}` cannot name a compound task")]
    #[diagnostic(
        code(htnc::imitation::skill_syntax),
        help("use a symbol without spaces, parentheses, quotes or `;`, not starting with `!` or `?`")
    )]
    SkillSyntax(String),
    /// The skill's name is taken.
    #[error("the domain already has a task named `{0}`")]
    #[diagnostic(code(htnc::imitation::skill_name), help("choose another --name"))]
    SkillName(String),
}

/// A chosen cover: its top-level intentions and their covering trees.
#[derive(Clone, Debug)]
pub struct Chosen {
    /// The top-level intentions, in order.
    pub intentions: Vec<Intention>,
    /// Their covering trees.
    pub trees: Vec<Tree>,
    /// How many minimum-cardinality covers there were to choose from.
    pub candidates: Count,
}

fn nodes(t: &Tree) -> usize {
    crate::stack::deep(|| match t {
        Tree::Action { .. } => 1,
        Tree::Task { children, .. } => 1 + children.iter().map(nodes).sum::<usize>(),
    })
}

/// Explains the demonstration and chooses one minimum-cardinality cover: the one whose covering
/// trees have the most nodes (the deepest, most abstract explanation), the first in EXPLAIN's
/// enumeration order among equals (so the choice is the same on every run). Every
/// minimum-cardinality cover is compared; past `timeout`, the choice stops with `Incomplete`.
pub fn choose_cover(
    d: &CompiledDomain,
    obs: &Observations,
    timeout: Option<std::time::Duration>,
) -> Result<Chosen, ImitationError> {
    let deadline = crate::deadline::Deadline::after(std::time::Instant::now(), timeout);
    let options = explain::Options {
        parsimony: Parsimony::MinCardinality,
        max_covers: 1,
        timeout,
        ..explain::Options::default()
    };
    let e = explain::explain(&d.domain, &d.causes, obs, &options)?;
    if e.status == explain::Status::TimedOut {
        return Err(ImitationError::Incomplete("timed out".to_string()));
    }
    let mut best: Option<(usize, Vec<Tree>)> = None;
    let iter = e.iter(Parsimony::MinCardinality.objective()).ok_or(ImitationError::NoCover)?;
    for (compared, cover) in iter.enumerate() {
        if compared % 64 == 63 && deadline.passed() {
            let total = e.counts.min_cardinality.clone().unwrap_or(Count::ZERO);
            let why = format!("timed out after comparing {} of {total} minimum-cardinality covers", compared + 1);
            return Err(ImitationError::Incomplete(why));
        }
        let trees: Vec<Tree> =
            cover.iter().map(|&n| explain::tree::tree(&d.domain, &d.causes, obs, &e.table, n)).collect();
        let size = trees.iter().map(nodes).sum();
        if best.as_ref().is_none_or(|(s, _)| size > *s) {
            best = Some((size, trees));
        }
    }
    let (_, trees) = best.ok_or(ImitationError::NoCover)?;
    let intentions = trees
        .iter()
        .map(|t| match t {
            Tree::Action { task, .. } | Tree::Task { task, .. } => task.clone(),
        })
        .collect();
    Ok(Chosen { intentions, trees, candidates: e.counts.min_cardinality.unwrap_or(Count::ZERO) })
}

/// The demonstration's objects: every symbol with a `type` fact in its first state.
pub fn demo_objects(d: &CompiledDomain, obs: &Observations) -> HashSet<Symbol> {
    let Some(state) = obs.states.first() else { return HashSet::new() };
    let ty = Symbol::intern("type");
    state
        .facts(&d.domain)
        .into_iter()
        .filter(|f| f.pred == ty)
        .filter_map(|f| match f.args.first() {
            Some(Value::Sym(s)) => Some(*s),
            _ => None,
        })
        .collect()
}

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

pub(crate) fn intention_text(d: &CompiledDomain, i: &Intention) -> String {
    crate::output::trees::intention_text(&d.domain, i)
}

/// Whether a symbol names an object of the demonstration (in its states or its scene).
fn is_demo_object(s: Symbol, objects: &HashSet<Symbol>, demo: &Scene) -> bool {
    objects.contains(&s) || demo.object(s.as_str()).is_some()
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
                    Some(Value::Sym(s)) if is_demo_object(*s, objects, demo) => match matching.pairs.get(s.as_str()) {
                        Some(to) => Ok(Some(Value::sym(to))),
                        None => Err(ImitationError::MissingCounterpart {
                            object: s.to_string(),
                            kind: demo.object(s.as_str()).map_or("unknown".to_string(), |o| o.kind.clone()),
                            intention: intention_text(d, i),
                        }),
                    },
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

/// Explains `obs`, matches `demo` to `scene`, and plans the chosen cover's intentions in `scene`.
pub fn imitate(
    d: &CompiledDomain,
    obs: &Observations,
    demo: &Scene,
    scene: &Scene,
    options: &planner::Options,
) -> Result<Imitation, ImitationError> {
    let chosen = choose_cover(d, obs, options.timeout)?;
    let objects = demo_objects(d, obs);
    let manipulated: HashSet<String> = chosen
        .intentions
        .iter()
        .flat_map(|i| i.args.iter().flatten())
        .filter_map(|a| match a {
            Value::Sym(s) if is_demo_object(*s, &objects, demo) => Some(s.to_string()),
            _ => None,
        })
        .collect();
    let matching = match_scenes(demo, scene, &manipulated);
    let intentions = substitute(d, &chosen.intentions, &objects, demo, &matching)?;
    let init = State::from_facts(&d.domain, &scene.facts());
    let options = planner::Options { plans: 1, ..*options };
    let outcome = planner::plan(&d.domain, init, &network(d, &intentions)?, &options)?;
    Ok(Imitation { matching, chosen, intentions, outcome })
}
