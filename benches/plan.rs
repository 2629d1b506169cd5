//! Planner speed: the bundled blocks problem and, when the corpus is present, Monroe goals.

use std::io::BufRead;

use criterion::{Criterion, criterion_group, criterion_main};
use htnc::ir::{Fact, Network, Symbol, TaskTemplate, Term, Value};
use htnc::logic::State;
use htnc::planner::{Options, plan};

mod common;

fn facts(items: &[serde_json::Value]) -> Vec<Fact> {
    items
        .iter()
        .map(|f| {
            let f = f.as_array().expect("fact");
            Fact {
                pred: Symbol::intern(f[0].as_str().expect("pred")),
                args: f[1..].iter().map(|a| Value::from_json(a).expect("value")).collect(),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let blocks = common::load(&["domains/blocks.htn", "examples/blocks-problem.htn"]);
    let d = &blocks.domains[0].domain;
    let p = &blocks.problems[0].problem;
    c.bench_function("plan/blocks-tower", |b| {
        b.iter(|| plan(d, State::from_facts(d, &p.facts), &p.tasks, &Options::default()).expect("plan"))
    });

    // Rendering a deep plan: every node lists the actions under it (`leaves`), the JSON layout
    // keeps that quadratic in the depth (it was cubic, in bytes and in time).
    let countdown = common::load(&["tests/cases/ok/countdown.htn"]);
    let d = &countdown.domains[0].domain;
    let p = &countdown.problems[0].problem;
    let outcome = plan(d, State::from_facts(d, &p.facts), &p.tasks, &Options::default()).expect("plan");
    c.bench_function("render/plan-json-300-steps", |b| {
        b.iter(|| {
            let view = htnc::output::plan::View { domain: d, problem: "p", outcome: &outcome, stats: None };
            htnc::output::pretty::pretty(&view.json()).expect("plans serialise")
        })
    });

    let Some(dir) = common::corpus("monroe", "plan/monroe-100-goals") else { return };
    let monroe = common::load(&["domains/monroe.htn"]);
    let d = &monroe.domains[0].domain;
    let common: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("common-state.json")).expect("read")).expect("JSON");
    let file = std::fs::File::open(dir.join("monroe-shop3.jsonl")).expect("corpus");
    let problems: Vec<(Vec<Fact>, Network)> = std::io::BufReader::new(file)
        .lines()
        .take(100)
        .map(|l| {
            let s: serde_json::Value = serde_json::from_str(&l.expect("line")).expect("JSON");
            let init: Vec<serde_json::Value> =
                s["init"].as_array().expect("init").iter().chain(&common).cloned().collect();
            let g = s["goal"].as_array().expect("goal");
            let task = d.task(Symbol::intern(g[0].as_str().expect("name"))).expect("task");
            let args = g[1..].iter().map(|a| Term::Const(Value::from_json(a).expect("value"))).collect();
            (facts(&init), Network::sequence(vec![TaskTemplate { task, args, span: Default::default() }]))
        })
        .collect();
    for (name, ordering) in [("", None), ("-contiguous", Some(htnc::planner::Ordering::Contiguous))] {
        let options = Options { ordering, ..Options::default() };
        c.bench_function(&format!("plan/monroe-100-goals{name}"), |b| {
            b.iter(|| {
                for (init, goal) in &problems {
                    plan(d, State::from_facts(d, init), goal, &options).expect("plan");
                }
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
