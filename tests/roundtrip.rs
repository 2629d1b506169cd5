//! Plan, then explain the plan: EXPLAIN inverts HTN planning on every bundled domain.

mod common;

use htnc::ir::{Fact, GroundTask, Network, TaskKind, TaskTemplate, Term, Value};
use htnc::logic::State;
use proptest::prelude::*;

fn task(d: &htnc::CompiledDomain, name: &str, args: &[&str]) -> Network {
    let id = d.domain.task(htnc::ir::Symbol::intern(name)).expect("task");
    let args = args.iter().map(|a| Term::Const(Value::sym(a))).collect();
    Network::sequence(vec![TaskTemplate { task: id, args, span: Default::default() }])
}

fn fact(pred: &str, args: &[&str]) -> Fact {
    Fact { pred: htnc::ir::Symbol::intern(pred), args: args.iter().map(|a| Value::sym(a)).collect() }
}

#[test]
fn every_compound_task_of_the_toy_domain() {
    let d = common::domain("domains/toy.htn");
    let init = State::new(&d.domain);
    let mut checked = 0;
    for t in &d.domain.tasks {
        if matches!(t.kind, TaskKind::Compound(_)) {
            assert!(common::roundtrip::round_trip(&d, &init, &task(&d, &t.name.as_str(), &[]), None), "{}", t.name);
            checked += 1;
        }
    }
    assert_eq!(checked, 10);
}

/// A random blocks world: each block on the table or on the previous one of its stack.
fn blocks_state() -> impl Strategy<Value = (Vec<&'static str>, Vec<Fact>)> {
    (2usize..=5, prop::collection::vec(any::<bool>(), 5)).prop_map(|(n, stacked)| {
        let names = ["a", "b", "c", "d", "e"];
        let mut facts = vec![fact("handempty", &[])];
        for i in 0..n {
            if i > 0 && stacked[i] {
                facts.push(fact("on", &[names[i], names[i - 1]]));
            } else {
                facts.push(fact("ontable", &[names[i]]));
            }
        }
        (names[..n].to_vec(), facts)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn random_blocks_problems((blocks, facts) in blocks_state(), x in 0usize..5, y in 0usize..6, kind in 0usize..3, seed in any::<u64>()) {
        let d = common::domain("domains/blocks.htn");
        let init = State::from_facts(&d.domain, &facts);
        let b = blocks[x % blocks.len()];
        let dest = if y >= blocks.len() { "table" } else { blocks[y] };
        let goal = match kind {
            0 if dest != b => task(&d, "move", &[b, dest]),
            1 => task(&d, "move", &[b, "table"]),
            _ => task(&d, "get-clear", &[b]),
        };
        common::roundtrip::round_trip(&d, &init, &goal, Some(seed));
    }

    #[test]
    fn random_toy_tasks(which in 0usize..10, seed in any::<u64>()) {
        let d = common::domain("domains/toy.htn");
        let compound: Vec<htnc::ir::SymbolName> = d.domain.tasks.iter().filter(|t| matches!(t.kind, TaskKind::Compound(_))).map(|t| t.name.as_str()).collect();
        let init = State::new(&d.domain);
        prop_assert!(common::roundtrip::round_trip(&d, &init, &task(&d, &compound[which], &[]), Some(seed)));
    }
}

#[test]
fn ground_tasks_are_comparable() {
    // GroundTask equality is what the round trip relies on for leaves.
    let d = common::domain("domains/blocks.htn");
    let id = d.domain.task(htnc::ir::Symbol::intern("!pickup")).expect("task");
    assert_eq!(
        GroundTask { task: id, args: Box::new([Value::sym("a")]) },
        GroundTask { task: id, args: Box::new([Value::sym("a")]) }
    );
}

#[test]
fn generated_monroe_sessions_are_recognised() {
    let dir = common::scratch("monroe");
    let corpus = dir.join("corpus.jsonl");
    let run = common::htnc(&[
        "generate",
        "domains/monroe.htn",
        "examples/monroe-problems.htn",
        "--count",
        "60",
        "--seed",
        "11",
        "-o",
        corpus.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let report = dir.join("report.json");
    let sessions = dir.join("sessions.jsonl");
    let run = common::htnc(&[
        "eval",
        "domains/monroe.htn",
        corpus.to_str().expect("path"),
        "--timeout-per-session",
        "30",
        "-o",
        report.to_str().expect("path"),
        "--sessions-out",
        sessions.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("JSON");
    assert_eq!(report["sessions"], 60);
    assert_eq!(report["completed"], 60, "{report}");
    // The generator interleaves (SHOP2's semantics), and so do EXPLAIN's covering trees: the
    // truth of every session is found, interleaved or not.
    let generated = std::fs::read_to_string(&corpus).expect("corpus");
    let marked = |key: &str| generated.lines().filter(|l| l.contains(&format!("\"{key}\":true"))).count();
    let (sequential, interleaved) = (marked("sequential"), marked("interleaved"));
    assert!(interleaved > 0 && sequential + interleaved <= 60, "{sequential} sequential, {interleaved} interleaved");
    let found = report["truth_in_top_level"]["count"].as_u64().expect("a count") as usize;
    assert_eq!(found, 60, "{found} found, {sequential} sequential: {report}");
    let lines = std::fs::read_to_string(&sessions).expect("sessions");
    for line in lines.lines() {
        let s: serde_json::Value = serde_json::from_str(line).expect("JSON line");
        for key in [
            "id",
            "status",
            "top_level",
            "min_cardinality",
            "truth_in_top_level",
            "truth_in_min_cardinality",
            "seconds",
        ] {
            assert!(s.get(key).is_some(), "missing {key} in {line}");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Plans every problem of an example file with each seed and checks the round trip.
fn round_trip_examples(domain: &str, problems: &str, expected: usize, seeds: &[Option<u64>]) {
    let loaded = common::load(&[common::root().join(domain), common::root().join(problems)]);
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    let d = &loaded.domains[0];
    assert_eq!(loaded.problems.len(), expected);
    for p in &loaded.problems {
        for &seed in seeds {
            let init = State::from_facts(&d.domain, &p.problem.facts);
            assert!(common::roundtrip::round_trip(d, &init, &p.problem.tasks, seed), "{}: no plan", p.problem.name);
        }
    }
}

#[test]
fn monroe_goals_with_random_choices() {
    let seeds: Vec<Option<u64>> = (0..8).map(Some).collect();
    round_trip_examples("domains/monroe.htn", "examples/monroe-problems.htn", 11, &seeds);
}

#[test]
fn baxter_goals_in_a_dock_scene() {
    round_trip_examples("domains/baxter.htn", "examples/baxter-problems.htn", 7, &[None, Some(1), Some(2), Some(3)]);
}

#[test]
fn generated_sessions_are_marked_interleaved_exactly_when_a_node_is_not_one_run() {
    let dir = common::scratch("marks");
    let corpus = dir.join("corpus.jsonl");
    let args = ["generate", "domains/monroe.htn", "examples/monroe-problems.htn", "--count", "80", "--seed", "3"];
    let mut with_output: Vec<&str> = args.to_vec();
    with_output.extend(["-o", corpus.to_str().expect("path")]);
    let run = common::htnc(&with_output);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (mut interleaved, mut contiguous) = (0, 0);
    for line in std::fs::read_to_string(&corpus).expect("corpus").lines() {
        let s: serde_json::Value = serde_json::from_str(line).expect("JSON line");
        let split = split_node(&s["tree"]);
        assert_eq!(s["interleaved"].as_bool(), Some(split), "{line}");
        if split {
            assert_eq!(s["sequential"], false, "{line}");
            interleaved += 1;
        } else {
            contiguous += 1;
        }
    }
    assert!(interleaved > 0 && contiguous > 0, "{interleaved} interleaved, {contiguous} not");
    with_output.extend(["--ordering", "contiguous"]);
    let run = common::htnc(&with_output);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&corpus).expect("corpus");
    assert!(!text.contains("\"interleaved\":true"), "--ordering contiguous never interleaves");
}

/// Whether some node's `leaves` skip a position.
fn split_node(node: &serde_json::Value) -> bool {
    let Some(children) = node.get("children").and_then(|c| c.as_array()) else { return false };
    let leaves: Vec<u64> = node["leaves"].as_array().expect("leaves").iter().filter_map(|v| v.as_u64()).collect();
    leaves.windows(2).any(|w| w[1] != w[0] + 1) || children.iter().any(split_node)
}

/// Plans of the interleaving planner (SHOP2's semantics, the default), explained: each true
/// tree is among the interleaved covering trees, its root a top-level cover. Random problems
/// of the bundled Monroe examples and the partial-order cases, random method choices.
#[test]
fn interleaved_plans_are_explained_with_their_true_trees() {
    let mut problems = Vec::new();
    let sets = [
        ("domains/monroe.htn", "examples/monroe-problems.htn"),
        ("tests/cases/po/pairs.htn", "tests/cases/po/pairs.htn"),
        ("tests/cases/po/crews.htn", "tests/cases/po/crews.htn"),
        ("tests/cases/po/turns.htn", "tests/cases/po/turns.htn"),
    ];
    let loaded: Vec<_> = sets
        .iter()
        .map(|(domain, problems)| {
            let paths = if domain == problems {
                vec![common::root().join(domain)]
            } else {
                vec![common::root().join(domain), common::root().join(problems)]
            };
            let l = common::load(&paths);
            assert!(!l.has_errors(), "{}", common::rendered(&l));
            l
        })
        .collect();
    for (i, l) in loaded.iter().enumerate() {
        problems.extend((0..l.problems.len()).map(|p| (i, p)));
    }
    let config = ProptestConfig { cases: 240, ..ProptestConfig::default() };
    let rng = proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha);
    let mut runner = proptest::test_runner::TestRunner::new_with_rng(config, rng);
    let (planned, interleaved) = (std::cell::Cell::new(0), std::cell::Cell::new(0));
    runner
        .run(&(0..problems.len(), any::<u64>()), |(which, seed)| {
            let (set, p) = problems[which];
            let (l, problem) = (&loaded[set], &loaded[set].problems[p]);
            let d = &l.domains[problem.domain];
            let init = State::from_facts(&d.domain, &problem.problem.facts);
            let ordering = htnc::planner::Ordering::Interleaved;
            if let Some(split) =
                common::roundtrip::round_trip_with(d, &init, &problem.problem.tasks, Some(seed), ordering)
            {
                planned.set(planned.get() + 1);
                interleaved.set(interleaved.get() + usize::from(split));
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(planned.get() >= 200, "only {} plans checked", planned.get());
    assert!(interleaved.get() >= 40, "only {} of {} plans interleave", interleaved.get(), planned.get());
}
