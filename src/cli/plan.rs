//! `htnc plan DOMAIN PROBLEM`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::output::plan::View;
use htnc::planner::{self, Options};

use super::CliError;
use super::common;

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
    #[command(flatten)]
    choices: common::Choices,
    /// Also report what the search did: nodes expanded, backtracks, loops pruned, peak memory.
    #[arg(long)]
    stats: bool,
    /// Also report seconds per phase (read, compile, plan, render): a text line, or `timings`
    /// in the JSON.
    #[arg(long)]
    timings: bool,
    /// Output format (`ipc`: the IPC 2020 HTN plan format, one block per plan).
    #[arg(long, value_enum, default_value = "text")]
    format: PlanFormat,
}

/// Output formats of plans.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum PlanFormat {
    /// Readable text.
    Text,
    /// JSON.
    Json,
    /// Graphviz DOT.
    Dot,
    /// The IPC 2020 HTN plan format, as pandaPIparser's verifier reads it.
    Ipc,
}

impl Plan {
    pub fn run(self) -> Result<ExitCode, CliError> {
        if self.all == Some(0) {
            return Err(CliError::Usage("--all needs at least 1".to_string()));
        }
        let mut timings = common::Timings::start();
        let loaded = common::load_timed(&[self.domain.clone(), self.problem.clone()], &mut timings)?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(1));
        }
        let p = common::choose_problem(&loaded, &self.problem, self.name.as_deref())?;
        let d = &loaded.domains[p.domain];
        let options = Options {
            plans: self.all.unwrap_or(1),
            random: self.random.then_some(self.seed),
            max_depth: self.max_depth,
            timeout: self.timeout,
            final_state: self.final_state,
            prefer: None,
            ordering: self.choices.ordering(),
            satisfiers: self.choices.satisfiers(),
            loop_check: self.choices.loop_check(),
        };
        let outcome = match planner::plan_problem(&d.domain, &p.problem, &options) {
            Ok(o) => o,
            Err(e) => {
                eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                return Ok(ExitCode::from(1));
            }
        };
        timings.lap("plan");
        let stats = self.stats.then(htnc::eval::peak_memory);
        let view = View { domain: &d.domain, problem: &p.problem.name.as_str(), outcome: &outcome, stats };
        let mut out = match self.format {
            PlanFormat::Text => view.text(),
            PlanFormat::Json if self.timings => timings.json_with(view.json()),
            PlanFormat::Json => common::json(&view.json()),
            PlanFormat::Dot => view.dot(),
            PlanFormat::Ipc if outcome.plans.is_empty() => {
                eprint!("{}", view.text());
                return Ok(ExitCode::from(1));
            }
            PlanFormat::Ipc => match htnc::output::ipc::plans(&d.domain, &p.problem, &outcome.plans) {
                Ok(text) => text,
                Err(e) => {
                    eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                    return Ok(ExitCode::from(1));
                }
            },
        };
        if self.timings && self.format == PlanFormat::Text {
            timings.lap("render");
            out.push_str(&timings.text());
        }
        common::print(&out)?;
        Ok(if outcome.plans.is_empty() { ExitCode::from(1) } else { ExitCode::SUCCESS })
    }
}
