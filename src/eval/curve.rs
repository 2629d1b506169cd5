//! Online recognition at corpus scale (`htnc eval --prefix-curve`): every prefix of every
//! session recognised, scored by where the true goal ranks among the candidates.
//!
//! The true goal is among the candidates when a candidate agrees with it wherever the
//! candidate's arguments are known. Blaylock & Allen's measures take the top candidate as the
//! prediction after each action: precision is the share of predictions that are right (a
//! prefix with no candidate makes none), recall the share of all prefixes whose prediction is
//! right; a session converges when the prediction after its last action is right, and its
//! convergence point is the fraction of its actions observed from which on every prediction
//! is right.

use std::time::{Duration, Instant};

use serde::Serialize;

use super::corpus::Session;
use super::truth::agrees;
use crate::causes::Causes;
use crate::explain::{Model, Observations};
use crate::ir::{Domain, Fact};
use crate::recognize::{self, RecognizeOptions, Status};

/// How one prefix was recognised.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PrefixScore {
    /// Actions observed.
    pub k: usize,
    /// Candidates found.
    pub candidates: usize,
    /// The true goal's rank among them (1 is the most probable), if it is one.
    pub rank: Option<usize>,
    /// Whether the recognition ran out of time.
    pub timed_out: bool,
    /// Wall time of this recognition.
    pub seconds: f64,
}

/// Every prefix of one session.
#[derive(Clone, Debug, Serialize)]
pub struct SessionCurve {
    /// The session's id.
    pub id: String,
    /// Its number of actions.
    pub actions: usize,
    /// One score per prefix k = 1…n (empty when the session cannot be replayed).
    pub prefixes: Vec<PrefixScore>,
}

/// Recognises every prefix of every session, in parallel, each within the options' timeout.
pub fn prefix_curves(
    domain: &Domain,
    causes: &Causes,
    common: &[Fact],
    sessions: &[Session],
    model: &Model,
    options: &super::EvalOptions,
    progress: &(dyn Fn() + Sync),
) -> Vec<SessionCurve> {
    super::in_parallel(sessions, options.jobs, progress, &|s| {
        session(domain, causes, common, s, model, options.timeout)
    })
}

fn session(
    domain: &Domain,
    causes: &Causes,
    common: &[Fact],
    s: &Session,
    model: &Model,
    timeout: Option<Duration>,
) -> SessionCurve {
    let mut curve = SessionCurve { id: s.id.clone(), actions: s.actions.len(), prefixes: Vec::new() };
    let Some(goal) = s.goal(domain) else { return curve };
    let Ok(all) = s.replay(domain, common) else { return curve };
    let options = RecognizeOptions { timeout, max_interleave: None };
    for k in 1..=all.len() {
        let started = Instant::now();
        let obs = Observations { actions: all.actions[..k].to_vec(), states: all.states[..=k].to_vec() };
        let (candidates, rank, timed_out) = match recognize::recognize(domain, causes, &obs, model, &options) {
            Ok(r) => {
                let rank = r.goals.iter().position(|g| agrees(&g.intention, &goal)).map(|i| i + 1);
                (r.goals.len(), rank, r.status == Status::TimedOut)
            }
            Err(_) => (0, None, false),
        };
        curve.prefixes.push(PrefixScore { k, candidates, rank, timed_out, seconds: started.elapsed().as_secs_f64() });
    }
    curve
}

/// A curve of the figure: its name, colour and value per tenth.
type Series = (&'static str, plotters::style::RGBColor, fn(&Tenth) -> f64);

/// Scores of the prefixes in one tenth of the plan observed.
#[derive(Clone, Copy, Debug, Default, Serialize)]
pub struct Tenth {
    /// Upper end of the fraction observed (0.1 … 1.0): prefixes with k/n in (t - 0.1, t].
    pub observed: f64,
    /// Prefixes in it.
    pub prefixes: usize,
    /// Share with the true goal among the candidates.
    pub in_candidates: f64,
    /// Share with the true goal ranked first.
    pub top1: f64,
    /// Share with the true goal among the first three.
    pub top3: f64,
    /// Mean number of candidates.
    pub mean_candidates: f64,
}

/// The prefix curve and Blaylock & Allen's measures.
#[derive(Clone, Debug, Serialize)]
pub struct Curve {
    /// Sessions scored.
    pub sessions: usize,
    /// Prefixes recognised.
    pub prefixes: usize,
    /// Per tenth of the plan observed.
    pub tenths: Vec<Tenth>,
    /// Right top predictions over predictions made.
    pub precision: f64,
    /// Right top predictions over all prefixes.
    pub recall: f64,
    /// Share of sessions whose last prediction is right.
    pub convergence_rate: f64,
    /// Over converged sessions, the mean fraction of actions observed from which on the
    /// prediction stays right.
    pub convergence_point: f64,
    /// Prefixes that ran out of time.
    pub timed_out: usize,
    /// Seconds per recognition.
    pub seconds_per_prefix: super::TimeStats,
}

impl Curve {
    /// Summarises the sessions' scores.
    pub fn new(curves: &[SessionCurve]) -> Curve {
        let mut tenths: Vec<Tenth> =
            (1..=10).map(|t| Tenth { observed: t as f64 / 10.0, ..Tenth::default() }).collect();
        let (mut predicted, mut right, mut total, mut timed_out) = (0usize, 0usize, 0usize, 0usize);
        let (mut converged, mut point_sum) = (0usize, 0.0);
        let mut times = Vec::new();
        for c in curves.iter().filter(|c| !c.prefixes.is_empty()) {
            for p in &c.prefixes {
                let t = &mut tenths[((10 * p.k).div_ceil(c.actions)).clamp(1, 10) - 1];
                t.prefixes += 1;
                t.in_candidates += f64::from(u8::from(p.rank.is_some()));
                t.top1 += f64::from(u8::from(p.rank == Some(1)));
                t.top3 += f64::from(u8::from(p.rank.is_some_and(|r| r <= 3)));
                t.mean_candidates += p.candidates as f64;
                total += 1;
                predicted += usize::from(p.candidates > 0);
                right += usize::from(p.rank == Some(1));
                timed_out += usize::from(p.timed_out);
                times.push(p.seconds);
            }
            if c.prefixes.last().is_some_and(|p| p.rank == Some(1)) {
                converged += 1;
                let from = c.prefixes.iter().rposition(|p| p.rank != Some(1)).map_or(1, |i| i + 2);
                point_sum += from as f64 / c.actions as f64;
            }
        }
        for t in &mut tenths {
            if t.prefixes > 0 {
                let n = t.prefixes as f64;
                (t.in_candidates, t.top1, t.top3, t.mean_candidates) =
                    (t.in_candidates / n, t.top1 / n, t.top3 / n, t.mean_candidates / n);
            }
        }
        let share = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
        let scored = curves.iter().filter(|c| !c.prefixes.is_empty()).count();
        Curve {
            sessions: scored,
            prefixes: total,
            tenths,
            precision: share(right, predicted),
            recall: share(right, total),
            convergence_rate: share(converged, scored),
            convergence_point: if converged == 0 { 0.0 } else { point_sum / converged as f64 },
            timed_out,
            seconds_per_prefix: super::report::time_stats(times),
        }
    }

    /// Readable text: one line per tenth, then the measures.
    pub fn text(&self) -> String {
        let mut out = format!(
            "prefix curve: {} sessions, {} prefixes\n  observed  prefixes  in-candidates  top-1   top-3   mean candidates\n",
            self.sessions, self.prefixes
        );
        for t in &self.tenths {
            out.push_str(&format!(
                "  {:>7.0}%  {:>8}  {:>12.1}%  {:>5.1}%  {:>5.1}%  {:>8.2}\n",
                100.0 * t.observed,
                t.prefixes,
                100.0 * t.in_candidates,
                100.0 * t.top1,
                100.0 * t.top3,
                t.mean_candidates
            ));
        }
        let s = self.seconds_per_prefix;
        out.push_str(&format!(
            "precision {:.1}%, recall {:.1}%, convergence rate {:.1}%, convergence point {:.1}% of the plan\nseconds per prefix: mean {:.4}, median {:.4}, p99 {:.4}, max {:.4}; {} timed out\n",
            100.0 * self.precision,
            100.0 * self.recall,
            100.0 * self.convergence_rate,
            100.0 * self.convergence_point,
            s.mean,
            s.median,
            s.p99,
            s.max,
            self.timed_out
        ));
        out
    }

    /// The curves as an SVG figure: the three rates, and the mean number of candidates.
    pub fn svg(&self) -> Result<String, String> {
        use plotters::prelude::*;
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (900, 380)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let panels = root.split_evenly((1, 2));
            let x = |t: &Tenth| 100.0 * t.observed;
            let mut rates = ChartBuilder::on(&panels[0])
                .caption("true goal among the candidates", ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..100.0, 0.0..100.0)
                .map_err(|e| e.to_string())?;
            rates
                .configure_mesh()
                .x_desc("% of the plan observed")
                .y_desc("% of prefixes")
                .draw()
                .map_err(|e| e.to_string())?;
            let series: [Series; 3] = [
                ("in candidates", BLUE, |t| t.in_candidates),
                ("top 3", GREEN, |t| t.top3),
                ("top 1", RED, |t| t.top1),
            ];
            for (name, color, f) in series {
                let points: Vec<(f64, f64)> =
                    self.tenths.iter().filter(|t| t.prefixes > 0).map(|t| (x(t), 100.0 * f(t))).collect();
                rates
                    .draw_series(LineSeries::new(points, color.stroke_width(2)))
                    .map_err(|e| e.to_string())?
                    .label(name)
                    .legend(move |(a, b)| PathElement::new(vec![(a, b), (a + 16, b)], color.stroke_width(2)));
            }
            rates
                .configure_series_labels()
                .background_style(WHITE)
                .border_style(BLACK)
                .draw()
                .map_err(|e| e.to_string())?;
            let top = self.tenths.iter().map(|t| t.mean_candidates).fold(1.0, f64::max);
            let mut count = ChartBuilder::on(&panels[1])
                .caption("mean number of candidates", ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(0.0..100.0, 0.0..top * 1.1)
                .map_err(|e| e.to_string())?;
            count
                .configure_mesh()
                .x_desc("% of the plan observed")
                .y_desc("candidates")
                .draw()
                .map_err(|e| e.to_string())?;
            let points: Vec<(f64, f64)> =
                self.tenths.iter().filter(|t| t.prefixes > 0).map(|t| (x(t), t.mean_candidates)).collect();
            count.draw_series(LineSeries::new(points, BLUE.stroke_width(2))).map_err(|e| e.to_string())?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(svg)
    }
}
