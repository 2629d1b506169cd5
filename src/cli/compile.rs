//! `htnc compile DOMAIN --emit planner|causes`.

use std::path::PathBuf;
use std::process::ExitCode;

use htnc::output::tables;

use super::CliError;
use super::common::{self, Format};

/// Which table to dump.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Emit {
    /// The forward decomposition table.
    Planner,
    /// The inverted CAUSES table.
    Causes,
}

/// Compile a domain and print one of its tables.
#[derive(clap::Args)]
pub struct Compile {
    /// The domain file.
    domain: PathBuf,
    /// Which table.
    #[arg(long, value_enum)]
    emit: Emit,
    /// Output format (text or json).
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

impl Compile {
    pub fn run(self) -> Result<ExitCode, CliError> {
        if self.format == Format::Dot {
            return Err(CliError::Usage(
                "`compile` writes text or json; dot is for plans and explanations".to_string(),
            ));
        }
        let loaded = common::load(std::slice::from_ref(&self.domain))?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(1));
        }
        let Some(d) = loaded.domains.first() else {
            return Err(CliError::Usage(format!("{} holds no domain", self.domain.display())));
        };
        let out = match (self.emit, self.format) {
            (Emit::Planner, Format::Json) => common::json(&tables::planner_json(&d.domain)),
            (Emit::Causes, Format::Json) => common::json(&tables::causes_json(&d.domain, &d.causes)),
            (Emit::Planner, _) => tables::planner_text(&d.domain),
            (Emit::Causes, _) => tables::causes_text(&d.domain, &d.causes),
        };
        common::print(&out)?;
        Ok(ExitCode::SUCCESS)
    }
}
