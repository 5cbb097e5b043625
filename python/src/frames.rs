//! `hauv.frames`: NED/FRD ↔ ENU/FLU (REP-103/105), each on one vector or on an (N, k) batch.

use crate::convert::{array2, input_err, matrix};
use hauv_model::frames;
use nalgebra::{Matrix6, Vector3, Vector6};
use pyo3::prelude::*;

/// `f` on every row of a (k,) or (N, k) array, giving rows of `out` values.
fn rows<'py>(
    x: &Bound<'py, PyAny>,
    k: usize,
    what: &str,
    out: usize,
    f: impl Fn(&[f64]) -> Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = x.py();
    let (r, c, data) = matrix(x, what)?;
    if c != k {
        return Err(input_err(
            py,
            what,
            format!("expected {k} components per row, found {c}"),
        ));
    }
    let v: Vec<f64> = data.chunks(k).flat_map(&f).map(|x| x + 0.0).collect();
    match r {
        Some(n) => array2(py, n, out, v),
        None => Ok(crate::convert::array1(py, &v)),
    }
}

/// A world vector (position, velocity or force in NED) in ENU, or back (the map is its own
/// inverse). Shape (3,) or (N, 3).
#[pyfunction]
pub fn world_ned_to_enu<'py>(v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(v, 3, "v", 3, |r| {
        frames::world_ned_to_enu(&Vector3::from_column_slice(r))
            .as_slice()
            .to_vec()
    })
}

/// A body vector (velocity, rate, force or torque in FRD) in FLU, or back. Shape (3,) or (N, 3).
#[pyfunction]
pub fn body_frd_to_flu<'py>(v: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(v, 3, "v", 3, |r| {
        frames::body_frd_to_flu(&Vector3::from_column_slice(r))
            .as_slice()
            .to_vec()
    })
}

/// A body twist ν or wrench τ (FRD) in FLU, or back. Shape (6,) or (N, 6).
#[pyfunction]
pub fn twist_frd_to_flu<'py>(nu: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(nu, 6, "nu", 6, |r| {
        frames::twist_frd_to_flu(&Vector6::from_column_slice(r))
            .as_slice()
            .to_vec()
    })
}

/// η (NED position, ZYX Euler angles of FRD) as ROS's pose (ENU position, roll, pitch, yaw of
/// FLU); yaw in (−π, π]. Shape (6,) or (N, 6).
#[pyfunction]
pub fn eta_ned_to_enu<'py>(eta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(eta, 6, "eta", 6, |r| {
        frames::eta_ned_to_enu(&Vector6::from_column_slice(r))
            .as_slice()
            .to_vec()
    })
}

/// ROS's pose (ENU, FLU roll–pitch–yaw) as η (NED, FRD Euler angles); heading in (−π, π].
#[pyfunction]
pub fn eta_enu_to_ned<'py>(pose: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(pose, 6, "pose", 6, |r| {
        frames::eta_enu_to_ned(&Vector6::from_column_slice(r))
            .as_slice()
            .to_vec()
    })
}

/// The attitude of η as ROS's orientation quaternion (x, y, z, w) of FLU in ENU, w ≥ 0.
/// Shape (6,) or (N, 6) in, (4,) or (N, 4) out.
#[pyfunction]
pub fn attitude_ned_to_enu<'py>(eta: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    rows(eta, 6, "eta", 4, |r| {
        let q = frames::attitude_ned_to_enu(&Vector6::from_column_slice(r));
        vec![q.i, q.j, q.k, q.w]
    })
}

fn cov<'py>(
    c: &Bound<'py, PyAny>,
    f: fn(&Matrix6<f64>) -> Matrix6<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let py = c.py();
    let (r, k, data) = matrix(c, "covariance")?;
    let flat = match (r, k) {
        (Some(6), 6) | (None, 36) => data,
        _ => {
            return Err(input_err(
                py,
                "covariance",
                "expected a 6×6 matrix (or ROS's 36-vector, row-major)".into(),
            ));
        }
    };
    let m = f(&Matrix6::from_row_slice(&flat));
    let v: Vec<f64> = (0..6)
        .flat_map(|i| (0..6).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)] + 0.0)
        .collect();
    match r {
        Some(_) => array2(py, 6, 6, v),
        None => Ok(crate::convert::array1(py, &v)),
    }
}

/// The covariance of η (NED, Euler angles) as ROS's pose covariance (ENU, roll–pitch–yaw):
/// C' = T C Tᵀ. A 6×6 matrix, or ROS's row-major 36-vector (the same shape comes back).
#[pyfunction]
pub fn pose_covariance_ned_to_enu<'py>(c: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    cov(c, frames::pose_covariance_ned_to_enu)
}

/// The covariance of a body twist or wrench (FRD) in FLU: C' = T C Tᵀ.
#[pyfunction]
pub fn twist_covariance_frd_to_flu<'py>(c: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    cov(c, frames::twist_covariance_frd_to_flu)
}
