//! The real vehicle's envelope in straight, level flight and in a vertical ascent: where the
//! open-loop heave–pitch mode loses stability (a sweep of [`crate::trim`] and
//! [`crate::linearize`] with the real actuators as inputs), and the fastest broadside ascent
//! the ballast alone can hold.

use crate::linearize::{InputSet, linearize};
use crate::modes::modes;
use crate::plant::Plant;
use crate::trim::{TrimSpec, trim};

/// The growth rate of the coupled heave–pitch mode of level flight at `speed` \[1/s\]: the
/// largest real part among the *oscillatory* modes whose dominant states include depth, heave
/// velocity, pitch or pitch rate (`z`, `w`, `theta`, `q`), with the jets, ballast and battery
/// as inputs, open loop. Negative: the mode decays.
///
/// # Example
/// ```
/// use hauv_model::{Plant, ValidParams, heave_pitch_growth};
/// let plant = Plant::new(ValidParams::folaga());
/// assert!(heave_pitch_growth(&plant, 0.5).unwrap() < 0.0); // stable at 0.5 m/s
/// assert!(heave_pitch_growth(&plant, 1.0).unwrap() > 0.2); // λ ≈ 0.25 ± 0.11i at 1 m/s
/// ```
pub fn heave_pitch_growth(plant: &Plant, speed: f64) -> Result<f64, String> {
    let t = trim(plant, &TrimSpec::level(speed), InputSet::Jets)
        .map_err(|e| format!("level trim at {speed} m/s: {e}"))?;
    let lin = linearize(plant, &t.state, &t.input, InputSet::Jets)
        .map_err(|e| format!("linearisation at {speed} m/s: {e}"))?;
    let m = modes(&lin).map_err(|e| format!("modes at {speed} m/s: {e}"))?;
    Ok(m.modes
        .iter()
        .filter(|md| md.im.abs() > 1e-6)
        .filter(|md| {
            md.dominant
                .iter()
                .any(|d| ["z", "w", "theta", "q"].contains(d))
        })
        .map(|md| md.re)
        .fold(f64::NEG_INFINITY, f64::max))
}

/// Most bisection steps of [`heave_pitch_boundary`]: 60 halve any bracket below 10⁻¹⁸ of it.
const MAX_BISECTIONS: usize = 60;

/// The level-flight speed in `[lo, hi]` where the heave–pitch mode's growth rate
/// ([`heave_pitch_growth`]) changes sign, by bisection to `tol` m/s. An error when the mode
/// is not stable at `lo` and unstable at `hi`.
///
/// # Example
/// ```
/// use hauv_model::{Plant, ValidParams, heave_pitch_boundary};
/// let plant = Plant::new(ValidParams::folaga());
/// let u = heave_pitch_boundary(&plant, 0.3, 1.0, 0.005).unwrap();
/// assert!((u - 0.65).abs() < 0.01, "{u}");
/// ```
pub fn heave_pitch_boundary(plant: &Plant, lo: f64, hi: f64, tol: f64) -> Result<f64, String> {
    if !(lo.is_finite() && hi.is_finite() && 0.0 <= lo && lo < hi && tol > 0.0) {
        return Err(format!(
            "expected 0 ≤ lo < hi and tol > 0, found lo = {lo}, hi = {hi}, tol = {tol}"
        ));
    }
    let (mut a, mut b) = (lo, hi);
    if heave_pitch_growth(plant, a)? >= 0.0 {
        return Err(format!("the heave–pitch mode is not stable at {a} m/s"));
    }
    if heave_pitch_growth(plant, b)? < 0.0 {
        return Err(format!("the heave–pitch mode is stable up to {b} m/s"));
    }
    for _ in 0..MAX_BISECTIONS {
        if b - a <= tol {
            break;
        }
        let mid = 0.5 * (a + b);
        if heave_pitch_growth(plant, mid)? < 0.0 {
            a = mid;
        } else {
            b = mid;
        }
    }
    Ok(0.5 * (a + b))
}

/// The fastest vertical, level (broadside) ascent the ballast alone holds \[m/s\]: emptying the
/// tank from its neutral fill gives at most $g\,\epsilon_{b,0}$ of lift, which balances the
/// heave drag $d_{l,3}w + d_{q,3}w^2$ at this speed. `None` for a hull with no heave
/// damping (no finite limit).
///
/// # Example
/// ```
/// let p = hauv_model::VehicleParams::folaga();
/// let w = hauv_model::broadside_ascent_limit(&p).unwrap();
/// assert!(w > 0.1 && w < 0.15, "{w}"); // the paper's 0.25 m/s is out of reach
/// ```
pub fn broadside_ascent_limit(p: &crate::VehicleParams) -> Option<f64> {
    let lift = p.g * p.eps_b_neutral().clamp(0.0, p.eps_b_max);
    let (a, b) = (p.d_q[2], p.d_l[2]);
    let w = if a > 0.0 {
        (-b + (b * b + 4.0 * a * lift).sqrt()) / (2.0 * a)
    } else if b > 0.0 {
        lift / b
    } else {
        return None;
    };
    w.is_finite().then_some(w)
}
