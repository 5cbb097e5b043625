//! Sigmoid references (Sec. V): $\eta_d(t) = \eta_0 + R^T\sigma(t)$, with analytic $\dot\eta_d$,
//! $\ddot\eta_d$.

use nalgebra::Vector6;
use serde::{Deserialize, Serialize};

/// One transition of the reference: every DOF $i$ moves by $\Delta_i$ along
/// $\sigma_i(t) = [1 + e^{-\rho_i (t - t_c)}]^{-1}$.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SigmoidLeg {
    /// Centre time $t_c$ (half-way point) \[s\].
    pub t_mid: f64,
    /// Steepness $\rho_i$ per DOF \[1/s\].
    pub rho: [f64; 6],
    /// Change $\Delta_i$ per DOF (m, rad).
    pub delta: [f64; 6],
}

/// Fraction of a sigmoid that lies before $t_c - 6/\rho$ (and after $t_c + 6/\rho$): $\sigma(-6)$.
pub const TAIL: f64 = 0.002_472_623_156_634_775;

impl SigmoidLeg {
    /// A leg from `from` to `to` starting at `t_start`, with translation speed bounded by `v_max`
    /// \[m/s\] (along the straight line) and angular rates by `w_max` \[rad/s\].
    ///
    /// A sigmoid of amplitude $\Delta$ and steepness $\rho$ has its largest rate $\Delta\rho/4$ at
    /// $t_c$, so $\rho = 4 v_{max}/|\Delta|$; all translations share one $\rho$ (a straight
    /// path). The leg is centred $6/\rho_{min}$ after `t_start`, where every $\sigma_i$ is still
    /// below [`TAIL`] ≈ 0.25 %. A leg on which nothing moves has unit steepness and is centred
    /// at `t_start`: it ends 6 s later.
    ///
    /// # Example
    /// ```
    /// use hauv_control::SigmoidLeg;
    /// // 30 m north at most 0.5 m/s: steepness 4v/|Δ|
    /// let l = SigmoidLeg::between(&[0.0; 6], &[30.0, 0.0, 0.0, 0.0, 0.0, 0.0], 10.0, 0.5, 0.1);
    /// assert!((l.rho[0] - 4.0 * 0.5 / 30.0).abs() < 1e-15);
    /// assert!((l.t_mid - (10.0 + 6.0 / l.rho[0])).abs() < 1e-12);
    /// ```
    pub fn between(from: &[f64; 6], to: &[f64; 6], t_start: f64, v_max: f64, w_max: f64) -> Self {
        let delta: [f64; 6] = std::array::from_fn(|i| to[i] - from[i]);
        let dist = (delta[0].powi(2) + delta[1].powi(2) + delta[2].powi(2)).sqrt();
        let rho_pos = if dist > 0.0 {
            4.0 * v_max / dist
        } else {
            f64::INFINITY
        };
        let rho: [f64; 6] = std::array::from_fn(|i| {
            if i < 3 {
                rho_pos
            } else if delta[i] != 0.0 {
                4.0 * w_max / delta[i].abs()
            } else {
                f64::INFINITY
            }
        });
        let rho_min = rho.iter().cloned().fold(f64::INFINITY, f64::min);
        if !rho_min.is_finite() {
            // nothing moves: a unit steepness (finite, it is serialised), centred at the
            // start, so the leg lasts the 6/ρ tail of a unit sigmoid, 6 s
            return SigmoidLeg {
                t_mid: t_start,
                rho: [1.0; 6],
                delta,
            };
        }
        let rho = rho.map(|r| if r.is_finite() { r } else { rho_min.max(1e-6) });
        SigmoidLeg {
            t_mid: t_start + 6.0 / rho_min,
            rho,
            delta,
        }
    }
    /// When the slowest $\sigma_i$ has passed $1 - $ [`TAIL`].
    ///
    /// # Example
    /// ```
    /// use hauv_control::SigmoidLeg;
    /// let l = SigmoidLeg::between(&[0.0; 6], &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0, 1.0, 0.1);
    /// assert_eq!(l.t_end(), l.t_mid + 6.0 / l.rho[0]); // 15 s, then 15 s more
    /// ```
    pub fn t_end(&self) -> f64 {
        let rho_min = self.rho.iter().cloned().fold(f64::INFINITY, f64::min);
        self.t_mid + 6.0 / rho_min
    }
}

/// A reference made of legs: $\eta_d(t) = \eta_0 + \sum_k \Delta_k \circ \sigma_k(t)$, i.e. the
/// paper's $R^T\sigma(t)$ with the $\Delta_k$ as rows of $R$.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    /// $\eta_d$ before the first leg.
    pub start: [f64; 6],
    /// Legs in time order.
    pub legs: Vec<SigmoidLeg>,
}

/// $\eta_d$, $\dot\eta_d$, $\ddot\eta_d$ at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RefPoint {
    /// $\eta_d$.
    pub eta: Vector6<f64>,
    /// $\dot\eta_d$.
    pub eta_dot: Vector6<f64>,
    /// $\ddot\eta_d$.
    pub eta_ddot: Vector6<f64>,
}

impl Reference {
    /// Evaluates the reference and its analytic derivatives:
    /// $\sigma' = \rho\sigma(1-\sigma)$, $\sigma'' = \rho^2\sigma(1-\sigma)(1-2\sigma)$.
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Reference, SigmoidLeg};
    /// let to = [100.0, 0.0, 20.0, 0.0, 0.0, 0.0];
    /// let leg = SigmoidLeg::between(&[0.0; 6], &to, 0.0, 1.0, 0.05);
    /// let r = Reference { start: [0.0; 6], legs: vec![leg.clone()] };
    /// let mid = r.at(leg.t_mid);
    /// assert!((mid.eta[0] - 50.0).abs() < 1e-9);
    /// assert!((mid.eta_dot.fixed_rows::<3>(0).norm() - 1.0).abs() < 1e-9); // the speed bound
    /// ```
    pub fn at(&self, t: f64) -> RefPoint {
        let mut p = RefPoint {
            eta: Vector6::from(self.start),
            eta_dot: Vector6::zeros(),
            eta_ddot: Vector6::zeros(),
        };
        for leg in &self.legs {
            for i in 0..6 {
                if leg.delta[i] == 0.0 {
                    continue;
                }
                let r = leg.rho[i];
                let s = 1.0 / (1.0 + (-r * (t - leg.t_mid)).exp());
                let ds = r * s * (1.0 - s);
                let dds = r * ds * (1.0 - 2.0 * s);
                p.eta[i] += leg.delta[i] * s;
                p.eta_dot[i] += leg.delta[i] * ds;
                p.eta_ddot[i] += leg.delta[i] * dds;
            }
        }
        p
    }
    /// End of the last leg ([`SigmoidLeg::t_end`]).
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Reference, SigmoidLeg};
    /// let a = SigmoidLeg::between(&[0.0; 6], &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0, 1.0, 0.1);
    /// let b = SigmoidLeg::between(&[10.0, 0.0, 0.0, 0.0, 0.0, 0.0], &[10.0, 0.0, 5.0, 0.0, 0.0, 0.0], a.t_end(), 0.5, 0.1);
    /// let r = Reference { start: [0.0; 6], legs: vec![a, b.clone()] };
    /// assert_eq!(r.t_end(), b.t_end());
    /// ```
    pub fn t_end(&self) -> f64 {
        self.legs.iter().map(|l| l.t_end()).fold(0.0, f64::max)
    }
}
