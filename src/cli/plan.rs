//! `htnc plan DOMAIN PROBLEM`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::logic::State;
use htnc::output::plan::View;
use htnc::planner::{self, Options};

use super::CliError;
use super::common::{self, Format};

/// Plan a problem with SHOP2 semantics.
#[derive(clap::Args)]
pub struct Plan {
    /// The domain file.
    domain: PathBuf,
    /// The problem file.
    problem: PathBuf,
    /// Which problem of the file (by name), when it holds several.
    #[arg(long)]
    name: Option<String>,
    /// Find up to N plans.
    #[arg(long, value_name = "N")]
    all: Option<usize>,
    /// Choose among applicable alternatives uniformly at random (reproducible with --seed).
    #[arg(long)]
    random: bool,
    /// Seed for --random.
    #[arg(long, default_value_t = 0, requires = "random")]
    seed: u64,
    /// Do not refine tasks deeper than this in the tree.
    #[arg(long)]
    max_depth: Option<usize>,
    /// Stop after this many seconds.
    #[arg(long, value_name = "S", value_parser = common::seconds)]
    timeout: Option<Duration>,
    /// Also print each plan's final state.
    #[arg(long)]
    final_state: bool,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
}

impl Plan {
    pub fn run(self) -> Result<ExitCode, CliError> {
        if self.all == Some(0) {
            return Err(CliError::Usage("--all needs at least 1".to_string()));
        }
        let loaded = common::load(&[self.domain.clone(), self.problem.clone()])?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(1));
        }
        let from_file: Vec<_> = loaded.problems_from(&self.problem.display().to_string()).collect();
        let chosen = match &self.name {
            Some(n) => from_file.iter().find(|p| p.problem.name.as_str() == htnc::syntax::canonical(n)),
            None if from_file.len() == 1 => from_file.first(),
            None => {
                let names: Vec<String> = from_file.iter().map(|p| p.problem.name.to_string()).collect();
                return Err(CliError::Usage(format!(
                    "{} holds {} problems ({}); choose one with --name",
                    self.problem.display(),
                    names.len(),
                    names.join(", ")
                )));
            }
        };
        let Some(p) = chosen else {
            return Err(CliError::Usage(format!("no such problem in {}", self.problem.display())));
        };
        let d = &loaded.domains[p.domain];
        let options = Options {
            plans: self.all.unwrap_or(1),
            random: self.random.then_some(self.seed),
            max_depth: self.max_depth,
            timeout: self.timeout,
            final_state: self.final_state,
            prefer: None,
        };
        let init = State::from_facts(&d.domain, &p.problem.facts);
        let outcome = match planner::plan(&d.domain, init, &p.problem.tasks, &options) {
            Ok(o) => o,
            Err(e) => {
                eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                return Ok(ExitCode::from(1));
            }
        };
        let view = View { domain: &d.domain, problem: p.problem.name.as_str(), outcome: &outcome };
        let out = match self.format {
            Format::Text => view.text(),
            Format::Json => common::json(&view.json()),
            Format::Dot => view.dot(),
        };
        common::print(&out)?;
        Ok(if outcome.plans.is_empty() { ExitCode::from(1) } else { ExitCode::SUCCESS })
    }
}
