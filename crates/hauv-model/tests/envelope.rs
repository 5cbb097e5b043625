//! The real vehicle's envelope in level flight: where the coupled heave–pitch mode of the
//! linearised plant (the jets, ballast and battery as inputs, open loop) loses stability, and
//! the ascent the ballast alone holds.

use hauv_model::{
    Plant, ValidParams, broadside_ascent_limit, heave_pitch_boundary, heave_pitch_growth,
};

/// Sweeping `linearize` over trim speeds locates the sign change of the heave–pitch mode's
/// real part: stable at 0.5 m/s (the oscillation the metacentric height gives), unstable in an
/// oscillation at 1 m/s (λ ≈ 0.25 ± 0.11i). Bisection to 5 mm/s puts the boundary at
/// 0.651 m/s — above the 0.45 m/s where the Munk moment alone beats W·BG with the flight path
/// frozen, because free heave relieves the angle of attack. A coarse sweep at 0.05 m/s steps,
/// independent of the bisection, brackets the same crossing.
#[test]
fn the_coupled_heave_pitch_mode_loses_stability_near_0_65_m_s() {
    let plant = Plant::new(ValidParams::folaga());
    assert!(heave_pitch_growth(&plant, 0.5).unwrap() < 0.0);
    let at1 = heave_pitch_growth(&plant, 1.0).unwrap();
    assert!(at1 > 0.2 && at1 < 0.3, "Re λ at 1 m/s = {at1}");
    let u = heave_pitch_boundary(&plant, 0.3, 1.0, 0.005).unwrap();
    println!("heave–pitch mode unstable above {u:.3} m/s");
    assert!((0.6..0.7).contains(&u), "boundary at {u} m/s");
    let grid: Vec<f64> = (6..=20).map(|k| 0.05 * k as f64).collect();
    let first_unstable = grid
        .iter()
        .find(|v| heave_pitch_growth(&plant, **v).unwrap() >= 0.0)
        .unwrap();
    assert!(
        u <= *first_unstable && u > first_unstable - 0.05 - 0.005,
        "{u} vs the sweep's first unstable speed {first_unstable}"
    );
    // a bracket with no sign change is an error, not a number
    assert!(heave_pitch_boundary(&plant, 0.3, 0.5, 0.005).is_err());
    assert!(heave_pitch_boundary(&plant, 0.7, 1.0, 0.005).is_err());
    assert!(heave_pitch_boundary(&plant, 1.0, 0.5, 0.005).is_err());
    // a bracket or tolerance that is not one is refused before any trim, naming what it expected
    for (lo, hi, tol) in [
        (f64::NAN, 1.0, 0.005),
        (0.3, f64::INFINITY, 0.005),
        (-0.1, 1.0, 0.005),
        (0.5, 0.5, 0.005),
        (0.3, 1.0, 0.0),
        (0.3, 1.0, -1.0),
        (0.3, 1.0, f64::NAN),
    ] {
        let e = heave_pitch_boundary(&plant, lo, hi, tol).unwrap_err();
        assert!(
            e.starts_with("expected 0 ≤ lo < hi and tol > 0"),
            "({lo}, {hi}, {tol}): {e}"
        );
    }
}

/// The broadside ascent the ballast holds: the lift of an emptied tank from neutral,
/// g·ε_b,0 = 4.9 N, against the heave drag — by the closed form and by bisection on the drag
/// curve, independently.
#[test]
fn a_broadside_ascent_holds_about_0_12_m_s() {
    let p = ValidParams::folaga();
    let w = broadside_ascent_limit(&p).unwrap();
    let lift = p.g * p.eps_b_neutral();
    let drag = |w: f64| p.d_l[2] * w + p.d_q[2] * w * w;
    let (mut a, mut b) = (0.0, 10.0);
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if drag(m) < lift { a = m } else { b = m }
    }
    assert!((w - a).abs() < 1e-9, "{w} vs {a}");
    assert!(w > 0.1 && w < 0.15, "{w}");
    println!("broadside ascent limit {w:.3} m/s");
    let mut q = (*p).clone();
    q.d_l[2] = 0.0;
    q.d_q[2] = 0.0;
    assert_eq!(
        broadside_ascent_limit(&q),
        None,
        "no heave drag: no finite limit"
    );
    // linear drag alone: the lift over d_l, not the quadratic formula's 0/0
    let mut lin = (*p).clone();
    lin.d_q[2] = 0.0;
    let w_lin = broadside_ascent_limit(&lin).unwrap();
    assert!((w_lin - lift / p.d_l[2]).abs() < 1e-12 * w_lin, "{w_lin}");
    // quadratic drag alone: √(lift / d_q)
    let mut quad = (*p).clone();
    quad.d_l[2] = 0.0;
    let w_quad = broadside_ascent_limit(&quad).unwrap();
    assert!(
        (w_quad - (lift / p.d_q[2]).sqrt()).abs() < 1e-12 * w_quad,
        "{w_quad}"
    );
}

/// The bisection stops at the first bracket no wider than `tol` and returns its midpoint:
/// brackets halve from [lo, hi], so that bracket is the dyadic cell of width
/// (hi − lo)/2ᵏ ≤ tol (the first such k) holding the boundary — located here once to 10⁻¹⁰ —
/// and the answer is that cell's midpoint (to 10⁻¹², a few roundings of the halving). The
/// growth changes sign across the returned cell, checked at its ends. Brackets whose first
/// midpoint is far from the boundary, and a boundary at least 10⁻⁶ from every expected
/// midpoint (so a bisection that went on, or one that stopped early, is seen).
#[test]
fn the_bisection_stops_at_the_first_bracket_within_tol() {
    let plant = Plant::new(ValidParams::folaga());
    let exact = heave_pitch_boundary(&plant, 0.3, 1.0, 1e-10).unwrap();
    for (lo, hi, tol) in [(0.3, 1.0, 0.005), (0.45, 1.0, 0.02), (0.5, 0.9, 0.001)] {
        let mut w = hi - lo;
        while w > tol {
            w /= 2.0;
        }
        let j = ((exact - lo) / w).floor();
        let expected = lo + (j + 0.5) * w;
        assert!(
            (expected - exact).abs() > 1e-6,
            "the case does not discriminate"
        );
        let u = heave_pitch_boundary(&plant, lo, hi, tol).unwrap();
        assert!(
            (u - expected).abs() <= 1e-12,
            "[{lo}, {hi}] to {tol}: {u}, expected the cell midpoint {expected}"
        );
        assert!(heave_pitch_growth(&plant, u - w / 2.0).unwrap() < 0.0);
        assert!(heave_pitch_growth(&plant, u + w / 2.0).unwrap() >= 0.0);
    }
}
