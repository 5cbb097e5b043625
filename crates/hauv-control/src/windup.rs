//! Anti-windup for what the vehicle cannot push: the integral of $\tilde\eta$ and the fuzzy
//! consequents $\beta$ are integrated only in the DOF an actuator serves, and stopped while
//! they would push a DOF that is short of actuation further into its shortfall.
//!
//! **Method: conditional integration** (Åström & Hägglund, *Advanced PID Control*, ISA 2006,
//! §3.5; the same rule for adaptive parameters is the "stop adapting while the actuator
//! saturates" of Åström & Wittenmark, *Adaptive Control*, 2nd ed. 1995, ch. 11). Why this one:
//! it leaves the paper's law exactly as printed whenever nothing is short (every
//! `paper`-mode result stands bit for bit), needs no tuning constant (back-calculation needs a
//! tracking time constant per state and a map from body-frame shortfalls to earth-frame
//! integrals), and keeps $z$ the paper's $z$ (pseudo-control hedging would move the reference
//! by what the actuators miss, so the campaign's $\|z\|$ would measure the error to a hedged
//! reference, not to $\eta_d$).
//!
//! - **Passive DOF** (no row in $[B \mid G]$): no integral action and no adaptation at all —
//!   Assumption 3 takes them as passively stable internal dynamics. The integral is
//!   integrated in the body frame and only along the served DOF,
//!   $\Delta\!\int\tilde\eta = J\,(\mathbb 1_{served} \circ J^{-1}\tilde\eta)\,h$, and their
//!   $\beta_i$ stay at zero.
//! - **Short DOF** (the allocation's shortfall $s_i \ne 0$: a jet at its range or slew, or the
//!   ε-rate serving a slow DOF pinned at its limit, [`hauv_alloc`'s `Allocation::shortfall`]):
//!   $\beta_i$ is held while its increment $-\Gamma_i h\,Q(z_{2i})^TQ(z_{2i})\,z_{2i}$ of
//!   $\mathcal F_i$ has the sign of $s_i$; an integral component $j$ is held while its effect on
//!   $\tau$, $A_{:,j}\,\Delta\!\int_j$ with $A = -(J^T + K_2J^{-1}K_1)\,\kappa$ (the first-order
//!   dependence of $\tau$ on $\int\tilde\eta$ through $z_1$, $\alpha$ and $z_2$), has the sign of
//!   $s_i$ in any short DOF $i$. Integration that *reduces* the demand goes on.
//!
//! [`hauv_alloc`'s `Allocation::shortfall`]: https://docs.rs/hauv-alloc

use hauv_model::Service;
use nalgebra::{Matrix6, Vector6};

/// What the anti-windup held at one sample (for the log).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Held {
    /// Integral components held (earth frame, $x, y, z, \phi, \theta, \psi$).
    pub integral: [bool; 6],
    /// DOF whose $\beta_i$ were held (passive DOF included).
    pub beta: [bool; 6],
}

/// The increment of $\int\tilde\eta$ over one sample `h`, and which components were held.
///
/// # Example
/// ```
/// use hauv_control::integral_increment;
/// use hauv_model::Service::*;
/// use nalgebra::{Matrix6, Vector6};
/// let (j, k) = (Matrix6::identity(), Vector6::from_element(1.0));
/// let et = Vector6::new(0.1, 0.0, 0.0, 0.2, 0.0, 0.0);
/// // roll passive: its component is not integrated; surge short against the increment's push
/// let mut short = Vector6::zeros();
/// short[0] = -1.0; // the jets cannot give as much negative surge as asked
/// let (d, held) = integral_increment(&[Fast, Fast, Slow, Passive, Slow, Fast], &short,
///                                    &j, &j, &k, &k, &k, &et, 0.1);
/// assert_eq!(d[3], 0.0);          // roll: no integral action
/// assert!(held[0] && d[0] == 0.0); // a positive x-error integrates to a negative surge push
/// ```
#[allow(clippy::too_many_arguments)]
pub fn integral_increment(
    services: &[Service; 6],
    shortfall: &Vector6<f64>,
    j: &Matrix6<f64>,
    j_inv: &Matrix6<f64>,
    k1: &Vector6<f64>,
    k2: &Vector6<f64>,
    kappa: &Vector6<f64>,
    eta_tilde: &Vector6<f64>,
    h: f64,
) -> (Vector6<f64>, [bool; 6]) {
    let all_served = services.iter().all(|s| s.is_actuated());
    let mut d = if all_served {
        eta_tilde * h
    } else {
        let body = j_inv * eta_tilde;
        let served = Vector6::from_fn(|i, _| {
            if services[i].is_actuated() {
                body[i]
            } else {
                0.0
            }
        });
        j * served * h
    };
    let mut held = [false; 6];
    if shortfall.iter().all(|s| *s == 0.0) {
        return (d, held);
    }
    // A = −(Jᵀ + K₂ J⁻¹ K₁) κ: how τ moves per unit of ∫η̃
    let a = -(j.transpose() + Matrix6::from_diagonal(k2) * j_inv * Matrix6::from_diagonal(k1))
        * Matrix6::from_diagonal(kappa);
    for c in 0..6 {
        let col_max = a.column(c).amax();
        held[c] = (0..6).any(|i| {
            services[i].is_actuated()
                && shortfall[i] != 0.0
                && a[(i, c)].abs() > 1e-9 * col_max
                && shortfall[i] * a[(i, c)] * d[c] > 0.0
        });
        if held[c] {
            d[c] = 0.0;
        }
    }
    (d, held)
}

/// Which DOF may adapt their $\beta_i$ this sample: not the passive ones, and not a short one
/// whose adaptation would push $\mathcal F_i$ further into its shortfall (the increment of
/// $\mathcal F_i$ has the sign of $-z_{2i}$).
///
/// # Example
/// ```
/// use hauv_control::adaptation_allowed;
/// use hauv_model::Service::*;
/// use nalgebra::Vector6;
/// let s = [Fast, Fast, Slow, Passive, Slow, Fast];
/// let z2 = Vector6::new(0.1, 0.1, 0.0, 0.1, 0.0, 0.0);
/// let mut short = Vector6::zeros();
/// short[0] = -2.0; // surge cannot go lower: adapting on z₂ > 0 lowers F₁, held
/// short[1] = 2.0;  // sway cannot go higher: adapting on z₂ > 0 lowers F₂, allowed
/// let ok = adaptation_allowed(&s, &short, &z2);
/// assert_eq!(ok, [false, true, true, false, true, true]);
/// ```
pub fn adaptation_allowed(
    services: &[Service; 6],
    shortfall: &Vector6<f64>,
    z2: &Vector6<f64>,
) -> [bool; 6] {
    // held when s·(−z₂) > 0; the values are finite (a non-finite record stops the run)
    std::array::from_fn(|i| services[i].is_actuated() && shortfall[i] * z2[i] >= 0.0)
}
