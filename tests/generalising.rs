//! Imitation that generalises: every demonstration (the corpus's, the bundled one, and docks of
//! our own with more modules and drives) in many generated scenes, and the scenes that once
//! failed (spares on prisms, two bad drives taken out).

mod common;

use std::collections::HashSet;

use common::demos::{demonstrate, dock_scene};
use common::profile;
use common::trials::{Demo, trial};
use htnc::CompiledDomain;
use htnc::imitation::{self, Scene, generate, match_scenes};
use serde_json::json;

/// Every demonstration there is: the corpus's (when present), the bundled one, and ours.
fn demos(d: &CompiledDomain) -> Vec<(String, Demo)> {
    let mut out = Vec::new();
    if let Some(dir) = common::corpora("baxter") {
        for (name, ..) in common::BAXTER_TABLE_I {
            out.push((name.to_string(), common::trials::load_demo(&dir, d, name)));
        }
    }
    out.push((
        "replace_red_with_spare_0".into(),
        common::trials::read_demo(&common::root().join("examples/dock-demo.json"), d),
    ));
    out.extend(ours(d));
    out
}

fn demo_of(d: &CompiledDomain, json: serde_json::Value) -> Demo {
    let obs = htnc::explain::smile::observations(&json, &d.domain).expect("observations");
    let scene = imitation::demo::scene(&json, &profile()).expect("demo scene");
    Demo { json, obs, scene }
}

/// Docks of our own: six modules with two bad drives taken out, and five modules whose red drive
/// is replaced by one of three spares.
fn ours(d: &CompiledDomain) -> Vec<(String, Demo)> {
    let p = profile();
    let two_bad = dock_scene(6, &[1, 2, 4, 5], 2, 3, 1);
    let remove_two = demonstrate(
        d,
        &two_bad,
        &p,
        &[
            json!(["open-dock-drawer", "dock-body"]),
            json!(["discard-object", "c2"]),
            json!(["discard-object", "c3"]),
            json!(["close-dock-drawer", "dock-body"]),
        ],
    );
    let spares = dock_scene(5, &[1, 3, 4], 3, 4, 3);
    let identity = json!([[1, 0, 0], [0, 1, 0], [0, 0, 1]]);
    let replace = demonstrate(
        d,
        &spares,
        &p,
        &[
            json!(["open-dock-drawer", "dock-body"]),
            json!(["discard-object", "c2"]),
            json!(["move-object", "c5", "dock-body_3_1", identity, [[0.0], [0.0], [0.01]]]),
            json!(["close-dock-drawer", "dock-body"]),
        ],
    );
    vec![
        ("remove_red_drive_9".into(), demo_of(d, remove_two)),
        ("replace_red_with_spare_9".into(), demo_of(d, replace)),
    ]
}

#[test]
fn every_demonstration_is_imitated_in_seeds_5_to_20() {
    let d = common::domain("domains/baxter.htn");
    for (name, demo) in demos(&d) {
        for seed in 5..=20 {
            let scene = generate::new_scene(&demo.scene, &profile(), seed);
            trial(&d, &name, &demo, &scene);
        }
    }
}

#[test]
fn every_generated_scene_matches_every_named_object() {
    let d = common::domain("domains/baxter.htn");
    let p = profile();
    let constants: HashSet<String> = imitation::constants(&d.domain).into_iter().map(|s| s.to_string()).collect();
    for (name, demo) in demos(&d) {
        let chosen = imitation::choose_cover(&d, &demo.obs, None).expect("a cover");
        let objects = imitation::demo_objects(&d, &demo.obs, &p);
        let named: HashSet<String> = chosen
            .intentions
            .iter()
            .flat_map(|i| i.args.iter().flatten())
            .filter_map(|a| match a {
                htnc::ir::Value::Sym(s) if objects.contains(s) => Some(s.to_string()),
                _ => None,
            })
            .collect();
        for seed in 1..=500 {
            let scene = generate::new_scene(&demo.scene, &p, seed);
            let m = match_scenes(&demo.scene, &scene, &named, &constants);
            let missing: Vec<&String> = named.iter().filter(|n| !m.pairs.contains_key(n.as_str())).collect();
            assert!(missing.is_empty(), "{name} seed {seed}: no counterpart for {missing:?}");
            imitation::substitute(&d, &chosen.intentions, &objects, &demo.scene, &m)
                .unwrap_or_else(|e| panic!("{name} seed {seed}: {e}"));
        }
    }
}

#[test]
fn spares_resting_on_prisms_are_still_spares() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    for name in ["replace_red_with_spare_1", "replace_red_with_spare_2"] {
        let demo = common::trials::load_demo(&dir, &d, name);
        for seed in [1, 2] {
            let mut scene: Scene = generate::new_scene(&demo.scene, &profile(), seed);
            let case_spots: Vec<String> = scene
                .objects
                .iter()
                .filter(|o| o.kind == "Block" && o.part_of.as_deref() == Some("dock-case"))
                .map(|o| o.id.clone())
                .collect();
            for o in scene.objects.iter_mut().filter(|o| case_spots.contains(&o.id)) {
                o.kind = "Prism".into();
            }
            trial(&d, name, &demo, &scene);
        }
    }
}

#[test]
fn two_bad_drives_in_the_seed_5_scene() {
    let d = common::domain("domains/baxter.htn");
    let (name, demo) = ours(&d).into_iter().next().expect("ours");
    let scene = generate::new_scene(&demo.scene, &profile(), 5);
    let line = trial(&d, &name, &demo, &scene);
    assert!(line.starts_with("4 intentions"), "{line}");
}

/// The arm of each action that has one, in order.
fn arms(actions: impl Iterator<Item = (String, Option<f64>)>) -> Vec<(String, f64)> {
    actions.filter_map(|(n, a)| a.map(|a| (n, a))).collect()
}

#[test]
fn the_demonstrated_arm_is_preferred_when_both_can() {
    let d = common::domain("domains/baxter.htn");
    for (name, demo) in demos(&d) {
        let shown = arms(
            demo.obs
                .actions
                .iter()
                .map(|a| (d.domain.tasks[a.task.index()].name.to_string(), a.args.first().and_then(|v| v.as_f64()))),
        );
        for seed in [1, 2] {
            let scene = generate::new_scene(&demo.scene, &profile(), seed);
            let im = common::trials::run(&d, &demo, &scene);
            let planned =
                arms(im.outcome.plans[0].actions.iter().map(|a| {
                    (d.domain.tasks[a.task.index()].name.to_string(), a.args.first().and_then(|v| v.as_f64()))
                }));
            assert_eq!(planned, shown, "{name} seed {seed}: every step by the arm that did it");
        }
    }
}
