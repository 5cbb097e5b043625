//! The backstepping law of Sec. IV checked against what it must satisfy, each computed
//! independently of `backstepping.rs`: the definition of α through J(η) (Eq. 8), α̇ against
//! the exact time derivative of α by dual numbers, the closed-loop error equation of Eq. 11 with
//! the *plant's* ν̇ (its own Coriolis fast path), the Gaussian rules written out, Ṁ by dual
//! numbers, the Lyapunov bookkeeping against its formulas and against the exact V̇₁, and the
//! state update of Eq. 14 and of the ε-loops step by step.

use hauv_control::{
    ControlOutput, Controller, ControllerSettings, EpsLoopSettings, FuzzySettings, LawInput,
    Measurement, PiLoop, RefPoint,
};
use hauv_model::{
    Epsilon, ModelForm, Motion, Plant, PlantState, VehicleParams, jacobian, model_terms,
};
use nalgebra::{Matrix6, Vector3, Vector6};
use num_dual::Dual64;
use proptest::prelude::*;

/// Bound for an identity between O(1)–O(100) sums of products evaluated in f64 by two
/// different orders of operations: a few hundred ulps of the largest term.
fn close(a: &Vector6<f64>, b: &Vector6<f64>, scale: f64) -> bool {
    (a - b).amax() <= 1e-11 * (1.0 + scale)
}

fn vec6(v: [f64; 6]) -> Vector6<f64> {
    Vector6::from(v)
}

/// A moving, pitched, rolled state of the Fòlaga with the internal masses in motion, the
/// controller mid-flight (integral and β non-zero).
#[derive(Debug, Clone)]
struct Case {
    eta: [f64; 6],
    nu: [f64; 6],
    eps_p: f64,
    eps_b: f64,
    eps_dot: [f64; 2],
    eta_d: [f64; 6],
    eta_d_dot: [f64; 6],
    eta_d_ddot: [f64; 6],
    integral: [f64; 6],
    beta: Vec<f64>,
}

fn case() -> impl Strategy<Value = Case> {
    let a6 = |s: f64| prop::array::uniform6(-s..s);
    (
        (a6(1.0), a6(0.5), -0.02f64..0.02, -0.3f64..0.3),
        (prop::array::uniform2(-0.01f64..0.01), a6(1.0), a6(0.3)),
        (a6(0.1), a6(2.0), prop::collection::vec(-5.0f64..5.0, 18)),
    )
        .prop_map(
            |((mut eta, nu, eps_p, eps_b), (eps_dot, eta_d, eta_d_dot), (dd, integral, beta))| {
                eta[2] += 5.0;
                eta[5] *= 3.0;
                let mut eta_d = eta_d;
                eta_d[2] += 5.0;
                Case {
                    eta,
                    nu,
                    eps_p,
                    eps_b,
                    eps_dot,
                    eta_d,
                    eta_d_dot,
                    eta_d_ddot: dd,
                    integral,
                    beta,
                }
            },
        )
}

fn params() -> VehicleParams {
    VehicleParams::folaga()
}

fn settings(mdot: bool) -> ControllerSettings {
    ControllerSettings {
        k1: [0.1, 0.2, 0.3, 0.5, 0.6, 0.7],
        k2: [20.0, 30.0, 35.0, 0.5, 10.0, 11.0],
        kappa: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06],
        mdot_compensation: mdot,
        ..ControllerSettings::default()
    }
}

fn eps_of(c: &Case) -> (Epsilon<f64>, Epsilon<f64>) {
    (
        Epsilon::new(Vector3::new(c.eps_p, 0.0, 0.0), c.eps_b),
        Epsilon::new(Vector3::new(c.eps_dot[0], 0.0, 0.0), c.eps_dot[1] * 0.1),
    )
}

fn input(c: &Case) -> LawInput<'_, f64> {
    let (eps, eps_dot) = eps_of(c);
    LawInput {
        eta_d: vec6(c.eta_d),
        eta_d_dot: vec6(c.eta_d_dot),
        eta_d_ddot: vec6(c.eta_d_ddot),
        eta: vec6(c.eta),
        nu: vec6(c.nu),
        eps,
        eps_dot,
        integral: vec6(c.integral),
        beta: &c.beta,
    }
}

/// η − η_d with the yaw wrapped to (−π, π], written out.
fn eta_tilde(c: &Case) -> Vector6<f64> {
    let mut e = vec6(c.eta) - vec6(c.eta_d);
    let tau = std::f64::consts::TAU;
    e[5] -= tau * (e[5] / tau).round();
    if e[5] <= -std::f64::consts::PI {
        e[5] += tau;
    }
    e
}

/// The Gaussian rules of Sec. IV written out: Q_j = μ_j / Σμ, μ_j = exp(−((z − ξ_j)/σ_j)²).
fn fuzzy_by_hand(f: &FuzzySettings, z2: &Vector6<f64>, beta: &[f64]) -> Vector6<f64> {
    let l = f.xi.len();
    Vector6::from_fn(|i, _| {
        let mu: Vec<f64> = (0..l)
            .map(|j| (-((z2[i] - f.xi[j]) / f.sigma[j]).powi(2)).exp())
            .collect();
        let s: f64 = mu.iter().sum();
        (0..l).map(|j| mu[j] / s * beta[i * l + j]).sum()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Eq. 8 and the definitions of z₁, z₂: J(η)α = η̇_d − K₁z₁ − κη̃, z₁ = η̃ + κ∫η̃,
    /// z₂ = ν − α, η̃̇ = Jν − η̇_d; and 𝓕 is the Gaussian rule base.
    #[test]
    fn alpha_and_the_errors_follow_their_definitions(c in case()) {
        let s = settings(false);
        let ctl = Controller::new(s.clone(), params());
        let law = ctl.law(&input(&c)).unwrap();
        let j = jacobian(&vec6(c.eta)).unwrap();
        let et = eta_tilde(&c);
        let (k1, kappa) = (vec6(s.k1), vec6(s.kappa));
        prop_assert!(close(&law.eta_tilde, &et, 10.0));
        let z1 = et + kappa.component_mul(&vec6(c.integral));
        prop_assert!(close(&law.z1, &z1, 10.0));
        let rhs = vec6(c.eta_d_dot) - k1.component_mul(&z1) - kappa.component_mul(&et);
        prop_assert!(close(&(j * law.alpha), &rhs, 10.0));
        prop_assert!(close(&law.z2, &(vec6(c.nu) - law.alpha), 10.0));
        prop_assert!(close(&law.eta_tilde_dot, &(j * vec6(c.nu) - vec6(c.eta_d_dot)), 10.0));
        prop_assert!(close(&law.fuzzy, &fuzzy_by_hand(&s.fuzzy, &law.z2, &c.beta), 10.0));
        prop_assert_eq!(law.j, j);
    }

    /// α̇ of the law is the exact time derivative of α along any motion with η̇ = J(η)ν,
    /// (∫η̃)˙ = η̃ and the reference's own derivatives: the law on dual numbers differentiates
    /// α itself, an independent computation of the chain rule the law writes out.
    #[test]
    fn alpha_dot_is_the_time_derivative_of_alpha(c in case(), nu_dot in prop::array::uniform6(-1.0f64..1.0)) {
        let ctl = Controller::new(settings(false), params());
        let law = ctl.law(&input(&c)).unwrap();
        let (eps, eps_dot) = eps_of(&c);
        let j = jacobian(&vec6(c.eta)).unwrap();
        let eta_dot = j * vec6(c.nu);
        let et = eta_tilde(&c);
        let d = |x: [f64; 6], dx: Vector6<f64>| Vector6::from_fn(|i, _| Dual64::new(x[i], dx[i]));
        let dual_eps = |e: &Epsilon<f64>, de: &Epsilon<f64>| Epsilon::new(
            Vector3::from_fn(|i, _| Dual64::new(e.p[i], de.p[i])), Dual64::new(e.b, de.b));
        let beta: Vec<Dual64> = c.beta.iter().map(|b| Dual64::from_re(*b)).collect();
        let x = LawInput {
            eta_d: d(c.eta_d, vec6(c.eta_d_dot)),
            eta_d_dot: d(c.eta_d_dot, vec6(c.eta_d_ddot)),
            eta_d_ddot: d(c.eta_d_ddot, Vector6::zeros()),
            eta: d(c.eta, eta_dot),
            nu: d(c.nu, vec6(nu_dot)),
            eps: dual_eps(&eps, &eps_dot),
            eps_dot: dual_eps(&eps_dot, &Epsilon::zero()),
            integral: d(c.integral, et),
            beta: &beta,
        };
        let dual = ctl.law(&x).unwrap();
        let exact = dual.alpha.map(|a| a.eps);
        prop_assert!(close(&law.alpha_dot, &exact, law.alpha_dot.amax()), "{} vs {}", law.alpha_dot, exact);
        // and the values agree with the f64 law
        prop_assert!(close(&dual.tau.map(|t| t.re), &law.tau, law.tau.amax()));
    }

    /// Eq. 11: with the plant's ν̇ under the law's τ (same parameters, no current, no
    /// neglected dynamics, ε̈ = 0), the error dynamics are
    /// M(ν̇ − α̇) = −C z₂ − K₂z₂ − Jᵀz₁ + 𝓕, and −½Ṁz₂ more with the Ṁ compensation.
    /// The plant evaluates C(ν)ν by its own fast path, the test C by model_terms.
    #[test]
    fn closed_loop_error_dynamics_are_those_of_eq11(c in case(), mdot in any::<bool>()) {
        let p = params();
        let s = settings(mdot);
        let ctl = Controller::new(s.clone(), p.clone());
        let x = input(&c);
        let law = ctl.law(&x).unwrap();
        let plant = Plant::new(p.clone().validated("test").unwrap()).with_neglected_dynamics(false);
        let (nu_dot, d) = plant
            .acceleration(
                &Motion {
                    state: PlantState {
                        eta: x.eta,
                        nu: x.nu,
                        eps: x.eps,
                        eps_dot: x.eps_dot,
                    },
                    eps_ddot: Epsilon::zero(),
                },
                &law.tau,
            )
            .unwrap();
        prop_assert_eq!(d, Vector6::zeros());
        let t = model_terms(&p, ModelForm::Corrected, &x.eta, &x.nu, &x.eps).unwrap();
        let m = t.mass_matrix();
        let lhs = m * (nu_dot - law.alpha_dot);
        let mut rhs = -t.coriolis() * law.z2 - vec6(s.k2).component_mul(&law.z2)
            - law.j.transpose() * law.z1
            + law.fuzzy;
        if mdot {
            rhs -= 0.5 * mdot_by_duals(&p, &x.eps, &x.eps_dot) * law.z2;
        }
        prop_assert!(close(&lhs, &rhs, law.tau.amax()), "{lhs} vs {rhs}");
    }

    /// The bookkeeping of `compute`: V₁, V₂, the right-hand side of Eq. 9 (equal to the exact
    /// V̇₁ = z₁ᵀż₁ by dual numbers), the quadratic forms and ϱ.
    #[test]
    fn lyapunov_bookkeeping_matches_its_formulas(c in case()) {
        let p = params();
        let s = settings(false);
        let mut ctl = Controller::new(s.clone(), p.clone());
        ctl.state.integral = vec6(c.integral);
        ctl.state.beta = c.beta.clone();
        let x = input(&c);
        let (r, m) = point_of(&x);
        let out = ctl.compute(&r, &m).unwrap();
        let law = ctl.law(&x).unwrap();
        let (k1, k2) = (vec6(s.k1), vec6(s.k2));
        let (z1, z2) = (law.z1, law.z2);
        let rel = |a: f64, b: f64| (a - b).abs() <= 1e-11 * (1.0 + a.abs() + b.abs());
        prop_assert_eq!(out.tau, law.tau);
        prop_assert!(rel(out.v1, 0.5 * z1.norm_squared()));
        let mm = model_terms(&p, ModelForm::Corrected, &x.eta, &x.nu, &x.eps).unwrap().mass_matrix();
        prop_assert!(rel(out.v2, 0.5 * (z2.transpose() * mm * z2)[0]));
        let q1: f64 = (0..6).map(|i| k1[i] * z1[i] * z1[i]).sum();
        let q2: f64 = (0..6).map(|i| k2[i] * z2[i] * z2[i]).sum();
        let jz: f64 = (0..6).map(|i| z1[i] * (law.j * z2)[i]).sum();
        prop_assert!(rel(out.z1_k1_z1, q1) && rel(out.z2_k2_z2, q2) && rel(out.z1_j_z2, jz));
        prop_assert!(rel(out.rhs9, -q1 + jz));
        // V̇₁ = z₁ᵀż₁ with ż₁ = η̃̇ + κη̃ (the integral's derivative is η̃): Eq. 9 is an identity
        let z1_dot = law.eta_tilde_dot + vec6(s.kappa).component_mul(&law.eta_tilde);
        prop_assert!(rel(out.rhs9, z1.dot(&z1_dot)), "{} vs {}", out.rhs9, z1.dot(&z1_dot));
        prop_assert_eq!(out.rho, 0.1);
        prop_assert_eq!((out.z1, out.z2, out.alpha, out.alpha_dot, out.fuzzy), (z1, z2, law.alpha, law.alpha_dot, law.fuzzy));
        prop_assert_eq!((out.eta_tilde, out.eta_tilde_dot), (law.eta_tilde, law.eta_tilde_dot));
    }
}

fn point_of(x: &LawInput<'_, f64>) -> (RefPoint, Measurement) {
    (
        RefPoint {
            eta: x.eta_d,
            eta_dot: x.eta_d_dot,
            eta_ddot: x.eta_d_ddot,
        },
        Measurement {
            eta: x.eta,
            nu: x.nu,
            eps: x.eps,
            eps_dot: x.eps_dot,
        },
    )
}

/// Ṁ = dM(ε(t))/dt along ε(t) = ε + ε̇t, by dual numbers through model_terms.
fn mdot_by_duals(p: &VehicleParams, eps: &Epsilon<f64>, eps_dot: &Epsilon<f64>) -> Matrix6<f64> {
    let e = Epsilon::new(
        Vector3::from_fn(|i, _| Dual64::new(eps.p[i], eps_dot.p[i])),
        Dual64::new(eps.b, eps_dot.b),
    );
    let z = Vector6::from_element(Dual64::from_re(0.0));
    let mut eta = z;
    eta[2] = Dual64::from_re(5.0);
    model_terms(p, ModelForm::Corrected, &eta, &z, &e)
        .unwrap()
        .mass_matrix()
        .map(|m| m.eps)
}

#[test]
fn mass_matrix_rate_is_the_derivative_of_m_along_epsilon() {
    let p = params();
    let ctl = Controller::new(settings(true), p.clone());
    let eps = Epsilon::new(Vector3::new(0.013, 0.0, 0.0), 0.21);
    let eps_dot = Epsilon::new(Vector3::new(-0.004, 0.0, 0.0), 0.03);
    let m = Measurement {
        eta: Vector6::zeros(),
        nu: Vector6::zeros(),
        eps,
        eps_dot,
    };
    let exact = mdot_by_duals(&p, &eps, &eps_dot);
    let got = ctl.mass_matrix_rate(&m);
    assert!(exact.amax() > 1e-3, "a non-trivial Ṁ");
    assert!((got - exact).amax() <= 1e-14, "{got} vs {exact}");
}

/// The disturbance the controller sees: with the plant's ν̇ under τ (no current, no neglected
/// dynamics), the model force on the same parameters is τ itself.
#[test]
fn model_force_inverts_the_plant() {
    let p = params();
    let ctl = Controller::new(settings(false), p.clone());
    let eta = vec6([1.0, -2.0, 4.0, 0.2, -0.15, 2.5]);
    let nu = vec6([0.8, -0.1, 0.05, 0.1, -0.2, 0.15]);
    let eps = Epsilon::new(Vector3::new(0.01, 0.0, 0.0), -0.1);
    let eps_dot = Epsilon::new(Vector3::new(0.003, 0.0, 0.0), 0.02);
    let tau = vec6([5.0, -1.0, 2.0, 0.1, -0.4, 0.3]);
    let plant = Plant::new(p.validated("test").unwrap()).with_neglected_dynamics(false);
    let (nu_dot, _) = plant
        .acceleration(
            &Motion {
                state: PlantState {
                    eta,
                    nu,
                    eps,
                    eps_dot,
                },
                eps_ddot: Epsilon::zero(),
            },
            &tau,
        )
        .unwrap();
    let m = Measurement {
        eta,
        nu,
        eps,
        eps_dot,
    };
    let f = ctl.model_force(&m, &nu_dot).unwrap();
    assert!(close(&f, &tau, 10.0), "{f} vs {tau}");
}

/// The yaw error is wrapped to (−π, π]: −π maps to π, π stays, 3π/2 is −π/2, and the wrap
/// is a constant shift (α̇ unaffected).
#[test]
fn yaw_error_is_wrapped_to_the_half_open_interval() {
    use std::f64::consts::PI;
    let ctl = Controller::new(settings(false), params());
    let beta = vec![0.0; 18];
    for (psi, psi_d, want) in [
        (0.0, PI, PI),
        (PI, 0.0, PI),
        (1.5 * PI, 0.0, -0.5 * PI),
        (-1.5 * PI, 0.0, 0.5 * PI),
        (3.0, -3.0, 6.0 - 2.0 * PI),
        (0.3, 0.1, 0.3 - 0.1),
    ] {
        let mut eta = Vector6::zeros();
        eta[2] = 5.0;
        eta[5] = psi;
        let mut eta_d = eta;
        eta_d[5] = psi_d;
        let x = LawInput {
            eta_d,
            eta_d_dot: Vector6::zeros(),
            eta_d_ddot: Vector6::zeros(),
            eta,
            nu: Vector6::zeros(),
            eps: Epsilon::zero(),
            eps_dot: Epsilon::zero(),
            integral: Vector6::zeros(),
            beta: &beta,
        };
        let law = ctl.law(&x).unwrap();
        assert!(
            (law.eta_tilde[5] - want).abs() < 1e-12,
            "ψ={psi}, ψd={psi_d}: {} (want {want})",
            law.eta_tilde[5]
        );
    }
}

#[test]
fn a_beta_of_the_wrong_size_is_an_error() {
    let ctl = Controller::new(settings(false), params());
    assert_eq!(ctl.state.beta, vec![0.0; 18]);
    let c = Case {
        eta: [0.0, 0.0, 5.0, 0.0, 0.0, 0.0],
        nu: [0.0; 6],
        eps_p: 0.0,
        eps_b: 0.0,
        eps_dot: [0.0; 2],
        eta_d: [0.0, 0.0, 5.0, 0.0, 0.0, 0.0],
        eta_d_dot: [0.0; 6],
        eta_d_ddot: [0.0; 6],
        integral: [0.0; 6],
        beta: vec![0.0; 17],
    };
    let shape = |found| hauv_model::ModelError::Shape {
        what: "β of the law (6 × L)",
        expected: 18,
        found,
    };
    assert_eq!(ctl.law(&input(&c)), Err(shape(17)));
    let c = Case {
        beta: vec![0.0; 19],
        ..c
    };
    assert_eq!(ctl.law(&input(&c)), Err(shape(19)));
}

/// The normalised Gaussian memberships written out: μⱼ = exp(−((z − ξⱼ)/σⱼ)²), Qⱼ = μⱼ/Σμ.
fn gaussian_memberships(f: &FuzzySettings, z: f64) -> Vec<f64> {
    let mu: Vec<f64> = (0..f.rules())
        .map(|j| (-((z - f.xi[j]) / f.sigma[j]).powi(2)).exp())
        .collect();
    let sum: f64 = mu.iter().sum();
    mu.iter().map(|m| m / sum).collect()
}

fn output_with(z2: Vector6<f64>, eta_tilde: Vector6<f64>) -> ControlOutput {
    let ctl = Controller::new(settings(false), params());
    let (r, m) = rest_point();
    let mut out = ctl.compute(&r, &m).unwrap();
    out.z2 = z2;
    out.eta_tilde = eta_tilde;
    out
}

fn rest_point() -> (RefPoint, Measurement) {
    let mut eta = Vector6::zeros();
    eta[2] = 5.0;
    (
        RefPoint {
            eta,
            eta_dot: Vector6::zeros(),
            eta_ddot: Vector6::zeros(),
        },
        Measurement {
            eta,
            nu: Vector6::zeros(),
            eps: Epsilon::zero(),
            eps_dot: Epsilon::zero(),
        },
    )
}

/// One step of Eq. 14 by hand: β ← β − Δt Γ (Q(z₂)z₂ + σ_m β), then the projection; the
/// integral of η̃ by forward Euler.
#[test]
fn advance_is_one_euler_step_of_the_adaptation_law() {
    let mut s = settings(false);
    s.fuzzy.gamma = [1.0, 2.0, 0.5, 3.0, 0.25, 1.5];
    s.fuzzy.sigma_mod = 0.3;
    s.sample_time = 0.1;
    let mut ctl = Controller::new(s.clone(), params());
    ctl.state.beta = (0..18).map(|k| 0.1 * k as f64 - 0.7).collect();
    ctl.state.integral = vec6([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    let beta0 = ctl.state.beta.clone();
    let z2 = vec6([0.05, -0.1, 0.3, -0.02, 0.15, 0.0]);
    let et = vec6([1.0, -2.0, 0.5, 0.1, -0.3, 0.2]);
    let out = output_with(z2, et);
    let (r, m) = rest_point();
    ctl.advance(&out, &r, &m);
    let want_int = vec6([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]) + et * 0.1;
    assert!((ctl.state.integral - want_int).amax() < 1e-15);
    for i in 0..6 {
        let q = gaussian_memberships(&s.fuzzy, z2[i]);
        for j in 0..3 {
            let b = beta0[3 * i + j];
            let want = b - 0.1 * s.fuzzy.gamma[i] * (q[j] * z2[i] + 0.3 * b);
            assert!(
                (ctl.state.beta[3 * i + j] - want).abs() < 1e-15,
                "β[{i}][{j}] = {} (want {want})",
                ctl.state.beta[3 * i + j]
            );
        }
    }
    // with the projection every β lands in [−b, b], and those inside are unchanged by it
    let mut s2 = s.clone();
    s2.fuzzy.beta_box = Some(0.4);
    let mut boxed = Controller::new(s2, params());
    boxed.state.beta = beta0.clone();
    boxed.state.integral = vec6([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]);
    boxed.advance(&out, &r, &m);
    for (k, (b, free)) in boxed.state.beta.iter().zip(&ctl.state.beta).enumerate() {
        assert_eq!(*b, free.clamp(-0.4, 0.4), "β {k}");
    }
    assert!(boxed.state.beta.iter().any(|b| b.abs() == 0.4));
}

/// `advance` steps β with the memberships at the output's own z₂ (those the law evaluated, which
/// the output carries) on every DOF, and at a changed z₂ where the output was changed after
/// the law: in both cases the Gaussians written out. A moving state, so that no z₂ is zero.
#[test]
fn advance_steps_beta_with_the_memberships_of_the_output_z2() {
    let mut s = settings(false);
    s.fuzzy.gamma = [1.0, 2.0, 0.5, 3.0, 0.25, 1.5];
    s.sample_time = 0.1;
    let (r, mut m) = rest_point();
    m.eta = vec6([0.3, -0.2, 5.4, 0.05, -0.1, 0.2]);
    m.nu = vec6([0.4, -0.1, 0.05, 0.02, -0.03, 0.04]);
    let beta0: Vec<f64> = (0..18).map(|k| 0.05 * k as f64 - 0.4).collect();
    let fresh = || {
        let mut c = Controller::new(s.clone(), params());
        c.state.beta = beta0.clone();
        c
    };
    let step = |z2: &Vector6<f64>, beta: &[f64]| -> Vec<f64> {
        let mut want = Vec::new();
        for i in 0..6 {
            let q = gaussian_memberships(&s.fuzzy, z2[i]);
            for j in 0..3 {
                want.push(beta[3 * i + j] - 0.1 * s.fuzzy.gamma[i] * (q[j] * z2[i]));
            }
        }
        want
    };
    // 1e-15: the same Gaussians, shifted by the smallest exponent in the law (a few ulps of
    // |β| < 1)
    let agree = |got: &[f64], want: &[f64], what: &str| {
        for (k, (g, w)) in got.iter().zip(want).enumerate() {
            assert!((g - w).abs() < 1e-15, "{what}: β[{k}] = {g} (want {w})");
        }
    };
    let mut ctl = fresh();
    let out = ctl.compute(&r, &m).unwrap();
    assert!(out.z2.iter().all(|z| z.abs() > 1e-4), "z₂ = {:?}", out.z2);
    ctl.advance(&out, &r, &m);
    agree(&ctl.state.beta, &step(&out.z2, &beta0), "the law's z₂");
    // one DOF's z₂ changed after the law: that DOF at its new z₂, the others as before
    let mut changed = out.clone();
    changed.z2[1] += 0.25;
    let mut ctl = fresh();
    ctl.advance(&changed, &r, &m);
    agree(&ctl.state.beta, &step(&changed.z2, &beta0), "a changed z₂");
    assert_ne!(ctl.state.beta[3..6], step(&out.z2, &beta0)[3..6]);
}

/// The ε-loops inside `compute` and `advance`: depth error → ballast rate, pitch error →
/// battery rate with the negative sign (nose up needs the battery aft), clamped to the servo
/// limits of the controller's parameters; the PI integrals advance by the errors.
#[test]
fn eps_loops_command_the_servos_with_the_documented_signs() {
    let p = params();
    let mut s = settings(false);
    s.eps_loops = EpsLoopSettings {
        kp_depth: 0.001,
        ki_depth: 0.0002,
        kp_pitch: 0.002,
        ki_pitch: 0.0003,
    };
    let mut ctl = Controller::new(s.clone(), p.clone());
    ctl.state.pi_depth = PiLoop { integral: 1.5 };
    ctl.state.pi_pitch = PiLoop { integral: -2.0 };
    let (mut r, mut m) = rest_point();
    m.eta[2] = 5.2;
    m.eta[4] = -0.05;
    r.eta[2] = 5.7; // half a metre too shallow: take water
    r.eta[4] = 0.05; // 0.1 rad more nose up wanted
    let out = ctl.compute(&r, &m).unwrap();
    let b: f64 = 0.001 * 0.5 + 0.0002 * 1.5;
    let pr: f64 = 0.002 * 0.1 + 0.0003 * -2.0;
    assert!(b.abs() < p.eps_b_rate_max && pr.abs() < p.eps_p_rate_max);
    assert!(
        (out.eps_cmd.b_rate - b).abs() < 1e-18,
        "{}",
        out.eps_cmd.b_rate
    );
    assert!(
        (out.eps_cmd.p_rate + pr).abs() < 1e-18,
        "{}",
        out.eps_cmd.p_rate
    );
    assert_eq!(out.eps_saturated, (false, false));
    let dt = s.sample_time;
    ctl.advance(&out, &r, &m);
    assert!((ctl.state.pi_depth.integral - (1.5 + 0.5 * dt)).abs() < 1e-15);
    assert!((ctl.state.pi_pitch.integral - (-2.0 + 0.1 * dt)).abs() < 1e-15);
    // saturation: a large error clamps each command at its servo limit
    r.eta[2] = 500.0;
    r.eta[4] = -1.0;
    let out = ctl.compute(&r, &m).unwrap();
    assert_eq!(out.eps_saturated, (true, true));
    assert_eq!(out.eps_cmd.b_rate, p.eps_b_rate_max);
    assert_eq!(out.eps_cmd.p_rate, p.eps_p_rate_max);
}

#[test]
fn pi_saturates_strictly_beyond_the_limit_and_stops_integrating_outwards() {
    let pi = PiLoop { integral: 0.0 };
    assert_eq!(pi.output(1.0, 0.5, 1.0, 0.5), (0.5, false), "at the limit");
    assert_eq!(pi.output(1.0, 0.6, 1.0, 0.5), (0.5, true));
    assert_eq!(pi.output(-1.0, 0.6, 1.0, 0.5), (-0.5, true));
    let pi = PiLoop { integral: 2.0 };
    assert_eq!(pi.output(0.1, 1.0, 0.1, 1.0), (0.1 + 0.2, false));
    // saturated high and the error pushing higher: hold
    let mut held = PiLoop { integral: 10.0 };
    held.advance(0.5, 1.0, 1.0, 1.0, 0.1);
    assert_eq!(held.integral, 10.0);
    // saturated high but the error pulling back: integrate
    let mut back = PiLoop { integral: 10.0 };
    back.advance(-0.5, 1.0, 1.0, 1.0, 0.1);
    assert_eq!(back.integral, 10.0 - 0.05);
    // not saturated: integrate
    let mut free = PiLoop { integral: 0.0 };
    free.advance(0.5, 1.0, 1.0, 1.0, 0.1);
    assert_eq!(free.integral, 0.05);
}

/// Eq. 12, 15, 16 as written in the paper, on numbers worked by hand.
#[test]
fn right_hand_sides_of_eq12_15_16() {
    let mut out = output_with(vec6([1.0, -2.0, 0.0, 0.5, 0.0, 0.0]), Vector6::zeros());
    out.z1 = vec6([3.0, 0.0, 0.0, 0.0, 4.0, 0.0]); // ‖z₁‖ = 5
    out.z2_k2_z2 = 7.0;
    out.z1_j_z2 = 2.0;
    out.fuzzy = vec6([0.5, 1.0, 9.0, 2.0, 0.0, 0.0]);
    out.rho = 0.25;
    let d = vec6([0.25, -1.0, 3.0, 1.0, 0.0, 0.0]);
    // z₂·(𝓕 − d) = 1·0.25 − 2·2 + 0.5·1 = −3.25
    assert_eq!(out.rhs12(&d), -7.0 - 3.25 - 2.0);
    let omega = vec6([1.0, 0.5, 10.0, 2.0, 0.0, 0.0]);
    // Σ|z₂ᵢ|ωᵢ = 1 + 1 + 1 = 3
    assert_eq!(out.rhs15(&omega), -7.0 + 3.0 - 2.0);
    // ‖z‖ = √(25 + 5.25), φ = 6·10
    let z = (25.0f64 + 5.25).sqrt();
    assert!((out.rhs16(&omega) - z * (60.0 - 0.25 * z)).abs() < 1e-12);
}

#[test]
fn rho_is_the_smallest_gain_of_either_stage() {
    let mut s = settings(false);
    assert_eq!(s.rho(), 0.1);
    s.k2[3] = 0.05;
    assert_eq!(s.rho(), 0.05);
    s.k1[5] = 0.01;
    assert_eq!(s.rho(), 0.01);
}

/// Every field of the settings is checked at its boundary, and the message names it.
#[test]
fn settings_are_validated_field_by_field() {
    let ok = ControllerSettings::default();
    assert_eq!(ok.validate(), Ok(()));
    let bad = |f: &dyn Fn(&mut ControllerSettings), field: &str| {
        let mut s = ok.clone();
        f(&mut s);
        let e = s.validate().expect_err(field);
        assert_eq!(e.field, field, "{e} should name {field}");
    };
    let good = |f: &dyn Fn(&mut ControllerSettings)| {
        let mut s = ok.clone();
        f(&mut s);
        assert_eq!(s.validate(), Ok(()));
    };
    for i in 0..6 {
        bad(&|s| s.k1[i] = 0.0, &format!("k1[{i}]"));
        bad(&|s| s.k2[i] = -1.0, &format!("k2[{i}]"));
        bad(&|s| s.kappa[i] = f64::NAN, &format!("kappa[{i}]"));
        bad(&|s| s.k1[i] = f64::INFINITY, &format!("k1[{i}]"));
        good(&|s| s.kappa[i] = 1e-300);
        // K₁ and K₂ within [MIN_GAIN, MAX_GAIN] (they set ϱ); κ up to MAX_GAIN
        use hauv_control::{MAX_GAIN, MIN_GAIN};
        good(&|s| s.k1[i] = MIN_GAIN);
        good(&|s| s.k2[i] = MAX_GAIN);
        good(&|s| s.kappa[i] = MAX_GAIN);
        bad(&|s| s.k1[i] = MIN_GAIN * (1.0 - 1e-12), &format!("k1[{i}]"));
        bad(&|s| s.k2[i] = 5e-324, &format!("k2[{i}]"));
        bad(&|s| s.k2[i] = MAX_GAIN * (1.0 + 1e-12), &format!("k2[{i}]"));
        bad(
            &|s| s.kappa[i] = MAX_GAIN * (1.0 + 1e-12),
            &format!("kappa[{i}]"),
        );
        bad(&|s| s.fuzzy.gamma[i] = -1e-300, "fuzzy.gamma");
        bad(&|s| s.fuzzy.gamma[i] = f64::INFINITY, "fuzzy.gamma");
        good(&|s| s.fuzzy.gamma[i] = 0.0);
    }
    bad(&|s| s.sample_time = 0.0, "sample_time");
    bad(&|s| s.sample_time = f64::INFINITY, "sample_time");
    good(&|s| s.sample_time = 1e-9);
    bad(&|s| s.fuzzy.xi.clear(), "fuzzy.sigma");
    bad(&|s| s.fuzzy.sigma.push(0.1), "fuzzy.sigma");
    bad(&|s| s.fuzzy.xi[1] = f64::NEG_INFINITY, "fuzzy.xi");
    bad(&|s| s.fuzzy.sigma[2] = 0.0, "fuzzy.sigma");
    bad(&|s| s.fuzzy.sigma[0] = f64::INFINITY, "fuzzy.sigma");
    bad(&|s| s.fuzzy.sigma_mod = -1e-9, "fuzzy.sigma_mod");
    bad(&|s| s.fuzzy.sigma_mod = f64::NAN, "fuzzy.sigma_mod");
    good(&|s| s.fuzzy.sigma_mod = 0.0);
    bad(&|s| s.fuzzy.beta_box = Some(0.0), "fuzzy.beta_box");
    bad(
        &|s| s.fuzzy.beta_box = Some(f64::INFINITY),
        "fuzzy.beta_box",
    );
    good(&|s| s.fuzzy.beta_box = Some(1e-6));
    let rules = |n: usize| {
        move |s: &mut ControllerSettings| {
            s.fuzzy.xi = (0..n).map(|k| k as f64).collect();
            s.fuzzy.sigma = vec![1.0; n];
        }
    };
    good(&rules(hauv_control::MAX_RULES));
    bad(&rules(hauv_control::MAX_RULES + 1), "fuzzy.xi");
}

/// The normalised firing strengths against the formula, near and far from the centres.
#[test]
fn firing_strengths_are_the_normalised_gaussians() {
    let f = FuzzySettings {
        xi: vec![-0.2, 0.0, 0.3],
        sigma: vec![0.2, 0.1, 0.4],
        ..FuzzySettings::default()
    };
    for z in [-0.5, -0.2, 0.0, 0.07, 0.3, 0.9] {
        let mut q = vec![0.0; 3];
        f.q(z, &mut q);
        let mu: Vec<f64> = (0..3)
            .map(|j| (-((z - f.xi[j]) / f.sigma[j]).powi(2)).exp())
            .collect();
        let s: f64 = mu.iter().sum();
        for j in 0..3 {
            assert!((q[j] - mu[j] / s).abs() < 1e-15, "z={z}: {q:?}");
        }
    }
    // far out every μ underflows: the nearest centre in units of its width takes all
    let mut q = vec![0.0; 3];
    f.q(100.0, &mut q);
    assert_eq!(q, vec![0.0, 0.0, 1.0]);
    // nearer in metres to ξ₀ = −0.2, but nearer in widths to ξ₂ = 0.3 (σ₂ = 0.4)
    f.q(-100.0, &mut q);
    assert_eq!(q, vec![0.0, 0.0, 1.0]);
}
