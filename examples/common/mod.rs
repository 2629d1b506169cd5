//! What the examples share.

use std::process::ExitCode;

/// Runs an example's body: its error, if any, goes to standard error and fails the process.
pub fn exit_code(run: impl FnOnce() -> Result<(), String>) -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::FAILURE
        }
    }
}
