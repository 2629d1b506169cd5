//! The initial scene of a SMILE demonstration, reconstructed from what the recording keeps.
//!
//! SMILE states list object ids with their types and what each hand holds; positions, parts
//! and colours are not recorded. The scene is rebuilt by these rules (documented in the README):
//! 1. an id `X_N` (N digits) is a fixed part of `X` (`dock-body_5_1` of `dock-body_5`);
//! 2. a `Cartridge` rests in the object listed just before it (a slot or a case spot), or
//!    where the cartridge listed before it rests;
//! 3. a `DockDrawer` sits in the `DockCase`;
//! 4. any other object the demonstration grasps rests on the `table`;
//! 5. every `DockLED` gets a colour: red in the module whose slot held the first
//!    drive the demonstrator took out of a slot (the drive the dock tasks are about), green
//!    for the others.
//!
//! Poses are unknown and left out; matching does not use them.

use std::collections::{HashMap, HashSet};

use indexmap::IndexMap;

use super::ImitationError;
use super::scene::{Object, Reach, Scene};
use crate::source::canonical;

fn numbered_parent(id: &str) -> Option<&str> {
    let (whole, n) = id.rsplit_once('_')?;
    (!whole.is_empty() && !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit())).then_some(whole)
}

fn err(why: &str) -> ImitationError {
    ImitationError::Demo(format!("not a SMILE demonstration: {why}"))
}

/// The reconstructed initial scene of a SMILE demonstration.
pub fn scene(json: &serde_json::Value) -> Result<Scene, ImitationError> {
    let steps = json.get("steps").and_then(|s| s.as_array()).ok_or_else(|| err("no `steps` array"))?;
    let first = steps.first().and_then(|s| s.get("state")).ok_or_else(|| err("no first state"))?;
    let listed =
        first.get("objects").and_then(|o| o.as_object()).ok_or_else(|| err("no `objects` in the first state"))?;
    let gripping: Vec<String> = first
        .get("gripping")
        .and_then(|g| g.as_array())
        .map(|g| g.iter().filter_map(|h| h.as_str()).map(canonical).collect())
        .filter(|g: &Vec<String>| g.len() == 2)
        .ok_or_else(|| err("no `gripping` pair in the first state"))?;
    let objects: Vec<(String, String)> =
        listed.iter().map(|(id, ty)| (canonical(id), ty.as_str().unwrap_or_default().to_string())).collect();
    let ids: HashSet<&str> = objects.iter().map(|(id, _)| id.as_str()).collect();
    let of_type = |ty: &str| objects.iter().find(|(_, t)| canonical(t) == ty).map(|(id, _)| id.clone());
    let grasped: Vec<String> = steps
        .iter()
        .filter(|s| s.get("task").and_then(|t| t.as_str()) == Some("move arm and grasp"))
        .filter_map(|s| s.get("args")?.get(1)?.as_str().map(canonical))
        .collect();

    let mut parent: HashMap<String, String> = HashMap::new();
    for (i, (id, ty)) in objects.iter().enumerate() {
        let p = match canonical(ty).as_str() {
            _ if numbered_parent(id).is_some_and(|p| ids.contains(p)) => numbered_parent(id).map(str::to_string),
            "cartridge" if i > 0 => {
                let (before, before_ty) = &objects[i - 1];
                if canonical(before_ty) == "cartridge" { parent.get(before).cloned() } else { Some(before.clone()) }
            }
            "dockdrawer" => of_type("dockcase"),
            _ if grasped.contains(id) && ids.contains("table") => Some("table".to_string()),
            _ => None,
        };
        if let Some(p) = p.filter(|p| p != id) {
            parent.insert(id.clone(), p);
        }
    }

    // Rule 5: the first drive grasped that rests in a slot marks its module as red.
    let slot_of = |drive: &str| parent.get(drive).filter(|s| listed_type(&objects, s) == "dockslot");
    let red_module = grasped.iter().find_map(|g| slot_of(g)).and_then(|slot| parent.get(slot)).cloned();
    let scene_objects = objects
        .iter()
        .map(|(id, ty)| {
            let mut attributes = IndexMap::new();
            if canonical(ty) == "dockled"
                && let Some(module) = parent.get(id)
            {
                let colour = if Some(module) == red_module.as_ref() { "red" } else { "green" };
                attributes.insert("colour".to_string(), colour.to_string());
            }
            Object { id: id.clone(), kind: ty.clone(), parent: parent.get(id).cloned(), pose: None, attributes }
        })
        .collect();
    Ok(Scene {
        objects: scene_objects,
        gripping: [gripping[0].clone(), gripping[1].clone()],
        reach: Reach::default(),
        relations: Vec::new(),
    })
}

fn listed_type(objects: &[(String, String)], id: &str) -> String {
    objects.iter().find(|(o, _)| o == id).map(|(_, t)| canonical(t)).unwrap_or_default()
}
