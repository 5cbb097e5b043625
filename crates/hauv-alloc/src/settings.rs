//! Weights, penalties, horizon and solver budget of the allocation.

use hauv_model::FieldError;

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
    /// Penalty on normalised ε-rate, *relative to each rate's authority*: rate $k$ costs
    /// $\lambda_{r,k} = $ `eps_penalty` $\cdot \max_i w_i(|G_{ik}|\bar r_k H)^2$
    /// ([`crate::Allocator::eps_penalties`]), so that a rate alone on its DOF closes the force
    /// gap by the fraction $1/(1 + $ `eps_penalty`$)$ per horizon, whatever its reach. 0.26 keeps
    /// the ballast's absolute penalty where it was tuned (1 against its heave authority
    /// $(g\,\dot m_{max} H)^2 = 3.85$ N²; measured on `sampling-real` then: 10⁻² made the pump
    /// chatter, 17 kg of water pumped and a ±0.3 m depth limit cycle; 1 pumped 2.4 kg; 10 let the
    /// ascent lag, 0.9 m RMS). One absolute penalty for both rates left the battery's pitch
    /// authority $w_5(m_p g\,\dot x_{max} H)^2 = 0.038$ some 26× below its penalty: the pitch
    /// channel then closed in minutes.
    pub eps_penalty: f64,
    /// Horizon $H$ over which an ε-rate closes the force gap \[s\]: 3 s. With the penalties
    /// scaled to authority the gap closes by $1/(1+$`eps_penalty`$)$ per horizon, an effective
    /// time constant $H(1 + $`eps_penalty`$) \approx 3.8$ s until a rate limit binds (the pump's
    /// 0.2 N/s, the battery's 0.06 N·m/s). Measured on `sampling-real` with a 2-h hold (T_f =
    /// 0.1 s): H = 10 s left a heave–pitch oscillation of ±0.1 m and ±5° growing through the hold;
    /// 5 s: 0.4 mm RMS while sampling and 1.2° of pitch in the ascent; 3 s: 0.4 mm and 0.4°, 1.1 kg
    /// pumped in 2.4 h; 2 s: no better and more water pumped (1.3 kg).
    pub horizon: f64,
    /// Time constant $T_f$ of the low-pass filter on the slow demand \[s\]: 0.1 s, five control
    /// samples at 50 Hz — it only takes the sample-to-sample jitter out of what the ε-rates
    /// chase. Measured on `sampling-real` with a 2-h hold and the present controller: with all
    /// the settings before (T_f = 2 s, H = 10 s, one ε penalty) the heave–pitch loop limit-cycled
    /// (37.6 kg of water pumped, ±0.18 m, ±7°; 18.5 kg with the controller before, which wound up
    /// roll instead); with the penalties scaled and H = 10 s, T_f = 1 s: 0.056 m RMS while
    /// sampling, 0.5 s: 2.5 mm; with H = 5 s, 0.1 s: 0.4 mm.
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
            eps_penalty: 0.26,
            horizon: 3.0,
            filter_time: 0.1,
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
    /// assert_eq!(s.validate().unwrap_err().field, "horizon");
    /// ```
    pub fn validate(&self) -> Result<(), FieldError> {
        for (i, &w) in self.weights.iter().enumerate() {
            let field = format!("weights[{i}]");
            FieldError::check(w.is_finite() && w >= 0.0, field, "a finite weight ≥ 0", w)?;
        }
        for (i, &w) in self.weights.iter().enumerate() {
            FieldError::check(
                w <= MAX_WEIGHT,
                format!("weights[{i}]"),
                format_args!("at most {MAX_WEIGHT:e} (a reach of 1 mN)"),
                w,
            )?;
        }
        for (name, v) in [
            ("thrust_penalty", self.thrust_penalty),
            ("eps_penalty", self.eps_penalty),
            ("horizon", self.horizon),
            ("filter_time", self.filter_time),
        ] {
            FieldError::check(v.is_finite() && v > 0.0, name, "a positive number", v)?;
        }
        for (name, v) in [
            ("thrust_penalty", self.thrust_penalty),
            ("eps_penalty", self.eps_penalty),
        ] {
            FieldError::check(
                (MIN_PENALTY..=MAX_WEIGHT).contains(&v),
                name,
                format_args!(
                    "{MIN_PENALTY:e} … {MAX_WEIGHT:e} (beyond, the QP's weights span more than clarabel's tolerances resolve)"
                ),
                v,
            )?;
        }
        for (name, v) in [("horizon", self.horizon), ("filter_time", self.filter_time)] {
            FieldError::check(
                v <= MAX_TIME,
                name,
                format_args!(
                    "at most {MAX_TIME} s (an hour: the slowest ε-actuator crosses its range in minutes)"
                ),
                v,
            )?;
        }
        if self.max_iter == 0 || self.max_iter > 1000 {
            return Err(FieldError::new("max_iter", "expected 1 … 1000"));
        }
        Ok(())
    }
}
