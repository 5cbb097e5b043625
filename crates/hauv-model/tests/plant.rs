//! The complete plant: ε-servo limits, disturbance bookkeeping, currents, clear failures.

mod common;

use hauv_model::{
    EpsCommand, ModelError, ModelForm, Plant, PlantInput, PlantState, SeaCurrent, VehicleParams,
    mass_distribution, neglected_dynamics,
};
use nalgebra::Vector6;

fn simulate(
    plant: &Plant,
    x0: PlantState,
    u: PlantInput,
    t_end: f64,
    h: f64,
    mut each: impl FnMut(&PlantState),
) -> PlantState {
    let mut x = x0.to_vector();
    for _ in 0..(t_end / h).round() as usize {
        x = common::rk4(|y| plant.rhs(y, &u).unwrap(), &x, h);
        each(&PlantState::from_vector(&x));
    }
    PlantState::from_vector(&x)
}

#[test]
fn servos_respect_rate_limits_and_stops() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone());
    for sign in [1.0, -1.0] {
        // command far beyond the limits, long enough to hit the stops (tank: 25 s, battery 72 s)
        let u = PlantInput {
            tau: Vector6::zeros(),
            eps_cmd: EpsCommand {
                p_rate: sign,
                b_rate: sign,
            },
        };
        let (x_lo, x_hi) = p.eps_p_x_range();
        let mut max_rate_p: f64 = 0.0;
        let mut max_rate_b: f64 = 0.0;
        let end = simulate(&plant, PlantState::at_rest(&p), u, 150.0, 0.05, |x| {
            // the state never leaves the admissible box (RK4 rounding ≪ 1e-12)
            assert!(
                x.eps.b >= -1e-12 && x.eps.b <= p.eps_b_max + 1e-12,
                "ε_b = {}",
                x.eps.b
            );
            assert!(
                x.eps.p.x >= x_lo - 1e-12 && x.eps.p.x <= x_hi + 1e-12,
                "x_p = {}",
                x.eps.p.x
            );
            max_rate_p = max_rate_p.max(x.eps_dot.p.x.abs());
            max_rate_b = max_rate_b.max(x.eps_dot.b.abs());
        });
        assert!(max_rate_p <= p.eps_p_rate_max * (1.0 + 1e-9));
        assert!(max_rate_b <= p.eps_b_rate_max * (1.0 + 1e-9));
        // the rates were actually reached (not a trivially slow servo)
        assert!(max_rate_p > 0.95 * p.eps_p_rate_max && max_rate_b > 0.95 * p.eps_b_rate_max);
        // and the stops were reached
        let (target_p, target_b) = if sign > 0.0 {
            (x_hi, p.eps_b_max)
        } else {
            (x_lo, 0.0)
        };
        assert!(
            (end.eps.p.x - target_p).abs() < 1e-3 * p.eps_p_travel,
            "x_p = {}",
            end.eps.p.x
        );
        assert!(
            (end.eps.b - target_b).abs() < 1e-3 * p.eps_b_max,
            "ε_b = {}",
            end.eps.b
        );
    }
}

#[test]
fn ballast_step_sinks_the_vehicle_and_battery_pitches_it() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone());
    let u = PlantInput {
        tau: Vector6::zeros(),
        eps_cmd: EpsCommand {
            p_rate: 0.0007,
            b_rate: 0.02,
        },
    };
    let end = simulate(&plant, PlantState::at_rest(&p), u, 20.0, 0.02, |_| {});
    assert!(
        end.eta[2] > 0.05,
        "depth {} must increase (z down)",
        end.eta[2]
    );
    assert!(end.eta[4] < -0.02, "pitch {} must go nose-down", end.eta[4]);
}

#[test]
fn disturbance_is_neglected_dynamics_minus_current() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone()).with_current(SeaCurrent::Force {
        f_w: [3.0, -1.0, 0.5],
        angles_w: [0.0, 0.0, 0.7],
    });
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(1.0, 2.0, 10.0, 0.05, -0.1, 0.4);
    x.nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.03, -0.04);
    x.eps_dot.p.x = 0.0005;
    let u = PlantInput {
        tau: Vector6::zeros(),
        eps_cmd: EpsCommand {
            p_rate: -0.0007,
            b_rate: 0.01,
        },
    };
    let dx = plant.derivative(&x, &u).unwrap();
    let f_m = neglected_dynamics(
        &p,
        ModelForm::Corrected,
        &x.nu,
        &x.eps,
        &x.eps_dot,
        &dx.eps_ddot,
    );
    let r_g = mass_distribution(&p, &x.eps).r_g;
    let f_c = hauv_model::current_wrench(plant.current(), &x.eta, &r_g);
    assert!((dx.d - (f_m - f_c)).amax() < 1e-14);
    // the current force has the magnitude of f_c^w whatever the frames (rotations are isometries)
    assert!((f_c.fixed_rows::<3>(0).norm() - (9.0f64 + 1.0 + 0.25).sqrt()).abs() < 1e-12);
    assert!(f_m.amax() > 0.0, "battery accelerating: F_m ≠ 0");
}

#[test]
fn relative_velocity_current_carries_the_vehicle_downstream() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone()).with_current(SeaCurrent::RelativeVelocity {
        v_n: [0.0, 0.3, 0.0],
    }); // eastward
    let mut x0 = PlantState::at_rest(&p);
    x0.eta[5] = 0.4; // heading not aligned with the current
    let end = simulate(&plant, x0, PlantInput::default(), 120.0, 0.05, |_| {});
    // drifts east, approaching the current's speed (sway time constant ~5 s)
    let v_n = hauv_model::rotation_body_to_ned(&end.eta) * end.nu.fixed_rows::<3>(0);
    assert!((v_n[1] - 0.3).abs() < 0.03, "east speed {}", v_n[1]);
    assert!(v_n[0].abs() < 0.03, "north speed {}", v_n[0]);
}

#[test]
fn numerical_failures_are_errors_with_context() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone());
    let mut x = PlantState::at_rest(&p);
    x.nu[2] = f64::NAN;
    assert_eq!(
        plant.derivative(&x, &PlantInput::default()),
        Err(ModelError::NonFinite {
            what: "plant state"
        })
    );
    let mut x = PlantState::at_rest(&p);
    x.eta[4] = std::f64::consts::FRAC_PI_2;
    assert!(matches!(
        plant.derivative(&x, &PlantInput::default()),
        Err(ModelError::PitchSingularity { .. })
    ));
    let u = PlantInput {
        tau: Vector6::new(f64::INFINITY, 0.0, 0.0, 0.0, 0.0, 0.0),
        ..Default::default()
    };
    assert_eq!(
        plant.derivative(&PlantState::at_rest(&p), &u),
        Err(ModelError::NonFinite {
            what: "plant input"
        })
    );
}

/// Every number of the state and of the input is checked: NaN, +∞ or −∞ in any one of them
/// is the error that names it, and nothing is computed from it.
#[test]
fn any_non_finite_number_of_the_state_or_the_input_is_refused() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone());
    let rest = PlantState::at_rest(&p).to_vector();
    let state_error = Err(ModelError::NonFinite {
        what: "plant state",
    });
    let input_error = Err(ModelError::NonFinite {
        what: "plant input",
    });
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for k in 0..rest.len() {
            let mut x = rest;
            x[k] = bad;
            let got = plant
                .derivative(&PlantState::from_vector(&x), &PlantInput::default())
                .map(|_| ());
            assert_eq!(got, state_error, "state entry {k} = {bad}");
        }
        for k in 0..8 {
            let mut u = PlantInput::default();
            match k {
                0..6 => u.tau[k] = bad,
                6 => u.eps_cmd.p_rate = bad,
                _ => u.eps_cmd.b_rate = bad,
            }
            let got = plant.derivative(&PlantState::at_rest(&p), &u).map(|_| ());
            assert_eq!(got, input_error, "input entry {k} = {bad}");
        }
    }
    // the largest finite numbers are numbers: the state check lets them through (what the
    // dynamics then make of them is the overflow check's concern)
    let mut x = rest;
    x[0] = f64::MAX;
    x[1] = -f64::MAX;
    assert!(
        plant
            .derivative(&PlantState::from_vector(&x), &PlantInput::default())
            .is_ok()
    );
}

#[test]
fn state_vector_round_trip() {
    let p = VehicleParams::folaga();
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    x.nu = Vector6::new(7.0, 8.0, 9.0, 10.0, 11.0, 12.0);
    x.eps_dot.b = 0.01;
    assert_eq!(PlantState::from_vector(&x.to_vector()), x);
}

mod generic_acceleration {
    use super::common;
    use hauv_model::{EpsCommand, Epsilon, Motion, Plant, PlantInput, PlantState, SeaCurrent};
    use nalgebra::{Vector3, Vector6};
    use num_dual::Dual64;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// `Plant::acceleration` (generic, nalgebra's Cholesky) is the simulation's ν̇
        /// (`Plant::derivative`, the hand-written LDLᵀ), and on dual numbers its dual part is
        /// the directional derivative (against a central difference).
        #[test]
        fn acceleration_is_the_plant_on_any_scalar(
            p in common::params(), eta in common::eta(), nu in common::nu(),
            sx in 0.0f64..1.0, sb in 0.0f64..1.0, tau in prop::array::uniform6(-50.0f64..50.0),
            dir in prop::array::uniform6(-1.0f64..1.0), vc in prop::array::uniform3(-0.5f64..0.5),
        ) {
            let plant = Plant::new(p.clone()).with_current(SeaCurrent::RelativeVelocity { v_n: vc });
            let x = PlantState { eta, nu, eps: common::eps_in(&p, sx, sb), eps_dot: Epsilon::new(Vector3::new(3e-4, 0.0, 0.0), -0.01) };
            let u = PlantInput { tau: Vector6::from(tau), eps_cmd: EpsCommand { p_rate: 5e-4, b_rate: 0.01 } };
            let dx = plant.derivative(&x, &u).unwrap();
            let (nu_dot, d) = plant.acceleration(&Motion { state: x, eps_ddot: dx.eps_ddot }, &u.tau).unwrap();
            let scale = nu_dot.amax().max(1.0);
            // the same system solved by LDLᵀ and by Cholesky: rounding × cond(M) ≲ 10² × 1e-14
            prop_assert!((nu_dot - dx.nu_dot).amax() <= 1e-12 * scale);
            prop_assert!((d - dx.d).amax() <= 1e-12 * d.amax().max(1.0));
            // dual parts: ν varies along `dir`
            let dir = Vector6::from(dir);
            let lift = |v: &Vector6<f64>| v.map(Dual64::from);
            let liftq = |e: &Epsilon<f64>| Epsilon::new(e.p.map(Dual64::from), Dual64::from(e.b));
            let nu_d = Vector6::from_fn(|i, _| Dual64::new(nu[i], dir[i]));
            let state = PlantState { eta: lift(&eta), nu: nu_d, eps: liftq(&x.eps), eps_dot: liftq(&x.eps_dot) };
            let (acc, _) = plant.acceleration(&Motion { state, eps_ddot: liftq(&dx.eps_ddot) }, &lift(&u.tau)).unwrap();
            let h = 1e-6;
            let f = |s: f64| plant.acceleration(&Motion { state: PlantState { nu: nu + dir * s, ..x }, eps_ddot: dx.eps_ddot }, &u.tau).unwrap().0;
            let fd = (f(h) - f(-h)) / (2.0 * h);
            // central difference: O(h²) truncation plus rounding/h ≈ 1e-10 relative
            prop_assert!((acc.map(|a| a.eps) - fd).amax() <= 1e-6 * fd.amax().max(1.0), "{:e}", (acc.map(|a| a.eps) - fd).amax());
        }
    }
}
