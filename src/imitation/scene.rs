//! Scenes: the objects of a situation, their fixed parts and where the loose ones rest, and
//! the facts they stand for under a scene profile.
//!
//! A scene is JSON (see the README, "Scenes"):
//! `{"objects": [OBJECT…], "holding": {AGENT: ID}, "reach": {AGENT: PLACES},
//! "relations": [[NAME, ARG…]…]}` with `OBJECT = {"id", "type", "part_of"? | "on"?,
//! "pose"?: {"R", "t"}, "attributes"?: {KEY: VALUE}}` and `PLACES` either `"all"` or a list of
//! object ids. `part_of` makes an object a fixed part of a whole; `on` makes it rest on or in a
//! place, at `pose` relative to it when the pose is known. Two different relations: structure
//! is what an object is, where it rests is incidental.

use std::collections::HashMap;

use indexmap::IndexMap;
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};

use super::ImitationError;
pub use super::pose::Pose;
use super::profile::Profile;
use crate::ir::{Fact, Symbol, Value};
use crate::json::{JsonPath, Locator};
use crate::source::{Span, canonical};

/// One object of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// Its id (case-folded like every symbol).
    pub id: String,
    /// Its type, e.g. `Cartridge`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The whole it is a fixed part of.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub part_of: Option<String>,
    /// The place it rests on or in: then it can be moved.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on: Option<String>,
    /// Where it rests relative to its place, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Colour, shape and other attributes that matching compares.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub attributes: IndexMap<String, String>,
}

impl Object {
    /// What it hangs from: the whole it is part of, or the place it rests on.
    pub fn parent(&self) -> Option<&str> {
        self.part_of.as_deref().or(self.on.as_deref())
    }
}

/// Which places an agent reaches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Places {
    /// Every object of the scene, written `"all"`.
    All(AllPlaces),
    /// These objects.
    Some(Vec<String>),
}

/// The word `all`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AllPlaces {
    /// Everything.
    All,
}

/// A situation: objects, what the agents hold and reach, and further relations.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The objects.
    pub objects: Vec<Object>,
    /// What each agent (by the profile's name) holds; an agent left out holds nothing.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub holding: IndexMap<String, String>,
    /// What each agent reaches; an agent left out reaches everything.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub reach: IndexMap<String, Places>,
    /// Further facts, each `[PREDICATE, ARG…]`; arrays of equally long number arrays are matrices.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub relations: Vec<Relation>,
}

/// A further fact of a scene, `[PREDICATE, ARG…]` in JSON: always a predicate name and values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<serde_json::Value>", into = "Vec<serde_json::Value>")]
pub struct Relation {
    /// The predicate (canonical).
    pub pred: Symbol,
    /// Its arguments.
    pub args: Vec<Value>,
}

impl Relation {
    /// A relation of these values.
    pub fn new(pred: &str, args: Vec<Value>) -> Relation {
        Relation { pred: Symbol::intern_canonical(pred), args }
    }
}

impl TryFrom<Vec<serde_json::Value>> for Relation {
    type Error = String;

    fn try_from(items: Vec<serde_json::Value>) -> Result<Relation, String> {
        let Some(pred) = items.first().and_then(|n| n.as_str()) else {
            return Err("a relation is [PREDICATE, ARG…] with a predicate name first".to_string());
        };
        let args = items[1..]
            .iter()
            .map(Value::from_json_with_matrices)
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        Ok(Relation::new(pred, args))
    }
}

impl From<Relation> for Vec<serde_json::Value> {
    fn from(r: Relation) -> Vec<serde_json::Value> {
        let args = r.args.iter().map(|a| serde_json::to_value(a).unwrap_or(serde_json::Value::Null));
        std::iter::once(serde_json::Value::String(r.pred.as_str().to_string())).chain(args).collect()
    }
}

impl Scene {
    /// Reads a scene, checking that ids are unique, that the places and wholes it names exist and
    /// that none is its own ancestor; every inconsistency is reported, each with its place in the
    /// file. Agents are checked against the profile.
    pub fn from_json(text: &str, profile: &Profile) -> Result<Scene, Vec<ImitationError>> {
        let mut scene: Scene = serde_json::from_str(text).map_err(|e| {
            let at = crate::explain::observations::offset_of(text, e.line(), e.column());
            vec![ImitationError::SceneJson { message: crate::json::message(&e), span: Span::new(at, at) }]
        })?;
        scene.canonicalise();
        let errors = scene.problems(profile, &Locator::new(text));
        if errors.is_empty() { Ok(scene) } else { Err(errors) }
    }

    /// Ids, places and agents in canonical (lower-case) form.
    fn canonicalise(&mut self) {
        for o in &mut self.objects {
            o.id = canonical(&o.id);
            o.part_of = o.part_of.as_deref().map(canonical);
            o.on = o.on.as_deref().map(canonical);
        }
        self.holding =
            std::mem::take(&mut self.holding).into_iter().map(|(a, o)| (canonical(&a), canonical(&o))).collect();
        self.reach = std::mem::take(&mut self.reach).into_iter().map(|(a, p)| (canonical(&a), p)).collect();
    }

    /// Every inconsistency of the scene, located in its text.
    fn problems(&self, profile: &Profile, locator: &Locator<'_>) -> Vec<ImitationError> {
        let mut errors = Vec::new();
        let mut bad = |at: JsonPath, message: String| {
            errors.push(ImitationError::Scene { at: at.to_string(), message, span: locator.span(&at) });
        };
        let objects = JsonPath::root().key("objects");
        let mut index = HashMap::new();
        for (i, o) in self.objects.iter().enumerate() {
            if index.insert(o.id.as_str(), i).is_some() {
                let message = format!("object `{}` is listed twice (ids are compared case-insensitively)", o.id);
                bad(objects.index(i).key("id"), message);
            }
        }
        for (i, o) in self.objects.iter().enumerate() {
            let at = objects.index(i);
            if o.part_of.is_some() && o.on.is_some() {
                bad(at.key("on"), format!("object `{}` is both a fixed part and resting somewhere: keep one", o.id));
            }
            for (key, place) in [("part_of", &o.part_of), ("on", &o.on)] {
                if let Some(p) = place.as_deref().filter(|p| !index.contains_key(p)) {
                    bad(at.key(key), format!("object `{}` names `{p}`, which is not an object of the scene", o.id));
                }
            }
            if o.parent().is_some_and(|p| index.contains_key(p)) && self.is_own_ancestor(i, &index) {
                bad(
                    at.key(if o.on.is_some() { "on" } else { "part_of" }),
                    format!("object `{}` is its own ancestor", o.id),
                );
            }
            if o.pose.is_some() && o.on.is_none() {
                bad(at.key("pose"), format!("object `{}` has a pose but no place (`on`) to be relative to", o.id));
            }
        }
        let agent = |name: &str| profile.agents.value_of(name).is_some();
        let known = || profile.agents.names.iter().map(|(n, _)| n.as_str()).collect::<Vec<_>>().join(", ");
        for (name, held) in &self.holding {
            let at = JsonPath::root().key("holding").key(name);
            if !agent(name) {
                bad(at, format!("`{name}` is not an agent of the profile (agents: {})", known()));
            } else if *held != canonical(&profile.agents.empty) && !index.contains_key(held.as_str()) {
                bad(at, format!("agent `{name}` holds `{held}`, which is not an object of the scene"));
            } else if self.object(held).is_some_and(|o| o.on.is_some()) {
                bad(at, format!("`{held}` is held, so it cannot also rest somewhere (drop its `on`)"));
            }
        }
        for (name, places) in &self.reach {
            let at = JsonPath::root().key("reach").key(name);
            if !agent(name) {
                bad(at.clone(), format!("`{name}` is not an agent of the profile (agents: {})", known()));
            }
            if let Places::Some(ids) = places {
                for (i, id) in ids.iter().enumerate() {
                    if !index.contains_key(canonical(id).as_str()) {
                        bad(at.index(i), format!("reach lists `{id}`, which is not an object of the scene"));
                    }
                }
            }
        }
        errors
    }

    /// Whether following wholes and places from object `i` leads back to it.
    fn is_own_ancestor(&self, i: usize, index: &HashMap<&str, usize>) -> bool {
        let mut at = i;
        for _ in 0..self.objects.len() {
            match self.objects[at].parent().and_then(|p| index.get(p)) {
                Some(&next) if next == i => return true,
                Some(&next) => at = next,
                None => return false,
            }
        }
        false
    }

    /// The object of this id.
    pub fn object(&self, id: &str) -> Option<&Object> {
        self.objects.iter().find(|o| o.id == id)
    }

    /// For each object (by index), the indices of its fixed parts, in order.
    pub fn part_lists(&self) -> Vec<Vec<usize>> {
        let index: HashMap<&str, usize> = self.objects.iter().enumerate().map(|(i, o)| (o.id.as_str(), i)).collect();
        let mut out = vec![Vec::new(); self.objects.len()];
        for (i, o) in self.objects.iter().enumerate() {
            if let Some(&w) = o.part_of.as_deref().and_then(|p| index.get(p)) {
                out[w].push(i);
            }
        }
        out
    }

    /// Indices of the objects that are parts of, or rest on, `id` (`None`: those that neither
    /// are nor rest on anything), in order.
    pub fn children(&self, id: Option<&str>) -> Vec<usize> {
        (0..self.objects.len()).filter(|&i| self.objects[i].parent() == id).collect()
    }

    /// The facts of the scene, named by the profile: types, fixed parts, where loose objects
    /// rest (with their poses where known), attributes, what each agent holds and reaches, and
    /// the relations.
    pub fn facts(&self, profile: &Profile) -> Vec<Fact> {
        let names = &profile.facts;
        let fact = |pred: &str, args: Vec<Value>| Fact { pred: Symbol::intern_canonical(pred), args: args.into() };
        let mut facts = Vec::new();
        for o in &self.objects {
            let id = Value::sym(&o.id);
            facts.push(fact(&names.kind, vec![id.clone(), Value::Sym(Symbol::intern_canonical(&o.kind))]));
            match (&o.part_of, &o.on, &o.pose) {
                (Some(w), _, _) => facts.push(fact(&names.part_of, vec![id.clone(), Value::sym(w)])),
                (None, Some(p), Some(pose)) => {
                    let (r, t) = pose.values();
                    facts.push(fact(&names.at, vec![id.clone(), Value::sym(p), r, t]));
                }
                (None, Some(p), None) => facts.push(fact(&names.on, vec![id.clone(), Value::sym(p)])),
                (None, None, _) => {}
            }
            for (k, v) in &o.attributes {
                facts.push(fact(
                    &names.attribute,
                    vec![id.clone(), Value::Sym(Symbol::intern_canonical(k)), Value::Sym(Symbol::intern_canonical(v))],
                ));
            }
        }
        let agents = &profile.agents;
        let empty = canonical(&agents.empty);
        for (name, value) in agents.names.iter().filter_map(|(n, _)| Some((n, agents.value_of(n)?))) {
            let held = self.holding.get(&canonical(name)).cloned().unwrap_or_else(|| empty.clone());
            facts.push(fact(&agents.holding, vec![value.clone(), Value::sym(&held)]));
            let ids: Vec<String> = match self.reach.get(&canonical(name)) {
                Some(Places::Some(ids)) => ids.iter().map(|id| canonical(id)).collect(),
                _ => self.objects.iter().map(|o| o.id.clone()).collect(),
            };
            for id in ids {
                facts.push(fact(&agents.reach, vec![value.clone(), Value::sym(&id)]));
            }
        }
        for r in &self.relations {
            facts.push(Fact { pred: r.pred, args: r.args.clone().into() });
        }
        facts
    }

    /// The scene as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_default()
    }
}

/// The world pose of every object with a pose chain to a root in `facts`, whose `at` facts
/// (`(AT OBJECT PLACE R t)`, `at` naming the predicate) say where objects rest.
pub fn world_poses(facts: &[Fact], at: &str) -> HashMap<Symbol, Isometry3<f64>> {
    let at = Symbol::intern_canonical(at);
    let mut rests: HashMap<Symbol, (Symbol, Isometry3<f64>)> = HashMap::new();
    for f in facts.iter().filter(|f| f.pred == at && f.args.len() == 4) {
        if let (Value::Sym(o), Value::Sym(p), Some(pose)) =
            (&f.args[0], &f.args[1], Pose::from_values(&f.args[2], &f.args[3]))
        {
            rests.insert(*o, (*p, pose.isometry()));
        }
    }
    let mut world = HashMap::new();
    for &o in rests.keys() {
        let mut pose = Isometry3::identity();
        let mut at = o;
        for _ in 0..=rests.len() {
            match rests.get(&at) {
                Some((p, local)) => {
                    pose = local * pose;
                    at = *p;
                }
                None => break,
            }
        }
        world.insert(o, pose);
    }
    world
}
