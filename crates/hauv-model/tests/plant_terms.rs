//! The plant's fast path against the same physics assembled term by term from the matrix
//! forms (C_RB and T from `rigid_body`, C_A(ν_r) and D(ν_r) as matrices, g, F_m, the current's
//! wrench written out), solved by LU: every term of `Plant::derivative` is checked, with both
//! kinds of current and F_m on and off. Also the ε-servos' law and the plant's builders.

mod common;

use hauv_model::{
    EpsCommand, Epsilon, ModelError, ModelForm, Plant, PlantInput, PlantState, SeaCurrent,
    VehicleParams, coriolis_added_mass, damping, mass_distribution, model_terms,
    neglected_dynamics, restoring_forces, rigid_body, rotation_body_to_ned, solve_nu_dot,
};
use hauv_model::{servo_acceleration, servo_axis};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

fn current() -> impl Strategy<Value = SeaCurrent> {
    prop_oneof![
        Just(SeaCurrent::None),
        (
            prop::array::uniform3(-20.0f64..20.0),
            prop::array::uniform3(-1.0f64..1.0)
        )
            .prop_map(|(f_w, angles_w)| SeaCurrent::Force { f_w, angles_w }),
        prop::array::uniform3(-0.6f64..0.6).prop_map(|v_n| SeaCurrent::RelativeVelocity { v_n }),
    ]
}

/// ν̇ from the physics, written independently of `Plant::derivative`.
fn reference_nu_dot(
    p: &VehicleParams,
    form: ModelForm,
    cur: &SeaCurrent,
    neglected: bool,
    x: &PlantState,
    u: &PlantInput,
) -> Vector6<f64> {
    let rb = rigid_body(p, form, &x.nu, &x.eps);
    let m_a = p.m_a_matrix();
    let r = rotation_body_to_ned(&x.eta);
    let w = Vector3::new(x.nu[3], x.nu[4], x.nu[5]);
    let (nu_r, shift) = match cur {
        SeaCurrent::RelativeVelocity { v_n } => {
            let vc = r.transpose() * Vector3::from(*v_n);
            // ν_r = ν − (v_c^b, 0); d/dt v_c^b = −ω∧v_c^b, so M_A ν̇_r = M_A ν̇ + M_A(ω∧v_c^b, 0)
            let wc = w.cross(&vc);
            (
                x.nu - Vector6::new(vc.x, vc.y, vc.z, 0.0, 0.0, 0.0),
                m_a * Vector6::new(wc.x, wc.y, wc.z, 0.0, 0.0, 0.0),
            )
        }
        _ => (x.nu, Vector6::zeros()),
    };
    let f_c = match cur {
        SeaCurrent::Force { .. } => {
            let fb = r.transpose() * cur.force_ned();
            let rg = mass_distribution(p, &x.eps).r_g;
            let mo = rg.cross(&fb);
            Vector6::new(fb.x, fb.y, fb.z, mo.x, mo.y, mo.z)
        }
        _ => Vector6::zeros(),
    };
    let eps_ddot = servo_acceleration(p, &x.eps, &x.eps_dot, &u.eps_cmd);
    let f_m = if neglected {
        neglected_dynamics(p, form, &x.nu, &x.eps, &x.eps_dot, &eps_ddot)
    } else {
        Vector6::zeros()
    };
    let rhs = u.tau
        - rb.c_rb * x.nu
        - coriolis_added_mass(&m_a, &nu_r) * nu_r
        - damping(p, &nu_r) * nu_r
        - restoring_forces(p, &x.eta, &x.eps)
        - rb.t * x.eps_dot.stacked()
        - f_m
        + f_c
        - shift;
    (rb.m_rb + m_a).lu().solve(&rhs).unwrap()
}

/// A state with the internal masses at fractions (sx, sb) of their ranges and moving at
/// fractions of their rate limits, and an input with the servo commands likewise.
fn state_and_input(
    p: &VehicleParams,
    eta: Vector6<f64>,
    nu: Vector6<f64>,
    (sx, sb): (f64, f64),
    rates: [f64; 4],
    tau: [f64; 6],
    cmd: [f64; 2],
) -> (PlantState, PlantInput) {
    let x = PlantState {
        eta,
        nu,
        eps: common::eps_in(p, sx, sb),
        eps_dot: Epsilon::new(
            Vector3::new(rates[0] * p.eps_p_rate_max, 0.0, 0.0),
            rates[3] * p.eps_b_rate_max,
        ),
    };
    let u = PlantInput {
        tau: Vector6::from(tau),
        eps_cmd: EpsCommand {
            p_rate: cmd[0] * p.eps_p_rate_max,
            b_rate: cmd[1] * p.eps_b_rate_max,
        },
    };
    (x, u)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn plant_is_the_physics_term_by_term(
        p in common::params(), eta in common::eta(), nu in common::nu(),
        sx in 0.0f64..1.0, sb in 0.0f64..1.0, cur in current(), neglected in any::<bool>(),
        printed in any::<bool>(), tau in prop::array::uniform6(-60.0f64..60.0),
        rates in prop::array::uniform4(-1.0f64..1.0), cmd in prop::array::uniform2(-1.0f64..1.0),
    ) {
        let form = if printed { ModelForm::AsPrinted } else { ModelForm::Corrected };
        let plant = Plant::new(p.clone()).with_form(form).with_current(cur).with_neglected_dynamics(neglected);
        let (x, u) = state_and_input(&p, eta, nu, (sx, sb), rates, tau, cmd);
        let fast = plant.derivative(&x, &u).unwrap();
        let slow = reference_nu_dot(&p, form, &cur, neglected, &x, &u);
        // two assemblies (fast Kirchhoff vectors + LDLᵀ vs matrices + LU) of forces up to
        // ~10² N: rounding of the largest term, amplified by cond(M) ≲ 10²
        let scale = slow.amax().max(1.0);
        prop_assert!((fast.nu_dot - slow).amax() <= 1e-11 * scale, "{:e}", (fast.nu_dot - slow).amax());
        prop_assert!((fast.eta_dot - hauv_model::jacobian(&eta).unwrap() * nu).amax() <= 1e-12 * nu.amax().max(1.0));
    }

    /// The term-by-term path behind `hauv model` (`model_terms`, then `solve_nu_dot` with the
    /// neglected dynamics d) gives the simulated plant's ν̇, in both forms: a sign of one
    /// term of Eq. 6 in `solve_nu_dot`, or C = C_RB + C_A in `ModelTerms::coriolis`, would
    /// make the command print another vehicle's acceleration.
    #[test]
    fn the_model_commands_path_is_the_plants_nu_dot(
        p in common::params(), eta in common::eta(), nu in common::nu(),
        sx in 0.0f64..1.0, sb in 0.0f64..1.0, neglected in any::<bool>(),
        printed in any::<bool>(), tau in prop::array::uniform6(-60.0f64..60.0),
        rates in prop::array::uniform4(-1.0f64..1.0), cmd in prop::array::uniform2(-1.0f64..1.0),
    ) {
        let form = if printed { ModelForm::AsPrinted } else { ModelForm::Corrected };
        let plant = Plant::new(p.clone()).with_form(form).with_neglected_dynamics(neglected);
        let (x, u) = state_and_input(&p, eta, nu, (sx, sb), rates, tau, cmd);
        let plant_dx = plant.derivative(&x, &u).unwrap();
        let terms = model_terms(&*p, form, &x.eta, &x.nu, &x.eps).unwrap();
        terms.check_finite().unwrap();
        let nu_dot = solve_nu_dot(&terms, &x.nu, &x.eps, &x.eps_dot, &u.tau, &plant_dx.d).unwrap();
        // the same tolerance as above: two assemblies of forces ≲ 10² N, cond(M) ≲ 10²
        let scale = nu_dot.amax().max(1.0);
        prop_assert!((plant_dx.nu_dot - nu_dot).amax() <= 1e-11 * scale, "{:e}", (plant_dx.nu_dot - nu_dot).amax());
        // and the sum C = C_RB + C_A against its parts
        let c = terms.rigid.c_rb + coriolis_added_mass(&p.m_a_matrix(), &x.nu);
        prop_assert!((terms.coriolis() - c).amax() <= 1e-15 * c.amax().max(1.0));
    }
}

#[test]
fn servo_law_is_a_first_order_lag_with_its_time_constant() {
    // inside the limits: ẍ = (u − ẋ)/τ_s exactly
    for tau in [0.3, 2.5] {
        let a: f64 = servo_axis(0.0, 0.1, 0.4, 1.0, -10.0, 10.0, tau);
        assert!((a - (0.4 - 0.1) / tau).abs() < 1e-15, "{a}");
    }
    // the command saturates at the rate limit
    let a: f64 = servo_axis(0.0, 0.0, 5.0, 1.0, -10.0, 10.0, 0.5);
    assert!((a - 1.0 / 0.5).abs() < 1e-15);
    // near a stop the bound is (hi − x)/4τ_s
    let a: f64 = servo_axis(0.9, 0.0, 1.0, 1.0, -1.0, 1.0, 0.5);
    assert!((a - (0.1 / 2.0) / 0.5).abs() < 1e-15, "{a}");
    // the battery's y/z rates decay with the drive's time constant
    let mut p = VehicleParams::folaga();
    p.tau_servo_p = 0.4; // the Fòlaga's 1 s would hide * vs /
    let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
    let eps_dot = Epsilon::new(Vector3::new(0.0, 3e-4, -2e-4), 0.0);
    let acc = servo_acceleration(&p, &eps, &eps_dot, &EpsCommand::default());
    assert!((acc.p.y + 3e-4 / p.tau_servo_p).abs() < 1e-18);
    assert!((acc.p.z - 2e-4 / p.tau_servo_p).abs() < 1e-18);
}

#[test]
fn builders_are_what_they_set_and_bad_inputs_are_named() {
    let p = hauv_model::ValidParams::folaga();
    let plant = Plant::new(p.clone());
    assert_eq!(plant.form(), ModelForm::Corrected);
    assert!(plant.neglected_dynamics());
    let plant = plant
        .with_form(ModelForm::AsPrinted)
        .with_neglected_dynamics(false);
    assert_eq!(plant.form(), ModelForm::AsPrinted);
    assert!(!plant.neglected_dynamics());
    assert!(plant.with_neglected_dynamics(true).neglected_dynamics());
    // each non-finite input alone is refused
    let plant = Plant::new(p.clone());
    let x = PlantState::at_rest(&p);
    for k in 0..3 {
        let mut u = PlantInput::default();
        match k {
            0 => u.tau[2] = f64::NAN,
            1 => u.eps_cmd.p_rate = f64::INFINITY,
            _ => u.eps_cmd.b_rate = f64::NAN,
        }
        assert!(
            matches!(
                plant.derivative(&x, &u),
                Err(ModelError::NonFinite {
                    what: "plant input"
                })
            ),
            "input {k}"
        );
    }
}
