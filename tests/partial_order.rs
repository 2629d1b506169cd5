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

/// A random small domain of primitives `!pK` (no preconditions, each leaving a fact) and
/// compound tasks `cK`, each method an ordered or unordered list of children.
fn random_domain(methods: &[(u8, bool, Vec<u8>)]) -> String {
    let mut items: Vec<String> = (0..3).map(|p| format!("(:operator (!p{p}) () () ((done p{p})))")).collect();
    for (task, unordered, children) in methods {
        let kids: Vec<String> = children
            .iter()
            .map(|&c| if c % 3 == 0 { format!("(c{})", (c / 3) % 3) } else { format!("(!p{})", c % 3) })
            .collect();
        let list =
            if *unordered { format!("(:unordered {})", kids.join(" ")) } else { format!("({})", kids.join(" ")) };
        items.push(format!("(:method (c{}) m{} () {list})", task % 3, items.len()));
    }
    format!("(defdomain random ({}))\n(defproblem p random () ((c0)))", items.join("\n"))
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(200))]
    /// Every plan of the interleaving planner verifies against the domain's ordering
    /// constraints, none is listed twice, and every contiguous plan is among them.
    #[test]
    fn interleaved_plans_verify_and_include_the_contiguous_ones(
        methods in proptest::collection::vec(
            (0u8..3, proptest::bool::ANY, proptest::collection::vec(0u8..9, 1..4)), 1..5),
    ) {
        use htnc::planner::{Options, Ordering, Status};
        let text = random_domain(&methods);
        let loaded = htnc::load(vec![htnc::Source::new("random.htn", text.as_str())], &htnc::Hooks::builtin());
        if loaded.has_errors() || loaded.problems.is_empty() {
            return Ok(());
        }
        let (d, p) = (&loaded.domains[0].domain, &loaded.problems[0].problem);
        let run = |ordering| {
            let options = Options {
                plans: 50,
                ordering: Some(ordering),
                max_depth: Some(6),
                timeout: Some(std::time::Duration::from_secs(2)),
                ..Options::default()
            };
            htnc::planner::plan_problem(d, p, &options).expect("plan")
        };
        let interleaved = run(Ordering::Interleaved);
        if interleaved.status == Status::TimedOut || interleaved.plans.len() == 50 {
            return Ok(());
        }
        let text_of = |plan: &htnc::planner::Plan| htnc::output::ipc::plans(d, p, std::slice::from_ref(plan)).expect("IPC");
        let mut seen = Vec::new();
        for plan in &interleaved.plans {
            let ipc = text_of(plan);
            let hierarchy = htnc::verify::plans(&htnc::Source::new("plan", ipc.as_str())).expect("readable");
            let violations = htnc::verify::verify(d, p, &hierarchy[0]);
            proptest::prop_assert!(violations.is_empty(), "{text}\n{ipc}\n{violations:?}");
            proptest::prop_assert!(!seen.contains(&ipc), "listed twice:\n{ipc}");
            seen.push(ipc);
        }
        for plan in &run(Ordering::Contiguous).plans {
            proptest::prop_assert!(seen.contains(&text_of(plan)), "{text}\na contiguous plan the interleaved search missed");
        }
    }
}

#[test]
fn explain_covers_interleaved_actions_and_reports_its_bound() {
    let dir = common::scratch("interleave-bound");
    let obs = dir.join("obs.json");
    std::fs::write(&obs, r#"{"actions": [["!a", "one"], ["!b", "one"], ["!a", "two"], ["!b", "two"]]}"#)
        .expect("write");
    let explain = |extra: &[&str]| {
        let path = obs.to_str().expect("path");
        let mut args =
            vec!["explain", "tests/cases/po/pairs.htn", path, "--format", "json", "--parsimony", "top-level"];
        args.extend_from_slice(extra);
        let run = common::htnc(&args);
        assert_eq!(run.code, 0, "{}", run.stderr);
        serde_json::from_str::<serde_json::Value>(&run.stdout).expect("JSON")
    };
    // Unbounded: `(two)` covers all four actions, its `(pair a)` the interleaved {0, 2}.
    let free = explain(&[]);
    assert_eq!((free["status"].as_str(), free["interleave_bound"].is_null()), (Some("complete"), true), "{free}");
    assert_eq!(free["counts"]["top_level"], 2, "{free}");
    let two =
        free["covers"].as_array().expect("covers").iter().find(|c| c["roots"].as_array().is_some_and(|r| r.len() == 1));
    let tree = &two.expect("a single-root cover")["roots"][0]["tree"];
    assert_eq!(tree["task"], serde_json::json!(["two"]));
    assert_eq!(tree["children"][0]["leaves"], serde_json::json!([0, 2]), "{tree}");
    // One other observation inside a node is enough for these covers (the status still says
    // that pairs reaching further were left out unexamined); none is not, and the status says so.
    let one = explain(&["--max-interleave", "1"]);
    assert_eq!((one["status"].as_str(), one["interleave_bound"].as_u64()), (Some("interleave-bound"), Some(1)));
    assert_eq!(one["counts"]["top_level"], 2, "{one}");
    let none = explain(&["--max-interleave", "0"]);
    assert_eq!(
        (none["status"].as_str(), none["interleave_bound"].as_u64()),
        (Some("interleave-bound"), Some(0)),
        "{none}"
    );
    assert_eq!(none["counts"]["top_level"], 1, "{none}");
    std::fs::remove_dir_all(&dir).ok();
}
