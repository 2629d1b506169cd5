//! Helpers shared by the integration tests: one per boundary, so a refactor touches one place.
#![allow(dead_code)]

pub mod demos;
pub mod lsp;
pub mod roundtrip;
pub mod trials;
pub mod validate;

use std::path::{Path, PathBuf};
use std::process::Command;

use htnc::diagnostics::{Style, render};
use htnc::{Hooks, Loaded, Source};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Files in a repository folder with this extension, sorted by name.
pub fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .collect();
    out.sort();
    out
}

/// A repository file as a source named by its path relative to the root.
pub fn source(path: &Path) -> Source {
    let rel = path.strip_prefix(root()).unwrap_or(path);
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    Source::new(rel.display().to_string(), text)
}

/// Loads repository files with the built-in hooks.
pub fn load(paths: &[PathBuf]) -> Loaded {
    htnc::load(paths.iter().map(|p| source(p)).collect(), &Hooks::builtin())
}

/// Every diagnostic rendered in the stable plain style.
pub fn rendered(loaded: &Loaded) -> String {
    loaded.diagnostics.iter().map(|(i, d)| render(d, &loaded.sources[*i], Style::PLAIN)).collect()
}

/// Output of running the real `htnc` binary in the repository root.
pub struct Run {
    pub code: i32,
    pub stdout: String,
    pub stderr: String,
}

/// Runs the binary with these arguments.
pub fn htnc(args: &[&str]) -> Run {
    let out = Command::new(env!("CARGO_BIN_EXE_htnc")).args(args).current_dir(root()).output().expect("run htnc");
    Run {
        code: out.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

/// A scratch folder of this test process for files a test writes (`htnc-NAME-PID` under the
/// system's temporary folder), created if missing.
pub fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("htnc-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The folder of the shared corpora, or `None` with a notice (tests then skip). The notice
/// is written to the process's stderr directly: libtest captures `eprintln!` of a passing
/// test, and a skip must be seen.
pub fn corpora(sub: &str) -> Option<PathBuf> {
    use std::io::Write;
    let base = std::env::var_os("HTNC_CORPORA").map(PathBuf::from).unwrap_or_else(|| root().join("../shared/corpora"));
    let dir = base.join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        let notice = format!("NOTICE: skipping: corpus folder {} not found (set HTNC_CORPORA)\n", dir.display());
        let _ = std::io::stderr().write_all(notice.as_bytes());
        None
    }
}

/// The Baxter domain's scene profile.
pub fn profile() -> htnc::imitation::Profile {
    let text = std::fs::read_to_string(root().join("domains/baxter.scene.json")).expect("profile");
    htnc::imitation::Profile::from_json(&text).expect("profile")
}

/// Compiles one domain source, failing the test with rendered diagnostics.
pub fn compile(name: &str, text: &str) -> htnc::CompiledDomain {
    let loaded = htnc::load(vec![Source::new(name, text)], &Hooks::builtin());
    assert!(!loaded.has_errors(), "{}", rendered(&loaded));
    loaded.domains.into_iter().next().expect("a domain")
}

/// A repository domain file, compiled.
pub fn domain(path: &str) -> htnc::CompiledDomain {
    let p = root().join(path);
    let text = std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{path}: {e}"));
    compile(path, &text)
}

/// Observations from JSON text.
pub fn observations(d: &htnc::CompiledDomain, json: &str) -> htnc::explain::Observations {
    let source = Source::new("observations.json", json);
    match htnc::explain::observations::read(&source, &d.domain) {
        Ok(o) => o,
        Err(errs) => panic!("{}", errs.iter().map(|e| render(e, &source, Style::PLAIN)).collect::<String>()),
    }
}

/// Explains with a criterion and no cover limit worth mentioning.
pub fn explain(
    d: &htnc::CompiledDomain,
    obs: &htnc::explain::Observations,
    parsimony: htnc::explain::Parsimony,
) -> htnc::explain::Explanation {
    let options = htnc::explain::Options { parsimony, max_covers: 1_000_000, ..Default::default() };
    htnc::explain::explain(&d.domain, &d.causes, obs, &options).expect("explain")
}

/// Covers as sorted lists of `name [start,end)` roots, for set comparisons.
pub fn cover_set(d: &htnc::CompiledDomain, e: &htnc::explain::Explanation) -> std::collections::BTreeSet<Vec<String>> {
    e.covers
        .iter()
        .map(|c| {
            c.iter()
                .map(|&r| {
                    let n = e.table.node(r);
                    format!("{} [{},{})", htnc::output::trees::intention_text(&d.domain, &n.intention), n.start, n.end)
                })
                .collect()
        })
        .collect()
}

/// A tree from its JSON form (as written by `plan` and `generate`); `at` counts actions.
pub fn tree_from_json(d: &htnc::CompiledDomain, json: &serde_json::Value, at: &mut u32) -> htnc::tree::Tree {
    use htnc::tree::{Intention, Tree};
    let intention = |items: &serde_json::Value| {
        let items = items.as_array().expect("[name, arg…]");
        let name = htnc::ir::Symbol::intern(items[0].as_str().expect("name"));
        let task = d.domain.task(name).unwrap_or_else(|| panic!("unknown task {name}"));
        Intention {
            task,
            args: items[1..].iter().map(|a| Some(htnc::ir::Value::from_json(a).expect("value"))).collect(),
        }
    };
    if json.is_array() {
        *at += 1;
        return Tree::Action { task: intention(json), at: *at - 1 };
    }
    let start = *at;
    let children: Vec<Tree> =
        json["children"].as_array().expect("children").iter().map(|c| tree_from_json(d, c, at)).collect();
    Tree::Task {
        task: intention(&json["task"]),
        branch: json["branch"].as_str().expect("branch").to_string(),
        start,
        end: *at,
        children,
    }
}

/// The Monroe corpus: the common state and the first `limit` sessions, or `None` (skipped).
pub fn monroe(limit: usize) -> Option<(Vec<serde_json::Value>, Vec<serde_json::Value>)> {
    use std::io::BufRead;
    let dir = corpora("monroe")?;
    let common: Vec<serde_json::Value> =
        serde_json::from_str(&std::fs::read_to_string(dir.join("common-state.json")).expect("common state"))
            .expect("JSON");
    let file = std::fs::File::open(dir.join("monroe-shop3.jsonl")).expect("corpus");
    let sessions = std::io::BufReader::new(file)
        .lines()
        .take(limit)
        .map(|l| serde_json::from_str(&l.expect("line")).expect("JSON line"))
        .collect();
    Some((common, sessions))
}

/// A session's start state as facts: its own `init` followed by the common state.
pub fn monroe_facts(common: &[serde_json::Value], session: &serde_json::Value) -> Vec<htnc::ir::Fact> {
    let init = session["init"].as_array().expect("init");
    init.iter()
        .chain(common)
        .map(|f| {
            let items = f.as_array().expect("fact");
            htnc::ir::Fact {
                pred: htnc::ir::Symbol::intern(items[0].as_str().expect("predicate")),
                args: items[1..].iter().map(|a| htnc::ir::Value::from_json(a).expect("value")).collect(),
            }
        })
        .collect()
}

/// The SMILE demonstrations with N, TL and MC as copct gives them (the paper's Table I).
pub const BAXTER_TABLE_I: [(&str, usize, u128, u128); 11] = [
    ("remove_red_drive_1", 7, 4, 2),
    ("remove_red_drive_2", 10, 4, 2),
    ("replace_red_with_green_1", 15, 8, 2),
    ("replace_red_with_green_2", 15, 8, 2),
    ("replace_red_with_spare_1", 14, 8, 2),
    ("replace_red_with_spare_2", 14, 8, 2),
    ("swap_red_with_green_1", 16, 2, 1),
    ("swap_red_with_green_2", 16, 2, 1),
    ("il", 24, 256, 1),
    ("ai", 30, 1024, 1),
    ("um", 39, 8192, 1),
];
