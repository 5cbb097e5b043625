//! Which DOF the vehicle's actuators serve, and how fast: the rows of $[\,B \mid G\,]$.
//!
//! The jets act at once through the configuration matrix $B$ ($\tau = Bu$). The ballast pump
//! and the battery drive act only through the restoring force $g(\eta,\epsilon)$ of Eq. 6,
//! at their rate limits: moving $\epsilon$ by $\delta$ changes the force the vehicle gets by
//! $-G\delta$, $G = \partial g/\partial(x_p, \epsilon_b)$. A DOF whose row of $B$ is non-zero
//! is served **fast**; one whose row of $B$ is zero but whose row of $G$ is not, **slowly**
//! (Assumption 3's "controlled through the ε-subsystem"); one with both rows zero is
//! **passive**: nothing the vehicle has can push it (the Fòlaga's roll, which its metacentric
//! height keeps stable).

use crate::mass::Epsilon;
use crate::params::VehicleParams;
use crate::restoring::restoring_forces;
use crate::{N_JETS, configuration_matrix};
use nalgebra::{SMatrix, Vector6};
use num_dual::Dual64;
use serde::{Deserialize, Serialize};

/// How the actuators serve one DOF.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Service {
    /// A jet acts on it directly (its row of $B$ is non-zero).
    Fast,
    /// Only the ballast or the battery, through $g(\eta,\epsilon)$ (its row of $G$).
    Slow,
    /// Nothing acts on it: its motion is internal dynamics.
    Passive,
}

impl Service {
    /// Whether an actuator serves the DOF at all (fast or slow).
    ///
    /// # Example
    /// ```
    /// use hauv_model::Service;
    /// assert!(Service::Slow.is_actuated() && !Service::Passive.is_actuated());
    /// ```
    pub fn is_actuated(self) -> bool {
        self != Service::Passive
    }
    /// The name as in JSON.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_model::Service::Passive.name(), "passive");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Service::Fast => "fast",
            Service::Slow => "slow",
            Service::Passive => "passive",
        }
    }
}

/// The six DOF by name, in the order of $\nu$.
pub const DOF_NAMES: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// Every DOF actuated at once: the paper's idealisation (Sec. V applies $\tau$ in all six).
pub const IDEAL_SERVICES: [Service; 6] = [Service::Fast; 6];

/// $G = \partial g(\eta,\epsilon)/\partial(x_p, \epsilon_b)$, the sensitivity of the restoring
/// force of Eq. 6 to the battery's position along $x$ and to the ballast water, exactly
/// (dual numbers through [`restoring_forces`]).
///
/// # Example
/// ```
/// use hauv_model::{Epsilon, VehicleParams, restoring_gradient};
/// use nalgebra::Vector6;
/// let p = VehicleParams::folaga();
/// let eps = Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral());
/// let g = restoring_gradient(&p, &Vector6::zeros(), &eps);
/// // more water makes the vehicle heavier: g sits on the left of Eq. 6, so its heave entry
/// // falls by the weight per kg, −g
/// assert!((g[(2, 1)] + p.g).abs() < 1e-12);
/// // moving the battery aft by a metre pitches with its weight m_p·g (level, θ = 0)
/// assert!((g[(4, 0)] - p.m_p * p.g).abs() < 1e-12);
/// ```
pub fn restoring_gradient(
    params: &VehicleParams,
    eta: &Vector6<f64>,
    eps: &Epsilon<f64>,
) -> SMatrix<f64, 6, 2> {
    let eta_d = eta.map(Dual64::from);
    let mut g = SMatrix::<f64, 6, 2>::zeros();
    for k in 0..2 {
        let mut e = Epsilon::new(eps.p.map(Dual64::from), Dual64::from(eps.b));
        if k == 0 {
            e.p.x.eps = 1.0;
        } else {
            e.b.eps = 1.0;
        }
        let gk = restoring_forces(params, &eta_d, &e);
        for i in 0..6 {
            g[(i, k)] = gk[i].eps;
        }
    }
    g
}

/// A row counts as acting when its reach is above this fraction of the largest reach of its
/// kind: $10^{-9}$, far above the rounding of a product of parameters ($\approx 10^{-16}$
/// relative) and far below any actuator worth the name.
pub const SERVICE_THRESHOLD: f64 = 1e-9;

/// The reach of each actuator on each DOF: $|B_{ij}|\,\bar u_j$ for the jets (N or N·m) and
/// $|G_{ik}|\,\bar r_k$ for the ε-rates (N/s or N·m/s), at the level, neutrally ballasted
/// attitude (battery mid-travel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reach {
    /// Jets: DOF × jet.
    pub jets: SMatrix<f64, 6, N_JETS>,
    /// ε-rates (battery, ballast) at their rate limits: DOF × rate.
    pub eps: SMatrix<f64, 6, 2>,
}

/// The reach of the vehicle's actuators ([`Reach`]).
///
/// # Example
/// ```
/// let p = hauv_model::VehicleParams::folaga();
/// let r = hauv_model::reach(&p);
/// assert_eq!(r.jets[(0, 0)], 20.0); // the stern jet pushes 20 N forward
/// assert!((r.eps[(2, 1)] - p.g * p.eps_b_rate_max).abs() < 1e-12); // the pump: ≈ 0.2 N/s
/// ```
pub fn reach(params: &VehicleParams) -> Reach {
    let b = configuration_matrix(&params.jets);
    let mut jets = SMatrix::<f64, 6, N_JETS>::zeros();
    for (j, jet) in params.jets.iter().enumerate() {
        let u = jet.thrust_max.abs().max(jet.thrust_min.abs());
        for i in 0..6 {
            jets[(i, j)] = b[(i, j)].abs() * u;
        }
    }
    let mut eta = Vector6::zeros();
    eta[2] = 1.0;
    let eps = Epsilon::new(params.eps_p_mid.into(), params.eps_b_neutral());
    let g = restoring_gradient(params, &eta, &eps);
    let rate = [params.eps_p_rate_max, params.eps_b_rate_max];
    let eps = SMatrix::<f64, 6, 2>::from_fn(|i, k| g[(i, k)].abs() * rate[k]);
    Reach { jets, eps }
}

/// How the actuators serve each DOF ([`Service`]), from the rows of $[\,B \mid G\,]$: fast
/// where a jet reaches it, else slow where the ballast or battery does, else passive.
///
/// # Example
/// ```
/// use hauv_model::{Service, VehicleParams, dof_services};
/// use Service::*;
/// // the Fòlaga: jets in surge, sway and yaw, ballast and battery in heave and pitch, and
/// // nothing in roll
/// assert_eq!(dof_services(&VehicleParams::folaga()), [Fast, Fast, Slow, Passive, Slow, Fast]);
/// ```
pub fn dof_services(params: &VehicleParams) -> [Service; 6] {
    let r = reach(params);
    let jet_max = r.jets.amax();
    let eps_max = r.eps.amax();
    std::array::from_fn(|i| {
        if jet_max > 0.0 && r.jets.row(i).amax() > SERVICE_THRESHOLD * jet_max {
            Service::Fast
        } else if eps_max > 0.0 && r.eps.row(i).amax() > SERVICE_THRESHOLD * eps_max {
            Service::Slow
        } else {
            Service::Passive
        }
    })
}
