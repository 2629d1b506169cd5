//! Imitation on the SMILE demonstrations (read from ../shared/corpora; skipped with a notice
//! when absent): 44 trials in new seeded scenes, embodiment, and the learn round trip.

mod common;

use common::profile;
use common::trials::{dock, load_demo, read_demo, run, sym, trial, type_of};
use htnc::explain::smile;
use htnc::imitation::Imitation;
use htnc::imitation::scene::Places;
use htnc::imitation::{self, Scene, generate};
use htnc::ir::{Symbol, Value};
use htnc::planner::{self, Status};

const SEEDS: [u64; 4] = [1, 2, 3, 4];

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
    let names: Vec<htnc::ir::SymbolName> =
        plan.actions.iter().map(|a| d.domain.tasks[a.task.index()].name.as_str()).collect();
    assert!(names.iter().any(|n| *n == "!hand-off"), "{names:?}");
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

#[test]
fn an_object_to_hold_is_handed_over_when_the_holding_arm_cannot_reach_it() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    let demo = load_demo(&dir, &d, "swap_red_with_green_1");
    let mut scene = generate::new_scene(&demo.scene, &profile(), 3);
    let red = dock(&scene);
    // The right arm holds the red drive in the demonstration; here it cannot reach its slot.
    scene.reach.insert("right".into(), without(&[&red.red_slot], &scene));
    let im = run(&d, &demo, &scene);
    assert_eq!(im.outcome.status, Status::Found);
    let names: Vec<htnc::ir::SymbolName> =
        im.outcome.plans[0].actions.iter().map(|a| d.domain.tasks[a.task.index()].name.as_str()).collect();
    assert!(names.iter().any(|n| *n == "!hand-off"), "the left arm takes it and hands it over: {names:?}");
    trial(&d, "swap_red_with_green_1", &demo, &scene);
}

#[test]
fn a_top_level_action_is_done_by_any_arm_that_can() {
    let d = common::domain("domains/baxter.htn");
    let demo = read_demo(&common::root().join("examples/dock-demo.json"), &d);
    let text = std::fs::read_to_string(common::root().join("examples/dock-scene.json")).expect("scene");
    let mut scene = Scene::from_json(&text, &profile()).expect("scene");
    let im = run(&d, &demo, &scene);
    let presses = |im: &Imitation| -> Vec<Value> {
        im.outcome.plans[0]
            .actions
            .iter()
            .filter(|a| d.domain.tasks[a.task.index()].name.as_str() == "!press-dock-toggle")
            .map(|a| a.args[0].clone())
            .collect()
    };
    assert_eq!(presses(&im), [Value::Float(2.0), Value::Float(2.0)], "as demonstrated");
    // The right arm, which pressed the switch, no longer reaches it: the left one presses.
    let switch = im.intentions.iter().find_map(|i| match i.args.get(1) {
        Some(Some(Value::Sym(s))) if d.domain.tasks[i.task.index()].name.as_str() == "!press-dock-toggle" => {
            Some(s.to_string())
        }
        _ => None,
    });
    let switch = switch.expect("a press in the cover");
    scene.reach.insert("right".into(), without(&[&switch], &scene));
    let im = run(&d, &demo, &scene);
    assert_eq!(im.outcome.status, Status::Found);
    assert_eq!(presses(&im), [Value::Float(1.0), Value::Float(1.0)]);
}
