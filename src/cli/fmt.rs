//! `htnc fmt FILE… [--check]`.

use std::path::PathBuf;
use std::process::ExitCode;

use htnc::syntax::format::{Unformattable, format_source};

use super::CliError;
use super::common;

/// Lay out `.htn` files in the canonical way, in place; exit 1 if a file cannot be read as
/// s-expressions or, with `--check`, would change.
#[derive(clap::Args)]
pub struct Fmt {
    /// The `.htn` (or SHOP2) files.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// Change nothing: name the files that would change, and exit 1 if there are any.
    #[arg(long)]
    check: bool,
}

impl Fmt {
    pub fn run(self) -> Result<ExitCode, CliError> {
        let mut failed = false;
        for path in &self.files {
            let source = common::read(path)?;
            let formatted = match format_source(&source) {
                Ok(text) => text,
                Err(Unformattable::Syntax(errors)) => {
                    let style = common::style();
                    for e in &errors {
                        eprint!("{}", htnc::diagnostics::render(e, &source, style));
                    }
                    eprintln!("{}: not formatted: fix the syntax errors above first", path.display());
                    failed = true;
                    continue;
                }
                Err(Unformattable::Language(language)) => {
                    eprintln!(
                        "{}: not formatted: `fmt` lays out .htn and SHOP2 files, not {}",
                        path.display(),
                        language.name()
                    );
                    failed = true;
                    continue;
                }
            };
            if formatted == *source.text {
                continue;
            }
            if self.check {
                println!("would reformat {}", path.display());
                failed = true;
            } else {
                std::fs::write(path, formatted)
                    .map_err(|source| CliError::Io { path: path.display().to_string(), source })?;
            }
        }
        Ok(if failed { ExitCode::from(1) } else { ExitCode::SUCCESS })
    }
}
