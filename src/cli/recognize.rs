//! `htnc recognize DOMAIN OBSERVATIONS` and `htnc priors DOMAIN CORPUS`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::eval::{self, priors};
use htnc::explain::{Model, Observations, Options, Parsimony};
use htnc::ir::{Domain, Fact};
use htnc::output::recognition::View;
use htnc::recognize::{self, RecognizeOptions};
use htnc::{CompiledDomain, Loaded};

use super::CliError;
use super::common::{self, Format};

/// Recognise the goals a plan prefix may serve, ranked by probability.
#[derive(clap::Args)]
pub struct Recognize {
    /// The domain file.
    domain: PathBuf,
    /// Observations (as for `explain`), or a corpus session (`goal`, `actions`, `init`) whose
    /// `actions` may be a prefix of its plan.
    observations: PathBuf,
    /// Probabilities learnt by `htnc priors` (default: uniform method choice).
    #[arg(long, value_name = "FILE")]
    priors: Option<PathBuf>,
    /// List at most this many goals.
    #[arg(long, value_name = "K", default_value_t = 10)]
    top: usize,
    /// Stop after this many seconds (the completion searches included).
    #[arg(long, value_name = "S", value_parser = common::seconds)]
    timeout: Option<Duration>,
    /// Facts shared by every session (a JSON array), after the observations' own `init`.
    #[arg(long, value_name = "FILE")]
    common_state: Option<PathBuf>,
    /// In a partially ordered domain, the bound on interleaving (see `explain`).
    #[arg(long, value_name = "K")]
    max_interleave: Option<usize>,
    /// Output format.
    #[arg(long, value_enum, default_value = "text")]
    format: Format,
    /// Also report seconds per phase (read, compile, recognize, render): a text line, or
    /// `timings` in the JSON.
    #[arg(long)]
    timings: bool,
}

impl Recognize {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let mut timings = common::Timings::start();
        let Some(loaded) = common::load_domain_timed(&self.domain, None, &mut timings)? else {
            return Ok(ExitCode::from(1));
        };
        let d = &loaded.domains[0];
        let model = match &self.priors {
            Some(p) => read_model(&d.domain, p)?,
            None => Model::uniform(&d.domain),
        };
        let common_state = read_common(self.common_state.as_deref())?;
        let Some((obs, goal)) = read_input(&loaded, d, &self.observations, &common_state)? else {
            return Ok(ExitCode::from(1));
        };
        timings.lap("read");
        let options = RecognizeOptions { timeout: self.timeout, max_interleave: self.max_interleave };
        let recognition = match recognize::recognize(&d.domain, &d.causes, &obs, &model, &options) {
            Ok(r) => r,
            Err(e) => {
                eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                return Ok(ExitCode::from(1));
            }
        };
        timings.lap("recognize");
        let truth = goal.map(|g| recognition.goals.iter().position(|c| c.intention.agrees(&g)));
        let view = View { domain: &d.domain, recognition: &recognition, top: self.top, truth };
        let mut out = match self.format {
            Format::Json if self.timings => timings.json_with(view.json()),
            Format::Json => common::json(&view.json()),
            Format::Text => view.text(),
            Format::Dot => return Err(CliError::Usage("recognize prints text or json".to_string())),
        };
        if self.timings && self.format == Format::Text {
            timings.lap("render");
            out.push_str(&timings.text());
        }
        common::print(&out)?;
        Ok(ExitCode::SUCCESS)
    }
}

/// A priors file's model for the domain.
pub fn read_model(domain: &Domain, path: &Path) -> Result<Model, CliError> {
    let text =
        std::fs::read_to_string(path).map_err(|source| CliError::Io { path: path.display().to_string(), source })?;
    priors::read_model(domain, &text).map_err(|m| {
        CliError::Usage(format!(
            "{}: {m}\n  help: write the file with `htnc priors DOMAIN CORPUS -o FILE` for this domain",
            path.display()
        ))
    })
}

fn read_common(path: Option<&Path>) -> Result<Vec<Fact>, CliError> {
    match path {
        None => Ok(Vec::new()),
        Some(p) => eval::read_facts(p).map_err(|e| CliError::Usage(e.to_string())),
    }
}

/// Observations to recognise, and their goal when they are a corpus session.
type Input = (common::Kept<Observations>, Option<htnc::tree::Intention>);

/// The observations, and the goal when the input is a corpus session.
fn read_input(loaded: &Loaded, d: &CompiledDomain, path: &Path, common: &[Fact]) -> Result<Option<Input>, CliError> {
    let source = common::read(path)?;
    let session = serde_json::from_str::<serde_json::Value>(&source.text).ok().filter(|j| j.get("goal").is_some());
    let Some(json) = session else {
        let obs = common::read_observations(loaded, d, path, common)?;
        return Ok(obs.map(|o| (o, None)));
    };
    let line = json.to_string();
    let sessions = match eval::parse_corpus(line.as_bytes(), &path.display().to_string(), None) {
        Ok(s) => s,
        Err(errors) => {
            for e in &errors {
                eprint!("{}", render(e, &htnc::Source::new("", ""), common::style()));
            }
            return Ok(None);
        }
    };
    let s = &sessions[0];
    match s.replay(&d.domain, common) {
        Ok(obs) => Ok(Some((std::mem::ManuallyDrop::new(obs), s.goal(&d.domain)))),
        Err(errors) => {
            for e in &errors {
                eprint!("{}", render(e, &source, common::style()));
            }
            Ok(None)
        }
    }
}

/// Learn the method-choice probabilities from the true trees of a corpus.
#[derive(clap::Args)]
pub struct Priors {
    /// The domain file.
    domain: PathBuf,
    /// The corpus (JSON lines with `goal`, `actions`, `init` and `tree`).
    corpus: PathBuf,
    /// Where to write the priors (JSON).
    #[arg(short, long)]
    output: PathBuf,
    /// Facts shared by every session (a JSON array of facts), after each session's `init`.
    #[arg(long)]
    common_state: Option<PathBuf>,
    /// Skip the first N sessions.
    #[arg(long, default_value_t = 0)]
    skip: usize,
    /// Use at most K sessions (after --skip).
    #[arg(long)]
    limit: Option<usize>,
    /// Time limit per session's explanation, in seconds.
    #[arg(long, value_name = "S", default_value = "1", value_parser = common::seconds)]
    timeout_per_session: Duration,
}

impl Priors {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let Some(loaded) = common::load_domain(&self.domain)? else { return Ok(ExitCode::from(1)) };
        let d = &loaded.domains[0];
        let common_state = read_common(self.common_state.as_deref())?;
        let Some(sessions) = read_sessions(&self.corpus, self.skip, self.limit) else { return Ok(ExitCode::from(1)) };
        let options = Options {
            parsimony: Parsimony::MinCardinality,
            max_covers: 1,
            timeout: Some(self.timeout_per_session),
            ..Options::default()
        };
        let counts = priors::train(&d.domain, &d.causes, &common_state, &sessions, &options);
        let text = common::json(&counts.to_json(&d.domain));
        std::fs::write(&self.output, text)
            .map_err(|source| CliError::Io { path: self.output.display().to_string(), source })?;
        common::print(&format!(
            "{} sessions; {} nodes counted, {} not found in their explanations; wrote {}\n",
            counts.sessions,
            counts.matched,
            counts.unmatched,
            self.output.display()
        ))?;
        Ok(ExitCode::SUCCESS)
    }
}

/// The corpus' sessions from `skip` on, at most `limit`; `None` after printing its errors.
pub fn read_sessions(path: &Path, skip: usize, limit: Option<usize>) -> Option<Vec<eval::Session>> {
    match eval::read_corpus_from(path, skip, limit) {
        Ok(s) => Some(s),
        Err(errors) => {
            for e in &errors {
                eprint!("{}", render(e, &htnc::Source::new("", ""), common::style()));
            }
            None
        }
    }
}
