//! Resource limits of a run: simulated time, plant steps and log rows, each checked before the
//! run starts so that a mission that would run for hours or fill the memory is an error that
//! names the field responsible, not a process that has to be killed.

use crate::mission::Mission;
use crate::mission::MissionError;
use serde::Serialize;

/// The bounds a mission must fit in. [`Limits::default`] is what `hauv simulate` uses unless
/// overridden with `--max-sim-time`, `--max-steps`, `--max-log-rows`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[non_exhaustive]
pub struct Limits {
    /// Longest simulated time \[s\]: 24 h, fifty times the built-in mission.
    pub max_sim_time: f64,
    /// Most plant integration steps: 2·10⁷, about 30 s of computing at ≈ 1.5 µs a step.
    pub max_steps: f64,
    /// Most logged samples: 2·10⁵ rows, about 150 MB of time series in memory.
    pub max_log_rows: f64,
}

impl Default for Limits {
    fn default() -> Self {
        Limits {
            max_sim_time: 86_400.0,
            max_steps: 2.0e7,
            max_log_rows: 2.0e5,
        }
    }
}

impl Limits {
    /// Limits with the given bounds (each must be positive; checked by [`Limits::validated`]).
    ///
    /// # Example
    /// ```
    /// let l = hauv_sim::Limits::new(3600.0, 1e6, 1e5);
    /// assert!(l.validated().is_ok());
    /// ```
    pub fn new(max_sim_time: f64, max_steps: f64, max_log_rows: f64) -> Self {
        Limits {
            max_sim_time,
            max_steps,
            max_log_rows,
        }
    }

    /// Checks that every bound is a positive finite number.
    ///
    /// # Example
    /// ```
    /// let e = hauv_sim::Limits::new(0.0, 1e6, 1e5).validated().unwrap_err();
    /// assert!(e.starts_with("--max-sim-time"));
    /// ```
    pub fn validated(self) -> Result<Self, String> {
        for (name, v) in [
            ("--max-sim-time", self.max_sim_time),
            ("--max-steps", self.max_steps),
            ("--max-log-rows", self.max_log_rows),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(format!("{name}: expected a positive number, found {v}"));
            }
        }
        Ok(self)
    }

    /// Checks a mission against the limits. The error names the field that makes the mission
    /// too long (the phase whose move or hold dominates, or `sim.dt` / `sim.log_every`).
    ///
    /// # Example
    /// ```
    /// use hauv_sim::{Limits, Mission};
    /// let m = Mission::sampling();
    /// assert!(Limits::default().check(&m, "built-in").is_ok());
    /// let e = Limits::new(100.0, 2e7, 2e5).check(&m, "built-in").unwrap_err();
    /// assert!(e.field().is_some(), "{e}"); // names what makes the mission too long
    /// ```
    pub fn check(&self, mission: &Mission, src: &str) -> Result<(), MissionError> {
        let bad = |field: String, reason: String| MissionError::Invalid {
            source_name: src.to_string(),
            field,
            reason,
        };
        let (_, windows) = mission.reference();
        let total = mission.duration();
        if total.is_nan() || total > self.max_sim_time {
            // the longest part: a phase's move (to, v_max, w_max) or its hold, or the tail
            let mut worst = ("sim.tail".to_string(), mission.sim.tail);
            for (i, w) in windows.iter().enumerate() {
                if w.arrive - w.start > worst.1 {
                    worst = (format!("phases[{i}]"), w.arrive - w.start);
                }
                if w.end - w.arrive > worst.1 {
                    worst = (format!("phases[{i}].hold"), w.end - w.arrive);
                }
            }
            let what = if worst.0.ends_with(".hold") || worst.0 == "sim.tail" {
                format!("{:.4e} s", worst.1)
            } else {
                format!(
                    "a move of {:.4e} s (its distance, turn, v_max and w_max set the sigmoid's length)",
                    worst.1
                )
            };
            return Err(bad(
                worst.0,
                format!(
                    "the mission lasts {total:.4e} s, more than the limit of {} s ({what}); raise it with --max-sim-time if this is meant",
                    self.max_sim_time
                ),
            ));
        }
        // RK4 takes a known number of steps; the adaptive integrator's are counted as it runs
        let steps = total / mission.sim.dt;
        if mission.sim.integrator == crate::mission::Integrator::Rk4 && steps > self.max_steps {
            return Err(bad(
                "sim.dt".into(),
                format!(
                    "{} s over {total:.0} s is {steps:.3e} plant steps, more than the limit of {:e}; raise it with --max-steps if this is meant",
                    hauv_model::fmt_num(mission.sim.dt),
                    self.max_steps
                ),
            ));
        }
        let rows = total / mission.sim.log_every.max(mission.controller.sample_time);
        if rows > self.max_log_rows {
            return Err(bad(
                "sim.log_every".into(),
                format!(
                    "{} s over {total:.0} s is {rows:.3e} logged samples, more than the limit of {:e}; raise it with --max-log-rows if this is meant",
                    hauv_model::fmt_num(mission.sim.log_every),
                    self.max_log_rows
                ),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::Limits;
    use crate::mission::{Integrator, Mission};

    /// The field a check names, or `None` when the mission fits.
    fn field(l: Limits, m: &Mission) -> Option<String> {
        l.check(m, "test")
            .err()
            .map(|e| e.field().unwrap().to_string())
    }

    // one part in 10¹² below an exact bound: beyond rounding of the quotient it is compared
    // with, so `>` turned into `>=` or `==` is seen
    const UNDER: f64 = 1.0 - 1e-12;

    #[test]
    fn each_bound_must_be_a_positive_finite_number() {
        assert_eq!(Limits::default().validated(), Ok(Limits::default()));
        let tiny = Limits::new(1e-300, 1e-300, 1e-300);
        assert_eq!(tiny.validated(), Ok(tiny));
        for (k, flag) in ["--max-sim-time", "--max-steps", "--max-log-rows"]
            .iter()
            .enumerate()
        {
            for bad in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                let mut v = [1.0; 3];
                v[k] = bad;
                let e = Limits::new(v[0], v[1], v[2]).validated().unwrap_err();
                assert!(e.starts_with(flag), "{bad}: {e}");
            }
        }
    }

    /// The field and the message of a mission refused for its length.
    fn too_long(m: &Mission, limit: f64) -> (String, String) {
        let e = Limits::new(limit, 1e12, 1e12).check(m, "test").unwrap_err();
        (e.field().unwrap().to_string(), e.to_string())
    }

    #[test]
    fn the_simulated_time_is_bounded_and_the_longest_part_named() {
        let m = Mission::sampling();
        let d = m.duration();
        let w = m.reference().1;
        let moves: Vec<f64> = w.iter().map(|w| w.arrive - w.start).collect();
        assert_eq!(
            field(Limits::new(d, 1e12, 1e12), &m),
            None,
            "exactly the limit"
        );
        // the built-in mission's longest part is the 361 m transit at ≤ 1 m/s, a move
        let (f, msg) = too_long(&m, d * UNDER);
        assert_eq!(f, "phases[0]");
        assert!(
            msg.contains(&format!("a move of {:.4e} s", moves[0])),
            "{msg}"
        );
        // a slow last phase: its move is named with its own length (not its end time)
        let mut slow = m.clone();
        slow.phases[2].v_max = 0.005;
        let (f, msg) = too_long(&slow, 3600.0);
        let l2 = slow.reference().1[2].arrive - slow.reference().1[2].start;
        assert!(l2 > moves[0] && w[2].start > 0.0);
        assert_eq!(f, "phases[2]");
        assert!(msg.contains(&format!("a move of {l2:.4e} s")), "{msg}");
        // a long hold, named with its own length, after a phase that starts late
        let mut long_hold = m.clone();
        long_hold.phases[1].hold = 5000.0;
        let (f, msg) = too_long(&long_hold, 3600.0);
        assert_eq!(f, "phases[1].hold");
        assert!(
            msg.contains("(5.0000e3 s)") && !msg.contains("a move"),
            "{msg}"
        );
        let mut long_tail = m.clone();
        long_tail.sim.tail = 5000.0;
        let (f, msg) = too_long(&long_tail, 3600.0);
        assert_eq!(f, "sim.tail");
        assert!(
            msg.contains("(5.0000e3 s)") && !msg.contains("a move"),
            "{msg}"
        );
        // a part must be strictly longer to be named: ties keep the part listed first (the
        // tail, then each phase's move, then its hold)
        let mut tie = m.clone();
        tie.sim.tail = moves[0];
        assert_eq!(too_long(&tie, 100.0).0, "sim.tail");
        let mut tie = m.clone();
        tie.phases[0].hold = moves[0];
        assert_eq!(too_long(&tie, 100.0).0, "phases[0]");
    }

    #[test]
    fn fixed_steps_and_log_rows_are_bounded_by_their_own_fields() {
        let mut m = Mission::sampling();
        let d = m.duration();
        let ts = m.controller.sample_time;
        let steps = d / m.sim.dt;
        let rows = d / m.sim.log_every;
        let l = |s: f64, r: f64| Limits::new(1e9, s, r);
        assert_eq!(field(l(steps, rows), &m), None, "exactly at both limits");
        assert_eq!(field(l(steps * UNDER, rows), &m).as_deref(), Some("sim.dt"));
        assert_eq!(
            field(l(steps, rows * UNDER), &m).as_deref(),
            Some("sim.log_every")
        );
        // the adaptive integrator's steps are counted as it runs, not here
        m.sim.integrator = Integrator::Dopri;
        assert_eq!(field(l(1.0, rows), &m), None);
        // a log interval below the sample time logs once a sample
        m.sim.log_every = ts / 10.0;
        assert_eq!(field(l(1.0, d / ts), &m), None);
        assert_eq!(
            field(l(1.0, d / ts * UNDER), &m).as_deref(),
            Some("sim.log_every")
        );
    }
}
