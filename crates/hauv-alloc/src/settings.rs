//! Weights, penalties, horizon and solver budget of the allocation.

/// Settings of [`crate::Allocator`]; [`AllocSettings::default`] is what the `allocation`
/// actuation mode uses, each number with its reason.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AllocSettings {
    /// Weight per DOF of the force residual. Surge, sway and yaw $1/\tau_{s,i}^2$ with the
    /// jets' reach (20 N, 8 N, 5.6 N·m); heave 1 per N² and pitch 0.1 per (N·m)², so that the
    /// ballast serves depth and the battery pitch (with pitch weighted like the others the QP
    /// pitches with the bow tank and the depth loop diverges on `sampling-real`); roll 0:
    /// nothing can act on it.
    pub weights: [f64; 6],
    /// Which DOF follow the filtered demand $\bar\tau_d$ (the slow ones: heave, roll, pitch).
    pub slow: [bool; 6],
    /// Penalty on normalised thrust $\lambda_u$: 10⁻³, small against a unit force error, enough
    /// to make the Hessian positive definite.
    pub thrust_penalty: f64,
    /// Penalty on normalised ε-rate $\lambda_r$: 1, an ε-rate at its limit costs as much as a
    /// unit weighted force error. Measured on `sampling-real`: 10⁻² makes the pump chatter
    /// (17 kg of water pumped, a ±0.3 m depth limit cycle while sampling), 1 pumps 2.4 kg and
    /// holds the station within 0.011 m RMS, 10 lets the ascent lag (0.9 m RMS).
    pub eps_penalty: f64,
    /// Horizon $H$ over which an ε-rate closes the force gap \[s\]: 10 s, the time the pump needs
    /// to change the heave force by 2 N (0.2 kg of water); shorter chases noise at the rate limit.
    pub horizon: f64,
    /// Time constant $T_f$ of the low-pass filter on the slow demand \[s\]: 2 s, above the
    /// controller's velocity loop (≈ 1–2 s) so the ε-actuators see its low-frequency part.
    pub filter_time: f64,
    /// Iteration cap of clarabel: 50 (a solve here takes 7–12) — the only budget of a solve.
    /// There is no wall-clock cap: a 50 ms one (one control sample) was hit when a loaded
    /// machine descheduled the solving thread, and the run then took the fallback where an
    /// unloaded one did not — a campaign's runs came out different from the same runs sharded.
    pub max_iter: u32,
}

impl Default for AllocSettings {
    fn default() -> Self {
        AllocSettings {
            weights: [1.0 / 400.0, 1.0 / 64.0, 1.0, 0.0, 0.1, 1.0 / 31.36],
            slow: [false, false, true, true, true, false],
            thrust_penalty: 1e-3,
            eps_penalty: 1.0,
            horizon: 10.0,
            filter_time: 2.0,
            max_iter: 50,
        }
    }
}

/// Largest weight or penalty accepted: 10⁶ per (normalised) unit², the weight of a force
/// reach of 1 mN.
pub const MAX_WEIGHT: f64 = 1e6;
/// Smallest thrust or ε-rate penalty accepted: 10⁻⁶; with weights up to [`MAX_WEIGHT`] the
/// QP's Hessian then spans at most 10¹², within what clarabel's 10⁻⁸ tolerances resolve.
pub const MIN_PENALTY: f64 = 1e-6;
/// Longest horizon or filter time accepted \[s\]: an hour.
pub const MAX_TIME: f64 = 3600.0;

impl AllocSettings {
    /// Checks every number; the error names the field.
    ///
    /// # Example
    /// ```
    /// let mut s = hauv_alloc::AllocSettings::default();
    /// assert!(s.validate().is_ok());
    /// s.horizon = -1.0;
    /// assert!(s.validate().unwrap_err().contains("horizon"));
    /// ```
    pub fn validate(&self) -> Result<(), String> {
        if let Some(i) = self
            .weights
            .iter()
            .position(|w| !(w.is_finite() && *w >= 0.0))
        {
            return Err(format!("weights[{i}]: expected a finite weight ≥ 0"));
        }
        if let Some(i) = self.weights.iter().position(|w| *w > MAX_WEIGHT) {
            return Err(format!(
                "weights[{i}]: expected at most {MAX_WEIGHT:e} (a reach of 1 mN), found {}",
                self.weights[i]
            ));
        }
        for (name, v) in [
            ("thrust_penalty", self.thrust_penalty),
            ("eps_penalty", self.eps_penalty),
            ("horizon", self.horizon),
            ("filter_time", self.filter_time),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name}: expected a positive number, found {v}"));
            }
        }
        for (name, v) in [
            ("thrust_penalty", self.thrust_penalty),
            ("eps_penalty", self.eps_penalty),
        ] {
            if !(MIN_PENALTY..=MAX_WEIGHT).contains(&v) {
                return Err(format!(
                    "{name}: expected {MIN_PENALTY:e} … {MAX_WEIGHT:e} (beyond, the QP's weights span more than clarabel's tolerances resolve), found {v}"
                ));
            }
        }
        for (name, v) in [("horizon", self.horizon), ("filter_time", self.filter_time)] {
            if v > MAX_TIME {
                return Err(format!(
                    "{name}: expected at most {MAX_TIME} s (an hour: the slowest ε-actuator crosses its range in minutes), found {v}"
                ));
            }
        }
        if self.max_iter == 0 || self.max_iter > 1000 {
            return Err("max_iter: expected 1 … 1000".into());
        }
        Ok(())
    }
}
