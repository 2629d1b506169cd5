//! What users run besides single explanations: compiling each bundled domain (parse, check,
//! CAUSES), imitating the bundled dock demonstration, and evaluating a 500-session slice of the
//! Monroe corpus.

use criterion::{Criterion, criterion_group, criterion_main};
use htnc::imitation::{self, Profile, Scene};
use htnc::{Hooks, Source, eval, planner};

mod common;

fn compile(c: &mut Criterion) {
    for name in ["toy", "blocks", "baxter", "monroe", "workshop"] {
        let source = Source::read(std::path::Path::new(&format!("domains/{name}.htn"))).expect("read");
        c.bench_function(&format!("compile/{name}"), |b| {
            b.iter(|| {
                let loaded = htnc::load(vec![source.clone()], &Hooks::builtin());
                assert!(!loaded.has_errors());
                loaded
            })
        });
    }
}

fn imitate(c: &mut Criterion) {
    let loaded = common::load(&["domains/baxter.htn"]);
    let d = &loaded.domains[0];
    let demo = Source::read(std::path::Path::new("examples/dock-demo.json")).expect("demo");
    let obs = htnc::explain::observations::read(&demo, &d.domain).expect("observations");
    let profile =
        Profile::from_json(&std::fs::read_to_string("domains/baxter.scene.json").expect("profile")).expect("profile");
    let json: serde_json::Value = serde_json::from_str(&demo.text).expect("json");
    let demo_scene = imitation::demo::scene(&json, &profile).expect("demo scene");
    let scene_text = std::fs::read_to_string("examples/dock-scene.json").expect("scene");
    let scene = Scene::from_json(&scene_text, &profile).expect("scene");
    let options = planner::Options::default();
    c.bench_function("imitate/dock-demo", |b| {
        b.iter(|| imitation::imitate(d, &obs, &demo_scene, &scene, &profile, &options).expect("imitate"))
    });
}

fn evaluate(c: &mut Criterion) {
    let Some(dir) = common::corpus("monroe", "the Monroe evaluation") else { return };
    let loaded = common::load(&["domains/monroe.htn"]);
    let d = &loaded.domains[0];
    let common_state = eval::read_facts(&dir.join("common-state.json")).expect("common state");
    let sessions = eval::read_corpus(&dir.join("monroe-shop3.jsonl"), Some(500)).expect("corpus");
    let options = eval::EvalOptions { timeout: Some(std::time::Duration::from_secs(1)), jobs: 0 };
    let mut group = c.benchmark_group("eval");
    group.sample_size(10);
    group.bench_function("monroe-500-sessions", |b| {
        b.iter(|| eval::evaluate(&d.domain, &d.causes, &common_state, &sessions, &options, &|| {}))
    });
    group.finish();
}

criterion_group!(benches, compile, imitate, evaluate);
criterion_main!(benches);
