//! Diagnostics as Python exceptions: `HtncError` carries what `htnc check --format json`
//! prints for each diagnostic, and the rendered text as its message.

use htnc::Source;
use htnc::diagnostics::{Style, render, to_json};
use miette::Diagnostic;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    _htnc,
    HtncError,
    PyException,
    "A diagnostic from htnc: `code`, `message`, `labels` and `rendered` of the first error, all of them in `diagnostics`."
);

/// The diagnostics of one failure, each with the source its spans point into.
pub type Failure<'a> = Vec<(&'a dyn Diagnostic, &'a Source)>;

/// `HtncError` for these diagnostics (the first one's fields, every one's JSON in
/// `diagnostics`, all of them rendered as the message).
pub fn raise(py: Python<'_>, failure: &Failure<'_>) -> PyErr {
    let rendered: String = failure.iter().map(|(d, s)| render(*d, s, Style::PLAIN)).collect();
    let json: Vec<serde_json::Value> = failure.iter().map(|(d, s)| to_json(*d, s)).collect();
    let err = HtncError::new_err(rendered.clone());
    if let Err(e) = fill(py, &err, &rendered, &json) {
        return e;
    }
    err
}

fn fill(py: Python<'_>, err: &PyErr, rendered: &str, json: &[serde_json::Value]) -> PyResult<()> {
    let value = err.value(py);
    let text = serde_json::to_string(json).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let all = crate::json::to_python(py, &text)?;
    let first = all.get_item(0).ok();
    for key in ["code", "message", "labels", "severity", "help", "file"] {
        let v = match first.as_ref().and_then(|f| f.cast::<PyDict>().ok()) {
            Some(d) => d.get_item(key)?.map_or_else(|| py.None(), |v| v.unbind()),
            None => py.None(),
        };
        value.setattr(key, v)?;
    }
    value.setattr("rendered", rendered)?;
    value.setattr("diagnostics", all)?;
    Ok(())
}

/// Warnings as (rendered, JSON) pairs, for the package to issue as Python warnings.
pub fn warnings(failure: &Failure<'_>) -> Vec<(String, String)> {
    failure.iter().map(|(d, s)| (render(*d, s, Style::PLAIN), to_json(*d, s).to_string())).collect()
}
