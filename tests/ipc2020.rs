//! The IPC 2020 HTN benchmarks in `../shared/corpora/ipc2020` (skipped with a notice when
//! absent): every domain and problem loads, htnc's plans for them verify, and `htnc verify`
//! agrees with the reference verifier's recorded verdicts and never fails on broken plans.

mod common;

use std::path::{Path, PathBuf};

use htnc::verify;

/// Every (domain, problem) pair of the shared set.
fn pairs(root: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for track in ["total-order", "partial-order"] {
        let mut domains: Vec<PathBuf> =
            std::fs::read_dir(root.join(track)).expect("track").map(|e| e.expect("entry").path()).collect();
        domains.sort();
        for dir in domains {
            let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                .expect("domain folder")
                .map(|e| e.expect("entry").path())
                .filter(|p| p.extension().is_some_and(|e| e == "hddl") && !p.to_string_lossy().ends_with("domain.hddl"))
                .collect();
            files.sort();
            for problem in files {
                let own = PathBuf::from(problem.to_string_lossy().replace(".hddl", "-domain.hddl"));
                let domain = if own.is_file() { own } else { dir.join("domain.hddl") };
                out.push((domain, problem));
            }
        }
    }
    out
}

fn load(domain: &Path, problem: &Path) -> htnc::Loaded {
    let loaded = common::load(&[domain.to_path_buf(), problem.to_path_buf()]);
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    assert_eq!((loaded.domains.len(), loaded.problems.len()), (1, 1), "{}", problem.display());
    loaded
}

fn violations(loaded: &htnc::Loaded, text: &str) -> Vec<verify::Violation> {
    let p = &loaded.problems[0];
    let d = &loaded.domains[p.domain].domain;
    match verify::plans(&htnc::Source::new("plan", text)) {
        Ok(plans) => plans.iter().flat_map(|h| verify::verify(d, &p.problem, h)).collect(),
        Err(e) => vec![verify::Violation { line: 0, message: e.0 }],
    }
}

#[test]
fn every_shared_problem_loads_and_every_plan_htnc_finds_verifies() {
    let Some(root) = common::corpora("ipc2020") else { return };
    let all = pairs(&root);
    assert_eq!(all.len(), 24);
    let mut solved = Vec::new();
    for (domain, problem) in &all {
        let loaded = load(domain, problem);
        let p = &loaded.problems[0];
        let d = &loaded.domains[p.domain].domain;
        let options = htnc::planner::Options { timeout: Some(std::time::Duration::from_secs(2)), ..Default::default() };
        let outcome = htnc::planner::plan_problem(d, &p.problem, &options).expect("plan");
        if outcome.plans.is_empty() {
            continue;
        }
        let text = htnc::output::ipc::plans(d, &p.problem, &outcome.plans).expect("IPC format");
        let v = violations(&loaded, &text);
        assert!(v.is_empty(), "{}: {v:?}\n{text}", problem.display());
        solved.push(problem.strip_prefix(&root).expect("inside").display().to_string());
    }
    // With the loop check (on for HDDL) every shared problem is solved, Transport's
    // left-recursive `get_to` included.
    let unsolved: Vec<String> = all
        .iter()
        .map(|(_, p)| p.strip_prefix(&root).expect("inside").display().to_string())
        .filter(|p| !solved.contains(p))
        .collect();
    assert!(unsolved.is_empty(), "unsolved: {unsolved:?}");
}

#[test]
fn every_reference_plan_is_valid_and_every_recorded_verdict_is_reproduced() {
    let Some(root) = common::corpora("ipc2020") else { return };
    for (domain, problem) in pairs(&root) {
        let loaded = load(&domain, &problem);
        let plan = std::fs::read_to_string(problem.with_extension("plan")).expect("reference plan");
        let v = violations(&loaded, &plan);
        assert!(v.is_empty(), "{}: {v:?}", problem.display());
    }
    let verdicts: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(root.join("verifier-tests/verdicts.json")).expect("verdicts"))
            .expect("JSON");
    assert_eq!(verdicts.len(), 13);
    for case in verdicts {
        let path = |key: &str| root.join(case[key].as_str().expect("path"));
        let run = common::htnc(&[
            "verify",
            path("domain").to_str().expect("path"),
            path("problem").to_str().expect("path"),
            path("plan").to_str().expect("path"),
            "--format",
            "json",
        ]);
        let expected = case["expected_valid"].as_bool().expect("verdict");
        assert_eq!(run.code, if expected { 0 } else { 1 }, "{}: {}{}", case["plan"], run.stdout, run.stderr);
        let verdict: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON verdict");
        assert_eq!(verdict["valid"], expected);
        assert_eq!(verdict["errors"].as_array().expect("errors").is_empty(), expected, "{}", case["plan"]);
    }
}

/// Deleting one line, or cutting the file anywhere, never stops the verifier (the reference
/// verifier crashes on some of these), and a plan that lost an action or a decomposition is
/// invalid.
#[test]
fn broken_reference_plans_get_a_verdict() {
    let Some(root) = common::corpora("ipc2020") else { return };
    for (domain, problem) in pairs(&root) {
        let loaded = load(&domain, &problem);
        let plan = std::fs::read_to_string(problem.with_extension("plan")).expect("reference plan");
        let lines: Vec<&str> = plan.lines().collect();
        for i in 0..lines.len() {
            let kept: String =
                lines.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, l)| format!("{l}\n")).collect();
            let harmless = matches!(lines[i].trim(), "<==" | "");
            assert_eq!(violations(&loaded, &kept).is_empty(), harmless, "{} without line {}", problem.display(), i + 1);
        }
        for end in (0..plan.len()).step_by(7) {
            if plan.is_char_boundary(end) {
                let _ = violations(&loaded, &plan[..end]);
            }
        }
        // Garbled: every tenth line with its words reversed.
        let garbled: String = lines
            .iter()
            .enumerate()
            .map(|(i, l)| {
                if i % 10 == 3 {
                    l.split_whitespace().rev().collect::<Vec<_>>().join(" ") + "\n"
                } else {
                    format!("{l}\n")
                }
            })
            .collect();
        assert!(!violations(&loaded, &garbled).is_empty() || garbled == plan, "{}", problem.display());
    }
}
