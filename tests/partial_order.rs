//! Partial-order decomposition: interleaving in SHOP3's order, the contiguous order, plans
//! listed once, SHOP3's order of axiom answers and the loop check.

mod common;

const PAIRS: &str = "tests/cases/po/pairs.htn";

fn actions(args: &[&str]) -> Vec<Vec<String>> {
    let run = common::htnc(&[args, &["--format", "json"]].concat());
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    json["plans"]
        .as_array()
        .expect("plans")
        .iter()
        .map(|p| p["actions"].as_array().expect("actions").iter().map(|a| a.to_string()).collect::<Vec<_>>().join(" "))
        .map(|line| line.split(' ').map(str::to_string).collect())
        .collect()
}

fn names(plan: &[String]) -> String {
    plan.iter().map(|a| a.replace(['[', ']', '"'], "").replace(',', " ")).collect::<Vec<_>>().join("; ")
}

#[test]
fn the_first_plan_interleaves_ready_tasks_in_shop3s_order() {
    // SHOP3 appends a reduction's first subtasks to the end of its ready list, so the two
    // pairs take turns.
    let first = actions(&["plan", PAIRS, PAIRS]);
    assert_eq!(names(&first[0]), "!a one; !b one; !a two; !b two");
    let contiguous = actions(&["plan", PAIRS, PAIRS, "--ordering", "contiguous"]);
    assert_eq!(names(&contiguous[0]), "!a one; !a two; !b one; !b two");
}

#[test]
fn every_interleaving_is_a_plan_and_each_is_listed_once() {
    let all = actions(&["plan", PAIRS, PAIRS, "--all", "100"]);
    let mut distinct: Vec<String> = all.iter().map(|p| names(p)).collect();
    assert_eq!(distinct.len(), 6, "C(4,2) interleavings: {distinct:?}");
    distinct.sort();
    distinct.dedup();
    assert_eq!(distinct.len(), 6);
    assert_eq!(actions(&["plan", PAIRS, PAIRS, "--all", "100", "--ordering", "contiguous"]).len(), 2);
}

#[test]
fn an_interleaved_node_lists_its_leaves() {
    let run = common::htnc(&["plan", PAIRS, PAIRS, "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    let tree = &json["plans"][0]["tree"];
    assert_eq!(tree["leaves"], serde_json::json!([0, 1, 2, 3]));
    assert_eq!(tree["children"][0]["leaves"], serde_json::json!([0, 2]));
    assert_eq!(tree["children"][1]["leaves"], serde_json::json!([1, 3]));
    let text = common::htnc(&["plan", PAIRS, PAIRS]).stdout;
    assert!(text.contains("(pair a) {0,2} by in-turn") && text.contains("(two) [0,4) by both"), "{text}");
}

#[test]
fn shop3_tries_the_last_axioms_answers_first() {
    let crews = "tests/cases/po/crews.htn";
    assert_eq!(names(&actions(&["plan", crews, crews])[0]), "!send alice");
    assert_eq!(names(&actions(&["plan", crews, crews, "--satisfier-order", "shop3"])[0]), "!send bob");
    assert_eq!(names(&actions(&["plan", crews, crews, "--satisfier-order", "declaration"])[0]), "!send alice");
}

#[test]
fn the_loop_check_ends_a_search_that_circles() {
    let circle = "tests/cases/po/circle.htn";
    let run = common::htnc(&["plan", circle, circle, "--loop-check"]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.starts_with("no plan"), "{}", run.stdout);
    assert!(run.stdout.contains("loop check"), "{}", run.stdout);
    let run = common::htnc(&["plan", circle, circle, "--max-depth", "50"]);
    assert!(run.stdout.contains("depth limit"), "{}", run.stdout);
}

#[test]
fn stats_count_what_the_search_did() {
    let circle = "tests/cases/po/circle.htn";
    let run = common::htnc(&["plan", circle, circle, "--loop-check", "--stats", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    let stats = &json["stats"];
    assert!(stats["loops_pruned"].as_u64() >= Some(1), "{stats}");
    assert!(stats["backtracks"].as_u64() >= Some(1), "{stats}");
    assert!(stats["peak_memory_bytes"].as_u64() > Some(0), "{stats}");
    // Two pairs of two steps: 4 actions and 7 reductions on the way to the first plan.
    let run = common::htnc(&["plan", PAIRS, PAIRS, "--stats"]);
    assert!(
        run.stdout.contains("stats: 11 nodes expanded, 0 backtracks, 0 loops pruned, peak memory "),
        "{}",
        run.stdout
    );
    let plain = common::htnc(&["plan", PAIRS, PAIRS, "--format", "json"]);
    assert!(!plain.stdout.contains("\"stats\""), "only with --stats");
}

#[test]
fn subtree_first_searches_contiguously_then_interleaved_and_counts_both() {
    let turns = "tests/cases/po/turns.htn";
    let nodes = |ordering: &str| {
        let run = common::htnc(&["plan", turns, turns, "--ordering", ordering, "--stats", "--format", "json"]);
        let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
        (json["plans"].as_array().map_or(0, Vec::len), json["stats"]["nodes_expanded"].as_u64().expect("nodes"))
    };
    let (contiguous, interleaved, both) = (nodes("contiguous"), nodes("interleaved"), nodes("subtree-first"));
    assert_eq!((contiguous.0, interleaved.0, both.0), (0, 1, 1), "only taking turns plans");
    assert_eq!(both.1, contiguous.1 + interleaved.1);
    assert_eq!(
        names(&actions(&["plan", turns, turns, "--ordering", "subtree-first"])[0]),
        "!a one; !b one; !a two; !b two"
    );
}
