//! Embedding htnc: register a custom hook, compile a domain that calls it, plan, and explain.
//!
//! Run with `cargo run --example custom_hook`.

use htnc::explain::{Options, Parsimony, explain, observations};
use htnc::hooks::{Arity, HookError, Hooks};
use htnc::ir::Value;
use htnc::logic::State;
use htnc::output::explanation::View;
use htnc::{Source, load};

/// A delivery domain: a drone may fly a leg only if the battery's range covers it. `range`
/// is computed by the Rust hook registered below.
const DOMAIN: &str = r#"
(defdomain drones
  ((:operator (!fly ?d ?from ?to)
              ((at ?d ?from) (charge ?d ?c) (distance ?from ?to ?km) (<= ?km (range ?c)))
              ((at ?d ?from))
              ((at ?d ?to)))
   (:method (deliver ?d ?to)
            direct ((at ?d ?from) (charge ?d ?c) (distance ?from ?to ?km) (<= ?km (range ?c)))
            ((!fly ?d ?from ?to))
            via-hub ((at ?d ?from) (hub ?h))
            ((!fly ?d ?from ?h) (!fly ?d ?h ?to)))))
(defproblem parcel drones
  ((at d1 depot) (charge d1 40) (hub mill)
   (distance depot farm 30) (distance depot mill 8) (distance mill farm 9))
  ((deliver d1 farm)))
"#;

fn main() {
    let mut hooks = Hooks::builtin();
    // Registered before compiling: a misspelt `(rnage ?c)` would be a compile error.
    let registered =
        hooks.function("range", Arity::exactly(1), "kilometres a drone flies on a charge (percent)", |args| {
            let charge =
                args[0].as_f64().ok_or_else(|| HookError(format!("a charge is a number, not `{}`", args[0])))?;
            Ok(Value::Float(charge * 0.5))
        });
    // A name that is already taken (a built-in's, say) is refused rather than replaced.
    if let Err(e) = registered {
        eprintln!("{e}");
        std::process::exit(1);
    }

    let loaded = load(vec![Source::new("drones.htn", DOMAIN)], &hooks);
    for (i, d) in &loaded.diagnostics {
        eprint!("{}", htnc::diagnostics::render(d, &loaded.sources[*i], htnc::diagnostics::Style::PLAIN));
    }
    let (Some(d), Some(p)) = (loaded.domains.first(), loaded.problems.first()) else {
        std::process::exit(1);
    };

    // Top-down: 30 km is beyond a 40% charge (20 km), so the plan goes via the hub.
    let outcome = htnc::planner::plan(
        &d.domain,
        State::from_facts(&d.domain, &p.problem.facts),
        &p.problem.tasks,
        &Default::default(),
    )
    .expect("planning");
    let plan = &outcome.plans[0];
    println!(
        "{}",
        htnc::output::plan::View { domain: &d.domain, problem: "parcel", outcome: &outcome, stats: None }.text()
    );

    // Bottom-up: the same hook decides, in the state before the first action, why those
    // flights were made.
    let actions = plan.actions.iter().map(|a| (d.domain.tasks[a.task.index()].name, a.args.clone(), None)).collect();
    let obs = observations::replay(&d.domain, &p.problem.facts, actions).expect("the plan replays");
    let e =
        explain(&d.domain, &d.causes, &obs, &Options { parsimony: Parsimony::MinCardinality, ..Options::default() })
            .expect("explain");
    print!("{}", View { domain: &d.domain, causes: &d.causes, obs: &obs, explanation: &e }.text());
}
