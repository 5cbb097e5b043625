//! The actuation set: which DOF the jets, the ballast and the battery serve, and the restoring
//! gradient G that the slow ones act through, checked against the physics.

mod common;

use hauv_model::{
    Epsilon, JetPump, Service, VehicleParams, configuration_matrix, dof_services, restoring_forces,
    restoring_gradient,
};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// G (dual numbers) against central differences of `restoring_forces` itself, at random
    /// attitudes, battery positions and ballast, for random valid vehicles: every entry, not one.
    /// Step h = 10⁻⁵ (m, kg): the truncation error h²/6·|g'''| is below 10⁻⁹ N for forces that
    /// are affine in ε_b and quadratic at most in x_p (mass-weighted COG); rounding
    /// ε·|g|/h ≈ 10⁻¹⁶·300/10⁻⁵ ≈ 3·10⁻⁹ — hence 10⁻⁷ relative to the column's size.
    #[test]
    fn g_is_the_derivative_of_the_restoring_force(
        p in common::params(),
        att in prop::array::uniform3(-1.2f64..1.2),
        sx in 0.0f64..1.0,
        sb in 0.0f64..1.0,
    ) {
        let eta = Vector6::new(3.0, -2.0, 7.0, att[0], att[1], att[2]);
        let (lo, hi) = p.eps_p_x_range();
        let mut pos: Vector3<f64> = p.eps_p_mid.into();
        pos.x = lo + sx * (hi - lo);
        let eps = Epsilon::new(pos, sb * p.eps_b_max);
        let g = restoring_gradient(&p, &eta, &eps);
        let h = 1e-5;
        for k in 0..2 {
            let shift = |d: f64| {
                let mut e = eps;
                if k == 0 { e.p.x += d } else { e.b += d }
                restoring_forces(&*p, &eta, &e)
            };
            let fd = (shift(h) - shift(-h)) / (2.0 * h);
            let scale = fd.amax().max(g.column(k).amax()).max(1.0);
            for i in 0..6 {
                prop_assert!((g[(i, k)] - fd[i]).abs() <= 1e-7 * scale,
                    "G[{i},{k}] = {} vs {} by differences", g[(i, k)], fd[i]);
            }
        }
    }
}

/// The Fòlaga follows the paper's text: jets along surge and sway (stern, two lateral
/// tunnels), so heave and pitch are served only by the ballast and battery, and roll by nothing.
#[test]
fn the_folaga_has_jets_in_surge_sway_yaw_and_eps_in_heave_pitch() {
    use Service::*;
    let p = VehicleParams::folaga();
    assert_eq!(dof_services(&p), [Fast, Fast, Slow, Passive, Slow, Fast]);
}

/// A vehicle with vertical jets is one parameter file away: two vertical tunnels fore and aft
/// give rows in heave and pitch of B, and those DOF become fast (roll stays passive).
#[test]
fn a_parameter_file_with_vertical_jets_serves_heave_and_pitch_fast() {
    use Service::*;
    let mut p = VehicleParams::folaga();
    let vertical = |name: &str, x: f64| JetPump {
        name: name.into(),
        position: [x, 0.0, 0.0],
        direction: [0.0, 0.0, 1.0],
        thrust_min: -4.0,
        thrust_max: 4.0,
        slew_rate: 10.0,
    };
    p.jets[1] = vertical("fore", 0.7);
    p.jets[2] = vertical("aft", -0.7);
    // through a parameter file, as a user would write it
    let text = serde_json::to_string(&p).unwrap();
    let q = VehicleParams::from_json_str(&text, "vertical-jets.json").unwrap();
    let b = configuration_matrix(&q.jets);
    assert!(b.row(2).amax() > 0.0 && b.row(4).amax() > 0.0, "{b}");
    assert_eq!(b.row(1).amax(), 0.0);
    // sway and yaw lose their jets: the ε-subsystem does not reach them either
    assert_eq!(
        dof_services(&q),
        [Fast, Passive, Fast, Passive, Fast, Passive]
    );
}

/// A jet mounted off the centreline rolls the hull: its roll row becomes non-zero and roll
/// is no longer passive — the classification reads B, not a list typed per vehicle.
#[test]
fn an_offset_jet_makes_roll_actuated() {
    let mut p = VehicleParams::folaga();
    p.jets[1].position = [0.7, 0.0, 0.05];
    assert_eq!(dof_services(&p)[3], Service::Fast);
}

/// The generalised-force limits the `paper` mode reports saturation against are the jets'
/// reach, DOF by DOF (forward thrust in surge): yaw is 2 × 4 N × 0.7 m = 5.6 N·m, not 4.
#[test]
fn tau_max_is_the_reach_of_the_jets() {
    let p = VehicleParams::folaga();
    let b = configuration_matrix(&p.jets);
    for i in 0..6 {
        let reach: f64 = (0..hauv_model::N_JETS)
            .map(|j| (b[(i, j)] * p.jets[j].thrust_max).abs())
            .sum();
        assert!(
            (p.tau_max[i] - reach).abs() < 1e-12,
            "τ_max[{i}] = {} vs the jets' {reach}",
            p.tau_max[i]
        );
    }
}

/// The threshold is relative, 10⁻⁹ of the largest reach of each kind: a lateral jet tilted
/// by 10⁻⁸ out of its plane (4·10⁻⁸ N of heave against 2·10⁻⁸ N) makes heave fast, one tilted
/// by 10⁻⁹ (4·10⁻⁹ N) does not; a ballast tank 4 nm off the centre line (7.8·10⁻¹⁰ N·m/s of roll
/// against 2.0·10⁻¹⁰) makes roll slow, one 0.25 nm off does not. Rounding-level reach is no
/// actuator; anything above it is classed, however weak — the reach itself is reported.
#[test]
fn the_service_threshold_is_one_part_in_a_billion_of_the_largest_reach() {
    let tilted = |dz: f64| {
        let mut p = VehicleParams::folaga();
        p.jets[1].direction = [0.0, 1.0, dz];
        dof_services(&p)[2]
    };
    assert_eq!(tilted(1e-8), Service::Fast);
    assert_eq!(tilted(1e-9), Service::Slow);
    let offset = |y: f64| {
        let mut p = VehicleParams::folaga();
        p.r_b[1] = y;
        dof_services(&p)[3]
    };
    assert_eq!(offset(4e-9), Service::Slow);
    assert_eq!(offset(2.5e-10), Service::Passive);
}
