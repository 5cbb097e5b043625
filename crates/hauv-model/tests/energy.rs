//! Energy: free motion conserves kinetic energy; with damping, the energy lost equals the
//! integral of the damping power.

mod common;

use hauv_model::{Epsilon, ModelForm, VehicleParams, coriolis_added_mass, damping, rigid_body};
use nalgebra::{SVector, Vector3, Vector6};

struct Free {
    p: VehicleParams,
    eps: Epsilon<f64>,
    damped: bool,
}

impl Free {
    /// State: ν (6) and the dissipated work W = ∫ νᵀD(ν)ν dt (1). ε fixed, gravity and
    /// current off: M ν̇ = −C(ν)ν − D(ν)ν.
    fn f(&self, x: &SVector<f64, 7>) -> SVector<f64, 7> {
        let nu: Vector6<f64> = x.fixed_rows::<6>(0).into_owned();
        let rb = rigid_body(&self.p, ModelForm::Corrected, &nu, &self.eps);
        let m = rb.m_rb + self.p.m_a_matrix();
        let c = rb.c_rb + coriolis_added_mass(&self.p.m_a_matrix(), &nu);
        let d = if self.damped {
            damping(&self.p, &nu)
        } else {
            nalgebra::Matrix6::zeros()
        };
        let nu_dot = m.cholesky().unwrap().solve(&(-(c + d) * nu));
        let mut out = SVector::<f64, 7>::zeros();
        out.fixed_rows_mut::<6>(0).copy_from(&nu_dot);
        out[6] = (nu.transpose() * d * nu)[0];
        out
    }
    fn energy(&self, x: &SVector<f64, 7>) -> f64 {
        let nu: Vector6<f64> = x.fixed_rows::<6>(0).into_owned();
        let m =
            rigid_body(&self.p, ModelForm::Corrected, &nu, &self.eps).m_rb + self.p.m_a_matrix();
        0.5 * (nu.transpose() * m * nu)[0]
    }
    fn run(&self, x0: SVector<f64, 7>, t_end: f64, h: f64) -> SVector<f64, 7> {
        let n = (t_end / h).round() as usize;
        let mut x = x0;
        for _ in 0..n {
            x = common::rk4(|y| self.f(y), &x, h);
        }
        x
    }
}

fn initial() -> SVector<f64, 7> {
    // a tumbling, drifting body: no zeros, no symmetric values
    SVector::<f64, 7>::from_column_slice(&[1.3, 0.21, -0.17, 0.9, 0.23, -0.41, 0.0])
}

fn vehicle(damped: bool) -> Free {
    let p = VehicleParams::folaga();
    let eps = common::eps_in(&p, 0.8, 0.3); // off-centre COG: couples translation and rotation
    Free { p, eps, damped }
}

#[test]
fn free_motion_conserves_kinetic_energy() {
    let sys = vehicle(false);
    let x0 = initial();
    let e0 = sys.energy(&x0);
    let t_end = 60.0;
    let coarse = sys.run(x0, t_end, 0.01);
    let fine = sys.run(x0, t_end, 0.005);
    let drift = |x: &SVector<f64, 7>| (sys.energy(x) - e0).abs() / e0;
    let (dc, df) = (drift(&coarse), drift(&fine));
    eprintln!("energy drift: h=0.01 {dc:e}, h=0.005 {df:e}");
    // Guard: the motion is not trivial: the angular velocity turns by more than 30° and
    // keeps most of its size.
    let w0 = Vector3::new(x0[3], x0[4], x0[5]);
    let w1 = Vector3::new(fine[3], fine[4], fine[5]);
    let turn = (w0.dot(&w1) / (w0.norm() * w1.norm())).acos().to_degrees();
    assert!(
        turn > 30.0,
        "the body barely rotated ({turn:.1}°): the test would pass trivially"
    );
    // RK4 is 4th order: the energy error of a smooth, non-resonant run shrinks ~16× when h
    // halves; with h = 0.01 s (fastest mode ≈ 9 rad/s, h·ω ≈ 0.1) it is below 1e-6.
    assert!(dc < 1e-6, "relative energy drift {dc:e} at h = 0.01 s");
    assert!(
        df < dc / 8.0 || df < 1e-12,
        "drift {dc:e} → {df:e}: not 4th order"
    );
}

#[test]
fn linear_momentum_magnitude_is_conserved() {
    // A second invariant of Kirchhoff's equations: ṗ₁ + ω∧p₁ = 0 ⇒ |p₁| constant.
    let sys = vehicle(false);
    let x0 = initial();
    let p1 = |x: &SVector<f64, 7>| {
        let nu: Vector6<f64> = x.fixed_rows::<6>(0).into_owned();
        let m = rigid_body(&sys.p, ModelForm::Corrected, &nu, &sys.eps).m_rb + sys.p.m_a_matrix();
        (m * nu).fixed_rows::<3>(0).norm()
    };
    let x1 = sys.run(x0, 60.0, 0.01);
    // same integrator error budget as the energy (4th order, h·ω ≈ 0.1)
    assert!((p1(&x1) - p1(&x0)).abs() / p1(&x0) < 1e-6);
}

#[test]
fn damping_loses_exactly_the_dissipated_work() {
    let sys = vehicle(true);
    let x0 = initial();
    let e0 = sys.energy(&x0);
    let x1 = sys.run(x0, 30.0, 0.01);
    let (e1, w) = (sys.energy(&x1), x1[6]);
    // Guard: damping removed a real share of the energy.
    assert!(
        e1 < 0.5 * e0,
        "E went {e0} → {e1}: too little dissipation to test"
    );
    // E(T) + ∫νᵀDν = E(0), to the same 4th-order integration error as above
    assert!(
        ((e1 + w) - e0).abs() / e0 < 1e-6,
        "balance error {:e}",
        ((e1 + w) - e0).abs() / e0
    );
}
