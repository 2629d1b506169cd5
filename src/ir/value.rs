//! Run-time values: what variables are bound to and what facts hold.

use std::fmt;
use std::hash::{Hash, Hasher};
use std::sync::Arc;

use super::Symbol;

/// A ground value.
#[derive(Clone, Debug)]
pub enum Value {
    /// A symbol (object names, constants).
    Sym(Symbol),
    /// An integer.
    Int(i64),
    /// A finite float.
    Float(f64),
    /// A truth value (what a test hook returns).
    Bool(bool),
    /// A list (vectors and matrices arrive as nested lists). Behind one thin pointer, so that
    /// a value is two words: values are copied into every binding and intention.
    List(Arc<Vec<Value>>),
    /// A matrix; vectors are one-column matrices.
    Matrix(Arc<nalgebra::DMatrix<f64>>),
    /// A rigid-body pose (rotation and translation).
    Pose(Arc<nalgebra::Isometry3<f64>>),
}

impl Value {
    /// The number, if this is one.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Int(i) => Some(i as f64),
            Value::Float(f) => Some(f),
            _ => None,
        }
    }

    /// The name of this value's type, for diagnostics.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Sym(_) => "symbol",
            Value::Int(_) => "integer",
            Value::Float(_) => "float",
            Value::Bool(_) => "boolean",
            Value::List(_) => "list",
            Value::Matrix(m) if m.ncols() == 1 => "vector",
            Value::Matrix(_) => "matrix",
            Value::Pose(_) => "pose",
        }
    }

    /// Whether every number in it is finite (lists, matrices and poses searched through).
    pub fn is_finite(&self) -> bool {
        match self {
            Value::Float(f) => f.is_finite(),
            Value::List(items) => items.iter().all(Value::is_finite),
            Value::Matrix(m) => m.iter().all(|x| x.is_finite()),
            Value::Pose(p) => p.to_homogeneous().iter().all(|x| x.is_finite()),
            Value::Sym(_) | Value::Int(_) | Value::Bool(_) => true,
        }
    }

    /// A symbol value from a canonical name.
    pub fn sym(name: &str) -> Value {
        Value::Sym(Symbol::intern(name))
    }
}

/// The integer a float stands for, when it is integral and in range: `2.0` and `2` are the
/// same number. (The conversion is exact: an integral float in range is an `i64`.)
fn integral(f: f64) -> Option<i64> {
    // 2^63 is exact as a float; `-0.0` is the integer 0.
    const LIMIT: f64 = 9_223_372_036_854_775_808.0;
    (f.fract() == 0.0 && (-LIMIT..LIMIT).contains(&f)).then_some(f as i64)
}

/// The bits a float hashes by: `-0.0` like `0.0`, since they are equal.
fn float_bits(x: f64) -> u64 {
    (x + 0.0).to_bits()
}

impl PartialEq for Value {
    fn eq(&self, other: &Value) -> bool {
        match (self, other) {
            (Value::Sym(a), Value::Sym(b)) => a == b,
            (Value::Int(a), Value::Int(b)) => a == b,
            (Value::Float(a), Value::Float(b)) => a == b,
            (Value::Int(a), Value::Float(b)) | (Value::Float(b), Value::Int(a)) => integral(*b) == Some(*a),
            (Value::Bool(a), Value::Bool(b)) => a == b,
            (Value::List(a), Value::List(b)) => a == b,
            (Value::Matrix(a), Value::Matrix(b)) => a == b,
            // A rotation's quaternion q and -q are the same rotation: compare the matrices.
            (Value::Pose(a), Value::Pose(b)) => a.to_homogeneous() == b.to_homogeneous(),
            _ => false,
        }
    }
}

/// Values are finite wherever they enter (files, JSON, hook results), so `==` is an
/// equivalence: no NaN is ever compared.
impl Eq for Value {}

impl Hash for Value {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match self {
            Value::Sym(s) => (0u8, s).hash(state),
            Value::Int(i) => (1u8, i).hash(state),
            Value::Float(f) => match integral(*f) {
                Some(i) => (1u8, i).hash(state),
                // -0.0 is integral, so only non-zero bit patterns reach here.
                None => (2u8, f.to_bits()).hash(state),
            },
            Value::Bool(b) => (3u8, b).hash(state),
            Value::List(items) => (4u8, items.as_ref()).hash(state),
            Value::Matrix(m) => {
                (5u8, m.nrows(), m.ncols()).hash(state);
                m.iter().for_each(|x| float_bits(*x).hash(state));
            }
            Value::Pose(p) => {
                6u8.hash(state);
                p.to_homogeneous().iter().for_each(|x| float_bits(*x).hash(state));
            }
        }
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Sym(s) => write!(f, "{s}"),
            Value::Int(i) => write!(f, "{i}"),
            Value::Float(x) => write!(f, "{x:?}"),
            Value::Bool(b) => write!(f, "{b}"),
            Value::List(items) => {
                f.write_str("[")?;
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        f.write_str(" ")?;
                    }
                    write!(f, "{item}")?;
                }
                f.write_str("]")
            }
            Value::Matrix(m) => write!(f, "{}", Value::List(rows(m).into())),
            Value::Pose(p) => write!(
                f,
                "{}",
                Value::List(rows(&nalgebra::DMatrix::from_iterator(4, 4, p.to_homogeneous().iter().copied())).into())
            ),
        }
    }
}

impl serde::Serialize for Value {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Value::Sym(sym) => s.serialize_str(&sym.as_str()),
            Value::Int(i) => s.serialize_i64(*i),
            Value::Float(x) => s.serialize_f64(*x),
            Value::Bool(b) => s.serialize_bool(*b),
            Value::List(items) => s.collect_seq(items.iter()),
            Value::Matrix(m) => s.collect_seq(rows(m)),
            Value::Pose(p) => {
                s.collect_seq(rows(&nalgebra::DMatrix::from_iterator(4, 4, p.to_homogeneous().iter().copied())))
            }
        }
    }
}

/// A matrix as nested lists of rows (a vector as a list of one-element rows, like the SMILE
/// files write translations).
fn rows(m: &nalgebra::DMatrix<f64>) -> Vec<Value> {
    m.row_iter().map(|r| Value::List(r.iter().map(|x| Value::Float(*x)).collect::<Vec<_>>().into())).collect()
}

/// Why a JSON value cannot be a `Value`.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum JsonValueError {
    /// `null` or an object.
    #[error("{0} cannot be a value (use a string, a number, or an array)")]
    Unsupported(&'static str),
}

impl Value {
    /// Converts JSON: strings become symbols (case-folded like every symbol), numbers stay
    /// numbers, arrays become lists.
    pub fn from_json(json: &serde_json::Value) -> Result<Value, JsonValueError> {
        Ok(match json {
            serde_json::Value::String(s) => Value::Sym(Symbol::intern_canonical(s)),
            serde_json::Value::Number(n) => match n.as_i64() {
                Some(i) if !n.is_f64() => Value::Int(i),
                _ => Value::Float(n.as_f64().ok_or(JsonValueError::Unsupported("this number"))?),
            },
            serde_json::Value::Bool(b) => Value::Bool(*b),
            serde_json::Value::Array(items) => {
                Value::List(items.iter().map(Value::from_json).collect::<Result<Vec<_>, _>>()?.into())
            }
            serde_json::Value::Null => return Err(JsonValueError::Unsupported("null")),
            serde_json::Value::Object(_) => return Err(JsonValueError::Unsupported("an object")),
        })
    }

    /// Converts JSON as `from_json` does, except that a non-empty array of equally long,
    /// non-empty arrays of numbers (SMILE's rotations and translations, htnc's own output of
    /// matrices) becomes a matrix.
    pub fn from_json_with_matrices(json: &serde_json::Value) -> Result<Value, JsonValueError> {
        let rows: Option<Vec<Vec<f64>>> = json.as_array().filter(|r| !r.is_empty()).and_then(|rows| {
            rows.iter()
                .map(|r| r.as_array().filter(|r| !r.is_empty()).and_then(|r| r.iter().map(|x| x.as_f64()).collect()))
                .collect()
        });
        match rows {
            Some(rows) if rows.iter().all(|r| r.len() == rows[0].len()) => {
                let m = nalgebra::DMatrix::from_fn(rows.len(), rows[0].len(), |i, j| rows[i][j]);
                Ok(Value::Matrix(Arc::new(m)))
            }
            _ => Value::from_json(json),
        }
    }
}
