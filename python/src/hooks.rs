//! Python callables as htnc hooks, and htnc values as Python objects and back.
//!
//! Symbols cross as `str`, integers as `int`, floats as `float`, lists as `list`; matrices
//! (and poses, as their 4×4 homogeneous matrix) as numpy arrays when numpy is installed, else
//! as lists of rows. Into htnc, a tuple is a list, and a numpy array (anything with `ndim` and
//! `tolist`) of one or two dimensions is a matrix (a vector is one column).

use std::sync::Arc;

use htnc::Hooks;
use htnc::hooks::{Arity, HookError};
use htnc::ir::Value;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// The built-in hooks and the user's: `{"name": (callable, "test" | "function", arity)}`,
/// where `arity` is a number of arguments or a `(min, max)` pair (`max` None: any number).
pub fn registry(hooks: Option<&Bound<'_, PyDict>>) -> PyResult<Hooks> {
    let mut registry = Hooks::builtin();
    for (name, spec) in hooks.into_iter().flat_map(|d| d.iter()) {
        let name: String = name.extract().map_err(|_| PyTypeError::new_err("a hook's name must be a str"))?;
        let spec = spec.cast::<PyTuple>().map_err(|_| shape(&name))?;
        if spec.len() != 3 {
            return Err(shape(&name));
        }
        let f = spec.get_item(0)?;
        if !f.is_callable() {
            return Err(PyTypeError::new_err(format!("hook `{name}`: the first item must be callable")));
        }
        let kind: String = spec.get_item(1)?.extract().map_err(|_| shape(&name))?;
        let arity = arity(&name, &spec.get_item(2)?)?;
        let f = Arc::new(f.unbind());
        let taken = match kind.as_str() {
            "test" => registry.test(&name, arity, "a Python test hook", move |args| call(&f, args, |r| r.is_truthy())),
            "function" => registry.function(&name, arity, "a Python function hook", move |args| {
                call(&f, args, |r| to_value(&r).map_err(PyValueError::new_err))
            }),
            other => {
                return Err(PyValueError::new_err(format!(
                    "hook `{name}`: kind `{other}` is neither \"test\" nor \"function\""
                )));
            }
        };
        taken.map_err(|e| {
            PyValueError::new_err(format!(
                "hook `{}` is already a built-in (`htnc hooks` lists them): pick another name",
                e.0
            ))
        })?;
    }
    Ok(registry)
}

fn shape(name: &str) -> PyErr {
    PyTypeError::new_err(format!("hook `{name}`: expected (callable, \"test\" | \"function\", arity)"))
}

fn arity(name: &str, spec: &Bound<'_, PyAny>) -> PyResult<Arity> {
    if let Ok(n) = spec.extract::<usize>() {
        return Ok(Arity::exactly(n));
    }
    if let Ok((min, max)) = spec.extract::<(usize, Option<usize>)>()
        && max.is_none_or(|m| m >= min)
    {
        return Ok(Arity { min, max });
    }
    Err(PyValueError::new_err(format!("hook `{name}`: arity must be a number of arguments or a (min, max) pair")))
}

/// Calls the Python function on htnc values; any Python exception becomes the hook's error
/// (htnc then reports it with the hook's name, its arguments and the call site).
fn call<T>(
    f: &Py<PyAny>,
    args: &[Value],
    answer: impl FnOnce(Bound<'_, PyAny>) -> PyResult<T>,
) -> Result<T, HookError> {
    Python::attach(|py| {
        let args = args.iter().map(|v| to_py(py, v)).collect::<PyResult<Vec<_>>>()?;
        answer(f.bind(py).call1(PyTuple::new(py, args)?)?)
    })
    .map_err(|e| Python::attach(|py| HookError(describe(py, &e))))
}

/// `TypeName: message`, as Python prints the last line of a traceback.
fn describe(py: Python<'_>, e: &PyErr) -> String {
    let kind = e.get_type(py).name().map(|n| n.to_string()).unwrap_or_else(|_| "Exception".to_string());
    match e.value(py).str() {
        Ok(m) if !m.to_string_lossy().is_empty() => format!("{kind}: {}", m.to_string_lossy()),
        _ => kind,
    }
}

/// An htnc value as a Python object.
pub fn to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Sym(s) => PyString::new(py, &s.as_str()).into_any(),
        Value::Int(i) => i.into_pyobject(py)?.into_any(),
        Value::Float(x) => PyFloat::new(py, *x).into_any(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any(),
        Value::List(items) => {
            PyList::new(py, items.iter().map(|v| to_py(py, v)).collect::<PyResult<Vec<_>>>()?)?.into_any()
        }
        Value::Matrix(m) => matrix(py, m)?,
        Value::Pose(p) => matrix(py, &nalgebra::DMatrix::from_iterator(4, 4, p.to_homogeneous().iter().copied()))?,
    })
}

fn matrix<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> PyResult<Bound<'py, PyAny>> {
    let rows: Vec<Vec<f64>> = m.row_iter().map(|r| r.iter().copied().collect()).collect();
    let rows = PyList::new(py, rows)?;
    match py.import("numpy") {
        Ok(np) => np.call_method1("array", (rows,)),
        Err(_) => Ok(rows.into_any()),
    }
}

/// A Python object as an htnc value.
pub fn to_value(o: &Bound<'_, PyAny>) -> Result<Value, String> {
    if o.is_instance_of::<PyBool>() {
        return Ok(Value::Bool(o.is_truthy().map_err(|e| e.to_string())?));
    }
    if o.is_instance_of::<PyInt>() {
        return o.extract::<i64>().map(Value::Int).map_err(|_| "an integer beyond 64 bits".to_string());
    }
    if o.is_instance_of::<PyFloat>() {
        let x: f64 = o.extract().map_err(|e: PyErr| e.to_string())?;
        return if x.is_finite() { Ok(Value::Float(x)) } else { Err(format!("{x} is not a finite number")) };
    }
    if let Ok(s) = o.cast::<PyString>() {
        return Ok(Value::sym(&htnc::source::canonical(&s.to_string_lossy())));
    }
    if o.is_instance_of::<PyList>() || o.is_instance_of::<PyTuple>() {
        let items = o.try_iter().map_err(|e| e.to_string())?;
        let items =
            items.map(|i| i.map_err(|e| e.to_string()).and_then(|i| to_value(&i))).collect::<Result<Vec<_>, _>>()?;
        return Ok(Value::List(items.into()));
    }
    if o.hasattr("ndim").unwrap_or(false) && o.hasattr("tolist").unwrap_or(false) {
        return array(o);
    }
    let kind = o.get_type().name().map(|n| n.to_string()).unwrap_or_default();
    Err(format!("a `{kind}` cannot be an htnc value (use str, int, float, bool, a list or a numpy array)"))
}

/// A numpy array of one or two dimensions as a matrix (a vector is one column).
fn array(o: &Bound<'_, PyAny>) -> Result<Value, String> {
    let err = |e: PyErr| e.to_string();
    let ndim: usize = o.getattr("ndim").and_then(|n| n.extract()).map_err(err)?;
    let list = o.call_method0("tolist").map_err(err)?;
    let rows: Vec<Vec<f64>> = match ndim {
        1 => list.extract::<Vec<f64>>().map_err(err)?.into_iter().map(|x| vec![x]).collect(),
        2 => list.extract().map_err(err)?,
        n => return Err(format!("a numpy array of {n} dimensions cannot be a matrix")),
    };
    let cols = rows.first().map_or(0, Vec::len);
    if rows.is_empty() || cols == 0 || rows.iter().flatten().any(|x| !x.is_finite()) {
        return Err("a matrix must be non-empty and finite".to_string());
    }
    Ok(Value::Matrix(Arc::new(nalgebra::DMatrix::from_fn(rows.len(), cols, |i, j| rows[i][j]))))
}
