//! One imitation trial: imitate a demonstration in a scene, replay the plan through the
//! operators, check what each intention achieves and that the task is done.

use std::collections::HashMap;

use htnc::CompiledDomain;
use htnc::explain::{Observations, observations, smile};
use htnc::imitation::scene::{Pose, world_poses};
use htnc::imitation::{self, Imitation, Scene, demo};
use htnc::ir::{Fact, Symbol, Value};
use htnc::planner::{self, Status};
use htnc::tree::Tree;

use super::profile;

/// How close (metres, radians) the letters' relative poses must come to the demonstration's.
pub const TOLERANCE: f64 = 1e-6;

pub struct Demo {
    pub json: serde_json::Value,
    pub obs: Observations,
    pub scene: Scene,
}

pub fn load_demo(dir: &std::path::Path, d: &CompiledDomain, name: &str) -> Demo {
    read_demo(&dir.join(format!("demo_{name}.json")), d)
}

pub fn read_demo(path: &std::path::Path, d: &CompiledDomain) -> Demo {
    let text = std::fs::read_to_string(path).expect("demo");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let obs = smile::observations(&json, &d.domain).expect("observations");
    let scene = demo::scene(&json, &profile()).expect("demo scene");
    Demo { json, obs, scene }
}

pub fn sym(s: &str) -> Value {
    Value::sym(s)
}

pub fn find<'f>(facts: &'f [Fact], pred: &str, first: &Value) -> Vec<&'f Fact> {
    let pred = Symbol::intern(pred);
    facts.iter().filter(|f| f.pred == pred && f.args.first() == Some(first)).collect()
}

/// Where an object rests: (place, pose).
pub fn rests(facts: &[Fact], o: &Value) -> Option<(String, Pose)> {
    let at = find(facts, "at", o);
    assert!(at.len() <= 1, "{o} rests in {} places", at.len());
    at.first().map(|f| (f.args[1].to_string(), Pose::from_values(&f.args[2], &f.args[3]).expect("a pose")))
}

pub fn same_pose(a: &Pose, r: &Value, t: &Value) -> bool {
    let b = Pose::from_values(r, t).expect("pose arguments");
    (0..3).all(|i| {
        (0..3).all(|j| (a.r()[i][j] - b.r()[i][j]).abs() < TOLERANCE) && (a.t()[i][0] - b.t()[i][0]).abs() < TOLERANCE
    })
}

/// The plan replayed through the operators from the scene (failing on any precondition that
/// does not hold), as the state after each action.
pub fn replay(d: &CompiledDomain, scene: &Scene, im: &Imitation) -> Vec<Vec<Fact>> {
    let plan = &im.outcome.plans[0];
    let actions =
        plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect::<Vec<_>>();
    let obs = observations::replay(&d.domain, &scene.facts(&profile()), actions)
        .unwrap_or_else(|e| panic!("invalid plan: {e:?}"));
    obs.states.iter().map(|s| s.facts(&d.domain)).collect()
}

/// What an intention achieves, checked in the state right after its actions.
pub fn achieved(d: &CompiledDomain, tree: &Tree, states: &[Vec<Fact>]) -> Result<(), String> {
    let (task, end) = match tree {
        Tree::Task { task, end, .. } => (task, *end as usize),
        Tree::Action { task, at } => (task, *at as usize + 1),
    };
    let facts = &states[end];
    let name = d.domain.tasks[task.task.index()].name.to_string();
    let a: Vec<Value> = task.args.iter().map(|a| a.clone().expect("planned tasks are ground")).collect();
    let ok = match name.as_str() {
        "move-object" | "move-unobstructed-object" => match a[1].to_string().as_str() {
            arm @ ("left" | "right") => {
                let number = Value::Float(if arm == "left" { 1.0 } else { 2.0 });
                find(facts, "gripping", &number).iter().any(|f| f.args[1] == a[0])
            }
            place => rests(facts, &a[0]).is_some_and(|(p, pose)| p == place && same_pose(&pose, &a[2], &a[3])),
        },
        "discard-object" => rests(facts, &a[0]).is_some_and(|(p, _)| p == "discard-bin"),
        "move-object-to-free-spot" | "move-unobstructed-object-to-free-spot" => {
            rests(facts, &a[0]).is_some_and(|(p, _)| p == a[1].to_string())
        }
        "open-dock-drawer" => rests(facts, &a[0]).is_some_and(|(_, pose)| pose.translation().norm() > 1.0),
        "close-dock-drawer" => rests(facts, &a[0]).is_some_and(|(_, pose)| pose.translation().norm() <= 1.0),
        "!press-dock-toggle" => find(facts, "pressed", &a[1]).iter().any(|f| f.args[1] == a[2]),
        other => return Err(format!("no postcondition is known for `{other}`")),
    };
    if ok { Ok(()) } else { Err(format!("{} is not achieved", htnc::output::trees::intention_text(&d.domain, task))) }
}

/// The dock's red drive, its slot, and where every drive starts.
pub struct Dock {
    pub red_drive: String,
    pub red_slot: String,
    pub start: HashMap<String, String>,
}

pub fn dock(scene: &Scene) -> Dock {
    let led =
        scene.objects.iter().find(|o| o.attributes.get("colour").map(String::as_str) == Some("red")).expect("red LED");
    let module = led.part_of.clone().expect("the LED's module");
    let slot = scene
        .objects
        .iter()
        .find(|o| o.part_of.as_deref() == Some(&module) && o.kind == "DockSlot")
        .expect("the module's slot");
    let start: HashMap<String, String> = scene
        .objects
        .iter()
        .filter(|o| o.kind == "Cartridge")
        .map(|o| (o.id.clone(), o.on.clone().expect("a drive rests somewhere")))
        .collect();
    let red_drive =
        start.iter().find(|(_, p)| **p == slot.id).map(|(d, _)| d.clone()).expect("the red module holds a drive");
    Dock { red_drive, red_slot: slot.id.clone(), start }
}

pub fn type_of<'s>(scene: &'s Scene, id: &str) -> &'s str {
    scene.object(id).map_or("", |o| o.kind.as_str())
}

/// The task-specific outcome: what happened to the red drive and its slot.
pub fn dock_outcome(name: &str, scene: &Scene, last: &[Fact]) -> Result<(), String> {
    let dock = dock(scene);
    let at = |o: &str| rests(last, &sym(o)).map(|(p, _)| p);
    let in_red_slot = dock.start.keys().find(|d| at(d).as_deref() == Some(dock.red_slot.as_str())).cloned();
    let kind = name.trim_end_matches(|c: char| c == '_' || c.is_ascii_digit());
    let discarded = at(&dock.red_drive).as_deref() == Some("discard-bin");
    let ok = match kind {
        "remove_red_drive" => discarded,
        "replace_red_with_green" => {
            discarded && in_red_slot.is_some_and(|d| type_of(scene, &dock.start[&d]) == "DockSlot")
        }
        "replace_red_with_spare" => {
            // A spare: from a spot of the case (a block or whatever else it rests on), not a slot.
            discarded && in_red_slot.is_some_and(|d| type_of(scene, &dock.start[&d]) != "DockSlot")
        }
        "swap_red_with_green" => in_red_slot.is_some_and(|d| {
            let from = &dock.start[&d];
            type_of(scene, from) == "DockSlot" && at(&dock.red_drive).as_deref() == Some(from.as_str())
        }),
        other => return Err(format!("unknown dock task {other}")),
    };
    if ok { Ok(()) } else { Err(format!("{kind}: the red drive {} did not end as the task demands", dock.red_drive)) }
}

/// The letter: every pair of moved blocks keeps the demonstrated relative pose.
pub fn letter_outcome(d: &CompiledDomain, im: &Imitation, last: &[Fact]) -> Result<(), String> {
    let mut demo_at: Vec<Fact> = Vec::new();
    let mut moved: Vec<Value> = Vec::new();
    for i in &im.chosen.intentions {
        assert_eq!(d.domain.tasks[i.task.index()].name.as_str(), "move-object", "a letter is block moves");
        let a: Vec<Value> = i.args.iter().map(|a| a.clone().expect("known")).collect();
        demo_at.retain(|f| f.args[0] != a[0]);
        demo_at.push(Fact { pred: Symbol::intern("at"), args: a.clone().into() });
        moved.push(a[0].clone());
    }
    let (demo_world, new_world) = (world_poses(&demo_at, "at"), world_poses(last, "at"));
    let image = |v: &Value| Symbol::intern(&im.matching.pairs[v.to_string().as_str()]);
    let Value::Sym(first) = &moved[0] else { panic!("a block id") };
    for b in &moved {
        let Value::Sym(s) = b else { panic!("a block id") };
        let demo_rel = demo_world[first].inverse() * demo_world[s];
        let new_rel = new_world[&image(&moved[0])].inverse() * new_world[&image(b)];
        let dt = (demo_rel.translation.vector - new_rel.translation.vector).norm();
        let dr = demo_rel.rotation.angle_to(&new_rel.rotation);
        if dt > TOLERANCE || dr > TOLERANCE {
            return Err(format!("{b}: relative pose off by {dt:e} m and {dr:e} rad"));
        }
    }
    Ok(())
}

pub fn run(d: &CompiledDomain, demo: &Demo, scene: &Scene) -> Imitation {
    imitation::imitate(d, &demo.obs, &demo.scene, scene, &profile(), &planner::Options::default()).expect("imitate")
}

/// Checks one trial; returns its summary line.
pub fn trial(d: &CompiledDomain, name: &str, demo: &Demo, scene: &Scene) -> String {
    let im = run(d, demo, scene);
    assert_eq!(im.outcome.status, Status::Found, "{name}: no plan");
    let states = replay(d, scene, &im);
    let plan = &im.outcome.plans[0];
    for t in &plan.trees {
        achieved(d, t, &states).unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let last = states.last().expect("a final state");
    let outcome = if name.len() <= 2 { letter_outcome(d, &im, last) } else { dock_outcome(name, scene, last) };
    outcome.unwrap_or_else(|e| panic!("{name}: {e}"));
    let arms = |n: f64| plan.actions.iter().filter(|a| a.args.first() == Some(&Value::Float(n))).count();
    format!(
        "{} intentions, {} actions ({} left, {} right)",
        im.intentions.len(),
        plan.actions.len(),
        arms(1.0),
        arms(2.0)
    )
}
