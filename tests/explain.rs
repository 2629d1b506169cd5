//! EXPLAIN on the paper's examples and the bundled domains.

mod common;

use htnc::explain::Count;

use std::collections::BTreeSet;

use htnc::explain::{Parsimony, Status, tree};

fn set(items: &[&[&str]]) -> BTreeSet<Vec<String>> {
    items.iter().map(|c| c.iter().map(|s| s.to_string()).collect()).collect()
}

#[test]
fn fig_2e_top_level_covers() {
    let d = common::domain("domains/toy.htn");
    let obs = common::observations(&d, r#"{"actions": [["!w1"], ["!w2"], ["!w3"], ["!w4"]]}"#);
    let e = common::explain(&d, &obs, Parsimony::TopLevel);
    assert_eq!(e.status, Status::Complete);
    // <v1, v3> covers the sequence too, but u1 causes it: it is mid-level.
    let expected =
        set(&[&["(u1) [0,4)"], &["(u2) [0,4)"], &["(v1) [0,2)", "(v4) [2,4)"], &["(v2) [0,2)", "(v3) [2,4)"]]);
    assert_eq!(common::cover_set(&d, &e), expected);
    assert_eq!(e.counts.top_level, Some(Count::Small(4)));
    assert_eq!(e.counts.cardinality, Some(1));
    assert_eq!(e.counts.min_cardinality, Some(Count::Small(2)));
}

#[test]
fn gmr_top_level_and_minimum_cardinality_covers() {
    let d = common::domain("domains/toy.htn");
    let obs = common::observations(&d, r#"{"actions": [["!g"], ["!m"], ["!r"], ["!g"], ["!m"], ["!r"]]}"#);
    let tl = common::explain(&d, &obs, Parsimony::TopLevel);
    let expected =
        set(&[&["(t) [0,6)"], &["(!g) [0,1)", "(!m) [1,2)", "(z) [2,6)"], &["(x) [0,4)", "(!m) [4,5)", "(!r) [5,6)"]]);
    assert_eq!(common::cover_set(&d, &tl), expected);
    assert_eq!(d.causes.max_len, 3);
    let mc = common::explain(&d, &obs, Parsimony::MinCardinality);
    assert_eq!(common::cover_set(&d, &mc), set(&[&["(t) [0,6)"]]));
    assert_eq!(
        (&mc.counts.top_level, &mc.counts.min_cardinality, &mc.counts.selected),
        (&Some(Count::Small(3)), &Some(Count::ONE), &Some(Count::ONE))
    );
}

#[test]
fn every_cover_of_the_bundled_examples_is_valid() {
    for (domain, obs) in [
        ("domains/toy.htn", "examples/toy-fig2e.json"),
        ("domains/toy.htn", "examples/toy-gmr.json"),
        ("domains/blocks.htn", "examples/blocks-tower.json"),
    ] {
        let d = common::domain(domain);
        let text = std::fs::read_to_string(common::root().join(obs)).expect("read");
        let o = common::observations(&d, &text);
        let e = common::explain(&d, &o, Parsimony::TopLevel);
        assert!(!e.covers.is_empty(), "{obs}: no cover");
        for cover in &e.covers {
            for &root in cover {
                common::validate::validate(&d, &o, &tree(&d.domain, &d.causes, &o, &e.table, root));
            }
        }
    }
}

#[test]
fn blocks_tower_is_explained_as_two_moves() {
    let d = common::domain("domains/blocks.htn");
    let text = std::fs::read_to_string(common::root().join("examples/blocks-tower.json")).expect("read");
    let o = common::observations(&d, &text);
    let e = common::explain(&d, &o, Parsimony::MinCardinality);
    assert_eq!(common::cover_set(&d, &e), set(&[&["(move a b) [0,4)", "(move c a) [4,6)"]]));
    assert_eq!(e.counts.top_level, Some(Count::Small(2)));
}

#[test]
fn the_three_observation_forms_agree() {
    let d = common::domain("domains/blocks.htn");
    let json = std::fs::read_to_string(common::root().join("examples/blocks-tower.json")).expect("read");
    let from_json = common::observations(&d, &json);
    let sexp = common::source(&common::root().join("examples/blocks-tower.obs"));
    let from_sexp = htnc::explain::observations::read(&sexp, &d.domain).expect("s-expression form");
    assert_eq!(from_json.actions, from_sexp.actions);
    assert_eq!(from_json.states, from_sexp.states);
    // The steps form with the replayed states gives the same explanation.
    let steps: Vec<String> = from_json
        .actions
        .iter()
        .zip(&from_json.states)
        .map(|(a, s)| {
            let facts: Vec<serde_json::Value> = s
                .facts(&d.domain)
                .iter()
                .map(|f| {
                    serde_json::json!(
                        [f.pred.as_str().to_string()]
                            .into_iter()
                            .map(serde_json::Value::from)
                            .chain(f.args.iter().map(|v| serde_json::to_value(v).unwrap()))
                            .collect::<Vec<_>>()
                    )
                })
                .collect();
            let action: Vec<serde_json::Value> =
                std::iter::once(serde_json::Value::from(d.domain.tasks[a.task.index()].name.as_str().to_string()))
                    .chain(a.args.iter().map(|v| serde_json::to_value(v).unwrap()))
                    .collect();
            serde_json::json!({"state": facts, "action": action}).to_string()
        })
        .collect();
    let from_steps = common::observations(&d, &format!("{{\"steps\": [{}]}}", steps.join(",")));
    assert_eq!(from_steps.states[..6], from_json.states[..6]);
    let a = common::explain(&d, &from_json, Parsimony::TopLevel);
    let b = common::explain(&d, &from_steps, Parsimony::TopLevel);
    assert_eq!(common::cover_set(&d, &a), common::cover_set(&d, &b));
}

#[test]
fn a_cover_limit_is_honoured_and_reported() {
    let d = common::domain("domains/toy.htn");
    let obs = common::observations(&d, r#"{"actions": [["!w1"], ["!w2"], ["!w3"], ["!w4"]]}"#);
    let options = htnc::explain::Options { parsimony: Parsimony::TopLevel, max_covers: 2, ..Default::default() };
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, Status::CoverLimit);
    assert_eq!(e.covers.len(), 2);
    assert_eq!(e.counts.top_level, Some(Count::Small(4)), "counts stay exact");
}

#[test]
fn a_timeout_is_honoured_and_reported() {
    let d = common::domain("domains/toy.htn");
    let actions: Vec<String> = (0..400).map(|i| format!("[\"!{}\"]", ["g", "m", "r"][i % 3])).collect();
    let obs = common::observations(&d, &format!("{{\"actions\": [{}]}}", actions.join(",")));
    let options = htnc::explain::Options { timeout: Some(std::time::Duration::from_nanos(1)), ..Default::default() };
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, Status::TimedOut);
    assert_eq!(e.counts.top_level, None, "no count is claimed after a time-out");
}

/// Built-in hooks and a test hook `probe` of this arity that is always true and counts its
/// calls (the count is the second value).
fn counting_probe(arity: usize) -> (htnc::Hooks, std::sync::Arc<std::sync::atomic::AtomicUsize>) {
    let calls = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let mut hooks = htnc::Hooks::builtin();
    let counted = std::sync::Arc::clone(&calls);
    hooks
        .test("probe", htnc::hooks::Arity::exactly(arity), "counts its calls", move |_| {
            counted.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            Ok(true)
        })
        .expect("a new hook name");
    (hooks, calls)
}

/// A domain whose causes all have one child walks no child sequence through the trie: the
/// deadline must still be checked as spans are completed and preconditions evaluated (a slow
/// hook could otherwise hold off a time-out or Ctrl-C for the whole explanation). Each of
/// phase 1's builders is held to it: by spans, with unfinished nodes (`--prefix`), and over
/// interleavings (a partially ordered domain).
#[test]
fn a_timeout_stops_single_child_causes_before_every_precondition_is_evaluated() {
    let unary = "(:operator (!a ?x) () () ()) (:method (p ?x) ((probe ?x)) ((!a ?x)))";
    let unordered = "(:operator (!b) () () ()) (:method (pair) () (:unordered (!b) (!b)))";
    let cases = [("by spans", unary.to_string(), false), ("unfinished", unary.to_string(), true)];
    let interleaved = ("interleaved", format!("{unary} {unordered}"), false);
    for (case, items, prefix) in cases.into_iter().chain([interleaved]) {
        let (hooks, calls) = counting_probe(1);
        let text = format!("(defdomain unary ({items}))");
        let loaded = htnc::load(vec![htnc::Source::new("unary.htn", text)], &hooks);
        let d = loaded.domains.into_iter().next().expect("the domain compiles");
        assert_eq!(d.causes.interleaving(&d.domain).is_some(), case == "interleaved", "{case}");
        let actions: Vec<String> = (0..5000).map(|i| format!("[\"!a\", {i}]")).collect();
        let obs = common::observations(&d, &format!("{{\"actions\": [{}]}}", actions.join(",")));
        let timeout = Some(std::time::Duration::from_nanos(1));
        let options = htnc::explain::Options { timeout, prefix, ..Default::default() };
        let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
        assert_eq!(e.status, Status::TimedOut, "{case}");
        let evaluated = calls.load(std::sync::atomic::Ordering::Relaxed);
        assert!(
            evaluated < 2500,
            "{case}: the precondition was evaluated {evaluated} times of 5000 after the deadline"
        );
    }
}

/// With `--prefix`, a position's unfinished nodes are found apart from its spans: the deadline
/// counts their derivations with the spans' steps, not afresh at each position (a domain with
/// hundreds of unfinished derivations per position, whose spans derive nothing, evaluated the
/// precondition of every one of them for the first 45 positions after a time-out).
#[test]
fn a_timeout_stops_unfinished_derivations_within_a_few_hundred() {
    let (hooks, calls) = counting_probe(0);
    // 200 ways to go on after an `!a`, each checked by the hook; `!b` (never observed) ends.
    let going_on = "(:method (r) ((probe)) ((!a) (r)))".repeat(200);
    let text = format!(
        "(defdomain on ((:operator (!a) () () ()) (:operator (!b) () () ()) {going_on} (:method (r) () ((!b)))))"
    );
    let loaded = htnc::load(vec![htnc::Source::new("on.htn", text)], &hooks);
    let d = loaded.domains.into_iter().next().expect("the domain compiles");
    let actions = vec!["[\"!a\"]"; 5000].join(",");
    let obs = common::observations(&d, &format!("{{\"actions\": [{actions}]}}"));
    let timeout = Some(std::time::Duration::from_nanos(1));
    let options = htnc::explain::Options { timeout, prefix: true, ..Default::default() };
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, Status::TimedOut);
    let evaluated = calls.load(std::sync::atomic::Ordering::Relaxed);
    assert!(evaluated <= 1024, "the precondition was evaluated {evaluated} times after the deadline");
}

#[test]
fn inapplicable_actions_name_the_step_and_the_failed_precondition() {
    let d = common::domain("domains/blocks.htn");
    let source = htnc::Source::new(
        "bad.json",
        r#"{"init": [["ontable", "a"], ["handempty"]], "actions": [["!pickup", "a"], ["!pickup", "a"]]}"#,
    );
    let errs = htnc::explain::observations::read(&source, &d.domain).expect_err("second pickup is not applicable");
    let text = errs[0].to_string();
    assert!(text.contains("action 1") && text.contains("(ontable ?b)"), "{text}");
}

/// Callers explain the same observations on several threads (the Python bindings run work
/// off the interpreter's thread): what they share must stay `Sync`.
#[test]
fn domains_and_observations_can_be_shared_across_threads() {
    fn shared<T: Send + Sync>() {}
    shared::<htnc::CompiledDomain>();
    shared::<htnc::explain::Observations>();
    shared::<htnc::logic::State>();
}

/// JSON readers find an action's place in the text only when the action is wrong; in each
/// form the label still covers that action.
#[test]
fn wrong_actions_are_located_in_every_json_form() {
    let d = common::domain("domains/blocks.htn");
    let state = r#"[["ontable", "a"], ["clear", "a"], ["handempty"]]"#;
    let cases = [
        (format!(r#"{{"init": {state}, "actions": [["!pickup", "a"], ["!pickup", "a"]]}}"#), r#"["!pickup", "a"]"#, 1),
        (format!(r#"{{"init": {state}, "actions": [["!pikup", "a"]]}}"#), r#"["!pikup", "a"]"#, 0),
        (
            format!(r#"{{"steps": [{{"state": {state}, "action": ["!pickup", "a", "b"]}}]}}"#),
            r#"["!pickup", "a", "b"]"#,
            0,
        ),
        (
            r#"{"steps": [{"state": {"objects": {"a": "Block"}, "gripping": ["nothing", "nothing"]}, "task": "fly", "args": ["a"]}]}"#.to_string(),
            r#"{"state": {"objects": {"a": "Block"}, "gripping": ["nothing", "nothing"]}, "task": "fly", "args": ["a"]}"#,
            0,
        ),
    ];
    for (text, action, nth) in &cases {
        let source = htnc::Source::new("bad.json", text.as_str());
        let errs = htnc::explain::observations::read(&source, &d.domain).expect_err("a wrong action");
        let label = miette::Diagnostic::labels(&errs[0]).and_then(|mut l| l.next()).expect("a label");
        let start = text.match_indices(action).nth(*nth).expect("the action in the text").0;
        assert_eq!((label.offset(), label.len()), (start, action.len()), "{text}: {}", errs[0]);
    }
}

/// A SMILE step's argument that is no value is reported at its own place in `args`, whichever
/// it is (the reader once counted from 1 and pointed at the next argument).
#[test]
fn a_bad_smile_argument_is_reported_where_it_stands() {
    let d = common::domain("domains/baxter.htn");
    for (args, bad) in [(r#"[{"x": 1}, "dock-body"]"#, 0), (r#"[2.0, {"x": 1}]"#, 1)] {
        let text = format!(
            r#"{{"steps": [{{"state": {{"objects": {{"dock-body": "DockBody"}}, "gripping": ["nothing", "nothing"]}}, "task": "move arm and grasp", "args": {args}}}]}}"#
        );
        let source = htnc::Source::new("bad.json", text.as_str());
        let errs = htnc::explain::observations::read(&source, &d.domain).expect_err("a bad argument");
        assert!(errs[0].to_string().contains(&format!("$.steps[0].args[{bad}]")), "{args}: {}", errs[0]);
        let label = miette::Diagnostic::labels(&errs[0]).and_then(|mut l| l.next()).expect("a label");
        assert_eq!(&text[label.offset()..label.offset() + label.len()], r#"{"x": 1}"#, "{args}");
    }
}

#[test]
fn every_parsimony_criterion_on_gmr() {
    // Covers: <t> (9 nodes, every chain 2 deep), <g m z> (8 nodes, shortest chain 0) and
    // <x m r> (8 nodes, shortest chain 0); every cover's deepest chain is 2.
    let d = common::domain("domains/toy.htn");
    let obs = common::observations(&d, r#"{"actions": [["!g"], ["!m"], ["!r"], ["!g"], ["!m"], ["!r"]]}"#);
    let t = &["(t) [0,6)"][..];
    let gmz = &["(!g) [0,1)", "(!m) [1,2)", "(z) [2,6)"][..];
    let xmr = &["(x) [0,4)", "(!m) [4,5)", "(!r) [5,6)"][..];
    for (criterion, expected) in [
        (Parsimony::MaxDepth, set(&[t, gmz, xmr])),
        (Parsimony::MinimaxDepth, set(&[t])),
        (Parsimony::MinForestSize, set(&[gmz, xmr])),
        (Parsimony::MaxForestSize, set(&[t])),
        (Parsimony::Irredundancy, set(&[t, gmz, xmr])),
        (Parsimony::MinParameters, set(&[t, gmz, xmr])),
    ] {
        let e = common::explain(&d, &obs, criterion);
        assert_eq!(common::cover_set(&d, &e), expected, "{criterion:?}");
        assert_eq!(e.counts.selected, Some(Count::from(expected.len())), "{criterion:?}");
    }
}

#[test]
fn irredundancy_drops_covers_that_contain_another() {
    // p causes <a b> and <a b c>; r causes <c>. Top-level: <p [0,3)> and <p [0,2), r [2,3)>.
    // The second holds the first as a subsequence (same task, same start), so it is redundant.
    let d = common::compile(
        "irr.htn",
        "(defdomain irr ((:operator (!a) () () ()) (:operator (!b) () () ()) (:operator (!c) () () ())
           (:method (p) () ((!a) (!b))) (:method (p) () ((!a) (!b) (!c))) (:method (r) () ((!c)))))",
    );
    let obs = common::observations(&d, r#"{"actions": [["!a"], ["!b"], ["!c"]]}"#);
    let all = common::explain(&d, &obs, Parsimony::TopLevel);
    assert_eq!(common::cover_set(&d, &all), set(&[&["(p) [0,3)"], &["(p) [0,2)", "(r) [2,3)"]]));
    let irr = common::explain(&d, &obs, Parsimony::Irredundancy);
    assert_eq!(common::cover_set(&d, &irr), set(&[&["(p) [0,3)"]]));
}

/// Two causes for every pair of `!a`: the number of top-level covers of n actions grows like
/// 2^(n/2). Covers are tilings by pairs (two ways each) and single actions, no two singles
/// side by side (that window has a cause).
fn pairs_count(n: usize) -> num_bigint::BigUint {
    use num_bigint::BigUint;
    // a: tilings of a prefix ending in a pair (or empty), b: ending in a single action.
    let (mut a, mut b): (Vec<BigUint>, Vec<BigUint>) = (vec![BigUint::from(1u8)], vec![BigUint::from(0u8)]);
    for i in 1..=n {
        let pair = if i >= 2 { (&a[i - 2] + &b[i - 2]) * 2u8 } else { BigUint::from(0u8) };
        b.push(a[i - 1].clone());
        a.push(pair);
    }
    &a[n] + &b[n]
}

#[test]
fn cover_counts_stay_exact_beyond_128_bits() {
    let d = common::compile(
        "pairs.htn",
        "(defdomain pairs ((:operator (!a) () () ()) (:method (p) () ((!a) (!a))) (:method (q) () ((!a) (!a)))))",
    );
    for n in [1usize, 2, 3, 4, 7, 12, 300] {
        let actions = vec![serde_json::json!(["!a"]); n];
        let obs = common::observations(&d, &serde_json::json!({ "actions": actions }).to_string());
        let options = htnc::explain::Options { parsimony: Parsimony::TopLevel, max_covers: 10, ..Default::default() };
        let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
        let want = pairs_count(n);
        assert_eq!(e.counts.top_level.as_ref().map(|c| c.to_string()), Some(want.to_string()), "n = {n}");
        if n == 300 {
            assert!(want.bits() > 140, "the test needs a count past 128 bits");
            assert_eq!(e.status, htnc::explain::Status::CoverLimit);
            let view =
                htnc::output::explanation::View { domain: &d.domain, causes: &d.causes, obs: &obs, explanation: &e };
            let json = serde_json::to_string(&view.json()).expect("JSON");
            assert!(json.contains(&format!("\"top_level\":{want}")), "an integer in JSON");
        }
    }
}

#[test]
fn the_cli_writes_counts_past_128_bits_as_json_integers_with_and_without_timings() {
    let dir = common::scratch("big-counts");
    let domain = dir.join("pairs.htn");
    std::fs::write(
        &domain,
        "(defdomain pairs ((:operator (!a) () () ()) (:method (p) () ((!a) (!a))) (:method (q) () ((!a) (!a)))))",
    )
    .expect("write");
    let obs = dir.join("obs.json");
    std::fs::write(&obs, serde_json::json!({ "actions": vec![["!a"]; 300] }).to_string()).expect("write");
    let (d, o) = (domain.to_str().expect("path"), obs.to_str().expect("path"));
    let args = ["explain", d, o, "--parsimony", "top-level", "--max-covers", "3", "--format", "json"];
    for extra in [None, Some("--timings")] {
        let run = common::htnc(&[&args[..], extra.as_slice()].concat());
        assert_eq!(run.code, 0, "{extra:?}: {}", run.stderr);
        assert!(run.stdout.contains(&format!("\"top_level\": {},", pairs_count(300))), "{extra:?}");
        assert_eq!(run.stdout.contains("\"timings\": {"), extra.is_some());
    }
}

/// A nullable task that can also be empty through its own recursion (`c → () | c c c !p`) has
/// astronomically many ways of being empty; one suffices for a ground task (a fuzz find).
#[test]
fn recursive_nullable_tasks_are_checked_for_emptiness_once() {
    let d = common::compile(
        "nullable.htn",
        "(defdomain nullable ((:operator (!p) () () ()) (:method (c) () ()) (:method (c) () ((c) (c) (c) (!p)))))",
    );
    let obs = common::observations(&d, r#"{"actions": [["!p"], ["!p"]]}"#);
    let options = htnc::explain::Options { parsimony: Parsimony::TopLevel, ..Default::default() };
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, htnc::explain::Status::Complete);
    // A c over each `!p`, or one c over both (the first under a c that is its first child).
    assert_eq!(common::cover_set(&d, &e), set(&[&["(c) [0,1)", "(c) [1,2)"], &["(c) [0,2)"]]));
    assert_eq!(e.counts.top_level, Some(htnc::explain::Count::from(2usize)));
}

#[test]
fn a_task_that_needs_itself_to_be_empty_is_not_followed_down() {
    // The recursive method is tried first and its own first children are `c` again: checking
    // them one by one, 64 levels deep, would take 3^64 steps.
    let d = common::compile(
        "self-nullable.htn",
        "(defdomain nullable ((:operator (!p) () () ()) (:method (c) () ((c) (c) (c) (!p))) (:method (c) () ())))",
    );
    let obs = common::observations(&d, r#"{"actions": [["!p"]]}"#);
    let options = htnc::explain::Options { parsimony: Parsimony::TopLevel, ..Default::default() };
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, htnc::explain::Status::Complete);
    assert_eq!(common::cover_set(&d, &e), set(&[&["(c) [0,1)"]]));
    let d = common::compile(
        "self-nullable.htn",
        "(defdomain nullable ((:operator (!p) () () ()) (:method (c) () ((c) (c) (c))) (:method (c) () ()) (:method (t) () ((c) (!p)))))",
    );
    let obs = common::observations(&d, r#"{"actions": [["!p"]]}"#);
    let e = htnc::explain::explain(&d.domain, &d.causes, &obs, &options).expect("explain");
    assert_eq!(e.status, htnc::explain::Status::Complete);
    assert!(common::cover_set(&d, &e).contains(&vec!["(t) [0,1)".to_string()]), "{:?}", common::cover_set(&d, &e));
}
