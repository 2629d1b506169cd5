//! Geometric hooks over nalgebra: vectors, matrices and poses, as robot domains need them.

use std::sync::Arc;

use nalgebra::{DMatrix, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

use crate::hooks::{Arity, DuplicateHook, HookError, Hooks};
use crate::ir::Value;

/// A value as a matrix: matrices as they are, a list of numbers as a column vector, a list of
/// equally long lists as rows.
pub fn matrix(v: &Value) -> Result<DMatrix<f64>, HookError> {
    let number =
        |x: &Value| x.as_f64().ok_or_else(|| HookError(format!("expected a number, got the {} `{x}`", x.type_name())));
    match v {
        Value::Matrix(m) => Ok((**m).clone()),
        Value::List(items) if items.iter().all(|i| i.as_f64().is_some()) => {
            Ok(DMatrix::from_iterator(items.len(), 1, items.iter().map(|i| i.as_f64().unwrap_or(0.0))))
        }
        Value::List(rows) => {
            let rows: Vec<&[Value]> = rows
                .iter()
                .map(|r| match r {
                    Value::List(r) => Ok(r.as_slice()),
                    other => Err(HookError(format!(
                        "expected a row (a list of numbers), got the {} `{other}`",
                        other.type_name()
                    ))),
                })
                .collect::<Result<_, _>>()?;
            let ncols = rows.first().map_or(0, |r| r.len());
            if rows.iter().any(|r| r.len() != ncols) {
                return Err(HookError("the rows of a matrix must be equally long".to_string()));
            }
            let mut m = DMatrix::zeros(rows.len(), ncols);
            for (i, r) in rows.iter().enumerate() {
                for (j, x) in r.iter().enumerate() {
                    m[(i, j)] = number(x)?;
                }
            }
            Ok(m)
        }
        other => Err(HookError(format!("expected a vector or matrix, got the {} `{other}`", other.type_name()))),
    }
}

fn vector3(v: &Value) -> Result<Vector3<f64>, HookError> {
    let m = matrix(v)?;
    if m.len() != 3 || (m.ncols() != 1 && m.nrows() != 1) {
        return Err(HookError(format!("expected a 3-vector, got a {}x{} matrix", m.nrows(), m.ncols())));
    }
    Ok(Vector3::new(m[0], m[1], m[2]))
}

/// How far a matrix may be from a rotation and still be read as one: every entry of RᵀR − I,
/// and the determinant's distance from 1, at most this. Recorded rotations are rounded (the
/// SMILE files keep 6 decimals), so exact orthonormality cannot be asked for.
pub const ROTATION_TOLERANCE: f64 = 1e-3;

/// The rotation a 3x3 matrix stands for: finite, orthonormal within [`ROTATION_TOLERANCE`],
/// determinant 1 (not a reflection). The nearest exact rotation is the one meant.
pub fn rotation_of(m: &Matrix3<f64>) -> Result<UnitQuaternion<f64>, String> {
    if m.iter().any(|x| !x.is_finite()) {
        return Err("a rotation's entries must be finite numbers".to_string());
    }
    let off = (m.transpose() * m - Matrix3::identity()).abs().max();
    if off > ROTATION_TOLERANCE {
        return Err(format!(
            "not a rotation: RᵀR differs from the identity by {off:.3e}, more than {ROTATION_TOLERANCE}"
        ));
    }
    let det = m.determinant();
    if (det - 1.0).abs() > ROTATION_TOLERANCE {
        return Err(format!("not a rotation: its determinant is {det:.6}, not 1 (a reflection has -1)"));
    }
    // Close to a rotation already, so the iteration converges in a few steps; the bound only
    // guards against a pathological input.
    Ok(UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_eps(m, 1e-12, 100, Rotation3::identity())))
}

fn rotation(v: &Value) -> Result<UnitQuaternion<f64>, HookError> {
    let m = matrix(v)?;
    if m.shape() != (3, 3) {
        return Err(HookError(format!("expected a 3x3 rotation, got a {}x{} matrix", m.nrows(), m.ncols())));
    }
    rotation_of(&Matrix3::from_iterator(m.iter().copied())).map_err(HookError)
}

fn pose(v: &Value) -> Result<Isometry3<f64>, HookError> {
    match v {
        Value::Pose(p) => Ok(**p),
        other => Err(HookError(format!("expected a pose, got the {} `{other}`", other.type_name()))),
    }
}

fn mat(m: DMatrix<f64>) -> Value {
    Value::Matrix(Arc::new(m))
}

fn col(v: Vector3<f64>) -> Value {
    mat(DMatrix::from_column_slice(3, 1, v.as_slice()))
}

/// Adds the geometric hooks.
pub fn register(hooks: &mut Hooks) -> Result<(), DuplicateHook> {
    hooks
        .function(
            "vector",
            Arity::at_least(1),
            "a column vector from numbers, or from one list of numbers",
            |a| match a {
                [one @ Value::List(_)] => matrix(one).map(mat),
                many => matrix(&Value::List(many.to_vec().into())).map(mat),
            },
        )?
        .function("matrix", Arity::exactly(1), "a matrix from a list of rows", |a| matrix(&a[0]).map(mat))?
        .function("norm", Arity::exactly(1), "Euclidean norm of a vector (Frobenius norm of a matrix)", |a| {
            Ok(Value::Float(matrix(&a[0])?.norm()))
        })?
        .function("distance", Arity::exactly(2), "Euclidean distance between two vectors of the same size", |a| {
            let (x, y) = (matrix(&a[0])?, matrix(&a[1])?);
            if x.len() != y.len() {
                return Err(HookError(format!("vectors of sizes {} and {}", x.len(), y.len())));
            }
            Ok(Value::Float(x.iter().zip(y.iter()).map(|(p, q)| (p - q).powi(2)).sum::<f64>().sqrt()))
        })?
        .function("pose", Arity::exactly(2), "a pose from a 3x3 rotation and a 3-vector translation", |a| {
            let t = vector3(&a[1])?;
            if t.iter().any(|x| !x.is_finite()) {
                return Err(HookError("a translation's entries must be finite numbers".to_string()));
            }
            Ok(Value::Pose(Arc::new(Isometry3::from_parts(Translation3::from(t), rotation(&a[0])?))))
        })?
        .function("compose", Arity::exactly(2), "the pose of doing the second pose in the frame of the first", |a| {
            Ok(Value::Pose(Arc::new(pose(&a[0])? * pose(&a[1])?)))
        })?
        .function("inverse", Arity::exactly(1), "the inverse of a pose", |a| {
            Ok(Value::Pose(Arc::new(pose(&a[0])?.inverse())))
        })?
        .function("transform", Arity::exactly(2), "a point (3-vector) moved by a pose", |a| {
            Ok(col(pose(&a[0])?.transform_point(&vector3(&a[1])?.into()).coords))
        })?
        .function("translation", Arity::exactly(1), "the translation of a pose", |a| {
            Ok(col(pose(&a[0])?.translation.vector))
        })?
        .function("rotation", Arity::exactly(1), "the rotation of a pose as a 3x3 matrix", |a| {
            let r = pose(&a[0])?.rotation.to_rotation_matrix();
            Ok(mat(DMatrix::from_iterator(3, 3, r.matrix().iter().copied())))
        })?;
    Ok(())
}
