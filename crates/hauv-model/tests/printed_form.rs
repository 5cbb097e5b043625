//! The printed rigid body (`ModelForm::AsPrinted`) against the paper's vector equations.
//!
//! `printed.rs` transcribes the *matrix* forms of Eq. 2 and 3 (blocks of S(·) products) and
//! composes T with Eq. 4. Here the same terms come from the *vector* lines above those matrix
//! forms, written with cross products — the ν terms and the (ṙ_g, ṁ) terms of
//!
//!   F_o = m[ω∧(v − r_g∧ω) + v̇ − r_g∧ω̇ + ω∧ṙ_g] + ṁ(v − r_g∧ω)            (Eq. 2)
//!   M_o = m r_g∧(ω∧v) + ω∧(I_o ω) + m r_g∧(ω∧ṙ_g) + ṁ(r_g∧v − r_g∧(r_g∧ω)) + …  (Eq. 3)
//!
//! with the printed I_o = −m S(r_g)² (so I_o ω = −m r_g∧(r_g∧ω)) and Eq. 4's
//! ṙ_g = (m_p/m) ε̇_p + (r_b − r_g)/m ε̇_b, ṁ = ε̇_b. The printed form is kept because it is
//! what the paper says, right or wrong; these tests pin it to the paper's text, not to itself
//! (the plant's term-by-term test builds its reference from the same matrices, so it cannot).

mod common;

use hauv_model::{Epsilon, ModelForm, mass_distribution, rigid_body};
use nalgebra::{Vector3, Vector6};
use proptest::prelude::*;

fn split(x: &Vector6<f64>) -> (Vector3<f64>, Vector3<f64>) {
    (
        Vector3::new(x[0], x[1], x[2]),
        Vector3::new(x[3], x[4], x[5]),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn printed_coriolis_is_the_nu_terms_of_eq_2_and_3(
        p in common::params(), nu in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0,
    ) {
        let eps = common::eps_in(&p, sx, sb);
        let md = mass_distribution(&*p, &eps);
        let (m, rg) = (md.m, md.r_g);
        let (v, w) = split(&nu);
        let f = m * w.cross(&(v - rg.cross(&w)));
        let i_o_w = -m * rg.cross(&rg.cross(&w));
        let mo = m * rg.cross(&w.cross(&v)) + w.cross(&i_o_w);
        let expected = Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z);
        let c = rigid_body(&*p, ModelForm::AsPrinted, &nu, &eps).c_rb;
        // forces of m|ω||v| ≲ 31 kg · 0.9 · 2.4 m/s ≈ 70 N, a few products each: 1e-13 relative
        let scale = expected.amax().max(1.0);
        prop_assert!((c * nu - expected).amax() <= 1e-13 * scale, "{:e}", (c * nu - expected).amax());
    }

    #[test]
    fn printed_actuation_is_the_rate_terms_of_eq_2_and_3_through_eq_4(
        p in common::params(), nu in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0,
        rates in prop::array::uniform4(-1.0f64..1.0),
    ) {
        let eps = common::eps_in(&p, sx, sb);
        let eps_dot = Epsilon::new(
            Vector3::new(rates[0], rates[1], rates[2]) * p.eps_p_rate_max,
            rates[3] * p.eps_b_rate_max,
        );
        let md = mass_distribution(&*p, &eps);
        let (m, rg) = (md.m, md.r_g);
        let (v, w) = split(&nu);
        // Eq. 4, written out
        let m_dot = eps_dot.b;
        let rg_dot = eps_dot.p * (p.m_p / m) + (Vector3::from(p.r_b) - rg) * (eps_dot.b / m);
        let f = m * w.cross(&rg_dot) + m_dot * (v - rg.cross(&w));
        let mo = m * rg.cross(&w.cross(&rg_dot)) + m_dot * (rg.cross(&v) - rg.cross(&rg.cross(&w)));
        let expected = Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z);
        let t = rigid_body(&*p, ModelForm::AsPrinted, &nu, &eps).t;
        let got = t * eps_dot.stacked();
        // rates ≲ 1e-2, products of a few unit-size terms: 1e-13 of the largest (or of 1e-3 N)
        let scale = expected.amax().max(1e-3);
        prop_assert!((got - expected).amax() <= 1e-13 * scale, "{:e}", (got - expected).amax());
    }
}

/// `--form` on the command line and in files: each form parses from the name it serialises
/// to, and anything else is an error that lists both names.
#[test]
fn each_form_parses_from_its_own_name() {
    for form in [ModelForm::AsPrinted, ModelForm::Corrected] {
        let name = serde_json::to_value(form).unwrap();
        let parsed: ModelForm = name.as_str().unwrap().parse().unwrap();
        assert_eq!(parsed, form, "{name}");
    }
    assert_eq!("printed".parse::<ModelForm>(), Ok(ModelForm::AsPrinted));
    let e = "Printed".parse::<ModelForm>().unwrap_err();
    assert!(
        e.contains("`printed` or `corrected`") && e.contains("`Printed`"),
        "{e}"
    );
}
