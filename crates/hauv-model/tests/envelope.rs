//! The real vehicle's envelope in level flight: where the coupled heave–pitch mode of the
//! linearised plant (the jets, ballast and battery as inputs, open loop) loses stability.

use hauv_model::{Actuation, Plant, TrimSpec, ValidParams, linearize, modes, trim};

/// The largest real part among the oscillatory modes dominated by heave and pitch (z, w, θ,
/// q) of level flight at `u` m/s.
fn heave_pitch_growth(plant: &Plant, u: f64) -> f64 {
    let t = trim(plant, &TrimSpec::level(u), Actuation::Real).expect("level trim");
    let lin = linearize(plant, &t.state, &t.input, Actuation::Real).expect("linearisation");
    let m = modes(&lin).expect("modes");
    m.modes
        .iter()
        .filter(|md| md.im.abs() > 1e-6)
        .filter(|md| {
            md.dominant
                .iter()
                .any(|d| ["z", "w", "theta", "q"].contains(d))
        })
        .map(|md| md.re)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Sweeping `linearize` over trim speeds locates the sign change of the heave–pitch mode's
/// real part: stable at 0.5 m/s (the oscillation the metacentric height gives), unstable in an
/// oscillation at 1 m/s (λ ≈ 0.25 ± 0.11i). Bisection to 5 mm/s puts the boundary at
/// ≈ 0.65 m/s — above the 0.45 m/s where the Munk moment alone beats W·BG with the flight path
/// frozen, because free heave relieves the angle of attack.
#[test]
fn the_coupled_heave_pitch_mode_loses_stability_near_0_65_m_s() {
    let plant = Plant::new(ValidParams::folaga());
    assert!(heave_pitch_growth(&plant, 0.5) < 0.0);
    let at1 = heave_pitch_growth(&plant, 1.0);
    assert!(at1 > 0.2 && at1 < 0.3, "Re λ at 1 m/s = {at1}");
    let (mut lo, mut hi) = (0.5, 1.0);
    while hi - lo > 0.005 {
        let mid = 0.5 * (lo + hi);
        if heave_pitch_growth(&plant, mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let u = 0.5 * (lo + hi);
    println!("heave–pitch mode unstable above {u:.3} m/s");
    assert!((0.6..0.7).contains(&u), "boundary at {u} m/s");
}
