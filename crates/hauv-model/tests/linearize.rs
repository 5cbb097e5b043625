//! Linearisation and modes of the complete plant against closed forms and finite differences.

use hauv_model::{
    InputSet, ModelForm, Plant, PlantInput, PlantState, SeaCurrent, VehicleParams, linearize,
    mass_distribution, modes, rigid_body,
};
use nalgebra::Vector6;

fn folaga() -> (VehicleParams, Plant) {
    let p = VehicleParams::folaga();
    (p.clone(), Plant::new(p.validated("test").unwrap()))
}

#[test]
fn a_and_b_match_central_differences_of_the_f64_plant() {
    // a moving, pitched, rolled state in a current, servos away from their stops: the dual
    // Jacobian (Cholesky path) against central differences of Plant::derivative (LDLᵀ path)
    let p = VehicleParams::folaga();
    let plant = Plant::new(p.clone().validated("test").unwrap()).with_current(
        SeaCurrent::RelativeVelocity {
            v_n: [0.2, -0.1, 0.0],
        },
    );
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(3.0, -2.0, 10.0, 0.1, -0.2, 0.7);
    x.nu = Vector6::new(0.9, 0.05, -0.04, 0.02, -0.03, 0.05);
    x.eps.p.x += 0.01;
    x.eps.b += 0.05;
    x.eps_dot.p.x = 1e-4;
    x.eps_dot.b = 2e-3;
    let u = [6.0, 0.5, -0.3, 1e-4, 1e-3];
    let lin = linearize(&plant, &x, &u, InputSet::Jets).unwrap();
    let f = |x: &PlantState, u: &[f64]| {
        let b = hauv_model::configuration_matrix(&p.jets);
        let tau = b * nalgebra::Vector3::new(u[0], u[1], u[2]);
        let input = PlantInput {
            tau,
            eps_cmd: hauv_model::EpsCommand {
                p_rate: u[3],
                b_rate: u[4],
            },
        };
        plant.derivative(x, &input).unwrap().to_vector()
    };
    assert!((lin.f0 - f(&x, &u)).norm() <= 1e-12 * (1.0 + lin.f0.norm()));
    let x0 = x.to_vector();
    for j in 0..20 {
        // step 1e-6 of the component's scale: truncation h² f''' ~ 1e-12, rounding ε|f|/h ~ 1e-10
        let h = 1e-6 * (1.0 + x0[j].abs());
        let (mut xp, mut xm) = (x0, x0);
        xp[j] += h;
        xm[j] -= h;
        let fd = (f(&PlantState::from_vector(&xp), &u) - f(&PlantState::from_vector(&xm), &u))
            / (2.0 * h);
        for i in 0..20 {
            let tol = 1e-6 * (1.0 + lin.a[(i, j)].abs());
            assert!(
                (lin.a[(i, j)] - fd[i]).abs() <= tol,
                "A[{i},{j}] = {} vs {}",
                lin.a[(i, j)],
                fd[i]
            );
        }
    }
    for k in 0..5 {
        let h = 1e-6 * (1.0 + u[k].abs());
        let (mut up, mut um) = (u, u);
        up[k] += h;
        um[k] -= h;
        let fd = (f(&x, &up) - f(&x, &um)) / (2.0 * h);
        for i in 0..20 {
            let tol = 1e-6 * (1.0 + lin.b[(i, k)].abs());
            assert!((lin.b[(i, k)] - fd[i]).abs() <= tol, "B[{i},{k}]");
        }
    }
}

/// The plant with damping scaled by `k` (to make the pendulum modes nearly undamped).
fn lightly_damped(k: f64) -> (VehicleParams, Plant) {
    let mut p = VehicleParams::folaga();
    p.d_l = p.d_l.map(|d| d * k);
    p.d_q = p.d_q.map(|d| d * k);
    (p.clone(), Plant::new(p.validated("test").unwrap()))
}

#[test]
fn pendulum_frequencies_at_rest_match_the_closed_form() {
    // roll with sway and pitch with surge are coupled through m z_g; undamped, the pair has
    // ω² = m g BG (m + M_A,lin) / ((m + M_A,lin)(I + M_A,rot) − (m z_g)²), which for z_g → 0
    // is √(m g BG / (I + M_A)). With damping ×1e-4 the eigenvalue's modulus is within 1e-5 of ω.
    let (p, plant) = lightly_damped(1e-4);
    let x = PlantState::at_rest(&p);
    let md = mass_distribution(&p, &x.eps);
    let (m, zg) = (md.m, md.r_g.z);
    let m_rb = rigid_body(&p, ModelForm::Corrected, &Vector6::zeros(), &x.eps).m_rb;
    let m_a = p.m_a_matrix();
    let k = m * p.g * zg; // BG = z_g: the COB is the body origin
    let omega = |lin_dof: usize, rot_dof: usize| {
        let ml = m + m_a[(lin_dof, lin_dof)];
        let ir = m_rb[(rot_dof, rot_dof)] + m_a[(rot_dof, rot_dof)];
        (k * ml / (ml * ir - (m * zg).powi(2))).sqrt()
    };
    let lin = linearize(&plant, &x, &[0.0; 5], InputSet::Jets).unwrap();
    let ms = modes(&lin).unwrap();
    for (name, w) in [("roll", omega(1, 3)), ("pitch", omega(0, 4))] {
        let found = ms
            .modes
            .iter()
            .filter_map(|md| md.natural_frequency)
            .map(|f| (f - w).abs() / w)
            .fold(f64::INFINITY, f64::min);
        assert!(
            found < 1e-5,
            "{name}: closed form {w} rad/s, nearest mode off by {found:e}"
        );
    }
    // the Fòlaga's own damping: the pitch mode is at 0.71 rad/s, ζ ≈ 0.5 (docs/model.md)
    let (p, plant) = folaga();
    let lin = linearize(&plant, &PlantState::at_rest(&p), &[0.0; 5], InputSet::Jets).unwrap();
    let pitch = modes(&lin)
        .unwrap()
        .modes
        .into_iter()
        .find(|md| md.natural_frequency.is_some_and(|w| w < 2.0))
        .unwrap();
    assert!(
        (pitch.natural_frequency.unwrap() - 0.713).abs() < 0.005,
        "{pitch:?}"
    );
    assert!(
        (pitch.damping_ratio.unwrap() - 0.50).abs() < 0.01,
        "{pitch:?}"
    );
}

#[test]
fn heave_has_no_stiffness_and_surge_decays_with_mass_over_damping() {
    let (p, plant) = folaga();
    let x = PlantState::at_rest(&p);
    let lin = linearize(&plant, &x, &[0.0; 5], InputSet::Jets).unwrap();
    // nothing depends on depth: the column of z is exactly zero (a zero eigenvalue, e_z)
    assert!(lin.a.column(2).iter().all(|v| *v == 0.0));
    let ms = modes(&lin).unwrap();
    let zero = &ms.modes[0];
    assert!(
        zero.re.abs() < 1e-12 && zero.dominant.contains(&"z"),
        "{zero:?}"
    );
    // surge: a real eigenvalue −D_l,u / (m + X_u̇) (quadratic drag vanishes at rest; the
    // coupling with the much faster pitch mode shifts it by < 1e-4 relative)
    let md = mass_distribution(&p, &x.eps);
    let tau_surge = (md.m + p.m_a[0][0]) / p.d_l[0];
    let found = ms
        .modes
        .iter()
        .filter_map(|m| m.time_constant)
        .map(|t| (t - tau_surge).abs() / tau_surge)
        .fold(f64::INFINITY, f64::min);
    assert!(found < 1e-4, "surge decay {tau_surge} s, nearest {found:e}");
}

#[test]
fn controllability_with_the_real_and_the_ideal_actuators() {
    // the battery's y and z (and their rates) have no actuator: 4 of the 20 states are
    // unreachable with either input set; everything else is reachable, roll included (through
    // the sway jets and the m z_g coupling)
    let (p, plant) = folaga();
    let x = PlantState::at_rest(&p);
    for (act, u) in [
        (InputSet::Jets, vec![0.0; 5]),
        (InputSet::Tau, vec![0.0; 8]),
    ] {
        let lin = linearize(&plant, &x, &u, act).unwrap();
        assert_eq!(lin.b.ncols(), act.inputs());
        let ms = modes(&lin).unwrap();
        assert_eq!(ms.controllable_rank, 16, "{act:?}: {:?}", ms.modes);
    }
    // a wrong input length is an error, not a panic
    assert!(linearize(&plant, &x, &[0.0; 4], InputSet::Jets).is_err());
    assert!(linearize(&plant, &x, &[f64::NAN; 5], InputSet::Jets).is_err());
}

#[test]
fn inputs_of_the_wrong_size_or_not_finite_are_named_errors() {
    use hauv_model::{ModelError, state_derivative_with};
    let (p, plant) = folaga();
    let x = PlantState::at_rest(&p);
    for (act, n) in [(InputSet::Jets, 5), (InputSet::Tau, 8)] {
        for bad in [n - 1, n + 1] {
            assert_eq!(
                linearize(&plant, &x, &vec![0.0; bad], act),
                Err(ModelError::Shape {
                    what: "linearisation input",
                    expected: n,
                    found: bad
                })
            );
            assert_eq!(
                state_derivative_with(&plant, act, &x.to_vector(), &vec![0.0; bad]),
                Err(ModelError::Shape {
                    what: "input vector of the actuation",
                    expected: n,
                    found: bad
                })
            );
        }
        let mut u = vec![0.0; n];
        u[n - 1] = f64::NAN;
        assert!(matches!(
            linearize(&plant, &x, &u, act),
            Err(ModelError::NonFinite { .. })
        ));
        assert!(linearize(&plant, &x, &vec![0.0; n], act).is_ok());
    }
}

/// A and B of the whole plant on 28-component dual numbers in one evaluation: the
/// differentiation route `linearize` used before it went block by block. Both are exact, so
/// they agree to rounding; this checks that each block's choice of terms misses no
/// dependence (a consistency check of two routes through the same plant code — the finite
/// differences above are the independent one).
fn whole_plant_jacobian(
    plant: &Plant,
    act: InputSet,
    x0: &nalgebra::SVector<f64, 20>,
    u0: &[f64],
) -> (nalgebra::SVector<f64, 20>, nalgebra::DMatrix<f64>) {
    use num_dual::{Derivative, DualSVec64};
    const N: usize = 28;
    let seed = |i: usize, v: f64| {
        DualSVec64::<N>::new(
            v,
            Derivative::derivative_generic(nalgebra::Const::<N>, nalgebra::Const::<1>, i),
        )
    };
    let x = nalgebra::SVector::<DualSVec64<N>, 20>::from_fn(|i, _| seed(i, x0[i]));
    let u: Vec<_> = u0
        .iter()
        .enumerate()
        .map(|(k, v)| seed(20 + k, *v))
        .collect();
    let f = hauv_model::state_derivative_with(plant, act, &x, &u).unwrap();
    let jac = nalgebra::DMatrix::from_fn(20, 20 + u0.len(), |i, j| {
        f[i].eps
            .unwrap_generic(nalgebra::Const::<N>, nalgebra::Const::<1>)[j]
    });
    (f.map(|v| v.re), jac)
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]
    /// Over both forms, the three currents, F_m on and off, both actuations and random
    /// moving, rotated states: the block-by-block A and B equal the whole plant's dual Jacobian.
    #[test]
    fn block_jacobians_equal_the_whole_plant_dual_jacobian(
        angles in proptest::array::uniform3(-0.6f64..0.6),
        nu in proptest::array::uniform6(-0.5f64..0.5),
        deps in proptest::array::uniform4(-0.01f64..0.01),
        eps_dot in proptest::array::uniform4(-1e-3f64..1e-3),
        u in proptest::array::uniform8(-5.0f64..5.0),
        config in 0usize..24,
    ) {
        let p = VehicleParams::folaga();
        let form = [ModelForm::Corrected, ModelForm::AsPrinted][config % 2];
        let current = [
            SeaCurrent::None,
            SeaCurrent::Force { f_w: [0.8, -0.5, 0.2], angles_w: [0.1, 0.2, -0.3] },
            SeaCurrent::RelativeVelocity { v_n: [0.2, -0.1, 0.05] },
        ][(config / 2) % 3];
        let act = [InputSet::Jets, InputSet::Tau][(config / 6) % 2];
        let plant = Plant::new(p.clone().validated("test").unwrap())
            .with_form(form)
            .with_current(current)
            .with_neglected_dynamics(config / 12 == 0);
        let mut x = PlantState::at_rest(&p);
        x.eta = Vector6::new(1.0, -2.0, 5.0, angles[0], angles[1], angles[2]);
        x.nu = Vector6::from(nu);
        x.eps.p += nalgebra::Vector3::new(deps[0], deps[1], deps[2]);
        x.eps.b += deps[3] * 10.0;
        x.eps_dot = hauv_model::Epsilon::new(
            nalgebra::Vector3::new(eps_dot[0], eps_dot[1], eps_dot[2]),
            eps_dot[3],
        );
        let mut u = u[..act.inputs()].to_vec();
        let m = u.len();
        (u[m - 2], u[m - 1]) = (u[m - 2] * 1e-4, u[m - 1] * 1e-3);
        let lin = linearize(&plant, &x, &u, act).unwrap();
        let (f0, jac) = whole_plant_jacobian(&plant, act, &x.to_vector(), &u);
        // both exact: they differ by rounding, ~1e-16 × the entries' magnitude × the few
        // dozen operations that separate the two routes
        let tol = |v: f64| 1e-12 * (1.0 + v.abs());
        for i in 0..20 {
            proptest::prop_assert!((lin.f0[i] - f0[i]).abs() <= tol(f0[i]), "f0[{}]", i);
            for j in 0..20 {
                proptest::prop_assert!(
                    (lin.a[(i, j)] - jac[(i, j)]).abs() <= tol(jac[(i, j)]),
                    "A[{},{}] = {} vs {} ({:?})", i, j, lin.a[(i, j)], jac[(i, j)], plant.form()
                );
            }
            for k in 0..m {
                proptest::prop_assert!(
                    (lin.b[(i, k)] - jac[(i, 20 + k)]).abs() <= tol(jac[(i, 20 + k)]),
                    "B[{},{}]", i, k
                );
            }
        }
    }
}

/// The inputs' names and counts, which label the columns of B in reports.
#[test]
fn inputs_are_named_in_the_order_of_b() {
    assert_eq!(
        InputSet::Jets.input_names(),
        [
            "thrust_stern",
            "thrust_fore",
            "thrust_aft",
            "eps_p_rate_cmd",
            "eps_b_rate_cmd"
        ]
    );
    assert_eq!(
        InputSet::Tau.input_names(),
        [
            "tau_X",
            "tau_Y",
            "tau_Z",
            "tau_K",
            "tau_M",
            "tau_N",
            "eps_p_rate_cmd",
            "eps_b_rate_cmd"
        ]
    );
    for a in [InputSet::Jets, InputSet::Tau] {
        assert_eq!(a.input_names().len(), a.inputs());
    }
    assert_eq!(
        (InputSet::Jets.name(), InputSet::Tau.name()),
        ("real", "ideal")
    );
}
