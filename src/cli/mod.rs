//! Subcommands, each a small struct with `run`.

mod check;
mod common;
mod compile;
mod eval;
mod explain;
mod generate;
mod hooks;
mod imitate;
mod plan;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// htnc: one HTN domain source for planning and for explaining observed actions.
#[derive(Parser)]
#[command(name = "htnc", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check domain and problem files and report every diagnostic.
    Check(check::Check),
    /// Compile a domain and dump its planner or CAUSES table.
    Compile(compile::Compile),
    /// Explain every session of a plan corpus and score it against its goal.
    Eval(eval::Eval),
    /// Explain observed actions: top-level covers pruned by parsimony.
    Explain(explain::Explain),
    /// Plan a problem (SHOP2 semantics).
    Plan(plan::Plan),
    /// Generate a plan-recognition corpus (JSON lines) by random planning.
    Generate(generate::Generate),
    /// List the built-in hooks.
    Hooks(hooks::HooksCmd),
    /// Imitate a demonstration in a new scene: explain it, match its objects, plan.
    Imitate(imitate::Imitate),
    /// Add the skill a demonstration shows to a domain as a new method.
    Learn(imitate::Learn),
    /// Print a SMILE demonstration's initial scene, or a random new scene like it (--seed).
    Scene(imitate::SceneCmd),
}

/// A failure that is not a diagnostic of the input (unreadable file, bad output path).
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The path as given.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// Arguments that do not fit together.
    #[error("{0}")]
    Usage(String),
}

impl Cli {
    /// Runs the chosen subcommand.
    pub fn run(self) -> Result<ExitCode, CliError> {
        match self.command {
            Command::Check(c) => c.run(),
            Command::Compile(c) => c.run(),
            Command::Eval(c) => c.run(),
            Command::Explain(c) => c.run(),
            Command::Plan(c) => c.run(),
            Command::Generate(c) => c.run(),
            Command::Hooks(c) => c.run(),
            Command::Imitate(c) => c.run(),
            Command::Learn(c) => c.run(),
            Command::Scene(c) => c.run(),
        }
    }
}
