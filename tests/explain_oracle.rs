//! EXPLAIN against a brute-force oracle written from the paper's definitions (Theorems 1 and 3:
//! sound and complete): random causal relations, compiled from real `.htn` sources.

mod common;

use std::collections::BTreeSet;

use htnc::explain::Parsimony;
use proptest::prelude::*;

/// Symbols 0..P are primitive (`!a`, `!b`, …); P.. are compound (`p`, `q`, …).
#[derive(Clone, Debug)]
struct Relation {
    primitives: usize,
    pairs: Vec<(usize, Vec<usize>)>,
}

fn name(r: &Relation, s: usize) -> String {
    if s < r.primitives {
        format!("!{}", (b'a' + s as u8) as char)
    } else {
        ((b'p' + (s - r.primitives) as u8) as char).to_string()
    }
}

fn source(r: &Relation) -> String {
    let mut s = String::from("(defdomain random (\n");
    for p in 0..r.primitives {
        s.push_str(&format!("  (:operator ({}) () () ())\n", name(r, p)));
    }
    for (u, v) in &r.pairs {
        let kids: Vec<String> = v.iter().map(|c| format!("({})", name(r, *c))).collect();
        s.push_str(&format!("  (:method ({}) () ({}))\n", name(r, *u), kids.join(" ")));
    }
    s.push_str("))\n");
    s
}

type Cover = Vec<(usize, usize, usize)>;

/// Every top-level cover, by the definitions: singleton covers of every span to a fixed point,
/// every tiling by them, minus those with a window of ≤ M roots that the relation causes.
fn oracle(r: &Relation, obs: &[usize]) -> BTreeSet<Cover> {
    let n = obs.len();
    let m = r.pairs.iter().map(|(_, v)| v.len()).max().unwrap_or(0);
    let mut cov = vec![vec![BTreeSet::new(); n + 1]; n + 1];
    for (j, &w) in obs.iter().enumerate() {
        cov[j][j + 1].insert(w);
    }
    loop {
        let mut changed = false;
        for (u, v) in &r.pairs {
            for j in 0..n {
                for k in j + 1..=n {
                    if !cov[j][k].contains(u) && splits(&cov, v, j, k) {
                        cov[j][k].insert(*u);
                        changed = true;
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut all = Vec::new();
    tilings(&cov, 0, n, &mut Vec::new(), &mut all);
    all.into_iter()
        .filter(|c| {
            !(0..c.len()).any(|a| {
                (a + 1..=c.len().min(a + m)).any(|b| {
                    let names: Vec<usize> = c[a..b].iter().map(|x| x.0).collect();
                    r.pairs.iter().any(|(_, v)| *v == names)
                })
            })
        })
        .collect()
}

fn splits(cov: &[Vec<BTreeSet<usize>>], v: &[usize], j: usize, k: usize) -> bool {
    match v {
        [] => j == k,
        [first, rest @ ..] => (j + 1..=k).any(|e| cov[j][e].contains(first) && splits(cov, rest, e, k)),
    }
}

fn tilings(cov: &[Vec<BTreeSet<usize>>], j: usize, n: usize, prefix: &mut Cover, out: &mut Vec<Cover>) {
    if j == n {
        out.push(prefix.clone());
        return;
    }
    for k in j + 1..=n {
        for &u in &cov[j][k] {
            prefix.push((u, j, k));
            tilings(cov, k, n, prefix, out);
            prefix.pop();
        }
    }
}

fn relation() -> impl Strategy<Value = Relation> {
    (1usize..=3, 1usize..=3)
        .prop_flat_map(|(p, c)| {
            let pair = (p..p + c, prop::collection::vec(0..p + c, 1..=3));
            (Just(p), prop::collection::vec(pair, 1..=6))
        })
        .prop_map(|(primitives, pairs)| {
            // A compound child without a method is no task at all; use a primitive instead.
            let heads: Vec<usize> = pairs.iter().map(|(u, _)| *u).collect();
            let pairs = pairs
                .into_iter()
                .map(|(u, v)| {
                    (
                        u,
                        v.into_iter()
                            .map(|c| if c >= primitives && !heads.contains(&c) { c % primitives } else { c })
                            .collect(),
                    )
                })
                .collect();
            Relation { primitives, pairs }
        })
}

fn as_strings(r: &Relation, covers: &BTreeSet<Cover>) -> BTreeSet<Vec<String>> {
    covers.iter().map(|c| c.iter().map(|(u, j, k)| format!("({}) [{j},{k})", name(r, *u))).collect()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn explain_matches_the_definitions(r in relation(), seq in prop::collection::vec(0usize..3, 1..=8)) {
        let obs: Vec<usize> = seq.into_iter().map(|s| s % r.primitives).collect();
        let d = common::compile("random.htn", &source(&r));
        let actions: Vec<String> = obs.iter().map(|&s| format!("[\"{}\"]", name(&r, s))).collect();
        let o = common::observations(&d, &format!("{{\"actions\": [{}]}}", actions.join(",")));
        let expected = oracle(&r, &obs);

        let tl = common::explain(&d, &o, Parsimony::TopLevel);
        prop_assert_eq!(common::cover_set(&d, &tl), as_strings(&r, &expected), "relation:\n{}", source(&r));
        prop_assert_eq!(&tl.counts.top_level, &Some(htnc::explain::Count::from(expected.len())));

        let mc = common::explain(&d, &o, Parsimony::MinCardinality);
        let min = expected.iter().map(Vec::len).min();
        let minimal: BTreeSet<Cover> = expected.iter().filter(|c| Some(c.len()) == min).cloned().collect();
        prop_assert_eq!(mc.counts.cardinality, min.map(|m| m as i64));
        prop_assert_eq!(&mc.counts.min_cardinality, &Some(htnc::explain::Count::from(minimal.len())));
        prop_assert_eq!(common::cover_set(&d, &mc), as_strings(&r, &minimal));
    }
}
