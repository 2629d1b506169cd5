//! copct's `explain(causes, w, M)` over the user's own `causes` function, for `htnc.copct`.
//!
//! copct recomputes its table of singleton sub-covers level by level until nothing changes,
//! calling `causes` for every product of covers at every level. This computes the same least
//! fixed point once, span by span in order of length: a span's covers by two or more children
//! come from shorter spans, which are complete by then, and its covers by one child are closed
//! under `causes` last. `causes` is called once per distinct child sequence of covers (its
//! answers are remembered), which is where the time of a Python `causes` goes.
//!
//! Covers are compared as Python compares them: every element (observation or cause) is
//! interned through a dict, so equal and equally hashed objects are one element, as in copct's
//! sets.

use std::time::{Duration, Instant};

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PySet, PyTuple};
use rustc_hash::{FxHashMap, FxHashSet};
use smallvec::SmallVec;

/// An interned Python object (an observation or a cause).
type Id = u32;

/// The depth and size figures of one covering tree: shortest and longest causal chain, nodes.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
struct Stats {
    d_min: u32,
    d_max: u32,
    size: u64,
}

impl Stats {
    const LEAF: Stats = Stats { d_min: 0, d_max: 0, size: 1 };

    /// The figures of a parent whose children's figures fold to `self`.
    fn parent(self) -> Stats {
        Stats { d_min: self.d_min + 1, d_max: self.d_max + 1, size: self.size + 1 }
    }

    /// Two sibling trees' figures together (before the parent adds its level).
    fn beside(self, other: Stats) -> Stats {
        Stats { d_min: self.d_min.min(other.d_min), d_max: self.d_max.max(other.d_max), size: self.size + other.size }
    }
}

/// One singleton sub-cover of a span: copct's `(u, v, d_min, d_max, ts)`.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Entry {
    u: Id,
    v: Box<[Id]>,
    stats: Stats,
}

/// The covers of one span, and the same grouped by root for building parents.
#[derive(Default)]
struct Span {
    entries: FxHashSet<Entry>,
    by_root: FxHashMap<Id, FxHashSet<Stats>>,
    /// Every child sequence of a cover of this span (for the top-level test).
    children: FxHashSet<Box<[Id]>>,
}

impl Span {
    fn add(&mut self, e: Entry) -> bool {
        if self.entries.contains(&e) {
            return false;
        }
        self.by_root.entry(e.u).or_default().insert(e.stats);
        self.children.insert(e.v.clone());
        self.entries.insert(e);
        true
    }
}

/// Why a run stopped early.
enum Stop {
    TimedOut,
    Python(PyErr),
}

struct Explainer<'py> {
    py: Python<'py>,
    causes: Bound<'py, PyAny>,
    ids: Bound<'py, PyDict>,
    objects: Vec<Bound<'py, PyAny>>,
    memo: FxHashMap<Box<[Id]>, Box<[Id]>>,
    n: usize,
    max_children: usize,
    spans: Vec<Span>,
    deadline: Option<Instant>,
    checks: u32,
}

impl<'py> Explainer<'py> {
    fn span(&self, j: usize, k: usize) -> &Span {
        &self.spans[j * (self.n + 1) + k]
    }

    fn intern(&mut self, o: Bound<'py, PyAny>) -> PyResult<Id> {
        if let Some(id) = self.ids.get_item(&o)? {
            return id.extract();
        }
        let id = self.objects.len() as Id;
        self.ids.set_item(&o, id)?;
        self.objects.push(o);
        Ok(id)
    }

    /// Stops on the timeout, or on Ctrl-C (checked every 256 calls).
    fn check(&mut self) -> Result<(), Stop> {
        self.checks = self.checks.wrapping_add(1);
        if self.checks.is_multiple_of(256) {
            self.py.check_signals().map_err(Stop::Python)?;
        }
        match self.deadline {
            Some(d) if Instant::now() > d => Err(Stop::TimedOut),
            _ => Ok(()),
        }
    }

    /// The user's `causes` of a child sequence, asked once per sequence.
    fn causes_of(&mut self, children: &[Id]) -> Result<Box<[Id]>, Stop> {
        if let Some(c) = self.memo.get(children) {
            return Ok(c.clone());
        }
        self.check()?;
        let args = PyTuple::new(self.py, children.iter().map(|&c| &self.objects[c as usize])).map_err(Stop::Python)?;
        let answer = self.causes.call1((args,)).map_err(Stop::Python)?;
        let mut parents = Vec::new();
        for p in answer.try_iter().map_err(Stop::Python)? {
            let id = self.intern(p.map_err(Stop::Python)?).map_err(Stop::Python)?;
            if !parents.contains(&id) {
                parents.push(id);
            }
        }
        let parents: Box<[Id]> = parents.into();
        self.memo.insert(children.into(), parents.clone());
        Ok(parents)
    }

    /// Fills every span, shortest first.
    fn fill(&mut self, w: &[Id]) -> Result<(), Stop> {
        for len in 1..=self.n {
            for (j, &first) in w.iter().enumerate().take(self.n + 1 - len) {
                let mut span = Span::default();
                if len == 1 {
                    span.add(Entry { u: first, v: Box::new([]), stats: Stats::LEAF });
                }
                for m in 2..=self.max_children.min(len) {
                    self.by_children(j, j + len, m, &mut Vec::new(), &mut span)?;
                }
                self.close_unary(&mut span)?;
                self.spans[j * (self.n + 1) + j + len] = span;
            }
        }
        Ok(())
    }

    /// Adds the covers of `start..end` by `m` more children after `prefix` (roots of covers of
    /// consecutive spans from the first child's start).
    fn by_children(
        &mut self,
        start: usize,
        end: usize,
        m: usize,
        prefix: &mut Vec<(usize, usize, Id)>,
        out: &mut Span,
    ) -> Result<(), Stop> {
        let from = prefix.last().map_or(start, |&(_, k, _)| k);
        if m == 1 {
            let roots: Vec<Id> = self.span(from, end).by_root.keys().copied().collect();
            for u in roots {
                prefix.push((from, end, u));
                self.parents(prefix, out)?;
                prefix.pop();
            }
            return Ok(());
        }
        // Leave at least one observation for each child still to come.
        for k in from + 1..=end - (m - 1) {
            let roots: Vec<Id> = self.span(from, k).by_root.keys().copied().collect();
            for u in roots {
                prefix.push((from, k, u));
                self.by_children(start, end, m - 1, prefix, out)?;
                prefix.pop();
            }
        }
        Ok(())
    }

    /// Adds the parents of one child sequence, with every combination of its children's figures.
    fn parents(&mut self, children: &[(usize, usize, Id)], out: &mut Span) -> Result<(), Stop> {
        let v: Box<[Id]> = children.iter().map(|&(_, _, u)| u).collect();
        let parents = self.causes_of(&v)?;
        if parents.is_empty() {
            return Ok(());
        }
        let mut folded: FxHashSet<Stats> = FxHashSet::default();
        for (i, &(j, k, u)) in children.iter().enumerate() {
            let mine = &self.span(j, k).by_root[&u];
            folded = match i {
                0 => mine.clone(),
                _ => folded.iter().flat_map(|a| mine.iter().map(move |b| a.beside(*b))).collect(),
            };
        }
        for &cu in parents.iter() {
            for s in &folded {
                out.add(Entry { u: cu, v: v.clone(), stats: s.parent() });
            }
        }
        Ok(())
    }

    /// Adds the covers by one child until there are no more (a cause of a cause of …).
    fn close_unary(&mut self, span: &mut Span) -> Result<(), Stop> {
        let mut work: Vec<(Id, Stats)> =
            span.by_root.iter().flat_map(|(&u, stats)| stats.iter().map(move |&s| (u, s))).collect();
        let mut seen: FxHashSet<(Id, Stats)> = work.iter().copied().collect();
        while let Some((u, s)) = work.pop() {
            for &cu in self.causes_of(&[u])?.iter() {
                let entry = Entry { u: cu, v: Box::new([u]), stats: s.parent() };
                if span.add(entry) && seen.insert((cu, s.parent())) {
                    work.push((cu, s.parent()));
                }
            }
        }
        Ok(())
    }
}

/// One top-level cover: its roots with the span each covers and its figures.
struct Cover {
    roots: Vec<(usize, usize, Id, Stats)>,
}

impl Explainer<'_> {
    /// Every top-level cover of `w[k..]` after `cover`, as copct's `topLevelCovers` yields
    /// them: a root is skipped when it and the roots just before it are the children of a
    /// cover of their span (then they are not top-level).
    fn top_level(&mut self, cover: &mut Cover, out: &mut Vec<Cover>, max: usize) -> Result<bool, Stop> {
        let k = cover.roots.last().map_or(0, |r| r.1);
        if k == self.n {
            out.push(Cover { roots: cover.roots.clone() });
            self.check()?;
            return Ok(out.len() <= max);
        }
        for k1 in k + 1..=self.n {
            let here: Vec<(Id, Stats)> = self.span(k, k1).entries.iter().map(|e| (e.u, e.stats)).collect();
            for (u, stats) in here {
                if self.mid_level(&cover.roots, k1, u) {
                    continue;
                }
                cover.roots.push((k, k1, u, stats));
                let go_on = self.top_level(cover, out, max)?;
                cover.roots.pop();
                if !go_on {
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// Whether `u` (covering up to `end`) with the last roots before it are the children of a
    /// cover of the span from the first of them to `end`.
    fn mid_level(&self, roots: &[(usize, usize, Id, Stats)], end: usize, u: Id) -> bool {
        // `u` alone, then with the last root before it, …, up to M children in all.
        (0..self.max_children.min(roots.len() + 1)).any(|m| {
            let before = &roots[roots.len() - m..];
            let start = before.first().map_or_else(|| roots.last().map_or(0, |r| r.1), |r| r.0);
            let seq: SmallVec<[Id; 4]> = before.iter().map(|r| r.2).chain([u]).collect();
            self.span(start, end).children.contains(seq.as_slice())
        })
    }
}

fn tuple<'py, T: IntoPyObject<'py>>(
    py: Python<'py>,
    items: impl IntoIterator<Item = T>,
) -> PyResult<Bound<'py, PyTuple>>
where
    T::Error: Into<PyErr>,
{
    let items: Vec<T> = items.into_iter().collect();
    PyTuple::new(py, items)
}

impl<'py> Explainer<'py> {
    /// copct's `g`: `{(j, k): {(u, v, d_min, d_max, ts), …}}` for every span.
    fn g(&self) -> PyResult<Bound<'py, PyDict>> {
        let py = self.py;
        let g = PyDict::new(py);
        for j in 0..self.n {
            for k in j + 1..=self.n {
                let set = PySet::empty(py)?;
                for e in &self.span(j, k).entries {
                    let v = tuple(py, e.v.iter().map(|&c| self.objects[c as usize].clone()))?;
                    let s = e.stats;
                    set.add((self.objects[e.u as usize].clone(), v, s.d_min, s.d_max, s.size))?;
                }
                g.set_item((j, k), set)?;
            }
        }
        Ok(g)
    }

    /// copct's `(u, k, d_min, d_max, ts)` of a top-level cover.
    fn cover(&self, c: &Cover) -> PyResult<Bound<'py, PyTuple>> {
        let py = self.py;
        let u = tuple(py, c.roots.iter().map(|r| self.objects[r.2 as usize].clone()))?;
        let k = tuple(py, std::iter::once(0).chain(c.roots.iter().map(|r| r.1)))?;
        let d_min = tuple(py, c.roots.iter().map(|r| r.3.d_min))?;
        let d_max = tuple(py, c.roots.iter().map(|r| r.3.d_max))?;
        let ts = tuple(py, c.roots.iter().map(|r| r.3.size))?;
        tuple(py, [u.into_any(), k.into_any(), d_min.into_any(), d_max.into_any(), ts.into_any()])
    }
}

/// copct's `explain(causes, w, M, verbose, timeout, max_tlcovs)`: `(status, tlcovs, g)`
/// with status "Success", "Timed out" (then `tlcovs` is empty if the table was not finished)
/// or "Maxed out" (more than `max_tlcovs` covers: the list holds `max_tlcovs + 1`). Without
/// `covers`, only the table (copct's `singletonSubCovers`).
#[pyfunction]
#[pyo3(name = "copct_explain", signature = (causes, w, m, verbose, timeout, max_tlcovs, covers))]
#[allow(clippy::too_many_arguments)]
pub fn explain<'py>(
    py: Python<'py>,
    causes: Bound<'py, PyAny>,
    w: Bound<'py, PyAny>,
    m: Option<usize>,
    verbose: bool,
    timeout: Option<f64>,
    max_tlcovs: usize,
    covers: bool,
) -> PyResult<(&'static str, Bound<'py, PyList>, Bound<'py, PyDict>)> {
    let started = Instant::now();
    let w: Vec<Bound<'py, PyAny>> = w.try_iter()?.collect::<PyResult<_>>()?;
    let n = w.len();
    let deadline =
        timeout.and_then(|t| Duration::try_from_secs_f64(t.max(0.0)).ok()).and_then(|t| started.checked_add(t));
    let mut x = Explainer {
        py,
        causes,
        ids: PyDict::new(py),
        objects: Vec::new(),
        memo: FxHashMap::default(),
        n,
        max_children: m.unwrap_or(n).max(1),
        spans: (0..(n + 1) * (n + 1)).map(|_| Span::default()).collect(),
        deadline,
        checks: 0,
    };
    let w: Vec<Id> = w.into_iter().map(|o| x.intern(o)).collect::<PyResult<_>>()?;
    let tlcovs = PyList::empty(py);
    let status = match x.fill(&w) {
        Err(Stop::Python(e)) => return Err(e),
        Err(Stop::TimedOut) => "Timed out",
        Ok(()) if !covers => "Success",
        Ok(()) => {
            if verbose {
                let entries: usize = x.spans.iter().map(|s| s.entries.len()).sum();
                let line = format!(
                    "singleton sub-covers: {entries} in {} spans, {} causes calls",
                    n * (n + 1) / 2,
                    x.memo.len()
                );
                py.import("builtins")?.call_method1("print", (line,))?;
            }
            let mut covers = Vec::new();
            let status = match x.top_level(&mut Cover { roots: Vec::new() }, &mut covers, max_tlcovs) {
                Err(Stop::Python(e)) => return Err(e),
                Err(Stop::TimedOut) => "Timed out",
                Ok(false) => "Maxed out",
                Ok(true) => "Success",
            };
            for c in &covers {
                tlcovs.append(x.cover(c)?)?;
            }
            status
        }
    };
    Ok((status, tlcovs, x.g()?))
}
