//! The ε-actuators: ballast pump and battery drive as rate-limited first-order servos.

use crate::mass::Epsilon;
use crate::params::VehicleParams;
use crate::scalar::{Scalar, lift};
use nalgebra::Vector3;

/// Commanded rates of the ε-subsystem: battery speed along $x$ \[m/s\] and ballast mass rate
/// \[kg/s\]. The servos saturate them at the paper's limits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EpsCommand {
    /// Commanded $\dot\epsilon_{p,x}$.
    pub p_rate: f64,
    /// Commanded $\dot\epsilon_b$.
    pub b_rate: f64,
}

/// One axis: $\ddot x = (\mathrm{sat}(u) - \dot x)/\tau_s$, with $\mathrm{sat}$ clamping to
/// $[\max(-r, -(x - x_{lo})/4\tau_s),\ \min(r, (x_{hi} - x)/4\tau_s)]$.
///
/// The position-dependent bound makes the approach to a stop a critically damped
/// second-order system (gain $1/4\tau_s$): the actuator never leaves $[x_{lo}, x_{hi}]$ and
/// $|\dot x| \le r$ for all time (a first-order lag of a signal bounded by $r$).
///
/// # Example
/// ```
/// use hauv_model::servo_axis;
/// // at rest mid-stroke, a command inside the rate limit: ẍ = u/τ
/// assert_eq!(servo_axis(0.0, 0.0, 0.01, 0.02, -1.0, 1.0, 2.0), 0.005);
/// // a command beyond the limit is clamped to it
/// assert_eq!(servo_axis(0.0, 0.0, 0.5, 0.02, -1.0, 1.0, 2.0), 0.01);
/// // at the upper stop nothing pushes further out: the rate is driven back to zero
/// assert_eq!(servo_axis(1.0, 0.0, 0.02, 0.02, -1.0, 1.0, 2.0), 0.0);
/// ```
pub fn servo_axis<T: Scalar>(x: T, x_dot: T, u: T, rate_max: f64, lo: f64, hi: f64, tau: f64) -> T {
    let k = lift::<T>(1.0 / (4.0 * tau));
    let upper = lift::<T>(rate_max).min(k * (lift::<T>(hi) - x));
    let lower = lift::<T>(-rate_max).max(-k * (x - lift::<T>(lo)));
    let u_sat = u.max(lower).min(upper);
    (u_sat - x_dot) / lift::<T>(tau)
}

/// $\ddot\epsilon$ of both servos; the battery moves along the surge axis only.
///
/// # Example
/// ```
/// use hauv_model::{EpsCommand, Epsilon, PlantState, ValidParams, servo_acceleration};
/// let p = ValidParams::folaga();
/// let x = PlantState::at_rest(&p);
/// let cmd = EpsCommand { p_rate: 0.0, b_rate: 0.01 }; // pump water in at 10 g/s
/// let acc = servo_acceleration(&p, &x.eps, &Epsilon::zero(), &cmd);
/// assert!((acc.b - 0.01 / p.tau_servo_b).abs() < 1e-15 && acc.p.x == 0.0);
/// ```
pub fn servo_acceleration(
    p: &VehicleParams,
    eps: &Epsilon<f64>,
    eps_dot: &Epsilon<f64>,
    cmd: &EpsCommand,
) -> Epsilon<f64> {
    servo_acceleration_of(p, eps, eps_dot, cmd.p_rate, cmd.b_rate)
}

/// [`servo_acceleration`] on any scalar, with the commanded rates as scalars (exact
/// derivatives of the servo law for linearisation: the slope of the active branch of each
/// saturation).
///
/// # Example
/// ```
/// use hauv_model::{EpsCommand, Epsilon, PlantState, ValidParams, servo_acceleration, servo_acceleration_of};
/// let p = ValidParams::folaga();
/// let x = PlantState::at_rest(&p);
/// let f = servo_acceleration(&p, &x.eps, &x.eps_dot, &EpsCommand { p_rate: 3e-4, b_rate: -0.005 });
/// let g = servo_acceleration_of(&p, &x.eps, &x.eps_dot, 3e-4, -0.005);
/// assert_eq!(f, g); // the same law, on f64
/// ```
pub fn servo_acceleration_of<T: Scalar>(
    p: &VehicleParams,
    eps: &Epsilon<T>,
    eps_dot: &Epsilon<T>,
    p_rate: T,
    b_rate: T,
) -> Epsilon<T> {
    let (x_lo, x_hi) = p.eps_p_x_range();
    let ax = servo_axis(
        eps.p.x,
        eps_dot.p.x,
        p_rate,
        p.eps_p_rate_max,
        x_lo,
        x_hi,
        p.tau_servo_p,
    );
    let ab = servo_axis(
        eps.b,
        eps_dot.b,
        b_rate,
        p.eps_b_rate_max,
        0.0,
        p.eps_b_max,
        p.tau_servo_b,
    );
    // y and z of the battery are fixed: any rate there decays with the drive's time constant.
    Epsilon::new(
        Vector3::new(
            ax,
            -eps_dot.p.y / lift::<T>(p.tau_servo_p),
            -eps_dot.p.z / lift::<T>(p.tau_servo_p),
        ),
        ab,
    )
}
