//! EXPLAIN speed on the bundled domains: the complete explanation, counts included.

use criterion::{Criterion, criterion_group, criterion_main};
use htnc::Source;
use htnc::explain::{Options, Parsimony, explain, observations};

mod common;

fn compiled(path: &str) -> htnc::CompiledDomain {
    common::load(&[path]).domains.into_iter().next().expect("domain")
}

fn bench(c: &mut Criterion) {
    let toy = compiled("domains/toy.htn");
    let blocks = compiled("domains/blocks.htn");
    let long_gmr: Vec<String> = (0..30).map(|i| format!("[\"!{}\"]", ["g", "m", "r"][i % 3])).collect();
    let cases = [
        ("toy-fig2e", &toy, std::fs::read_to_string("examples/toy-fig2e.json").expect("read")),
        ("toy-gmr", &toy, std::fs::read_to_string("examples/toy-gmr.json").expect("read")),
        ("toy-gmr-x5", &toy, format!("{{\"actions\": [{}]}}", long_gmr.join(","))),
        ("blocks-tower", &blocks, std::fs::read_to_string("examples/blocks-tower.json").expect("read")),
    ];
    for (name, d, text) in &cases {
        let obs = observations::read(&Source::new(*name, text.as_str()), &d.domain).expect("observations");
        let options = Options { parsimony: Parsimony::MinCardinality, ..Options::default() };
        c.bench_function(&format!("explain/{name}"), |b| {
            b.iter(|| explain(&d.domain, &d.causes, &obs, &options).expect("explain"))
        });
    }
    let Some(dir) = common::corpus("baxter", "the Baxter demonstrations") else { return };
    let baxter = compiled("domains/baxter.htn");
    for demo in [
        "remove_red_drive_1",
        "remove_red_drive_2",
        "replace_red_with_green_1",
        "replace_red_with_green_2",
        "replace_red_with_spare_1",
        "replace_red_with_spare_2",
        "swap_red_with_green_1",
        "swap_red_with_green_2",
        "il",
        "ai",
        "um",
    ] {
        let source = Source::read(&dir.join(format!("demo_{demo}.json"))).expect("demo");
        let obs = observations::read(&source, &baxter.domain).expect("observations");
        let options = Options { parsimony: Parsimony::MinCardinality, ..Options::default() };
        c.bench_function(&format!("explain/baxter/{demo}"), |b| {
            b.iter(|| explain(&baxter.domain, &baxter.causes, &obs, &options).expect("explain"))
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
