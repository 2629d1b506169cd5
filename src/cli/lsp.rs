//! `htnc lsp`.

use std::process::ExitCode;

use super::CliError;

/// Serve the Language Server Protocol over stdin and stdout until the client exits.
#[derive(clap::Args)]
pub struct Lsp {}

impl Lsp {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let (connection, io) = lsp_server::Connection::stdio();
        let served = htnc::lsp::serve(&connection, htnc::Hooks::builtin());
        drop(connection);
        io.join().map_err(|source| CliError::Io { path: "stdio".to_string(), source })?;
        served.map_err(|e| CliError::Usage(e.to_string()))?;
        Ok(ExitCode::SUCCESS)
    }
}
