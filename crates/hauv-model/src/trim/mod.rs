//! Trim: the internal masses, thrusts and attitude that make a steady motion an equilibrium of
//! the complete plant.
//!
//! A steady motion ([`TrimSpec`]) fixes the speed along the path $U$ (or leaves it free, for
//! a glide), the flight-path angle $\gamma$ (positive climbing), the heading $\psi$, a turn
//! rate $\dot\psi$ and the depth. The unknowns are $z = (\phi, \theta, u, v, w, \epsilon_b,
//! \epsilon_{p,x}[, U], \text{inputs})$ — the inputs being the jet thrusts (real actuation),
//! $\tau$ (ideal), or none (thrusters off); the body rates are those of the turn,
//! $\omega = T_\Theta^{-1}(0, 0, \dot\psi)$, and $\dot\epsilon = 0$. The equations are
//! $\dot\nu = 0$ (Eq. 6) and the velocity: along-heading horizontal speed $U\cos\gamma$ and
//! $\dot z = -U\sin\gamma$ (sideslip is free).
//!
//! Newton's method with the exact Jacobian (multi-component dual numbers through
//! [`Plant::state_derivative`]) and a backtracking line search; each step is the
//! minimum-norm least-squares solution of the scaled linear system by faer's SVD, which
//! reveals the rank: when there are more unknowns than independent equations (the trim is not
//! unique) each step moves least from where Newton is, so the reported trim is the member of
//! the family that these steps reach from the initial guess — level, neutral ballast, battery
//! at mid-travel, no thrust (a glide: at the path angle, 0.3 m/s, 10 % of the tank heavy or
//! light). That member is near the guess but in general not the nearest one: along the 45°
//! glide's family, faster glides with more ballast are closer to the guess in the scaled
//! norm than the one reported (`tests/trim.rs` measures it).

mod newton;

use crate::error::ModelError;
use crate::jets::N_JETS;
use crate::linearize::{InputSet, state_derivative_with};
use crate::mass::Epsilon;
use crate::plant::{Plant, PlantState, STATE_DIM};
use crate::scalar::{Scalar, lift};
use nalgebra::{SVector, Vector3, Vector6};

/// A steady motion to trim for.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub struct TrimSpec {
    /// Speed along the path \[m/s\]; `None` leaves it to the trim (a glide).
    pub speed: Option<f64>,
    /// Flight-path angle $\gamma$ \[rad\], positive climbing.
    pub flight_path: f64,
    /// Heading $\psi$ \[rad\].
    pub heading: f64,
    /// Turn rate $\dot\psi$ \[rad/s\].
    pub turn_rate: f64,
    /// Depth \[m\] (NED z).
    pub depth: f64,
    /// Are the thrusters available? `false`: a glide on ballast and battery alone.
    pub thrusters: bool,
}

impl TrimSpec {
    /// Straight and level at `speed` m/s, 10 m deep, heading north, thrusters on.
    ///
    /// # Example
    /// ```
    /// use hauv_model::TrimSpec;
    /// let s = TrimSpec::level(1.0);
    /// assert_eq!((s.speed, s.flight_path, s.thrusters), (Some(1.0), 0.0, true));
    /// ```
    pub fn level(speed: f64) -> Self {
        TrimSpec {
            speed: Some(speed),
            flight_path: 0.0,
            heading: 0.0,
            turn_rate: 0.0,
            depth: 10.0,
            thrusters: true,
        }
    }
    /// A glide on ballast and battery at flight-path angle `gamma` (negative: descending),
    /// speed free, thrusters off.
    ///
    /// # Example
    /// ```
    /// use hauv_model::TrimSpec;
    /// let s = TrimSpec::glide(-45f64.to_radians());
    /// assert!(s.speed.is_none() && !s.thrusters); // the speed is what the glide finds
    /// ```
    pub fn glide(gamma: f64) -> Self {
        TrimSpec {
            speed: None,
            flight_path: gamma,
            thrusters: false,
            ..TrimSpec::level(0.0)
        }
    }
    /// With a turn rate.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{InputSet, Plant, TrimSpec, ValidParams, trim};
    /// let plant = Plant::new(ValidParams::folaga());
    /// let t = trim(&plant, &TrimSpec::level(1.0).with_turn_rate(0.05), InputSet::Jets).unwrap();
    /// assert!((t.state.nu[5] - 0.05).abs() < 1e-6 && t.residual < 1e-9);
    /// ```
    pub fn with_turn_rate(mut self, r: f64) -> Self {
        self.turn_rate = r;
        self
    }
    /// At another depth.
    ///
    /// # Example
    /// ```
    /// use hauv_model::TrimSpec;
    /// assert_eq!(TrimSpec::level(0.5).with_depth(30.0).depth, 30.0);
    /// ```
    pub fn with_depth(mut self, z: f64) -> Self {
        self.depth = z;
        self
    }
}

/// Why no trim was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TrimError {
    /// The model failed at an iterate (singular pitch, non-finite value, …).
    #[error("trim: {0}")]
    Model(#[from] ModelError),
    /// A specification value is not finite or out of range.
    #[error("trim: {0}")]
    Spec(String),
    /// A glide converged to the trivial solution, speed 0: no steady glide at this angle.
    #[error(
        "no glide at this flight-path angle: the only equilibrium found has speed {speed:.1e} m/s (the hull has no wings: its glide comes from its drag anisotropy, which limits how shallow it can be)"
    )]
    NoGlide {
        /// The speed of the trivial solution.
        speed: f64,
    },
    /// Newton stalled: the equations have no solution near the initial guess (least
    /// residual reached given).
    #[error(
        "no trim: Newton stalled after {iterations} iterations with residual {residual:.3e} (the steady motion is not an equilibrium of the model near level flight)"
    )]
    NoTrim {
        /// Iterations done.
        iterations: usize,
        /// Largest equation residual at the best iterate.
        residual: f64,
    },
}

/// An actuator limit at the trim.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LimitUse {
    /// Which actuator (`eps_b`, `eps_p_x`, `thrust_stern`, `tau_X`, …).
    pub name: &'static str,
    /// The trim value.
    pub value: f64,
    /// Lower limit.
    pub lo: f64,
    /// Upper limit.
    pub hi: f64,
    /// By how much the value exceeds the range (0 inside it).
    pub excess: f64,
}

/// A solved trim.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Trim {
    /// The specification.
    pub spec: TrimSpec,
    /// The inputs' meaning.
    pub actuation: InputSet,
    /// The equilibrium state.
    pub state: PlantState,
    /// The inputs, in [`InputSet::input_names`] order (ε commands 0).
    pub input: Vec<f64>,
    /// Speed along the path \[m/s\] (given, or found for a glide).
    pub speed: f64,
    /// Largest equation residual (accelerations in m/s², rad/s²; speeds in m/s).
    pub residual: f64,
    /// Newton iterations.
    pub iterations: usize,
    /// Number of unknowns and the rank of the Jacobian at the trim: fewer equations than
    /// unknowns (or a rank below them) means the trim is not unique and this is the member
    /// that minimum-norm Newton steps reach from the initial guess (see the module docs).
    pub unknowns: usize,
    /// Rank of the Jacobian at the trim.
    pub rank: usize,
    /// Every actuator with its range.
    pub limits: Vec<LimitUse>,
}

impl Trim {
    /// The trim as JSON: what `hauv trim --json` writes and Python's `hauv.trim()` returns
    /// (angles in degrees, the inputs and limits by name).
    ///
    /// # Example
    /// ```
    /// use hauv_model::{InputSet, Plant, TrimSpec, ValidParams, trim};
    /// let t = trim(&Plant::new(ValidParams::folaga()), &TrimSpec::level(1.0), InputSet::Jets).unwrap();
    /// let j = t.to_json();
    /// assert_eq!(j["speed"], 1.0);
    /// assert_eq!(j["inputs"].as_array().unwrap().len(), 5);
    /// ```
    pub fn to_json(&self) -> serde_json::Value {
        let t = self;
        let s = &t.state;
        serde_json::json!({
            "actuation": t.actuation.name(),
            "speed": t.speed,
            "flight_path_deg": t.spec.flight_path.to_degrees(),
            "turn_rate_deg": t.spec.turn_rate.to_degrees(),
            "depth": t.spec.depth,
            "thrusters": t.spec.thrusters,
            "eta": s.eta.as_slice(),
            "nu": s.nu.as_slice(),
            "eps_p": s.eps.p.as_slice(),
            "eps_b": s.eps.b,
            "inputs": t.actuation.input_names().iter().zip(&t.input)
                .map(|(n, v)| serde_json::json!({"name": n, "value": v})).collect::<Vec<_>>(),
            "limits": t.limits.iter().map(|l| serde_json::json!({
                "name": l.name, "value": l.value, "lo": l.lo, "hi": l.hi, "excess": l.excess,
            })).collect::<Vec<_>>(),
            "reachable": t.reachable(),
            "residual": t.residual,
            "iterations": t.iterations,
            "unknowns": t.unknowns,
            "rank": t.rank,
            "unique": t.rank == t.unknowns,
        })
    }

    /// Is every actuator within its range?
    ///
    /// # Example
    /// ```
    /// use hauv_model::{InputSet, Plant, TrimSpec, ValidParams, trim};
    /// let plant = Plant::new(ValidParams::folaga());
    /// assert!(trim(&plant, &TrimSpec::level(1.0), InputSet::Jets).unwrap().reachable());
    /// ```
    pub fn reachable(&self) -> bool {
        self.limits.iter().all(|l| l.excess == 0.0)
    }
    /// The limits exceeded, with the excess.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{InputSet, Plant, TrimSpec, ValidParams, trim};
    /// let plant = Plant::new(ValidParams::folaga());
    /// // a 60° glide needs the battery further forward than it travels
    /// let t = trim(&plant, &TrimSpec::glide(-60f64.to_radians()), InputSet::Jets).unwrap();
    /// assert!(!t.reachable());
    /// assert!(t.binding().iter().any(|l| l.name == "eps_p_x" && l.excess > 0.0));
    /// ```
    pub fn binding(&self) -> Vec<&LimitUse> {
        self.limits.iter().filter(|l| l.excess > 0.0).collect()
    }
}

/// Slowest speed accepted as a glide \[m/s\]: 1 mm/s, far below any real glide (≈ 0.2 m/s)
/// and far above the 1e-10 of the trivial solution's residual.
const MIN_GLIDE_SPEED: f64 = 1e-3;

struct Layout {
    speed_free: bool,
    inputs: usize,
}

impl Layout {
    fn n(&self) -> usize {
        7 + self.speed_free as usize + self.inputs
    }
}

/// One trim problem: the plant, the motion, the unknowns' layout and the inputs' meaning.
struct Problem<'a> {
    plant: &'a Plant,
    spec: &'a TrimSpec,
    lay: Layout,
    actuation: InputSet,
}

impl Problem<'_> {
    /// The state, inputs and speed of an unknown vector.
    fn unpack<T: Scalar>(&self, z: &[T]) -> Result<(SVector<T, STATE_DIM>, Vec<T>, T), ModelError> {
        let (spec, lay, actuation) = (self.spec, &self.lay, self.actuation);
        let p = self.plant.params();
        let eta = Vector6::new(
            lift(0.0),
            lift(0.0),
            lift(spec.depth),
            z[0],
            z[1],
            lift(spec.heading),
        );
        let tinv = crate::kinematics::jacobian_inverse(&eta)?;
        let omega = tinv.fixed_view::<3, 3>(3, 3)
            * Vector3::new(lift(0.0), lift(0.0), lift(spec.turn_rate));
        let nu = Vector6::new(z[2], z[3], z[4], omega.x, omega.y, omega.z);
        let eps = Epsilon::new(
            Vector3::new(z[6], lift(p.eps_p_mid[1]), lift(p.eps_p_mid[2])),
            z[5],
        );
        // a steady state: ε at rest
        let zero = lift::<T>(0.0);
        let x = crate::PlantState {
            eta,
            nu,
            eps,
            eps_dot: Epsilon::new(Vector3::from_element(zero), zero),
        }
        .to_vector();
        let speed = if lay.speed_free {
            z[7]
        } else {
            lift(spec.speed.unwrap_or(0.0))
        };
        let first = 7 + lay.speed_free as usize;
        let mut u: Vec<T> = vec![lift(0.0); actuation.inputs()];
        u[..lay.inputs].copy_from_slice(&z[first..first + lay.inputs]);
        Ok((x, u, speed))
    }

    /// The 8 trim equations at `z`.
    fn residual<T: Scalar>(&self, z: &[T]) -> Result<[T; 8], ModelError> {
        let spec = self.spec;
        let (x, u, speed) = self.unpack(z)?;
        let f = state_derivative_with(self.plant, self.actuation, &x, &u)?;
        let (s, co) = (lift::<T>(spec.heading.sin()), lift::<T>(spec.heading.cos()));
        let (sg, cg) = (
            lift::<T>(spec.flight_path.sin()),
            lift::<T>(spec.flight_path.cos()),
        );
        Ok([
            f[6],
            f[7],
            f[8],
            f[9],
            f[10],
            f[11],
            f[0] * co + f[1] * s - speed * cg,
            f[2] + speed * sg,
        ])
    }

    /// The equations and their exact Jacobian (N unknowns, one dual evaluation).
    fn jacobian<const N: usize>(
        &self,
        z: &[f64],
    ) -> Result<([f64; 8], faer::Mat<f64>), ModelError> {
        let r = self.residual(&crate::linearize::seeded::<N>(z))?;
        let mut j = faer::Mat::<f64>::zeros(8, N);
        for (i, ri) in r.iter().enumerate() {
            let g = crate::linearize::gradient(ri);
            for k in 0..N {
                j[(i, k)] = g[k];
            }
        }
        Ok((r.map(|v| v.re), j))
    }

    fn jacobian_any(&self, z: &[f64]) -> Result<([f64; 8], faer::Mat<f64>), ModelError> {
        match z.len() {
            7 => self.jacobian::<7>(z),
            8 => self.jacobian::<8>(z),
            10 => self.jacobian::<10>(z),
            11 => self.jacobian::<11>(z),
            13 => self.jacobian::<13>(z),
            _ => self.jacobian::<14>(z),
        }
    }
}

/// Solves for the trim of `spec` with the given actuation.
///
/// # Example
/// ```
/// use hauv_model::{InputSet, Plant, TrimSpec, VehicleParams, trim};
/// let plant = Plant::new(hauv_model::ValidParams::folaga());
/// let t = trim(&plant, &TrimSpec::level(1.0), InputSet::Jets).unwrap();
/// assert!(t.residual < 1e-9 && t.reachable());
/// assert!((t.state.nu[0] - 1.0).abs() < 1e-6); // ≈ 1 m/s surge (level within 0.01°)
/// assert!(t.input[0] > 0.0);                  // the stern jet pushes against the drag
/// ```
pub fn trim(plant: &Plant, spec: &TrimSpec, actuation: InputSet) -> Result<Trim, TrimError> {
    let p = plant.params();
    let vals = [
        spec.flight_path,
        spec.heading,
        spec.turn_rate,
        spec.depth,
        spec.speed.unwrap_or(0.0),
    ];
    if !vals.iter().all(|v| v.is_finite()) {
        return Err(TrimError::Spec("every value must be finite".into()));
    }
    if spec.flight_path.abs() >= std::f64::consts::FRAC_PI_2 {
        return Err(TrimError::Spec(format!(
            "flight-path angle {:.1}° must be within ±90°",
            spec.flight_path.to_degrees()
        )));
    }
    if spec.turn_rate.abs() > crate::MAX_ANGULAR_RATE {
        return Err(TrimError::Spec(format!(
            "turn rate must be within ±{} rad/s",
            crate::MAX_ANGULAR_RATE
        )));
    }
    if spec
        .speed
        .is_some_and(|u| !(0.0..=crate::MAX_SPEED).contains(&u))
    {
        return Err(TrimError::Spec(format!(
            "speed must be in [0, {}] m/s",
            crate::MAX_SPEED
        )));
    }
    let inputs = if spec.thrusters {
        match actuation {
            InputSet::Tau => 6,
            InputSet::Jets => N_JETS,
        }
    } else {
        0
    };
    let lay = Layout {
        speed_free: spec.speed.is_none(),
        inputs,
    };
    let n = lay.n();
    let speed_free = lay.speed_free;
    let prob = Problem {
        plant,
        spec,
        lay,
        actuation,
    };
    let (x_lo, x_hi) = p.eps_p_x_range();
    let z0 = initial_guess(p, spec, n);
    let thrust_scale = |k: usize| match actuation {
        InputSet::Jets => p.jets[k].thrust_max.abs().max(1.0),
        InputSet::Tau => p.tau_max[k].max(1.0),
    };
    let mut scale = vec![
        1.0,
        1.0,
        1.0,
        1.0,
        1.0,
        p.eps_b_max,
        p.eps_p_travel.max(1e-3),
    ];
    if speed_free {
        scale.push(1.0);
    }
    scale.extend((0..inputs).map(thrust_scale));
    let o = newton::solve(|z| prob.jacobian_any(z), z0, &scale)?;
    if !o.converged() {
        return Err(TrimError::NoTrim {
            iterations: o.iterations,
            residual: o.residual,
        });
    }
    // the rank at the trim itself (the last step's was taken before it)
    let rank = newton::step(&o.j, &o.r, &scale).map_or(o.rank, |(_, rk)| rk);
    let (z, res, iterations) = (o.z, o.residual, o.iterations);
    let (x, u, speed) = prob.unpack(&z)?;
    // a glide's speed is free, and U = 0 satisfies every velocity equation: that is no glide
    if speed_free && speed < MIN_GLIDE_SPEED {
        return Err(TrimError::NoGlide { speed });
    }
    let state = PlantState::from_vector(&x);
    let mut limits = vec![
        limit("eps_b", state.eps.b, 0.0, p.eps_b_max),
        limit("eps_p_x", state.eps.p.x, x_lo, x_hi),
    ];
    let names = actuation.input_names();
    for (k, name) in names.iter().take(inputs).enumerate() {
        let (lo, hi) = match actuation {
            InputSet::Jets => (p.jets[k].thrust_min, p.jets[k].thrust_max),
            InputSet::Tau => (-p.tau_max[k], p.tau_max[k]),
        };
        limits.push(limit(name, u[k], lo, hi));
    }
    Ok(Trim {
        spec: *spec,
        actuation,
        state,
        input: u,
        speed,
        residual: res,
        iterations,
        unknowns: n,
        rank,
        limits,
    })
}

/// The initial guess, in the unknowns' order $(\phi, \theta, u, v, w, \epsilon_b,
/// \epsilon_{p,x}[, U], \text{inputs})$: the path's pitch $\theta = \gamma$, no roll, neutral
/// ballast, the battery at mid-travel and no thrust; a given speed is flown as surge
/// $u = U\cos\gamma$, a glide starts at $u = U = 0.3$ m/s with 10 % of the tank
/// $\epsilon_{b,\max}$ heavy (descending) or light (climbing).
fn initial_guess(p: &crate::params::VehicleParams, spec: &TrimSpec, n: usize) -> Vec<f64> {
    let mut z = vec![0.0; n];
    z[1] = spec.flight_path;
    z[5] = p.eps_b_neutral();
    z[6] = p.eps_p_mid[0];
    match spec.speed {
        Some(speed) => z[2] = speed * spec.flight_path.cos(),
        None => {
            z[2] = 0.3;
            z[7] = 0.3;
            z[5] += (0.1 * p.eps_b_max).copysign(-spec.flight_path);
        }
    }
    z
}

fn limit(name: &'static str, value: f64, lo: f64, hi: f64) -> LimitUse {
    LimitUse {
        name,
        value,
        lo,
        hi,
        excess: (lo - value).max(value - hi).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::params::VehicleParams;

    /// The documented guess on a vehicle whose tank is not 1 kg (the Fòlaga's is, where 10 %
    /// of the tank and a tenth of a kilogram coincide) and on a climb (where $U\cos\gamma$
    /// and $U$ differ).
    #[test]
    fn the_initial_guess_is_the_documented_one() {
        let p = VehicleParams {
            eps_b_max: 2.5,
            ..VehicleParams::folaga()
        };
        let neutral = p.eps_b_neutral();
        let climb = (10f64).to_radians();
        let level = initial_guess(
            &p,
            &TrimSpec {
                flight_path: climb,
                ..TrimSpec::level(0.5)
            },
            7,
        );
        let expected = [
            0.0,
            climb,
            0.5 * climb.cos(),
            0.0,
            0.0,
            neutral,
            p.eps_p_mid[0],
        ];
        assert_eq!(level, expected);
        // a descending glide starts heavy by 10 % of the tank, a climbing one light
        let down = initial_guess(&p, &TrimSpec::glide(-0.5), 8);
        assert_eq!(down[..3], [0.0, -0.5, 0.3]);
        assert_eq!(down[7], 0.3);
        assert_eq!(down[5], neutral + 0.25);
        let up = initial_guess(&p, &TrimSpec::glide(0.5), 8);
        assert_eq!(up[5], neutral - 0.25);
        // inputs start at zero
        assert!(
            initial_guess(&p, &TrimSpec::level(1.0), 11)[7..]
                .iter()
                .all(|u| *u == 0.0)
        );
    }
}
