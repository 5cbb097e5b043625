//! A 6×6 symmetric positive definite solve for the plant's hot path.
//!
//! Measured (`cargo bench -p hauv-model --bench plant`): in isolation nalgebra's `Cholesky`
//! and this routine both take ~57 ns on a 6×6, but inside [`crate::Plant::derivative`] the
//! generic factorisation costs ~100 ns more (plant ≈ 320 ns with it, ≈ 225 ns with this).
//! Written with constant trip counts (the triangle as a condition) the factorisation unrolls
//! into straight-line code: 846 → 470 instructions a solve under callgrind (2026-12-22), the
//! same operations in the same order, so the same bits; 470 → 363 with the pivot test as two
//! comparisons (2026-12-25: `!dj.is_finite() || dj <= 0.0` took a mask and a branch more per
//! pivot, and kept the unrolled code from being scheduled across them). Tested against nalgebra's `Cholesky` in
//! `tests/structure.rs` (this crate's). Everywhere else the crate uses nalgebra.

use nalgebra::{Matrix6, Vector6};

/// Solves $Mx = b$ for symmetric positive definite $M$ by the $LDL^T$ factorisation (no square
/// roots), reading only the lower triangle. Returns `None` if a pivot $D_{jj}$ is not positive
/// (or not finite), i.e. $M$ is not positive definite.
///
/// # Example
/// ```
/// use hauv_model::{ValidParams, spd_solve6};
/// use nalgebra::Vector6;
/// let m = ValidParams::folaga().m_a_matrix() + nalgebra::Matrix6::identity() * 31.0;
/// let b = Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3);
/// let x = spd_solve6(&m, &b).unwrap();
/// assert!((m * x - b).norm() < 1e-12);
/// assert!(spd_solve6(&-m, &b).is_none()); // not positive definite
/// ```
#[inline]
pub fn spd_solve6(m: &Matrix6<f64>, b: &Vector6<f64>) -> Option<Vector6<f64>> {
    let a = m.as_slice(); // column-major: a[col * 6 + row]
    let mut l = [[0.0f64; 6]; 6]; // unit lower triangular; the strictly lower part is used
    let mut d = [0.0f64; 6];
    let mut inv_d = [0.0f64; 6];
    // Every loop runs over the whole 0..6 with the triangle as a condition, so that all trip
    // counts are constants and the compiler unrolls the factorisation into straight-line
    // code; the operations and their order are those of the textbook triangular loops.
    for j in 0..6 {
        let mut dj = a[j * 6 + j];
        for k in 0..6 {
            if k < j {
                dj -= l[j][k] * l[j][k] * d[k];
            }
        }
        // zero and negative pivots mean M is not positive definite; NaN fails both
        // comparisons and +∞ the second: the same test as `!dj.is_finite() || dj <= 0.0`
        if !(dj > 0.0 && dj <= f64::MAX) {
            return None;
        }
        d[j] = dj;
        inv_d[j] = 1.0 / dj;
        for i in 0..6 {
            if i > j {
                let mut s = a[j * 6 + i];
                for k in 0..6 {
                    if k < j {
                        s -= l[i][k] * l[j][k] * d[k];
                    }
                }
                l[i][j] = s * inv_d[j];
            }
        }
    }
    let mut y = [0.0f64; 6];
    for i in 0..6 {
        let mut s = b[i];
        for k in 0..6 {
            if k < i {
                s -= l[i][k] * y[k];
            }
        }
        y[i] = s;
    }
    let mut x = [0.0f64; 6];
    for i in (0..6).rev() {
        let mut s = y[i] * inv_d[i];
        for k in 0..6 {
            if k > i {
                s -= l[k][i] * x[k];
            }
        }
        x[i] = s;
    }
    Some(Vector6::from(x))
}
