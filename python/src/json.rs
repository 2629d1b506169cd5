//! JSON text as Python objects, built without recursion.
//!
//! A plan or covering tree is as deep as the recursion that made it, and its JSON nests two
//! levels per tree level. Python's `json.loads` stops at the interpreter's recursion limit
//! (about 1,000 levels, so a tree about 500 steps deep raised `RecursionError`), and
//! `serde_json::Value` cannot hold the integers past 64 bits that cover counts reach. This
//! reader walks serde_json's text with a stack of open containers instead: any depth, and
//! integers of any size become Python ints.

use htnc::source::{json_scalar_end, string_end};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString};

/// A container whose closing bracket is still ahead.
enum Open<'py> {
    List(Bound<'py, PyList>),
    /// An object and, between a member's key and its value, the key.
    Dict(Bound<'py, PyDict>, Option<Bound<'py, PyString>>),
}

/// The Python value of JSON text (dicts keep the members' order).
pub fn to_python<'py>(py: Python<'py>, text: &str) -> PyResult<Bound<'py, PyAny>> {
    let bytes = text.as_bytes();
    let mut open: Vec<Open<'py>> = Vec::new();
    let mut done = None;
    let mut at = 0;
    while at < bytes.len() {
        let (value, end) = match bytes[at] {
            b' ' | b'\n' | b'\r' | b'\t' | b',' | b':' => {
                at += 1;
                continue;
            }
            b'[' => {
                open.push(Open::List(PyList::empty(py)));
                at += 1;
                continue;
            }
            b'{' => {
                open.push(Open::Dict(PyDict::new(py), None));
                at += 1;
                continue;
            }
            b']' | b'}' => match open.pop() {
                Some(Open::List(list)) => (list.into_any(), at + 1),
                Some(Open::Dict(dict, None)) => (dict.into_any(), at + 1),
                _ => return Err(malformed(at)),
            },
            b'"' => {
                let end = string_end(bytes, at);
                let s: String = serde_json::from_str(&text[at..end]).map_err(|_| malformed(at))?;
                let s = PyString::new(py, &s);
                if let Some(Open::Dict(_, key @ None)) = open.last_mut() {
                    *key = Some(s);
                    at = end;
                    continue;
                }
                (s.into_any(), end)
            }
            _ => {
                let end = json_scalar_end(bytes, at);
                (scalar(py, &text[at..end]).ok_or_else(|| malformed(at))??, end)
            }
        };
        match open.last_mut() {
            Some(Open::List(list)) => list.append(value)?,
            Some(Open::Dict(dict, key)) => dict.set_item(key.take().ok_or_else(|| malformed(at))?, value)?,
            None if done.is_none() => done = Some(value),
            None => return Err(malformed(at)),
        }
        at = end;
    }
    match done {
        Some(value) if open.is_empty() => Ok(value),
        _ => Err(malformed(at)),
    }
}

/// A number or literal; `None` when the token is neither.
fn scalar<'py>(py: Python<'py>, token: &str) -> Option<PyResult<Bound<'py, PyAny>>> {
    let value = match token {
        "true" => PyBool::new(py, true).to_owned().into_any(),
        "false" => PyBool::new(py, false).to_owned().into_any(),
        "null" => py.None().into_bound(py),
        _ if token.contains(['.', 'e', 'E']) => PyFloat::new(py, token.parse().ok()?).into_any(),
        _ => match token.parse::<i64>() {
            Ok(n) => PyInt::new(py, n).into_any(),
            // Past 64 bits: Python's int reads any number of digits.
            Err(_) if token.trim_start_matches('-').bytes().all(|b| b.is_ascii_digit()) => {
                return Some(py.get_type::<PyInt>().call1((token,)));
            }
            Err(_) => return None,
        },
    };
    Some(Ok(value))
}

fn malformed(at: usize) -> PyErr {
    PyValueError::new_err(format!("htnc handed Python malformed JSON at byte {at} (a bug; please report it)"))
}
