//! The Monroe corpus (read from ../shared/corpora; skipped with a notice when absent).

mod common;

use htnc::ir::{Network, Symbol, TaskTemplate, Term, Value};
use htnc::logic::State;
use htnc::planner::{self, Options, Status};

fn goal(d: &htnc::CompiledDomain, goal: &serde_json::Value) -> Network {
    let items = goal.as_array().expect("goal");
    let task = d.domain.task(Symbol::intern(items[0].as_str().expect("name"))).expect("goal task");
    let args = items[1..].iter().map(|a| Term::Const(Value::from_json(a).expect("value"))).collect();
    Network::sequence(vec![TaskTemplate { task, args, span: Default::default() }])
}

#[test]
fn the_first_100_goals_plan_and_their_actions_replay() {
    let Some((common, sessions)) = common::monroe(100) else { return };
    let d = common::domain("domains/monroe.htn");
    assert_eq!(sessions.len(), 100);
    for s in &sessions {
        let facts = common::monroe_facts(&common, s);
        let options = Options { timeout: Some(std::time::Duration::from_secs(30)), ..Options::default() };
        let outcome = planner::plan(&d.domain, State::from_facts(&d.domain, &facts), &goal(&d, &s["goal"]), &options)
            .expect("plan");
        assert_eq!(outcome.status, Status::Found, "{}: {}", s["id"], s["goal"]);
        let actions = s["actions"]
            .as_array()
            .expect("actions")
            .iter()
            .map(|a| {
                let items = a.as_array().expect("action");
                (
                    Symbol::intern(items[0].as_str().expect("name")),
                    items[1..].iter().map(|v| Value::from_json(v).expect("value")).collect(),
                    None,
                )
            })
            .collect();
        if let Err(e) = htnc::explain::observations::replay(&d.domain, &facts, actions) {
            panic!("{}: the corpus' actions do not replay: {e:?}", s["id"]);
        }
    }
}

fn corpus_paths() -> Option<(std::path::PathBuf, std::path::PathBuf)> {
    let dir = common::corpora("monroe")?;
    Some((dir.join("monroe-shop3.jsonl"), dir.join("common-state.json")))
}

#[test]
fn eval_on_the_first_300_sessions() {
    let Some((corpus, common_state)) = corpus_paths() else { return };
    let d = common::domain("domains/monroe.htn");
    let sessions = htnc::eval::read_corpus(&corpus, Some(300)).expect("corpus");
    let facts = htnc::eval::read_facts(&common_state).expect("common state");
    let options = htnc::eval::EvalOptions { timeout: Some(std::time::Duration::from_secs(10)), jobs: 0 };
    let outcomes = htnc::eval::evaluate(&d.domain, &d.causes, &facts, &sessions, &options, &|| {});
    assert_eq!(outcomes.len(), 300);
    for o in &outcomes {
        assert_eq!(o.status, htnc::eval::Status::Complete, "{}", o.id);
        if o.sequential == Some(true) {
            assert!(o.truth_in_top_level, "{}: the truth of a sequential session is not a top-level cover", o.id);
        }
    }
}

#[test]
fn eval_report_of_the_first_50_sessions() {
    let Some((corpus, common_state)) = corpus_paths() else { return };
    let out = common::scratch("eval-50").join("report.json");
    let run = common::htnc(&[
        "eval",
        "domains/monroe.htn",
        corpus.to_str().expect("path"),
        "--common-state",
        common_state.to_str().expect("path"),
        "--limit",
        "50",
        "--timeout-per-session",
        "10",
        "-o",
        out.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let mut report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).expect("report")).expect("JSON");
    std::fs::remove_file(&out).ok();
    // Timing and memory vary from run to run; the counts must not.
    for key in ["seconds_per_session", "wall_seconds", "peak_memory_bytes"] {
        report.as_object_mut().expect("object").remove(key);
    }
    insta::assert_json_snapshot!("eval_first_50", report);
}

/// The original SHOP2 domain, read as it is, gives every session the counts and verdicts of
/// the hand translation `domains/monroe.htn`.
#[test]
fn the_shop2_domain_read_as_it_is_agrees_with_the_translation() {
    let Some((corpus, common_state)) = corpus_paths() else { return };
    let shop2 = corpus.with_file_name("monroe-domain.shop2");
    let loaded = common::load(std::slice::from_ref(&shop2));
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    let original = &loaded.domains[0];
    let translated = common::domain("domains/monroe.htn");
    let sessions = htnc::eval::read_corpus(&corpus, Some(500)).expect("corpus");
    let facts = htnc::eval::read_facts(&common_state).expect("common state");
    let options = htnc::eval::EvalOptions { timeout: Some(std::time::Duration::from_secs(10)), jobs: 0 };
    let a = htnc::eval::evaluate(&translated.domain, &translated.causes, &facts, &sessions, &options, &|| {});
    let b = htnc::eval::evaluate(&original.domain, &original.causes, &facts, &sessions, &options, &|| {});
    for (x, y) in a.iter().zip(&b) {
        let key = |o: &htnc::eval::Outcome| {
            (o.status, o.top_level.clone(), o.min_cardinality.clone(), o.truth_in_top_level, o.truth_in_min_cardinality)
        };
        assert_eq!(key(x), key(y), "session {}", x.id);
        assert_eq!(x.truth_in_top_level_up_to_unknown, y.truth_in_top_level_up_to_unknown, "session {}", x.id);
    }
    assert_eq!(a.len(), 500);
}
