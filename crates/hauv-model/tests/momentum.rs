//! Two independent algorithms agree: the corrected rigid-body forces equal the exact time
//! derivative (dual numbers) of the momentum of hull + battery + ballast water.

mod common;

use common::{Cubic, cubic, tol};
use hauv_model::corrected::momentum;
use hauv_model::{Epsilon, ModelForm, cog_rate, mass_distribution, neglected_dynamics, rigid_body};
use nalgebra::{Vector3, Vector6};
use num_dual::Dual64;
use proptest::prelude::*;

/// A random smooth trajectory of ν(t), x_p(t), ε_b(t).
#[derive(Debug, Clone)]
struct Trajectory {
    nu: [Cubic; 6],
    xp: Cubic,
    eb: Cubic,
}

fn trajectory() -> impl Strategy<Value = Trajectory> {
    (
        prop::array::uniform3(cubic(1.0)),
        prop::array::uniform3(cubic(0.3)),
        cubic(0.05),
        cubic(0.5),
    )
        .prop_map(|(v, w, xp, eb)| Trajectory {
            nu: [v[0], v[1], v[2], w[0], w[1], w[2]],
            xp,
            eb: Cubic([eb.0[0].abs() + 0.1, eb.0[1], eb.0[2], eb.0[3]]),
        })
}

/// Generalised rigid-body force from the momentum balance of the paper's Eq. 2 derivation
/// (dl/dt = F in NED, body components):  F = l̇ + ω∧l,  M = ḣ_o + ω∧h_o + v∧l.
fn force_from_momentum(p: &hauv_model::VehicleParams, tr: &Trajectory, t: f64) -> Vector6<f64> {
    let td = Dual64::new(t, 1.0);
    let nu = Vector6::from_fn(|i, _| tr.nu[i].at(td));
    let eps = Epsilon::new(
        Vector3::new(
            tr.xp.at(td),
            Dual64::from(p.eps_p_mid[1]),
            Dual64::from(p.eps_p_mid[2]),
        ),
        tr.eb.at(td),
    );
    let eps_dot = Epsilon::new(
        Vector3::new(tr.xp.rate().at(td), Dual64::from(0.0), Dual64::from(0.0)),
        tr.eb.rate().at(td),
    );
    let (l, h) = momentum(p, &nu, &eps, &eps_dot);
    let re = |x: &Vector3<Dual64>| x.map(|d| d.re);
    let der = |x: &Vector3<Dual64>| x.map(|d| d.eps);
    let v = Vector3::new(nu[0].re, nu[1].re, nu[2].re);
    let w = Vector3::new(nu[3].re, nu[4].re, nu[5].re);
    let f = der(&l) + w.cross(&re(&l));
    let m = der(&h) + w.cross(&re(&h)) + v.cross(&re(&l));
    Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

struct Model {
    terms: [Vector6<f64>; 4],
}

fn model_force(
    p: &hauv_model::VehicleParams,
    form: ModelForm,
    tr: &Trajectory,
    t: f64,
    with_fm: bool,
) -> Model {
    let nu = Vector6::from_fn(|i, _| tr.nu[i].value(t));
    let nu_dot = Vector6::from_fn(|i, _| tr.nu[i].rate().value(t));
    let eps = Epsilon::new(
        Vector3::new(tr.xp.value(t), p.eps_p_mid[1], p.eps_p_mid[2]),
        tr.eb.value(t),
    );
    let eps_dot = Epsilon::new(
        Vector3::new(tr.xp.rate().value(t), 0.0, 0.0),
        tr.eb.rate().value(t),
    );
    let eps_ddot = Epsilon::new(
        Vector3::new(tr.xp.rate().rate().value(t), 0.0, 0.0),
        tr.eb.rate().rate().value(t),
    );
    let rb = rigid_body(p, form, &nu, &eps);
    let fm = if with_fm {
        neglected_dynamics(p, form, &nu, &eps, &eps_dot, &eps_ddot)
    } else {
        Vector6::zeros()
    };
    Model {
        terms: [rb.m_rb * nu_dot, rb.c_rb * nu, rb.t * eps_dot.stacked(), fm],
    }
}

impl Model {
    fn total(&self) -> Vector6<f64> {
        self.terms.iter().sum()
    }
    fn scale(&self) -> f64 {
        self.terms.iter().map(|x| x.amax()).fold(0.0, f64::max)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn corrected_rigid_body_is_the_momentum_rate(p in common::params(), tr in trajectory(), t in -1.0f64..1.0) {
        let exact = force_from_momentum(&p, &tr, t);
        let model = model_force(&p, ModelForm::Corrected, &tr, t, true);
        let err = (model.total() - exact).amax();
        // Same physics by two routes (matrices vs. body-by-body momentum + dual numbers):
        // they agree to rounding of the largest term.
        prop_assert!(err <= tol(model.scale()), "err {err:e}, scale {:e}", model.scale());
        // Guard: the trajectory really exercises the moving masses (ṙ_g ≠ 0) and the F_m term.
        let eps = Epsilon::new(Vector3::new(tr.xp.value(t), p.eps_p_mid[1], p.eps_p_mid[2]), tr.eb.value(t));
        let eps_dot = Epsilon::new(Vector3::new(tr.xp.rate().value(t), 0.0, 0.0), tr.eb.rate().value(t));
        let (rg_dot, _) = cog_rate(&p, &eps, &eps_dot);
        prop_assume!(rg_dot.norm() > 1e-6 && model.terms[3].amax() > 1e-6);
        // and without F_m the identity fails by exactly F_m
        let no_fm = model_force(&p, ModelForm::Corrected, &tr, t, false);
        prop_assert!(((no_fm.total() - exact) + model.terms[3]).amax() <= tol(model.scale()));
    }

    #[test]
    fn corrected_mass_and_coriolis_are_consistent(p in common::params(), nu in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0) {
        // For fixed ε the corrected model is Fossen's standard form (the paper's remark after
        // Eq. 5): M_RB from the mass distribution, C_RB(ν)ν = (ω∧p₁, ω∧p₂ + v∧p₁), p = M_RB ν.
        let eps = common::eps_in(&p, sx, sb);
        let md = mass_distribution(&p, &eps);
        let rb = rigid_body(&p, ModelForm::Corrected, &nu, &eps);
        let m = rb.m_rb;
        let pm = m * nu;
        let v = Vector3::new(nu[0], nu[1], nu[2]);
        let w = Vector3::new(nu[3], nu[4], nu[5]);
        let p1 = Vector3::new(pm[0], pm[1], pm[2]);
        let p2 = Vector3::new(pm[3], pm[4], pm[5]);
        let cn = rb.c_rb * nu;
        let f = w.cross(&p1);
        let mo = w.cross(&p2) + v.cross(&p1);
        prop_assert!((cn - Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z)).amax() <= tol(pm.amax()));
        prop_assert!((m.fixed_view::<3, 3>(0, 0).into_owned() - nalgebra::Matrix3::identity() * md.m).amax() == 0.0);
        // C_RB is skew-symmetric (exactly: the entries are copies and negations)
        prop_assert!((rb.c_rb + rb.c_rb.transpose()).amax() == 0.0);
    }
}

#[test]
fn printed_rigid_body_misses_the_relative_motion_terms() {
    // The quasi-static printed model is not the momentum rate: a fixed, reviewable witness
    // (the verifier measures the gap over |ṙ_g|). Fixture avoids zeros and symmetric values.
    let p = hauv_model::VehicleParams::folaga();
    let tr = Trajectory {
        nu: [
            Cubic([1.1, 0.2, -0.1, 0.03]),
            Cubic([0.13, -0.05, 0.02, 0.0]),
            Cubic([-0.07, 0.04, 0.0, 0.01]),
            Cubic([0.03, 0.01, 0.0, 0.0]),
            Cubic([-0.05, 0.02, 0.01, 0.0]),
            Cubic([0.11, -0.03, 0.0, 0.0]),
        ],
        xp: Cubic([0.01, 0.0007, 0.0, 0.0]),
        eb: Cubic([0.4, 0.02, 0.0, 0.0]),
    };
    let exact = force_from_momentum(&p, &tr, 0.3);
    let printed = model_force(&p, ModelForm::AsPrinted, &tr, 0.3, true).total();
    let corrected = model_force(&p, ModelForm::Corrected, &tr, 0.3, true).total();
    assert!((corrected - exact).amax() < 1e-12);
    // the printed point-mass inertia alone misses the hull's pitch inertia (~6 kg m²) × q̇
    assert!(
        (printed - exact).amax() > 1e-3,
        "{:e}",
        (printed - exact).amax()
    );
}
