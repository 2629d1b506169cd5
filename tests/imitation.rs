//! Imitation on the SMILE demonstrations (read from ../shared/corpora; skipped with a notice
//! when absent): 44 trials in new seeded scenes, embodiment, and the learn round trip.

mod common;

use std::collections::HashMap;

use htnc::CompiledDomain;
use htnc::explain::{Observations, observations, smile};
use htnc::imitation::Profile;
use htnc::imitation::scene::{Places, Pose, world_poses};
use htnc::imitation::{self, Imitation, Scene, demo, generate};
use htnc::ir::{Fact, Symbol, Value};
use htnc::planner::{self, Status};
use htnc::tree::Tree;

const SEEDS: [u64; 4] = [1, 2, 3, 4];
/// How close (metres, radians) the letters' relative poses must come to the demonstration's.
const TOLERANCE: f64 = 1e-6;

struct Demo {
    json: serde_json::Value,
    obs: Observations,
    scene: Scene,
}

fn load_demo(dir: &std::path::Path, d: &CompiledDomain, name: &str) -> Demo {
    read_demo(&dir.join(format!("demo_{name}.json")), d)
}

fn read_demo(path: &std::path::Path, d: &CompiledDomain) -> Demo {
    let text = std::fs::read_to_string(path).expect("demo");
    let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let obs = smile::observations(&json, &d.domain).expect("observations");
    let scene = demo::scene(&json, &profile()).expect("demo scene");
    Demo { json, obs, scene }
}

/// The Baxter domain's scene profile.
fn profile() -> Profile {
    Profile::from_json(&std::fs::read_to_string(common::root().join("domains/baxter.scene.json")).expect("profile"))
        .expect("profile")
}

fn sym(s: &str) -> Value {
    Value::sym(s)
}

fn find<'f>(facts: &'f [Fact], pred: &str, first: &Value) -> Vec<&'f Fact> {
    let pred = Symbol::intern(pred);
    facts.iter().filter(|f| f.pred == pred && f.args.first() == Some(first)).collect()
}

/// Where an object rests: (place, pose).
fn rests(facts: &[Fact], o: &Value) -> Option<(String, Pose)> {
    let at = find(facts, "at", o);
    assert!(at.len() <= 1, "{o} rests in {} places", at.len());
    at.first().map(|f| (f.args[1].to_string(), Pose::from_values(&f.args[2], &f.args[3]).expect("a pose")))
}

fn same_pose(a: &Pose, r: &Value, t: &Value) -> bool {
    let b = Pose::from_values(r, t).expect("pose arguments");
    (0..3).all(|i| {
        (0..3).all(|j| (a.r()[i][j] - b.r()[i][j]).abs() < TOLERANCE) && (a.t()[i][0] - b.t()[i][0]).abs() < TOLERANCE
    })
}

/// The plan replayed through the operators from the scene (failing on any precondition that
/// does not hold), as the state after each action.
fn replay(d: &CompiledDomain, scene: &Scene, im: &Imitation) -> Vec<Vec<Fact>> {
    let plan = &im.outcome.plans[0];
    let actions =
        plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect::<Vec<_>>();
    let obs = observations::replay(&d.domain, &scene.facts(&profile()), actions)
        .unwrap_or_else(|e| panic!("invalid plan: {e:?}"));
    obs.states.iter().map(|s| s.facts(&d.domain)).collect()
}

/// What an intention achieves, checked in the state right after its actions.
fn achieved(d: &CompiledDomain, tree: &Tree, states: &[Vec<Fact>]) -> Result<(), String> {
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
struct Dock {
    red_drive: String,
    red_slot: String,
    start: HashMap<String, String>,
}

fn dock(scene: &Scene) -> Dock {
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

fn type_of<'s>(scene: &'s Scene, id: &str) -> &'s str {
    scene.object(id).map_or("", |o| o.kind.as_str())
}

/// The task-specific outcome: what happened to the red drive and its slot.
fn dock_outcome(name: &str, scene: &Scene, last: &[Fact]) -> Result<(), String> {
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
            discarded && in_red_slot.is_some_and(|d| type_of(scene, &dock.start[&d]) == "Block")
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
fn letter_outcome(d: &CompiledDomain, im: &Imitation, last: &[Fact]) -> Result<(), String> {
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

fn run(d: &CompiledDomain, demo: &Demo, scene: &Scene) -> Imitation {
    imitation::imitate(d, &demo.obs, &demo.scene, scene, &profile(), &planner::Options::default()).expect("imitate")
}

/// Checks one trial; returns its summary line.
fn trial(d: &CompiledDomain, name: &str, demo: &Demo, scene: &Scene) -> String {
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

#[test]
fn imitation_succeeds_in_44_new_scenes() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    let mut summary = String::new();
    for (name, ..) in common::BAXTER_TABLE_I {
        let demo = load_demo(&dir, &d, name);
        assert!(demo.json["ground_truth"].is_array());
        for seed in SEEDS {
            let scene = generate::new_scene(&demo.scene, &profile(), seed);
            let line = trial(&d, name, &demo, &scene);
            summary.push_str(&format!("{name} seed {seed}: {line}\n"));
        }
    }
    assert_eq!(summary.lines().count(), 44);
    insta::assert_snapshot!(summary);
}

fn without(places: &[&str], scene: &Scene) -> Places {
    Places::Some(scene.objects.iter().map(|o| o.id.clone()).filter(|id| !places.contains(&id.as_str())).collect())
}

#[test]
fn an_arm_that_cannot_reach_is_replaced_by_the_other_or_by_a_hand_off() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    let demo = load_demo(&dir, &d, "remove_red_drive_1");
    let mut scene = generate::new_scene(&demo.scene, &profile(), 7);
    let red = dock(&scene);
    let grasps = |im: &Imitation, arm: f64| {
        im.outcome.plans[0]
            .actions
            .iter()
            .any(|a| a.args.first() == Some(&Value::Float(arm)) && a.args.get(1) == Some(&sym(&red.red_drive)))
    };

    // The left arm, which the planner tries first, cannot reach the red drive's slot.
    scene.reach.insert("left".into(), without(&[&red.red_slot], &scene));
    let im = run(&d, &demo, &scene);
    trial(&d, "remove_red_drive_1", &demo, &scene);
    assert!(grasps(&im, 2.0) && !grasps(&im, 1.0), "the right arm takes the drive");

    // Nor can the right arm reach the bin: one arm takes the drive, the other throws it away.
    scene.reach.insert("right".into(), without(&["discard-bin"], &scene));
    let im = run(&d, &demo, &scene);
    trial(&d, "remove_red_drive_1", &demo, &scene);
    let plan = &im.outcome.plans[0];
    let names: Vec<&str> = plan.actions.iter().map(|a| d.domain.tasks[a.task.index()].name.as_str()).collect();
    assert!(names.contains(&"!hand-off"), "{names:?}");
    assert!(grasps(&im, 2.0), "the right arm takes the drive");

    // With neither arm reaching the bin there is no plan, and the failure says where.
    scene.reach.insert("left".into(), without(&["discard-bin"], &scene));
    let im = run(&d, &demo, &scene);
    assert_eq!(im.outcome.status, Status::NoPlan);
}

#[test]
fn a_missing_counterpart_is_named() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    let demo = load_demo(&dir, &d, "remove_red_drive_1");
    let mut scene = generate::new_scene(&demo.scene, &profile(), 1);
    scene.objects.retain(|o| o.kind != "Cartridge");
    let err =
        imitation::imitate(&d, &demo.obs, &demo.scene, &scene, &profile(), &planner::Options::default()).unwrap_err();
    assert!(err.to_string().contains("demo object `c4` (type Cartridge)"), "{err}");
}

#[test]
fn imitate_from_the_command_line() {
    let Some(dir) = common::corpora("baxter") else { return };
    let demo = dir.join("demo_replace_red_with_spare_1.json");
    let demo = demo.to_str().expect("path");
    let tmp = common::scratch("imitate");
    let scene_path = tmp.join("scene.json");
    let scene = common::htnc(&["scene", demo, "--seed", "3", "--profile", "domains/baxter.scene.json"]);
    assert_eq!(scene.code, 0, "{}", scene.stderr);
    std::fs::write(&scene_path, &scene.stdout).expect("write scene");
    let run =
        common::htnc(&["imitate", "domains/baxter.htn", demo, scene_path.to_str().expect("path"), "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    assert_eq!(json["status"], "found");
    for key in ["matching", "intentions"] {
        assert!(json.get(key).is_some(), "{key}");
    }
    assert!(json["plan"]["actions"].as_array().is_some_and(|a| a.len() == 14), "{}", json["plan"]);
    assert_eq!(json["plan"]["tree"]["children"].as_array().map(Vec::len), Some(6));
    let spare = json["matching"]["c5"].as_str().expect("the spare is matched");
    let parsed = Scene::from_json(&scene.stdout, &profile()).expect("scene");
    assert_eq!(type_of(&parsed, parsed.object(spare).and_then(|o| o.on.as_deref()).expect("a place")), "Block");
    let text = common::htnc(&["imitate", "domains/baxter.htn", demo, scene_path.to_str().expect("path")]);
    assert!(text.stdout.contains(&format!("c5 -> {spare}")), "{}", text.stdout);
    let dot =
        common::htnc(&["imitate", "domains/baxter.htn", demo, scene_path.to_str().expect("path"), "--format", "dot"]);
    assert!(dot.stdout.contains("cluster_plan"), "{}", dot.stdout);

    std::fs::write(&scene_path, r#"{"objects": [{"id": "a", "type": "Block", "on": "nowhere"}]}"#).expect("write");
    let bad = common::htnc(&["imitate", "domains/baxter.htn", demo, scene_path.to_str().expect("path")]);
    assert_eq!(bad.code, 1);
    assert!(bad.stderr.contains("$.objects[0].on: object `a` names `nowhere`"), "{}", bad.stderr);
    assert!(bad.stderr.contains("scene.json:1:49"), "line and column: {}", bad.stderr);
    std::fs::remove_dir_all(&tmp).ok();
}

/// The demonstration's steps again, with objects renamed as given.
fn repeated(json: &serde_json::Value, renames: &[(&str, &str)]) -> serde_json::Value {
    let steps = json["steps"].as_array().expect("steps");
    let mut again = serde_json::to_string(steps).expect("JSON");
    for (from, to) in renames {
        again = again.replace(&format!("\"{from}\""), &format!("\"{to}\""));
    }
    let again: Vec<serde_json::Value> = serde_json::from_str(&again).expect("JSON");
    serde_json::json!({"name": "twice", "steps": steps.iter().chain(&again).collect::<Vec<_>>()})
}

/// `htnc learn` on a demonstration, then the skill explains the demonstration alone and the
/// demonstration done twice (the second time on the objects `renames` gives).
fn learn_round_trip(demo: &std::path::Path, renames: &[(&str, &str)], second_object: &str) {
    let tmp = common::scratch(&format!("learn-{}", renames.len()));
    let learned = tmp.join("baxter-learned.htn");
    let run = common::htnc(&[
        "learn",
        "domains/baxter.htn",
        demo.to_str().expect("path"),
        "--name",
        "service-dock",
        "-o",
        learned.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&learned).expect("learned domain");
    let original = std::fs::read_to_string(common::root().join("domains/baxter.htn")).expect("domain");
    assert!(text.contains("(:method (service-dock"), "the skill's method");
    let close = original.rfind("))").expect("the item list's end");
    assert!(text.starts_with(&original[..close]) && text.ends_with(&original[close..]), "the original text is kept");
    let d = common::compile("baxter-learned.htn", &text);

    // The demonstration is now one skill ...
    let json: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(demo).expect("demo")).expect("JSON");
    let obs = smile::observations(&json, &d.domain).expect("observations");
    let e = common::explain(&d, &obs, htnc::explain::Parsimony::MinCardinality);
    assert_eq!(e.counts.cardinality, Some(1), "the demonstration is now one skill");

    // ... and the same service done twice, on other objects, is the skill twice.
    let json = repeated(&json, renames);
    let obs = smile::observations(&json, &d.domain).expect("observations");
    let e = common::explain(&d, &obs, htnc::explain::Parsimony::MinCardinality);
    assert_eq!(e.counts.cardinality, Some(2));
    let skill = d.domain.task(Symbol::intern("service-dock")).expect("the skill");
    let twice = e.covers.iter().any(|c| c.iter().all(|&r| e.table.node(r).intention.task == skill));
    assert!(twice, "a minimum-cardinality cover is the skill twice");
    let second = e
        .covers
        .iter()
        .flatten()
        .map(|&r| &e.table.node(r).intention)
        .find(|i| i.task == skill && i.args.iter().any(|a| a.as_ref() == Some(&sym(second_object))));
    assert!(second.is_some(), "the second service is about {second_object}");

    // A name that is taken is refused, and nothing is written.
    let taken = common::htnc(&[
        "learn",
        "domains/baxter.htn",
        demo.to_str().expect("path"),
        "--name",
        "discard-object",
        "-o",
        tmp.join("no.htn").to_str().expect("path"),
    ]);
    assert_eq!(taken.code, 1);
    assert!(taken.stderr.contains("already has a task named `discard-object`"), "{}", taken.stderr);
    assert!(!tmp.join("no.htn").exists());
    let bad =
        common::htnc(&["learn", "domains/baxter.htn", demo.to_str().expect("path"), "--name", "(x", "-o", "no.htn"]);
    assert_eq!(bad.code, 1);
    assert!(bad.stderr.contains("`(x` cannot name a compound task"), "{}", bad.stderr);
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn a_learned_skill_explains_a_longer_demonstration() {
    let Some(dir) = common::corpora("baxter") else { return };
    learn_round_trip(
        &dir.join("demo_remove_red_drive_1.json"),
        &[("c4", "c3"), ("dock-body_8_2", "dock-body_7_2")],
        "c3",
    );
}

/// The bundled demonstration (a small dock of our own) and scene: no corpus needed.
#[test]
fn the_bundled_demonstration_is_imitated_and_learned() {
    let d = common::domain("domains/baxter.htn");
    let path = common::root().join("examples/dock-demo.json");
    let demo = read_demo(&path, &d);
    let scene = Scene::from_json(
        &std::fs::read_to_string(common::root().join("examples/dock-scene.json")).expect("scene"),
        &profile(),
    )
    .expect("scene");
    let line = trial(&d, "replace_red_with_spare_0", &demo, &scene);
    // The demonstrator used the right arm throughout, and so does the robot.
    assert_eq!(line, "6 intentions, 14 actions (0 left, 14 right)");
    learn_round_trip(
        &path,
        &[("c2", "c1"), ("dock-body_2_1", "dock-body_1_1"), ("dock-body_2_2", "dock-body_1_2")],
        "c1",
    );
}

#[test]
fn every_minimum_cardinality_cover_is_compared() {
    // Each pair of `!a` is `p`, `q` or `r` (whose tree is one node deeper): 3^9 = 19,683
    // minimum-cardinality covers, and the deepest one, all `r`, is enumerated last.
    let d = common::compile(
        "pairs.htn",
        "(defdomain pairs ((:operator (!a) () () ()) (:method (p) () ((!a) (!a))) (:method (q) () ((!a) (!a)))
           (:method (s) () ((!a) (!a))) (:method (r) () ((s)))))",
    );
    let actions = vec![serde_json::json!(["!a"]); 18];
    let obs = common::observations(&d, &serde_json::json!({ "actions": actions }).to_string());
    let chosen = imitation::choose_cover(&d, &obs, None).expect("a cover");
    assert_eq!(chosen.candidates, htnc::explain::Count::Small(19_683));
    let r = d.domain.task(Symbol::intern("r")).expect("r");
    assert!(chosen.intentions.iter().all(|i| i.task == r), "the deepest cover is chosen");
}
