//! Interoperability on bundled files: HDDL read and planned, plans in the IPC format written
//! and verified, domains exported to HDDL and planned back, SHOP2 files read as they are.

mod common;

use htnc::verify;

const ROOMS: &str = "examples/rooms-domain.hddl";
const ROOMS_PROBLEM: &str = "examples/rooms-problem.hddl";

fn verdict(domain: &str, problem: &str, plan_text: &str) -> Vec<verify::Violation> {
    let loaded = common::load(&[common::root().join(domain), common::root().join(problem)]);
    assert!(!loaded.has_errors(), "{}", common::rendered(&loaded));
    let p = &loaded.problems[0];
    let plans = verify::plans(&htnc::Source::new("plan", plan_text)).expect("readable");
    plans.iter().flat_map(|h| verify::verify(&loaded.domains[p.domain].domain, &p.problem, h)).collect()
}

#[test]
fn an_hddl_problem_plans_and_its_ipc_plan_verifies() {
    let plan = common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "ipc"]);
    assert_eq!(plan.code, 0, "{}", plan.stderr);
    // The file's spelling is kept (`Robbie`, `goTo`), though htnc compares case-insensitively.
    assert!(plan.stdout.contains("walk Robbie hall r1") && plan.stdout.contains("goTo Robbie"), "{}", plan.stdout);
    insta::assert_snapshot!("rooms_ipc_plan", plan.stdout);
    let path = common::scratch("rooms").join("rooms.plan");
    std::fs::write(&path, &plan.stdout).expect("write");
    let run = common::htnc(&["verify", ROOMS, ROOMS_PROBLEM, path.to_str().expect("path")]);
    assert_eq!((run.code, run.stdout.as_str()), (0, "valid: 1 plan(s), 12 action(s), for problem two-parcels\n"));
    let json = common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "json"]);
    std::fs::write(&path, &json.stdout).expect("write");
    let run = common::htnc(&["verify", ROOMS, ROOMS_PROBLEM, path.to_str().expect("path"), "--format", "json"]);
    assert_eq!(run.code, 0, "{}{}", run.stdout, run.stderr);
    assert_eq!(
        serde_json::from_str::<serde_json::Value>(&run.stdout).expect("JSON"),
        serde_json::json!({"valid": true, "errors": []})
    );
}

#[test]
fn removing_any_line_of_a_valid_plan_but_its_end_marker_makes_it_invalid() {
    let plan = common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "ipc"]).stdout;
    assert!(verdict(ROOMS, ROOMS_PROBLEM, &plan).is_empty());
    let lines: Vec<&str> = plan.lines().collect();
    for i in 0..lines.len() {
        let cut: String = lines.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, l)| format!("{l}\n")).collect();
        let violations = verdict(ROOMS, ROOMS_PROBLEM, &cut);
        assert_eq!(violations.is_empty(), lines[i] == "<==", "without line {}: `{}`: {violations:?}", i + 1, lines[i]);
    }
    // Every prefix of the text (cut at any byte of any line) has a verdict, and only the whole
    // plan (with or without its end marker) is valid.
    for end in 0..plan.len() {
        if plan.is_char_boundary(end) {
            let valid = verdict(ROOMS, ROOMS_PROBLEM, &plan[..end]).is_empty();
            assert!(!valid || plan[end..].trim() == "<==" || plan[end..].trim().is_empty(), "prefix of {end} bytes");
        }
    }
}

#[test]
fn names_in_an_ipc_plan_must_be_spelled_as_the_file_spells_them() {
    let plan = common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "ipc"]).stdout;
    let lower = plan.replace("Robbie", "robbie");
    let violations = verdict(ROOMS, ROOMS_PROBLEM, &lower);
    assert!(!violations.is_empty() && violations[0].message.contains("spelled `Robbie`"), "{violations:?}");
    // htnc's JSON plans use canonical names, which need no spelling.
    let json = common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "json"]).stdout;
    assert!(json.contains("\"robbie\"") && verdict(ROOMS, ROOMS_PROBLEM, &json).is_empty());
}

#[test]
fn observed_actions_of_an_hddl_domain_are_explained_from_a_problem_state() {
    let json: serde_json::Value =
        serde_json::from_str(&common::htnc(&["plan", ROOMS, ROOMS_PROBLEM, "--format", "json"]).stdout).expect("JSON");
    let obs = serde_json::json!({ "actions": json["plans"][0]["actions"] });
    let path = common::scratch("rooms-obs").join("obs.json");
    std::fs::write(&path, obs.to_string()).expect("write");
    let run =
        common::htnc(&["explain", ROOMS, path.to_str().expect("path"), "--problem", ROOMS_PROBLEM, "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let e: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    let roots: Vec<&serde_json::Value> =
        e["covers"][0]["roots"].as_array().expect("roots").iter().map(|r| &r["task"]).collect();
    assert_eq!(roots, [&serde_json::json!(["deliver", "p1", "r3"]), &serde_json::json!(["deliver", "p2", "hall"])]);
    assert_eq!(e["counts"]["min_cardinality"], 1);
}

#[test]
fn a_goal_that_the_network_does_not_reach_leaves_no_plan() {
    let dir = common::scratch("goal");
    let problem = std::fs::read_to_string(common::root().join(ROOMS_PROBLEM)).expect("problem");
    let unreachable = problem.replace("(in p2 hall) (forall", "(in p2 r1) (forall");
    std::fs::write(dir.join("p.hddl"), unreachable).expect("write");
    let run = common::htnc(&["plan", ROOMS, dir.join("p.hddl").to_str().expect("path")]);
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("the goal does not hold at the end"), "{}", run.stdout);
}

#[test]
fn a_network_with_parameters_is_planned_for_some_binding_of_them() {
    let dir = common::scratch("htn-params");
    let problem = std::fs::read_to_string(common::root().join(ROOMS_PROBLEM)).expect("problem");
    let with_params = problem
        .replace(":parameters ()", ":parameters (?x - room)")
        .replace("(t1 (deliver p1 r3))", "(t1 (deliver p1 ?x))")
        .replace("(:goal (and (in p1 r3)", "(:goal (and (in p1 r2)");
    std::fs::write(dir.join("p.hddl"), with_params).expect("write");
    let problem = dir.join("p.hddl");
    let plan = common::htnc(&["plan", ROOMS, problem.to_str().expect("path"), "--format", "ipc"]);
    assert_eq!(plan.code, 0, "{}{}", plan.stdout, plan.stderr);
    assert!(plan.stdout.contains("deliver p1 r2 -> m-deliver"), "the goal picks ?x = r2: {}", plan.stdout);
    std::fs::write(dir.join("plan"), &plan.stdout).expect("write");
    let run =
        common::htnc(&["verify", ROOMS, problem.to_str().expect("path"), dir.join("plan").to_str().expect("path")]);
    assert_eq!(run.code, 0, "{}", run.stdout);
}

#[test]
fn an_exported_domain_plans_to_the_same_plan_and_it_verifies_against_the_export() {
    let dir = common::scratch("export");
    let out = dir.join("blocks");
    let run = common::htnc(&[
        "export",
        "hddl",
        "domains/blocks.htn",
        "examples/blocks-problem.htn",
        "-o",
        out.to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let (domain, problem) = (out.join("domain.hddl"), out.join("tower.hddl"));
    insta::assert_snapshot!("blocks_exported", std::fs::read_to_string(&domain).expect("domain"));
    let (d, p) = (domain.to_str().expect("path"), problem.to_str().expect("path"));
    let from_export = common::htnc(&["plan", d, p, "--format", "ipc"]);
    assert_eq!(from_export.code, 0, "{}", from_export.stderr);
    let from_htn = common::htnc(&["plan", "domains/blocks.htn", "examples/blocks-problem.htn", "--format", "ipc"]);
    assert_eq!(from_export.stdout, from_htn.stdout, "the export plans as the original does");
    let plan = dir.join("tower.plan");
    std::fs::write(&plan, &from_htn.stdout).expect("write");
    let run = common::htnc(&["verify", d, p, plan.to_str().expect("path")]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    let run =
        common::htnc(&["verify", "domains/blocks.htn", "examples/blocks-problem.htn", plan.to_str().expect("path")]);
    assert_eq!(run.code, 0, "{}", run.stdout);
}

#[test]
fn every_bundled_problem_of_blocks_and_monroe_plans_to_a_plan_that_verifies() {
    for (domain, problems) in
        [("domains/blocks.htn", "examples/blocks-goals.htn"), ("domains/monroe.htn", "examples/monroe-problems.htn")]
    {
        let loaded = common::load(&[common::root().join(domain), common::root().join(problems)]);
        for p in &loaded.problems {
            let d = &loaded.domains[p.domain];
            let outcome = htnc::planner::plan_problem(&d.domain, &p.problem, &Default::default()).expect("plan");
            let Some(plan) = outcome.plans.first() else { continue };
            for text in [
                htnc::output::ipc::plans(&d.domain, &p.problem, &outcome.plans).expect("IPC"),
                serde_json::to_string(
                    &htnc::output::plan::View {
                        domain: &d.domain,
                        problem: &p.problem.name.as_str(),
                        outcome: &outcome,
                        stats: None,
                    }
                    .json(),
                )
                .expect("JSON"),
            ] {
                let hierarchy = verify::plans(&htnc::Source::new("plan", text)).expect("readable");
                let violations = verify::verify(&d.domain, &p.problem, &hierarchy[0]);
                assert!(violations.is_empty(), "{}: {violations:?}", p.problem.name);
            }
            assert!(!plan.actions.is_empty() || plan.trees.iter().all(|t| t.start() == t.end()));
        }
    }
}

#[test]
fn a_shop2_subtask_nothing_defines_fails_its_branch_where_reached() {
    let dir = common::scratch("shop2");
    std::fs::write(
        dir.join("d.shop2"),
        "(defdomain d ((:operator (!pour ?x) () () ((poured ?x)))
           (:method (fill ?x) direct ((call member ?x (list a b))) ((!pour-into ?x)) fallback () ((!pour ?x)))))",
    )
    .expect("write");
    std::fs::write(dir.join("p.shop2"), "(defproblem p d () ((fill a)))").expect("write");
    let run = common::htnc(&[
        "plan",
        dir.join("d.shop2").to_str().expect("path"),
        dir.join("p.shop2").to_str().expect("path"),
    ]);
    assert!(run.stderr.contains("htnc::check::undefined_task"), "{}", run.stderr);
    // `direct` applies (a is a member) and so, by if-then-else, is the only branch; it fails at
    // `!pour-into`, and there is no plan.
    assert_eq!(run.code, 1, "{}", run.stdout);
    assert!(run.stdout.contains("(!pour-into a) failed: no branch of any of its methods applies"), "{}", run.stdout);
    // For `c`, which is no member, `fallback` pours.
    std::fs::write(dir.join("p.shop2"), "(defproblem p d () ((fill c)))").expect("write");
    let run = common::htnc(&[
        "plan",
        dir.join("d.shop2").to_str().expect("path"),
        dir.join("p.shop2").to_str().expect("path"),
    ]);
    assert_eq!(run.code, 0, "{}", run.stdout);
    assert!(run.stdout.contains("(!pour c)"), "{}", run.stdout);
}
