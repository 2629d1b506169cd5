//! `htnc verify DOMAIN PROBLEM PLAN`.

use std::path::PathBuf;
use std::process::ExitCode;

use htnc::verify::{self, Violation};

use super::CliError;
use super::common;

/// Check a plan (IPC format or htnc's JSON) against a problem: exit 0 valid, 1 invalid, 2 unreadable.
#[derive(clap::Args)]
pub struct Verify {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// The plan: the IPC 2020 HTN plan format (every `==>` … `<==` block), or `htnc plan --format json` output.
    plan: PathBuf,
    /// Which problem of the file (by name), when it holds several.
    #[arg(long)]
    name: Option<String>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: VerdictFormat,
}

/// Output formats of a verdict.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum VerdictFormat {
    /// Readable text.
    Text,
    /// `{"valid": bool, "errors": [{"line", "message"}]}`.
    Json,
}

impl Verify {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let loaded = common::load(&[self.domain.clone(), self.problem.clone()])?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(2));
        }
        let p = common::choose_problem(&loaded, &self.problem, self.name.as_deref())?;
        let d = &loaded.domains[p.domain];
        let source = common::read(&self.plan)?;
        let plans = match verify::plans(&source) {
            Ok(plans) => plans,
            Err(e) => {
                eprintln!("error: {}", e.0);
                return Ok(ExitCode::from(2));
            }
        };
        let verdicts: Vec<Vec<Violation>> = plans.iter().map(|h| verify::verify(&d.domain, &p.problem, h)).collect();
        let valid = verdicts.iter().all(Vec::is_empty);
        let several = verdicts.len() > 1;
        let errors: Vec<Violation> = verdicts
            .iter()
            .enumerate()
            .flat_map(|(k, v)| {
                v.iter().map(move |e| Violation {
                    line: e.line,
                    message: if several { format!("plan {}: {}", k + 1, e.message) } else { e.message.clone() },
                })
            })
            .collect();
        let out = match self.format {
            VerdictFormat::Json => common::json(&serde_json::json!({ "valid": valid, "errors": errors })),
            VerdictFormat::Text if valid => {
                let actions: usize = plans.iter().map(|h| h.actions.len()).sum();
                format!("valid: {} plan(s), {actions} action(s), for problem {}\n", plans.len(), p.problem.name)
            }
            VerdictFormat::Text => {
                let mut text = format!("invalid: {} violation(s)\n", errors.len());
                for e in &errors {
                    text.push_str(&format!("  {}:{}: {}\n", self.plan.display(), e.line, e.message));
                }
                text
            }
        };
        common::print(&out)?;
        Ok(if valid { ExitCode::SUCCESS } else { ExitCode::from(1) })
    }
}
