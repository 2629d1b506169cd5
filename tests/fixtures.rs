//! Command fixtures: each `tests/cases/run/NAME.case` is one test. Its header lines say which
//! command to run (`# htnc …`, with `$DIR` for the folder its files are written to) and the exit
//! code expected (`# exit N`); `--- FILE` sections hold the input files. The command's output
//! is snapshotted with the folder's path replaced by `$DIR`.
//!
//! Together with `tests/cases/err/*.htn`, the fixtures must exercise every diagnostic code the
//! library declares: the list is read from the source (`code(htnc::…)`), so a new code without
//! a fixture fails this test.

mod common;

use std::collections::BTreeSet;
use std::path::Path;

struct Case {
    command: Vec<String>,
    exit: i32,
    files: Vec<(String, String)>,
}

fn parse(text: &str) -> Case {
    let mut command = Vec::new();
    let mut exit = 0;
    let mut files: Vec<(String, String)> = Vec::new();
    for line in text.split_inclusive('\n') {
        if let Some(name) = line.strip_prefix("--- ") {
            files.push((name.trim().to_string(), String::new()));
        } else if let Some((_, body)) = files.last_mut() {
            body.push_str(line);
        } else if let Some(code) = line.strip_prefix("# exit ") {
            exit = code.trim().parse().expect("an exit code");
        } else if let Some(cmd) = line.strip_prefix("# htnc ") {
            command = cmd.split_whitespace().map(str::to_string).collect();
        }
    }
    assert!(!command.is_empty(), "a case needs a `# htnc …` line");
    Case { command, exit, files }
}

/// Runs one case in a folder of its own (`tag` keeps tests running at once apart); returns
/// its output, paths replaced.
fn run(path: &Path, tag: &str) -> String {
    let name = path.file_stem().and_then(|s| s.to_str()).expect("name");
    let case = parse(&std::fs::read_to_string(path).expect("case"));
    let dir = common::scratch(&format!("{tag}-{name}"));
    for (file, body) in &case.files {
        std::fs::write(dir.join(file), body).expect("write");
    }
    let d = dir.to_str().expect("path");
    let args: Vec<String> = case.command.iter().map(|a| a.replace("$DIR", d)).collect();
    let out = common::htnc(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(out.code, case.exit, "{name}: exit code\n{}{}", out.stdout, out.stderr);
    std::fs::remove_dir_all(&dir).ok();
    format!("{}{}", out.stdout, out.stderr).replace(d, "$DIR")
}

#[test]
fn command_fixtures() {
    let cases = common::files("tests/cases/run", "case");
    assert!(cases.len() >= 20, "{} cases", cases.len());
    for case in cases {
        let name = case.file_stem().and_then(|s| s.to_str()).expect("name").to_string();
        insta::assert_snapshot!(format!("run__{name}"), run(&case, "case"));
    }
}

/// Every `code(htnc::…)` written in the library's source.
fn declared_codes() -> BTreeSet<String> {
    let mut codes = BTreeSet::new();
    let mut dirs = vec![common::root().join("src")];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).expect("src") {
            let path = entry.expect("entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("source");
                for piece in text.split("code(htnc::").skip(1) {
                    let code: String =
                        piece.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':').collect();
                    codes.insert(format!("htnc::{code}"));
                }
            }
        }
    }
    codes
}

#[test]
fn every_diagnostic_code_has_a_fixture() {
    let declared = declared_codes();
    assert!(declared.len() >= 50, "{declared:?}");
    let mut output: String = common::files("tests/cases/run", "case").iter().map(|c| run(c, "codes")).collect();
    for case in common::files("tests/cases/err", "htn") {
        output.push_str(&common::rendered(&common::load(std::slice::from_ref(&case))));
    }
    let missing: Vec<&String> = declared.iter().filter(|code| !output.contains(code.as_str())).collect();
    assert!(missing.is_empty(), "no fixture exercises {missing:?}");
}
