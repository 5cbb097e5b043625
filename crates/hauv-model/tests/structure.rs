//! Structural properties of the model on random admissible states and parameters.

mod common;

use common::{cubic, tol};
use hauv_model::{
    Epsilon, ModelForm, cog_rate, coriolis_added_mass, damping, mass_distribution, model_terms,
    rigid_body,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use num_dual::Dual64;
use proptest::prelude::*;

proptest! {
    #[test]
    fn mass_matrix_is_spd_over_the_whole_eps_range(p in common::params(), sx in 0.0f64..=1.0, sb in 0.0f64..=1.0) {
        let eps = common::eps_in(&p, sx, sb);
        let m_rb = rigid_body(&p, ModelForm::Corrected, &Vector6::zeros(), &eps).m_rb;
        let m = m_rb + p.m_a_matrix();
        prop_assert!((m - m.transpose()).amax() == 0.0, "M(ε) must be exactly symmetric");
        let lmin = m.symmetric_eigenvalues().min();
        // smallest eigenvalue: the roll inertia (~0.07 kg m²), far above eps·‖M‖ ≈ 1e-14
        prop_assert!(lmin > 1e3 * f64::EPSILON * m.amax(), "λ_min = {lmin:e}");
        // and M_RB alone is a mass matrix too (claim mass.rank, corrected)
        prop_assert!(m_rb.cholesky().is_some());
    }

    #[test]
    fn corners_of_the_eps_box_are_spd(p in common::params()) {
        for (sx, sb) in [(0.0, 0.0), (0.0, 1.0), (1.0, 0.0), (1.0, 1.0)] {
            let eps = common::eps_in(&p, sx, sb);
            let m = rigid_body(&p, ModelForm::Corrected, &Vector6::zeros(), &eps).m_rb + p.m_a_matrix();
            prop_assert!(m.cholesky().is_some(), "corner ({sx}, {sb})");
        }
    }

    #[test]
    fn coriolis_does_no_work(p in common::params(), nu in common::nu(), x in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0) {
        let eps = common::eps_in(&p, sx, sb);
        let c_rb = rigid_body(&p, ModelForm::Corrected, &nu, &eps).c_rb;
        let c = c_rb + coriolis_added_mass(&p.m_a_matrix(), &nu);
        let scale = (c.amax() * nu.amax() * nu.amax()).max(1.0);
        // νᵀCν = 0 is a cancellation of products of size |C||ν|²: 36 roundings of that
        prop_assert!((nu.transpose() * c * nu)[0].abs() <= 64.0 * f64::EPSILON * scale);
        // skew-symmetric: xᵀC(ν)x = 0 for every x, not only x = ν (used in Section IV)
        let sx2 = (c.amax() * x.amax() * x.amax()).max(1.0);
        prop_assert!((x.transpose() * c * x)[0].abs() <= 64.0 * f64::EPSILON * sx2);
        // the printed C_RB also satisfies νᵀCν = 0 (but not xᵀCx = 0)
        let c_pr = rigid_body(&p, ModelForm::AsPrinted, &nu, &eps).c_rb;
        let sp = (c_pr.amax() * nu.amax() * nu.amax()).max(1.0);
        prop_assert!((nu.transpose() * c_pr * nu)[0].abs() <= 64.0 * f64::EPSILON * sp);
    }

    #[test]
    fn damping_dissipates(p in common::params(), nu in common::nu()) {
        prop_assume!(nu.norm() > 1e-3);
        let d = damping(&p, &nu);
        let power = (nu.transpose() * d * nu)[0];
        // lower bound from the smallest linear coefficient alone
        let dl_min = p.d_l.iter().cloned().fold(f64::INFINITY, f64::min);
        prop_assert!(power >= dl_min * nu.norm_squared() * (1.0 - 1e-12));
    }

    #[test]
    fn eq4_is_the_exact_derivative_of_r_g(p in common::params(), xp in cubic(0.05), eb in cubic(0.5), t in -1.0f64..1.0) {
        // r_g(ε(t)) along a trajectory, differentiated by dual numbers, against Eq. 4's map.
        let td = Dual64::new(t, 1.0);
        let eps_d = Epsilon::new(Vector3::new(xp.at(td), Dual64::from(p.eps_p_mid[1]), Dual64::from(p.eps_p_mid[2])), eb.at(td) + 1.0);
        let md = mass_distribution(&p, &eps_d);
        let eps = Epsilon::new(eps_d.p.map(|d| d.re), eps_d.b.re);
        let eps_dot = Epsilon::new(eps_d.p.map(|d| d.eps), eps_d.b.eps);
        let (rg_dot, m_dot) = cog_rate(&p, &eps, &eps_dot);
        prop_assert!((rg_dot - md.r_g.map(|d| d.eps)).amax() <= tol(rg_dot.amax()));
        prop_assert!((m_dot - md.m.eps).abs() <= tol(m_dot.abs()));
    }

    #[test]
    fn model_terms_are_generic_over_dual_numbers(p in common::params(), eta in common::eta(), nu in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0) {
        // The same code on Dual64 has the f64 values as its real part: no f64-only shortcut.
        let eps = common::eps_in(&p, sx, sb);
        let f = model_terms(&p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
        let dual = |x: f64| Dual64::new(x, 0.0);
        let epsd = Epsilon::new(eps.p.map(dual), dual(eps.b));
        let d = model_terms(&p, ModelForm::Corrected, &eta.map(dual), &nu.map(dual), &epsd).unwrap();
        let re = |m: &Matrix6<Dual64>| m.map(|x| x.re);
        // equal up to the last bit or two: Dual64's operators round differently from f64's
        // (e.g. fused products), not a different formula
        prop_assert!((re(&d.mass_matrix()) - f.mass_matrix()).amax() <= 4.0 * f64::EPSILON * f.mass_matrix().amax());
        prop_assert!((re(&d.coriolis()) - f.coriolis()).amax() <= 8.0 * f64::EPSILON * f.coriolis().amax().max(1.0));
        prop_assert!((d.g.map(|x| x.re) - f.g).amax() <= 8.0 * f64::EPSILON * f.g.amax().max(1.0));
    }
}

#[test]
fn printed_mass_matrix_has_rank_three() {
    // ν = (r_g∧ω, ω) is a null vector of the printed M_RB (point-mass inertia).
    let p = hauv_model::VehicleParams::folaga();
    let eps = common::eps_in(&p, 0.3, 0.7);
    let m = rigid_body(&p, ModelForm::AsPrinted, &Vector6::zeros(), &eps).m_rb;
    let r_g = mass_distribution(&p, &eps).r_g;
    let w = Vector3::new(0.3, -0.2, 0.7);
    let v = r_g.cross(&w);
    let null = Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z);
    assert!((m * null).amax() < 1e-13 * m.amax());
    let sv = m.singular_values();
    assert_eq!(sv.iter().filter(|s| **s > 1e-10 * m.amax()).count(), 3);
}

proptest! {
    #[test]
    fn spd_solve6_agrees_with_nalgebra_cholesky(p in common::params(), sx in 0.0f64..1.0, sb in 0.0f64..1.0, b in prop::array::uniform6(-100.0f64..100.0)) {
        let eps = common::eps_in(&p, sx, sb);
        let m = rigid_body(&p, ModelForm::Corrected, &Vector6::zeros(), &eps).m_rb + p.m_a_matrix();
        let b = Vector6::from(b);
        let ours = hauv_model::spd_solve6(&m, &b).unwrap();
        let theirs = m.cholesky().unwrap().solve(&b);
        // two backward-stable solves differ by ≲ cond(M)·eps·|x|; cond(M) ≈ 1e3 here
        let cond = { let e = m.symmetric_eigenvalues(); e.max() / e.min() };
        prop_assert!((ours - theirs).amax() <= 10.0 * cond * f64::EPSILON * theirs.amax().max(1.0));
        // guard: not the same code path (results need not be bitwise equal, and the residual is small)
        prop_assert!((m * ours - b).amax() <= 10.0 * cond * f64::EPSILON * b.amax());
    }

    #[test]
    fn spd_solve6_rejects_indefinite(k in 0usize..6, v in -10.0f64..0.0) {
        let mut m = Matrix6::<f64>::identity();
        m[(k, k)] = v;
        prop_assert!(hauv_model::spd_solve6(&m, &Vector6::repeat(1.0)).is_none());
    }

    /// The pivot test at its edges: a zero (either sign), an infinite or a NaN pivot is
    /// refused; the largest finite one is a pivot like any other.
    #[test]
    fn spd_solve6_refuses_zero_and_non_finite_pivots(k in 0usize..6) {
        for v in [0.0, -0.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            let mut m = Matrix6::<f64>::identity();
            m[(k, k)] = v;
            prop_assert!(hauv_model::spd_solve6(&m, &Vector6::repeat(1.0)).is_none(), "pivot {v}");
        }
        let mut m = Matrix6::<f64>::identity();
        m[(k, k)] = f64::MAX;
        let x = hauv_model::spd_solve6(&m, &Vector6::repeat(1.0));
        prop_assert!(x.is_some(), "pivot f64::MAX refused");
        let x = x.unwrap();
        // the identity's other rows are solved exactly; row k is 1/MAX (subnormal-free)
        for i in 0..6 {
            prop_assert_eq!(x[i], if i == k { 1.0 / f64::MAX } else { 1.0 });
        }
    }

    #[test]
    fn actuation_force_is_t_times_eps_dot(p in common::params(), nu in common::nu(), sx in 0.0f64..1.0, sb in 0.0f64..1.0, ed in prop::array::uniform2(-0.02f64..0.02)) {
        let eps = common::eps_in(&p, sx, sb);
        let eps_dot = Epsilon::new(Vector3::new(ed[0], 0.0, 0.0), ed[1]);
        let t = hauv_model::corrected::actuation(&p, &nu, &eps);
        let f = hauv_model::corrected::actuation_force(&p, &nu, &eps, &eps_dot);
        let full = t * eps_dot.stacked();
        prop_assert!((f - full).amax() <= tol(full.amax()));
    }
}

proptest! {
    #[test]
    fn inertia_about_the_origin_adds_the_moving_point_masses_by_the_parallel_axis_theorem(
        p in common::params(), sx in 0.0f64..=1.0, sb in 0.0f64..=1.0,
        dyz in prop::array::uniform2(-0.01f64..0.01),
    ) {
        // I_o(ε) = I_s + m_p(|ε_p|² I − ε_p ε_pᵀ) + ε_b(|r_b|² I − r_b r_bᵀ): each point mass's
        // inertia about the origin, written with outer products rather than the code's S(·)².
        // The battery is also moved off the x-axis, so every entry is exercised.
        let mut eps = common::eps_in(&p, sx, sb);
        eps.p += Vector3::new(0.0, dyz[0], dyz[1]);
        let point = |m: f64, r: Vector3<f64>| (Matrix3::identity() * r.norm_squared() - r * r.transpose()) * m;
        let expected = Matrix3::from(p.i_s) + point(p.m_p, eps.p) + point(eps.b, Vector3::from(p.r_b));
        let i_o = mass_distribution(&p, &eps).i_o;
        // entries ≲ 3 kg m², a few roundings each
        prop_assert!((i_o - expected).amax() <= 1e-14 * expected.amax(), "{:e}", (i_o - expected).amax());
    }
}
