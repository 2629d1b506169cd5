//! `htnc check FILE…`.

use std::path::PathBuf;
use std::process::ExitCode;

use super::{CliError, common};

/// Check domain and problem files; exit 0 when clean, 1 with errors.
#[derive(clap::Args)]
pub struct Check {
    /// Domain and problem files (problems are checked against the domains given).
    #[arg(required = true)]
    files: Vec<PathBuf>,
}

impl Check {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let loaded = common::load(&self.files)?;
        if common::report(&loaded, true) {
            let errors = loaded.diagnostics.iter().filter(|(_, d)| !d.is_warning()).count();
            eprintln!("{errors} error{} found", if errors == 1 { "" } else { "s" });
            return Ok(ExitCode::from(1));
        }
        for d in &loaded.domains {
            println!(
                "ok: domain `{}` in {}: {} tasks, {} methods, {} axioms, CAUSES M = {}",
                d.domain.name,
                loaded.sources[d.source].name,
                d.domain.tasks.len(),
                d.domain.methods.len(),
                d.domain.axioms.len(),
                d.causes.max_len
            );
        }
        for p in &loaded.problems {
            println!(
                "ok: problem `{}` in {} for `{}`",
                p.problem.name, loaded.sources[p.source].name, loaded.domains[p.domain].domain.name
            );
        }
        Ok(ExitCode::SUCCESS)
    }
}
