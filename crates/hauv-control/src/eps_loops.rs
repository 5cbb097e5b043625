//! The ε-subsystem loops of Sec. V: PI on depth error → ballast rate, PI on pitch error →
//! battery rate, with anti-windup and the actuator limits.

use serde::{Deserialize, Serialize};

/// Gains of the two PI loops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpsLoopSettings {
    /// Depth loop: ballast rate per metre of depth error \[kg/s/m\].
    pub kp_depth: f64,
    /// Depth loop integral gain \[kg/s/(m·s)\].
    pub ki_depth: f64,
    /// Pitch loop: battery speed per radian of pitch error \[m/s/rad\].
    pub kp_pitch: f64,
    /// Pitch loop integral gain \[m/s/(rad·s)\].
    pub ki_pitch: f64,
}

impl Default for EpsLoopSettings {
    fn default() -> Self {
        EpsLoopSettings {
            kp_depth: 0.004,
            ki_depth: 4e-5,
            kp_pitch: 0.004,
            ki_pitch: 2e-4,
        }
    }
}

/// One PI loop of the ε-subsystem (the paper's Sec. V applies "a PI control" to ε_p and ε_b),
/// with output clamp and conditional integration (the integrator stops while the output is
/// saturated in the direction the error pushes it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PiLoop {
    /// Integral of the error.
    pub integral: f64,
}

impl PiLoop {
    /// Output for error `e`, clamped to `[-limit, limit]`; returns (output, saturated).
    ///
    /// # Example
    /// ```
    /// use hauv_control::PiLoop;
    /// let pi = PiLoop { integral: 2.0 };
    /// assert_eq!(pi.output(0.5, 0.1, 0.01, 1.0), (0.1 * 0.5 + 0.01 * 2.0, false));
    /// assert_eq!(pi.output(50.0, 0.1, 0.01, 1.0), (1.0, true)); // clamped
    /// ```
    pub fn output(&self, e: f64, kp: f64, ki: f64, limit: f64) -> (f64, bool) {
        let u = kp * e + ki * self.integral;
        (u.clamp(-limit, limit), u.abs() > limit)
    }
    /// Advances the integral by `dt`, unless saturated with the error pushing further out.
    ///
    /// # Example
    /// ```
    /// use hauv_control::PiLoop;
    /// let mut pi = PiLoop::default();
    /// pi.advance(0.5, 0.1, 0.01, 1.0, 0.05);
    /// assert_eq!(pi.integral, 0.025);
    /// pi.advance(50.0, 0.1, 0.01, 1.0, 0.05); // saturated and pushing out: no wind-up
    /// assert_eq!(pi.integral, 0.025);
    /// ```
    pub fn advance(&mut self, e: f64, kp: f64, ki: f64, limit: f64, dt: f64) {
        let (u, sat) = self.output(e, kp, ki, limit);
        if !(sat && u * e > 0.0) {
            self.integral += e * dt;
        }
    }
}
