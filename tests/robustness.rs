//! Random and truncated inputs never make parsing or checking panic.

mod common;

use htnc::{Hooks, Source};
use proptest::prelude::*;

fn parse_and_check(text: &str) {
    let loaded = htnc::load(vec![Source::new("input.htn", text)], &Hooks::builtin());
    // Rendering must not panic either, whatever the spans.
    let _ = common::rendered(&loaded);
}

/// Tokens of the language, so that random inputs get past the reader often.
fn token() -> impl Strategy<Value = &'static str> {
    prop::sample::select(vec![
        "(",
        ")",
        "(",
        ")",
        "defdomain",
        "defproblem",
        ":operator",
        ":method",
        ":-",
        ":unordered",
        "!a",
        "m",
        "?x",
        "?_y",
        "and",
        "or",
        "not",
        "forall",
        "assign",
        "call",
        "+",
        "<",
        "1",
        "2.5",
        "\"s t\"",
        "nil",
        "#|",
        "|#",
        ";c\n",
        " ",
        "\n",
    ])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_do_not_panic(text in "\\PC{0,200}") {
        parse_and_check(&text);
    }

    #[test]
    fn random_token_soup_does_not_panic(tokens in prop::collection::vec(token(), 0..80)) {
        parse_and_check(&tokens.join(" "));
    }

    #[test]
    fn truncated_domains_do_not_panic(cut in 0usize..4000, which in 0usize..3) {
        let files = [common::files("domains", "htn"), common::files("tests/cases/ok", "htn")].concat();
        let text = std::fs::read_to_string(&files[which % files.len()]).expect("read");
        let mut end = cut.min(text.len());
        while !text.is_char_boundary(end) {
            end -= 1;
        }
        parse_and_check(&text[..end]);
    }
}

/// A domain whose `(count N)` plans N actions by right recursion: a tree as deep as the plan.
const COUNTDOWN: &str = include_str!("cases/ok/countdown.htn");

/// Runs `f` on a thread with a 2 MiB stack, as a library caller's thread might have.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    on_stack(2 << 20, f)
}

/// Runs `f` on a thread with a stack of `bytes`.
fn on_stack<T: Send + 'static>(bytes: usize, f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(bytes).spawn(f).expect("spawn").join().expect("no stack overflow")
}

#[test]
fn the_deepest_nesting_the_reader_accepts_parses_on_a_two_megabyte_stack() {
    // The scanner bounds nesting before the parser runs (the parser itself does not probe
    // the stack): one level within the bound parses, one past it is refused with a diagnostic.
    let deepest = 256;
    let nested = |depth: usize| format!("{}x{}", "(".repeat(depth), ")".repeat(depth));
    let (within, past) = on_small_stack(move || {
        let read = |text: String| {
            let loaded = htnc::load(vec![Source::new("deep.htn", text)], &Hooks::builtin());
            common::rendered(&loaded)
        };
        (read(nested(deepest)), read(nested(deepest + 1)))
    });
    assert!(!within.contains("nested more than"), "{within}");
    assert!(past.contains("nested more than"), "{past}");
}

/// The commands that run on the main thread's own stack (`Cli::needs_deep_stack`) handle
/// conditions nested as deep as the reader accepts with a 1 MiB stack.
#[cfg(unix)]
#[test]
fn the_shallow_commands_handle_the_deepest_nesting_on_a_one_megabyte_main_stack() {
    let mut cond = "(p ?x)".to_string();
    for _ in 0..124 {
        cond = format!("(and (r ?x) (or (q ?x) {cond}))");
    }
    let dir = common::scratch("deep-main-stack");
    let domain = dir.join("deep.htn");
    std::fs::write(&domain, format!("(defdomain deep ((:operator (!a ?x) ({cond}) () ((p ?x) (q ?x) (r ?x)))))"))
        .expect("write");
    let path = domain.to_str().expect("path");
    let out = dir.join("hddl");
    for args in [
        vec!["check", path],
        vec!["check", "--format", "json", path],
        vec!["compile", "--emit", "planner", "--format", "json", path],
        vec!["compile", "--emit", "causes", path],
        vec!["export", "hddl", path, "--output", out.to_str().expect("path")],
        vec!["fmt", path],
    ] {
        let run = std::process::Command::new("sh")
            .arg("-c")
            .arg("ulimit -s 1024 && exec \"$0\" \"$@\"")
            .arg(env!("CARGO_BIN_EXE_htnc"))
            .args(&args)
            .output()
            .expect("run htnc");
        assert_eq!(run.status.code(), Some(0), "{args:?}: {}", String::from_utf8_lossy(&run.stderr));
    }
    assert!(std::fs::read_to_string(&domain).expect("read").lines().count() > 124, "formatted in place");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_ten_thousand_step_plan_fits_a_two_megabyte_stack() {
    let plan = on_small_stack(|| {
        let d = common::compile("countdown.htn", COUNTDOWN);
        let task = d.domain.task(htnc::ir::Symbol::intern("count")).expect("count");
        let goal = htnc::ir::TaskTemplate {
            task,
            args: Box::new([htnc::ir::Term::Const(htnc::ir::Value::Int(10_000))]),
            span: Default::default(),
        };
        let network = htnc::ir::Network::sequence(vec![goal]);
        let outcome = htnc::planner::plan(
            &d.domain,
            htnc::logic::State::new(&d.domain),
            &network,
            &htnc::planner::Options::default(),
        )
        .expect("plan");
        let plan = outcome.plans.into_iter().next().expect("a plan");
        // Rendering walks the whole tree too.
        let mut text = String::new();
        htnc::output::trees::tree_text(&d.domain, &plan.trees[0], 0, &mut text);
        (plan.actions.len(), text.lines().count())
    });
    assert_eq!(plan, (10_000, 20_001));
}

#[test]
fn a_five_thousand_action_explanation_fits_a_two_megabyte_stack() {
    let counts = on_small_stack(|| {
        let d = common::compile("countdown.htn", COUNTDOWN);
        let actions: Vec<serde_json::Value> = (0..5_000).map(|i| serde_json::json!(["!tick", 5_000 - i])).collect();
        let obs = common::observations(&d, &serde_json::json!({ "actions": actions }).to_string());
        let e = common::explain(&d, &obs, htnc::explain::Parsimony::MinCardinality);
        let view = htnc::output::explanation::View { domain: &d.domain, causes: &d.causes, obs: &obs, explanation: &e };
        (e.counts.cardinality, view.text().lines().count())
    });
    // The counts, then the cover's tree: 5,000 actions and 5,001 `count` nodes.
    assert_eq!(counts, (Some(1), 5 + 10_001));
}

#[test]
fn a_deep_plan_prints_as_json_in_size_quadratic_in_its_depth() {
    // Each node lists the actions under it, so the JSON is quadratic at best; with one number
    // per line at the node's indentation it was cubic (23 MB here, 704 MB for 1,000 steps).
    let p = "tests/cases/ok/countdown.htn";
    let run = common::htnc(&["plan", p, p, "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    assert!(run.stdout.len() < 2_500_000, "{} bytes", run.stdout.len());
    // The plan's actions, then the tree's actions, each on one line.
    assert_eq!(run.stdout.lines().filter(|l| l.trim_start().starts_with("[\"!tick\", ")).count(), 600);
    assert!(run.stdout.contains("\"leaves\": [0, 1, 2, 3, "), "{}", &run.stdout[..2000]);
}

#[test]
fn a_recursion_that_only_deepens_ends_with_a_depth_limit() {
    let dir = common::scratch("deepening");
    for (name, method) in [("direct", "((r))"), ("left", "((r) (!a))")] {
        let path = dir.join(format!("{name}.htn"));
        let text =
            format!("(defdomain d ((:operator (!a) () () ()) (:method (r) () {method})))\n(defproblem p d () ((r)))");
        std::fs::write(&path, text).expect("write");
        let p = path.to_str().expect("path");
        for extra in [&[][..], &["--timeout", "5"][..]] {
            let run = common::htnc(&[&["plan", p, p, "--format", "json"][..], extra].concat());
            assert_eq!(run.code, 1, "{name} {extra:?}: {}", run.stderr);
            let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
            assert_eq!(json["status"], "depth-limit", "{name} {extra:?}");
        }
        let out = dir.join("out.jsonl");
        let run =
            common::htnc(&["generate", p, p, "--count", "1", "--max-depth", "50", "-o", out.to_str().expect("path")]);
        assert_eq!(run.code, 1, "generate {name}: {}", run.stderr);
        assert!(run.stderr.contains("1000 cut by the depth limit"), "generate {name}: {}", run.stderr);
    }
}

#[test]
fn every_order_of_a_large_unordered_group_is_searched() {
    // Eight unordered steps that only work last to first: the plan is the last of the 8! orders
    // in lexicographic order, beyond any cap on the orders tried.
    let ops: String = (1..=8)
        .map(|i| format!("(:operator (!s{i}) ((ready {i})) ((ready {i})) ((ready {})))", i - 1))
        .collect::<Vec<_>>()
        .join(" ");
    let steps: String = (1..=8).map(|i| format!("(!s{i})")).collect::<Vec<_>>().join(" ");
    let text =
        format!("(defdomain d ({ops} (:method (all) () (:unordered {steps}))))\n(defproblem p d ((ready 8)) ((all)))");
    let d = common::compile("unordered.htn", &text);
    let loaded = htnc::load(vec![htnc::Source::new("unordered.htn", text.as_str())], &Hooks::builtin());
    let p = &loaded.problems[0].problem;
    let outcome = htnc::planner::plan(
        &d.domain,
        htnc::logic::State::from_facts(&d.domain, &p.facts),
        &p.tasks,
        &htnc::planner::Options::default(),
    )
    .expect("plan");
    let plan = outcome.plans.first().expect("the reverse order is found");
    let names: Vec<htnc::ir::SymbolName> =
        plan.actions.iter().map(|a| d.domain.tasks[a.task.index()].name.as_str()).collect();
    assert_eq!(names, ["!s8", "!s7", "!s6", "!s5", "!s4", "!s3", "!s2", "!s1"]);
}

#[test]
fn imitation_refuses_to_plan_an_unknown_argument() {
    let d = common::compile("d.htn", "(defdomain d ((:operator (!a ?x) () () ()) (:method (m ?_x) () ((!a ?_x)))))");
    let m = d.domain.task(htnc::ir::Symbol::intern("m")).expect("m");
    let unknown = htnc::tree::Intention { task: m, args: smallvec::smallvec![None] };
    assert!(matches!(
        htnc::imitation::network(&d, &[unknown]),
        Err(htnc::imitation::ImitationError::UnknownArgument { .. })
    ));
}

#[test]
fn a_relation_without_a_predicate_is_refused_when_read() {
    let errors = htnc::imitation::Scene::from_json(r#"{"objects": [], "relations": [[1, 2]]}"#, &Default::default())
        .expect_err("invalid");
    assert!(errors[0].to_string().contains("predicate name first"), "{}", errors[0]);
}

#[test]
fn axioms_recursing_to_the_depth_limit_fit_a_small_stack() {
    // Each level of axiom recursion nests the continuations of the one above; the evaluator
    // moves to a new stack segment when little is left, so the limit is reported as a
    // diagnostic, not as an overflow, even on a thread with far less stack than 512 levels use.
    let error = on_stack(256 << 10, || {
        let loaded = common::load(&[common::root().join("tests/cases/obs/loop.htn")]);
        let (d, p) = (&loaded.domains[0].domain, &loaded.problems[0].problem);
        let state = htnc::logic::State::from_facts(d, &p.facts);
        htnc::planner::plan(d, state, &p.tasks, &htnc::planner::Options::default()).map(|_| ()).unwrap_err().to_string()
    });
    assert!(error.contains(&htnc::logic::MAX_AXIOM_DEPTH.to_string()), "{error}");
}
