//! The library path behind `hauv model` on random finite states and parameter sets, including
//! extreme magnitudes: every outcome is either an error or a fully finite result.

use hauv_model::{
    Epsilon, ModelForm, PlantState, VehicleParams, check_state, model_terms, solve_nu_dot,
};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

/// A finite number of any magnitude: mantissa × 10^k, k ∈ [−300, 300].
fn wild() -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, -300i32..300).prop_map(|(m, k)| m * 10f64.powi(k))
}

/// Every value of the model at a state, or the first error.
fn evaluate(p: &VehicleParams, x: &PlantState, tau: &Vector6<f64>) -> Result<Vec<f64>, String> {
    p.clone().validated("proptest").map_err(|e| e.to_string())?;
    check_state(p, x, "proptest").map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for form in [ModelForm::Corrected, ModelForm::AsPrinted] {
        let t = model_terms(p, form, &x.eta, &x.nu, &x.eps).map_err(|e| e.to_string())?;
        t.check_finite().map_err(|e| e.to_string())?;
        let nu_dot = solve_nu_dot(&t, &x.nu, &x.eps, &x.eps_dot, tau, &Vector6::zeros())
            .map_err(|e| e.to_string())?;
        out.extend(nu_dot.iter());
        out.extend(t.mass_matrix().iter());
        out.extend(t.coriolis().iter());
        out.extend(t.d.iter());
        out.extend(t.g.iter());
        out.extend(t.rigid.t.iter());
    }
    Ok(out)
}

#[test]
fn either_an_error_or_every_number_finite() {
    use proptest::test_runner::{Config, TestRunner};
    use std::cell::Cell;
    let strategy = (
        prop::array::uniform8(-30i32..30),
        0usize..8,
        prop::array::uniform6(wild()),
        prop::array::uniform6(wild()),
        (0.0f64..1.0, 0.0f64..1.0),
        prop::array::uniform2(wild()),
        prop::array::uniform6(wild()),
        prop::bool::weighted(0.5),
    );
    let (ok, errors) = (Cell::new(0usize), Cell::new(0usize));
    let mut runner = TestRunner::new(Config::with_cases(4000));
    runner
        .run(
            &strategy,
            |(scale, which, eta, nu, (sx, sb), rates, tau, tame)| {
                // one parameter scaled by 10^(10k), |k| < 30 (or left alone when the draw is 0)
                let mut p = VehicleParams::folaga();
                let k = 10f64.powi(scale[which] * 10);
                match which {
                    0 => p.m_s *= k,
                    1 => p.volume *= k,
                    2 => p.length *= k,
                    3 => p.diameter *= k,
                    4 => p.d_q = p.d_q.map(|d| d * k),
                    5 => p.d_l = p.d_l.map(|d| d * k),
                    6 => p.m_a[1][1] *= k,
                    _ => p.i_s[2][2] *= k,
                }
                let (lo, hi) = p.eps_p_x_range();
                // half the cases keep the pose admissible and only the velocities and τ wild
                let eta = if tame {
                    Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3)
                } else {
                    Vector6::from(eta)
                };
                let x = PlantState {
                    eta,
                    nu: Vector6::from(nu).map(|v| if tame { v.clamp(-5.0, 5.0) } else { v }),
                    eps: Epsilon::new(
                        Vector3::new(lo + sx * (hi - lo), p.eps_p_mid[1], p.eps_p_mid[2]),
                        sb * p.eps_b_max,
                    ),
                    eps_dot: Epsilon::new(
                        Vector3::new(rates[0].clamp(-1e-4, 1e-4), 0.0, 0.0),
                        rates[1].clamp(-0.01, 0.01),
                    ),
                };
                match evaluate(&p, &x, &Vector6::from(tau)) {
                    Err(msg) => {
                        prop_assert!(!msg.is_empty());
                        errors.set(errors.get() + 1);
                    }
                    Ok(values) => {
                        prop_assert!(
                            values.iter().all(|v| v.is_finite()),
                            "a non-finite value passed"
                        );
                        ok.set(ok.get() + 1);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    // not vacuous: both outcomes occur often (τ up to 1e300 overflows; tame states evaluate)
    assert!(
        ok.get() > 200 && errors.get() > 200,
        "ok {} errors {}",
        ok.get(),
        errors.get()
    );
}

/// `ModelTerms::check_finite` names the first term that is not finite, for each of its nine
/// terms and for the mass itself (reported with the first term checked), and passes finite
/// terms: a term it skipped would let `hauv model` print a NaN.
#[test]
fn check_finite_names_each_non_finite_term() {
    use hauv_model::{ModelError, ModelTerms};
    let p = VehicleParams::folaga();
    let eps = Epsilon::new(Vector3::from(p.eps_p_mid), 0.5);
    let (eta, nu) = (
        Vector6::new(1.0, 2.0, 3.0, 0.1, 0.2, 0.3),
        Vector6::new(1.0, 0.1, 0.05, 0.02, 0.03, 0.04),
    );
    let good = model_terms(&p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
    assert_eq!(good.check_finite(), Ok(()));
    type Spoil = fn(&mut ModelTerms<f64>);
    let spoil: [(&str, Spoil); 10] = [
        ("M_RB", |t| t.rigid.m_rb[(2, 4)] = f64::NAN),
        ("C_RB", |t| t.rigid.c_rb[(5, 0)] = f64::INFINITY),
        ("T", |t| t.rigid.t[(3, 1)] = f64::NAN),
        ("M_A", |t| t.m_a[(1, 1)] = f64::NEG_INFINITY),
        ("C_A", |t| t.c_a[(0, 5)] = f64::NAN),
        ("D", |t| t.d[(4, 4)] = f64::INFINITY),
        ("g", |t| t.g[3] = f64::NAN),
        ("J", |t| t.j[(0, 2)] = f64::NAN),
        ("r_g", |t| t.mass.r_g[2] = f64::INFINITY),
        ("M_RB", |t| t.mass.m = f64::NAN),
    ];
    for (name, f) in spoil {
        let mut t = good;
        f(&mut t);
        assert_eq!(
            t.check_finite(),
            Err(ModelError::NonFinite { what: name }),
            "{name}"
        );
    }
}
