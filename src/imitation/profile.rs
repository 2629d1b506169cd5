//! Scene profiles: what one robot set-up means by a scene, as data next to its domain
//! (`domains/baxter.scene.json` beside `domains/baxter.htn`). A profile names the facts a scene
//! stands for, the agents (arms) and how actions refer to them, the rules that rebuild a SMILE
//! demonstration's initial scene, and what the scene generator varies. The library's imitation
//! code knows none of this itself. See the README, "Scene profiles".

use serde::Deserialize;

use super::ImitationError;
use crate::ir::Value;

/// A scene profile.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Profile {
    /// The predicates of a scene's facts.
    #[serde(default)]
    pub facts: FactNames,
    /// Who acts.
    #[serde(default)]
    pub agents: Agents,
    /// Rules that rebuild a SMILE demonstration's initial scene.
    #[serde(default)]
    pub demonstration: DemoRules,
    /// Programs of the scene generator: the first whose condition holds makes new scenes.
    #[serde(default)]
    pub generator: Vec<Program>,
}

/// The predicates a scene's structure becomes.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FactNames {
    /// `(type OBJECT TYPE)`.
    #[serde(rename = "type")]
    pub kind: String,
    /// `(part-of PART WHOLE)` for a fixed part.
    pub part_of: String,
    /// `(at OBJECT PLACE R t)` for an object resting at a known pose.
    pub at: String,
    /// `(on OBJECT PLACE)` for an object resting where its pose is unknown.
    pub on: String,
    /// `(attribute OBJECT KEY VALUE)`.
    pub attribute: String,
}

impl Default for FactNames {
    fn default() -> Self {
        FactNames {
            kind: "type".into(),
            part_of: "part-of".into(),
            at: "at".into(),
            on: "on".into(),
            attribute: "attribute".into(),
        }
    }
}

/// The agents (a robot's arms) and the facts about them.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Agents {
    /// Each agent's name (as scenes write it) and the value actions use for it, in order (a
    /// SMILE state's `gripping` pair lists the first two).
    pub names: Vec<(String, serde_json::Value)>,
    /// `(HOLDING AGENT OBJECT)`: what an agent holds.
    pub holding: String,
    /// What an empty hand holds.
    pub empty: String,
    /// `(REACH AGENT PLACE)`: where an agent can grasp and put down.
    pub reach: String,
}

impl Default for Agents {
    fn default() -> Self {
        Agents { names: Vec::new(), holding: "gripping".into(), empty: "nothing".into(), reach: "reachable".into() }
    }
}

impl Agents {
    /// The value actions use for each agent, in order.
    pub fn values(&self) -> Vec<Value> {
        self.names.iter().filter_map(|(_, v)| Value::from_json_with_matrices(v).ok()).collect()
    }

    /// The value of the agent of this name.
    pub fn value_of(&self, name: &str) -> Option<Value> {
        let name = crate::source::canonical(name);
        self.names
            .iter()
            .find(|(n, _)| crate::source::canonical(n) == name)
            .and_then(|(_, v)| Value::from_json_with_matrices(v).ok())
    }
}

/// Rules that rebuild the initial scene of a SMILE demonstration, whose states keep only ids,
/// types and what each hand holds.
#[derive(Clone, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DemoRules {
    /// An id `X` + this separator + digits is a fixed part of `X` (`dock-body_5_1` of
    /// `dock-body_5` with `_`).
    pub numbered_parts: Option<String>,
    /// Where objects rest: for each object, the first rule that applies.
    pub rest: Vec<RestRule>,
    /// Attributes the recording lacks.
    pub attributes: Vec<AttributeRule>,
}

/// Which objects a rule is about.
#[derive(Clone, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Selector {
    /// Of this type.
    #[serde(rename = "type")]
    pub kind: Option<String>,
    /// Grasped by the demonstrator at some step (or not).
    pub grasped: Option<bool>,
    /// A fixed part of an object of this type.
    pub part_of_type: Option<String>,
}

/// Where an object of a demonstration rests.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RestRule {
    /// The objects the rule is for.
    pub when: Selector,
    /// Where they rest.
    pub on: Place,
}

/// A place named by a rule.
#[derive(Clone, Debug, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Place {
    /// The object listed just before it in the state, or where that one rests when it is of the
    /// same type (a row of drives on one spot).
    ListedBefore,
    /// The first object of this type.
    FirstOfType(String),
    /// This object.
    Id(String),
}

/// An attribute given to a demonstration's objects.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttributeRule {
    /// Objects of this type get the attribute.
    #[serde(rename = "type")]
    pub kind: String,
    /// Its key.
    pub key: String,
    /// Its value for the object beside the first one the demonstrator took from a place of
    /// type `beside_first_taken_from` (the LED of the module whose slot the first drive left).
    pub value: String,
    /// Its value for the others.
    pub otherwise: String,
    /// See `value`.
    pub beside_first_taken_from: String,
}

/// One way the generator makes new scenes from a demonstration's.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Program {
    /// Used when the demonstration's scene has an object of this type.
    pub when_type: String,
    /// The steps, in order.
    pub steps: Vec<Step>,
}

/// A random range, `[low, high]` (a single number is a constant).
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(untagged)]
pub enum Range {
    /// Always this.
    Fixed(f64),
    /// Uniform in `[low, high)`.
    Between(f64, f64),
}

impl Default for Range {
    fn default() -> Self {
        Range::Fixed(0.0)
    }
}

/// A random pose in a plane: a rotation about z and a translation.
#[derive(Clone, Copy, Debug, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PoseRange {
    /// Rotation about z (radians).
    pub angle: Range,
    /// Translation.
    pub x: Range,
    /// Translation.
    pub y: Range,
    /// Translation.
    pub z: Range,
}

/// An argument of a generated relation.
#[derive(Clone, Debug, Deserialize)]
#[serde(untagged)]
pub enum Arg {
    /// A pose: two arguments, its rotation and its translation.
    Pose {
        /// The random pose.
        pose: PoseRange,
    },
    /// The id of the first object of a type.
    IdOf {
        /// The type.
        id_of: String,
    },
    /// The object the relation is made for (with `for_each`).
    Each {
        /// Must be `true`.
        each: bool,
    },
    /// A constant (a string is a symbol).
    Value(serde_json::Value),
}

/// One step of a generator program.
#[derive(Clone, Debug, Deserialize)]
#[serde(tag = "do", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Step {
    /// Gives the first object of a type the id `as`, and each of its parts, transitively, a
    /// fresh id `PARTS-K` (numbered in random order), so that matching cannot go by name.
    Rename {
        /// The object's type.
        #[serde(rename = "type")]
        kind: String,
        /// Its new id.
        #[serde(rename = "as")]
        to: String,
        /// The prefix of its parts' ids.
        parts: String,
    },
    /// Takes away every object of a type (to place new ones).
    Remove {
        /// The type.
        #[serde(rename = "type")]
        kind: String,
    },
    /// Gives one object of a type, chosen at random, `key` = `value`, and the others `otherwise`;
    /// the chosen one is *marked*.
    Mark {
        /// The type.
        #[serde(rename = "type")]
        kind: String,
        /// The attribute.
        key: String,
        /// For the marked one.
        value: String,
        /// For the others.
        otherwise: String,
    },
    /// Puts new objects into places of a type: the place beside the marked object always (when
    /// `beside_marked`), each other one with `probability`, at least `at_least` in all.
    Fill {
        /// The new objects' type.
        #[serde(rename = "type")]
        kind: String,
        /// Their ids' prefix.
        ids: String,
        /// The places' type.
        into: String,
        /// Fill the place that shares a whole with the marked object.
        #[serde(default)]
        beside_marked: bool,
        /// The chance of each other place.
        probability: f64,
        /// The fewest places filled.
        #[serde(default)]
        at_least: usize,
        /// Where in its place each rests.
        pose: PoseRange,
    },
    /// Puts a random number of new objects on random places that `onto` selects.
    Scatter {
        /// The new objects' type.
        #[serde(rename = "type")]
        kind: String,
        /// Their ids' prefix.
        ids: String,
        /// How many, `[fewest, most]`.
        count: (usize, usize),
        /// The places.
        onto: Selector,
        /// Where on its place each rests.
        pose: PoseRange,
    },
    /// Moves every object resting on `on` to a random cell of a grid on it, with a fresh id
    /// `IDS-K` and a random heading.
    Arrange {
        /// The place.
        on: String,
        /// The ids' prefix.
        ids: String,
        /// Cells in x and y.
        cells: (u32, u32),
        /// The first cell's centre.
        origin: (f64, f64),
        /// The distance between cells.
        spacing: f64,
        /// Random offset within a cell, either way.
        jitter: f64,
    },
    /// Gives the first object of a type a random pose on its place.
    Pose {
        /// The type.
        #[serde(rename = "type")]
        kind: String,
        /// The pose.
        pose: PoseRange,
    },
    /// Adds a relation `[PREDICATE, ARG…]`; with `for_each`, one per object it selects.
    Relation {
        /// The predicate.
        predicate: String,
        /// The arguments.
        args: Vec<Arg>,
        /// Objects to make one relation each for.
        #[serde(default)]
        for_each: Option<Selector>,
    },
}

impl Profile {
    /// Reads a profile.
    pub fn from_json(text: &str) -> Result<Profile, ImitationError> {
        serde_json::from_str(text).map_err(|e| {
            let at = crate::explain::observations::offset_of(text, e.line(), e.column());
            ImitationError::Profile { message: crate::json::message(&e), span: crate::source::Span::new(at, at) }
        })
    }
}
