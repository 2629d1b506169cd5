//! Scenes: the objects of a situation as part-whole trees, and the facts they stand for.
//!
//! A scene is JSON (see the README, "Scenes"):
//! `{"objects": [OBJECT…], "gripping": [LEFT, RIGHT], "reach": {"left": PLACES, "right": PLACES},
//! "relations": [[NAME, ARG…]…]}` with `OBJECT = {"id", "type", "parent"?, "pose"?: {"R", "t"},
//! "attributes"?: {KEY: VALUE}}` and `PLACES` either `"all"` or a list of object ids.

use std::collections::HashMap;

use indexmap::IndexMap;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use super::ImitationError;
use crate::explain::smile;
use crate::ir::{Fact, Symbol, Value};
use crate::json::{JsonPath, Locator};
use crate::source::Span;
use crate::source::canonical;

/// One object of a scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Object {
    /// Its id (case-folded like every symbol).
    pub id: String,
    /// Its type, e.g. `Cartridge`.
    #[serde(rename = "type")]
    pub kind: String,
    /// The whole it is part of, or the place it rests on or in.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    /// Where it rests relative to its parent: then it is movable, else a fixed part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pose: Option<Pose>,
    /// Colour, shape and other attributes that matching compares.
    #[serde(default, skip_serializing_if = "IndexMap::is_empty")]
    pub attributes: IndexMap<String, String>,
}

/// A pose as the SMILE demonstrations write it: a 3x3 rotation and a 3x1 translation. Every
/// `Pose` is valid: finite, and `R` a rotation within `geometry::ROTATION_TOLERANCE` (checked
/// when one is made or read), so turning it into an isometry cannot fail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawPose", into = "RawPose")]
pub struct Pose {
    r: [[f64; 3]; 3],
    t: [[f64; 1]; 3],
    rotation: UnitQuaternion<f64>,
}

/// A pose as written in JSON, before it is checked.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPose {
    #[serde(rename = "R")]
    r: [[f64; 3]; 3],
    t: [[f64; 1]; 3],
}

impl TryFrom<RawPose> for Pose {
    type Error = String;

    fn try_from(raw: RawPose) -> Result<Pose, String> {
        Pose::new(raw.r, raw.t)
    }
}

impl From<Pose> for RawPose {
    fn from(p: Pose) -> RawPose {
        RawPose { r: p.r, t: p.t }
    }
}

impl Pose {
    /// A pose from rows of a rotation and a translation, if `r` is a rotation and all is finite.
    pub fn new(r: [[f64; 3]; 3], t: [[f64; 1]; 3]) -> Result<Pose, String> {
        if t.iter().flatten().any(|x| !x.is_finite()) {
            return Err("a translation's entries must be finite numbers".to_string());
        }
        let rotation = crate::geometry::rotation_of(&Matrix3::from_fn(|i, j| r[i][j]))?;
        Ok(Pose { r, t, rotation })
    }

    /// The pose of a rotation about z by `angle` and a translation.
    pub fn planar(angle: f64, x: f64, y: f64, z: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
        Pose { r, t: [[x], [y], [z]], rotation }
    }

    /// The rotation's rows, as given.
    pub fn r(&self) -> &[[f64; 3]; 3] {
        &self.r
    }

    /// The translation's rows, as given.
    pub fn t(&self) -> &[[f64; 1]; 3] {
        &self.t
    }

    /// As an isometry (the rotation the nearest exact one, as recorded rotations are rounded).
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(self.t[0][0], self.t[1][0], self.t[2][0]), self.rotation)
    }

    /// From values `R` and `t` (3x3 and 3x1 matrices), if they have that shape and make a pose.
    pub fn from_values(r: &Value, t: &Value) -> Option<Pose> {
        let r = matrix(r, 3, 3)?;
        let t = matrix(t, 3, 1)?;
        Pose::new([[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]], [[t[0]], [t[1]], [t[2]]]).ok()
    }

    /// `R` and `t` as matrix values.
    pub fn values(&self) -> (Value, Value) {
        let r = nalgebra::DMatrix::from_fn(3, 3, |i, j| self.r[i][j]);
        let t = nalgebra::DMatrix::from_fn(3, 1, |i, _| self.t[i][0]);
        (Value::Matrix(std::sync::Arc::new(r)), Value::Matrix(std::sync::Arc::new(t)))
    }

    /// The translation.
    pub fn translation(&self) -> Vector3<f64> {
        Vector3::new(self.t[0][0], self.t[1][0], self.t[2][0])
    }
}

/// Row-major entries of a `rows` x `cols` matrix value.
fn matrix(v: &Value, rows: usize, cols: usize) -> Option<Vec<f64>> {
    match v {
        Value::Matrix(m) if m.nrows() == rows && m.ncols() == cols => {
            Some((0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect())
        }
        _ => None,
    }
}

/// Which places an arm reaches.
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

/// What each arm reaches.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Reach {
    /// The left arm (1.0).
    pub left: Places,
    /// The right arm (2.0).
    pub right: Places,
}

impl Default for Reach {
    fn default() -> Self {
        Reach { left: Places::All(AllPlaces::All), right: Places::All(AllPlaces::All) }
    }
}

/// A situation: objects, what the hands hold, what they reach, and further relations.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// The objects; a parent must be listed.
    pub objects: Vec<Object>,
    /// What the left and right grippers hold (`nothing` for an empty hand).
    #[serde(default = "empty_hands")]
    pub gripping: [String; 2],
    /// What each arm reaches (both reach everything when absent).
    #[serde(default)]
    pub reach: Reach,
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
        Relation { pred: Symbol::intern(&canonical(pred)), args }
    }
}

impl TryFrom<Vec<serde_json::Value>> for Relation {
    type Error = String;

    fn try_from(items: Vec<serde_json::Value>) -> Result<Relation, String> {
        let Some(pred) = items.first().and_then(|n| n.as_str()) else {
            return Err("a relation is [PREDICATE, ARG…] with a predicate name first".to_string());
        };
        let args = items[1..].iter().map(smile::value).collect::<Result<_, _>>().map_err(|e| e.to_string())?;
        Ok(Relation::new(pred, args))
    }
}

impl From<Relation> for Vec<serde_json::Value> {
    fn from(r: Relation) -> Vec<serde_json::Value> {
        let args = r.args.iter().map(|a| serde_json::to_value(a).unwrap_or(serde_json::Value::Null));
        std::iter::once(serde_json::Value::String(r.pred.as_str().to_string())).chain(args).collect()
    }
}

fn empty_hands() -> [String; 2] {
    ["nothing".to_string(), "nothing".to_string()]
}

/// The name of an arm as the domain's `arm-name` gives it.
pub const ARMS: [&str; 2] = ["left", "right"];

impl Scene {
    /// Reads a scene, checking that ids are unique, parents exist and part-whole is a forest;
    /// every inconsistency is reported, each with its place in the file.
    pub fn from_json(text: &str) -> Result<Scene, Vec<ImitationError>> {
        let mut scene: Scene = serde_json::from_str(text).map_err(|e| {
            let at = crate::explain::observations::offset_of(text, e.line(), e.column());
            vec![ImitationError::SceneJson { message: crate::json::message(&e), span: Span::new(at, at) }]
        })?;
        for o in &mut scene.objects {
            o.id = canonical(&o.id);
            o.parent = o.parent.as_deref().map(canonical);
        }
        scene.gripping = scene.gripping.map(|g| canonical(&g));
        let errors = scene.problems(&Locator::new(text));
        if errors.is_empty() { Ok(scene) } else { Err(errors) }
    }

    /// Every inconsistency of the scene, located in its text.
    fn problems(&self, locator: &Locator<'_>) -> Vec<ImitationError> {
        let mut errors = Vec::new();
        let mut bad = |at: JsonPath, message: String| {
            errors.push(ImitationError::Scene { at: at.to_string(), message, span: locator.span(&at) });
        };
        let objects = JsonPath::root().key("objects");
        let mut index = HashMap::new();
        for (i, o) in self.objects.iter().enumerate() {
            if index.insert(o.id.as_str(), i).is_some() {
                bad(
                    objects.index(i).key("id"),
                    format!("object `{}` is listed twice (ids are compared case-insensitively)", o.id),
                );
            }
        }
        for (i, o) in self.objects.iter().enumerate() {
            let at = objects.index(i);
            match o.parent.as_deref() {
                Some(p) if !index.contains_key(p) => {
                    bad(
                        at.key("parent"),
                        format!("object `{}` has parent `{p}`, which is not an object of the scene", o.id),
                    );
                }
                Some(_) if self.is_own_ancestor(i, &index) => {
                    bad(at.key("parent"), format!("object `{}` is its own ancestor", o.id));
                }
                None if o.pose.is_some() => {
                    bad(at.key("pose"), format!("object `{}` has a pose but no parent to be relative to", o.id));
                }
                _ => {}
            }
        }
        for (k, held) in self.gripping.iter().enumerate() {
            let at = JsonPath::root().key("gripping").index(k);
            if held != "nothing" && !index.contains_key(held.as_str()) {
                bad(at, format!("a gripper holds `{held}`, which is not an object of the scene"));
            } else if self.object(held).is_some_and(|o| o.pose.is_some()) {
                bad(at, format!("`{held}` is held, so it cannot also rest somewhere (drop its pose)"));
            }
        }
        for (arm, places) in [("left", &self.reach.left), ("right", &self.reach.right)] {
            if let Places::Some(ids) = places {
                for (i, id) in ids.iter().enumerate() {
                    if !index.contains_key(canonical(id).as_str()) {
                        let at = JsonPath::root().key("reach").key(arm).index(i);
                        bad(at, format!("reach lists `{id}`, which is not an object of the scene"));
                    }
                }
            }
        }
        errors
    }

    /// Whether following parents from object `i` leads back to it.
    fn is_own_ancestor(&self, i: usize, index: &HashMap<&str, usize>) -> bool {
        let mut at = i;
        for _ in 0..self.objects.len() {
            match self.objects[at].parent.as_deref().and_then(|p| index.get(p)) {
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

    /// For each object (by index), the indices of its children, in order.
    pub fn child_lists(&self) -> Vec<Vec<usize>> {
        let index: HashMap<&str, usize> = self.objects.iter().enumerate().map(|(i, o)| (o.id.as_str(), i)).collect();
        let mut out = vec![Vec::new(); self.objects.len()];
        for (i, o) in self.objects.iter().enumerate() {
            if let Some(&p) = o.parent.as_deref().and_then(|p| index.get(p)) {
                out[p].push(i);
            }
        }
        out
    }

    /// Indices of the objects whose parent is `id` (`None`: the roots), in order.
    pub fn children(&self, id: Option<&str>) -> Vec<usize> {
        (0..self.objects.len()).filter(|&i| self.objects[i].parent.as_deref() == id).collect()
    }

    /// The facts of the scene (see `domains/baxter.htn` for their meaning): `type`, `at` for
    /// objects with a pose, `part-of` for the others with a parent, `attribute`, `gripping`,
    /// `reachable`, and the relations.
    pub fn facts(&self) -> Vec<Fact> {
        let fact = |pred: &str, args: Vec<Value>| Fact { pred: Symbol::intern(pred), args: args.into() };
        let mut facts = Vec::new();
        for o in &self.objects {
            let id = Value::sym(&o.id);
            facts.push(fact("type", vec![id.clone(), Value::sym(&canonical(&o.kind))]));
            match (&o.parent, &o.pose) {
                (Some(p), Some(pose)) => {
                    let (r, t) = pose.values();
                    facts.push(fact("at", vec![id.clone(), Value::sym(p), r, t]));
                }
                (Some(p), None) => facts.push(fact("part-of", vec![id.clone(), Value::sym(p)])),
                (None, _) => {}
            }
            for (k, v) in &o.attributes {
                facts.push(fact("attribute", vec![id.clone(), Value::sym(&canonical(k)), Value::sym(&canonical(v))]));
            }
        }
        for (arm, held) in self.gripping.iter().enumerate() {
            facts.push(fact("gripping", vec![Value::Float(arm as f64 + 1.0), Value::sym(held)]));
        }
        for (arm, places) in [&self.reach.left, &self.reach.right].into_iter().enumerate() {
            let ids: Vec<String> = match places {
                Places::All(_) => self.objects.iter().map(|o| o.id.clone()).collect(),
                Places::Some(ids) => ids.iter().map(|id| canonical(id)).collect(),
            };
            for id in ids {
                facts.push(fact("reachable", vec![Value::Float(arm as f64 + 1.0), Value::sym(&id)]));
            }
        }
        for r in &self.relations {
            facts.push(Fact { pred: r.pred, args: r.args.clone().into() });
        }
        facts
    }

    /// The scene as pretty JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a scene serialises")
    }
}

/// The world pose of every object with a pose chain to a root in `facts` (`at` facts).
pub fn world_poses(facts: &[Fact]) -> HashMap<Symbol, Isometry3<f64>> {
    let at = Symbol::intern("at");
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
