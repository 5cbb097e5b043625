//! Parameter sensitivities by dual numbers against central differences of the f64 plant
//! with perturbed parameters (a second, independent computation), at a state that exercises
//! every term: moving in all six DOF, pitched and rolled, the internal masses in motion, the
//! servos commanded, the neglected dynamics on.

use hauv_model::sensitivity::{self, SensitivityError};
use hauv_model::{
    EpsCommand, Epsilon, ModelError, Parameter, Plant, PlantInput, PlantState, STATE_DIM,
    VehicleParams,
};
use nalgebra::{SVector, Vector3, Vector6};

fn all_parameters() -> Vec<Parameter> {
    let mut v = vec![Parameter::MS, Parameter::MP, Parameter::Volume];
    for i in 0..3 {
        v.push(Parameter::Lambda(i));
        v.push(Parameter::RB(i));
        for j in i..3 {
            v.push(Parameter::IS(i, j));
        }
    }
    for i in 0..6 {
        v.push(Parameter::DL(i));
        v.push(Parameter::DQ(i));
        for j in i..6 {
            v.push(Parameter::MA(i, j));
        }
    }
    v
}

fn state(p: &VehicleParams) -> (PlantState, PlantInput) {
    let x = PlantState {
        eta: Vector6::new(3.0, -1.0, 12.0, 0.15, -0.25, 1.1),
        nu: Vector6::new(0.9, -0.12, 0.08, 0.07, -0.05, 0.11),
        eps: Epsilon::new(
            Vector3::new(p.eps_p_mid[0] + 0.015, 0.0, p.eps_p_mid[2]),
            0.62,
        ),
        eps_dot: Epsilon::new(Vector3::new(0.002, 0.0, 0.0), -0.01),
    };
    let u = PlantInput {
        tau: Vector6::new(6.0, 1.5, 0.0, 0.0, 0.0, -0.8),
        eps_cmd: EpsCommand {
            p_rate: -0.003,
            b_rate: 0.015,
        },
    };
    (x, u)
}

fn derivative(p: &VehicleParams, x: &PlantState, u: &PlantInput) -> SVector<f64, STATE_DIM> {
    Plant::new(p.clone().validated("test").unwrap())
        .rhs(&x.to_vector(), u)
        .unwrap()
}

#[test]
fn state_derivative_sensitivities_match_central_differences_for_every_parameter() {
    // the Fòlaga with a small roll added mass: its M_A has a zero row there, and any
    // off-diagonal step out of it would leave the admissible (positive semidefinite) set
    let mut p = VehicleParams::folaga();
    p.m_a[3][3] = 0.05;
    let (x, u) = state(&p);
    let params = all_parameters();
    assert!(params.len() > 2 * sensitivity::CHUNK, "several chunks");
    let s = sensitivity::state_derivative(
        &Plant::new(p.clone().validated("test").unwrap()),
        &x,
        &u,
        &params,
    )
    .unwrap();
    let f0 = derivative(&p, &x, &u);
    for (k, q) in params.iter().enumerate() {
        let v = q.value(&p);
        // a step relative to the parameter (absolute for the zero entries of M_A, I_s, Λ, r_b)
        let h = 1e-5 * v.abs().max(1e-2);
        let (mut pp, mut pm) = (p.clone(), p.clone());
        q.set(&mut pp, v + h);
        q.set(&mut pm, v - h);
        let fd = (derivative(&pp, &x, &u) - derivative(&pm, &x, &u)) / (2.0 * h);
        // (derivative() validates both perturbed sets: the steps stay physical)
        for r in 0..STATE_DIM {
            // central difference: O(h²) truncation (h ≤ 1e-5·|θ|) plus rounding eps·|ẋ|/h
            let tol = 1e-6 * (s[(r, k)].abs() + fd[r].abs()) + 1e-9 * (1.0 + f0[r].abs()) / h;
            assert!(
                (s[(r, k)] - fd[r]).abs() <= tol,
                "∂ẋ[{r}]/∂{q}: dual {} vs central difference {}",
                s[(r, k)],
                fd[r]
            );
        }
    }
    // the state's kinematic rows do not depend on any physical parameter
    for r in (0..6).chain(12..16) {
        assert!(s.row(r).iter().all(|v| *v == 0.0), "row {r}");
    }
    // and the sensitivity is not trivially zero where the physics says it is not
    let dl0 = params.iter().position(|q| *q == Parameter::DL(0)).unwrap();
    assert!(
        s[(6, dl0)] < 0.0,
        "more surge damping, less surge acceleration"
    );
}

#[test]
fn chunks_give_the_same_columns_as_single_calls() {
    let p = VehicleParams::folaga();
    let (x, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    let params = all_parameters();
    let all = sensitivity::state_derivative(&plant, &x, &u, &params).unwrap();
    for k in [0, 7, 8, 9, 15, 16, params.len() - 1] {
        let one = sensitivity::state_derivative(&plant, &x, &u, &params[k..k + 1]).unwrap();
        assert_eq!(one.column(0), all.column(k), "{}", params[k]);
    }
}

#[test]
fn trajectory_sensitivities_match_central_differences_of_the_trajectory() {
    let p = VehicleParams::folaga();
    let (x0, u) = state(&p);
    let inputs = vec![u; 200];
    let dt = 0.05;
    let params = [
        Parameter::MA(0, 0),
        Parameter::DL(5),
        Parameter::DQ(1),
        Parameter::MS,
        Parameter::Lambda(2),
        Parameter::IS(1, 1),
        Parameter::RB(0),
        Parameter::Volume,
        Parameter::MA(1, 5),
    ];
    let plant = Plant::new(p.clone().validated("test").unwrap());
    let tr = sensitivity::trajectory(&plant, &x0, &inputs, dt, &params).unwrap();
    assert_eq!(tr.states.len(), 201);
    assert!(tr.sensitivities[0].iter().all(|v| *v == 0.0));
    for (k, q) in params.iter().enumerate() {
        let v = q.value(&p);
        let h = 1e-5 * v.abs().max(1e-2);
        let run = |val: f64| {
            let mut pq = p.clone();
            q.set(&mut pq, val);
            sensitivity::trajectory(
                &plant.with_params(pq.validated("test").unwrap()),
                &x0,
                &inputs,
                dt,
                &params[..1],
            )
            .unwrap()
            .states
        };
        let (sp, sm) = (run(v + h), run(v - h));
        for step in [1, 50, 200] {
            for r in 0..STATE_DIM {
                let fd = (sp[step][r] - sm[step][r]) / (2.0 * h);
                let ad = tr.sensitivities[step][(r, k)];
                // O(h²) truncation plus rounding eps·|x|/h of the trajectory's values
                let tol =
                    1e-6 * (ad.abs() + fd.abs()) + 1e-9 * (1.0 + tr.states[step][r].abs()) / h;
                assert!(
                    (ad - fd).abs() <= tol,
                    "∂x[{r}]({step})/∂{q}: dual {ad} vs central difference {fd}"
                );
            }
        }
    }
    // the states are the plain f64 simulation's: the dual part does not perturb the real part
    let plain = sensitivity::trajectory(&plant, &x0, &inputs, dt, &params[..1]).unwrap();
    assert_eq!(plain.states, tr.states);
}

/// The trajectory is classical RK4 of the f64 plant: the same four stages written out here
/// on `Plant::rhs` (the f64 path) give the same states to rounding.
#[test]
fn trajectory_states_are_rk4_of_the_f64_plant() {
    let p = VehicleParams::folaga();
    let (x0, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    let dt = 0.05;
    let tr = sensitivity::trajectory(&plant, &x0, &[u; 40], dt, &[Parameter::DL(0)]).unwrap();
    let f = |x: &SVector<f64, STATE_DIM>| plant.rhs(x, &u).unwrap();
    let mut x = x0.to_vector();
    for k in 0..40 {
        let k1 = f(&x);
        let k2 = f(&(x + k1 * (dt / 2.0)));
        let k3 = f(&(x + k2 * (dt / 2.0)));
        let k4 = f(&(x + k3 * dt));
        x += (k1 + (k2 + k3) * 2.0 + k4) * (dt / 6.0);
        // the dual path's Cholesky and the f64 path's LDLᵀ differ in the last bits
        assert!(
            (tr.states[k + 1] - x).amax() < 1e-12 * (1.0 + x.amax()),
            "step {k}"
        );
    }
}

/// The size bounds are checked before any work: exactly `MAX_STEPS` inputs are accepted (this
/// run then stops at its first step, on a state the model rejects), one more is refused, and
/// so is a request whose sensitivities would exceed `MAX_VALUES` numbers.
#[test]
fn trajectory_sizes_are_bounded_before_any_work() {
    let p = VehicleParams::folaga();
    let (mut x0, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    x0.eta[4] = std::f64::consts::FRAC_PI_2; // J(η) singular: the model fails at step 0
    let mut inputs = vec![u; sensitivity::MAX_STEPS];
    let at = sensitivity::trajectory(&plant, &x0, &inputs, 0.1, &[Parameter::MS]);
    assert!(
        matches!(at, Err(SensitivityError::Model { step: 0, .. })),
        "{at:?}"
    );
    inputs.push(u);
    let over = sensitivity::trajectory(&plant, &x0, &inputs, 0.1, &[Parameter::MS]);
    assert!(matches!(over, Err(SensitivityError::Bounds(_))), "{over:?}");
    let many = vec![Parameter::MS; sensitivity::MAX_PARAMETERS];
    let big = sensitivity::trajectory(&plant, &x0, &inputs[..100_000], 0.1, &many);
    assert!(
        matches!(big, Err(SensitivityError::Bounds(ref m)) if m.contains("numbers")),
        "{big:?}"
    );
}

/// The stored-numbers bound is `(n + 1)·20·(n_θ + 1) ≤ MAX_VALUES`, exactly: with 4 parameters
/// each step stores 100 numbers, so 499 999 steps hold 5·10⁷ (accepted; the run then fails at
/// step 0, before it allocates more than one page of steps) and 500 000 steps one step more
/// than that (refused before any work).
#[test]
fn the_stored_numbers_bound_is_exact() {
    let p = VehicleParams::folaga();
    let (mut x0, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    x0.eta[4] = std::f64::consts::FRAC_PI_2; // J(η) singular: the model fails at step 0
    let four = [
        Parameter::MS,
        Parameter::RB(0),
        Parameter::MA(0, 0),
        Parameter::DL(0),
    ];
    // numbers stored per step: the state and one column per parameter, 20 rows each
    let per_step = STATE_DIM * (four.len() + 1);
    assert_eq!(per_step, 100);
    let n_at = sensitivity::MAX_VALUES / per_step - 1;
    assert_eq!((n_at + 1) * per_step, sensitivity::MAX_VALUES);
    let inputs = vec![u; n_at + 1];
    let at = sensitivity::trajectory(&plant, &x0, &inputs[..n_at], 0.1, &four);
    assert!(
        matches!(at, Err(SensitivityError::Model { step: 0, .. })),
        "exactly MAX_VALUES numbers is accepted: {at:?}"
    );
    let over = sensitivity::trajectory(&plant, &x0, &inputs, 0.1, &four);
    assert!(
        matches!(over, Err(SensitivityError::Bounds(ref m)) if m.contains("numbers")),
        "one step past MAX_VALUES is refused: {over:?}"
    );
}

/// A run that fails part way reports the failing step and its time `t_k = k·dt`: here the
/// fourth input's thrust is NaN, so steps 0–2 succeed and step 3 (t = 0.75 s at dt = 0.25 s,
/// exact in binary) fails, with one parameter and with every parameter (several chunks: the
/// first chunk's pass meets the failure).
#[test]
fn a_failure_part_way_names_its_step_and_time() {
    let p = VehicleParams::folaga();
    let (x0, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    let mut inputs = vec![u; 6];
    inputs[3].tau[0] = f64::NAN;
    for params in [vec![Parameter::MS], all_parameters()] {
        let e = sensitivity::trajectory(&plant, &x0, &inputs, 0.25, &params).unwrap_err();
        match e {
            SensitivityError::Model {
                step,
                t,
                ref source,
            } => {
                assert_eq!((step, t), (3, 0.75), "{e}");
                assert!(matches!(source, ModelError::NonFinite { .. }), "{e}");
            }
            _ => panic!("expected a model error, found {e}"),
        }
    }
}

#[test]
fn bad_requests_are_errors_not_panics() {
    let p = VehicleParams::folaga();
    let (x, u) = state(&p);
    let plant = Plant::new(p.validated("test").unwrap());
    let sd = |q: &[Parameter]| sensitivity::state_derivative(&plant, &x, &u, q);
    assert!(matches!(sd(&[]), Err(SensitivityError::Bounds(_))));
    assert_eq!(
        sd(&[Parameter::MA(6, 0)]),
        Err(SensitivityError::Parameter(Parameter::MA(6, 0)))
    );
    assert!(matches!(
        sd(&[Parameter::Lambda(3)]),
        Err(SensitivityError::Parameter(_))
    ));
    assert!(matches!(
        sd(&[Parameter::IS(0, 3)]),
        Err(SensitivityError::Parameter(_))
    ));
    assert!(matches!(
        sd(&[Parameter::DQ(6)]),
        Err(SensitivityError::Parameter(_))
    ));
    for q in [
        Parameter::IS(0, 3),
        Parameter::IS(3, 0),
        Parameter::MA(0, 6),
        Parameter::RB(3),
        Parameter::DL(6),
    ] {
        assert_eq!(sd(&[q]), Err(SensitivityError::Parameter(q)));
        assert!(!q.is_valid());
    }
    for q in [
        Parameter::IS(2, 2),
        Parameter::MA(5, 5),
        Parameter::RB(2),
        Parameter::DQ(5),
    ] {
        assert!(q.is_valid(), "{q}");
    }
    let many = vec![Parameter::MS; sensitivity::MAX_PARAMETERS + 1];
    assert!(matches!(sd(&many), Err(SensitivityError::Bounds(_))));
    assert!(sd(&many[1..]).is_ok(), "exactly the bound is accepted");
    let tr = |dt: f64| sensitivity::trajectory(&plant, &x, &[u], dt, &[Parameter::MS]);
    for dt in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(tr(dt), Err(SensitivityError::Bounds(_))),
            "dt {dt}"
        );
    }
    // a state the model rejects: the error names the step and time
    let mut bad = x;
    bad.eta[4] = std::f64::consts::FRAC_PI_2;
    let e = sensitivity::trajectory(&plant, &bad, &[u; 3], 0.1, &[Parameter::MS]).unwrap_err();
    assert!(matches!(e, SensitivityError::Model { step: 0, .. }), "{e}");
}

#[test]
fn parameter_names_and_values_round_trip() {
    let mut p = VehicleParams::folaga();
    for q in all_parameters() {
        let v = q.value(&p);
        q.set(&mut p, v + 1.0);
        assert_eq!(q.value(&p), v + 1.0, "{q}");
        if let Parameter::MA(i, j) = q {
            assert_eq!(p.m_a[i][j], p.m_a[j][i]);
        }
        if let Parameter::IS(i, j) = q {
            assert_eq!(p.i_s[i][j], p.i_s[j][i]);
        }
    }
    let names: Vec<String> = [
        Parameter::MS,
        Parameter::MP,
        Parameter::Lambda(2),
        Parameter::IS(0, 1),
        Parameter::RB(0),
        Parameter::Volume,
        Parameter::MA(1, 5),
        Parameter::DL(3),
        Parameter::DQ(4),
    ]
    .iter()
    .map(|q| q.to_string())
    .collect();
    assert_eq!(
        names,
        [
            "m_s",
            "m_p",
            "Lambda[2]",
            "I_s[0][1]",
            "r_b[0]",
            "volume",
            "M_A[1][5]",
            "D_l[3]",
            "D_q[4]"
        ]
    );
}

mod identify {
    use super::*;
    use hauv_model::identify::{Experiment, FitOptions, IdentifyError, MAX_ITERATIONS, fit};

    /// The surge damping pair (D_l[0], d_q[0]) of `f` is the truth's to 1e-6 relative (the
    /// Gauss–Newton tolerance of 1e-9 per step times the conditioning).
    fn at_truth(f: &hauv_model::identify::Fit, truth: &VehicleParams) {
        for (k, t) in [truth.d_l[0], truth.d_q[0]].into_iter().enumerate() {
            assert!((f.estimate[k] - t).abs() < 1e-6 * t, "{:?}", f.estimate);
        }
    }

    fn experiment() -> (Plant, Experiment) {
        let p = VehicleParams::folaga();
        let plant = Plant::new(p.clone().validated("test").unwrap());
        let mut push = PlantInput::default();
        push.tau[0] = 6.0;
        let inputs = vec![push; 50];
        let x0 = PlantState::at_rest(&p);
        let tr = sensitivity::trajectory(&plant, &x0, &inputs, 0.2, &[Parameter::DL(0)]).unwrap();
        let nu_measured = tr.states[1..]
            .iter()
            .map(|x| x.fixed_rows::<6>(6).into_owned())
            .collect();
        let exp = Experiment {
            x0,
            inputs,
            dt: 0.2,
            nu_measured,
            nu_sigma: Vector6::from_element(0.01),
        };
        (plant, exp)
    }

    #[test]
    fn noise_free_data_are_fitted_exactly_from_a_distant_start() {
        let (plant, exp) = experiment();
        let truth = plant.params().clone();
        let mut start = truth.clone().into_inner();
        start.d_l[0] *= 2.0;
        start.d_q[0] *= 0.5;
        let q = [Parameter::DL(0), Parameter::DQ(0)];
        let f = fit(
            &plant.with_params(start.validated("test").unwrap()),
            &exp,
            &q,
            &FitOptions::default(),
        )
        .unwrap();
        // noise-free data from the same discretisation: the optimum is the truth, to the
        // Gauss–Newton tolerance (1e-9 relative step) times the conditioning
        at_truth(&f, &truth);
        assert!(f.residual_scale < 1e-4, "{}", f.residual_scale);
        assert_eq!(f.vehicle.d_l[0], f.estimate[0]);
        assert!(f.iterations >= 2);
        // a 2×2 correlation matrix with unit diagonal
        assert!((f.correlation[0] - 1.0).abs() < 1e-12 && (f.correlation[3] - 1.0).abs() < 1e-12);
        assert!(f.correlation[1].abs() < 1.0 && f.correlation[1] == f.correlation[2]);
    }

    /// The weights are the channels' noise scales: data off the model by ±σ_ch in every
    /// channel (alternating, zero mean) leave weighted residuals of ±1, so ŝ ≈ 1 whatever
    /// the σ_ch — a fit that ignored or misapplied the weights would report ŝ far from 1.
    #[test]
    fn the_residual_scale_is_measured_in_units_of_each_channels_noise() {
        let (plant, mut exp) = experiment();
        let sigma = Vector6::new(0.01, 0.02, 0.005, 0.001, 0.002, 0.003);
        exp.nu_sigma = sigma;
        for (k, y) in exp.nu_measured.iter_mut().enumerate() {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            *y += sigma * sign;
        }
        let f = fit(&plant, &exp, &[Parameter::DL(0)], &FitOptions::default()).unwrap();
        // 300 residuals of ±1, one parameter fitted: ŝ² = 300/299 up to what the fit absorbs
        assert!(
            (f.residual_scale - 1.0).abs() < 0.02,
            "ŝ = {}",
            f.residual_scale
        );
        // and the zero-mean perturbation leaves the estimate where the truth is, within its error
        let truth = plant.params().d_l[0];
        assert!(
            (f.estimate[0] - truth).abs() < 3.0 * f.std_error[0],
            "{} ± {}",
            f.estimate[0],
            f.std_error[0]
        );
    }

    #[test]
    fn a_parameter_the_data_cannot_see_is_reported_not_guessed() {
        let (plant, exp) = experiment();
        let q = [Parameter::DL(0), Parameter::DL(0)];
        assert_eq!(
            fit(&plant, &exp, &q, &FitOptions::default()),
            Err(IdentifyError::NotIdentifiable { rank: 1, n: 2 })
        );
    }

    /// The reported covariance against an independent computation: the weighted Jacobian of
    /// ν(t_k) by central differences of whole trajectories, ŝ² from the residuals of a
    /// simulation at the estimate, (JᵀJ)⁻¹ by hand for two parameters.
    #[test]
    fn standard_errors_correlation_and_condition_match_finite_differences() {
        let (plant, mut exp) = experiment();
        let sigma = Vector6::new(0.01, 0.02, 0.005, 0.001, 0.002, 0.003);
        exp.nu_sigma = sigma;
        for (k, y) in exp.nu_measured.iter_mut().enumerate() {
            // a deterministic, zero-mean perturbation of a few σ
            let a = ((k * 7919) % 13) as f64 / 6.0 - 1.0;
            *y += sigma * (2.0 * a);
        }
        let q = [Parameter::DL(0), Parameter::DQ(0)];
        let f = fit(&plant, &exp, &q, &FitOptions::default()).unwrap();
        let est = f.vehicle.clone();
        let nu_at = |p: &VehicleParams| {
            let pl = plant.with_params(p.clone().validated("fd").unwrap());
            sensitivity::trajectory(&pl, &exp.x0, &exp.inputs, exp.dt, &q[..1])
                .unwrap()
                .states
        };
        let base = nu_at(&est);
        let n = exp.nu_measured.len();
        let (mut rss, mut jt) = (0.0, vec![[0.0; 2]; 6 * n]);
        for k in 0..n {
            for ch in 0..6 {
                let r = (exp.nu_measured[k][ch] - base[k + 1][6 + ch]) / sigma[ch];
                rss += r * r;
            }
        }
        for (c, qq) in q.iter().enumerate() {
            let v = qq.value(&est);
            let h = 1e-6 * v;
            let (mut pp, mut pm) = (est.clone().into_inner(), est.clone().into_inner());
            qq.set(&mut pp, v + h);
            qq.set(&mut pm, v - h);
            let (sp, sm) = (nu_at(&pp), nu_at(&pm));
            for k in 0..n {
                for ch in 0..6 {
                    jt[6 * k + ch][c] =
                        (sp[k + 1][6 + ch] - sm[k + 1][6 + ch]) / (2.0 * h) / sigma[ch];
                }
            }
        }
        let (mut a, mut b, mut d) = (0.0, 0.0, 0.0);
        for row in &jt {
            a += row[0] * row[0];
            b += row[0] * row[1];
            d += row[1] * row[1];
        }
        let det = a * d - b * b;
        let s2 = rss / (6 * n - 2) as f64;
        let (se0, se1) = ((s2 * d / det).sqrt(), (s2 * a / det).sqrt());
        let corr = -b / (a * d).sqrt();
        // central differences with h = 1e-6·θ: O(h²) truncation, ~1e-9 relative rounding
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-5 * y.abs();
        assert!(
            (f.residual_scale - s2.sqrt()).abs() < 1e-9,
            "{} vs {}",
            f.residual_scale,
            s2.sqrt()
        );
        assert!(
            close(f.std_error[0], se0) && close(f.std_error[1], se1),
            "{:?} vs {se0} {se1}",
            f.std_error
        );
        assert!(
            (f.correlation[1] - corr).abs() < 1e-5,
            "{} vs {corr}",
            f.correlation[1]
        );
        // condition of the column-scaled Jacobian: √(λmax/λmin) of D JᵀJ D, D = diag|θ|
        let (t0, t1) = (f.estimate[0].abs(), f.estimate[1].abs());
        let (sa, sb, sd) = (a * t0 * t0, b * t0 * t1, d * t1 * t1);
        let (tr, dt) = (sa + sd, sa * sd - sb * sb);
        let disc = (tr * tr / 4.0 - dt).sqrt();
        let cond = ((tr / 2.0 + disc) / (tr / 2.0 - disc)).sqrt();
        assert!(
            (f.condition - cond).abs() < 1e-4 * cond,
            "{} vs {cond}",
            f.condition
        );
    }

    /// The stopping rule is relative: one iteration from 30 % above the truth moves the
    /// estimate by about 0.3/1.3 of its value (noise-free data, nearly linear in D_q).
    #[test]
    fn the_reported_step_is_relative_to_the_parameter() {
        let (plant, exp) = experiment();
        let mut start = plant.params().clone().into_inner();
        start.d_q[0] *= 1.3;
        let mut o = FitOptions::default();
        o.max_iterations = 1;
        match fit(
            &plant.with_params(start.validated("start").unwrap()),
            &exp,
            &[Parameter::DQ(0)],
            &o,
        ) {
            Err(IdentifyError::NoConvergence {
                iterations: 1,
                step,
            }) => {
                assert!((step - 0.3 / 1.3).abs() < 0.05, "relative step {step}");
            }
            other => panic!("{other:?}"),
        }
    }

    /// A start so far off that the full Gauss–Newton step raises the cost: the step is halved
    /// until it does not, and the fit still ends at the truth. (From starts where the
    /// iterates press against d_q ≥ 0 — D_l × 10, d_q × 0.1 — the halved steps stall at that
    /// bound and the fit reports NoConvergence rather than an estimate.)
    #[test]
    fn step_halving_recovers_from_a_far_start() {
        let (plant, exp) = experiment();
        let truth = plant.params().clone();
        let mut start = truth.clone().into_inner();
        // (checked: from here the first full step raises the cost; a fit that never halved,
        // or grew the step, ends in NoConvergence at the first iteration)
        start.d_l[0] *= 0.05;
        start.d_q[0] *= 10.0;
        let q = [Parameter::DL(0), Parameter::DQ(0)];
        let mut o = FitOptions::default();
        o.max_iterations = 200;
        let f = fit(
            &plant.with_params(start.validated("start").unwrap()),
            &exp,
            &q,
            &o,
        )
        .unwrap();
        at_truth(&f, &truth);
    }

    /// Nothing excited: the vehicle stays at rest, every sensitivity is exactly zero, and the
    /// rank is 0 — not a fit of noise.
    #[test]
    fn an_experiment_that_excites_nothing_identifies_nothing() {
        let (plant, mut exp) = experiment();
        let rest = PlantState::at_rest(plant.params());
        exp.inputs = vec![PlantInput::default(); 20];
        exp.nu_measured = vec![rest.nu; 20];
        assert_eq!(
            fit(&plant, &exp, &[Parameter::DL(0)], &FitOptions::default()),
            Err(IdentifyError::NotIdentifiable { rank: 0, n: 1 })
        );
    }

    /// The rank threshold is relative to the largest singular value: with very precise data
    /// (σ = 1e-9, a Jacobian of ~1e9) two copies of one parameter are still one direction.
    #[test]
    fn the_rank_threshold_scales_with_the_jacobian() {
        let (plant, mut exp) = experiment();
        exp.nu_sigma = Vector6::from_element(1e-9);
        assert_eq!(
            fit(
                &plant,
                &exp,
                &[Parameter::DL(0), Parameter::DL(0)],
                &FitOptions::default()
            ),
            Err(IdentifyError::NotIdentifiable { rank: 1, n: 2 })
        );
    }

    #[test]
    fn malformed_experiments_and_options_are_errors() {
        let (plant, exp) = experiment();
        let q = [Parameter::DL(0)];
        let o = FitOptions::default();
        let mut e = exp.clone();
        e.nu_measured.pop();
        assert!(matches!(
            fit(&plant, &e, &q, &o),
            Err(IdentifyError::Experiment(_))
        ));
        let mut e = exp.clone();
        e.nu_sigma[3] = 0.0;
        assert!(matches!(
            fit(&plant, &e, &q, &o),
            Err(IdentifyError::Experiment(_))
        ));
        let mut e = exp.clone();
        e.nu_measured[7][2] = f64::NAN;
        assert!(matches!(
            fit(&plant, &e, &q, &o),
            Err(IdentifyError::Experiment(_))
        ));
        for (it, tol) in [
            (0, 1e-9),
            (MAX_ITERATIONS + 1, 1e-9),
            (10, 0.0),
            (10, f64::NAN),
        ] {
            let mut o = FitOptions::default();
            o.max_iterations = it;
            o.tolerance = tol;
            assert!(
                matches!(fit(&plant, &exp, &q, &o), Err(IdentifyError::Options(_))),
                "{it} {tol}"
            );
        }
        let mut o = FitOptions::default();
        o.max_iterations = MAX_ITERATIONS;
        assert!(
            fit(&plant, &exp, &q, &o).is_ok(),
            "the bound itself is accepted"
        );
    }
}
