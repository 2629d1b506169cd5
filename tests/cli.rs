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
    assert_eq!(run.stderr, "", "warnings on bundled files");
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
