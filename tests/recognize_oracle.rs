//! Prefix covers and goal probabilities against brute force written from the README's
//! definitions: every (partial) covering tree enumerated, every tiling of the observations by
//! roots, probabilities summed tree by tree. Random totally ordered causal relations compiled
//! from real `.htn` sources, with random method-choice models.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use htnc::explain::{Model, Options, Parsimony};
use htnc::recognize::{RecognizeOptions, recognize};
use proptest::prelude::*;

/// Symbols 0..P are primitive (`!a`, …), P.. compound (`p`, …); each pair is a method: a
/// parent and its children, in order.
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

/// A root of a prefix cover: symbol, first observation, one past the last, finished.
type Root = (usize, usize, usize, bool);

/// Brute force over one relation, observations and model (probability per method, in the
/// order of `pairs`; prior per symbol).
struct Oracle<'a> {
    r: &'a Relation,
    obs: &'a [usize],
    method: &'a [f64],
    prior: &'a [f64],
}

impl Oracle<'_> {
    /// The probabilities of every covering tree of `u` over `[j, k)` (finished) or over
    /// `[j, n)` with subtasks left (unfinished), no node repeating on a path.
    fn trees(&self, u: usize, j: usize, k: usize, finished: bool, path: &mut Vec<Root>) -> Vec<f64> {
        let me = (u, j, k, finished);
        if path.contains(&me) {
            return Vec::new();
        }
        if u < self.r.primitives {
            return if finished && k == j + 1 && self.obs[j] == u { vec![1.0] } else { Vec::new() };
        }
        path.push(me);
        let mut out = Vec::new();
        for (m, (parent, v)) in self.r.pairs.iter().enumerate() {
            if *parent != u {
                continue;
            }
            // Observed children: all of them (finished), or a first few with the last one
            // finished and more to come, or the last one unfinished.
            let shapes: Vec<(usize, bool)> = if finished {
                vec![(v.len(), true)]
            } else {
                (1..=v.len()).flat_map(|i| [(i, false)].into_iter().chain((i < v.len()).then_some((i, true)))).collect()
            };
            for (i, last_finished) in shapes {
                for p in self.splits(&v[..i], j, k, last_finished, path) {
                    out.push(self.method[m] * p);
                }
            }
        }
        path.pop();
        out
    }

    /// Products of tree probabilities over every way `kids` cover `[j, k)` one after another,
    /// the last finished or not.
    fn splits(&self, kids: &[usize], j: usize, k: usize, last_finished: bool, path: &mut Vec<Root>) -> Vec<f64> {
        match kids {
            [] => Vec::new(),
            [last] => self.trees(*last, j, k, last_finished, path),
            [first, rest @ ..] => {
                let mut out = Vec::new();
                for e in j + 1..k {
                    let heads = self.trees(*first, j, e, true, path);
                    if heads.is_empty() {
                        continue;
                    }
                    for tail in self.splits(rest, e, k, last_finished, path) {
                        out.extend(heads.iter().map(|h| h * tail));
                    }
                }
                out
            }
        }
    }

    /// Every prefix cover with its weight: roots tile the observations, only the last may be
    /// unfinished, and no window of roots is (the beginning of) some method's children.
    fn covers(&self) -> BTreeMap<Vec<Root>, f64> {
        let n = self.obs.len();
        let symbols =
            self.r.primitives + self.r.pairs.iter().map(|(u, _)| u + 1 - self.r.primitives).max().unwrap_or(0);
        let mut out = BTreeMap::new();
        let mut stack: Vec<(Vec<Root>, f64)> = vec![(Vec::new(), 1.0)];
        while let Some((roots, w)) = stack.pop() {
            let at = roots.last().map_or(0, |r| r.2);
            if at == n {
                if self.top_level(&roots) {
                    out.insert(roots, w);
                }
                continue;
            }
            for u in 0..symbols {
                for k in at + 1..=n {
                    for finished in [true, false] {
                        if !finished && k != n {
                            continue;
                        }
                        let total: f64 = self.trees(u, at, k, finished, &mut Vec::new()).iter().sum();
                        if total > 0.0 {
                            let mut next = roots.clone();
                            next.push((u, at, k, finished));
                            stack.push((next, w * self.prior[u] * total));
                        }
                    }
                }
            }
        }
        out
    }

    fn top_level(&self, roots: &[Root]) -> bool {
        let n = self.obs.len();
        !(0..roots.len()).any(|a| {
            (a + 1..=roots.len()).any(|b| {
                let names: Vec<usize> = roots[a..b].iter().map(|x| x.0).collect();
                // A window that reaches the last observation may be the beginning of an
                // unfinished parent's children; any other must be all of some parent's.
                let to_end = roots[b - 1].2 == n;
                self.r.pairs.iter().any(|(_, v)| {
                    v.len() >= names.len() && v[..names.len()] == names[..] && (to_end || v.len() == names.len())
                })
            })
        })
    }
}

/// Whether every compound symbol has a finite decomposition (so that every unfinished tree
/// can be completed, as the relation has no preconditions).
fn productive(r: &Relation) -> bool {
    let heads: BTreeSet<usize> = r.pairs.iter().map(|(u, _)| *u).collect();
    let mut done: BTreeSet<usize> = (0..r.primitives).collect();
    loop {
        let before = done.len();
        for (u, v) in &r.pairs {
            if v.iter().all(|c| done.contains(c)) {
                done.insert(*u);
            }
        }
        if done.len() == before {
            return heads.iter().all(|h| done.contains(h));
        }
    }
}

fn relation() -> impl Strategy<Value = Relation> {
    (1usize..=2, 1usize..=3)
        .prop_flat_map(|(p, c)| {
            let pair = (p..p + c, prop::collection::vec(0..p + c, 1..=3));
            (Just(p), prop::collection::vec(pair, 1..=5))
        })
        .prop_map(|(primitives, pairs)| {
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
        .prop_filter("every compound symbol decomposes", productive)
}

/// A random model: per method a probability (normalised over its parent's methods), per
/// symbol a prior.
fn model(d: &htnc::CompiledDomain, r: &Relation, weights: &[u32]) -> (Model, Vec<f64>, Vec<f64>) {
    let w = |i: usize| f64::from(weights[i % weights.len()]);
    let mut method = Vec::new();
    for (m, (u, _)) in r.pairs.iter().enumerate() {
        let total: f64 = r.pairs.iter().enumerate().filter(|(_, (x, _))| x == u).map(|(i, _)| w(i)).sum();
        method.push(w(m) / total);
    }
    let symbols = r.primitives + r.pairs.iter().map(|(u, _)| u + 1 - r.primitives).max().unwrap_or(0);
    let prior: Vec<f64> = (0..symbols).map(|s| w(s + 7) / 100.0).collect();
    let mut m = Model::uniform(&d.domain);
    for (s, p) in prior.iter().enumerate() {
        // A compound symbol without methods is no task.
        if let Some(task) = d.domain.task(htnc::ir::Symbol::intern(&name(r, s))) {
            m.goal[task.index()] = *p;
        }
    }
    // Methods are compiled in the order written: one branch each.
    for (i, p) in method.iter().enumerate() {
        m.branch[i][0] = *p;
    }
    (m, method, prior)
}

fn observations(d: &htnc::CompiledDomain, r: &Relation, obs: &[usize]) -> htnc::explain::Observations {
    let actions: Vec<String> = obs.iter().map(|&s| format!("[\"{}\"]", name(r, s))).collect();
    common::observations(d, &format!("{{\"actions\": [{}]}}", actions.join(",")))
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1e-300)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1000, ..ProptestConfig::default() })]

    #[test]
    fn prefix_covers_and_counts_match_the_definitions(r in relation(), seq in prop::collection::vec(0usize..2, 1..=6)) {
        let obs: Vec<usize> = seq.into_iter().map(|s| s % r.primitives).collect();
        let d = common::compile("random.htn", &source(&r));
        let o = observations(&d, &r, &obs);
        let options = Options { parsimony: Parsimony::TopLevel, max_covers: 1_000_000, prefix: true, ..Options::default() };
        let e = htnc::explain::explain(&d.domain, &d.causes, &o, &options).expect("explain");
        let oracle = Oracle { r: &r, obs: &obs, method: &vec![1.0; r.pairs.len()], prior: &[1.0; 16] };
        let expected: BTreeSet<Vec<String>> = oracle.covers().keys().map(|c| c.iter().map(|&(u, j, k, f)| {
            format!("({}) [{j},{k}){}", name(&r, u), if f { "" } else { " unfinished" })
        }).collect()).collect();
        let found: BTreeSet<Vec<String>> = e.covers.iter().map(|c| c.iter().map(|&id| {
            let n = e.table.node(id);
            format!("({}) [{},{}){}", d.domain.tasks[n.intention.task.index()].name, n.start, n.end, if n.unfinished { " unfinished" } else { "" })
        }).collect()).collect();
        prop_assert_eq!(&found, &expected, "relation:\n{}observations {:?}", source(&r), obs);
        prop_assert_eq!(e.counts.top_level, Some(htnc::explain::Count::from(expected.len())));
        for &id in e.covers.iter().flatten() {
            if let Some(c) = e.table.completions.get(&id) {
                prop_assert!(matches!(c, htnc::explain::complete::Completion::Found(_)), "{c:?}");
            }
        }
    }

    #[test]
    fn goal_probabilities_are_the_sums_over_enumerated_trees(
        r in relation(),
        seq in prop::collection::vec(0usize..2, 1..=6),
        weights in prop::collection::vec(1u32..10, 24),
    ) {
        let obs: Vec<usize> = seq.into_iter().map(|s| s % r.primitives).collect();
        let d = common::compile("random.htn", &source(&r));
        let o = observations(&d, &r, &obs);
        let (m, method, prior) = model(&d, &r, &weights);
        let oracle = Oracle { r: &r, obs: &obs, method: &method, prior: &prior };

        // Inside probabilities of the complete table.
        let e = common::explain(&d, &o, Parsimony::TopLevel);
        let inside = htnc::explain::probability::inside(&e.table, &d.causes, &m);
        for (id, node) in e.table.nodes.iter().enumerate() {
            let u = (0..16).find(|&s| d.domain.tasks[node.intention.task.index()].name.as_str() == name(&r, s)).expect("a symbol");
            let brute: f64 = oracle.trees(u, node.start as usize, node.end as usize, true, &mut Vec::new()).iter().sum();
            prop_assert!(close(inside[id], brute), "node {id} ({}) [{},{}): {} vs {}\n{}", name(&r, u), node.start, node.end, inside[id], brute, source(&r));
        }

        // Goals: the last roots of the minimum-cardinality prefix covers.
        let covers = oracle.covers();
        let min = covers.keys().map(Vec::len).min();
        let mut by_goal: BTreeMap<String, f64> = BTreeMap::new();
        for (c, w) in covers.iter().filter(|(c, _)| Some(c.len()) == min) {
            *by_goal.entry(name(&r, c[c.len() - 1].0)).or_default() += w;
        }
        let total: f64 = by_goal.values().sum();
        let found = recognize(&d.domain, &d.causes, &o, &m, &RecognizeOptions::default()).expect("recognize");
        let got: BTreeMap<String, f64> = found.goals.iter().map(|g| (d.domain.tasks[g.intention.task.index()].name.to_string(), g.probability)).collect();
        prop_assert_eq!(got.keys().collect::<Vec<_>>(), by_goal.keys().collect::<Vec<_>>(), "{}", source(&r));
        for (g, w) in &by_goal {
            prop_assert!(close(got[g], w / total), "{g}: {} vs {}\n{}observations {:?}", got[g], w / total, source(&r), obs);
        }
        let sum: f64 = found.goals.iter().map(|g| g.probability).sum();
        prop_assert!(found.goals.is_empty() || close(sum, 1.0));
    }
}
