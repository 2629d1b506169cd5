//! Explains one set of observations, or plans every problem of a file, N times in one process,
//! for instruction counts: under `valgrind --tool=callgrind`, (instructions with N − instructions
//! with 1) / (N − 1) is the cost of one pass, without the process start, the reading and the
//! domain's compile.
//!
//! Run with `cargo run --release --example repeat -- explain DOMAIN OBSERVATIONS [N]` or
//! `… -- plan DOMAIN PROBLEMS [N]`; `benches/instructions.sh` compares two commits with it.

use std::path::Path;

use htnc::explain::{Options, Parsimony, explain, observations};
use htnc::logic::State;
use htnc::{Hooks, Source, load, planner};

mod common;

fn main() -> std::process::ExitCode {
    common::exit_code(run)
}

const USAGE: &str = "usage: repeat explain DOMAIN OBSERVATIONS [N] | repeat plan DOMAIN PROBLEMS [N]";

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [what, domain, input, rest @ ..] = args.as_slice() else { return Err(USAGE.into()) };
    let times: usize = match rest.first() {
        Some(n) => n.parse().map_err(|_| format!("N must be a whole number of repetitions, not `{n}`"))?,
        None => 1,
    };
    match what.as_str() {
        "explain" => explain_times(domain, input, times),
        "plan" => plan_times(domain, input, times),
        _ => Err(USAGE.into()),
    }
}

fn read(path: &str) -> Result<Source, String> {
    Source::read(Path::new(path)).map_err(|e| format!("{path}: {e}"))
}

fn explain_times(domain: &str, obs: &str, times: usize) -> Result<(), String> {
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

fn plan_times(domain: &str, problems: &str, times: usize) -> Result<(), String> {
    let loaded = load(vec![read(domain)?, read(problems)?], &Hooks::builtin());
    if loaded.has_errors() {
        return Err(format!("{domain} or {problems} does not compile: `htnc check` says why"));
    }
    let d = &loaded.domains.first().ok_or(format!("{domain} defines no domain"))?.domain;
    for _ in 0..times {
        for p in &loaded.problems {
            let init = State::from_facts(d, &p.problem.facts);
            let outcome = planner::plan(d, init, &p.problem.tasks, &planner::Options::default());
            std::hint::black_box(&outcome.map_err(|e| e.to_string())?);
        }
    }
    Ok(())
}
