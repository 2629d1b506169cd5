//! Poses of objects in scenes: a rotation and a translation as the SMILE demonstrations write
//! them, always valid.

use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::ir::Value;

/// A pose as the SMILE demonstrations write it: a 3x3 rotation and a 3x1 translation. Every
/// `Pose` is valid: finite, and `R` a rotation within `geometry::ROTATION_TOLERANCE` (checked
/// when one is made or read), so turning it into an isometry cannot fail.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawPose", into = "RawPose")]
pub struct Pose {
    r: [[f64; 3]; 3],
    t: [[f64; 1]; 3],
    rotation: UnitQuaternion<f64>,
}

/// A pose as written in JSON, before it is checked.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawPose {
    #[serde(rename = "R")]
    r: [[f64; 3]; 3],
    t: [[f64; 1]; 3],
}

impl TryFrom<RawPose> for Pose {
    type Error = String;

    fn try_from(raw: RawPose) -> Result<Pose, String> {
        Pose::new(raw.r, raw.t)
    }
}

impl From<Pose> for RawPose {
    fn from(p: Pose) -> RawPose {
        RawPose { r: p.r, t: p.t }
    }
}

impl Pose {
    /// A pose from rows of a rotation and a translation, if `r` is a rotation and all is finite.
    pub fn new(r: [[f64; 3]; 3], t: [[f64; 1]; 3]) -> Result<Pose, String> {
        if t.iter().flatten().any(|x| !x.is_finite()) {
            return Err("a translation's entries must be finite numbers".to_string());
        }
        let rotation = crate::geometry::rotation_of(&Matrix3::from_fn(|i, j| r[i][j]))?;
        Ok(Pose { r, t, rotation })
    }

    /// The pose of a rotation about z by `angle` and a translation.
    pub fn planar(angle: f64, x: f64, y: f64, z: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle);
        Pose { r, t: [[x], [y], [z]], rotation }
    }

    /// The rotation's rows, as given.
    pub fn r(&self) -> &[[f64; 3]; 3] {
        &self.r
    }

    /// The translation's rows, as given.
    pub fn t(&self) -> &[[f64; 1]; 3] {
        &self.t
    }

    /// As an isometry (the rotation the nearest exact one, as recorded rotations are rounded).
    pub fn isometry(&self) -> Isometry3<f64> {
        Isometry3::from_parts(Translation3::new(self.t[0][0], self.t[1][0], self.t[2][0]), self.rotation)
    }

    /// From values `R` and `t` (3x3 and 3x1 matrices), if they have that shape and make a pose.
    pub fn from_values(r: &Value, t: &Value) -> Option<Pose> {
        let r = matrix(r, 3, 3)?;
        let t = matrix(t, 3, 1)?;
        Pose::new([[r[0], r[1], r[2]], [r[3], r[4], r[5]], [r[6], r[7], r[8]]], [[t[0]], [t[1]], [t[2]]]).ok()
    }

    /// `R` and `t` as matrix values.
    pub fn values(&self) -> (Value, Value) {
        let r = nalgebra::DMatrix::from_fn(3, 3, |i, j| self.r[i][j]);
        let t = nalgebra::DMatrix::from_fn(3, 1, |i, _| self.t[i][0]);
        (Value::Matrix(std::sync::Arc::new(r)), Value::Matrix(std::sync::Arc::new(t)))
    }

    /// The translation.
    pub fn translation(&self) -> Vector3<f64> {
        Vector3::new(self.t[0][0], self.t[1][0], self.t[2][0])
    }
}

/// Row-major entries of a `rows` x `cols` matrix value.
fn matrix(v: &Value, rows: usize, cols: usize) -> Option<Vec<f64>> {
    match v {
        Value::Matrix(m) if m.nrows() == rows && m.ncols() == cols => {
            Some((0..rows).flat_map(|i| (0..cols).map(move |j| (i, j))).map(|(i, j)| m[(i, j)]).collect())
        }
        _ => None,
    }
}
