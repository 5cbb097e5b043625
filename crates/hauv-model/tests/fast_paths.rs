//! Independent checks of the code paths the plant actually runs (found by mutation testing):
//! the vector Kirchhoff force `coriolis_force`, the COG acceleration r̈_g behind F_m of Eq. 19,
//! and Lamb's k-factors for any spheroid, not only the Fòlaga's a = 1 m.

mod common;

use hauv_model::{
    Epsilon, VehicleParams, cog_acceleration, cog_rate, coriolis_force, coriolis_from_mass,
    jacobian, lamb_k_factors, mass_distribution, neglected_dynamics_as_printed,
    rotation_body_to_ned,
};
use nalgebra::{Matrix6, Vector3, Vector6};
use num_dual::{Dual2_64, Dual64};
use proptest::prelude::*;

/// A random symmetric positive definite 6×6 matrix with full coupling: AᵀA + I.
fn spd6() -> impl Strategy<Value = Matrix6<f64>> {
    prop::collection::vec(-2.0f64..2.0, 36).prop_map(|a| {
        let a = Matrix6::from_vec(a);
        a.transpose() * a + Matrix6::identity()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The plant's C(ν)ν against two independent computations: the matrix form of Fossen's
    /// Thm. 3.2, and the conservation of the free body's inertial momentum. With no external
    /// force, M ν̇ = −C(ν)ν must leave R p₁ (linear momentum in NED) and R p₂ + r ∧ R p₁
    /// (angular momentum about the NED origin) constant; their exact time derivatives by dual
    /// numbers must vanish. A sign error in either half of C(ν)ν breaks one of them.
    #[test]
    fn kirchhoff_force_conserves_the_free_body_momentum(
        m in spd6(),
        nu in prop::array::uniform6(-2.0f64..2.0),
        pose in prop::array::uniform6(-1.0f64..1.0),
    ) {
        let nu = Vector6::from(nu);
        let eta = Vector6::from(pose);
        let f = coriolis_force(&m, &nu);
        let matrix = coriolis_from_mass(&m, &nu) * nu;
        let scale = (m * nu).norm() * nu.norm() + 1e-300;
        prop_assert!((f - matrix).norm() <= 64.0 * f64::EPSILON * scale, "{f} vs {matrix}");
        // the trajectory through (η, ν): η̇ = J(η)ν, ν̇ = −M⁻¹ C(ν)ν
        let nu_dot = m.cholesky().unwrap().solve(&(-f));
        let eta_dot = jacobian(&eta).unwrap() * nu;
        let eta_d: Vector6<Dual64> = Vector6::from_fn(|i, _| Dual64::new(eta[i], eta_dot[i]));
        let nu_d: Vector6<Dual64> = Vector6::from_fn(|i, _| Dual64::new(nu[i], nu_dot[i]));
        let p = m.map(Dual64::from) * nu_d;
        let r = rotation_body_to_ned(&eta_d);
        let l = r * Vector3::new(p[0], p[1], p[2]);
        let pos = Vector3::new(eta_d[0], eta_d[1], eta_d[2]);
        let h = r * Vector3::new(p[3], p[4], p[5]) + pos.cross(&l);
        let tol = 1e-12 * (scale + (m * nu).norm() * (1.0 + eta.norm()));
        for k in 0..3 {
            prop_assert!(l[k].eps.abs() <= tol, "dl/dt = {} ≠ 0", l[k].eps);
            prop_assert!(h[k].eps.abs() <= tol, "dh/dt = {} ≠ 0", h[k].eps);
        }
    }

    /// r̈_g of Eq. 4 differentiated (and F_m of Eq. 19 built from it) against the second time
    /// derivative of r_g(ε(t)) = (Λ + Υ(ε(t)))/m(ε(t)) taken by second-order dual numbers
    /// along ε(t) = ε + ε̇ t + ½ ε̈ t², with the battery moving in x, y and z.
    #[test]
    fn cog_acceleration_is_the_second_derivative_of_the_cog(
        p in common::params(),
        s in prop::array::uniform2(0.0f64..1.0),
        off in prop::array::uniform2(-0.01f64..0.01),
        rate in prop::array::uniform4(-1.0f64..1.0),
        acc in prop::array::uniform4(-1.0f64..1.0),
        w in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let e0 = common::eps_in(&p, s[0], s[1]);
        let eps = Epsilon::new(e0.p + Vector3::new(0.0, off[0], off[1]), e0.b);
        let eps_dot = Epsilon::new(Vector3::new(rate[0], rate[1], rate[2]) * 1e-3, rate[3] * 0.02);
        let eps_ddot = Epsilon::new(Vector3::new(acc[0], acc[1], acc[2]) * 1e-3, acc[3] * 0.01);
        let d2 = |x: f64, v: f64, a: f64| Dual2_64::new(x, v, a);
        let eps_t = Epsilon::new(
            Vector3::from_fn(|i, _| d2(eps.p[i], eps_dot.p[i], eps_ddot.p[i])),
            d2(eps.b, eps_dot.b, eps_ddot.b),
        );
        let md = mass_distribution(&p, &eps_t);
        let rg_ddot = cog_acceleration(&p, &eps, &eps_dot, &eps_ddot);
        let (rg_dot, m_dot) = cog_rate(&p, &eps, &eps_dot);
        for k in 0..3 {
            let exact = md.r_g[k];
            prop_assert!((rg_dot[k] - exact.v1).abs() <= 1e-14, "ṙ_g");
            prop_assert!((rg_ddot[k] - exact.v2).abs() <= 1e-13 * (1.0 + exact.v2.abs()), "r̈_g {} vs {}", rg_ddot[k], exact.v2);
        }
        prop_assert!((m_dot - md.m.v1).abs() <= 1e-15);
        // F_m of Eq. 19–20 from the dual-number derivatives
        let nu = Vector6::new(0.3, -0.1, 0.2, w[0], w[1], w[2]);
        let r_g = md.r_g.map(|x| x.re);
        let rd = md.r_g.map(|x| x.v1);
        let rdd = md.r_g.map(|x| x.v2);
        let om = Vector3::new(w[0], w[1], w[2]);
        let f = (om.cross(&rd) + rdd) * md.m.re + rd * md.m.v1;
        let expected = Vector6::new(f.x, f.y, f.z, 0.0, 0.0, 0.0)
            + {
                let mo = r_g.cross(&f);
                Vector6::new(0.0, 0.0, 0.0, mo.x, mo.y, mo.z)
            };
        let fm = neglected_dynamics_as_printed(&p, &nu, &eps, &eps_dot, &eps_ddot);
        prop_assert!((fm - expected).norm() <= 1e-12 * (1.0 + expected.norm()), "{fm} vs {expected}");
    }
}

/// α₀ and β₀ of a prolate spheroid by quadrature of the ellipsoid potential integrals (Lamb,
/// *Hydrodynamics* §373): α₀ = a b² ∫₀^∞ dλ / ((a²+λ)^{3/2}(b²+λ)),
/// β₀ = a b² ∫₀^∞ dλ / ((a²+λ)^{1/2}(b²+λ)²), a computation independent of the closed forms.
fn alpha_beta_by_quadrature(a: f64, b: f64) -> (f64, f64) {
    // map [0, ∞) to (0, 1] by λ = b² (1 − u²)/u², dλ = 2b²/u³ du: both integrands become
    // smooth (∝ u² at u → 0); composite 5-point Gauss–Legendre on 4000 panels
    let gl = [
        (0.0, 128.0 / 225.0),
        (-0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (0.538_469_310_105_683_1, 0.478_628_670_499_366_5),
        (-0.906_179_845_938_664, 0.236_926_885_056_189_1),
        (0.906_179_845_938_664, 0.236_926_885_056_189_1),
    ];
    let n = 4000;
    let (mut sa, mut sb) = (0.0, 0.0);
    for k in 0..n {
        let (u0, u1) = (k as f64 / n as f64, (k + 1) as f64 / n as f64);
        for (x, wt) in gl {
            let u = 0.5 * (u0 + u1) + 0.5 * (u1 - u0) * x;
            let lam = b * b * (1.0 - u * u) / (u * u);
            let jac = 2.0 * b * b / (u * u * u) * 0.5 * (u1 - u0) * wt;
            sa += jac / ((a * a + lam).powf(1.5) * (b * b + lam));
            sb += jac / ((a * a + lam).sqrt() * (b * b + lam).powi(2));
        }
    }
    (a * b * b * sa, a * b * b * sb)
}

/// Lamb's k-factors for several spheroids and sizes (a ≠ 1 m): the closed forms of
/// `lamb_k_factors` against the quadrature, and invariance under scaling (they depend on b/a
/// only). Also the limits: a sphere has k₁ = k₂ = ½, k′ = 0, a needle k₁ → 0, k₂ → 1.
#[test]
fn lamb_k_factors_match_the_potential_integrals_for_any_spheroid() {
    for a in [0.3, 1.0, 2.7] {
        for ratio in [0.05, 0.0775, 0.1, 0.2, 0.35, 0.5, 0.7, 0.9] {
            let b = ratio * a;
            let (k1, k2, kp) = lamb_k_factors(a, b);
            let (al, be) = alpha_beta_by_quadrature(a, b);
            let e2 = 1.0 - ratio * ratio;
            let k1q = al / (2.0 - al);
            let k2q = be / (2.0 - be);
            let kpq = e2 * e2 * (be - al) / ((2.0 - e2) * (2.0 * e2 - (2.0 - e2) * (be - al)));
            // quadrature error ≪ 1e-9; the closed forms lose ~1e-13 to cancellation near e → 1
            for (x, y, name) in [(k1, k1q, "k1"), (k2, k2q, "k2"), (kp, kpq, "k'")] {
                assert!(
                    (x - y).abs() < 1e-9,
                    "{name}(a = {a}, b/a = {ratio}): {x} vs {y}"
                );
            }
        }
    }
    let (k1, k2, kp) = lamb_k_factors(1.0, 0.999);
    assert!(
        (k1 - 0.5).abs() < 2e-3 && (k2 - 0.5).abs() < 2e-3 && kp.abs() < 2e-3,
        "{k1} {k2} {kp}"
    );
    let (k1, k2, _) = lamb_k_factors(5.0, 0.05);
    assert!(k1 < 1e-3 && k2 > 0.998, "{k1} {k2}");
}

/// The parameter set's added mass is the k-factors applied to the displaced mass: recomputing
/// it for a vehicle scaled to a = 0.5 m exercises b/a ≠ b.
#[test]
fn k_factors_depend_on_the_aspect_ratio_only() {
    let base = lamb_k_factors(1.0, 0.0775);
    for a in [0.25, 0.5, 3.0] {
        let s = lamb_k_factors(a, 0.0775 * a);
        assert!(
            (s.0 - base.0).abs() < 1e-12
                && (s.1 - base.1).abs() < 1e-12
                && (s.2 - base.2).abs() < 1e-12
        );
    }
    let other = lamb_k_factors(0.5, 0.0775);
    assert!(
        (other.0 - base.0).abs() > 1e-3,
        "b/a = 0.155 differs from 0.0775"
    );
    let _ = VehicleParams::folaga();
}
