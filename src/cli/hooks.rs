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
        for hook in Hooks::builtin().iter() {
            let kind = match hook.kind() {
                HookKind::Test => "test",
                HookKind::Function => "function",
            };
            println!("{:<10} {:<8} args: {:<10} {}", hook.name.as_str(), kind, hook.arity.to_string(), hook.doc);
        }
        Ok(ExitCode::SUCCESS)
    }
}
