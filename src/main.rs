//! `htnc`: the command-line front end. It only parses arguments and wires library stages.

mod cli;

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::process::ExitCode;

use clap::Parser;

/// Serialising and dropping a deep plan's or covering tree's JSON recurse once per tree level
/// inside serde, out of reach of `htnc::stack::deep`; a large stack keeps long plans safe.
const STACK: usize = 1 << 30;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    // A stack segment of our own on the main thread: a thread would cost its creation and join
    // on every command (0.3 ms of `htnc hooks`' 2.4 here), a segment one mapping.
    let run = || if args.needs_deep_stack() { stacker::grow(STACK, || args.run()) } else { args.run() };
    match catch_unwind(AssertUnwindSafe(run)) {
        Ok(Ok(code)) => code,
        Ok(Err(e)) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
        Err(_) => {
            eprintln!("error: internal failure (a bug: please report the command and its input)");
            ExitCode::from(3)
        }
    }
}
