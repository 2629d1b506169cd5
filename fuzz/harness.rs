//! What each fuzz target does with one input, shared with the stable test suite
//! (`tests/fuzz_regressions.rs` runs every saved crash through the same functions). Each
//! function may return errors; it must never panic, hang or overflow.

use htnc::diagnostics::{Style, render};
use htnc::explain::{Options, Parsimony};
use htnc::planner::Ordering;
use htnc::{Hooks, Source};

const BLOCKS: &str = include_str!("../domains/blocks.htn");
const BAXTER: &str = include_str!("../domains/baxter.htn");
const BLOCKS_PROBLEM: &str = include_str!("../examples/blocks-problem.htn");
const TOY: &str = include_str!("../domains/toy.htn");
const BAXTER_PROFILE: &str = include_str!("../domains/baxter.scene.json");
const ROOMS: &str = include_str!("../examples/rooms-domain.hddl");
const ROOMS_PROBLEM: &str = include_str!("../examples/rooms-problem.hddl");

/// A `.htn` text: read, check, compile both tables, render every diagnostic, plan every problem.
pub fn read_htn(text: &str) {
    let loaded = htnc::load(vec![Source::new("input.htn", text)], &Hooks::builtin());
    for (i, d) in &loaded.diagnostics {
        let _ = render(d, &loaded.sources[*i], Style::PLAIN);
        let _ = htnc::diagnostics::to_json(d, &loaded.sources[*i]);
    }
    for d in &loaded.domains {
        let _ = htnc::output::tables::planner_json(&d.domain);
        let _ = htnc::output::tables::causes_text(&d.domain, &d.causes);
    }
    // Every problem planned briefly in each order, with and without the loop check, a few
    // plans each (the agenda's undo log is exercised by backtracking and by duplicates).
    for p in &loaded.problems {
        let d = &loaded.domains[p.domain].domain;
        for ordering in [Ordering::Interleaved, Ordering::SubtreeFirst, Ordering::Contiguous] {
            let options = htnc::planner::Options {
                plans: 3,
                ordering: Some(ordering),
                loop_check: Some(ordering != Ordering::Contiguous),
                max_depth: Some(50),
                timeout: Some(std::time::Duration::from_millis(20)),
                ..Default::default()
            };
            if let Ok(outcome) = htnc::planner::plan_problem(d, &p.problem, &options) {
                let _ = htnc::output::plan::View { domain: d, problem: "fuzz", outcome: &outcome, stats: Some(None) }
                    .text();
            }
        }
    }
}

fn domain(text: &str) -> htnc::CompiledDomain {
    let loaded = htnc::load(vec![Source::new("domain.htn", text)], &Hooks::builtin());
    loaded.domains.into_iter().next().expect("a bundled domain compiles")
}

/// An observation file in any of its forms (JSON, SMILE, s-expressions), against the blocks and
/// the Baxter domains; what reads is explained with a short time limit.
pub fn observations(text: &str) {
    let source = Source::new("observations.json", text);
    for d in [domain(BLOCKS), domain(BAXTER)] {
        match htnc::explain::observations::read(&source, &d.domain) {
            Ok(obs) => {
                let options = Options {
                    parsimony: Parsimony::MinCardinality,
                    max_covers: 4,
                    timeout: Some(std::time::Duration::from_millis(100)),
                    max_nodes: 20_000,
                    ..Options::default()
                };
                let _ = htnc::explain::explain(&d.domain, &d.causes, &obs, &options);
            }
            Err(errors) => {
                for e in &errors {
                    let _ = render(e, &source, Style::PLAIN);
                }
            }
        }
    }
}

/// A scene: read under the Baxter profile, validated, turned into facts and world poses,
/// matched to itself, and used as the template of a generated scene.
pub fn scene(text: &str) {
    let profile = htnc::imitation::Profile::from_json(BAXTER_PROFILE).expect("the bundled profile reads");
    match htnc::imitation::Scene::from_json(text, &profile) {
        Ok(scene) => {
            let facts = scene.facts(&profile);
            let _ = htnc::imitation::scene::world_poses(&facts, "at");
            let ids = scene.objects.iter().map(|o| o.id.clone()).collect();
            let _ = htnc::imitation::match_scenes(&scene, &scene, &ids, &Default::default());
            let _ = htnc::imitation::generate::new_scene(&scene, &profile, 7).to_json();
        }
        Err(errors) => {
            let source = Source::new("scene.json", text);
            for e in &errors {
                let _ = render(e, &source, Style::PLAIN);
            }
        }
    }
}

/// A corpus of JSON lines: read, and its sessions scored against the toy domain.
pub fn corpus(text: &str) {
    let d = domain(TOY);
    if let Ok(sessions) = htnc::eval::parse_corpus(text.as_bytes(), "corpus.jsonl", Some(8)) {
        let options = htnc::eval::EvalOptions { timeout: Some(std::time::Duration::from_millis(50)), jobs: 1 };
        let outcomes = htnc::eval::evaluate(&d.domain, &d.causes, &[], &sessions, &options, &|| {});
        let _ = htnc::eval::Report::new(&outcomes, 0.0, None).text();
    }
}

/// A plan (IPC format or JSON) verified against the bundled HDDL rooms problem, and against the
/// blocks domain's problem: every text gets a verdict.
pub fn verify_plan(text: &str) {
    let plan = Source::new("plan.txt", text);
    let Ok(plans) = htnc::verify::plans(&plan) else { return };
    let rooms = vec![Source::new("rooms-domain.hddl", ROOMS), Source::new("rooms-problem.hddl", ROOMS_PROBLEM)];
    let blocks = vec![Source::new("blocks.htn", BLOCKS), Source::new("tower.htn", BLOCKS_PROBLEM)];
    for sources in [rooms, blocks] {
        let loaded = htnc::load(sources, &Hooks::builtin());
        let p = loaded.problems.first().expect("a bundled problem checks");
        for h in &plans {
            let _ = htnc::verify::verify(&loaded.domains[p.domain].domain, &p.problem, h);
        }
    }
}

/// A small domain described by bytes, compiled from its text, and a sequence of its actions
/// explained: every count must agree with the covers enumerated.
pub fn compile_explain(spec: &Spec) {
    let text = spec.domain();
    let loaded = htnc::load(vec![Source::new("generated.htn", text.as_str())], &Hooks::builtin());
    let Some(d) = loaded.domains.first() else { return };
    let actions: Vec<serde_json::Value> = spec
        .observed
        .iter()
        .map(|&a| serde_json::json!([format!("!p{}", usize::from(a) % spec.primitives())]))
        .collect();
    let source = Source::new("obs.json", serde_json::json!({ "actions": actions }).to_string());
    let Ok(obs) = htnc::explain::observations::read(&source, &d.domain) else { return };
    let options = Options {
        parsimony: Parsimony::TopLevel,
        max_covers: 10_000,
        timeout: Some(std::time::Duration::from_millis(200)),
        max_nodes: 50_000,
        ..Options::default()
    };
    let Ok(e) = htnc::explain::explain(&d.domain, &d.causes, &obs, &options) else { return };
    if e.status == htnc::explain::Status::Complete {
        let counted = e.counts.top_level.as_ref().map(ToString::to_string);
        assert_eq!(counted, Some(e.covers.len().to_string()), "the count is the number of covers listed");
    }
}

/// A random small domain: primitives `!p0…`, compound tasks `c0…`, each method a child list.
#[derive(Debug, arbitrary::Arbitrary)]
pub struct Spec {
    primitives: u8,
    methods: Vec<(u8, Vec<u8>)>,
    observed: Vec<u8>,
}

impl Spec {
    fn primitives(&self) -> usize {
        usize::from(self.primitives % 4) + 1
    }

    /// The domain's text: children name a primitive (even byte) or a compound (odd byte).
    pub fn domain(&self) -> String {
        let compounds = self.methods.len().clamp(1, 5);
        let mut items: Vec<String> = (0..self.primitives()).map(|p| format!("(:operator (!p{p}) () () ())")).collect();
        for (task, children) in self.methods.iter().take(8) {
            let kids: Vec<String> = children
                .iter()
                .take(4)
                .map(|&c| {
                    if c % 2 == 0 {
                        format!("(!p{})", usize::from(c / 2) % self.primitives())
                    } else {
                        format!("(c{})", usize::from(c / 2) % compounds)
                    }
                })
                .collect();
            items.push(format!("(:method (c{}) () ({}))", usize::from(*task) % compounds, kids.join(" ")));
        }
        format!("(defdomain generated ({}))", items.join("\n"))
    }
}
