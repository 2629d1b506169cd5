//! Scoring plan recognition: exact and up-to-unknown truth, and reasons read from the true tree.

mod common;

use htnc::eval::{EvalOptions, Miss, Outcome, evaluate, read_corpus};

/// `(go ?x ?_y)` leaves `?_y` unknown; `(pair)` has `(!a)` and `(!b)` unordered; `(guarded)`
/// needs `(ready)`, which only holds before the first action.
const DOMAIN: &str = "(defdomain d
  ((:operator (!a) () ((ready)) ())
   (:operator (!b) () () ())
   (:operator (!c ?x) () () ())
   (:method (go ?x ?_y) () ((!c ?x)))
   (:method (pair) () (:unordered (!a) (!b)))
   (:method (both) () ((pair) (pair)))
   (:method (guarded) ((ready)) ((!b)))
   (:method (top) () ((!a) (guarded)))))";

fn outcomes(name: &str, lines: &[serde_json::Value]) -> Vec<Outcome> {
    let d = common::compile("d.htn", DOMAIN);
    let path = common::scratch("eval-truth").join(format!("{name}.jsonl"));
    let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
    std::fs::write(&path, text).expect("write");
    let sessions = read_corpus(&path, None).expect("corpus");
    let options = EvalOptions { timeout: None, jobs: 1 };
    evaluate(&d.domain, &d.causes, &[], &sessions, &options, &|| {})
}

#[test]
fn truth_is_exact_and_up_to_unknown_separately() {
    let session = serde_json::json!({
        "id": "s1", "goal": ["go", "k", "z"], "init": [], "actions": [["!c", "k"]],
        "tree": {"task": ["go", "k", "z"], "children": [["!c", "k"]]}
    });
    let o = &outcomes("exact", &[session])[0];
    assert!(!o.truth_in_top_level && !o.truth_in_min_cardinality, "`?_y` is unknown, so not exactly the goal");
    assert!(o.truth_in_top_level_up_to_unknown);
    assert_eq!(o.miss, Some(Miss::UnknownArguments));
}

#[test]
fn reasons_come_from_the_true_tree_not_from_the_corpus_flags() {
    // Interleaved actions, though the session claims otherwise.
    let interleaved = serde_json::json!({
        "id": "s2", "goal": ["both"], "init": [["ready"]], "actions": [["!a"], ["!a"], ["!b"], ["!b"]],
        "tree": {"task": ["both"], "children": [
            {"task": ["pair"], "children": [["!a"], ["!b"]]},
            {"task": ["pair"], "children": [["!a"], ["!b"]]}]},
        "interleaved": false, "sequential": true
    });
    // `(guarded)` needs `(ready)` in the state before its first action, which `!a` deleted.
    let no_cause = serde_json::json!({
        "id": "s3", "goal": ["top"], "init": [["ready"]], "actions": [["!a"], ["!b"]],
        "tree": {"task": ["top"], "children": [["!a"], {"task": ["guarded"], "children": [["!b"]]}]},
        "interleaved": false, "sequential": true
    });
    let out = outcomes("reasons", &[interleaved, no_cause]);
    assert_eq!(out[0].miss, Some(Miss::Interleaved));
    let missed = out[0].missed.as_ref().expect("the node");
    assert_eq!((missed.task.as_str(), missed.leaves.as_slice()), ("(pair)", &[0, 2][..]));
    assert_eq!(out[1].miss, Some(Miss::NoCause));
    assert_eq!(out[1].missed.as_ref().map(|m| m.task.as_str()), Some("(guarded)"));
}
