//! The corrected model beyond the Fòlaga's symmetries: the battery moving in y and z as well as
//! x (so T's battery columns 2–3 are exercised), a full symmetric I_s with products of inertia,
//! the ballast tank off the x-axis, coupled (non-diagonal) PSD added mass, dual numbers with
//! non-zero dual parts through the model itself — and an energy balance with ε moving, which
//! checks T independently of the momentum test.
//!
//! **Shared assumption.** The momentum test and the model agree that ballast water enters (and
//! leaves) from fluid at rest: the water's mass appears in the momentum, with no momentum
//! flux. The energy balance below holds in that convention with the capture loss
//! $-\tfrac12\dot\epsilon_b|u_b|^2$; under the other common convention (water exchanged with the
//! velocity $u_b = v + \omega\wedge r_b$ of the tank) the generalised force differs by
//! $\dot\epsilon_b(u_b, r_b\wedge u_b)$, bounded and measured in
//! `water_convention_changes_the_force_by_at_most_the_intake_momentum`.

mod common;

use common::{Cubic, cubic, tol};
use hauv_model::corrected::{momentum, neglected_dynamics};
use hauv_model::mass_matrix_rate;
use hauv_model::{
    Epsilon, ModelForm, VehicleParams, coriolis_added_mass, coriolis_force, rigid_body,
};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use num_dual::Dual64;
use proptest::prelude::*;

/// The Fòlaga with products of inertia, the tank off-axis and coupled added mass; kept where
/// it validates.
fn general_params() -> impl Strategy<Value = hauv_model::ValidParams> {
    (
        prop::array::uniform3(-0.3f64..0.3),
        prop::array::uniform2(-0.03f64..0.03),
        prop::array::uniform6(-1.0f64..1.0),
        0.0f64..1.0,
    )
        .prop_filter_map("parameters must validate", |(prod, rb, b, k)| {
            let mut p = VehicleParams::folaga();
            // products of inertia (kept SPD by validation)
            for (n, (i, j)) in [(0, 1), (0, 2), (1, 2)].into_iter().enumerate() {
                let x = prod[n] * p.i_s[i][i].min(p.i_s[j][j]);
                p.i_s[i][j] = x;
                p.i_s[j][i] = x;
            }
            p.r_b[1] = rb[0];
            p.r_b[2] = rb[1];
            // coupled added mass: M_A + k·bbᵀ (PSD, every entry non-zero)
            let scale = p.m_a[0][0].max(1.0);
            for i in 0..6 {
                for j in 0..6 {
                    p.m_a[i][j] += k * scale * b[i] * b[j];
                }
            }
            p.validated("proptest").ok()
        })
}

/// ν(t), ε_p(t) in all three axes, ε_b(t).
#[derive(Debug, Clone)]
struct Motion {
    nu: [Cubic; 6],
    ep: [Cubic; 3],
    eb: Cubic,
}

fn motion() -> impl Strategy<Value = Motion> {
    (
        prop::array::uniform3(cubic(1.0)),
        prop::array::uniform3(cubic(0.3)),
        prop::array::uniform3(cubic(0.05)),
        cubic(0.3),
    )
        .prop_map(|(v, w, ep, eb)| Motion {
            nu: [v[0], v[1], v[2], w[0], w[1], w[2]],
            ep,
            eb: Cubic([eb.0[0].abs() + 0.1, eb.0[1], eb.0[2], eb.0[3]]),
        })
}

/// The state at time t as dual numbers: value and first derivative.
fn at(m: &Motion, t: f64) -> (Vector6<Dual64>, Epsilon<Dual64>, Epsilon<Dual64>) {
    let td = Dual64::new(t, 1.0);
    let nu = Vector6::from_fn(|i, _| m.nu[i].at(td));
    let eps = Epsilon::new(Vector3::from_fn(|i, _| m.ep[i].at(td)), m.eb.at(td));
    let eps_dot = Epsilon::new(
        Vector3::from_fn(|i, _| m.ep[i].rate().at(td)),
        m.eb.rate().at(td),
    );
    (nu, eps, eps_dot)
}

fn re3(x: &Vector3<Dual64>) -> Vector3<f64> {
    x.map(|d| d.re)
}
fn der3(x: &Vector3<Dual64>) -> Vector3<f64> {
    x.map(|d| d.eps)
}

/// τ of the corrected model (M ν̇ + C ν + T ε̇ + F_m) and the scale of its terms.
fn model_tau(p: &VehicleParams, m: &Motion, t: f64) -> (Vector6<f64>, f64) {
    let (nu_d, eps_d, epsd_d) = at(m, t);
    let nu = nu_d.map(|d| d.re);
    let nu_dot = nu_d.map(|d| d.eps);
    let eps = Epsilon::new(re3(&eps_d.p), eps_d.b.re);
    let eps_dot = Epsilon::new(re3(&epsd_d.p), epsd_d.b.re);
    let eps_ddot = Epsilon::new(der3(&epsd_d.p), epsd_d.b.eps);
    let rb = rigid_body(p, ModelForm::Corrected, &nu, &eps);
    let terms = [
        rb.m_rb * nu_dot,
        rb.c_rb * nu,
        rb.t * eps_dot.stacked(),
        neglected_dynamics(p, &eps, &eps_ddot),
    ];
    let scale = terms.iter().map(|x| x.amax()).fold(0.0, f64::max);
    (terms.iter().sum(), scale)
}

/// Kinetic energy of hull + battery + water, body by body (not through M_RB).
fn kinetic_energy(
    p: &VehicleParams,
    nu: &Vector6<Dual64>,
    eps: &Epsilon<Dual64>,
    eps_dot: &Epsilon<Dual64>,
) -> Dual64 {
    let c = Dual64::from;
    let v = Vector3::new(nu[0], nu[1], nu[2]);
    let w = Vector3::new(nu[3], nu[4], nu[5]);
    let m_h = c(p.m_s - p.m_p);
    let lambda = Vector3::from(p.lambda).map(c);
    let i_s = Matrix3::from_fn(|r, k| c(p.i_s[r][k]));
    let hull = v.dot(&v) * m_h * 0.5 + v.dot(&w.cross(&lambda)) + w.dot(&(i_s * w)) * 0.5;
    let u_p = v + w.cross(&eps.p) + eps_dot.p;
    let u_b = v + w.cross(&Vector3::from(p.r_b).map(c));
    hull + u_p.dot(&u_p) * c(p.m_p) * 0.5 + u_b.dot(&u_b) * eps.b * 0.5
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn momentum_rate_with_the_battery_moving_in_three_axes(p in general_params(), m in motion(), t in -1.0f64..1.0) {
        let (nu_d, eps_d, epsd_d) = at(&m, t);
        let (l, h) = momentum(&p, &nu_d, &eps_d, &epsd_d);
        let v = nu_d.map(|d| d.re).fixed_rows::<3>(0).into_owned();
        let w = nu_d.map(|d| d.re).fixed_rows::<3>(3).into_owned();
        let f = der3(&l) + w.cross(&re3(&l));
        let mo = der3(&h) + w.cross(&re3(&h)) + v.cross(&re3(&l));
        let exact = Vector6::new(f.x, f.y, f.z, mo.x, mo.y, mo.z);
        let (tau, scale) = model_tau(&p, &m, t);
        // same physics by two routes (matrices vs body-by-body momentum): rounding of the
        // largest term
        prop_assert!((tau - exact).amax() <= tol(scale), "{:e}", (tau - exact).amax());
        // guard: the y/z battery rates really enter (T's battery columns 2–3 are non-zero)
        let rb = rigid_body(&p, ModelForm::Corrected, &nu_d.map(|d| d.re), &Epsilon::new(re3(&eps_d.p), eps_d.b.re));
        let yz = rb.t.fixed_view::<6, 2>(0, 1) * Vector3::new(epsd_d.p.y.re, epsd_d.p.z.re, 0.0).fixed_rows::<2>(0);
        prop_assume!(yz.amax() > 1e-6);
    }

    #[test]
    fn energy_balance_with_eps_moving(p in general_params(), m in motion(), t in -1.0f64..1.0) {
        // d/dt KE = νᵀτ + f·ε̇_p − ½ε̇_b|u_b|²: the external power on the hull, the work of the
        // drive's internal force f = m_p a_p on the battery, and the capture loss of water
        // drawn from rest.
        let (nu_d, eps_d, epsd_d) = at(&m, t);
        let ke = kinetic_energy(&p, &nu_d, &eps_d, &epsd_d);
        let nu = nu_d.map(|d| d.re);
        let v = nu.fixed_rows::<3>(0).into_owned();
        let w = nu.fixed_rows::<3>(3).into_owned();
        let u_p_d = Vector3::new(nu_d[0], nu_d[1], nu_d[2])
            + Vector3::new(nu_d[3], nu_d[4], nu_d[5]).cross(&eps_d.p)
            + epsd_d.p;
        let a_p = der3(&u_p_d) + w.cross(&re3(&u_p_d));
        let f_int = a_p * p.m_p;
        let u_b = v + w.cross(&Vector3::from(p.r_b));
        let (tau, scale) = model_tau(&p, &m, t);
        let power = nu.dot(&tau) + f_int.dot(&re3(&epsd_d.p)) - 0.5 * epsd_d.b.re * u_b.norm_squared();
        let err = (ke.eps - power).abs();
        // a power is a force term (≤ scale) times a velocity (≤ |ν|): rounding of a few dozen
        // such products, hence tol(scale·|ν|) with a factor 10 for the ~10 summed products
        prop_assert!(err <= tol(scale * nu.amax().max(1.0) * 10.0), "dKE/dt {:e} vs power {:e}", ke.eps, power);
        // and the energy really sees T: without T ε̇ the balance fails
        let rb = rigid_body(&p, ModelForm::Corrected, &nu, &Epsilon::new(re3(&eps_d.p), eps_d.b.re));
        let t_term = nu.dot(&(rb.t * Epsilon::new(re3(&epsd_d.p), epsd_d.b.re).stacked()));
        prop_assume!(t_term.abs() > 1e-6);
        prop_assert!((ke.eps - (power - t_term)).abs() > err);
    }

    #[test]
    fn the_model_carries_dual_parts_exactly(p in general_params(), m in motion(), t in -1.0f64..1.0) {
        // M_RB on dual numbers with non-zero dual parts: its dual part is Ṁ, equal to the
        // closed form for both forms
        let (_, eps_d, epsd_d) = at(&m, t);
        let eps = Epsilon::new(re3(&eps_d.p), eps_d.b.re);
        let eps_dot = Epsilon::new(re3(&epsd_d.p), epsd_d.b.re);
        for form in [ModelForm::Corrected, ModelForm::AsPrinted] {
            let ad = rigid_body(&p, form, &Vector6::zeros(), &eps_d).m_rb.map(|d| d.eps);
            let closed = mass_matrix_rate(&p, form, &eps, &eps_dot);
            prop_assert!((ad - closed).amax() <= tol(ad.amax()), "{form:?}: {:e}", (ad - closed).amax());
        }
    }

    #[test]
    fn coupled_added_mass_kirchhoff(p in general_params(), nu in common::nu()) {
        // the plant's fast C_A(ν)ν with a coupled M_A: the matrix form, and no work
        let m_a: Matrix6<f64> = p.m_a_matrix();
        let fast = coriolis_force(&m_a, &nu);
        let matrix = coriolis_added_mass(&m_a, &nu) * nu;
        prop_assert!((fast - matrix).amax() <= tol((m_a * nu).amax() * nu.amax()));
        prop_assert!(nu.dot(&fast).abs() <= tol((m_a * nu).amax() * nu.amax() * nu.amax()));
    }
}

#[test]
fn water_convention_changes_the_force_by_at_most_the_intake_momentum() {
    // Under the convention "water enters with the tank's velocity u_b", the generalised force
    // is τ − ε̇_b (u_b, r_b ∧ u_b). At the Fòlaga's pump limit and |v| ≤ 2 m/s, |ω| ≤ 0.5 rad/s
    // this is at most ε̇_max |u_b|max: 0.04 N-scale, against the several-newton thrusts; the
    // results of the closed loop are insensitive to it at that level.
    let p = VehicleParams::folaga();
    let r_b = Vector3::from(p.r_b);
    let mut worst = (0.0f64, 0.0f64);
    for k in 0..200 {
        let s = k as f64 / 200.0;
        let v = Vector3::new(
            2.0 * (6.1 * s).cos(),
            0.3 * (3.3 * s).sin(),
            0.3 * (1.7 * s).cos(),
        );
        let w = Vector3::new(
            0.5 * (2.9 * s).sin(),
            0.5 * (5.3 * s).cos(),
            0.5 * (7.1 * s).sin(),
        );
        let u_b = v + w.cross(&r_b);
        let df = u_b * p.eps_b_rate_max;
        let dm = r_b.cross(&df);
        worst = (worst.0.max(df.norm()), worst.1.max(dm.norm()));
    }
    let bound = p.eps_b_rate_max * (2.0f64.hypot(0.3).hypot(0.3) + 0.5 * 3f64.sqrt() * r_b.norm());
    assert!(
        worst.0 <= bound && worst.0 > 0.5 * bound,
        "{worst:?} vs {bound}"
    );
    assert!(worst.0 < 0.05, "force gap {:.3} N", worst.0);
    assert!(worst.1 <= worst.0 * r_b.norm() + 1e-15);
}
