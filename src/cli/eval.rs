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
    /// Write the histograms of cover counts as an SVG figure.
    #[arg(long)]
    plot: Option<PathBuf>,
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
        let sessions = match eval::read_corpus(&self.corpus, self.limit) {
            Ok(s) => s,
            Err(errors) => return Ok(corpus_error(&errors)),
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
        bar.finish_and_clear();
        let report = Report::new(&outcomes, started.elapsed().as_secs_f64(), eval::peak_memory());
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
            match report.svg() {
                Ok(svg) => write(path, &svg)?,
                Err(e) => return Err(CliError::Usage(format!("cannot draw the histograms: {e}"))),
            }
        }
        common::print(&report.text())?;
        Ok(ExitCode::SUCCESS)
    }
}
