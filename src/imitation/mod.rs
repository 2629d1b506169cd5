//! Imitation (the paper's Fig. 1): explain a demonstration (A), match its objects to a new
//! scene (B), and plan the inferred top-level intentions there (C); and learning a skill from
//! a demonstration as a new method of the domain.

pub mod demo;
pub mod generate;
mod learn;
pub mod matching;
mod plan;
mod pose;
pub mod profile;
pub mod scene;

use std::collections::HashSet;

use miette::Diagnostic;
use thiserror::Error;

use crate::explain::{self, Count, ExplainError, Observations, Parsimony};
use crate::ir::{Symbol, Value};
use crate::pipeline::CompiledDomain;
use crate::planner::PlanError;
use crate::source::Span;
use crate::tree::{Intention, Tree};
pub use learn::{learn, skill_method};
pub use matching::{Matching, match_scenes};
pub use plan::{Imitation, constants, imitate, network, substitute};
pub use profile::Profile;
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
    /// A scene profile that is not JSON of the profile's shape.
    #[error("not a scene profile: {message}")]
    #[diagnostic(
        code(htnc::imitation::profile),
        help("a scene profile is described in the README, \"Scene profiles\"")
    )]
    Profile {
        /// The reader's message.
        message: String,
        /// Where the reader stopped.
        #[label("here")]
        span: Span,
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

/// The demonstration's objects: every symbol with a type fact (as the profile names it) in its
/// first state.
pub fn demo_objects(d: &CompiledDomain, obs: &Observations, profile: &Profile) -> HashSet<Symbol> {
    let Some(state) = obs.states.first() else { return HashSet::new() };
    let ty = Symbol::intern(&crate::source::canonical(&profile.facts.kind));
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

pub(crate) fn intention_text(d: &CompiledDomain, i: &Intention) -> String {
    crate::output::trees::intention_text(&d.domain, i)
}
