//! `htnc check FILE…`.

use std::path::PathBuf;
use std::process::ExitCode;

use serde_json::json;

use super::CliError;
use super::common::{self, Format};

/// Check domain and problem files; exit 0 when clean, 1 with errors.
#[derive(clap::Args)]
pub struct Check {
    /// Domain and problem files (problems are checked against the domains given).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Output format: text (diagnostics on stderr) or json (everything on stdout, for tools).
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

impl Check {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let loaded = common::load(&self.files)?;
        let status = if loaded.has_errors() { ExitCode::from(1) } else { ExitCode::SUCCESS };
        match self.format {
            Format::Text => text(&loaded),
            Format::Json => common::print(&common::json(&report(&loaded)))?,
            Format::Dot => {
                return Err(CliError::Usage(
                    "`check` writes text or json; dot is for plans and explanations".to_string(),
                ));
            }
        }
        Ok(status)
    }
}

fn text(loaded: &htnc::Loaded) {
    if common::report(loaded, true) {
        let errors = loaded.diagnostics.iter().filter(|(_, d)| !d.is_warning()).count();
        eprintln!("{errors} error{} found", if errors == 1 { "" } else { "s" });
        return;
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
}

/// The JSON report: whether the files are clean, every diagnostic, and what compiled.
fn report(loaded: &htnc::Loaded) -> serde_json::Value {
    let diagnostics: Vec<_> =
        loaded.diagnostics.iter().map(|(i, d)| htnc::diagnostics::to_json(d, &loaded.sources[*i])).collect();
    let domains: Vec<_> = loaded
        .domains
        .iter()
        .map(|d| {
            json!({
                "name": d.domain.name.as_str(),
                "file": loaded.sources[d.source].name,
                "tasks": d.domain.tasks.len(),
                "methods": d.domain.methods.len(),
                "axioms": d.domain.axioms.len(),
                "causes_max_len": d.causes.max_len,
            })
        })
        .collect();
    let problems: Vec<_> = loaded
        .problems
        .iter()
        .map(|p| {
            json!({
                "name": p.problem.name.as_str(),
                "file": loaded.sources[p.source].name,
                "domain": loaded.domains[p.domain].domain.name.as_str(),
            })
        })
        .collect();
    json!({ "ok": !loaded.has_errors(), "diagnostics": diagnostics, "domains": domains, "problems": problems })
}
