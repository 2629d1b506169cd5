//! Golden tests of the real binary: the compiled tables of every bundled domain, exit codes.

mod common;

#[test]
fn compiled_tables_of_every_domain() {
    let domains = common::files("domains", "htn");
    assert!(!domains.is_empty());
    for domain in domains {
        let rel = domain.strip_prefix(common::root()).expect("inside repo").display().to_string();
        let name = domain.file_stem().and_then(|s| s.to_str()).expect("name").to_string();
        for emit in ["planner", "causes"] {
            for format in ["text", "json"] {
                let run = common::htnc(&["compile", &rel, "--emit", emit, "--format", format]);
                assert_eq!(run.code, 0, "compile {rel} --emit {emit}: {}", run.stderr);
                insta::assert_snapshot!(format!("compile__{name}__{emit}__{format}"), run.stdout);
            }
        }
    }
}

#[test]
fn every_domain_and_example_problem_checks_clean() {
    let mut args = vec!["check".to_string()];
    for dir in ["domains", "examples"] {
        for f in common::files(dir, "htn") {
            args.push(f.strip_prefix(common::root()).expect("inside repo").display().to_string());
        }
    }
    let run = common::htnc(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(run.code, 0, "{}", run.stderr);
    // Notes (advice) are allowed, warnings are not.
    let loaded = common::load(&args[1..].iter().map(|a| common::root().join(a)).collect::<Vec<_>>());
    let loud: Vec<_> = loaded
        .diagnostics
        .iter()
        .filter(|(_, d)| miette::Diagnostic::severity(d) != Some(miette::Severity::Advice))
        .collect();
    assert!(loud.is_empty(), "warnings on bundled files:\n{}", run.stderr);
}

#[test]
fn check_exit_codes() {
    assert_eq!(common::htnc(&["check", "tests/cases/ok/shop2-shorthands.htn"]).code, 0);
    let broken = common::htnc(&["check", "tests/cases/err/many-errors.htn"]);
    assert_eq!(broken.code, 1);
    assert!(broken.stderr.contains("htnc::check::unknown_task"), "{}", broken.stderr);
    assert!(!broken.stderr.contains('\u{1b}'), "colour in piped output");
    assert_eq!(common::htnc(&["check"]).code, 2, "usage error");
    assert_eq!(common::htnc(&["check", "no/such/file.htn"]).code, 2);
    // Warnings alone do not fail a check.
    assert_eq!(common::htnc(&["check", "tests/cases/err/undefined-predicate.htn"]).code, 0);
}

#[test]
fn check_json_gives_every_diagnostic_with_its_positions() {
    let broken = common::htnc(&["check", "--format", "json", "tests/cases/err/many-errors.htn"]);
    assert_eq!(broken.code, 1);
    let report: serde_json::Value = serde_json::from_str(&broken.stdout).expect("JSON on stdout");
    assert_eq!(report["ok"], false);
    let text = common::htnc(&["check", "tests/cases/err/many-errors.htn"]);
    let in_text = text.stderr.matches("htnc::").count();
    assert_eq!(report["diagnostics"].as_array().expect("diagnostics").len(), in_text, "as many as in text");
    insta::assert_snapshot!("check__many_errors__json", broken.stdout);

    let warned = common::htnc(&["check", "--format", "json", "tests/cases/err/undefined-predicate.htn"]);
    assert_eq!(warned.code, 0, "warnings alone do not fail");
    let report: serde_json::Value = serde_json::from_str(&warned.stdout).expect("JSON");
    assert_eq!(report["ok"], true);
    assert_eq!(report["diagnostics"][0]["severity"], "warning");

    let clean = common::htnc(&["check", "--format", "json", "domains/blocks.htn", "examples/blocks-problem.htn"]);
    assert_eq!(clean.code, 0);
    let report: serde_json::Value = serde_json::from_str(&clean.stdout).expect("JSON");
    assert_eq!(report["domains"][0]["name"], "blocks");
    assert_eq!(report["problems"][0]["domain"], "blocks");
    assert_eq!(common::htnc(&["check", "--format", "dot", "domains/blocks.htn"]).code, 2);
}

#[test]
fn explanations_of_the_bundled_examples() {
    for (name, domain, obs) in [
        ("toy-fig2e", "domains/toy.htn", "examples/toy-fig2e.json"),
        ("toy-gmr", "domains/toy.htn", "examples/toy-gmr.json"),
        ("blocks-tower", "domains/blocks.htn", "examples/blocks-tower.json"),
        ("blocks-tower-sexp", "domains/blocks.htn", "examples/blocks-tower.obs"),
    ] {
        for parsimony in ["top-level", "min-cardinality"] {
            for format in ["text", "json", "dot"] {
                let run = common::htnc(&["explain", domain, obs, "--parsimony", parsimony, "--format", format]);
                assert_eq!(run.code, 0, "{name}: {}", run.stderr);
                insta::assert_snapshot!(format!("explain__{name}__{parsimony}__{format}"), run.stdout);
            }
        }
    }
}

#[test]
fn explain_json_has_the_documented_keys() {
    let run = common::htnc(&["explain", "domains/toy.htn", "examples/toy-gmr.json", "--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    assert_eq!(json["status"], "complete");
    assert_eq!(json["observations"], 6);
    assert_eq!(json["counts"]["top_level"], 3);
    assert_eq!(json["counts"]["min_cardinality"], 1);
    assert_eq!(json["parsimony"], "min-cardinality");
    let root = &json["covers"][0]["roots"][0];
    assert_eq!(root["task"], serde_json::json!(["t"]));
    assert_eq!((root["start"].as_u64(), root["end"].as_u64()), (Some(0), Some(6)));
    assert_eq!(root["tree"]["children"][0]["children"][0], serde_json::json!(["!g"]));
}

#[test]
fn explain_reports_bad_observations() {
    let run = common::htnc(&["explain", "domains/blocks.htn", "tests/cases/obs/not-applicable.json"]);
    assert_eq!(run.code, 1);
    insta::assert_snapshot!("explain__not_applicable", run.stderr);
    let run = common::htnc(&["explain", "domains/blocks.htn", "tests/cases/obs/unknown-action.obs"]);
    assert_eq!(run.code, 1);
    insta::assert_snapshot!("explain__unknown_action", run.stderr);
    let run = common::htnc(&["explain", "domains/blocks.htn", "tests/cases/obs/typo-key.json"]);
    assert_eq!(run.code, 1);
    insta::assert_snapshot!("explain__typo_key", run.stderr);
}

#[test]
fn plans_of_the_bundled_problems() {
    for (name, domain, problem) in [
        ("blocks", "domains/blocks.htn", "examples/blocks-problem.htn"),
        ("toy", "domains/toy.htn", "examples/toy-problem.htn"),
    ] {
        for format in ["text", "json", "dot"] {
            let run = common::htnc(&["plan", domain, problem, "--format", format]);
            assert_eq!(run.code, 0, "{name}: {}", run.stderr);
            insta::assert_snapshot!(format!("plan__{name}__{format}"), run.stdout);
        }
    }
    let run = common::htnc(&[
        "plan",
        "domains/blocks.htn",
        "examples/blocks-problem.htn",
        "--final-state",
        "--format",
        "json",
    ]);
    insta::assert_snapshot!("plan__blocks__final_state", run.stdout);
}

#[test]
fn plan_failures_say_where_the_search_got_stuck() {
    let run = common::htnc(&["plan", "domains/blocks.htn", "examples/blocks-impossible.htn"]);
    assert_eq!(run.code, 1);
    insta::assert_snapshot!("plan__impossible", run.stdout);
    let json = common::htnc(&["plan", "domains/blocks.htn", "examples/blocks-impossible.htn", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&json.stdout).expect("JSON");
    assert_eq!(v["status"], "no-plan");
    assert_eq!(v["failure"]["top_level"], serde_json::json!(["move", "a", "a"]));
    let depth = common::htnc(&[
        "plan",
        "domains/blocks.htn",
        "examples/blocks-problem.htn",
        "--max-depth",
        "1",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(&depth.stdout).expect("JSON");
    assert_eq!(v["status"], "depth-limit");
}

#[test]
fn random_plans_are_reproducible_and_all_finds_several() {
    let args =
        ["plan", "domains/blocks.htn", "examples/blocks-problem.htn", "--random", "--seed", "42", "--format", "json"];
    assert_eq!(common::htnc(&args).stdout, common::htnc(&args).stdout);
    let all = common::htnc(&["plan", "domains/toy.htn", "examples/toy-problem.htn", "--all", "5", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(&all.stdout).expect("JSON");
    // u1 has one method and t has one: exactly one plan exists.
    assert_eq!(v["plans"].as_array().map(Vec::len), Some(1));
    assert_eq!(v["status"], "found");
}

#[test]
fn generated_sessions_are_explained_with_their_goal() {
    let dir = common::scratch("generate");
    let out = dir.join("corpus.jsonl");
    let run = common::htnc(&[
        "generate",
        "domains/blocks.htn",
        "examples/blocks-goals.htn",
        "--count",
        "20",
        "--seed",
        "3",
        "-o",
        out.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let text = std::fs::read_to_string(&out).expect("corpus");
    let d = common::domain("domains/blocks.htn");
    assert_eq!(text.lines().count(), 20);
    for line in text.lines() {
        let s: serde_json::Value = serde_json::from_str(line).expect("JSON line");
        for key in ["id", "goal", "tree", "actions", "init"] {
            assert!(s.get(key).is_some(), "missing {key}");
        }
        let obs =
            common::observations(&d, &serde_json::json!({"init": s["init"], "actions": s["actions"]}).to_string());
        common::roundtrip::recovered(&d, &obs, &[common::tree_from_json(&d, &s["tree"], &mut 0)]);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failing_hook_names_itself_its_call_site_and_its_values() {
    let run = common::htnc(&["explain", "tests/cases/obs/reach.htn", "tests/cases/obs/reach-bad-position.json"]);
    assert_eq!(run.code, 1);
    assert!(run.stderr.contains("htnc::eval::hook_failed"), "{}", run.stderr);
    insta::assert_snapshot!("explain__hook_failed", run.stderr);
}

#[test]
fn axiom_recursion_is_reported_not_overflowed() {
    let run = common::htnc(&["plan", "tests/cases/obs/loop.htn", "tests/cases/obs/loop.htn"]);
    assert_eq!(run.code, 1, "{}", run.stderr);
    assert!(run.stderr.contains("htnc::eval::axiom_recursion"), "{}", run.stderr);
}

#[test]
fn timings_say_where_the_time_went() {
    let run =
        common::htnc(&["explain", "domains/baxter.htn", "examples/dock-demo.json", "--timings", "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    for phase in ["read", "compile", "explain", "render"] {
        assert!(json["timings"][phase].as_f64().is_some_and(|s| s >= 0.0), "{phase}: {}", json["timings"]);
    }
    assert!(json["covers"].is_array(), "the explanation is still there");
    let run = common::htnc(&["plan", "domains/blocks.htn", "examples/blocks-problem.htn", "--timings"]);
    let last = run.stdout.lines().last().unwrap_or_default();
    assert!(last.starts_with("timings: read ") && last.contains(", plan ") && last.ends_with(" s"), "{last}");
    let plain = common::htnc(&["plan", "domains/blocks.htn", "examples/blocks-problem.htn", "--format", "json"]);
    assert!(!plain.stdout.contains("timings"), "only when asked");
    let run = common::htnc(&[
        "imitate",
        "domains/baxter.htn",
        "examples/dock-demo.json",
        "examples/dock-scene.json",
        "--timings",
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    assert!(json["timings"]["imitate"].as_f64().is_some(), "{}", json["timings"]);
    let run = common::htnc(&["recognize", "domains/blocks.htn", "examples/blocks-tower.json", "--timings"]);
    let last = run.stdout.lines().last().unwrap_or_default();
    assert!(last.starts_with("timings: read ") && last.contains(", recognize ") && last.ends_with(" s"), "{last}");
    let run = common::htnc(&[
        "recognize",
        "domains/blocks.htn",
        "examples/blocks-tower.json",
        "--timings",
        "--format",
        "json",
    ]);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    for phase in ["read", "compile", "recognize", "render"] {
        assert!(json["timings"][phase].as_f64().is_some(), "{phase}: {}", json["timings"]);
    }
}
