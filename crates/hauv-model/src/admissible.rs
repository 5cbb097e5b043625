//! What the physics of the vehicle rules out: the admissible plant states.
//!
//! [`check_state`] is applied to every state a user gives (`hauv model --state`, a mission's
//! start) before the model is evaluated, so that an impossible input is an error naming its
//! field rather than a number that means nothing.

use crate::error::StateError;
use crate::input::fmt_num;
use crate::params::VehicleParams;
use crate::plant::PlantState;

/// Largest admissible speed $\|v_o^b\|$ \[m/s\]: ten times the Fòlaga's top speed (2 m/s); the
/// closed-loop simulation treats anything faster as divergence.
pub const MAX_SPEED: f64 = 20.0;
/// Largest admissible angular rate $\|\omega^b\|$ \[rad/s\] (about 3 turns per second).
pub const MAX_ANGULAR_RATE: f64 = 20.0;
/// Deepest admissible position of the centre of buoyancy \[m\]: the deepest ocean trench.
pub const MAX_DEPTH: f64 = 11_000.0;
/// Largest admissible horizontal coordinate $|x|, |y|$ \[m\]: a quarter of the Earth's
/// circumference; beyond it a flat NED frame (Assumption 1) means nothing.
pub const MAX_HORIZONTAL: f64 = 1.0e7;
/// Largest admissible $|\phi|$, $|\psi|$ \[rad\]: a thousand turns; beyond it an angle has lost
/// more than $10^{-12}$ rad of its precision to rounding.
pub const MAX_ANGLE: f64 = 2000.0 * std::f64::consts::PI;

/// The highest admissible position of the centre of buoyancy, $z \ge -D/2$: the model is of a
/// submerged hull (buoyancy $\rho g\nabla$ of the whole volume), so the COB can be at most one
/// hull radius above the water line.
///
/// # Example
/// ```
/// let p = hauv_model::ValidParams::folaga();
/// assert_eq!(hauv_model::min_z(&p), -0.0775); // the COB at most a hull radius above the surface
/// ```
pub fn min_z(p: &VehicleParams) -> f64 {
    -p.diameter / 2.0
}

/// Checks a plant state against the vehicle, naming the offending field (`eta[2]`, `nu`,
/// `eps_p[1]`, …) as spelled in the state file:
///
/// - every number is finite;
/// - $-D/2 \le z \le$ [`MAX_DEPTH`], $|x|, |y| \le$ [`MAX_HORIZONTAL`], $|\phi|, |\psi| \le$
///   [`MAX_ANGLE`] (the pitch singularity is the model's own error, Assumption 3);
/// - $\|v\| \le$ [`MAX_SPEED`], $\|\omega\| \le$ [`MAX_ANGULAR_RATE`];
/// - the battery is on its rail: $x_p$ within the travel, $(y_p, z_p)$ those of `eps_p_mid`,
///   and it moves along the rail at most at `eps_p_rate_max`;
/// - the ballast water is within the tank, $0 \le \epsilon_b \le$ `eps_b_max`, and changes at
///   most at `eps_b_rate_max`.
///
/// # Example
/// ```
/// use hauv_model::{check_state, PlantState, VehicleParams};
/// let p = VehicleParams::folaga();
/// let mut x = PlantState::at_rest(&p);
/// assert!(check_state(&p, &x, "state.json").is_ok());
/// x.eps.p.y = 5.0; // 5 m off the centre line of a 0.155 m hull
/// let e = check_state(&p, &x, "state.json").unwrap_err();
/// assert_eq!(e.field(), Some("eps_p[1]"));
/// ```
pub fn check_state(p: &VehicleParams, x: &PlantState, source: &str) -> Result<(), StateError> {
    let bad = |field: String, reason: String| StateError::Invalid {
        source_name: source.to_string(),
        field,
        reason,
    };
    let groups: [(&str, &[f64]); 6] = [
        ("eta", x.eta.as_slice()),
        ("nu", x.nu.as_slice()),
        ("eps_p", x.eps.p.as_slice()),
        ("eps_b", std::slice::from_ref(&x.eps.b)),
        ("eps_p_dot", x.eps_dot.p.as_slice()),
        ("eps_b_dot", std::slice::from_ref(&x.eps_dot.b)),
    ];
    for (name, xs) in groups {
        if let Some(i) = xs.iter().position(|v| !v.is_finite()) {
            let field = if xs.len() == 1 {
                name.to_string()
            } else {
                format!("{name}[{i}]")
            };
            return Err(bad(
                field,
                format!("expected a finite number, found {}", fmt_num(xs[i])),
            ));
        }
    }
    let z = x.eta[2];
    if z < min_z(p) {
        return Err(bad(
            "eta[2]".into(),
            format!(
                "z = {} m puts the centre of buoyancy above the water (z ≥ −D/2 = {} m for the submerged hull the model describes)",
                fmt_num(z),
                min_z(p)
            ),
        ));
    }
    if z > MAX_DEPTH {
        return Err(bad(
            "eta[2]".into(),
            format!(
                "z = {} m is deeper than any ocean ({MAX_DEPTH} m)",
                fmt_num(z)
            ),
        ));
    }
    for i in 0..2 {
        if x.eta[i].abs() > MAX_HORIZONTAL {
            return Err(bad(
                format!("eta[{i}]"),
                format!(
                    "|{}| m exceeds {MAX_HORIZONTAL:e} m, where a flat NED frame (Assumption 1) no longer holds",
                    fmt_num(x.eta[i])
                ),
            ));
        }
    }
    for i in [3, 5] {
        if x.eta[i].abs() > MAX_ANGLE {
            return Err(bad(
                format!("eta[{i}]"),
                format!(
                    "|{}| rad is more than a thousand turns (≤ {MAX_ANGLE:.0} rad)",
                    fmt_num(x.eta[i])
                ),
            ));
        }
    }
    let speed = x.nu.fixed_rows::<3>(0).norm();
    if speed > MAX_SPEED {
        return Err(bad(
            "nu".into(),
            format!(
                "speed ‖v‖ = {} m/s exceeds {MAX_SPEED} m/s (ten times the Fòlaga's top speed)",
                fmt_num(speed)
            ),
        ));
    }
    let rate = x.nu.fixed_rows::<3>(3).norm();
    if rate > MAX_ANGULAR_RATE {
        return Err(bad(
            "nu".into(),
            format!(
                "angular rate ‖ω‖ = {} rad/s exceeds {MAX_ANGULAR_RATE} rad/s",
                fmt_num(rate)
            ),
        ));
    }
    let (lo, hi) = p.eps_p_x_range();
    if !(lo..=hi).contains(&x.eps.p.x) {
        return Err(bad(
            "eps_p[0]".into(),
            format!(
                "x_p = {} m outside the battery travel [{lo}, {hi}] m",
                fmt_num(x.eps.p.x)
            ),
        ));
    }
    // the rail: y and z of the battery are fixed (`eps_p_mid`); a hand-typed copy may round
    let rail_tol = 1e-9 * p.diameter;
    for i in 1..3 {
        if (x.eps.p[i] - p.eps_p_mid[i]).abs() > rail_tol {
            return Err(bad(
                format!("eps_p[{i}]"),
                format!(
                    "{} m: the battery moves along its rail (x only); its {} coordinate is eps_p_mid[{i}] = {} m (hull radius {} m)",
                    fmt_num(x.eps.p[i]),
                    ["x", "y", "z"][i],
                    p.eps_p_mid[i],
                    p.diameter / 2.0
                ),
            ));
        }
        if x.eps_dot.p[i] != 0.0 {
            return Err(bad(
                format!("eps_p_dot[{i}]"),
                format!(
                    "{} m/s: the battery moves along its rail (x only), so this rate is 0",
                    fmt_num(x.eps_dot.p[i])
                ),
            ));
        }
    }
    if x.eps_dot.p.x.abs() > p.eps_p_rate_max {
        return Err(bad(
            "eps_p_dot[0]".into(),
            format!(
                "{} m/s exceeds the battery drive's limit {} m/s",
                fmt_num(x.eps_dot.p.x),
                p.eps_p_rate_max
            ),
        ));
    }
    if !(0.0..=p.eps_b_max).contains(&x.eps.b) {
        return Err(bad(
            "eps_b".into(),
            format!(
                "{} kg outside the tank range [0, {}] kg",
                fmt_num(x.eps.b),
                p.eps_b_max
            ),
        ));
    }
    if x.eps_dot.b.abs() > p.eps_b_rate_max {
        return Err(bad(
            "eps_b_dot".into(),
            format!(
                "{} kg/s exceeds the ballast pump's limit {} kg/s",
                fmt_num(x.eps_dot.b),
                p.eps_b_rate_max
            ),
        ));
    }
    Ok(())
}
