//! Shared strategies and fixtures for the property suite.
#![allow(dead_code)]

use hauv_model::{Epsilon, VehicleParams};
use nalgebra::{Vector3, Vector6};
use num_dual::Dual64;
use proptest::prelude::*;

/// The Fòlaga set with masses, lengths and tank/battery data perturbed by up to ±30 %, kept
/// only where it validates: the properties must hold for every valid vehicle, not one.
pub fn params() -> impl Strategy<Value = hauv_model::ValidParams> {
    (
        prop::array::uniform8(0.7f64..1.3),
        prop::array::uniform3(-0.02f64..0.02),
    )
        .prop_filter_map("parameters must validate", |(k, dl)| {
            let mut p = VehicleParams::folaga();
            p.m_s *= k[0];
            p.m_p *= k[1];
            p.eps_b_max *= k[3];
            // displaced volume such that neutral trim falls anywhere in the tank (a vehicle
            // that cannot be trimmed is rejected by validation): fraction (k₂ − 0.7)/0.6
            p.volume = (p.m_s + (k[2] - 0.7) / 0.6 * p.eps_b_max) / p.rho;
            p.r_b[0] *= k[4];
            p.eps_p_travel *= k[5];
            for (i, d) in dl.iter().enumerate() {
                p.lambda[i] += d;
                p.i_s[i][i] *= k[6];
            }
            for i in 0..6 {
                p.m_a[i][i] *= k[7];
            }
            p.validated("proptest").ok()
        })
}

/// An admissible ε: battery anywhere on its travel, tank anywhere between empty and full.
pub fn eps_in(p: &VehicleParams, sx: f64, sb: f64) -> Epsilon<f64> {
    let (lo, hi) = p.eps_p_x_range();
    Epsilon::new(
        Vector3::new(lo + sx * (hi - lo), p.eps_p_mid[1], p.eps_p_mid[2]),
        sb * p.eps_b_max,
    )
}

/// Body velocities of the size a propelled Fòlaga sees (|v| ≲ 2 m/s, |ω| ≲ 0.5 rad/s).
pub fn nu() -> impl Strategy<Value = Vector6<f64>> {
    (
        prop::array::uniform3(-2.0f64..2.0),
        prop::array::uniform3(-0.5f64..0.5),
    )
        .prop_map(|(v, w)| Vector6::new(v[0], v[1], v[2], w[0], w[1], w[2]))
}

/// Attitude away from the pitch singularity (|θ| < 80°), any roll and heading.
pub fn eta() -> impl Strategy<Value = Vector6<f64>> {
    (
        prop::array::uniform3(-100.0f64..100.0),
        -3.0f64..3.0,
        -1.396f64..1.396,
        -std::f64::consts::PI..std::f64::consts::PI,
    )
        .prop_map(|(x, phi, th, psi)| Vector6::new(x[0], x[1], x[2], phi, th, psi))
}

/// A cubic $a_0 + a_1 t + a_2 t^2 + a_3 t^3$: a smooth trajectory with exact derivatives.
#[derive(Debug, Clone, Copy)]
pub struct Cubic(pub [f64; 4]);

impl Cubic {
    pub fn at(&self, t: Dual64) -> Dual64 {
        let [a0, a1, a2, a3] = self.0;
        ((t * a3 + a2) * t + a1) * t + a0
    }
    pub fn rate(&self) -> Cubic {
        let [_, a1, a2, a3] = self.0;
        Cubic([a1, 2.0 * a2, 3.0 * a3, 0.0])
    }
    pub fn value(&self, t: f64) -> f64 {
        self.at(Dual64::from(t)).re
    }
}

pub fn cubic(scale: f64) -> impl Strategy<Value = Cubic> {
    prop::array::uniform4(-scale..scale).prop_map(Cubic)
}

/// Relative tolerance for an identity between sums of a few dozen products: a few hundred
/// roundings of terms of size `scale` (Drake-style `k·eps·max(1, |value|)`).
pub fn tol(scale: f64) -> f64 {
    500.0 * f64::EPSILON * scale.max(1.0)
}

/// One classical RK4 step of $\dot x = f(x)$ (independent of the simulation crate on purpose).
pub fn rk4<const N: usize>(
    f: impl Fn(&nalgebra::SVector<f64, N>) -> nalgebra::SVector<f64, N>,
    x: &nalgebra::SVector<f64, N>,
    h: f64,
) -> nalgebra::SVector<f64, N> {
    let k1 = f(x);
    let k2 = f(&(x + k1 * (h / 2.0)));
    let k3 = f(&(x + k2 * (h / 2.0)));
    let k4 = f(&(x + k3 * h));
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}
