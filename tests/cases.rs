//! Each file in `tests/cases/err/` is one test: its rendered diagnostics are snapshotted.
//! Each file in `tests/cases/ok/` must check without any diagnostic.

mod common;

#[test]
fn broken_cases_report_precise_diagnostics() {
    let cases = common::files("tests/cases/err", "htn");
    assert!(cases.len() >= 15, "expected at least 15 broken cases, found {}", cases.len());
    for case in cases {
        let loaded = common::load(std::slice::from_ref(&case));
        assert!(loaded.has_errors() || !loaded.diagnostics.is_empty(), "{}: no diagnostic", case.display());
        let name = case.file_stem().and_then(|s| s.to_str()).expect("file name");
        insta::assert_snapshot!(format!("err__{name}"), common::rendered(&loaded));
    }
}

#[test]
fn ok_cases_check_clean() {
    for case in common::files("tests/cases/ok", "htn") {
        let loaded = common::load(std::slice::from_ref(&case));
        assert!(loaded.diagnostics.is_empty(), "{}:\n{}", case.display(), common::rendered(&loaded));
        assert!(!loaded.domains.is_empty(), "{}: no domain", case.display());
    }
}

#[test]
fn every_check_has_a_broken_case() {
    let all: String = common::files("tests/cases/err", "htn")
        .iter()
        .map(|case| common::rendered(&common::load(std::slice::from_ref(case))))
        .collect();
    for code in [
        "htnc::syntax::unclosed_list",
        "htnc::syntax::stray_close",
        "htnc::syntax::unterminated_string",
        "htnc::syntax::unterminated_comment",
        "htnc::syntax::unexpected_form",
        "htnc::check::unknown_task",
        "htnc::check::arity_mismatch",
        "htnc::check::operator_name",
        "htnc::check::method_name",
        "htnc::check::duplicate_operator",
        "htnc::check::unbound_variable",
        "htnc::check::unknown_hook",
        "htnc::check::hook_arity",
        "htnc::check::empty_domain",
        "htnc::check::undefined_predicate",
        "htnc::check::state_predicates",
        "htnc::check::unknown_domain",
        "htnc::check::not_ground",
        "htnc::causes::unfixed_parameter",
        "htnc::causes::too_many_orders",
    ] {
        assert!(all.contains(code), "no broken case exercises {code}");
    }
}
