//! Structured random inputs for every reader, on stable Rust (the fuzz targets' harness, fed by
//! proptest): JSON documents built from the keys and shapes the formats use, so that random
//! inputs get deep into the readers.

#[allow(dead_code)]
#[path = "../fuzz/harness.rs"]
mod harness;

use proptest::prelude::*;
use serde_json::{Value, json};

/// JSON values made of the formats' own words and shapes.
fn document() -> impl Strategy<Value = Value> {
    let leaf = prop_oneof![
        Just(json!(null)),
        any::<bool>().prop_map(Value::from),
        prop_oneof![Just(0i64), Just(1), Just(2), Just(-1), any::<i64>()].prop_map(Value::from),
        prop_oneof![Just(0.5f64), Just(-0.0), Just(1e300), Just(2.0)].prop_map(Value::from),
        prop::sample::select(vec![
            "!pickup",
            "!stack",
            "!unstack",
            "!putdown",
            "a",
            "b",
            "table",
            "nothing",
            "move arm and grasp",
            "release",
            "move grasped object",
            "Block",
            "DockDrawer",
            "Cartridge",
            "dock-case",
            "discard-bin",
            "!g",
            "!m",
            "!r",
            "p",
            "left",
            "all",
        ])
        .prop_map(Value::from),
    ];
    let keys = prop::sample::select(vec![
        "init",
        "actions",
        "steps",
        "state",
        "action",
        "objects",
        "gripping",
        "task",
        "args",
        "id",
        "type",
        "parent",
        "pose",
        "R",
        "t",
        "attributes",
        "reach",
        "relations",
        "goal",
        "tree",
        "children",
        "ground_truth",
    ]);
    leaf.prop_recursive(5, 64, 6, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::vec((keys.clone(), inner), 0..5)
                .prop_map(|kv| Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn observation_documents_never_panic(doc in document()) {
        harness::observations(&doc.to_string());
    }

    #[test]
    fn scenes_never_panic(doc in document()) {
        harness::scene(&doc.to_string());
    }

    #[test]
    fn corpora_never_panic(lines in prop::collection::vec(document(), 0..4)) {
        let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
        harness::corpus(&text);
    }

    #[test]
    fn generated_domains_explain_consistently(bytes in prop::collection::vec(any::<u8>(), 0..200)) {
        let mut data = arbitrary::Unstructured::new(&bytes);
        if let Ok(spec) = <harness::Spec as arbitrary::Arbitrary>::arbitrary(&mut data) {
            harness::compile_explain(&spec);
        }
    }
}
