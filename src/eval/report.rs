//! The evaluation report: rates, histograms on a log scale, timing and memory.

use indexmap::IndexMap;
use serde::Serialize;

use super::{Miss, Outcome, Status};
use crate::explain::Count;

/// A count and its share of a total.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Rate {
    /// How many.
    pub count: usize,
    /// Percent of the total (0 when the total is 0).
    pub percent: f64,
}

impl Rate {
    fn of(count: usize, total: usize) -> Rate {
        Rate { count, percent: if total == 0 { 0.0 } else { 100.0 * count as f64 / total as f64 } }
    }
}

/// Scores of a subset of the sessions.
#[derive(Clone, Debug, Serialize)]
pub struct Subset {
    /// Sessions in the subset.
    pub sessions: usize,
    /// Truth among the top-level covers.
    pub truth_in_top_level: Rate,
    /// Truth among the minimum-cardinality covers.
    pub truth_in_min_cardinality: Rate,
    /// Truth among the top-level covers where its arguments are known.
    pub truth_in_top_level_up_to_unknown: Rate,
}

/// A histogram over powers of two: bin k holds the values in [2^k, 2^(k+1)).
#[derive(Clone, Debug, Serialize)]
pub struct Histogram {
    /// `(low, high_exclusive, count)` per bin, from 1 up to the largest value.
    pub bins: Vec<(Count, Count, usize)>,
}

impl Histogram {
    fn of<'a>(values: impl Iterator<Item = &'a Count>) -> Histogram {
        let mut counts: Vec<usize> = Vec::new();
        for v in values.filter(|v| !v.is_zero()) {
            let k = (v.bits() - 1) as usize;
            if counts.len() <= k {
                counts.resize(k + 1, 0);
            }
            counts[k] += 1;
        }
        let bins = counts
            .into_iter()
            .enumerate()
            .map(|(k, c)| (Count::power_of_two(k as u64), Count::power_of_two(k as u64 + 1), c))
            .collect();
        Histogram { bins }
    }
}

/// Seconds per session.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TimeStats {
    /// Mean.
    pub mean: f64,
    /// Median.
    pub median: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Maximum.
    pub max: f64,
}

/// The report of an evaluation.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Sessions evaluated.
    pub sessions: usize,
    /// Explained completely.
    pub completed: usize,
    /// Hit the time limit.
    pub timed_out: usize,
    /// Could not be explained.
    pub errors: usize,
    /// Truth among the top-level covers, over all sessions.
    pub truth_in_top_level: Rate,
    /// Truth among the minimum-cardinality covers, over all sessions.
    pub truth_in_min_cardinality: Rate,
    /// Truth among the top-level covers with the arguments EXPLAIN left unknown agreeing.
    pub truth_in_top_level_up_to_unknown: Rate,
    /// Sessions with exactly one minimum-cardinality cover.
    pub exactly_one_min_cardinality: Rate,
    /// The `sequential` sessions.
    pub sequential: Subset,
    /// The other sessions (not `sequential`, or not marked).
    pub other: Subset,
    /// Why the truth was not a top-level cover, with counts.
    pub misses: IndexMap<Miss, usize>,
    /// Numbers of top-level covers.
    pub top_level_histogram: Histogram,
    /// Numbers of minimum-cardinality covers.
    pub min_cardinality_histogram: Histogram,
    /// Seconds per session.
    pub seconds_per_session: TimeStats,
    /// Wall time of the whole run.
    pub wall_seconds: f64,
    /// Peak resident memory of the process, where the system reports it.
    pub peak_memory_bytes: Option<u64>,
    /// Online recognition of every prefix (`--prefix-curve`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prefix_curve: Option<super::curve::Curve>,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return 0.0;
    }
    let i = ((sorted.len() as f64 - 1.0) * q).round() as usize;
    sorted[i.min(sorted.len() - 1)]
}

/// Mean, median, 99th percentile and maximum of some durations.
pub(super) fn time_stats(mut times: Vec<f64>) -> TimeStats {
    times.sort_by(f64::total_cmp);
    let n = times.len();
    TimeStats {
        mean: if n == 0 { 0.0 } else { times.iter().sum::<f64>() / n as f64 },
        median: quantile(&times, 0.5),
        p99: quantile(&times, 0.99),
        max: times.last().copied().unwrap_or(0.0),
    }
}

fn subset<'a>(outcomes: impl Iterator<Item = &'a Outcome>) -> Subset {
    let (mut n, mut tl, mut mc, mut loose) = (0, 0, 0, 0);
    for o in outcomes {
        n += 1;
        tl += usize::from(o.truth_in_top_level);
        mc += usize::from(o.truth_in_min_cardinality);
        loose += usize::from(o.truth_in_top_level_up_to_unknown);
    }
    Subset {
        sessions: n,
        truth_in_top_level: Rate::of(tl, n),
        truth_in_min_cardinality: Rate::of(mc, n),
        truth_in_top_level_up_to_unknown: Rate::of(loose, n),
    }
}

impl Report {
    /// Summarises outcomes.
    pub fn new(outcomes: &[Outcome], wall_seconds: f64, peak_memory_bytes: Option<u64>) -> Report {
        let n = outcomes.len();
        let count = |f: &dyn Fn(&Outcome) -> bool| outcomes.iter().filter(|o| f(o)).count();
        let times: Vec<f64> = outcomes.iter().map(|o| o.seconds).collect();
        let mut misses: IndexMap<Miss, usize> = IndexMap::new();
        for o in outcomes {
            if let Some(m) = o.miss {
                *misses.entry(m).or_default() += 1;
            }
        }
        misses.sort_keys();
        Report {
            sessions: n,
            completed: count(&|o| o.status == Status::Complete),
            timed_out: count(&|o| o.status == Status::TimedOut),
            errors: count(&|o| o.status == Status::Error),
            truth_in_top_level: Rate::of(count(&|o| o.truth_in_top_level), n),
            truth_in_min_cardinality: Rate::of(count(&|o| o.truth_in_min_cardinality), n),
            truth_in_top_level_up_to_unknown: Rate::of(count(&|o| o.truth_in_top_level_up_to_unknown), n),
            exactly_one_min_cardinality: Rate::of(count(&|o| o.min_cardinality == Some(Count::ONE)), n),
            sequential: subset(outcomes.iter().filter(|o| o.sequential == Some(true))),
            other: subset(outcomes.iter().filter(|o| o.sequential != Some(true))),
            misses,
            top_level_histogram: Histogram::of(outcomes.iter().filter_map(|o| o.top_level.as_ref())),
            min_cardinality_histogram: Histogram::of(outcomes.iter().filter_map(|o| o.min_cardinality.as_ref())),
            seconds_per_session: time_stats(times),
            wall_seconds,
            peak_memory_bytes,
            prefix_curve: None,
        }
    }

    /// Readable text.
    pub fn text(&self) -> String {
        let rate = |r: Rate| format!("{} ({:.1}%)", r.count, r.percent);
        let mut out = format!(
            "sessions: {}  completed: {}  timed out: {}  errors: {}\n\
             truth among top-level covers: {}\n\
             truth among minimum-cardinality covers: {}\n\
             truth among top-level covers up to unknown arguments: {}\n\
             exactly one minimum-cardinality cover: {}\n\
             sequential sessions ({}): truth in top-level {}, in minimum-cardinality {}\n\
             other sessions ({}): truth in top-level {}, in minimum-cardinality {}\n",
            self.sessions,
            self.completed,
            self.timed_out,
            self.errors,
            rate(self.truth_in_top_level),
            rate(self.truth_in_min_cardinality),
            rate(self.truth_in_top_level_up_to_unknown),
            rate(self.exactly_one_min_cardinality),
            self.sequential.sessions,
            rate(self.sequential.truth_in_top_level),
            rate(self.sequential.truth_in_min_cardinality),
            self.other.sessions,
            rate(self.other.truth_in_top_level),
            rate(self.other.truth_in_min_cardinality),
        );
        if !self.misses.is_empty() {
            out.push_str("truth not among top-level covers, by reason:\n");
            for (m, c) in &self.misses {
                let name =
                    serde_json::to_value(m).ok().and_then(|v| v.as_str().map(str::to_string)).unwrap_or_default();
                out.push_str(&format!("  {name}: {c}\n"));
            }
        }
        for (title, h) in [
            ("top-level covers", &self.top_level_histogram),
            ("minimum-cardinality covers", &self.min_cardinality_histogram),
        ] {
            out.push_str(&format!("sessions by number of {title}:\n"));
            let widest = h.bins.iter().map(|b| b.2).max().unwrap_or(0).max(1);
            for (lo, hi, c) in &h.bins {
                let bar = "#".repeat((c * 40).div_ceil(widest));
                out.push_str(&format!("  {:>8}..{:<8} {:>6} {bar}\n", lo, hi.decremented(), c));
            }
        }
        let t = self.seconds_per_session;
        out.push_str(&format!(
            "seconds per session: mean {:.4}, median {:.4}, p99 {:.4}, max {:.4}\nwall time: {:.2} s\n",
            t.mean, t.median, t.p99, t.max, self.wall_seconds
        ));
        match self.peak_memory_bytes {
            Some(b) => out.push_str(&format!("peak memory: {:.1} MiB\n", b as f64 / (1024.0 * 1024.0))),
            None => out.push_str("peak memory: not reported by this system\n"),
        }
        if let Some(c) = &self.prefix_curve {
            out.push_str(&c.text());
        }
        out
    }

    /// The two histograms as an SVG figure (the paper's Fig. 4).
    pub fn svg(&self) -> Result<String, String> {
        use plotters::prelude::*;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 380)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let panels = root.split_evenly((1, 2));
            for (panel, (title, h)) in panels.iter().zip([
                ("top-level covers", &self.top_level_histogram),
                ("minimum-cardinality covers", &self.min_cardinality_histogram),
            ]) {
                let bins = h.bins.len().max(1);
                let top = h.bins.iter().map(|b| b.2).max().unwrap_or(1).max(1);
                let mut chart = ChartBuilder::on(panel)
                    .caption(format!("sessions by number of {title}"), ("sans-serif", 16))
                    .margin(12)
                    .x_label_area_size(40)
                    .y_label_area_size(50)
                    .build_cartesian_2d((0..bins).into_segmented(), 0..top + top / 10 + 1)
                    .map_err(|e| e.to_string())?;
                let labels: Vec<String> = h.bins.iter().map(|b| format!("2^{}", b.0.bits() - 1)).collect();
                chart
                    .configure_mesh()
                    .x_desc("covers (log2 bins)")
                    .y_desc("sessions")
                    .x_label_formatter(&|x| match x {
                        SegmentValue::CenterOf(i) => labels.get(*i).cloned().unwrap_or_default(),
                        _ => String::new(),
                    })
                    .draw()
                    .map_err(|e| e.to_string())?;
                chart
                    .draw_series(
                        Histogram::vertical(&chart)
                            .style(BLUE.filled())
                            .margin(2)
                            .data(h.bins.iter().enumerate().map(|(i, b)| (i, b.2))),
                    )
                    .map_err(|e| e.to_string())?;
            }
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(svg)
    }
}

/// The peak resident memory of this process (Linux: `VmHWM` of `/proc/self/status`).
pub fn peak_memory() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}
