//! The Baxter domain's forward model refuses what cannot physically happen (each rule one test):
//! a spot already taken, a slot being filled, a slot of a closed drawer. The sequences are
//! replayed through the operators, as EXPLAIN and the imitation trials do.

mod common;

use htnc::explain::ObservationError;
use serde_json::{Value, json};

const I: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn t(x: f64, y: f64, z: f64) -> Value {
    json!([[x], [y], [z]])
}

/// A dock whose drawer is open (or not), a module with one slot, two drives on case spots, a bin
/// with the free spots given; both arms reach everything.
fn init(open: bool, bin_spots: &[Value]) -> Vec<Value> {
    let places = ["dock-case", "dock-case_1", "dock-case_2", "s1", "discard-bin"];
    let mut facts = vec![
        json!(["type", "drawer1", "dockdrawer"]),
        json!(["type", "dock-case", "dockcase"]),
        json!(["type", "m1", "dockmodule"]),
        json!(["type", "s1", "dockslot"]),
        json!(["type", "d1", "cartridge"]),
        json!(["type", "d2", "cartridge"]),
        json!(["part-of", "m1", "drawer1"]),
        json!(["part-of", "s1", "m1"]),
        json!(["at", "drawer1", "dock-case", I, t(if open { 3.6 } else { 0.4 }, 0.0, 0.0)]),
        json!(["at", "d1", "dock-case_1", I, t(0.0, 0.0, 0.05)]),
        json!(["at", "d2", "dock-case_2", I, t(0.0, 0.0, 0.05)]),
        json!(["gripping", 1.0, "nothing"]),
        json!(["gripping", 2.0, "nothing"]),
    ];
    for arm in [1.0, 2.0] {
        facts.extend(places.iter().map(|p| json!(["reachable", arm, p])));
    }
    facts.extend(bin_spots.iter().map(|s| json!(["free-spot", "discard-bin", I, s])));
    facts
}

fn grasp(arm: f64, o: &str) -> Value {
    json!(["!move-arm-and-grasp", arm, o])
}

fn put(arm: f64, place: &str, at: &Value) -> Vec<Value> {
    vec![json!(["!move-grasped-object", arm, place, I, at]), json!(["!release", arm])]
}

/// The step at which the sequence stops applying, and the literal that failed there.
fn refused(init: Vec<Value>, actions: Vec<Value>) -> Option<(usize, String)> {
    let d = common::domain("domains/baxter.htn");
    let text = json!({ "init": init, "actions": actions }).to_string();
    match htnc::explain::observations::read(&htnc::Source::new("obs.json", text), &d.domain) {
        Ok(_) => None,
        Err(errors) => match errors.as_slice() {
            [ObservationError::NotApplicable { step, literal, .. }] => Some((*step, literal.clone())),
            other => panic!("unexpected errors: {other:?}"),
        },
    }
}

#[test]
fn a_spot_once_taken_is_not_free() {
    let spot = t(-1.5, 2.0, 0.6);
    let mut twice = vec![grasp(1.0, "d1")];
    twice.extend(put(1.0, "discard-bin", &spot));
    twice.push(grasp(1.0, "d2"));
    twice.extend(put(1.0, "discard-bin", &spot));
    let (step, literal) = refused(init(true, std::slice::from_ref(&spot)), twice.clone()).expect("refused");
    assert_eq!(step, 4, "the second drive cannot go where the first lies");
    assert!(literal.contains("taken"), "{literal}");
    // Another spot of the bin is fine.
    twice[4] = json!(["!move-grasped-object", 1.0, "discard-bin", I, t(-1.5, 2.5, 0.6)]);
    assert_eq!(refused(init(true, &[spot]), twice), None);
}

#[test]
fn a_slot_being_filled_is_occupied() {
    let at = t(0.0, 0.0, 0.01);
    let actions = vec![
        grasp(1.0, "d1"),
        json!(["!move-grasped-object", 1.0, "s1", I, at]),
        grasp(2.0, "d2"),
        json!(["!move-grasped-object", 2.0, "s1", I, t(0.0, 0.0, 0.02)]),
    ];
    let (step, literal) = refused(init(true, &[]), actions).expect("refused");
    assert_eq!(step, 3, "the first drive is on its way into the slot");
    assert!(literal.contains("occupied"), "{literal}");
}

#[test]
fn nothing_goes_into_or_out_of_a_slot_of_a_closed_drawer() {
    let into = || {
        let mut a = vec![grasp(1.0, "d1")];
        a.extend(put(1.0, "s1", &t(0.0, 0.0, 0.01)));
        a
    };
    let (step, literal) = refused(init(false, &[]), into()).expect("refused");
    assert_eq!(step, 1, "the slot is in the closed drawer");
    assert!(literal.contains("in-closed-drawer"), "{literal}");
    assert_eq!(refused(init(true, &[]), into()), None, "the open drawer's slot takes it");
    // Out of the slot: the drive that went in cannot be taken once the drawer is closed.
    let mut out = into();
    out.extend([grasp(2.0, "drawer1"), json!(["!move-grasped-object", 2.0, "dock-case", I, t(0.4, 0.0, 0.0)])]);
    out.extend([json!(["!release", 2.0]), grasp(1.0, "d1")]);
    let (step, _) = refused(init(true, &[]), out).expect("refused");
    assert_eq!(step, 6, "the drawer closed over the drive");
}

#[test]
fn two_discards_use_two_spots_or_none() {
    let d = common::domain("domains/baxter.htn");
    let plan = |spots: &[Value]| {
        let facts: Vec<String> = init(true, spots)
            .iter()
            .map(|f| {
                let items: Vec<String> = f.as_array().expect("fact").iter().map(sexp).collect();
                format!("({})", items.join(" "))
            })
            .collect();
        let text = format!("(defproblem two baxter ({}) ((discard-object d1) (discard-object d2)))", facts.join(" "));
        let loaded = htnc::load(
            vec![
                htnc::Source::new(
                    "baxter.htn",
                    std::fs::read_to_string(common::root().join("domains/baxter.htn")).expect("domain"),
                ),
                htnc::Source::new("two.htn", text),
            ],
            &htnc::Hooks::builtin(),
        );
        assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
        let p = &loaded.problems[0].problem;
        htnc::planner::plan(
            &d.domain,
            htnc::logic::State::from_facts(&d.domain, &p.facts),
            &p.tasks,
            &Default::default(),
        )
        .expect("plan")
    };
    assert!(plan(&[t(-1.5, 2.0, 0.6)]).plans.is_empty(), "one free spot for two drives");
    let two = plan(&[t(-1.5, 2.0, 0.6), t(-1.5, 2.5, 0.6)]);
    let moves: Vec<String> = two.plans[0]
        .actions
        .iter()
        .filter(|a| d.domain.tasks[a.task.index()].name.as_str() == "!move-grasped-object")
        .map(|a| a.args[3].to_string())
        .collect();
    assert_eq!(moves.len(), 2);
    assert_ne!(moves[0], moves[1], "each drive gets a spot of its own");
}

/// A JSON fact argument as `.htn` text (matrices through the `matrix` and `list` hooks).
fn sexp(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        Value::Array(items) => format!("(matrix (list {}))", items.iter().map(row).collect::<Vec<_>>().join(" ")),
        other => other.to_string(),
    }
}

fn row(v: &Value) -> String {
    format!("(list {})", v.as_array().expect("a row").iter().map(|x| x.to_string()).collect::<Vec<_>>().join(" "))
}
