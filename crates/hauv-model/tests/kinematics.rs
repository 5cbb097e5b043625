//! S(·), R_b^n and J(η): structural properties on random inputs.

mod common;

use approx::assert_relative_eq;
use hauv_model::{
    ModelError, jacobian, jacobian_inverse, rotation_body_to_ned, skew, skew_as_printed,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use proptest::prelude::*;

proptest! {
    #[test]
    fn skew_is_the_cross_product(x in prop::array::uniform3(-10.0f64..10.0), y in prop::array::uniform3(-10.0f64..10.0)) {
        let (x, y) = (Vector3::from(x), Vector3::from(y));
        let s = skew(&x);
        // S(x)y and x∧y are the same six products: equal up to one rounding per entry.
        prop_assert!((s * y - x.cross(&y)).norm() <= 4.0 * f64::EPSILON * x.norm() * y.norm());
        prop_assert!((s + s.transpose()).norm() == 0.0);
        // and −S(y)x = x∧y, as Section II states
        prop_assert!((-skew(&y) * x - x.cross(&y)).norm() <= 4.0 * f64::EPSILON * x.norm() * y.norm());
    }

    #[test]
    fn rotation_is_orthonormal(eta in common::eta()) {
        let r = rotation_body_to_ned(&eta);
        // nine products of unit-size sines and cosines: a few eps
        prop_assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-14);
        prop_assert!((r.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn jacobian_inverse_is_the_inverse(eta in common::eta()) {
        let j = jacobian(&eta).unwrap();
        let ji = jacobian_inverse(&eta).unwrap();
        // entries grow like 1/cos θ ≤ 5.8 at |θ| < 80°: eps × that, times a few products
        let scale = 1.0 / eta[4].cos().abs();
        prop_assert!((j * ji - Matrix6::identity()).norm() < 20.0 * f64::EPSILON * scale * scale);
        prop_assert!((ji * j - Matrix6::identity()).norm() < 20.0 * f64::EPSILON * scale * scale);
    }

    #[test]
    fn jacobian_maps_body_rates_to_euler_rates(eta in common::eta(), w in prop::array::uniform3(-1.0f64..1.0)) {
        // Independent check of T_Θ: R(Θ + T_Θ ω h) ≈ R(Θ) exp(S(ω) h), i.e. Ṙ = R S(ω),
        // by central differences (error O(h²) ≈ 1e-10 with h = 1e-5, plus roundoff eps/h).
        let h = 1e-5;
        let nu = Vector6::new(0.0, 0.0, 0.0, w[0], w[1], w[2]);
        let rate = jacobian(&eta).unwrap() * nu;
        let r_plus = rotation_body_to_ned(&(eta + rate * h));
        let r_minus = rotation_body_to_ned(&(eta - rate * h));
        let r_dot = (r_plus - r_minus) / (2.0 * h);
        let expected = rotation_body_to_ned(&eta) * skew(&Vector3::from(w));
        let scale = 1.0 / eta[4].cos().powi(2);
        prop_assert!((r_dot - expected).norm() < 1e-8 * scale, "{}", (r_dot - expected).norm());
    }
}

#[test]
fn printed_skew_is_not_the_cross_product() {
    // Section II prints S(x) with x₁ and x₃ swapped; it is skew but gives the wrong product.
    let (x, y) = (Vector3::new(1.0, 2.0, 3.0), Vector3::new(0.5, -1.0, 2.0));
    let printed = skew_as_printed(&x);
    assert_eq!(printed + printed.transpose(), Matrix3::zeros());
    assert!((printed * y - x.cross(&y)).norm() > 1.0);
    // but for x₁ = x₃ the two coincide: the garbling is exactly a swap of x₁ and x₃
    let sym = Vector3::new(2.0, -1.0, 2.0);
    assert_relative_eq!(skew_as_printed(&sym), skew(&sym));
}

#[test]
fn pitch_singularity_is_an_error_not_nan() {
    for theta in [
        std::f64::consts::FRAC_PI_2,
        -std::f64::consts::FRAC_PI_2,
        89.995f64.to_radians(),
        f64::NAN,
    ] {
        let eta = Vector6::new(0.0, 0.0, 0.0, 0.1, theta, 0.2);
        match jacobian(&eta) {
            Err(ModelError::PitchSingularity { .. }) => {}
            other => panic!("θ = {theta}: expected PitchSingularity, got {other:?}"),
        }
        assert!(matches!(
            jacobian_inverse(&eta),
            Err(ModelError::PitchSingularity { .. })
        ));
    }
    // 89.9° is still inside the margin (cos 89.9° = 1.7e-3 > 1e-3)
    let eta = Vector6::new(0.0, 0.0, 0.0, 0.0, 89.9f64.to_radians(), 0.0);
    let j = jacobian(&eta).unwrap();
    assert!(j.iter().all(|v| v.is_finite()));
    let msg = jacobian(&Vector6::new(
        0.0,
        0.0,
        0.0,
        0.0,
        89.995f64.to_radians(),
        0.0,
    ))
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("Assumption 3") && msg.contains("89.99"),
        "{msg}"
    );
}

proptest! {
    #[test]
    fn jacobian_inverse_rate_is_the_exact_derivative(eta in common::eta(), nu in common::nu()) {
        // η(t) = η₀ + t J(η₀)ν has η̇(0) = J(η₀)ν: the dual part of J⁻¹(η(t)) at t = 0 is d/dt J⁻¹.
        use num_dual::Dual64;
        let rate = jacobian(&eta).unwrap() * nu;
        let eta_d = Vector6::from_fn(|i, _| Dual64::new(eta[i], rate[i]));
        let exact = jacobian_inverse(&eta_d).unwrap().map(|x| x.eps);
        let formula = hauv_model::jacobian_inverse_rate(&eta, &nu).unwrap();
        // entries are products of unit-size trig terms and rates ≤ |J||ν| ≲ 6: a few eps of that
        prop_assert!((formula - exact).amax() <= 1e-13, "{:e}", (formula - exact).amax());
    }
}

proptest! {
    #[test]
    fn kinematics_with_rates_gives_j_its_inverse_and_the_inverse_rate(eta in common::eta(), nu in common::nu()) {
        // The controller's one-call path builds J, J⁻¹ and d/dt J⁻¹ from one set of sines and
        // cosines, apart from `jacobian`, `jacobian_inverse` and their duals; each is checked
        // against those: J equal to `jacobian`, J⁻¹ a two-sided inverse of it, and d/dt J⁻¹ the
        // dual part of J⁻¹(η(t)) along η̇ = Jν.
        use num_dual::Dual64;
        let (j, j_inv, j_inv_dot) = hauv_model::kinematics_with_rates(&eta, &nu).unwrap();
        let j_ref = jacobian(&eta).unwrap();
        // the same products in the same order
        prop_assert_eq!(j, j_ref);
        // as in jacobian_inverse_is_the_inverse: entries up to 1/cos θ, a few products
        let scale = 1.0 / eta[4].cos().abs();
        prop_assert!((j_inv * j_ref - Matrix6::identity()).norm() < 20.0 * f64::EPSILON * scale * scale);
        prop_assert!((j_ref * j_inv - Matrix6::identity()).norm() < 20.0 * f64::EPSILON * scale * scale);
        let rate = j_ref * nu;
        let eta_d = Vector6::from_fn(|i, _| Dual64::new(eta[i], rate[i]));
        let exact = jacobian_inverse(&eta_d).unwrap().map(|x| x.eps);
        // as in jacobian_inverse_rate_is_the_exact_derivative
        prop_assert!((j_inv_dot - exact).amax() <= 1e-13, "{:e}", (j_inv_dot - exact).amax());
    }
}

proptest! {
    #[test]
    fn one_trig_evaluation_gives_what_the_separate_functions_give(
        p in common::params(),
        eta in common::eta(),
        nu in common::nu(),
        sx in 0.0f64..1.0,
        sb in 0.0f64..1.0,
    ) {
        // The law's one-call path (rotation_and_kinematics_with_rates, model_terms_with_rates)
        // shares one set of sines and cosines between R, J, J⁻¹, d/dt J⁻¹ and the model's terms:
        // bit for bit what the functions that evaluate their own give (rotation_body_to_ned,
        // jacobian, model_terms), in both forms. J⁻¹ and d/dt J⁻¹ themselves are checked
        // against jacobian_inverse and dual numbers above; that the law gets the same triple as
        // kinematics_with_rates holds by construction (that function returns this one's) and
        // is checked only as consistency.
        use hauv_model::{ModelForm, kinematics_with_rates, model_terms, model_terms_with_rates,
            rotation_and_kinematics_with_rates, rotation_body_to_ned};
        let (r, k) = rotation_and_kinematics_with_rates(&eta, &nu).unwrap();
        prop_assert_eq!(r, rotation_body_to_ned(&eta));
        prop_assert_eq!(k.0, jacobian(&eta).unwrap());
        prop_assert_eq!(k, kinematics_with_rates(&eta, &nu).unwrap());
        let eps = common::eps_in(&p, sx, sb);
        for form in [ModelForm::Corrected, ModelForm::AsPrinted] {
            let (t, j_inv, j_inv_dot) = model_terms_with_rates(&*p, form, &eta, &nu, &eps).unwrap();
            prop_assert_eq!(t, model_terms(&*p, form, &eta, &nu, &eps).unwrap());
            prop_assert_eq!((t.j, j_inv, j_inv_dot), k);
        }
    }

    #[test]
    fn block_diagonal_mul_is_the_full_product_on_block_diagonal_matrices(
        eta in common::eta(),
        nu in common::nu(),
        v in prop::array::uniform6(-10.0f64..10.0),
        junk in prop::array::uniform6(-1e3f64..1e3),
    ) {
        // J, J⁻¹, d/dt J⁻¹ and Jᵀ: the two 3×3 products give the 6×6 product's values exactly
        // (the zero blocks add exact zeros); the off-diagonal blocks are never read, so junk
        // written there changes nothing.
        use hauv_model::{block_diagonal_mul, kinematics_with_rates};
        let v = Vector6::from(v);
        let (j, j_inv, j_inv_dot) = kinematics_with_rates(&eta, &nu).unwrap();
        for m in [j, j_inv, j_inv_dot, j.transpose()] {
            let full = m * v;
            let block = block_diagonal_mul(&m, &v);
            // equal as numbers (-0 == +0): the only difference an added zero can make
            prop_assert_eq!(block, full);
            let mut dirty = m;
            for k in 0..3 {
                dirty[(k, 3 + k)] = junk[k];
                dirty[(3 + k, k)] = junk[3 + k];
            }
            prop_assert_eq!(block_diagonal_mul(&dirty, &v), block);
        }
    }
}
