//! `Domain`: a compiled domain and what runs on it, each answer the CLI's JSON as Python objects.

use std::path::Path;
use std::time::{Duration, Instant};

use htnc::explain::{self, ObservationError, Observations, Parsimony};
use htnc::imitation::{self, Profile, Scene};
use htnc::pipeline::load_problems;
use htnc::{CompiledDomain, Hooks, Loaded, Source, eval, planner};
use miette::{Diagnostic, Severity};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::{Failure, raise, warnings};
use crate::run::interruptible;

/// A source as the package hands it over: (name, text).
type Text = (String, String);

/// A domain compiled to both tables, with the hooks it was compiled with.
#[pyclass(frozen, module = "htnc._htnc")]
pub struct Domain {
    loaded: Loaded,
    hooks: Hooks,
}

/// Compiles the first domain of a source; returns it with the warnings, as (rendered, JSON).
#[pyfunction]
#[pyo3(signature = (name, text, hooks=None))]
pub fn compile(
    py: Python<'_>,
    name: String,
    text: String,
    hooks: Option<Bound<'_, PyDict>>,
) -> PyResult<(Domain, Vec<(String, String)>)> {
    let hooks = crate::hooks::registry(hooks.as_ref())?;
    let loaded = htnc::load(vec![Source::new(name, text)], &hooks);
    // Advice (notes) stays quiet, as in the CLI.
    let of = |severity: Severity| -> Failure<'_> {
        loaded
            .diagnostics
            .iter()
            .filter(|(_, d)| d.severity().unwrap_or(Severity::Error) == severity)
            .map(|(i, d)| (d as &dyn Diagnostic, &loaded.sources[*i]))
            .collect()
    };
    if loaded.has_errors() {
        return Err(raise(py, &of(Severity::Error)));
    }
    if loaded.domains.is_empty() {
        return Err(PyValueError::new_err(format!("{} holds no domain", loaded.sources[0].name)));
    }
    let warnings = warnings(&of(Severity::Warning));
    Ok((Domain { loaded, hooks }, warnings))
}

fn seconds(timeout: Option<f64>) -> PyResult<Option<Duration>> {
    timeout
        .map(|t| {
            htnc::deadline::timeout(t).ok_or_else(|| {
                PyValueError::new_err(format!("a timeout is a finite number of seconds, at least 0, not {t}"))
            })
        })
        .transpose()
}

/// The CLI's JSON of `v`, as Python objects.
fn to_python(py: Python<'_>, v: impl serde::Serialize) -> PyResult<Py<PyAny>> {
    let text = serde_json::to_string(&v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok(crate::json::to_python(py, &text)?.unbind())
}

impl Domain {
    fn compiled(&self) -> &CompiledDomain {
        &self.loaded.domains[0]
    }

    fn source(&self) -> &Source {
        &self.loaded.sources[self.compiled().source]
    }

    /// Observations read from a source (in a problem's world, if given).
    fn observations(&self, py: Python<'_>, obs: &Source, background: &[htnc::ir::Fact]) -> PyResult<Observations> {
        explain::observations::read_in(obs, &self.compiled().domain, background).map_err(|errors| {
            let failure: Failure<'_> = errors
                .iter()
                .map(|e| match e {
                    // A condition failed while replaying: its span is in the domain.
                    ObservationError::Eval { source, .. } => (source as &dyn Diagnostic, self.source()),
                    other => (other as &dyn Diagnostic, obs),
                })
                .collect();
            raise(py, &failure)
        })
    }

    /// Method-choice probabilities from a priors file (`htnc priors`), if given.
    fn model(&self, priors: Option<Text>) -> PyResult<Option<explain::Model>> {
        priors
            .map(|(name, text)| {
                eval::priors::read_model(&self.compiled().domain, &text).map_err(|m| {
                    PyValueError::new_err(format!("{name}: {m} (write it with `htnc priors DOMAIN CORPUS -o FILE`)"))
                })
            })
            .transpose()
    }

    /// The problem of this source (the one named, or its only one).
    fn problem(&self, py: Python<'_>, source: &Source, name: Option<&str>) -> PyResult<htnc::ir::Problem> {
        let (mut problems, diagnostics) = load_problems(self.compiled(), source, &self.hooks);
        let errors: Failure<'_> =
            diagnostics.iter().filter(|d| !d.is_warning()).map(|d| (d as &dyn Diagnostic, source)).collect();
        if !errors.is_empty() {
            return Err(raise(py, &errors));
        }
        let names: Vec<String> = problems.iter().map(|p| p.name.to_string()).collect();
        let at = match name {
            Some(n) => names.iter().position(|p| p.eq_ignore_ascii_case(n)),
            None if problems.len() == 1 => Some(0),
            None => None,
        };
        match at {
            Some(i) => Ok(problems.swap_remove(i)),
            None if problems.is_empty() => Err(PyValueError::new_err(format!("{} holds no problem", source.name))),
            None => Err(PyValueError::new_err(format!(
                "{} holds {} problems ({}): name one with name=",
                source.name,
                names.len(),
                names.join(", ")
            ))),
        }
    }
}

#[pymethods]
impl Domain {
    /// The domain's name.
    #[getter]
    fn name(&self) -> String {
        self.compiled().domain.name.to_string()
    }

    /// The name of the source it was compiled from.
    #[getter]
    fn source_name(&self) -> String {
        self.source().name.clone()
    }

    /// `htnc explain --format json`.
    #[pyo3(signature = (observations, parsimony, max_covers, timeout, max_nodes, max_interleave, prefix, problem, problem_name, priors))]
    #[allow(clippy::too_many_arguments)]
    fn explain(
        &self,
        py: Python<'_>,
        observations: Text,
        parsimony: &str,
        max_covers: usize,
        timeout: Option<f64>,
        max_nodes: Option<usize>,
        max_interleave: Option<usize>,
        prefix: bool,
        problem: Option<Text>,
        problem_name: Option<String>,
        priors: Option<Text>,
    ) -> PyResult<Py<PyAny>> {
        let model = self.model(priors)?;
        let parsimony: Parsimony = serde_json::from_value(serde_json::Value::String(parsimony.to_string()))
            .map_err(|_| PyValueError::new_err(format!("`{parsimony}` is no parsimony criterion")))?;
        let background = match problem {
            Some((name, text)) => self.problem(py, &Source::new(name, text), problem_name.as_deref())?.facts,
            None => Vec::new(),
        };
        let obs_source = Source::new(observations.0, observations.1);
        let obs = self.observations(py, &obs_source, &background)?;
        let defaults = explain::Options::default();
        let options = explain::Options {
            parsimony,
            max_covers,
            timeout: seconds(timeout)?,
            max_nodes: max_nodes.unwrap_or(defaults.max_nodes),
            max_interleave,
            prefix,
            ..defaults
        };
        let d = self.compiled();
        let result = interruptible(py, || explain::explain_with(&d.domain, &d.causes, &obs, &options, model.as_ref()))?;
        let explanation = result.map_err(|e| raise(py, &vec![(&e as &dyn Diagnostic, self.source())]))?;
        let view = htnc::output::explanation::View {
            domain: &d.domain,
            causes: &d.causes,
            obs: &obs,
            explanation: &explanation,
        };
        to_python(py, view.json())
    }

    /// `htnc plan --format json`.
    #[pyo3(signature = (problem, name, plans, seed, timeout, max_depth, final_state))]
    #[allow(clippy::too_many_arguments)]
    fn plan(
        &self,
        py: Python<'_>,
        problem: Text,
        name: Option<String>,
        plans: usize,
        seed: Option<u64>,
        timeout: Option<f64>,
        max_depth: Option<usize>,
        final_state: bool,
    ) -> PyResult<Py<PyAny>> {
        if plans == 0 {
            return Err(PyValueError::new_err("all= needs at least 1"));
        }
        let source = Source::new(problem.0, problem.1);
        let problem = self.problem(py, &source, name.as_deref())?;
        let options = planner::Options {
            plans,
            random: seed,
            max_depth,
            timeout: seconds(timeout)?,
            final_state,
            ..planner::Options::default()
        };
        let d = self.compiled();
        let outcome = interruptible(py, || planner::plan_problem(&d.domain, &problem, &options))?
            .map_err(|e| raise(py, &vec![(&e as &dyn Diagnostic, self.source())]))?;
        let view = htnc::output::plan::View {
            domain: &d.domain,
            problem: &problem.name.as_str(),
            outcome: &outcome,
            stats: None,
        };
        to_python(py, view.json())
    }

    /// `htnc recognize --format json`, on observations (a plan prefix).
    #[pyo3(signature = (observations, priors, top, timeout, common_state, max_interleave))]
    #[allow(clippy::too_many_arguments)]
    fn recognize(
        &self,
        py: Python<'_>,
        observations: Text,
        priors: Option<Text>,
        top: usize,
        timeout: Option<f64>,
        common_state: Option<String>,
        max_interleave: Option<usize>,
    ) -> PyResult<Py<PyAny>> {
        let d = self.compiled();
        let model = self.model(priors)?.unwrap_or_else(|| explain::Model::uniform(&d.domain));
        let common = match &common_state {
            Some(p) => eval::read_facts(Path::new(p))
                .map_err(|e| raise(py, &vec![(&e as &dyn Diagnostic, &Source::new("", ""))]))?,
            None => Vec::new(),
        };
        let obs = self.observations(py, &Source::new(observations.0, observations.1), &common)?;
        let options = htnc::recognize::RecognizeOptions { timeout: seconds(timeout)?, max_interleave };
        let recognition =
            interruptible(py, || htnc::recognize::recognize(&d.domain, &d.causes, &obs, &model, &options))?
                .map_err(|e| raise(py, &vec![(&e as &dyn Diagnostic, self.source())]))?;
        let view = htnc::output::recognition::View { domain: &d.domain, recognition: &recognition, top, truth: None };
        to_python(py, view.json())
    }

    /// `htnc compile --emit causes --format json`.
    fn causes(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let d = self.compiled();
        to_python(py, htnc::output::tables::causes_json(&d.domain, &d.causes))
    }

    /// `htnc compile --emit planner --format json`.
    fn planner(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_python(py, htnc::output::tables::planner_json(&self.compiled().domain))
    }

    /// `htnc imitate --format json`.
    #[pyo3(signature = (demo, scene, demo_scene, profile, timeout))]
    fn imitate(
        &self,
        py: Python<'_>,
        demo: Text,
        scene: Text,
        demo_scene: Option<Text>,
        profile: Option<Text>,
        timeout: Option<f64>,
    ) -> PyResult<Py<PyAny>> {
        let fail = |e: &dyn Diagnostic, s: &Source| raise(py, &vec![(e, s)]);
        let profile = match profile {
            Some((name, text)) => Profile::from_json(&text).map_err(|e| fail(&e, &Source::new(name, text.clone())))?,
            None => Profile::default(),
        };
        let read_scene = |(name, text): Text| -> PyResult<Scene> {
            Scene::from_json(&text, &profile).map_err(|errors| {
                let source = Source::new(name, text.clone());
                raise(py, &errors.iter().map(|e| (e as &dyn Diagnostic, &source)).collect())
            })
        };
        let demo_source = Source::new(demo.0, demo.1);
        let demo_scene = match demo_scene {
            Some(s) => read_scene(s)?,
            None => imitation::demo::recorded_scene(&demo_source, &profile).map_err(|e| fail(&e, &demo_source))?,
        };
        let scene = read_scene(scene)?;
        let obs = self.observations(py, &demo_source, &[])?;
        let options = planner::Options { timeout: seconds(timeout)?, ..planner::Options::default() };
        let d = self.compiled();
        let im = interruptible(py, || imitation::imitate(d, &obs, &demo_scene, &scene, &profile, &options))?
            .map_err(|e| fail(&e, self.source()))?;
        to_python(py, htnc::output::imitation::View { domain: &d.domain, imitation: &im }.json())
    }

    /// `htnc eval --output`: the report, as JSON.
    #[pyo3(signature = (corpus, common_state, limit, skip, timeout_per_session, jobs))]
    #[allow(clippy::too_many_arguments)]
    fn evaluate(
        &self,
        py: Python<'_>,
        corpus: String,
        common_state: Option<String>,
        limit: Option<usize>,
        skip: usize,
        timeout_per_session: Option<f64>,
        jobs: usize,
    ) -> PyResult<Py<PyAny>> {
        let blank = Source::new("", "");
        let fail =
            |errors: &[eval::CorpusError]| raise(py, &errors.iter().map(|e| (e as &dyn Diagnostic, &blank)).collect());
        let common = match &common_state {
            Some(p) => eval::read_facts(Path::new(p)).map_err(|e| fail(std::slice::from_ref(&e)))?,
            None => Vec::new(),
        };
        let sessions = eval::read_corpus_from(Path::new(&corpus), skip, limit).map_err(|e| fail(&e))?;
        let options = eval::EvalOptions { timeout: seconds(timeout_per_session)?, jobs };
        let d = self.compiled();
        let started = Instant::now();
        let outcomes =
            interruptible(py, || eval::evaluate(&d.domain, &d.causes, &common, &sessions, &options, &|| {}))?;
        to_python(py, eval::Report::new(&outcomes, started.elapsed().as_secs_f64(), eval::peak_memory()))
    }
}
