//! `htnc hooks`: the built-in hooks and their arities.

use std::process::ExitCode;

use htnc::Hooks;
use htnc::hooks::HookKind;

use super::CliError;

/// List the built-in hooks.
#[derive(clap::Args)]
pub struct HooksCmd {}

impl HooksCmd {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let mut out = String::new();
        for hook in Hooks::builtin().iter() {
            let kind = match hook.kind() {
                HookKind::Test => "test",
                HookKind::Function => "function",
            };
            let line =
                format!("{:<10} {:<8} args: {:<10} {}\n", hook.name.as_str(), kind, hook.arity.to_string(), hook.doc);
            out.push_str(&line);
        }
        // One write, not one per line (stdout is line-buffered).
        super::common::print(&out)?;
        Ok(ExitCode::SUCCESS)
    }
}
