//! `htnc`: the command-line front end. It only parses arguments and wires library stages.

mod cli;

use std::process::ExitCode;

use clap::Parser;

/// Planning and explaining recurse once per plan step; a large stack keeps long plans safe.
const STACK: usize = 1 << 30;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    let worker = std::thread::Builder::new().stack_size(STACK).spawn(move || args.run());
    match worker.map(|w| w.join()) {
        Ok(Ok(Ok(code))) => code,
        Ok(Ok(Err(e))) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Ok(Err(_)) => {
            eprintln!("error: internal failure (a bug: please report the command and its input)");
            ExitCode::from(3)
        }
        Err(e) => {
            eprintln!("error: cannot start: {e}");
            ExitCode::from(2)
        }
    }
}
