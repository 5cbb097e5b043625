//! Early signs that a run is going wrong, flagged when they start rather than when the state
//! leaves the plausible range: sample-to-sample chatter of a velocity error, the signature of
//! a sampled loop whose pole has crossed (or nears) $-1$, and a lost heading.

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};

/// Consecutive controller samples whose $z_{2i}$ alternates in sign, at an amplitude of at
/// least [`CHATTER_AMPLITUDE`], before chatter is flagged: one second at 20 Hz. A stable
/// continuous loop sampled fast enough alternates for at most a few samples (its discrete
/// pole is then positive); a persistent alternation is a negative real pole of the sampled
/// loop, at or near $-1$.
pub const CHATTER_SAMPLES: usize = 20;
/// Smallest $|z_{2i}|$ counted as chatter \[m/s, rad/s\]: a millimetre (milliradian) per
/// second, far above the rounding of a settled run and far below a visible oscillation.
pub const CHATTER_AMPLITUDE: f64 = 1e-3;
/// A heading error $|\tilde\psi|$ above which the heading counts as lost \[rad\] (≈ 29°):
/// the built-in missions track yaw to a few milliradians.
pub const HEADING_LOSS: f64 = 0.5;

/// Something a run showed, with when it started.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind")]
pub enum Flag {
    /// $z_{2i}$ alternated in sign at every one of [`CHATTER_SAMPLES`] consecutive samples.
    Chatter {
        /// The sample at which the alternation had lasted [`CHATTER_SAMPLES`] samples \[s\].
        t: f64,
        /// The DOF, 0-based (surge … yaw).
        dof: usize,
    },
    /// $|\tilde\psi| > $ [`HEADING_LOSS`].
    HeadingLoss {
        /// First sample beyond it \[s\].
        t: f64,
        /// The heading error there \[rad\].
        error: f64,
    },
}

/// Watches every controller sample and keeps the first flag of each kind (the first DOF to
/// chatter; one heading loss).
///
/// # Example
/// ```
/// use hauv_sim::watch::{Flag, Watch, CHATTER_SAMPLES};
/// use nalgebra::Vector6;
/// let mut w = Watch::default();
/// for k in 0..=CHATTER_SAMPLES {
///     let s = if k % 2 == 0 { 0.01 } else { -0.01 }; // roll's z₂ flips every sample
///     w.observe(0.05 * k as f64, &Vector6::new(0.0, 0.0, 0.0, s, 0.0, 0.0), 0.0);
/// }
/// assert_eq!(w.flags, vec![Flag::Chatter { t: 0.05 * CHATTER_SAMPLES as f64, dof: 3 }]);
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Watch {
    /// The flags raised so far, in the order they were raised.
    pub flags: Vec<Flag>,
    last: Option<Vector6<f64>>,
    run: [usize; 6],
}

impl Watch {
    /// Takes one sample: its time, $z_2$ and the heading error $\tilde\psi$.
    pub fn observe(&mut self, t: f64, z2: &Vector6<f64>, heading_error: f64) {
        if let Some(prev) = self.last {
            for i in 0..6 {
                let flips = z2[i] * prev[i] < 0.0
                    && z2[i].abs() >= CHATTER_AMPLITUDE
                    && prev[i].abs() >= CHATTER_AMPLITUDE;
                self.run[i] = if flips { self.run[i] + 1 } else { 0 };
            }
            let chatter = self.flags.iter().any(|f| matches!(f, Flag::Chatter { .. }));
            if !chatter && let Some(dof) = (0..6).find(|&i| self.run[i] >= CHATTER_SAMPLES) {
                self.flags.push(Flag::Chatter { t, dof });
            }
        }
        self.last = Some(*z2);
        let lost = self
            .flags
            .iter()
            .any(|f| matches!(f, Flag::HeadingLoss { .. }));
        if !lost && heading_error.abs() > HEADING_LOSS {
            self.flags.push(Flag::HeadingLoss {
                t,
                error: heading_error,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn z(i: usize, v: f64) -> Vector6<f64> {
        let mut z = Vector6::zeros();
        z[i] = v;
        z
    }

    /// Alternation one sample short of the count, or below the amplitude, or broken once,
    /// raises nothing; the count reached raises one flag, kept once; the heading is lost
    /// strictly beyond 0.5 rad, in either direction, and flagged once.
    #[test]
    fn flags_are_raised_at_their_thresholds_once() {
        let alternate = |w: &mut Watch, i: usize, n: usize, a: f64, t0: f64| {
            for k in 0..n {
                let s = if k % 2 == 0 { a } else { -a };
                w.observe(t0 + k as f64, &z(i, s), 0.0);
            }
        };
        let mut w = Watch::default();
        alternate(&mut w, 1, CHATTER_SAMPLES, 0.1, 0.0); // 19 flips
        assert!(w.flags.is_empty());
        let mut w = Watch::default();
        alternate(
            &mut w,
            1,
            CHATTER_SAMPLES + 1,
            0.999 * CHATTER_AMPLITUDE,
            0.0,
        );
        assert!(w.flags.is_empty(), "below the amplitude");
        let mut w = Watch::default();
        alternate(&mut w, 2, 10, 0.1, 0.0);
        w.observe(10.0, &z(2, 0.1), 0.0); // after k = 9's −0.1: a flip, the tenth
        w.observe(11.0, &z(2, 0.1), 0.0); // no flip: the count restarts
        alternate(&mut w, 2, CHATTER_SAMPLES, 0.1, 12.0);
        assert!(w.flags.is_empty(), "{:?}", w.flags);
        let mut w = Watch::default();
        alternate(&mut w, 5, CHATTER_SAMPLES + 1, CHATTER_AMPLITUDE, 0.0);
        let flag = Flag::Chatter {
            t: CHATTER_SAMPLES as f64,
            dof: 5,
        };
        assert_eq!(w.flags, vec![flag]);
        alternate(&mut w, 0, 3 * CHATTER_SAMPLES, 0.5, 100.0);
        assert_eq!(w.flags, vec![flag], "the first chatter is kept, once");
        let mut w = Watch::default();
        w.observe(0.0, &Vector6::zeros(), HEADING_LOSS);
        assert!(w.flags.is_empty());
        w.observe(1.0, &Vector6::zeros(), -0.6);
        w.observe(2.0, &Vector6::zeros(), 0.9);
        assert_eq!(
            w.flags,
            vec![Flag::HeadingLoss {
                t: 1.0,
                error: -0.6
            }]
        );
    }
}
