//! Planning the shared IPC 2020 HTN problems (`../shared/corpora/ipc2020`), with and without the
//! loop check: one benchmark per problem and setting, skipped with a notice when the corpus is
//! absent; a setting that does not plan within 2 s is reported and not measured.

use std::path::{Path, PathBuf};
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use htnc::planner::{Options, Status, plan_problem};

mod common;

/// Every problem of the corpus with its domain file.
fn problems(root: &Path) -> Vec<(PathBuf, PathBuf)> {
    let mut out = Vec::new();
    for track in ["total-order", "partial-order"] {
        let Ok(domains) = std::fs::read_dir(root.join(track)) else { continue };
        let mut dirs: Vec<PathBuf> = domains.filter_map(|e| e.ok().map(|e| e.path())).collect();
        dirs.sort();
        for dir in dirs {
            let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
                .map(|es| es.filter_map(|e| e.ok().map(|e| e.path())).collect())
                .unwrap_or_default();
            files.sort();
            let hddl = |p: &&PathBuf| p.extension().is_some_and(|x| x == "hddl");
            let is_domain = |p: &PathBuf| p.file_name().is_some_and(|n| n.to_string_lossy().contains("domain"));
            let shared = files.iter().find(|p| p.file_name().is_some_and(|n| n == "domain.hddl"));
            for p in files.iter().filter(hddl).filter(|p| !is_domain(p)) {
                // Monroe-FO gives each problem its own domain file: NAME-domain.hddl.
                let own =
                    p.with_file_name(format!("{}-domain.hddl", p.file_stem().unwrap_or_default().to_string_lossy()));
                let domain = if own.is_file() { own } else { shared.cloned().unwrap_or_default() };
                out.push((domain, p.clone()));
            }
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let Some(root) = common::corpus("ipc2020", "the IPC 2020 planning benchmarks") else { return };
    for (domain, problem) in problems(&root) {
        let loaded = common::load(&[&domain.display().to_string(), &problem.display().to_string()]);
        let (d, p) = (&loaded.domains[0].domain, &loaded.problems[0].problem);
        let name = problem.strip_prefix(&root).unwrap_or(&problem).display().to_string();
        for (setting, loop_check) in [("loop-check", true), ("no-loop-check", false)] {
            let probe =
                Options { loop_check: Some(loop_check), timeout: Some(Duration::from_secs(2)), ..Options::default() };
            let outcome = plan_problem(d, p, &probe).expect("plan");
            if outcome.status != Status::Found {
                eprintln!("NOTICE: {name} with {setting}: {:?} within 2 s; not measured", outcome.status);
                continue;
            }
            let options = Options { loop_check: Some(loop_check), ..Options::default() };
            c.bench_function(&format!("ipc/{name}/{setting}"), |b| {
                b.iter(|| plan_problem(d, p, &options).expect("plan"))
            });
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(Duration::from_millis(300)).measurement_time(Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
