//! References, fuzzy rules and PI loops on random inputs.

use hauv_control::{FuzzySettings, PiLoop, Reference, SigmoidLeg};
use proptest::prelude::*;

fn leg() -> impl Strategy<Value = (SigmoidLeg, [f64; 6])> {
    (
        prop::array::uniform6(-300.0f64..300.0),
        0.2f64..2.0,
        0.01f64..0.2,
    )
        .prop_map(|(to, v, w)| {
            let to = [to[0], to[1], to[2] / 10.0, 0.0, 0.0, to[5] / 300.0];
            (SigmoidLeg::between(&[0.0; 6], &to, 5.0, v, w), to)
        })
}

proptest! {
    #[test]
    fn reference_derivatives_are_analytic((l, _) in leg(), s in 0.0f64..1.0) {
        let r = Reference { start: [0.0; 6], legs: vec![l.clone()] };
        let t = 5.0 + s * (l.t_end() - 5.0);
        let h = 1e-3;
        let (p, m, c) = (r.at(t + h), r.at(t - h), r.at(t));
        // central differences err by h²/6·|f'''|: |σ'''| ≤ ρ³/8 and |σ''''| ≤ ρ⁴/4 times |Δ|,
        // plus roundoff eps·|η|/h
        let d1 = (p.eta - m.eta) / (2.0 * h) - c.eta_dot;
        let d2 = (p.eta_dot - m.eta_dot) / (2.0 * h) - c.eta_ddot;
        for i in 0..6 {
            let (rho, amp) = (l.rho[i], l.delta[i].abs());
            let round = 4.0 * f64::EPSILON * (amp + 1.0) / h;
            prop_assert!(d1[i].abs() <= h * h / 6.0 * rho.powi(3) / 8.0 * amp * 1.01 + round, "{i}: {}", d1[i]);
            prop_assert!(d2[i].abs() <= h * h / 6.0 * rho.powi(4) / 4.0 * amp * 1.01 + round * rho, "{i}: {}", d2[i]);
        }
    }

    #[test]
    fn legs_respect_the_speed_bound_and_arrive((l, to) in leg()) {
        let r = Reference { start: [0.0; 6], legs: vec![l.clone()] };
        let bound = l.rho[0] * l.delta[..3].iter().map(|d| d * d).sum::<f64>().sqrt() / 4.0;
        for k in 0..200 {
            let t = 5.0 + k as f64 * (l.t_end() - 5.0) / 199.0;
            let speed = r.at(t).eta_dot.fixed_rows::<3>(0).norm();
            prop_assert!(speed <= bound * (1.0 + 1e-12));
        }
        let end = r.at(l.t_end()).eta;
        for i in 0..6 {
            // within the sigmoid tail (0.25 %) of the target at t_end
            prop_assert!((end[i] - to[i]).abs() <= 0.0025 * to[i].abs() + 1e-12);
        }
    }

    #[test]
    fn fuzzy_weights_are_a_partition_of_unity(z in -1e3f64..1e3) {
        let f = FuzzySettings::default();
        let mut q = vec![0.0; f.rules()];
        f.q(z, &mut q);
        prop_assert!((q.iter().sum::<f64>() - 1.0).abs() < 1e-14);
        prop_assert!(q.iter().all(|x| *x >= 0.0 && x.is_finite()));
    }

    #[test]
    fn pi_output_is_clamped_and_does_not_wind_up(e in -100.0f64..100.0) {
        let mut pi = PiLoop::default();
        for _ in 0..1000 {
            pi.advance(e, 1.0, 0.1, 0.02, 0.05);
        }
        let (u, _) = pi.output(e, 1.0, 0.1, 0.02);
        prop_assert!(u.abs() <= 0.02);
        if e.abs() > 0.02 {
            // saturated by the proportional part from the first step: nothing is integrated
            prop_assert_eq!(pi.integral, 0.0);
        } else {
            // integration stops at most one step after the output reaches the limit
            let raw = e + 0.1 * pi.integral;
            prop_assert!(raw.abs() <= 0.02 + 0.1 * e.abs() * 0.05 + 1e-15, "{raw}");
        }
    }
}

/// `SigmoidLeg::between` by hand: Δ = to − from; one steepness 4v/|Δ_xyz| for the
/// translations (a straight path at peak speed v), 4w/|Δ_i| for each rotating DOF, the
/// slowest for a DOF that does not move; centred 6/ρ_min after the start and over 6/ρ_min
/// after the centre.
#[test]
fn leg_steepness_and_timing_follow_the_speed_bounds() {
    let from = [10.0, -5.0, 2.0, 0.1, 0.0, 1.0];
    let to = [13.0, -1.0, 2.0, -0.3, 0.0, 1.6];
    let (v, w) = (0.5, 0.1);
    let l = SigmoidLeg::between(&from, &to, 7.0, v, w);
    let want = [3.0, 4.0, 0.0, -0.4, 0.0, 0.6];
    for (i, (d, w)) in l.delta.iter().zip(want).enumerate() {
        assert!((d - w).abs() < 1e-15, "Δ{i} = {d}");
    }
    let rho_pos = 4.0 * v / 5.0; // |Δ_xyz| = 5
    let (rho_roll, rho_yaw) = (4.0 * w / 0.4, 4.0 * w / 0.6);
    let rho_min = rho_pos.min(rho_roll).min(rho_yaw);
    assert_eq!(rho_min, rho_pos);
    let want = [rho_pos, rho_pos, rho_pos, rho_roll, rho_min, rho_yaw];
    for (i, (r, w)) in l.rho.iter().zip(want).enumerate() {
        assert!((r - w).abs() < 1e-15, "ρ{i} = {r}");
    }
    assert!(
        (l.t_mid - (7.0 + 6.0 / rho_min)).abs() < 1e-12,
        "{}",
        l.t_mid
    );
    assert!((l.t_end() - (l.t_mid + 6.0 / rho_min)).abs() < 1e-12);
    // a dive along the path: |Δ_xyz| = |(2, 3, 6)| = 7 counts the depth change too
    // (√49 = 7 exactly, so 4v/7 is the same rounding)
    let l = SigmoidLeg::between(&[0.0; 6], &[2.0, 3.0, 6.0, 0.0, 0.0, 0.0], 0.0, v, w);
    assert_eq!(l.rho[..3], [4.0 * v / 7.0; 3]);
    // a pure rotation: the translations take the slowest rotation's steepness
    let l = SigmoidLeg::between(&from, &[10.0, -5.0, 2.0, 0.1, 0.0, 2.0], 0.0, v, w);
    assert_eq!(l.rho, [0.4; 6]);
    assert!((l.t_mid - 15.0).abs() < 1e-12 && (l.t_end() - 30.0).abs() < 1e-12);
    // nothing moves: a finite, unit steepness, centred at the start (a 6 s leg, as a
    // mission's hold-in-place phase has always lasted)
    let l = SigmoidLeg::between(&from, &from, 2.0, v, w);
    assert_eq!(l.rho, [1.0; 6]);
    assert_eq!((l.t_mid, l.t_end()), (2.0, 8.0));
}

#[test]
fn a_reference_ends_with_its_last_leg() {
    let a = SigmoidLeg::between(&[0.0; 6], &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0, 1.0, 0.1);
    let b = SigmoidLeg::between(
        &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        &[10.0, 0.0, 5.0, 0.0, 0.0, 0.0],
        a.t_end(),
        0.5,
        0.1,
    );
    assert!(b.t_end() > a.t_end() && a.t_end() > 1.0);
    let r = Reference {
        start: [0.0; 6],
        legs: vec![a.clone(), b.clone()],
    };
    assert_eq!(r.t_end(), b.t_end());
    // legs need not be given in time order for the end: the latest counts
    let r = Reference {
        start: [0.0; 6],
        legs: vec![b.clone(), a],
    };
    assert_eq!(r.t_end(), b.t_end());
    assert_eq!(
        Reference {
            start: [0.0; 6],
            legs: vec![]
        }
        .t_end(),
        0.0
    );
}

/// η̇_d and η̈_d of a reference are the time derivatives of η_d and η̇_d: central differences
/// over a whole leg moving in every DOF but pitch.
#[test]
fn reference_rates_are_the_time_derivatives_of_the_reference() {
    let leg = SigmoidLeg::between(&[0.0; 6], &[10.0, -4.0, 3.0, 0.2, 0.0, -0.5], 0.0, 0.5, 0.1);
    let r = Reference {
        start: [0.0; 6],
        legs: vec![leg.clone()],
    };
    // h = 1e-4 s: truncation h²|Δ_i|ρ_i³ max|σ'''|/6 ≤ 3.3e-10 (roll: Δ = 0.2 rad, ρ = 4w/Δ = 2,
    // max|σ'''| = 1/8), rounding ε|η|/h ≲ 2e-11
    let h = 1e-4;
    // and the leg is where its timing says: half way at t_mid, within TAIL of its ends at
    // t_start = 0 and t_end (σ(∓6) = TAIL)
    // σ(0) = 1/(1 + e⁰) = ½ exactly, so η(t_mid) = Δ/2 to one rounding (1e-15|Δ|); the tail
    // bounds allow 1e-12 relative for exp(∓6) and the leg's t_mid/ρ arithmetic
    let (start, mid, end) = (r.at(0.0), r.at(leg.t_mid), r.at(leg.t_end()));
    for i in [0, 1, 2, 3, 5] {
        let d = leg.delta[i];
        assert!(
            (mid.eta[i] - d / 2.0).abs() < 1e-15 * d.abs(),
            "η{i}(t_mid) = {}",
            mid.eta[i]
        );
        assert!(
            start.eta[i].abs() <= hauv_control::TAIL * d.abs() * (1.0 + 1e-12),
            "η{i}(0)"
        );
        assert!(
            (end.eta[i] - d).abs() <= hauv_control::TAIL * d.abs() * (1.0 + 1e-12),
            "η{i}(t_end)"
        );
    }
    for k in 0..=40 {
        let t = leg.t_end() * f64::from(k) / 40.0;
        let (before, at, after) = (r.at(t - h), r.at(t), r.at(t + h));
        let eta_dot = (after.eta - before.eta) / (2.0 * h);
        let eta_ddot = (after.eta_dot - before.eta_dot) / (2.0 * h);
        assert!(
            (eta_dot - at.eta_dot).amax() < 1e-8,
            "t = {t}: {:e}",
            (eta_dot - at.eta_dot).amax()
        );
        assert!(
            (eta_ddot - at.eta_ddot).amax() < 1e-8,
            "t = {t}: {:e}",
            (eta_ddot - at.eta_ddot).amax()
        );
    }
}
