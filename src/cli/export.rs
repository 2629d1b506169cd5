//! `htnc export hddl DOMAIN [PROBLEM] -o DIR`.

use std::path::PathBuf;
use std::process::ExitCode;

use htnc::diagnostics::render;
use htnc::output::hddl::{self, Origin};

use super::CliError;
use super::common;

/// Export a domain (and its problems) to another language, for other planners.
#[derive(clap::Args)]
pub struct Export {
    /// The language to write.
    language: Target,
    /// The domain file.
    domain: PathBuf,
    /// A problem file: each of its problems for this domain is exported too.
    problem: Option<PathBuf>,
    /// The directory to write `domain.hddl` and `PROBLEM-NAME.hddl` into (created if missing).
    #[arg(short, long)]
    output: PathBuf,
}

/// Languages htnc writes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Target {
    /// HDDL, the language of the IPC 2020 and 2023 HTN tracks.
    Hddl,
}

impl Export {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let Some(loaded) = common::load_domain_with(&self.domain, self.problem.as_deref())? else {
            return Ok(ExitCode::from(1));
        };
        let d = &loaded.domains[0];
        let problems: Vec<_> = match &self.problem {
            Some(file) => loaded.problems_from(&file.display().to_string()).filter(|p| p.domain == 0).collect(),
            None => Vec::new(),
        };
        let irs: Vec<&htnc::ir::Problem> = problems.iter().map(|p| &p.problem).collect();
        let export = match hddl::export(&d.domain, &irs) {
            Ok(e) => e,
            Err(errors) => {
                for (origin, e) in &errors {
                    let source = match origin {
                        Origin::Domain => &loaded.sources[d.source],
                        Origin::Problem(i) => &loaded.sources[problems[*i].source],
                    };
                    eprint!("{}", render(e, source, common::style()));
                }
                eprintln!("{} error(s): nothing written", errors.len());
                return Ok(ExitCode::from(1));
            }
        };
        std::fs::create_dir_all(&self.output)
            .map_err(|source| CliError::Io { path: self.output.display().to_string(), source })?;
        let mut files = vec![(self.output.join("domain.hddl"), export.domain)];
        files.extend(export.problems.into_iter().map(|(name, text)| (self.output.join(format!("{name}.hddl")), text)));
        for (path, text) in files {
            std::fs::write(&path, text).map_err(|source| CliError::Io { path: path.display().to_string(), source })?;
            println!("wrote {}", path.display());
        }
        Ok(ExitCode::SUCCESS)
    }
}
