//! The quasi-static gap: how far the printed $T(\nu,\epsilon)\dot\epsilon$ of Eq. 2–5 is from the
//! exact one, as a function of the actuator rates.

use crate::sample::rng_for;
use hauv_model::{Epsilon, ModelForm, VehicleParams, cog_rate, rigid_body};
use nalgebra::{Vector3, Vector6};
use rand::RngExt;

/// One row of the gap table.
#[derive(Debug, Clone, PartialEq)]
pub struct GapRow {
    /// Actuator rates as a fraction of the published limits.
    pub fraction: f64,
    /// Largest $|\dot r_g|$ seen \[m/s\].
    pub rg_dot: f64,
    /// Largest force part of $(T_{printed} - T_{exact})\dot\epsilon$ \[N\].
    pub gap_force: f64,
    /// Largest moment part \[N·m\].
    pub gap_moment: f64,
    /// Largest force part of $T_{exact}\dot\epsilon$ \[N\].
    pub exact_force: f64,
}

/// The gap over `n` random states per rate fraction (seeded).
///
/// # Example
/// ```
/// let rows = hauv_verify::gap::quasi_static_gap(1, 20);
/// assert!(!rows.is_empty());
/// ```
pub fn quasi_static_gap(seed: u64, n: usize) -> Vec<GapRow> {
    let p = VehicleParams::folaga();
    let mut rng = rng_for(seed, "quasi-static-gap");
    [0.0, 0.25, 0.5, 1.0, 2.0, 5.0]
        .iter()
        .map(|&f| {
            let mut row = GapRow {
                fraction: f,
                rg_dot: 0.0,
                gap_force: 0.0,
                gap_moment: 0.0,
                exact_force: 0.0,
            };
            for _ in 0..n {
                let mut u = |a: f64| rng.random_range(-a..=a);
                let nu = Vector6::new(u(2.0), u(2.0), u(2.0), u(0.5), u(0.5), u(0.5));
                let (lo, hi) = p.eps_p_x_range();
                let eps = Epsilon::new(
                    Vector3::new(
                        lo + (hi - lo) * (u(0.5) + 0.5),
                        p.eps_p_mid[1],
                        p.eps_p_mid[2],
                    ),
                    p.eps_b_max * (u(0.5) + 0.5),
                );
                let sign = |x: f64| if x >= 0.0 { 1.0 } else { -1.0 };
                let eps_dot = Epsilon::new(
                    Vector3::new(f * p.eps_p_rate_max * sign(u(1.0)), 0.0, 0.0),
                    f * p.eps_b_rate_max * sign(u(1.0)),
                );
                let ed = eps_dot.stacked();
                let exact = rigid_body(&p, ModelForm::Corrected, &nu, &eps).t * ed;
                let printed = rigid_body(&p, ModelForm::AsPrinted, &nu, &eps).t * ed;
                let d = printed - exact;
                row.gap_force = row.gap_force.max(d.fixed_rows::<3>(0).norm());
                row.gap_moment = row.gap_moment.max(d.fixed_rows::<3>(3).norm());
                row.exact_force = row.exact_force.max(exact.fixed_rows::<3>(0).norm());
                row.rg_dot = row.rg_dot.max(cog_rate(&p, &eps, &eps_dot).0.norm());
            }
            row
        })
        .collect()
}
