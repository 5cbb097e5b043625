//! Hydrostatics: neutral trim at the designed ballast, and the signs of ballast and battery
//! steps.

use hauv_model::{Epsilon, Plant, PlantInput, PlantState, VehicleParams, restoring_forces};
use nalgebra::{Vector3, Vector6};

fn neutral(p: &VehicleParams) -> Epsilon<f64> {
    Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral())
}

#[test]
fn neutral_buoyancy_at_the_designed_ballast_level() {
    let p = VehicleParams::folaga();
    // designed: tank half full
    assert!((p.eps_b_neutral() - 0.5 * p.eps_b_max).abs() < 1e-12);
    let g = restoring_forces(&p, &Vector6::zeros(), &neutral(&p));
    // W and B are ~304 N: their difference cancels to a few eps × 304 N
    assert!(g.amax() < 1e-12 * p.rho * p.g * p.volume, "{g}");
    // the trimmed, resting vehicle is an equilibrium of the complete plant
    let dx = Plant::new(p.clone().validated("test").unwrap())
        .derivative(&PlantState::at_rest(&p), &PlantInput::default())
        .unwrap();
    assert!(dx.nu_dot.amax() < 1e-12, "{}", dx.nu_dot);
}

#[test]
fn more_ballast_sinks_and_pitches_nose_down() {
    let p = VehicleParams::folaga();
    let mut eps = neutral(&p);
    eps.b += 0.2;
    // force *on* the vehicle is −g (g sits on the left of Eq. 6)
    let f = -restoring_forces(&p, &Vector6::zeros(), &eps);
    assert!(
        (f[2] - 0.2 * p.g).abs() < 1e-10,
        "heave force {} (z down)",
        f[2]
    );
    // tank is forward (r_b.x > 0): the moment is nose-down, i.e. negative pitch
    assert!(p.r_b[0] > 0.0 && f[4] < 0.0, "pitch moment {}", f[4]);
    assert!(f[3].abs() < 1e-12 && f[5].abs() < 1e-12);
}

#[test]
fn battery_forward_pitches_nose_down_without_heave() {
    let p = VehicleParams::folaga();
    let mut eps = neutral(&p);
    eps.p.x += 0.03;
    let f = -restoring_forces(&p, &Vector6::zeros(), &eps);
    assert!(f[2].abs() < 1e-10, "moving the battery changes no weight");
    let expected = -p.m_p * 0.03 * p.g; // −Δx_g · W
    assert!((f[4] - expected).abs() < 1e-10, "{} vs {expected}", f[4]);
}

#[test]
fn pitched_vehicle_is_righted_by_the_low_cog() {
    let p = VehicleParams::folaga();
    for theta in [0.3f64, -0.3] {
        let eta = Vector6::new(0.0, 0.0, 10.0, 0.0, theta, 0.0);
        let f = -restoring_forces(&p, &eta, &neutral(&p));
        assert!(
            f[4] * theta < 0.0,
            "θ = {theta}: moment {} must oppose it",
            f[4]
        );
        // magnitude W·BG·sin θ
        let expected = -(p.m_s + p.eps_b_neutral()) * p.g * 0.02 * theta.sin();
        assert!((f[4] - expected).abs() < 1e-10);
    }
}
