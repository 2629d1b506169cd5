//! `htnc._htnc`: the extension module under the `htnc` Python package. It takes sources as
//! (name, text) pairs and hands results back as the CLI's JSON, built as dicts and lists; the
//! package around it reads paths, dicts and JSON strings.

mod copct;
mod domain;
mod errors;
mod hooks;
mod json;
mod run;

use pyo3::prelude::*;

#[pymodule]
fn _htnc(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("HtncError", m.py().get_type::<errors::HtncError>())?;
    m.add_class::<domain::Domain>()?;
    m.add_function(wrap_pyfunction!(domain::compile, m)?)?;
    m.add_function(wrap_pyfunction!(copct::explain, m)?)?;
    Ok(())
}
