//! The rule behind [`Allocation::shortfall`](crate::Allocation::shortfall): which part of a
//! demand the actuators cannot deliver, per DOF, for the controller's anti-windup.
//!
//! Kept apart from the QP so that the rule is a function of numbers, tested on its boundaries
//! (a rate exactly [`CLAMP_FLAG`] from its bound, an unmet force exactly 1 % of the reach, a
//! coefficient exactly [`SERVICE_THRESHOLD`] of its row's largest).

use crate::CLAMP_FLAG;
use hauv_model::SERVICE_THRESHOLD;

/// Fraction of the jets' reach in a fast DOF below which an unmet force is not a shortfall:
/// the thrust penalty leaves ≈ 10⁻³ of a demand unmet by design, and a slew-limited sample
/// leaves a little more.
pub const FAST_SHORT_FRACTION: f64 = 0.01;

/// One ε-rate as a slow DOF sees it: its coefficient in the DOF's row of the QP's matrix
/// (the planned force per unit of the scaled rate), the rate chosen, and its box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rate {
    /// $A_{ik}$: the planned force in the DOF per unit of the scaled rate.
    pub a: f64,
    /// The scaled rate the QP chose.
    pub x: f64,
    /// Lower bound of its box (rate limit, or tank or travel at the horizon).
    pub lo: f64,
    /// Upper bound of its box.
    pub hi: f64,
}

/// Shortfall in a DOF the jets serve: the unmet part $\tau_{d,i} - (Bu)_i$ when it exceeds
/// [`FAST_SHORT_FRACTION`] of the jets' reach there, else 0.
pub(crate) fn fast(unmet: f64, jet_reach: f64) -> f64 {
    if unmet.abs() > FAST_SHORT_FRACTION * jet_reach {
        unmet
    } else {
        0.0
    }
}

/// Shortfall in a DOF only the ε-rates serve: the gap $\tau_{ref,i} - (Bu - GHr)_i$ when no
/// rate with a say in the DOF (|a| above [`SERVICE_THRESHOLD`] of the row's largest) can
/// still move the way the gap needs — each is within [`CLAMP_FLAG`] of the bound on that
/// side — else 0. A rate inside its box is the loop's lag, not a shortfall.
pub(crate) fn slow(gap: f64, rates: &[Rate]) -> f64 {
    let row = rates.iter().map(|r| r.a.abs()).fold(0.0, f64::max);
    let free = rates.iter().any(|r| {
        if r.a.abs() <= SERVICE_THRESHOLD * row {
            return false;
        }
        // a rate raises the DOF's force when a > 0: the gap needs it to rise if gap·a > 0
        if gap * r.a > 0.0 {
            r.x < r.hi - CLAMP_FLAG
        } else {
            r.x > r.lo + CLAMP_FLAG
        }
    });
    if free { 0.0 } else { gap }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rate(a: f64, x: f64) -> Rate {
        Rate {
            a,
            x,
            lo: -1.0,
            hi: 1.0,
        }
    }

    #[test]
    fn fast_counts_only_beyond_one_percent_of_the_reach() {
        let reach = 20.0;
        let edge = FAST_SHORT_FRACTION * reach;
        assert_eq!(fast(edge, reach), 0.0, "exactly 1 % is not short");
        assert_eq!(fast(-edge, reach), 0.0);
        let above = edge * (1.0 + 1e-12);
        assert_eq!(fast(above, reach), above);
        assert_eq!(fast(-above, reach), -above);
        assert_eq!(fast(0.15, reach), 0.0);
    }

    /// The rate must move up when gap and a have one sign, down when they differ; it is
    /// pinned when within CLAMP_FLAG of that bound, exactly CLAMP_FLAG included.
    #[test]
    fn slow_is_short_only_when_the_needed_side_is_pinned() {
        let pinned_hi = 1.0 - CLAMP_FLAG;
        let pinned_lo = -1.0 + CLAMP_FLAG;
        let inside_hi = 1.0 - 2.0 * CLAMP_FLAG;
        let inside_lo = -1.0 + 2.0 * CLAMP_FLAG;
        for (gap, a) in [(0.3, 0.5), (-0.3, -0.5), (3.0, 0.5), (-3.0, -0.5)] {
            // gap and a agree: the rate must rise
            assert_eq!(slow(gap, &[rate(a, pinned_hi)]), gap, "{gap} {a}");
            assert_eq!(slow(gap, &[rate(a, 1.0)]), gap);
            assert_eq!(slow(gap, &[rate(a, inside_hi)]), 0.0);
            assert_eq!(
                slow(gap, &[rate(a, pinned_lo)]),
                0.0,
                "the low side is not needed"
            );
        }
        for (gap, a) in [(0.3, -0.5), (-0.3, 0.5), (3.0, -0.5), (-3.0, 0.5)] {
            // they differ: the rate must fall
            assert_eq!(slow(gap, &[rate(a, pinned_lo)]), gap, "{gap} {a}");
            assert_eq!(slow(gap, &[rate(a, -1.0)]), gap);
            assert_eq!(slow(gap, &[rate(a, inside_lo)]), 0.0);
            assert_eq!(
                slow(gap, &[rate(a, pinned_hi)]),
                0.0,
                "the high side is not needed"
            );
        }
    }

    /// Bounds away from ±1: the margin is subtracted from the bound, not a ratio of it.
    #[test]
    fn slow_margin_is_absolute() {
        let r = Rate {
            a: 1.0,
            x: 0.5,
            lo: -0.25,
            hi: 0.5,
        };
        assert_eq!(slow(1.0, &[r]), 1.0, "at its upper bound");
        assert_eq!(slow(-1.0, &[r]), 0.0, "0.75 above its lower bound");
        let low = Rate { x: -0.25, ..r };
        assert_eq!(slow(-1.0, &[low]), -1.0, "at its lower bound");
        assert_eq!(slow(1.0, &[low]), 0.0);
    }

    /// A rate with no say (|a| at most 1e-9 of the row's largest) cannot free a DOF; one
    /// just above can. Rows whose largest is above and below 1 (the threshold is relative).
    #[test]
    fn a_rate_without_a_say_does_not_free_the_dof() {
        for big in [1e3, 1e-3] {
            let edge = SERVICE_THRESHOLD * big;
            let pinned = rate(big, 1.0);
            for (tiny, frees) in [(edge, false), (edge * (1.0 + 1e-9), true), (0.0, false)] {
                let r = [pinned, rate(tiny, 0.0)];
                let want = if frees { 0.0 } else { 1.0 };
                assert_eq!(slow(1.0, &r), want, "big {big} tiny {tiny}");
                let r = [rate(tiny, 0.0), pinned];
                assert_eq!(slow(1.0, &r), want, "order does not matter");
            }
        }
    }

    #[test]
    fn one_free_rate_is_enough_and_no_rate_is_short() {
        let r = [rate(1.0, 1.0), rate(-2.0, 0.0)];
        assert_eq!(
            slow(0.7, &r),
            0.0,
            "the second can still fall, raising the force"
        );
        let r = [rate(1.0, 1.0), rate(-2.0, -1.0)];
        assert_eq!(slow(0.7, &r), 0.7, "both pinned on the side the gap needs");
        assert_eq!(slow(0.7, &[]), 0.7, "nothing serves it");
        assert_eq!(slow(0.0, &r), 0.0, "no gap, no shortfall");
    }
}
