//! `htnc eval DOMAIN CORPUS.jsonl`.

use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::{Duration, Instant};

use htnc::diagnostics::render;
use htnc::eval::{self, EvalOptions, Report};

use super::CliError;
use super::common;

/// Explain every session of a plan corpus and score it against its goal.
#[derive(clap::Args)]
pub struct Eval {
    /// The domain file.
    domain: PathBuf,
    /// The corpus (JSON lines: `id`, `goal`, `actions`, `init`, …).
    corpus: PathBuf,
    /// Facts shared by every session (a JSON array of facts), after each session's `init`.
    #[arg(long)]
    common_state: Option<PathBuf>,
    /// Time limit per session, in seconds.
    #[arg(long, value_name = "S", default_value = "1", value_parser = common::seconds)]
    timeout_per_session: Duration,
    /// Worker threads (default: all cores).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Evaluate only the first K sessions.
    #[arg(long)]
    limit: Option<usize>,
    /// Write the report as JSON.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Write one JSON line per session.
    #[arg(long)]
    sessions_out: Option<PathBuf>,
    /// Write the histograms of cover counts as an SVG figure (with --prefix-curve, the
    /// curves instead).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Skip the first N sessions (to evaluate on sessions held out from `htnc priors`).
    #[arg(long, default_value_t = 0)]
    skip: usize,
    /// Also recognise every prefix of every session and report the curve (`prefix_curve`).
    #[arg(long)]
    prefix_curve: bool,
    /// Method-choice probabilities for --prefix-curve (default: uniform).
    #[arg(long, value_name = "FILE", requires = "prefix_curve")]
    priors: Option<PathBuf>,
}

fn write(path: &PathBuf, text: &str) -> Result<(), CliError> {
    std::fs::write(path, text).map_err(|source| CliError::Io { path: path.display().to_string(), source })
}

impl Eval {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let started = Instant::now();
        let loaded = common::load(std::slice::from_ref(&self.domain))?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(1));
        }
        let Some(d) = loaded.domains.first() else {
            return Err(CliError::Usage(format!("{} holds no domain", self.domain.display())));
        };
        let corpus_error = |errors: &[eval::CorpusError]| {
            for e in errors {
                eprint!("{}", render(e, &htnc::Source::new("", ""), common::style()));
            }
            ExitCode::from(1)
        };
        let common_state = match &self.common_state {
            Some(p) => match eval::read_facts(p) {
                Ok(f) => f,
                Err(e) => return Ok(corpus_error(std::slice::from_ref(&e))),
            },
            None => Vec::new(),
        };
        let Some(sessions) = super::recognize::read_sessions(&self.corpus, self.skip, self.limit) else {
            return Ok(ExitCode::from(1));
        };
        let model = match &self.priors {
            Some(p) => super::recognize::read_model(&d.domain, p)?,
            None => htnc::explain::Model::uniform(&d.domain),
        };
        let bar = if std::io::stderr().is_terminal() {
            indicatif::ProgressBar::new(sessions.len() as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        bar.set_style(
            indicatif::ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} sessions ({eta} left)")
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        let options = EvalOptions { timeout: Some(self.timeout_per_session), jobs: self.jobs };
        let outcomes = eval::evaluate(&d.domain, &d.causes, &common_state, &sessions, &options, &|| bar.inc(1));
        let curves = self.prefix_curve.then(|| {
            bar.set_position(0);
            eval::curve::prefix_curves(&d.domain, &d.causes, &common_state, &sessions, &model, &options, &|| bar.inc(1))
        });
        bar.finish_and_clear();
        let mut report = Report::new(&outcomes, started.elapsed().as_secs_f64(), eval::peak_memory());
        report.prefix_curve = curves.as_deref().map(eval::curve::Curve::new);
        if let Some(path) = &self.sessions_out {
            let io = |source| CliError::Io { path: path.display().to_string(), source };
            let mut out = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
            for o in &outcomes {
                writeln!(out, "{}", serde_json::to_string(o).unwrap_or_default()).map_err(io)?;
            }
            out.flush().map_err(io)?;
        }
        if let Some(path) = &self.output {
            write(path, &common::json(&report))?;
        }
        if let Some(path) = &self.plot {
            let svg = match &report.prefix_curve {
                Some(c) => c.svg(),
                None => report.svg(),
            };
            match svg {
                Ok(svg) => write(path, &svg)?,
                Err(e) => return Err(CliError::Usage(format!("cannot draw the histograms: {e}"))),
            }
        }
        common::print(&report.text())?;
        Ok(ExitCode::SUCCESS)
    }
}
