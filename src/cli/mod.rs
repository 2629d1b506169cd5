//! Subcommands, each a small struct with `run`.

mod check;
mod common;
mod compile;
mod eval;
mod explain;
mod export;
mod fmt;
mod generate;
mod hooks;
mod imitate;
mod lsp;
mod plan;
mod recognize;
mod verify;

use std::process::ExitCode;

use clap::{ArgMatches, FromArgMatches, Parser, Subcommand};

/// htnc: one HTN domain source for planning and for explaining observed actions.
#[derive(Parser)]
#[command(name = "htnc", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// A one-line documentation comment as clap's derive shows it: without its final period.
fn summary(doc: &'static str) -> &'static str {
    let doc = doc.trim();
    doc.strip_suffix('.').unwrap_or(doc)
}

/// The subcommands, each with the one line `htnc --help` lists it by. Each one's own arguments
/// are added only when it is the one run (or its help is shown): building every subcommand's
/// arguments was a third of the instructions of `htnc hooks`.
macro_rules! subcommands {
    ($(#[doc = $about:literal] $variant:ident($name:literal, $args:ty),)+) => {
        enum Command {
            $($variant($args),)+
        }

        impl Subcommand for Command {
            fn augment_subcommands(cmd: clap::Command) -> clap::Command {
                // The line is set again once the arguments are added, over the one their
                // struct's own documentation sets, as clap's derive does.
                cmd$(.subcommand(
                    clap::Command::new($name)
                        .about(summary($about))
                        .defer(|cmd| <$args as clap::Args>::augment_args(cmd).about(summary($about)).long_about(None)),
                ))+
            }

            fn augment_subcommands_for_update(cmd: clap::Command) -> clap::Command {
                Self::augment_subcommands(cmd)
            }

            fn has_subcommand(name: &str) -> bool {
                matches!(name, $($name)|+)
            }
        }

        impl FromArgMatches for Command {
            fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
                Self::from_arg_matches_mut(&mut matches.clone())
            }

            fn from_arg_matches_mut(matches: &mut ArgMatches) -> Result<Self, clap::Error> {
                match matches.remove_subcommand() {
                    $(Some((name, mut sub)) if name == $name => {
                        Ok(Command::$variant(<$args as FromArgMatches>::from_arg_matches_mut(&mut sub)?))
                    })+
                    _ => Err(clap::Error::new(clap::error::ErrorKind::MissingSubcommand)),
                }
            }

            fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
                *self = Self::from_arg_matches(matches)?;
                Ok(())
            }
        }

        impl Command {
            fn run(self) -> Result<ExitCode, CliError> {
                match self {
                    $(Command::$variant(c) => c.run(),)+
                }
            }
        }
    };
}

subcommands! {
    /// Check domain and problem files and report every diagnostic.
    Check("check", check::Check),
    /// Compile a domain and dump its planner or CAUSES table.
    Compile("compile", compile::Compile),
    /// Explain every session of a plan corpus and score it against its goal.
    Eval("eval", eval::Eval),
    /// Explain observed actions: top-level covers pruned by parsimony.
    Explain("explain", explain::Explain),
    /// Export a domain and its problems to HDDL, for other planners.
    Export("export", export::Export),
    /// Lay out .htn files in the canonical way (--check: only report which would change).
    Fmt("fmt", fmt::Fmt),
    /// Plan a problem (SHOP2 semantics).
    Plan("plan", plan::Plan),
    /// Learn method-choice probabilities from the true trees of a plan corpus.
    Priors("priors", recognize::Priors),
    /// Recognise the goals a plan prefix may serve, ranked by probability.
    Recognize("recognize", recognize::Recognize),
    /// Generate a plan-recognition corpus (JSON lines) by random planning.
    Generate("generate", generate::Generate),
    /// List the built-in hooks.
    Hooks("hooks", hooks::HooksCmd),
    /// Imitate a demonstration in a new scene: explain it, match its objects, plan.
    Imitate("imitate", imitate::Imitate),
    /// Serve the Language Server Protocol over stdio (for editors).
    Lsp("lsp", lsp::Lsp),
    /// Add the skill a demonstration shows to a domain as a new method.
    Learn("learn", imitate::Learn),
    /// Print a SMILE demonstration's initial scene, or a random new scene like it (--seed).
    Scene("scene", imitate::SceneCmd),
    /// Check a plan (IPC format or htnc's JSON) against a problem.
    Verify("verify", verify::Verify),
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
    /// Whether the command may recurse once per level of a plan or covering tree inside serde
    /// (printing or reading one), and so must run on the large stack segment. The others
    /// recurse at most as deep as the reader's nesting limit, which the main thread's stack
    /// holds, and are spared the segment's set-up (an eighth of `htnc hooks`).
    pub fn needs_deep_stack(&self) -> bool {
        !matches!(
            self.command,
            Command::Check(_) | Command::Compile(_) | Command::Export(_) | Command::Fmt(_) | Command::Hooks(_)
        )
    }

    /// Runs the chosen subcommand.
    pub fn run(self) -> Result<ExitCode, CliError> {
        self.command.run()
    }
}

#[cfg(test)]
mod tests {
    use std::time::Duration;

    use clap::CommandFactory;

    /// Every flag that takes a time limit: its long name says so.
    fn duration_flags() -> Vec<(String, String, usize, Vec<String>)> {
        let mut cli = super::Cli::command();
        cli.build();
        let mut out = Vec::new();
        for sub in cli.get_subcommands() {
            let positionals = sub.get_positionals().filter(|a| a.is_required_set()).count();
            let required: Vec<String> = sub
                .get_opts()
                .filter(|a| a.is_required_set())
                .filter_map(|a| a.get_long().map(|l| format!("--{l}=1")))
                .collect();
            for arg in sub.get_arguments() {
                if let Some(long) = arg.get_long().filter(|l| l.contains("timeout")) {
                    out.push((sub.get_name().to_string(), long.to_string(), positionals, required.clone()));
                }
            }
        }
        out
    }

    fn parse(sub: &str, flag: &str, positionals: usize, value: &str) -> Result<Option<Duration>, String> {
        let required = duration_flags().into_iter().find(|f| f.0 == sub && f.1 == flag).map(|f| f.3);
        let mut args = vec!["htnc".to_string(), sub.to_string()];
        args.extend((0..positionals).map(|i| format!("file{i}")));
        args.extend(required.unwrap_or_default());
        args.push(format!("--{flag}={value}"));
        let matches = super::Cli::command().try_get_matches_from(args).map_err(|e| e.to_string())?;
        let (_, sub_matches) = matches.subcommand().expect("a subcommand");
        Ok(sub_matches.get_one::<Duration>(&flag.replace('-', "_")).copied())
    }

    #[test]
    fn every_duration_flag_is_validated_by_clap_and_names_itself() {
        let flags = duration_flags();
        assert!(flags.len() >= 5, "plan, explain, imitate, eval and generate take time limits: {flags:?}");
        for (sub, flag, positionals, _) in &flags {
            assert_eq!(parse(sub, flag, *positionals, "2.5"), Ok(Some(Duration::from_millis(2500))), "{sub} --{flag}");
            assert_eq!(parse(sub, flag, *positionals, "0"), Ok(Some(Duration::ZERO)), "{sub} --{flag}");
            // Too large for any deadline: no deadline, never a panic.
            for huge in ["1e20", "1e19", "1e300"] {
                let limit = parse(sub, flag, *positionals, huge).expect(huge);
                let deadline = htnc::deadline::Deadline::after(std::time::Instant::now(), limit);
                assert!(!deadline.is_set(), "{sub} --{flag} {huge}: {limit:?} is no deadline");
            }
            for bad in ["nan", "inf", "-1", "-1e-9", "ten"] {
                let err = parse(sub, flag, *positionals, bad).expect_err(bad);
                assert!(
                    err.contains(&format!("--{flag}")),
                    "{sub} --{flag} {bad}: the message must name the flag: {err}"
                );
            }
        }
    }
}
