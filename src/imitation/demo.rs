//! The initial scene of a SMILE demonstration, rebuilt by the rules of a scene profile.
//!
//! SMILE states list object ids with their types and what each hand holds; parts, places,
//! positions and colours are not recorded. The profile's `demonstration` rules say how to
//! rebuild them (see `profile::DemoRules`): which ids are numbered parts of others, where
//! objects rest (the first rule that applies to an object), and attributes the recording lacks.
//! Poses stay unknown; matching does not use them.

use std::collections::{HashMap, HashSet};

use indexmap::IndexMap;

use super::ImitationError;
use super::profile::{AttributeRule, DemoRules, Place, Profile, Selector};
use super::scene::{Object, Scene};
use crate::source::canonical;

fn numbered_whole<'a>(id: &'a str, separator: &str) -> Option<&'a str> {
    let (whole, n) = id.rsplit_once(separator)?;
    (!whole.is_empty() && !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())).then_some(whole)
}

fn err(why: &str) -> ImitationError {
    ImitationError::Demo(format!("not a SMILE demonstration: {why}"))
}

/// What the first state of a demonstration lists.
struct Listed {
    /// `(id, type)` in the state's order, canonical.
    objects: Vec<(String, String)>,
    /// Objects grasped at some step, in order.
    grasped: Vec<String>,
    /// What each hand holds at the start.
    gripping: Vec<String>,
}

fn listed(json: &serde_json::Value, empty: &str) -> Result<Listed, ImitationError> {
    let steps = json.get("steps").and_then(|s| s.as_array()).ok_or_else(|| err("no `steps` array"))?;
    let first = steps.first().and_then(|s| s.get("state")).ok_or_else(|| err("no first state"))?;
    let objects =
        first.get("objects").and_then(|o| o.as_object()).ok_or_else(|| err("no `objects` in the first state"))?;
    let gripping: Vec<String> = first
        .get("gripping")
        .and_then(|g| g.as_array())
        .map(|g| g.iter().filter_map(|h| h.as_str()).map(canonical).collect())
        .ok_or_else(|| err("no `gripping` in the first state"))?;
    // An object is grasped when some step's state shows a hand holding it, in that order.
    let mut grasped: Vec<String> = Vec::new();
    for step in steps {
        let hands = step.get("state").and_then(|s| s.get("gripping")).and_then(|g| g.as_array());
        for held in hands.into_iter().flatten().filter_map(|h| h.as_str()).map(canonical) {
            if held != empty && !gripping.contains(&held) && !grasped.contains(&held) {
                grasped.push(held);
            }
        }
    }
    let objects = objects.iter().map(|(id, ty)| (canonical(id), ty.as_str().unwrap_or_default().to_string())).collect();
    Ok(Listed { objects, grasped, gripping })
}

/// The rebuilt initial scene of a demonstration's text, which must be a SMILE recording (any
/// other observations record no scene).
pub fn recorded_scene(demo: &crate::source::Source, profile: &Profile) -> Result<Scene, ImitationError> {
    let json: serde_json::Value =
        serde_json::from_str(&demo.text).map_err(|e| ImitationError::Demo(format!("{}: not JSON: {e}", demo.name)))?;
    if !crate::explain::smile::is_smile(&json) {
        return Err(ImitationError::Demo(format!(
            "{} is not a SMILE demonstration, so its scene is unknown",
            demo.name
        )));
    }
    scene(&json, profile)
}

/// The rebuilt initial scene of a SMILE demonstration.
pub fn scene(json: &serde_json::Value, profile: &Profile) -> Result<Scene, ImitationError> {
    let listed = listed(json, &canonical(&profile.agents.empty))?;
    let rules = &profile.demonstration;
    let ids: HashSet<&str> = listed.objects.iter().map(|(id, _)| id.as_str()).collect();
    let type_of: HashMap<&str, String> = listed.objects.iter().map(|(id, t)| (id.as_str(), canonical(t))).collect();
    let mut part_of: HashMap<String, String> = HashMap::new();
    if let Some(sep) = &rules.numbered_parts {
        for (id, _) in &listed.objects {
            if let Some(whole) = numbered_whole(id, sep).filter(|w| ids.contains(w)) {
                part_of.insert(id.clone(), whole.to_string());
            }
        }
    }
    let mut on: HashMap<String, String> = HashMap::new();
    for (i, (id, ty)) in listed.objects.iter().enumerate() {
        if part_of.contains_key(id) {
            continue;
        }
        let applies = |s: &Selector| selects(s, id, ty, &listed, &part_of, &type_of);
        let Some(rule) = rules.rest.iter().find(|r| applies(&r.when)) else { continue };
        let place = match &rule.on {
            Place::ListedBefore if i > 0 => {
                let (before, before_ty) = &listed.objects[i - 1];
                if canonical(before_ty) == canonical(ty) { on.get(before).cloned() } else { Some(before.clone()) }
            }
            Place::ListedBefore => None,
            Place::FirstOfType(t) => {
                listed.objects.iter().find(|(_, lt)| canonical(lt) == canonical(t)).map(|(o, _)| o.clone())
            }
            Place::Id(p) => Some(canonical(p)).filter(|p| ids.contains(p.as_str())),
        };
        if let Some(p) = place.filter(|p| p != id) {
            on.insert(id.clone(), p);
        }
    }
    let attributes = attribute_values(rules, &listed, &part_of, &on, &type_of);
    let objects = listed
        .objects
        .iter()
        .map(|(id, ty)| Object {
            id: id.clone(),
            kind: ty.clone(),
            part_of: part_of.get(id).cloned(),
            on: on.get(id).cloned(),
            pose: None,
            attributes: attributes.get(id).cloned().unwrap_or_default(),
        })
        .collect();
    let empty = canonical(&profile.agents.empty);
    let holding = profile
        .agents
        .names
        .iter()
        .zip(&listed.gripping)
        .filter(|(_, held)| **held != empty)
        .map(|((name, _), held)| (canonical(name), held.clone()))
        .collect();
    Ok(Scene { objects, holding, reach: IndexMap::new(), relations: Vec::new() })
}

fn selects(
    s: &Selector,
    id: &str,
    ty: &str,
    listed: &Listed,
    part_of: &HashMap<String, String>,
    type_of: &HashMap<&str, String>,
) -> bool {
    s.kind.as_ref().is_none_or(|k| canonical(k) == canonical(ty))
        && s.grasped.is_none_or(|g| g == listed.grasped.iter().any(|x| x == id))
        && s.part_of_type
            .as_ref()
            .is_none_or(|t| part_of.get(id).and_then(|w| type_of.get(w.as_str())).is_some_and(|wt| *wt == canonical(t)))
}

/// The attributes each object gets from the rules.
fn attribute_values(
    rules: &DemoRules,
    listed: &Listed,
    part_of: &HashMap<String, String>,
    on: &HashMap<String, String>,
    type_of: &HashMap<&str, String>,
) -> HashMap<String, IndexMap<String, String>> {
    let mut out: HashMap<String, IndexMap<String, String>> = HashMap::new();
    for rule in &rules.attributes {
        let marked = marked_whole(rule, listed, part_of, on, type_of);
        for (id, ty) in &listed.objects {
            if canonical(ty) != canonical(&rule.kind) {
                continue;
            }
            let Some(whole) = part_of.get(id) else { continue };
            let value = if Some(whole) == marked.as_ref() { &rule.value } else { &rule.otherwise };
            out.entry(id.clone()).or_default().insert(rule.key.clone(), value.clone());
        }
    }
    out
}

/// The whole beside which the rule's object gets its value: the whole of the place that the
/// first object taken from a place of the rule's type rested in.
fn marked_whole(
    rule: &AttributeRule,
    listed: &Listed,
    part_of: &HashMap<String, String>,
    on: &HashMap<String, String>,
    type_of: &HashMap<&str, String>,
) -> Option<String> {
    let from = canonical(&rule.beside_first_taken_from);
    let place = listed.grasped.iter().find_map(|g| on.get(g).filter(|p| type_of.get(p.as_str()) == Some(&from)))?;
    part_of.get(place).cloned()
}
