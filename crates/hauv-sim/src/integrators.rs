//! Fixed-step RK4 and adaptive Dormand–Prince 5(4), on static-size state vectors.

use nalgebra::SVector;

/// One classical Runge–Kutta step of $\dot x = f(x)$ (4th order).
///
/// # Example
/// ```
/// use hauv_sim::integrators::rk4_step;
/// use nalgebra::SVector;
/// // ẋ = −x from 1 for 0.1 s: e^{−0.1} to the method's O(h⁵) per step
/// let f = |x: &SVector<f64, 1>| Ok::<_, ()>(-x);
/// let x = rk4_step(&f, &SVector::<f64, 1>::new(1.0), 0.1).unwrap();
/// assert!((x[0] - (-0.1f64).exp()).abs() < 1e-7);
/// ```
pub fn rk4_step<const N: usize, E>(
    f: &impl Fn(&SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<SVector<f64, N>, E> {
    rk4_step_from(f, x, &f(x)?, h)
}

/// [`rk4_step`] with its first stage $k_1 = f(x)$ already known (a caller that evaluated
/// $f(x)$ for its own use): the same arithmetic, one evaluation fewer.
///
/// # Example
/// ```
/// use hauv_sim::integrators::{rk4_step, rk4_step_from};
/// use nalgebra::SVector;
/// let f = |x: &SVector<f64, 1>| Ok::<_, ()>(-x);
/// let x = SVector::<f64, 1>::new(1.0);
/// assert_eq!(rk4_step_from(&f, &x, &-x, 0.1), rk4_step(&f, &x, 0.1));
/// ```
pub fn rk4_step_from<const N: usize, E>(
    f: &impl Fn(&SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    x: &SVector<f64, N>,
    k1: &SVector<f64, N>,
    h: f64,
) -> Result<SVector<f64, N>, E> {
    let k1 = *k1;
    let k2 = f(&(x + k1 * (h / 2.0)))?;
    let k3 = f(&(x + k2 * (h / 2.0)))?;
    let k4 = f(&(x + k3 * h))?;
    Ok(x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0))
}

/// Error control of [`dopri`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance per component.
    pub rtol: f64,
    /// Absolute tolerance per component.
    pub atol: f64,
    /// Most step attempts (accepted or rejected) in one call; beyond it the call fails with
    /// [`StepError::TooManySteps`] (a tolerance that can be met only with absurdly small
    /// steps would otherwise run without end).
    pub max_steps: usize,
}

/// Why an adaptive integration stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum StepError<E> {
    /// The right-hand side failed.
    Rhs(E),
    /// The step fell below `1e-12 · (t1 − t0)` without meeting the tolerance.
    StepTooSmall {
        /// Where.
        t: f64,
    },
    /// More than [`Tolerances::max_steps`] attempts.
    TooManySteps {
        /// Where.
        t: f64,
    },
}

const A: [[f64; 6]; 6] = [
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// One Dormand–Prince step of size `h` from `x`: the 5th-order solution (the one kept) and the
/// embedded 4th-order one (for the error estimate), from the same seven stages.
fn pair_step<const N: usize, E>(
    f: &impl Fn(&SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    x: &SVector<f64, N>,
    h: f64,
) -> Result<(SVector<f64, N>, SVector<f64, N>), E> {
    let mut k = [SVector::<f64, N>::zeros(); 7];
    k[0] = f(x)?;
    for s in 1..7 {
        let mut xs = *x;
        for (j, kj) in k.iter().enumerate().take(s) {
            xs += kj * (h * A[s - 1][j]);
        }
        k[s] = f(&xs)?;
    }
    let mut x5 = *x;
    let mut x4 = *x;
    for j in 0..7 {
        x5 += k[j] * (h * B5[j]);
        x4 += k[j] * (h * B4[j]);
    }
    Ok((x5, x4))
}

/// Integrates $\dot x = f(x)$ from $t_0$ to $t_1$ with Dormand–Prince 5(4) and the standard
/// error control (error norm = RMS of $|x_5 - x_4| / (atol + rtol\,|x|)$, step factor
/// $0.9\,err^{-1/5}$ clamped to \[0.2, 5\]; a NaN error, from a non-finite stage, rejects the
/// step with factor 0.2). `h` is the first step to try; on return it holds the step the
/// controller proposes next (a last step clipped to end at $t_1$ shortens it only if that
/// step's error asks for less). Returns the state at $t_1$ and the number of accepted steps.
///
/// # Example
/// ```
/// use hauv_sim::integrators::{Tolerances, dopri};
/// use nalgebra::SVector;
/// let f = |x: &SVector<f64, 2>| Ok::<_, ()>(SVector::<f64, 2>::new(x[1], -x[0])); // harmonic
/// let tol = Tolerances { rtol: 1e-10, atol: 1e-12, max_steps: 100_000 };
/// let mut h = 0.1;
/// let (x, steps) = dopri(&f, &SVector::<f64, 2>::new(1.0, 0.0), 0.0, 1.0, tol, &mut h).unwrap();
/// assert!((x[0] - 1f64.cos()).abs() < 1e-8 && steps > 0);
/// ```
pub fn dopri<const N: usize, E>(
    f: &impl Fn(&SVector<f64, N>) -> Result<SVector<f64, N>, E>,
    x0: &SVector<f64, N>,
    t0: f64,
    t1: f64,
    tol: Tolerances,
    h: &mut f64,
) -> Result<(SVector<f64, N>, usize), StepError<E>> {
    let mut x = *x0;
    let mut t = t0;
    let mut steps = 0;
    let mut attempts = 0usize;
    let h_min = 1e-12 * (t1 - t0).abs().max(1e-300);
    while t < t1 {
        attempts += 1;
        if attempts > tol.max_steps {
            return Err(StepError::TooManySteps { t });
        }
        let hh = h.min(t1 - t);
        let (x5, x4) = pair_step(f, &x, hh).map_err(StepError::Rhs)?;
        let err = ((0..N)
            .map(|i| {
                ((x5[i] - x4[i]) / (tol.atol + tol.rtol * x[i].abs().max(x5[i].abs()))).powi(2)
            })
            .sum::<f64>()
            / N as f64)
            .sqrt();
        let factor = if err == 0.0 {
            5.0
        } else if err.is_nan() {
            // a non-finite stage: rejected and shortened as far as allowed, so a failure
            // that persists ends in `StepTooSmall` at its time
            0.2
        } else {
            (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
        };
        if err <= 1.0 {
            x = x5;
            t += hh;
            steps += 1;
            if hh == *h || factor < 1.0 {
                *h = hh * factor;
            }
        } else {
            *h = hh * factor;
            if *h < h_min {
                return Err(StepError::StepTooSmall { t });
            }
        }
    }
    Ok((x, steps))
}

#[cfg(test)]
#[path = "integrators_tests.rs"]
mod tests;
