//! Helpers shared by the integration tests: one per boundary, so a refactor touches one place.
#![allow(dead_code)]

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

/// The folder of the shared corpora, or `None` with a printed notice (tests then skip).
pub fn corpora(sub: &str) -> Option<PathBuf> {
    let base = std::env::var_os("HTNC_CORPORA").map(PathBuf::from).unwrap_or_else(|| root().join("../shared/corpora"));
    let dir = base.join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("NOTICE: skipping: corpus folder {} not found (set HTNC_CORPORA)", dir.display());
        None
    }
}
