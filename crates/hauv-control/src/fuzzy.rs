//! The Gaussian fuzzy compensator of Sec. IV: $\mathcal F_i = Q(z_{2i})^T\beta_i$ and its
//! adaptation law (Eq. 14).

use hauv_model::{Scalar, lift};
use serde::{Deserialize, Serialize};

/// Settings of the fuzzy system (the same rules for every DOF).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuzzySettings {
    /// Rule centres $\xi_j$ ($L$ = their number; the paper's Fig. 6 uses $L = 3$).
    pub xi: Vec<f64>,
    /// Rule widths $\sigma_j$ (same length as `xi`, positive).
    pub sigma: Vec<f64>,
    /// Adaptation gain $\Gamma$ per DOF; the paper's Eq. 14 has $\Gamma = 1$.
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    pub gamma: [f64; 6],
    /// σ-modification $\dot\beta_i = -\Gamma(Q z_{2i} + \sigma_m\beta_i)$; 0 (off) is the paper's law.
    #[serde(default)]
    pub sigma_mod: f64,
    /// Projection of every $\beta_{ij}$ onto $[-b, b]$; `None` (off) is the paper's law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta_box: Option<f64>,
}

impl Default for FuzzySettings {
    fn default() -> Self {
        FuzzySettings {
            xi: vec![-0.2, 0.0, 0.2],
            sigma: vec![0.2, 0.2, 0.2],
            gamma: [1.0; 6],
            sigma_mod: 0.0,
            beta_box: None,
        }
    }
}

impl FuzzySettings {
    /// Number of rules $L$.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_control::FuzzySettings::default().rules(), 3);
    /// ```
    pub fn rules(&self) -> usize {
        self.xi.len()
    }

    /// The normalised firing strengths
    /// $Q_j(z) = \mu_j(z)/\sum_k\mu_k(z)$, $\mu_j(z) = \exp[-((z-\xi_j)/\sigma_j)^2]$, written into `q`.
    ///
    /// Far from every centre all $\mu_j$ underflow; the rule of the nearest centre (in units of
    /// its width) then takes the whole weight, which is the limit of $Q$.
    ///
    /// # Example
    /// ```
    /// let f = hauv_control::FuzzySettings::default(); // centres −0.2, 0, 0.2
    /// let mut q = [0.0f64; 3];
    /// f.q(0.0, &mut q);
    /// assert!(q[1] > q[0] && (q[0] - q[2]).abs() < 1e-15); // the middle rule fires most
    /// assert!((q.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    /// ```
    pub fn q<T: Scalar>(&self, z: T, q: &mut [T]) {
        for ((qj, x), s) in q.iter_mut().zip(&self.xi).zip(&self.sigma) {
            let u = (z - lift::<T>(*x)) / lift::<T>(*s);
            *qj = u * u;
        }
        // shift by the smallest exponent: same ratios, no underflow
        let (kmin, emin) =
            q.iter().enumerate().skip(1).fold(
                (0, q[0]),
                |(k, m), (j, e)| if *e < m { (j, *e) } else { (k, m) },
            );
        let mut sum = lift::<T>(0.0);
        for (j, qj) in q.iter_mut().enumerate() {
            // the smallest is shifted to exp(−0) = 1 exactly: one exp fewer a call
            *qj = if j == kmin {
                lift::<T>(1.0)
            } else {
                (-(*qj - emin)).exp()
            };
            sum += *qj;
        }
        for qj in q.iter_mut() {
            *qj /= sum;
        }
    }
}
