//! The campaign spec: what each run randomises, every range with its reason.

use hauv_model::FieldError;
use serde::{Deserialize, Serialize};

/// A closed range `[min, max]` with the reason for it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// Least value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
    /// Why this range.
    pub why: String,
}

impl Range {
    fn new(min: f64, max: f64, why: &str) -> Self {
        Range {
            min,
            max,
            why: why.into(),
        }
    }
}

/// What a campaign varies from run to run. [`CampaignSpec::default`] is the built-in spec.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// Number of runs (overridden by `--runs`).
    pub runs: usize,
    /// Campaign seed; run `i` draws from ChaCha8 seeded by (seed, i) (overridden by `--seed`).
    pub seed: u64,
    /// Fraction of runs flown with the real actuators (`allocation`, on the `sampling-real`
    /// mission family); the rest use the paper's idealised actuation (`paper`, on `sampling`).
    pub allocation_fraction: f64,
    /// Magnitude of the current force of Eq. 18 \[N\].
    pub current_force: Range,
    /// Direction of the current force in the horizontal plane (yaw of frame w) \[rad\].
    pub current_direction: Range,
    /// Offset of the start position from the mission's, per horizontal axis \[m\].
    pub start_offset: Range,
    /// Offset of the station from the mission's, per horizontal axis \[m\].
    pub station_offset: Range,
    /// Offset of the station depth from the mission's \[m\].
    pub depth_offset: Range,
    /// Controller-to-plant ratio of the static mass $m_s$.
    pub mass_scale: Range,
    /// Controller-to-plant ratio of the inertia $I_s$.
    pub inertia_scale: Range,
    /// Controller-to-plant ratio of the added mass $M_A$.
    pub added_mass_scale: Range,
    /// Controller-to-plant ratio of the linear damping $D_l$.
    pub linear_damping_scale: Range,
    /// Controller-to-plant ratio of the quadratic damping $D_q$.
    pub quadratic_damping_scale: Range,
    /// Error of the controller's COG estimate, per axis \[m\].
    pub cog_offset: Range,
    /// Factor on the velocity-loop gains $K_2$ (1 = the mission's); `None`: gains not varied.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k2_scale: Option<Range>,
    /// Controller sample rates \[Hz\] a run draws from, uniformly (one: fixed; empty: the
    /// mission's own). The zero-order hold's rate decides whether the roll loop's adapted
    /// gain stays inside its sampled-data limit ([`crate::failure`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub controller_rates: Vec<f64>,
    /// Factor on the adaptation gain Γ of every DOF (1 = the paper's Γ = 1); `None`: not varied.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma_scale: Option<Range>,
    /// σ-modification σ_m of the adaptation law (0 = the paper's); `None`: not varied.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_mod: Option<Range>,
    /// Simulated length of each parameter-drift run (station keeping) \[s\].
    pub drift_duration: f64,
    /// Why the numbers are what they are, in one place.
    #[serde(default)]
    pub notes: String,
}

impl Default for CampaignSpec {
    fn default() -> Self {
        CampaignSpec {
            runs: 200,
            seed: 1,
            allocation_fraction: 0.2,
            current_force: Range::new(0.0, 6.0, "0 to twice the built-in 3 N: the cross-flow drag of currents up to ≈ 0.2 m/s on the hull"),
            current_direction: Range::new(-std::f64::consts::PI, std::f64::consts::PI, "any direction"),
            start_offset: Range::new(-2.0, 2.0, "launch position known to a few metres"),
            station_offset: Range::new(-20.0, 20.0, "stations spread over a 40 m square around the mission's"),
            depth_offset: Range::new(-3.0, 3.0, "station depth ±3 m (10 m stays ≥ 7 m deep for sampling-real)"),
            mass_scale: Range::new(0.95, 1.05, "mass known to ±5 % (the built-in mission uses +5 %)"),
            inertia_scale: Range::new(0.8, 1.2, "inertia from formulas, ±20 %"),
            added_mass_scale: Range::new(0.7, 1.3, "Lamb's spheroid k-factors for a hull that is not a spheroid, ±30 %"),
            linear_damping_scale: Range::new(0.6, 1.4, "linear damping from time constants, ±40 %"),
            quadratic_damping_scale: Range::new(0.7, 1.3, "drag coefficients ±30 %"),
            cog_offset: Range::new(-0.003, 0.003, "COG estimate ±3 mm per axis (BG is 20 mm)"),
            k2_scale: None,
            controller_rates: vec![20.0, 50.0],
            gamma_scale: None,
            sigma_mod: None,
            drift_duration: 7200.0,
            notes: "built-in spec: the paper's mission family (paper actuation) and the real-actuator family (allocation), with current, geometry and controller model error drawn per run; the controller at 20 Hz (the rate the paper's failures were found at) or 50 Hz (the built-in missions' rate), half the runs each".into(),
        }
    }
}

/// Most runs accepted in one campaign: 10⁶ (a run's summary is ~1 kB in runs.jsonl).
pub const MAX_RUNS: usize = 1_000_000;

hauv_model::input_error!(
    /// An invalid campaign spec, or an unreadable spec file.
    SpecError,
    "campaign spec"
);

impl CampaignSpec {
    /// Parses and validates a spec file; errors name the file and the field.
    ///
    /// # Example
    /// ```
    /// let e = hauv_campaign::CampaignSpec::from_file(std::path::Path::new("/no/spec.json")).unwrap_err();
    /// assert!(matches!(e, hauv_campaign::SpecError::Input(_)));
    /// ```
    pub fn from_file(path: &std::path::Path) -> Result<Self, SpecError> {
        let s: CampaignSpec = hauv_model::from_json_file(path)?;
        s.validated(&path.display().to_string())
    }

    /// Checks every range (finite, min ≤ max, scales positive), the counts, and that every
    /// mission a run can draw is valid ([`crate::draw::check_corners`]).
    ///
    /// # Example
    /// ```
    /// let mut s = hauv_campaign::CampaignSpec::default();
    /// s.allocation_fraction = 1.5;
    /// assert_eq!(s.validated("spec.json").unwrap_err().field(), Some("allocation_fraction"));
    /// ```
    pub fn validated(self, src: &str) -> Result<Self, SpecError> {
        let bad = |field: &str, reason: String| SpecError::Invalid {
            source_name: src.into(),
            field: field.into(),
            reason,
        };
        if self.runs == 0 || self.runs > MAX_RUNS {
            return Err(bad(
                "runs",
                format!("expected 1 … {MAX_RUNS}, found {}", self.runs),
            ));
        }
        let check = |r: Result<(), FieldError>| r.map_err(|e| SpecError::invalid(src, e));
        let f = self.allocation_fraction;
        check(FieldError::check(
            (0.0..=1.0).contains(&f),
            "allocation_fraction",
            "0 … 1",
            f,
        ))?;
        let d = self.drift_duration;
        check(FieldError::check(
            d.is_finite() && d > 0.0 && d <= 86_400.0,
            "drift_duration",
            "0 < s ≤ 86400",
            d,
        ))?;
        let ranges: [(&str, &Range, bool); 11] = [
            ("current_force", &self.current_force, false),
            ("current_direction", &self.current_direction, false),
            ("start_offset", &self.start_offset, false),
            ("station_offset", &self.station_offset, false),
            ("depth_offset", &self.depth_offset, false),
            ("mass_scale", &self.mass_scale, true),
            ("inertia_scale", &self.inertia_scale, true),
            ("added_mass_scale", &self.added_mass_scale, true),
            ("linear_damping_scale", &self.linear_damping_scale, true),
            (
                "quadratic_damping_scale",
                &self.quadratic_damping_scale,
                true,
            ),
            ("cog_offset", &self.cog_offset, false),
        ];
        let k2 = self.k2_scale.iter().map(|r| ("k2_scale", r, true));
        let gamma = self.gamma_scale.iter().map(|r| ("gamma_scale", r, false));
        let sigma = self.sigma_mod.iter().map(|r| ("sigma_mod", r, false));
        for (name, r, positive) in ranges.into_iter().chain(k2).chain(gamma).chain(sigma) {
            if !(r.min.is_finite() && r.max.is_finite()) {
                return Err(bad(name, "expected finite min and max".into()));
            }
            if r.min > r.max {
                return Err(bad(
                    name,
                    format!(
                        "empty range: min {} > max {}",
                        hauv_model::fmt_num(r.min),
                        hauv_model::fmt_num(r.max)
                    ),
                ));
            }
            if positive && r.min <= 0.0 {
                return Err(bad(
                    name,
                    format!(
                        "a scale factor must be > 0, found min {}",
                        hauv_model::fmt_num(r.min)
                    ),
                ));
            }
        }
        for (name, r) in [
            ("gamma_scale", &self.gamma_scale),
            ("sigma_mod", &self.sigma_mod),
        ] {
            if let Some(r) = r
                && r.min < 0.0
            {
                return Err(bad(
                    name,
                    format!("expected ≥ 0, found min {}", hauv_model::fmt_num(r.min)),
                ));
            }
        }
        if self.controller_rates.len() > 16 {
            return Err(bad(
                "controller_rates",
                format!("at most 16 rates, found {}", self.controller_rates.len()),
            ));
        }
        for &r in &self.controller_rates {
            check(FieldError::check(
                // the closed range holds no NaN and no infinity
                (1.0..=1000.0).contains(&r),
                "controller_rates",
                "rates within [1, 1000] Hz",
                r,
            ))?;
        }
        if self.current_force.min < 0.0 || self.current_force.max > hauv_sim::MAX_CURRENT_FORCE {
            return Err(bad(
                "current_force",
                format!("expected within [0, {}] N", hauv_sim::MAX_CURRENT_FORCE),
            ));
        }
        // every mission a run can draw must be one `hauv simulate --mission` accepts
        crate::draw::check_corners(&self).map_err(|(field, why)| bad(&field, why))?;
        Ok(self)
    }
}
