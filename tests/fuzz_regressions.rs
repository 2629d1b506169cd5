//! Every input the fuzz targets ever crashed on (`fuzz/regressions/TARGET/…`) runs through the
//! same harness on stable Rust, and so do the fuzz seeds; none may panic.

#[path = "../fuzz/harness.rs"]
mod harness;

mod common;

/// The saved crashes and seeds of a target (its seeds as `fuzz/run` gives them).
fn inputs(target: &str) -> Vec<(String, Vec<u8>)> {
    let shared: &[&str] = match target {
        "read_htn" => &["domains", "examples", "tests/cases/ok", "tests/cases/err"],
        "observations" => &["examples", "tests/cases/obs"],
        "scene" => &["examples"],
        _ => &[],
    };
    let mut out = Vec::new();
    let own = [format!("fuzz/regressions/{target}"), format!("fuzz/seeds/{target}")];
    for dir in own.iter().map(String::as_str).chain(shared.iter().copied()) {
        files_under(&common::root().join(dir), &mut out);
    }
    out
}

/// Every file under `dir` with its bytes, subfolders included, as libFuzzer reads a corpus
/// folder (nothing if `dir` does not exist).
fn files_under(dir: &std::path::Path, out: &mut Vec<(String, Vec<u8>)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for entry in entries {
        let path = entry.expect("entry").path();
        if path.is_dir() {
            files_under(&path, out);
        } else {
            out.push((path.display().to_string(), std::fs::read(&path).expect("read")));
        }
    }
}

#[test]
fn saved_fuzz_inputs_do_not_panic() {
    let text = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    for (_, bytes) in inputs("read_htn") {
        harness::read_htn(&text(&bytes));
    }
    for (_, bytes) in inputs("observations") {
        harness::observations(&text(&bytes));
    }
    for (_, bytes) in inputs("scene") {
        harness::scene(&text(&bytes));
    }
    for (_, bytes) in inputs("corpus") {
        harness::corpus(&text(&bytes));
    }
    for (_, bytes) in inputs("verify_plan") {
        harness::verify_plan(&text(&bytes));
    }
    for (_, bytes) in inputs("compile_explain") {
        let mut data = arbitrary::Unstructured::new(&bytes);
        if let Ok(spec) = <harness::Spec as arbitrary::Arbitrary>::arbitrary(&mut data) {
            harness::compile_explain(&spec);
        }
    }
}
