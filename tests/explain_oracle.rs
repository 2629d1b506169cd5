//! EXPLAIN against brute-force oracles written from the definitions: the paper's (Theorems 1
//! and 3: sound and complete) for totally ordered relations, and the README's interleaved
//! covering trees for partially ordered ones. Random causal relations, compiled from real
//! `.htn` sources.

mod common;

use std::collections::BTreeSet;

use htnc::explain::Parsimony;
use proptest::prelude::*;

/// Symbols 0..P are primitive (`!a`, `!b`, …); P.. are compound (`p`, `q`, …). Each pair
/// is a parent, its children, and how they are ordered.
#[derive(Clone, Debug)]
struct Relation {
    primitives: usize,
    pairs: Vec<(usize, Vec<usize>, Order)>,
}

/// The orders a method's subtasks may have (the last two need three of them).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Order {
    Ordered,
    Unordered,
    /// The first, then the other two in any order.
    FirstThenEither,
    /// The first two in any order, then the last.
    EitherThenLast,
}

impl Order {
    /// Whether child `a` must come before child `b` (of `n`).
    fn before(self, n: usize, a: usize, b: usize) -> bool {
        match self {
            _ if n < 3 && self != Order::Unordered => a < b,
            Order::Ordered => a < b,
            Order::Unordered => false,
            Order::FirstThenEither => a == 0 && b > 0,
            Order::EitherThenLast => a < 2 && b == 2,
        }
    }

    fn subtasks(self, kids: &[String]) -> String {
        match (self, kids) {
            (Order::Unordered, _) => format!("(:unordered {})", kids.join(" ")),
            (Order::FirstThenEither, [a, b, c]) => format!("({a} (:unordered {b} {c}))"),
            (Order::EitherThenLast, [a, b, c]) => format!("((:unordered {a} {b}) {c})"),
            _ => format!("({})", kids.join(" ")),
        }
    }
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
    for (u, v, order) in &r.pairs {
        let kids: Vec<String> = v.iter().map(|c| format!("({})", name(r, *c))).collect();
        s.push_str(&format!("  (:method ({}) () {})\n", name(r, *u), order.subtasks(&kids)));
    }
    s.push_str("))\n");
    s
}

type Cover = Vec<(usize, usize, usize)>;

/// Every top-level cover, by the definitions: singleton covers of every span to a fixed point,
/// every tiling by them, minus those with a window of ≤ M roots that the relation causes.
fn oracle(r: &Relation, obs: &[usize]) -> BTreeSet<Cover> {
    let n = obs.len();
    let m = r.pairs.iter().map(|(_, v, _)| v.len()).max().unwrap_or(0);
    let mut cov = vec![vec![BTreeSet::new(); n + 1]; n + 1];
    for (j, &w) in obs.iter().enumerate() {
        cov[j][j + 1].insert(w);
    }
    loop {
        let mut changed = false;
        for (u, v, _) in &r.pairs {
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
                    r.pairs.iter().any(|(_, v, _)| *v == names)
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

/// Random relations; with `partial`, methods' subtasks are ordered in any of the four ways, and
/// the first compound task has a method whose two compound subtasks may interleave (random
/// relations seldom have one).
fn relation(partial: bool) -> impl Strategy<Value = Relation> {
    let orders = if partial { 0usize..4 } else { 0usize..1 };
    let compounds = if partial { 3usize..=3 } else { 1usize..=3 };
    (1usize..=3, compounds)
        .prop_flat_map(move |(p, c)| {
            let pair = (p..p + c, prop::collection::vec(0..p + c, 1..=3), orders.clone());
            let pairs = prop::collection::vec(pair, 1..=5).prop_map(move |mut pairs| {
                if partial {
                    let first: Vec<usize> = pairs[0].1.iter().map(|&c| c % p).collect();
                    pairs.insert(0, (p, vec![p + 1, p + 2], 1));
                    pairs.insert(1, (p + 1, first.clone(), 0));
                    pairs.insert(2, (p + 2, first.into_iter().rev().chain([0]).collect(), 0));
                }
                pairs
            });
            (Just(p), pairs)
        })
        .prop_map(|(primitives, pairs)| {
            // A compound child without a method is no task at all; use a primitive instead.
            let heads: Vec<usize> = pairs.iter().map(|(u, _, _)| *u).collect();
            let order = [Order::Ordered, Order::Unordered, Order::FirstThenEither, Order::EitherThenLast];
            let pairs = pairs
                .into_iter()
                .map(|(u, v, o)| {
                    let v = v
                        .into_iter()
                        .map(|c| if c >= primitives && !heads.contains(&c) { c % primitives } else { c })
                        .collect();
                    (u, v, order[o])
                })
                .collect();
            Relation { primitives, pairs }
        })
}

/// Checks EXPLAIN's top-level and minimum-cardinality covers and counts against the oracle's
/// covers; returns the top-level explanation.
fn check_covers(
    d: &htnc::CompiledDomain,
    o: &htnc::explain::Observations,
    r: &Relation,
    expected: &BTreeSet<Cover>,
) -> Result<htnc::explain::Explanation, TestCaseError> {
    let tl = common::explain(d, o, Parsimony::TopLevel);
    prop_assert_eq!(common::cover_set(d, &tl), as_strings(r, expected), "relation:\n{}", source(r));
    prop_assert_eq!(&tl.counts.top_level, &Some(htnc::explain::Count::from(expected.len())));

    let mc = common::explain(d, o, Parsimony::MinCardinality);
    let min = expected.iter().map(Vec::len).min();
    let minimal: BTreeSet<Cover> = expected.iter().filter(|c| Some(c.len()) == min).cloned().collect();
    prop_assert_eq!(mc.counts.cardinality, min.map(|m| m as i64));
    prop_assert_eq!(&mc.counts.min_cardinality, &Some(htnc::explain::Count::from(minimal.len())));
    prop_assert_eq!(common::cover_set(d, &mc), as_strings(r, &minimal));
    Ok(tl)
}

fn as_strings(r: &Relation, covers: &BTreeSet<Cover>) -> BTreeSet<Vec<String>> {
    covers.iter().map(|c| c.iter().map(|(u, j, k)| format!("({}) [{j},{k})", name(r, *u))).collect()).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn explain_matches_the_definitions(r in relation(false), seq in prop::collection::vec(0usize..3, 1..=8)) {
        let obs: Vec<usize> = seq.into_iter().map(|s| s % r.primitives).collect();
        let d = common::compile("random.htn", &source(&r));
        let actions: Vec<String> = obs.iter().map(|&s| format!("[\"{}\"]", name(&r, s))).collect();
        let o = common::observations(&d, &format!("{{\"actions\": [{}]}}", actions.join(",")));
        check_covers(&d, &o, &r, &oracle(&r, &obs))?;
    }
}

/// Sets of observations, one bit each.
type Leaves = u32;

/// Every top-level cover of an interleaving relation, by the README's definitions: every
/// (task, leaf set) a covering tree can have, to a fixed point (children partition the leaves,
/// and a child that must come before another has all its leaves before the other's first),
/// then every tiling of the observations by contiguous roots, minus those with a window of
/// roots that some order of some method's children spells.
fn interleaved_oracle(r: &Relation, obs: &[usize]) -> BTreeSet<Cover> {
    let n = obs.len();
    let mut cov: Vec<BTreeSet<usize>> = vec![BTreeSet::new(); 1 << n];
    for (j, &w) in obs.iter().enumerate() {
        cov[1 << j].insert(w);
    }
    loop {
        let mut changed = false;
        for (u, v, order) in &r.pairs {
            for set in 1..(1u32 << n) {
                if !cov[set as usize].contains(u) && partitions(&cov, v, *order, set, &mut Vec::new()) {
                    cov[set as usize].insert(*u);
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
    let span = |j: usize, k: usize| ((1u32 << k) - 1) & !((1u32 << j) - 1);
    let mut intervals = vec![vec![BTreeSet::new(); n + 1]; n + 1];
    for j in 0..n {
        for k in j + 1..=n {
            intervals[j][k] = cov[span(j, k) as usize].clone();
        }
    }
    let mut all = Vec::new();
    tilings(&intervals, 0, n, &mut Vec::new(), &mut all);
    all.into_iter()
        .filter(|c| {
            !(0..c.len()).any(|a| {
                (a + 1..=c.len()).any(|b| {
                    let names: Vec<usize> = c[a..b].iter().map(|x| x.0).collect();
                    r.pairs.iter().any(|(_, v, order)| spells(v, *order, &names))
                })
            })
        })
        .collect()
}

/// Whether `set` splits into one non-empty part per child, each covered by its child, with
/// the order's constraints between the parts.
fn partitions(cov: &[BTreeSet<usize>], v: &[usize], order: Order, rest: Leaves, parts: &mut Vec<Leaves>) -> bool {
    let i = parts.len();
    if i == v.len() {
        let first = |s: Leaves| s.trailing_zeros();
        let last = |s: Leaves| 31 - s.leading_zeros();
        return rest == 0
            && (0..v.len())
                .all(|a| (0..v.len()).all(|b| !order.before(v.len(), a, b) || last(parts[a]) < first(parts[b])));
    }
    // Every non-empty subset of what is left, as child i's leaves.
    let mut sub = rest;
    while sub != 0 {
        if cov[sub as usize].contains(&v[i]) {
            parts.push(sub);
            let ok = partitions(cov, v, order, rest & !sub, parts);
            parts.pop();
            if ok {
                return true;
            }
        }
        sub = (sub - 1) & rest;
    }
    false
}

/// Whether roots named `names`, one after another, are the children of a method in some
/// order its constraints allow.
fn spells(v: &[usize], order: Order, names: &[usize]) -> bool {
    fn place(v: &[usize], order: Order, names: &[usize], used: &mut Vec<usize>) -> bool {
        if used.len() == v.len() {
            return true;
        }
        (0..v.len()).any(|c| {
            let free = !used.contains(&c)
                && v[c] == names[used.len()]
                && (0..v.len()).all(|b| !order.before(v.len(), b, c) || used.contains(&b));
            free && {
                used.push(c);
                let ok = place(v, order, names, used);
                used.pop();
                ok
            }
        })
    }
    v.len() == names.len() && place(v, order, names, &mut Vec::new())
}

/// One case of the interleaved oracle; returns whether interleaving changed the answer (the
/// covers differ from those of contiguous trees only).
fn interleaved_case(r: &Relation, obs: &[usize]) -> Result<bool, TestCaseError> {
    let d = common::compile("random.htn", &source(r));
    let actions: Vec<String> = obs.iter().map(|&s| format!("[\"{}\"]", name(r, s))).collect();
    let o = common::observations(&d, &format!("{{\"actions\": [{}]}}", actions.join(",")));
    let tl = check_covers(&d, &o, r, &interleaved_oracle(r, obs))?;
    prop_assert_eq!(tl.status, htnc::explain::Status::Complete);

    let options = htnc::explain::Options {
        parsimony: Parsimony::TopLevel,
        max_covers: 1_000_000,
        max_interleave: Some(0),
        ..Default::default()
    };
    let contiguous = htnc::explain::explain(&d.domain, &d.causes, &o, &options).expect("explain");
    Ok(common::cover_set(&d, &contiguous) != common::cover_set(&d, &tl))
}

/// xorshift64: enough randomness for choosing decompositions.
fn next(rng: &mut u64) -> usize {
    *rng ^= *rng << 13;
    *rng ^= *rng >> 7;
    *rng ^= *rng << 17;
    (*rng >> 33) as usize
}

/// The actions of a random decomposition of `symbol`, each method's children merged at random
/// as its order allows; `None` past a small depth or length.
fn decompose(r: &Relation, symbol: usize, rng: &mut u64, depth: usize) -> Option<Vec<usize>> {
    if symbol < r.primitives {
        return Some(vec![symbol]);
    }
    let methods: Vec<&(usize, Vec<usize>, Order)> = r.pairs.iter().filter(|(u, _, _)| *u == symbol).collect();
    if depth > 4 || methods.is_empty() {
        return None;
    }
    let (_, v, order) = methods[next(rng) % methods.len()];
    let parts: Vec<Vec<usize>> = v.iter().map(|&c| decompose(r, c, rng, depth + 1)).collect::<Option<_>>()?;
    if parts.iter().map(Vec::len).sum::<usize>() > 8 {
        return None;
    }
    // Take the next action of a random child whose predecessors are all done.
    let mut taken = vec![0; parts.len()];
    let mut out = Vec::new();
    loop {
        let ready: Vec<usize> = (0..parts.len())
            .filter(|&c| taken[c] < parts[c].len())
            .filter(|&c| (0..parts.len()).all(|b| !order.before(v.len(), b, c) || taken[b] == parts[b].len()))
            .collect();
        if ready.is_empty() {
            return Some(out);
        }
        let c = ready[next(rng) % ready.len()];
        out.push(parts[c][taken[c]]);
        taken[c] += 1;
    }
}

#[test]
fn interleaved_explain_matches_the_definitions() {
    // A fixed seed: the share of cases that interleave is then fixed too.
    let config = ProptestConfig { cases: 3000, ..ProptestConfig::default() };
    let rng = proptest::test_runner::TestRng::deterministic_rng(proptest::test_runner::RngAlgorithm::ChaCha);
    let mut runner = proptest::test_runner::TestRunner::new_with_rng(config, rng);
    let interleaved = std::cell::Cell::new(0);
    let strategy = (relation(true), prop::collection::vec(0usize..3, 1..=8), any::<u64>());
    runner
        .run(&strategy, |(r, seq, seed)| {
            // Mostly the actions of a random interleaved decomposition (random sequences are
            // rarely covered by interleaved trees), else a random sequence.
            let mut rng = seed | 1;
            let root = r.pairs[if seed % 8 == 1 { seed as usize % r.pairs.len() } else { 0 }].0;
            let sampled = (0..50).find_map(|_| decompose(&r, root, &mut rng, 0).filter(|a| a.len() > 1));
            let obs = match sampled {
                Some(acts) if seed % 8 != 0 => acts,
                _ => seq.into_iter().map(|s| s % r.primitives).collect(),
            };
            interleaved.set(interleaved.get() + interleaved_case(&r, &obs)? as usize);
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    // The cases must exercise interleaving, not only contiguous trees.
    assert!(interleaved.get() >= 300, "only {} of 3000 cases interleave", interleaved.get());
}
