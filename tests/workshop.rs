//! A second robot set-up, neither a dock nor blocks: a one-armed robot hangs tools on the hooks
//! whose shape fits them (`domains/workshop.htn` and its profile). Imitated end to end in
//! generated scenes, with no code of the library specific to it.

mod common;

use htnc::imitation::{self, Profile, Scene, generate};
use htnc::ir::{Symbol, Value};

fn profile() -> Profile {
    let text = std::fs::read_to_string(common::root().join("domains/workshop.scene.json")).expect("profile");
    Profile::from_json(&text).expect("profile")
}

fn read(path: &str) -> String {
    std::fs::read_to_string(common::root().join(path)).expect(path)
}

#[test]
fn tools_go_on_the_hooks_that_fit_them_in_new_workshops() {
    let d = common::domain("domains/workshop.htn");
    let p = profile();
    let obs = common::observations(&d, &read("examples/workshop-demo.json"));
    let demo = Scene::from_json(&read("examples/workshop-demo-scene.json"), &p).expect("demo scene");
    for seed in 1..=40 {
        let scene = generate::new_scene(&demo, &p, seed);
        let im = imitation::imitate(&d, &obs, &demo, &scene, &p, &Default::default()).expect("imitate");
        let plan = im.outcome.plans.first().unwrap_or_else(|| panic!("seed {seed}: no plan"));
        assert_eq!(plan.actions.len(), 4, "seed {seed}");
        // Replayed through the operators from the scene, every tool put away hangs on a hook
        // of its own shape.
        let actions =
            plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect();
        let replayed = htnc::explain::observations::replay(&d.domain, &scene.facts(&p), actions).expect("replays");
        let last = replayed.states.last().expect("a final state").facts(&d.domain);
        for i in &im.intentions {
            let Some(Value::Sym(tool)) = &i.args[0] else { panic!("a tool") };
            let hangs_on = last.iter().find(|f| f.pred == Symbol::intern("lies") && f.args[0] == Value::Sym(*tool));
            let hook = hangs_on.map(|f| f.args[1].to_string()).expect("the tool lies somewhere");
            let tool_kind = scene.object(&tool.as_str()).map(|o| o.kind.to_lowercase()).expect("a tool of the scene");
            let shape = scene.object(&hook).and_then(|h| h.attributes.get("shape").cloned());
            assert_eq!(shape.as_deref(), Some(tool_kind.as_str()), "seed {seed}: {tool} on {hook}");
        }
        // The demo's wrench and screwdriver became a wrench and a screwdriver.
        assert_eq!(scene.object(&im.matching.pairs["wrench-a"]).map(|o| o.kind.as_str()), Some("Wrench"));
        assert_eq!(scene.object(&im.matching.pairs["screwdriver-b"]).map(|o| o.kind.as_str()), Some("Screwdriver"));
    }
}

#[test]
fn the_workshop_from_the_command_line() {
    let run = common::htnc(&[
        "imitate",
        "domains/workshop.htn",
        "examples/workshop-demo.json",
        "examples/workshop-scene.json",
        "--demo-scene",
        "examples/workshop-demo-scene.json",
        "--format",
        "json",
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    assert_eq!(json["status"], "found");
    let scene = common::htnc(&[
        "scene",
        "examples/workshop-demo-scene.json",
        "--profile",
        "domains/workshop.scene.json",
        "--seed",
        "1",
    ]);
    assert_eq!(scene.code, 0, "{}", scene.stderr);
    assert_eq!(scene.stdout, read("examples/workshop-scene.json"), "the bundled scene is seed 1's");
}
