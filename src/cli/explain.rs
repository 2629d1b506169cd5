//! `htnc explain DOMAIN OBSERVATIONS`.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::explain::{self, Options, Parsimony};
use htnc::output::explanation::View;

use super::CliError;
use super::common::{self, Format};

/// Explain an observed action sequence: its top-level covers, pruned by parsimony.
#[derive(clap::Args)]
pub struct Explain {
    /// The domain file.
    domain: PathBuf,
    /// Observations: JSON (`init` + `actions`, or `steps`) or `(observations …)`.
    observations: PathBuf,
    /// Which covers to select.
    #[arg(long, value_enum, default_value = "min-cardinality")]
    parsimony: Parsimony,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// List at most this many covers.
    #[arg(long, default_value_t = 1000)]
    max_covers: usize,
    /// Refuse to build a table of singleton sub-covers larger than this (a memory guard).
    #[arg(long, value_name = "N", default_value_t = htnc::explain::Options::default().max_nodes)]
    max_nodes: usize,
    /// Stop after this many seconds and report what was found.
    #[arg(long, value_name = "S", value_parser = common::seconds)]
    timeout: Option<Duration>,
    /// In a partially ordered domain, allow at most K other observations between the first and
    /// last leaf of a node whose subtree interleaves (0: no interleaving); default: no bound.
    #[arg(long, value_name = "K")]
    max_interleave: Option<usize>,
    /// A problem whose initial state (with its objects' HDDL types) the observations start from,
    /// before their own `init` facts.
    #[arg(long, value_name = "FILE")]
    problem: Option<PathBuf>,
    /// Which problem of --problem's file, when it holds several.
    #[arg(long, requires = "problem")]
    name: Option<String>,
    /// Also report seconds per phase (read, compile, explain, render): a text line, or
    /// `timings` in the JSON.
    #[arg(long)]
    timings: bool,
    /// Prefix covers: the observations may stop before the last intention is finished; its
    /// tree is then unfinished, and a completion of it is searched from the last state.
    #[arg(long)]
    prefix: bool,
    /// Method-choice probabilities (from `htnc priors`) for `--parsimony most-probable`
    /// (default: uniform).
    #[arg(long, value_name = "FILE")]
    priors: Option<PathBuf>,
}

impl Explain {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let mut timings = common::Timings::start();
        let Some(loaded) = common::load_domain_timed(&self.domain, self.problem.as_deref(), &mut timings)? else {
            return Ok(ExitCode::from(1));
        };
        let (d, background) = match &self.problem {
            Some(file) => {
                let p = common::choose_problem(&loaded, file, self.name.as_deref())?;
                (&loaded.domains[p.domain], p.problem.facts.as_slice())
            }
            None => (&loaded.domains[0], &[][..]),
        };
        let Some(obs) = common::read_observations(&loaded, d, &self.observations, background)? else {
            return Ok(ExitCode::from(1));
        };
        timings.lap("read");
        let options = Options {
            parsimony: self.parsimony,
            max_covers: self.max_covers,
            timeout: self.timeout,
            max_nodes: self.max_nodes,
            max_interleave: self.max_interleave,
            prefix: self.prefix,
            complete_last_roots_only: false,
        };
        let model = match &self.priors {
            Some(p) => Some(super::recognize::read_model(&d.domain, p)?),
            None => None,
        };
        let explanation = match explain::explain_with(&d.domain, &d.causes, &obs, &options, model.as_ref()) {
            Ok(e) => e,
            Err(e) => {
                eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                return Ok(ExitCode::from(1));
            }
        };
        timings.lap("explain");
        let view = View { domain: &d.domain, causes: &d.causes, obs: &obs, explanation: &explanation };
        let mut out = match self.format {
            Format::Text => view.text(),
            Format::Json if self.timings => timings.json_with(view.json()),
            Format::Json => common::json(&view.json()),
            Format::Dot => view.dot(),
        };
        if self.timings && self.format == Format::Text {
            timings.lap("render");
            out.push_str(&timings.text());
        }
        common::print(&out)?;
        Ok(ExitCode::SUCCESS)
    }
}
