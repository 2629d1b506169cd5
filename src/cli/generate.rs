//! `htnc generate DOMAIN PROBLEMS --count N --seed S -o corpus.jsonl`.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Duration;

use htnc::diagnostics::render;
use htnc::output::plan::session_json;
use htnc::planner::corpus;

use super::CliError;
use super::common;

/// Generate a plan-recognition corpus: random goals from a problem file, planned at random.
#[derive(clap::Args)]
pub struct Generate {
    /// The domain file.
    domain: PathBuf,
    /// A problem file whose problems are the candidate goals (one top-level task each).
    problems: PathBuf,
    /// Number of sessions.
    #[arg(long)]
    count: usize,
    /// Seed (the same seed gives the same corpus).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Output file (JSON lines).
    #[arg(short, long)]
    output: PathBuf,
    /// Stop each planning attempt after this many seconds (it then counts as no plan).
    #[arg(long, value_name = "S", value_parser = common::seconds)]
    timeout: Option<Duration>,
    /// Do not refine tasks deeper than this in the tree.
    #[arg(long)]
    max_depth: Option<usize>,
    #[command(flatten)]
    choices: common::Choices,
}

impl Generate {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let loaded = common::load(&[self.domain.clone(), self.problems.clone()])?;
        if common::report(&loaded, false) {
            return Ok(ExitCode::from(1));
        }
        let Some(d) = loaded.domains.first() else {
            return Err(CliError::Usage(format!("{} holds no domain", self.domain.display())));
        };
        let candidates: Vec<&htnc::ir::Problem> =
            loaded.problems_from(&self.problems.display().to_string()).map(|p| &p.problem).collect();
        if candidates.is_empty() {
            return Err(CliError::Usage(format!("{} holds no problem", self.problems.display())));
        }
        if let Some(p) = candidates.iter().find(|p| p.tasks.tasks().len() != 1) {
            return Err(CliError::Usage(format!(
                "problem `{}` has {} top-level tasks; a candidate goal is one task",
                p.name,
                p.tasks.tasks().len()
            )));
        }
        let limits = corpus::Limits {
            timeout: self.timeout,
            max_depth: self.max_depth,
            ordering: self.choices.ordering(),
            satisfiers: self.choices.satisfiers(),
            loop_check: self.choices.loop_check(),
        };
        let generated = match corpus::generate(&d.domain, &candidates, self.count, self.seed, limits) {
            Ok(g) => g,
            Err(e) => {
                eprint!("{}", render(&e, &loaded.sources[d.source], common::style()));
                return Ok(ExitCode::from(1));
            }
        };
        let io = |source| CliError::Io { path: self.output.display().to_string(), source };
        let mut out = std::io::BufWriter::new(std::fs::File::create(&self.output).map_err(io)?);
        for s in &generated.sessions {
            let line = session_json(&d.domain, candidates[s.problem], s);
            writeln!(out, "{line}").map_err(io)?;
        }
        out.flush().map_err(io)?;
        eprintln!("wrote {} sessions to {}", generated.sessions.len(), self.output.display());
        let m = generated.misses;
        if m.total() > 0 {
            eprintln!(
                "note: {} attempts found no plan and drew another goal: {} without one, {} cut by the depth limit, {} out of time",
                m.total(),
                m.no_plan,
                m.depth_limit,
                m.timed_out
            );
        }
        Ok(ExitCode::SUCCESS)
    }
}
