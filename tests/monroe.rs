//! The Monroe corpus (read from ../shared/corpora; skipped with a notice when absent).

mod common;

use htnc::ir::{Network, Symbol, TaskTemplate, Term, Value};
use htnc::logic::State;
use htnc::planner::{self, Options, Status};

fn goal(d: &htnc::CompiledDomain, goal: &serde_json::Value) -> Network {
    let items = goal.as_array().expect("goal");
    let task = d.domain.task(Symbol::intern(items[0].as_str().expect("name"))).expect("goal task");
    let args = items[1..].iter().map(|a| Term::Const(Value::from_json(a).expect("value"))).collect();
    Network::Task(TaskTemplate { task, args, span: Default::default() })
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
            panic!("{}: the corpus' actions do not replay: {e}", s["id"]);
        }
    }
}
