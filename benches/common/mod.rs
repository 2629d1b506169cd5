//! What the benchmarks share: loading bundled files and finding the shared corpora.

use std::path::{Path, PathBuf};

use htnc::{Hooks, Loaded, Source};

/// Loads files (a domain first, then problems) with the built-in hooks; they must be clean.
pub fn load(paths: &[&str]) -> Loaded {
    let sources = paths.iter().map(|p| Source::read(Path::new(p)).expect("read")).collect();
    let loaded = htnc::load(sources, &Hooks::builtin());
    assert!(!loaded.has_errors(), "{paths:?} do not compile");
    loaded
}

/// A folder of the shared corpora (`$HTNC_CORPORA`, else `../shared/corpora`), or `None`
/// with a printed notice saying what is skipped.
pub fn corpus(sub: &str, skipped: &str) -> Option<PathBuf> {
    let base = std::env::var_os("HTNC_CORPORA").map(PathBuf::from).unwrap_or_else(|| "../shared/corpora".into());
    let dir = base.join(sub);
    if dir.is_dir() {
        Some(dir)
    } else {
        let notice =
            format!("NOTICE: corpus folder {} not found (set HTNC_CORPORA); skipping {skipped}\n", dir.display());
        let _ = std::io::Write::write_all(&mut std::io::stderr(), notice.as_bytes());
        None
    }
}
