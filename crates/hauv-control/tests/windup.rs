//! Anti-windup (conditional integration, `windup.rs`) checked by what it must achieve, on the
//! backstepping law itself: an integral or adaptation step never moves the demand τ further
//! into a DOF's shortfall, nothing integrates in a passive DOF, and with every DOF actuated and
//! nothing short the paper's update is kept bit for bit.

use hauv_control::{Controller, ControllerSettings, Measurement, RefPoint};
use hauv_model::{Epsilon, IDEAL_SERVICES, Service, VehicleParams, dof_services};
use nalgebra::Vector6;
use proptest::prelude::*;

fn setup(
    eta: [f64; 6],
    eta_d: [f64; 6],
    integral: [f64; 6],
) -> (Controller, RefPoint, Measurement) {
    let p = VehicleParams::folaga();
    let mut ctl = Controller::new(ControllerSettings::default(), p.clone());
    ctl.state.integral = Vector6::from(integral);
    let mut eta = Vector6::from(eta);
    eta[2] += 5.0;
    let mut ed = Vector6::from(eta_d);
    ed[2] += 5.0;
    let r = RefPoint {
        eta: ed,
        eta_dot: Vector6::zeros(),
        eta_ddot: Vector6::zeros(),
    };
    let m = Measurement {
        eta,
        nu: Vector6::zeros(),
        eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()),
        eps_dot: Epsilon::zero(),
    };
    (ctl, r, m)
}

/// τ of the law at the measurement with the controller's current state.
fn tau(ctl: &Controller, r: &RefPoint, m: &Measurement) -> Vector6<f64> {
    ctl.law(&ctl.law_input(r, m)).unwrap().tau
}

fn shortfall() -> impl Strategy<Value = [f64; 6]> {
    // each DOF short in either direction or not at all
    prop::array::uniform6(prop_oneof![Just(0.0), Just(1.0), Just(-1.0)])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// At rest (ν = 0) with β = 0, τ depends on ∫η̃ only through z₁ and α, so the change of τ
    /// over one step of the integral is computed by the law itself, independently of the
    /// windup's first-order map A: in every short, actuated DOF i it never has the sign of the
    /// shortfall sᵢ (up to rounding: 10⁻¹² of τ's size). The Fòlaga's passive roll gets no
    /// integral in its body-frame component.
    #[test]
    fn an_integral_step_never_pushes_a_short_dof_further(
        eta in prop::array::uniform6(-0.6f64..0.6),
        eta_d in prop::array::uniform6(-2.0f64..2.0),
        integral in prop::array::uniform6(-50.0f64..50.0),
        s in shortfall(),
        real in any::<bool>(),
    ) {
        let p = VehicleParams::folaga();
        let (ctl, r, m) = setup(eta, eta_d, integral);
        // the Fòlaga's real services, or a vehicle with every DOF served (still short at times)
        let services = if real { dof_services(&p) } else { IDEAL_SERVICES };
        let mut ctl = ctl.with_services(services);
        let out = ctl.compute(&r, &m).unwrap();
        let before = tau(&ctl, &r, &m);
        let s = Vector6::from(s);
        let int0 = ctl.state.integral;
        ctl.advance_with(&out, &r, &m, &s);
        let after = tau(&ctl, &r, &m);
        let d_tau = after - before;
        let tol = 1e-12 * (1.0 + before.amax());
        for i in 0..6 {
            if ctl.services[i].is_actuated() && s[i] != 0.0 {
                prop_assert!(s[i] * d_tau[i] <= tol,
                    "DOF {i}: Δτ = {} pushes the shortfall {} (held {:?})", d_tau[i], s[i], ctl.state.held);
            }
        }
        // roll (passive): the body-frame roll component of the increment is zero,
        // (J⁻¹ Δ∫)₄ = 0
        if real {
            let j_inv = hauv_model::jacobian_inverse(&m.eta).unwrap();
            let body = j_inv * (ctl.state.integral - int0);
            prop_assert!(body[3].abs() <= 1e-12 * (1.0 + body.amax()), "roll integrated: {}", body[3]);
        }
    }

    /// Adaptation: the step of F = Q(z₂)ᵀβ never has the sign of a DOF's shortfall, and a
    /// passive DOF's β stays zero.
    #[test]
    fn an_adaptation_step_never_pushes_a_short_dof_further(
        eta in prop::array::uniform6(-0.3f64..0.3),
        eta_d in prop::array::uniform6(-0.5f64..0.5),
        s in shortfall(),
        real in any::<bool>(),
    ) {
        let p = VehicleParams::folaga();
        let (ctl, r, m) = setup(eta, eta_d, [0.0; 6]);
        let services = if real { dof_services(&p) } else { IDEAL_SERVICES };
        let mut ctl = ctl.with_services(services);
        let out = ctl.compute(&r, &m).unwrap();
        let s = Vector6::from(s);
        ctl.advance_with(&out, &r, &m, &s);
        // F after the step, at the same z₂
        let l = ctl.settings.fuzzy.rules();
        let mut q = vec![0.0; l];
        for i in 0..6 {
            ctl.settings.fuzzy.q(out.z2[i], &mut q);
            let f: f64 = q.iter().zip(&ctl.state.beta[i * l..(i + 1) * l]).map(|(a, b)| a * b).sum();
            if s[i] != 0.0 {
                prop_assert!(s[i] * f <= 0.0, "DOF {i}: F = {f} pushes the shortfall {}", s[i]);
            }
            if ctl.services[i] == Service::Passive {
                prop_assert!(ctl.state.beta[i * l..(i + 1) * l].iter().all(|b| *b == 0.0));
            }
        }
    }

    /// All six actuated and nothing short: `advance_with` is the paper's `advance`, bit for bit
    /// (every `paper`-mode result is unchanged by the anti-windup).
    #[test]
    fn with_nothing_short_the_update_is_the_papers(
        eta in prop::array::uniform6(-0.6f64..0.6),
        eta_d in prop::array::uniform6(-2.0f64..2.0),
        integral in prop::array::uniform6(-50.0f64..50.0),
    ) {
        let (a, r, m) = setup(eta, eta_d, integral);
        assert_eq!(a.services, IDEAL_SERVICES);
        let mut b = a.clone();
        let mut a = a;
        let out = a.compute(&r, &m).unwrap();
        a.advance(&out, &r, &m);
        b.advance_with(&out, &r, &m, &Vector6::zeros());
        prop_assert_eq!(&a.state, &b.state);
        prop_assert!(a.state.held.integral.iter().chain(&a.state.held.beta).all(|h| !h));
    }
}

/// Nothing short and roll passive (the Fòlaga's services): the shortcut for the paper's case
/// must not be taken — roll still gets no integral and its β is reset — while the β of the
/// other DOF adapt from where they were (not reset), and a held, actuated DOF keeps its β.
#[test]
fn a_passive_dof_is_left_out_even_when_nothing_is_short() {
    let p = VehicleParams::folaga();
    let (ctl, r, m) = setup([0.1, -0.2, 0.3, 0.05, -0.04, 0.2], [0.0; 6], [1.0; 6]);
    let mut ctl = ctl.with_services(dof_services(&p));
    ctl.state.beta.iter_mut().for_each(|b| *b = 1.0);
    let out = ctl.compute(&r, &m).unwrap();
    let int0 = ctl.state.integral;
    ctl.advance_with(&out, &r, &m, &Vector6::zeros());
    let j_inv = hauv_model::jacobian_inverse(&m.eta).unwrap();
    let body = j_inv * (ctl.state.integral - int0);
    assert!(body[3].abs() < 1e-15, "roll integrated: {body}");
    assert!(body[0].abs() > 1e-4, "surge integrates: {body}");
    let l = ctl.settings.fuzzy.rules();
    assert!(
        ctl.state.beta[3 * l..4 * l].iter().all(|b| *b == 0.0),
        "{:?}",
        ctl.state.beta
    );
    for i in [0, 1, 2, 4, 5] {
        let b = &ctl.state.beta[i * l..(i + 1) * l];
        assert!(
            b.iter().all(|x| (x - 1.0).abs() < 0.1 && *x != 0.0),
            "DOF {i}: {b:?}"
        );
    }
    // a held, actuated DOF keeps its β exactly
    let mut short = Vector6::zeros();
    short[0] = -out.z2[0].signum(); // the adaptation would push F₁ that way: held
    let before = ctl.state.beta.clone();
    let out = ctl.compute(&r, &m).unwrap();
    ctl.advance_with(&out, &r, &m, &short);
    assert!(ctl.state.held.beta[0]);
    assert_eq!(&ctl.state.beta[..l], &before[..l]);
}

/// The passive DOF's share of the bookkeeping, computed independently: with roll passive,
/// V_internal = ½ z₁,₄² + ½ M₄₄ z₂,₄² (M of the controller's model), and V₁, V₂ leave roll out.
#[test]
fn the_internal_share_is_the_passive_dofs_quadratic_form() {
    let p = VehicleParams::folaga();
    let (ctl, r, mut m) = setup([0.1, -0.2, 0.3, 0.05, -0.04, 0.2], [0.0; 6], [1.0; 6]);
    m.nu = Vector6::new(0.2, -0.1, 0.05, 0.3, -0.2, 0.1);
    let ctl = ctl.with_services(dof_services(&p));
    let out = ctl.compute(&r, &m).unwrap();
    let t = hauv_model::model_terms(&ctl.params, ctl.settings.form, &m.eta, &m.nu, &m.eps).unwrap();
    let mm = t.mass_matrix();
    let v_int = 0.5 * out.z1[3].powi(2) + 0.5 * mm[(3, 3)] * out.z2[3].powi(2);
    assert!(
        (out.v_internal - v_int).abs() <= 1e-14 * v_int.max(1.0),
        "{} vs {v_int}",
        out.v_internal
    );
    let mut z1a = out.z1;
    z1a[3] = 0.0;
    assert!((out.v1 - 0.5 * z1a.norm_squared()).abs() <= 1e-15);
}

/// The default gains and J(η), J⁻¹(η) at an attitude: the arguments of `integral_increment`
/// that the direct tests hold fixed.
struct Increment {
    k1: Vector6<f64>,
    k2: Vector6<f64>,
    kappa: Vector6<f64>,
    j: nalgebra::Matrix6<f64>,
    j_inv: nalgebra::Matrix6<f64>,
}

impl Increment {
    fn at(eta: &Vector6<f64>) -> Self {
        let s = ControllerSettings::default();
        Increment {
            k1: Vector6::from(s.k1),
            k2: Vector6::from(s.k2),
            kappa: Vector6::from(s.kappa),
            j: hauv_model::jacobian(eta).unwrap(),
            j_inv: hauv_model::jacobian_inverse(eta).unwrap(),
        }
    }

    fn of(
        &self,
        services: &[Service; 6],
        short: &Vector6<f64>,
        e: &Vector6<f64>,
        h: f64,
    ) -> (Vector6<f64>, [bool; 6]) {
        hauv_control::integral_increment(
            services,
            short,
            &self.j,
            &self.j_inv,
            &self.k1,
            &self.k2,
            &self.kappa,
            e,
            h,
        )
    }
}

/// The increment itself, with nothing short: η̃·h exactly when every DOF is served; with roll
/// passive, the body-frame increment J⁻¹d is (J⁻¹η̃)ᵢ·h in the served DOF and 0 in roll (to
/// 10⁻¹² of its size: two 6×6 products).
#[test]
fn the_unheld_increment_is_the_error_times_the_step() {
    let p = VehicleParams::folaga();
    let eta = Vector6::new(3.0, -2.0, 5.0, 0.2, -0.3, 0.9);
    let inc = Increment::at(&eta);
    let j_inv = inc.j_inv;
    let e = Vector6::new(0.3, -0.2, 0.1, 0.04, -0.05, 0.2);
    let h = 0.02;
    let zero = Vector6::zeros();
    let (d, held) = inc.of(&IDEAL_SERVICES, &zero, &e, h);
    assert_eq!(d, e * h);
    assert_eq!(held, [false; 6]);
    let services = dof_services(&p);
    let (d, held) = inc.of(&services, &zero, &e, h);
    assert_eq!(held, [false; 6]);
    let body = j_inv * d;
    let want = j_inv * e * h;
    for i in 0..6 {
        let expect = if services[i].is_actuated() {
            want[i]
        } else {
            0.0
        };
        assert!(
            (body[i] - expect).abs() <= 1e-12 * want.amax(),
            "DOF {i}: {} vs {expect}",
            body[i]
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// What is held is exactly what would push: with the first-order map ∂τ/∂∫η̃ taken from the
    /// law itself by a difference of τ along each component of the integral (exact at ν = 0,
    /// β = 0, where τ is affine in ∫η̃), a component is held if and only if some served, short
    /// DOF i has sᵢ·(∂τᵢ/∂∫_c)·d_c > 0 — not more (a passive DOF's shortfall holds nothing) —
    /// and what is not held is the unheld increment, unchanged. Random gains K₁, K₂, κ and
    /// headings.
    #[test]
    fn exactly_the_components_that_push_are_held(
        eta in prop::array::uniform6(-0.6f64..0.6),
        heading in -3.1f64..3.1,
        eta_d in prop::array::uniform6(-2.0f64..2.0),
        s in shortfall(),
        real in any::<bool>(),
        k1 in prop::array::uniform6(0.05f64..5.0),
        k2 in prop::array::uniform6(0.05f64..5.0),
        kappa in prop::array::uniform6(prop_oneof![Just(0.0), Just(0.01), 0.1f64..2.0]),
    ) {
        let p = VehicleParams::folaga();
        // any heading: beyond ±90° the rotation's diagonal turns negative, where the sum
        // Jᵀ + K₂J⁻¹K₁ is decided by the gains
        let mut eta = eta;
        eta[5] = heading;
        let (mut ctl, r, m) = setup(eta, eta_d, [0.0; 6]);
        // gains of every size, and DOF without integral action (κ = 0: nothing to hold there)
        (ctl.settings.k1, ctl.settings.k2, ctl.settings.kappa) = (k1, k2, kappa);
        let services = if real { dof_services(&p) } else { IDEAL_SERVICES };
        let ctl = ctl.with_services(services);
        let set = &ctl.settings;
        let (k1, k2, kappa) = (Vector6::from(set.k1), Vector6::from(set.k2), Vector6::from(set.kappa));
        let j = hauv_model::jacobian(&m.eta).unwrap();
        let j_inv = hauv_model::jacobian_inverse(&m.eta).unwrap();
        let e = m.eta - r.eta;
        let h = set.sample_time;
        let s = Vector6::from(s);
        let (d0, _) = hauv_control::integral_increment(
            &services, &Vector6::zeros(), &j, &j_inv, &k1, &k2, &kappa, &e, h);
        let (d, held) = hauv_control::integral_increment(
            &services, &s, &j, &j_inv, &k1, &k2, &kappa, &e, h);
        // ∂τ/∂∫ by differences of the law (a unit step: τ is affine in ∫η̃ here)
        let base = tau(&ctl, &r, &m);
        let mut a = nalgebra::Matrix6::zeros();
        for c in 0..6 {
            let mut k = ctl.clone();
            k.state.integral[c] += 1.0;
            a.set_column(c, &(tau(&k, &r, &m) - base));
        }
        for c in 0..6 {
            let col = a.column(c).amax();
            // decisions within rounding of the difference (10⁻⁹ of the column) are not tested
            let ambiguous = (0..6).any(|i| {
                let rel = a[(i, c)].abs() / col.max(f64::MIN_POSITIVE);
                (1e-12..1e-6).contains(&rel)
            });
            prop_assume!(!ambiguous);
            let pushes = (0..6).any(|i| {
                services[i].is_actuated()
                    && s[i] != 0.0
                    && a[(i, c)].abs() > 1e-6 * col
                    && s[i] * a[(i, c)] * d0[c] > 0.0
            });
            prop_assert_eq!(held[c], pushes, "component {}: A col {:?}, d0 {}, s {:?}", c, a.column(c), d0[c], s);
            prop_assert_eq!(d[c], if pushes { 0.0 } else { d0[c] });
        }
    }
}

/// An error component of exactly zero moves nothing and is not reported as held, even in a
/// short DOF; and a shortfall in the passive DOF alone holds nothing.
#[test]
fn a_zero_step_or_a_passive_shortfall_holds_nothing() {
    let p = VehicleParams::folaga();
    let inc = Increment::at(&Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0));
    let h = 0.02;
    // surge short both ways, no surge error: nothing to hold
    for sign in [1.0, -1.0] {
        let mut short = Vector6::zeros();
        short[0] = sign;
        let e = Vector6::new(0.0, 0.1, 0.0, 0.0, 0.0, 0.0);
        let (d, held) = inc.of(&IDEAL_SERVICES, &short, &e, h);
        assert!(!held[0], "{held:?}");
        assert_eq!(d[0], 0.0);
    }
    // only roll (passive) is short, in either direction: every served component integrates
    let services = dof_services(&p);
    let e = Vector6::new(0.3, -0.2, 0.1, 0.04, -0.05, 0.2);
    let (free, _) = inc.of(&services, &Vector6::zeros(), &e, h);
    for sign in [1.0, -1.0] {
        let mut short = Vector6::zeros();
        short[3] = sign;
        let (d, held) = inc.of(&services, &short, &e, h);
        assert_eq!(held, [false; 6], "a passive shortfall held {held:?}");
        assert_eq!(d, free);
    }
}
