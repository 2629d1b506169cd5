//! Explains one set of observations N times in one process, for instruction counts: under
//! `valgrind --tool=callgrind`, (instructions with N − instructions with 1) / (N − 1) is one
//! explanation's cost, without the process start, the reading and the domain's compile.
//!
//! Run with `cargo run --release --example explain_repeat -- DOMAIN OBSERVATIONS [N]`; the
//! README ("Instructions per explanation") has the commands that compare two commits.

use std::path::Path;

use htnc::explain::{Options, Parsimony, explain, observations};
use htnc::{Hooks, Source, load};

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            std::process::ExitCode::FAILURE
        }
    }
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [domain, obs, rest @ ..] = args.as_slice() else {
        return Err("usage: explain_repeat DOMAIN OBSERVATIONS [N]".into());
    };
    let times: usize = match rest.first() {
        Some(n) => n.parse().map_err(|_| format!("N must be a whole number of repetitions, not `{n}`"))?,
        None => 1,
    };
    let read = |path: &str| Source::read(Path::new(path)).map_err(|e| format!("{path}: {e}"));
    let loaded = load(vec![read(domain)?], &Hooks::builtin());
    if loaded.has_errors() {
        return Err(format!("{domain} does not compile: `htnc check {domain}` says why"));
    }
    let compiled = loaded.domains.into_iter().next().ok_or(format!("{domain} defines no domain"))?;
    let obs = observations::read(&read(obs)?, &compiled.domain)
        .map_err(|errors| errors.iter().map(|e| format!("{obs}: {e}")).collect::<Vec<_>>().join("\n"))?;
    let options = Options { parsimony: Parsimony::MinCardinality, ..Options::default() };
    for _ in 0..times {
        let explanation = explain(&compiled.domain, &compiled.causes, &obs, &options).map_err(|e| e.to_string())?;
        std::hint::black_box(&explanation);
    }
    Ok(())
}
