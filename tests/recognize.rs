//! Online recognition from the command line: `explain --prefix`, `recognize`, `priors`,
//! `explain --parsimony most-probable` and `eval --prefix-curve`, with their JSON contracts.

mod common;

use serde_json::Value;

/// The first `k` actions of the bundled blocks tower, as an observation file.
fn tower_prefix(dir: &std::path::Path, k: usize) -> String {
    let text = std::fs::read_to_string(common::root().join("examples/blocks-tower.json")).expect("example");
    let mut obs: Value = serde_json::from_str(&text).expect("JSON");
    obs["actions"].as_array_mut().expect("actions").truncate(k);
    let path = dir.join(format!("tower-{k}.json"));
    std::fs::write(&path, obs.to_string()).expect("write");
    path.to_str().expect("path").to_string()
}

fn json(args: &[&str]) -> Value {
    let run = common::htnc(args);
    assert_eq!(run.code, 0, "{}", run.stderr);
    serde_json::from_str(&run.stdout).expect("JSON output")
}

fn actions(completion: &Value) -> Vec<String> {
    completion["actions"].as_array().expect("actions").iter().map(Value::to_string).collect()
}

#[test]
fn explain_prefix_marks_the_unfinished_root_and_completes_it() {
    let dir = common::scratch("prefix");
    let obs = tower_prefix(&dir, 3);
    let v = json(&["explain", "domains/blocks.htn", &obs, "--prefix", "--parsimony", "top-level", "--format", "json"]);
    assert_eq!(v["status"], "complete");
    let covers = v["covers"].as_array().expect("covers");
    assert_eq!(v["counts"]["top_level"], covers.len());
    let unfinished: Vec<&Value> =
        covers.iter().filter_map(|c| c["roots"].as_array()?.last()).filter(|r| r["unfinished"] == true).collect();
    let moving_a = unfinished.iter().find(|r| r["task"] == serde_json::json!(["move", "a", null])).expect("(move a _)");
    assert_eq!(moving_a["completion"]["status"], "found");
    assert_eq!(actions(&moving_a["completion"]), ["[\"!stack\",\"a\",\"b\"]"]);
    // Only the last root may be unfinished.
    for c in covers {
        let roots = c["roots"].as_array().expect("roots");
        assert!(roots[..roots.len() - 1].iter().all(|r| r.get("unfinished").is_none()));
    }
    // Without --prefix nothing is unfinished, and the whole tower is explained as before.
    let plain = json(&["explain", "domains/blocks.htn", &obs, "--format", "json"]);
    assert!(!plain.to_string().contains("unfinished"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn recognize_ranks_goals_and_completes_them_deepest_subtask_first() {
    let dir = common::scratch("recognize");
    let obs = tower_prefix(&dir, 1);
    let v = json(&["recognize", "domains/blocks.htn", &obs, "--format", "json"]);
    assert_eq!(v["status"], "complete");
    assert_eq!(v["observations"], 1);
    let goals = v["goals"].as_array().expect("goals");
    assert_eq!(v["counts"]["candidates"], goals.len());
    let p: Vec<f64> = goals.iter().map(|g| g["probability"].as_f64().expect("probability")).collect();
    assert!(p.windows(2).all(|w| w[0] >= w[1]), "{p:?}");
    assert!((p.iter().sum::<f64>() - 1.0).abs() < 1e-9);
    // After `(!unstack c a)`, moving `a` goes on by putting `c` down (the unfinished subtree's
    // own subtask), then picking `a` up and stacking it.
    let a = goals.iter().find(|g| g["task"] == serde_json::json!(["move", "a", null])).expect("(move a _)");
    assert_eq!(a["unfinished"], true);
    assert_eq!(actions(&a["completion"]), ["[\"!putdown\",\"c\"]", "[\"!pickup\",\"a\"]", "[\"!stack\",\"a\",\"b\"]"]);
    let top = json(&["recognize", "domains/blocks.htn", &obs, "--format", "json", "--top", "1"]);
    assert_eq!(top["goals"].as_array().map(Vec::len), Some(1));
    assert_eq!(top["counts"]["candidates"], goals.len());
    let text = common::htnc(&["recognize", "domains/blocks.htn", &obs]);
    assert!(text.stdout.contains("candidate goals") && text.stdout.contains("(move a _)"), "{}", text.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

/// A parameter only a later subtask fixes may reach an axiom with a negation over it: the
/// goal must not be ruled out by `(not (equal ?p ?obj))` failing on the unbound `?obj`.
const LIFTING: &str = "(defdomain lifting (
  (:operator (!walk ?p ?to) ((at ?p ?from)) ((at ?p ?from)) ((at ?p ?to)))
  (:operator (!carry ?p ?obj) ((at ?p ?l) (at ?obj ?l)) () ((held ?p ?obj)))
  (:- (can-lift ?p ?obj) ((not (equal ?p ?obj)) (strong ?p)))
  (:method (fetch ?obj ?from)
           by-helper
           ((can-lift ?p ?obj))
           ((!walk ?p ?from) (!carry ?p ?obj)))))
";

/// `recognize --format json` on a domain text and observations given inline.
fn recognize_inline(name: &str, domain: &str, facts: &str, actions: &str) -> Value {
    let dir = common::scratch(name);
    let domain_file = dir.join("domain.htn");
    std::fs::write(&domain_file, domain).expect("write");
    let obs = dir.join("observations.json");
    std::fs::write(&obs, format!(r#"{{"init": {facts}, "actions": {actions}}}"#)).expect("write");
    let v = json(&["recognize", domain_file.to_str().expect("path"), obs.to_str().expect("path"), "--format", "json"]);
    std::fs::remove_dir_all(&dir).ok();
    v
}

#[test]
fn an_axiom_with_a_negation_over_a_parameter_still_open_keeps_the_goal() {
    let facts = r#"[["at","bob","home"],["strong","bob"],["at","box","shed"]]"#;
    let v = recognize_inline("open-axiom", LIFTING, facts, r#"[["!walk","bob","shed"]]"#);
    let goals = v["goals"].as_array().expect("goals");
    assert_eq!(goals.len(), 1, "{v}");
    assert_eq!(goals[0]["task"], serde_json::json!(["fetch", null, "shed"]));
    assert_eq!(actions(&goals[0]["completion"]), ["[\"!carry\",\"bob\",\"box\"]"]);
}

/// Two intentions the first action leaves open merge into one unfinished node, `(bring _ _)`:
/// shipping the box brings it from the vault, whose key a porter brings first. The goal's one
/// partial tree passes through that node twice.
const KEYS: &str = "(defdomain keys
  ((:operator (!go ?who ?to) ((at ?who ?from)) ((at ?who ?from)) ((at ?who ?to)))
   (:operator (!grab ?who ?obj) ((at ?who ?l) (at ?obj ?l)) ((at ?obj ?l)) ((holding ?who ?obj)))
   (:operator (!drop ?who ?obj) ((holding ?who ?obj) (at ?who ?l)) ((holding ?who ?obj)) ((at ?obj ?l)))
   (:method (ship ?to) () ((bring box ?to)))
   (:method (bring ?obj ?to)
            by-porter ((porter ?p) (at ?obj ?l))
            ((reach ?p ?l) (!grab ?p ?obj) (reach ?p ?to) (!drop ?p ?obj)))
   (:method (reach ?who ?to)
            open ((not (locked ?to))) ((!go ?who ?to))
            locked ((key ?k ?to) (at ?who ?from)) ((bring ?k ?from) (!go ?who ?to)))))
";

#[test]
fn an_unfinished_node_may_stand_twice_on_the_goals_partial_tree() {
    let facts = r#"[["porter","p1"],["porter","p2"],["at","p1","hall"],["at","p2","hall"],["at","key","shed"],
        ["at","rope","shed"],["at","box","vault"],["at","crate","vault"],["locked","vault"],["key","key","vault"]]"#;
    let v = recognize_inline("keys", KEYS, facts, r#"[["!go","p2","shed"]]"#);
    let goals = v["goals"].as_array().expect("goals");
    let ship = goals.iter().find(|g| g["task"] == serde_json::json!(["ship", null])).unwrap_or_else(|| panic!("{v}"));
    let plan = actions(&ship["completion"]);
    assert_eq!(
        plan[..3],
        ["[\"!grab\",\"p2\",\"key\"]", "[\"!go\",\"p2\",\"hall\"]", "[\"!drop\",\"p2\",\"key\"]"],
        "{plan:?}"
    );
    assert!(plan.iter().any(|a| a.contains("\"!grab\"") && a.contains("\"box\"")), "{plan:?}");
}

/// Closing a road takes cones and a guard, in either order or interleaved; the police must
/// come before the cones are placed, so a guard is reduced before the cones even when its first
/// action comes after theirs.
const ROADWORK: &str = "(defdomain roadwork
  ((:operator (!drive ?who ?to) ((at ?who ?from)) ((at ?who ?from)) ((at ?who ?to)))
   (:operator (!cone ?who) ((at ?who ?l)) () ((coned ?l)))
   (:operator (!wave ?who) ((at ?who ?l)) () ((guarded ?l)))
   (:method (close-road ?l) both () (:unordered (cones ?l) (guard ?l)))
   (:method (cones ?l) by-crew ((crew ?c)) ((reach ?c ?l) (!cone ?c)))
   (:method (guard ?l) before-the-cones ((police ?p) (not (coned ?l))) ((reach ?p ?l) (!wave ?p)))
   (:method (reach ?who ?to) there ((at ?who ?to)) () away ((not (at ?who ?to))) ((!drive ?who ?to)))))
";

const ROADWORK_FACTS: &str = r#"[["crew","c1"],["police","p1"],["at","c1","depot"],["at","p1","station"]]"#;

/// The one goal `recognize` finds for these roadwork actions, and its completion.
fn roadwork_goal(name: &str, observed: &str) -> (Value, Vec<String>) {
    let v = recognize_inline(name, ROADWORK, ROADWORK_FACTS, observed);
    let goals = v["goals"].as_array().expect("goals");
    assert_eq!(goals.len(), 1, "{v}");
    (goals[0]["task"].clone(), actions(&goals[0]["completion"]))
}

#[test]
fn several_unfinished_children_interleave_under_one_goal() {
    // Both subtasks started, neither finished: the cones' subtree, unfinished, is not the
    // last child. Each is completed in turn, in the order they started.
    let (task, plan) = roadwork_goal("two-open", r#"[["!drive","c1","site"],["!drive","p1","site"]]"#);
    assert_eq!(task, serde_json::json!(["close-road", "site"]));
    assert_eq!(plan, ["[\"!cone\",\"c1\"]", "[\"!wave\",\"p1\"]"]);
}

#[test]
fn a_finished_child_may_have_a_gap_an_unfinished_sibling_fills() {
    // The cones are done around the guard's first action.
    let (task, plan) = roadwork_goal("gap", r#"[["!drive","c1","site"],["!drive","p1","site"],["!cone","c1"]]"#);
    assert_eq!(task, serde_json::json!(["close-road", "site"]));
    assert_eq!(plan, ["[\"!wave\",\"p1\"]"]);
}

#[test]
fn a_completion_checks_a_precondition_where_the_task_was_reduced() {
    // The guard's precondition held before the cones were placed, not at its first action.
    let (task, plan) = roadwork_goal("reduced", r#"[["!drive","c1","site"],["!cone","c1"],["!drive","p1","site"]]"#);
    assert_eq!(task, serde_json::json!(["close-road", "site"]));
    assert_eq!(plan, ["[\"!wave\",\"p1\"]"]);
}

#[test]
fn explain_prefix_lists_the_leaves_of_interleaved_unfinished_subtrees() {
    let dir = common::scratch("po-prefix");
    let domain = dir.join("roadwork.htn");
    std::fs::write(&domain, ROADWORK).expect("write");
    let obs = dir.join("obs.json");
    let actions = r#"[["!drive","c1","site"],["!drive","p1","site"],["!cone","c1"]]"#;
    std::fs::write(&obs, format!(r#"{{"init": {ROADWORK_FACTS}, "actions": {actions}}}"#)).expect("write");
    let (d, o) = (domain.to_str().expect("path"), obs.to_str().expect("path"));
    let v = json(&["explain", d, o, "--prefix", "--format", "json"]);
    assert_eq!(v["counts"]["cardinality"], 1, "{v}");
    let root = &v["covers"][0]["roots"][0];
    assert_eq!(root["unfinished"], true);
    let children = root["tree"]["children"].as_array().expect("children");
    let leaves: Vec<&Value> = children.iter().map(|c| &c["leaves"]).collect();
    assert_eq!(leaves, [&serde_json::json!([0, 2]), &serde_json::json!([1])], "{root}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn every_prefix_of_every_interleaved_plan_keeps_its_goal() {
    // `turns` can only be done taking turns: after `(!a one)` the rest of `(pair a)` must wait
    // for `(pair b)`, an order the completion search does not try; it must not call the goal
    // impossible for that.
    let dir = common::scratch("interleaved-plans");
    for file in ["tests/cases/po/pairs.htn", "tests/cases/po/turns.htn"] {
        let plans = json(&["plan", file, file, "--all", "100", "--format", "json"]);
        let plans = plans["plans"].as_array().expect("plans");
        assert!(plans.len() >= 2, "{file}");
        for plan in plans {
            let actions = plan["actions"].as_array().expect("actions");
            for k in 1..=actions.len() {
                let obs = dir.join("prefix.json");
                let prefix = Value::Array(actions[..k].to_vec());
                std::fs::write(&obs, format!(r#"{{"init": [], "actions": {prefix}}}"#)).expect("write");
                let v = json(&["recognize", file, obs.to_str().expect("path"), "--format", "json"]);
                let goals = v["goals"].as_array().expect("goals");
                assert!(goals.iter().any(|g| g["task"] == serde_json::json!(["two"])), "{file} after {prefix}: {v}");
            }
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// A corpus of Monroe-like sessions of the bundled examples, generated by planning.
fn corpus(dir: &std::path::Path) -> String {
    let out = dir.join("corpus.jsonl");
    let p = out.to_str().expect("path");
    let run = common::htnc(&[
        "generate",
        "domains/monroe.htn",
        "examples/monroe-problems.htn",
        "--count",
        "30",
        "--seed",
        "7",
        "-o",
        p,
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    p.to_string()
}

#[test]
fn priors_are_learnt_from_true_trees_and_rank_goals() {
    let dir = common::scratch("priors");
    let corpus = corpus(&dir);
    let priors = dir.join("priors.json");
    let p = priors.to_str().expect("path");
    let run = common::htnc(&["priors", "domains/monroe.htn", &corpus, "--limit", "20", "-o", p]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let model: Value = serde_json::from_str(&std::fs::read_to_string(&priors).expect("priors")).expect("JSON");
    assert_eq!(model["format"], "htnc-priors/1");
    assert_eq!(model["sessions"], 20);
    assert!(model["nodes"]["matched"].as_u64().expect("matched") > 20);
    let goals = model["goals"].as_array().expect("goals");
    let total: f64 = goals.iter().map(|g| g["probability"].as_f64().expect("p")).sum();
    assert!((total - 1.0).abs() < 1e-9);
    let counted: f64 = goals.iter().map(|g| g["count"].as_f64().expect("count")).sum();
    assert_eq!(counted, 20.0);
    for m in model["methods"].as_array().expect("methods") {
        let sum: f64 =
            m["branches"].as_array().expect("branches").iter().map(|b| b["probability"].as_f64().expect("p")).sum();
        assert!((sum - 1.0).abs() < 1e-9, "{m}");
    }
    // A held-out session given as a prefix: its goal is ranked, with and without the priors.
    let line = std::fs::read_to_string(&corpus).expect("corpus").lines().nth(25).expect("a session").to_string();
    let mut session: Value = serde_json::from_str(&line).expect("session");
    let n = session["actions"].as_array().expect("actions").len();
    session["actions"].as_array_mut().expect("actions").truncate(n.div_ceil(2));
    let s = dir.join("session.json");
    std::fs::write(&s, session.to_string()).expect("write");
    let s = s.to_str().expect("path");
    let ranked = json(&["recognize", "domains/monroe.htn", s, "--priors", p, "--format", "json"]);
    assert!(ranked["true_goal_rank"].is_u64(), "{ranked}");
    // Where several goals are candidates, the learnt model weighs them otherwise than the
    // uniform one, over the same candidates.
    let probabilities = |v: &Value| -> Vec<String> {
        v["goals"].as_array().expect("goals").iter().map(|g| format!("{} {}", g["task"], g["probability"])).collect()
    };
    let mut compared = false;
    for k in 1..n {
        session["actions"] =
            serde_json::from_str::<Value>(&line).expect("session")["actions"].as_array().expect("actions")[..k].into();
        std::fs::write(s, session.to_string()).expect("write");
        let uniform = json(&["recognize", "domains/monroe.htn", s, "--format", "json"]);
        if uniform["counts"]["candidates"].as_u64() < Some(2) {
            continue;
        }
        let ranked = json(&["recognize", "domains/monroe.htn", s, "--priors", p, "--format", "json"]);
        assert_eq!(uniform["counts"], ranked["counts"]);
        assert_ne!(probabilities(&uniform), probabilities(&ranked));
        compared = true;
        break;
    }
    assert!(compared, "no prefix with two candidates");
    // The same model ranks complete explanations.
    let full = dir.join("full.json");
    let whole: Value = serde_json::from_str(&line).expect("session");
    std::fs::write(&full, serde_json::json!({"init": whole["init"], "actions": whole["actions"]}).to_string())
        .expect("write");
    let f = full.to_str().expect("path");
    let probable =
        json(&["explain", "domains/monroe.htn", f, "--parsimony", "most-probable", "--priors", p, "--format", "json"]);
    assert_eq!(probable["parsimony"], "most-probable");
    assert!(probable["counts"]["selected"].as_u64().expect("selected") >= 1);
    let top = json(&[
        "explain",
        "domains/monroe.htn",
        f,
        "--parsimony",
        "top-level",
        "--format",
        "json",
        "--max-covers",
        "100000",
    ]);
    let chosen = &probable["covers"][0];
    assert!(top["covers"].as_array().expect("covers").contains(chosen));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn priors_of_another_domain_or_format_are_refused_with_a_reason() {
    let dir = common::scratch("bad-priors");
    let obs = tower_prefix(&dir, 2);
    let wrong = dir.join("wrong.json");
    std::fs::write(&wrong, r#"{"format": "something-else", "goals": [], "methods": []}"#).expect("write");
    let run = common::htnc(&["recognize", "domains/blocks.htn", &obs, "--priors", wrong.to_str().expect("path")]);
    assert_ne!(run.code, 0);
    assert!(run.stderr.contains("htnc-priors/1"), "{}", run.stderr);
    let other = dir.join("other.json");
    let text = r#"{"format": "htnc-priors/1", "goals": [],
        "methods": [{"task": "move", "branches": [{"method": 0, "branch": 0, "label": "deliver", "probability": 0.5}]}]}"#;
    std::fs::write(&other, text).expect("write");
    let run = common::htnc(&["recognize", "domains/blocks.htn", &obs, "--priors", other.to_str().expect("path")]);
    assert_ne!(run.code, 0);
    assert!(run.stderr.contains("another domain") && run.stderr.contains("already-there"), "{}", run.stderr);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn eval_scores_every_prefix_and_plots_the_curve() {
    let dir = common::scratch("curve");
    let corpus = corpus(&dir);
    let report = dir.join("report.json");
    let plot = dir.join("curve.svg");
    let run = common::htnc(&[
        "eval",
        "domains/monroe.htn",
        &corpus,
        "--skip",
        "20",
        "--prefix-curve",
        "-o",
        report.to_str().expect("path"),
        "--plot",
        plot.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&report).expect("report")).expect("JSON");
    assert_eq!(v["sessions"], 10);
    let curve = &v["prefix_curve"];
    assert_eq!(curve["sessions"], 10);
    let tenths = curve["tenths"].as_array().expect("tenths");
    assert_eq!(tenths.len(), 10);
    let prefixes: u64 = tenths.iter().map(|t| t["prefixes"].as_u64().expect("prefixes")).sum();
    assert_eq!(curve["prefixes"], prefixes);
    for t in tenths.iter().filter(|t| t["prefixes"] != 0) {
        let (inc, top1, top3) = (t["in_candidates"].as_f64(), t["top1"].as_f64(), t["top3"].as_f64());
        assert!(top1 <= top3 && top3 <= inc && inc <= Some(1.0), "{t}");
        assert!(t["mean_candidates"].as_f64().expect("mean") >= 0.0);
    }
    // The whole plan observed: the goal is a complete explanation of it, so always a candidate.
    assert_eq!(tenths[9]["in_candidates"], 1.0);
    for key in ["precision", "recall", "convergence_rate", "convergence_point"] {
        let x = curve[key].as_f64().expect(key);
        assert!((0.0..=1.0).contains(&x), "{key} = {x}");
    }
    assert!(std::fs::read_to_string(&plot).expect("plot").contains("<svg"));
    assert!(run.stdout.contains("prefix curve"), "{}", run.stdout);
    std::fs::remove_dir_all(&dir).ok();
}

/// On the shared Monroe corpus (skipped with a notice when absent): the sequential sessions
/// among 4001–4040, held out from any training, every prefix recognised. The README records
/// the curve of all 1000; this guards what it measured: the true goal a candidate for at least
/// 90% of the prefixes of sessions whose subtasks do not interleave, and always once the whole
/// plan is observed.
#[test]
fn monroe_prefixes_have_their_goal_among_the_candidates() {
    let Some(dir) = common::corpora("monroe") else { return };
    let d = common::domain("domains/monroe.htn");
    let common_state = htnc::eval::read_facts(&dir.join("common-state.json")).expect("common state");
    let sessions = htnc::eval::read_corpus(&dir.join("monroe-shop3.jsonl"), Some(4030)).expect("corpus");
    // Sequential sessions and interleaved ones (several tasks under way at once).
    let held_out = &sessions[4000..];
    assert!(
        held_out.iter().any(|s| s.sequential == Some(false)) && held_out.iter().any(|s| s.sequential == Some(true))
    );
    let model = htnc::explain::Model::uniform(&d.domain);
    // The bound is generous: this checks what is found, not how fast (README records that).
    let options = htnc::eval::EvalOptions { timeout: Some(std::time::Duration::from_secs(20)), jobs: 0 };
    let curves =
        htnc::eval::curve::prefix_curves(&d.domain, &d.causes, &common_state, held_out, &model, &options, &|| {});
    for c in &curves {
        assert_eq!(c.prefixes.len(), c.actions, "{}", c.id);
        for (k, p) in c.prefixes.iter().enumerate() {
            assert!(p.rank.is_some(), "{}: the goal is not a candidate after {} actions", c.id, k + 1);
        }
    }
}
