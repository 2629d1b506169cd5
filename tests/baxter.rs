//! The paper's Table I on the SMILE demonstrations (read from ../shared/corpora; skipped
//! with a notice when absent): exactly copct's counts, and the ground truth among the
//! minimum-cardinality covers.

mod common;

use htnc::explain::Count;

use htnc::explain::{Parsimony, smile};

#[test]
fn table_i_and_the_ground_truth() {
    let Some(dir) = common::corpora("baxter") else { return };
    let d = common::domain("domains/baxter.htn");
    assert_eq!(d.causes.max_len, 3);
    for (demo, n, tl, mc) in common::BAXTER_TABLE_I {
        let path = dir.join(format!("demo_{demo}.json"));
        let text = std::fs::read_to_string(&path).expect("demo");
        let json: serde_json::Value = serde_json::from_str(&text).expect("JSON");
        let obs = common::observations(&d, &text);
        assert_eq!(obs.len(), n, "{demo}: N");
        let e = common::explain(&d, &obs, Parsimony::MinCardinality);
        assert_eq!(
            (&e.counts.top_level, &e.counts.min_cardinality),
            (&Some(Count::Small(tl)), &Some(Count::Small(mc))),
            "{demo}: TL and MC"
        );
        let truth = smile::ground_truth(&json, &d.domain).expect("ground truth");
        let found = e.covers.iter().any(|cover| {
            cover.len() == truth.len()
                && cover.iter().zip(&truth).all(|(&r, t)| {
                    let i = &e.table.node(r).intention;
                    i.task == t.task && i.args.iter().zip(t.args.iter()).all(|(a, b)| a.is_none() || a == b)
                })
        });
        assert!(found, "{demo}: the ground truth is not among the minimum-cardinality covers");
        let view = htnc::output::explanation::View { domain: &d.domain, causes: &d.causes, obs: &obs, explanation: &e };
        insta::assert_snapshot!(format!("baxter_mc__{demo}"), view.text());
    }
}

#[test]
fn explain_reads_smile_files_from_the_command_line() {
    let Some(dir) = common::corpora("baxter") else { return };
    let demo = dir.join("demo_remove_red_drive_1.json");
    let run = common::htnc(&["explain", "domains/baxter.htn", demo.to_str().expect("path"), "--format", "json"]);
    assert_eq!(run.code, 0, "{}", run.stderr);
    let json: serde_json::Value = serde_json::from_str(&run.stdout).expect("JSON");
    assert_eq!(json["counts"]["top_level"], 4);
    assert_eq!(json["counts"]["min_cardinality"], 2);
    let dot = common::htnc(&["explain", "domains/baxter.htn", demo.to_str().expect("path"), "--format", "dot"]);
    assert!(
        dot.stdout.starts_with("digraph explanation {") && dot.stdout.contains("open-dock-drawer"),
        "{}",
        dot.stdout
    );
}
