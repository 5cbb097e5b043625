//! Adaptive backstepping with Gaussian fuzzy compensation (Sec. IV, Eq. 8–16) and its
//! Lyapunov bookkeeping.

use hauv_model::{FieldError, fmt_num};

/// Most fuzzy rules per DOF accepted (the rule base is evaluated every sample; the paper uses 3).
pub const MAX_RULES: usize = 64;
use crate::eps_loops::{EpsLoopSettings, PiLoop};
use crate::fuzzy::FuzzySettings;
use crate::model_force::ModelForce;
use crate::reference::RefPoint;
use crate::windup::{Held, adaptation_allowed, integral_increment};
use hauv_model::mass_matrix_rate;
use hauv_model::{
    EpsCommand, Epsilon, IDEAL_SERVICES, ModelError, ModelForm, ModelTerms, Scalar, Service,
    VehicleParams, block_diagonal_mul, jacobian, jacobian_inverse, lift, model_terms,
    model_terms_with_rates,
};
use nalgebra::{Matrix6, Vector6};
use serde::{Deserialize, Serialize};

/// Settings of the controller.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ControllerSettings {
    /// Diagonal of $K_1 \succ 0$.
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    pub k1: [f64; 6],
    /// Diagonal of $K_2 \succ 0$.
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    pub k2: [f64; 6],
    /// Diagonal of the integral gain $\kappa \succ 0$.
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    pub kappa: [f64; 6],
    /// Sample period of the controller \[s\] (zero-order hold in between).
    pub sample_time: f64,
    /// The fuzzy compensator.
    pub fuzzy: FuzzySettings,
    /// ε-subsystem PI loops.
    pub eps_loops: EpsLoopSettings,
    /// Model form the controller evaluates Eq. 6 with.
    #[serde(default)]
    pub form: ModelForm,
    /// Add $-\tfrac12\dot M(\epsilon)z_2$ to the law, which the Lyapunov argument needs when
    /// $\dot\epsilon \ne 0$ (claim `eq11` of `hauv verify`); off is the paper's law.
    #[serde(default)]
    pub mdot_compensation: bool,
}

impl Default for ControllerSettings {
    fn default() -> Self {
        ControllerSettings {
            k1: [0.1, 0.1, 0.1, 0.5, 0.5, 0.2],
            k2: [20.0, 30.0, 30.0, 0.5, 10.0, 10.0],
            kappa: [0.01, 0.01, 0.01, 0.01, 0.01, 0.01],
            sample_time: 0.05,
            fuzzy: FuzzySettings::default(),
            eps_loops: EpsLoopSettings::default(),
            form: ModelForm::Corrected,
            mdot_compensation: false,
        }
    }
}

/// Smallest K₁ or K₂ gain [`ControllerSettings::validate`] accepts, 10⁻⁶ 1/s: a time
/// constant of 11 days is no loop, and below it ϱ and φ/ϱ leave the range where f64 holds
/// them (κ, the integral gain, only needs to be positive).
pub const MIN_GAIN: f64 = 1e-6;
/// Largest gain (K₁, K₂ or κ) accepted, 10⁶ 1/s: a microsecond loop, 5·10⁴ times faster than the 20 Hz
/// controller can act.
pub const MAX_GAIN: f64 = 1e6;

impl ControllerSettings {
    /// $\varrho = \min_i \lambda_i(\mathrm{diag}(K_1, K_2))$, the rate constant of Eq. 16.
    ///
    /// # Example
    /// ```
    /// let s = hauv_control::ControllerSettings::default();
    /// assert_eq!(s.rho(), 0.1); // the smallest of K₁ and K₂
    /// ```
    pub fn rho(&self) -> f64 {
        self.k1
            .iter()
            .chain(&self.k2)
            .cloned()
            .fold(f64::INFINITY, f64::min)
    }
    /// Checks gains, sample time and rules; the message names the field.
    ///
    /// # Example
    /// ```
    /// let mut s = hauv_control::ControllerSettings::default();
    /// assert!(s.validate().is_ok());
    /// s.k2[4] = 0.0;
    /// let e = s.validate().unwrap_err();
    /// assert_eq!((e.field.as_str(), e.reason.as_str()), ("k2[4]", "expected a positive gain, found 0"));
    /// ```
    pub fn validate(&self) -> Result<(), FieldError> {
        for (name, v) in [("k1", &self.k1), ("k2", &self.k2), ("kappa", &self.kappa)] {
            for (i, &x) in v.iter().enumerate() {
                FieldError::check(
                    x.is_finite() && x > 0.0,
                    format!("{name}[{i}]"),
                    "a positive gain",
                    x,
                )?;
            }
            // κ only shapes the integral action; K₁ and K₂ set ϱ, which needs the floor
            let lo = if name == "kappa" { 0.0 } else { MIN_GAIN };
            for (i, &x) in v.iter().enumerate() {
                FieldError::check(
                    x >= lo && x <= MAX_GAIN,
                    format!("{name}[{i}]"),
                    format_args!(
                        "a gain within [{}, {}] (a loop slower than days or faster than a microsecond)",
                        fmt_num(lo),
                        fmt_num(MAX_GAIN)
                    ),
                    x,
                )?;
            }
        }
        let ts = self.sample_time;
        FieldError::check(ts.is_finite() && ts > 0.0, "sample_time", "> 0", ts)?;
        let f = &self.fuzzy;
        if f.xi.len() > MAX_RULES {
            return Err(FieldError::new(
                "fuzzy.xi",
                format!(
                    "at most {MAX_RULES} rules, found {} (the paper uses L = 3)",
                    f.xi.len()
                ),
            ));
        }
        if f.xi.is_empty() || f.xi.len() != f.sigma.len() {
            return Err(FieldError::new(
                "fuzzy.sigma",
                "expected one width per centre in fuzzy.xi (at least one rule)",
            ));
        }
        for &x in &f.xi {
            FieldError::check(x.is_finite(), "fuzzy.xi", "finite centres", x)?;
        }
        for &s in &f.sigma {
            FieldError::check(
                s.is_finite() && s > 0.0,
                "fuzzy.sigma",
                "positive widths",
                s,
            )?;
        }
        for &g in &f.gamma {
            FieldError::check(g.is_finite() && g >= 0.0, "fuzzy.gamma", "gains ≥ 0", g)?;
        }
        let sm = f.sigma_mod;
        FieldError::check(sm.is_finite() && sm >= 0.0, "fuzzy.sigma_mod", "≥ 0", sm)?;
        if let Some(b) = f.beta_box {
            FieldError::check(b.is_finite() && b > 0.0, "fuzzy.beta_box", "> 0", b)?;
        }
        Ok(())
    }
}

/// What the controller measures (the paper assumes η, ν, ε, ε̇ are measured).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// $\eta$.
    pub eta: Vector6<f64>,
    /// $\nu$.
    pub nu: Vector6<f64>,
    /// $\epsilon$.
    pub eps: Epsilon<f64>,
    /// $\dot\epsilon$.
    pub eps_dot: Epsilon<f64>,
}

/// The controller's output and everything the Lyapunov argument is made of, at one sample.
#[derive(Debug, Clone, PartialEq)]
pub struct ControlOutput {
    /// $\tau$ (applied as a generalised force).
    pub tau: Vector6<f64>,
    /// Rate commands of the ε-servos.
    pub eps_cmd: EpsCommand,
    /// $\tilde\eta = \eta - \eta_d$ (yaw wrapped to $(-\pi, \pi]$).
    pub eta_tilde: Vector6<f64>,
    /// $\dot{\tilde\eta} = J\nu - \dot\eta_d$.
    pub eta_tilde_dot: Vector6<f64>,
    /// $z_1 = \tilde\eta + \kappa\int\tilde\eta$.
    pub z1: Vector6<f64>,
    /// $z_2 = \nu - \alpha$.
    pub z2: Vector6<f64>,
    /// $\alpha$.
    pub alpha: Vector6<f64>,
    /// $\dot\alpha$.
    pub alpha_dot: Vector6<f64>,
    /// The fuzzy compensation $\mathcal F$.
    pub fuzzy: Vector6<f64>,
    /// Which DOF the Lyapunov bookkeeping covers: the actuated ones ([`Controller::services`]);
    /// every sum below, $V_1$, $V_2$ and the right-hand sides run over them only.
    pub actuated: [bool; 6],
    /// $V_1 = \tfrac12 z_1^Tz_1$ over the actuated DOF.
    pub v1: f64,
    /// $\tfrac12 z_2^T M z_2$ over the actuated DOF (the $\tilde\beta$ part of Eq. 10 needs
    /// the unknown $\beta^*$).
    pub v2: f64,
    /// $\tfrac12\|z_{1,p}\|^2 + \tfrac12 z_{2,p}^TM_{pp}z_{2,p}$ over the passive DOF: their
    /// internal dynamics, outside the argument (zero when every DOF is actuated).
    pub v_internal: f64,
    /// Right-hand side of Eq. 9: $-z_1^TK_1z_1 + z_1^TJz_2$.
    pub rhs9: f64,
    /// $z_1^TK_1z_1$.
    pub z1_k1_z1: f64,
    /// $z_2^TK_2z_2$.
    pub z2_k2_z2: f64,
    /// $z_1^TJ(\eta)z_2$.
    pub z1_j_z2: f64,
    /// $\varrho$ of the gains.
    pub rho: f64,
    /// Whether the ε-loops saturate (depth, pitch).
    pub eps_saturated: (bool, bool),
    /// The memberships the law computed, for [`Controller::advance`]'s adaptation step.
    memberships: Memberships,
}

/// $Q(z_{2i})$ of every DOF as the law computed them, and the $z_2$ they are of: the
/// adaptation step (Eq. 14) needs the same memberships at the same $z_2$, and evaluating them
/// again (two exp and $L + 2$ divisions a DOF) was a sixth of a campaign sample's controller
/// cost. A DOF whose [`ControlOutput::z2`] was changed after the law has its memberships
/// evaluated again, so the step is always that of the output's own $z_2$.
#[derive(Debug, Clone, PartialEq)]
struct Memberships {
    /// $z_2$ at which `q` was evaluated.
    z2: Vector6<f64>,
    /// $Q(z_{2i})$, `L` entries a DOF, DOF by DOF.
    q: Vec<f64>,
}

impl Memberships {
    /// $Q(z)$ of DOF `i`: the law's when `z` is the $z_{2i}$ they are of (bit for bit), else
    /// evaluated at `z` into `scratch`.
    fn of<'a>(
        &'a self,
        fuzzy: &FuzzySettings,
        i: usize,
        z: f64,
        scratch: &'a mut Vec<f64>,
    ) -> &'a [f64] {
        let l = fuzzy.rules();
        match self.q.get(i * l..(i + 1) * l) {
            Some(row) if self.z2[i].to_bits() == z.to_bits() => row,
            _ => {
                scratch.resize(l, 0.0);
                fuzzy.q(z, scratch);
                scratch
            }
        }
    }
}

impl ControlOutput {
    /// Right-hand side of Eq. 12 for a disturbance $d$, without the $\tilde\beta$ term (which
    /// needs the unknown $\beta^*$): $-z_2^TK_2z_2 + \sum_i z_{2i}(\mathcal F_i - d_i) - z_1^TJz_2$.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// // with the disturbance the fuzzy system compensates exactly, Eq. 12 reduces to Eq. 9's form
    /// assert!(out.rhs12(&out.fuzzy) <= out.z1_j_z2.abs());
    /// ```
    pub fn rhs12(&self, d: &Vector6<f64>) -> f64 {
        -self.z2_k2_z2 + self.z2_actuated().dot(&(self.fuzzy - d)) - self.z1_j_z2
    }
    /// $z_1$ over the actuated DOF (zero in the passive ones).
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings, Measurement, RefPoint};
    /// use hauv_model::{Epsilon, ValidParams, dof_services};
    /// use nalgebra::Vector6;
    /// let p = ValidParams::folaga();
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone())
    ///     .with_services(dof_services(&p));
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let r = RefPoint { eta, eta_dot: Vector6::zeros(), eta_ddot: Vector6::zeros() };
    /// eta[3] = 0.1; // rolled: roll is passive on the Fòlaga
    /// let m = Measurement { eta, nu: Vector6::zeros(), eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()), eps_dot: Epsilon::zero() };
    /// let out = ctl.compute(&r, &m).unwrap();
    /// assert_eq!(out.z1[3], 0.1);
    /// assert_eq!(out.z1_actuated()[3], 0.0);
    /// assert_eq!(out.v1, 0.0);
    /// assert!(out.v_internal > 0.0);
    /// ```
    pub fn z1_actuated(&self) -> Vector6<f64> {
        Vector6::from_fn(|i, _| if self.actuated[i] { self.z1[i] } else { 0.0 })
    }
    /// $z_2$ over the actuated DOF (zero in the passive ones).
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.nu[3] = 0.2; // rolling
    /// let out = ctl.compute(&r, &m).unwrap();
    /// assert_eq!(out.z2_actuated(), out.z2); // the paper's idealisation: all six actuated
    /// ```
    pub fn z2_actuated(&self) -> Vector6<f64> {
        Vector6::from_fn(|i, _| if self.actuated[i] { self.z2[i] } else { 0.0 })
    }
    /// Right-hand side of Eq. 15: $-z_2^TK_2z_2 + \sum_i|z_{2i}|\omega_i - z_1^TJz_2$.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// let omega = Vector6::from_element(0.0);
    /// assert_eq!(out.rhs15(&omega), -out.z2_k2_z2 - out.z1_j_z2);
    /// ```
    pub fn rhs15(&self, omega: &Vector6<f64>) -> f64 {
        -self.z2_k2_z2 + self.z2_actuated().abs().dot(omega) - self.z1_j_z2
    }
    /// Right-hand side of Eq. 16: $\|z\|(\varphi - \varrho\|z\|)$ with $\varphi = 6\max_i\omega_i$.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// // no disturbance bound (φ = 0): V̇ ≤ −ϱ‖z‖² < 0 away from z = 0
    /// assert!(out.rhs16(&Vector6::zeros()) < 0.0);
    /// ```
    pub fn rhs16(&self, omega: &Vector6<f64>) -> f64 {
        let z = self.z1_actuated().norm().hypot(self.z2_actuated().norm());
        let w = (0..6)
            .filter(|i| self.actuated[*i])
            .map(|i| omega[i])
            .fold(0.0, f64::max);
        let n = self.actuated.iter().filter(|a| **a).count() as f64;
        z * (n * w - self.rho * z)
    }
}

/// The controller's state: the integral of $\tilde\eta$, the consequents $\beta$, the PI
/// integrals.
#[derive(Debug, Clone, PartialEq)]
pub struct ControllerState {
    /// $\int_0^t\tilde\eta$.
    pub integral: Vector6<f64>,
    /// $\beta_i \in \mathbb R^L$ for each DOF, row-major (6 × L).
    pub beta: Vec<f64>,
    /// Depth PI.
    pub pi_depth: PiLoop,
    /// Pitch PI.
    pub pi_pitch: PiLoop,
    /// What the anti-windup held at the last [`Controller::advance_with`].
    pub held: Held,
}

/// The adaptive backstepping controller with its own model parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Controller {
    /// Settings.
    pub settings: ControllerSettings,
    /// The controller's parameter estimates (may differ from the plant's).
    pub params: VehicleParams,
    /// State.
    pub state: ControllerState,
    /// How the vehicle's actuators serve each DOF: [`IDEAL_SERVICES`] (all six, the paper's
    /// idealisation) unless set by [`Controller::with_services`]. Passive DOF get no integral
    /// action, no adaptation and no place in the Lyapunov bookkeeping ([`crate::windup`]).
    pub services: [Service; 6],
}

/// Wraps an angle to $(-\pi, \pi]$ by a constant shift of $2\pi k$ (derivatives pass
/// through; the shift is computed from the value, since dual numbers have no `floor`).
fn wrap<T: Scalar>(a: T) -> T {
    use std::f64::consts::{PI, TAU};
    let x: f64 = nalgebra::try_convert(a).unwrap_or(f64::NAN);
    let w = (x + PI).rem_euclid(TAU) - PI;
    let w = if w <= -PI { w + TAU } else { w };
    if w == x { a } else { a + lift::<T>(w - x) }
}

/// Everything the law of Sec. IV reads, on any [`Scalar`]: the reference, the measurement and
/// the controller's state. [`Controller::compute`] fills it with `f64`; the checker
/// (`hauv verify`, `proofs/sec4_closed_loop.hauv`) with Taylor jets, so that the law it checks
/// is this one.
#[derive(Debug, Clone, Copy)]
pub struct LawInput<'a, T: Scalar> {
    /// $\eta_d$.
    pub eta_d: Vector6<T>,
    /// $\dot\eta_d$.
    pub eta_d_dot: Vector6<T>,
    /// $\ddot\eta_d$.
    pub eta_d_ddot: Vector6<T>,
    /// $\eta$.
    pub eta: Vector6<T>,
    /// $\nu$.
    pub nu: Vector6<T>,
    /// $\epsilon$.
    pub eps: Epsilon<T>,
    /// $\dot\epsilon$.
    pub eps_dot: Epsilon<T>,
    /// $\int\tilde\eta$.
    pub integral: Vector6<T>,
    /// $\beta$, 6 × L row-major.
    pub beta: &'a [T],
}

/// The law's output and intermediate signals, on any [`Scalar`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Law<T: Scalar> {
    /// $\tau$.
    pub tau: Vector6<T>,
    /// $\tilde\eta$ (yaw wrapped).
    pub eta_tilde: Vector6<T>,
    /// $\dot{\tilde\eta} = J\nu - \dot\eta_d$.
    pub eta_tilde_dot: Vector6<T>,
    /// $z_1$.
    pub z1: Vector6<T>,
    /// $z_2$.
    pub z2: Vector6<T>,
    /// $\alpha$.
    pub alpha: Vector6<T>,
    /// $\dot\alpha$.
    pub alpha_dot: Vector6<T>,
    /// $\mathcal F$.
    pub fuzzy: Vector6<T>,
    /// The controller's model at the sample: $M$, $C\nu$, $D\nu$, $g$, $T\dot\epsilon$.
    pub model: ModelForce<T>,
    /// $J(\eta)$.
    pub j: Matrix6<T>,
}

/// The terms of Eq. 6 that [`ModelForce`] keeps, from the model's terms at $(\nu, \dot\epsilon)$.
/// `c` is $C(\nu)$ of the terms.
#[inline(always)]
fn model_force_of<T: Scalar>(
    t: &ModelTerms<T>,
    c: &Matrix6<T>,
    nu: &Vector6<T>,
    eps_dot: &Epsilon<T>,
) -> ModelForce<T> {
    ModelForce {
        mass: t.mass_matrix(),
        c_nu: c * nu,
        d_nu: t.d * nu,
        g: t.g,
        t_eps_dot: t.rigid.t * eps_dot.stacked(),
    }
}

impl Controller {
    /// A controller with zero integrals and $\beta = 0$.
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), hauv_model::VehicleParams::folaga());
    /// assert_eq!(ctl.state.beta.len(), 6 * 3); // L = 3 rules per DOF, all zero
    /// assert!(ctl.state.beta.iter().all(|b| *b == 0.0));
    /// ```
    pub fn new(settings: ControllerSettings, params: VehicleParams) -> Self {
        let l = settings.fuzzy.rules();
        Controller {
            settings,
            params,
            state: ControllerState {
                integral: Vector6::zeros(),
                beta: vec![0.0; 6 * l],
                pi_depth: PiLoop::default(),
                pi_pitch: PiLoop::default(),
                held: Held::default(),
            },
            services: IDEAL_SERVICES,
        }
    }

    /// The controller for a vehicle whose actuators serve the DOF as `services` says
    /// ([`hauv_model::dof_services`] derives it from the actuation set).
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings};
    /// use hauv_model::{VehicleParams, dof_services, Service};
    /// let p = VehicleParams::folaga();
    /// let ctl = Controller::new(ControllerSettings::default(), p.clone()).with_services(dof_services(&p));
    /// assert_eq!(ctl.services[3], Service::Passive);
    /// ```
    pub fn with_services(mut self, services: [Service; 6]) -> Self {
        self.services = services;
        self
    }

    /// The control law of Sec. IV, on any [`Scalar`] (no state change):
    ///
    /// $$ \tau = M\dot\alpha - Cz_2 + C\nu + D\nu + g + T\dot\epsilon + \mathcal F - K_2z_2 - J^Tz_1 $$
    ///
    /// with $\alpha = J^{-1}(\dot\eta_d - K_1z_1 - \kappa\tilde\eta)$ and
    /// $\dot\alpha = J^{-1}(\ddot\eta_d - K_1\dot z_1 - \kappa\dot{\tilde\eta}) + \dot{(J^{-1})}(\dot\eta_d - K_1z_1 - \kappa\tilde\eta)$
    /// (the printed α̇ lacks the dot on $J^{-1}$: claim `alpha.dot`), evaluated on the
    /// controller's own model. With `mdot_compensation`, $-\tfrac12\dot M z_2$ is added.
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings, LawInput};
    /// use hauv_model::{Epsilon, VehicleParams};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let ctl = Controller::new(ControllerSettings::default(), p.clone());
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let beta = vec![0.0; 18];
    /// let x = LawInput {
    ///     eta_d: eta, eta_d_dot: Vector6::zeros(), eta_d_ddot: Vector6::zeros(),
    ///     eta, nu: Vector6::zeros(),
    ///     eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()), eps_dot: Epsilon::zero(),
    ///     integral: Vector6::zeros(), beta: &beta,
    /// };
    /// // on the reference, at rest, trimmed: nothing to correct
    /// let law = ctl.law(&x).unwrap();
    /// assert!(law.tau.norm() < 1e-9 && law.z1.norm() == 0.0);
    /// ```
    pub fn law<T: Scalar>(&self, x: &LawInput<'_, T>) -> Result<Law<T>, ModelError> {
        self.law_into(x, &mut Vec::new())
    }

    /// The law's input at a sample: the reference point, the measurement and the controller's
    /// own state ($\int\tilde\eta$, $\beta$) — what [`Controller::compute`] evaluates
    /// [`Controller::law`] at.
    ///
    /// # Example
    /// ```
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0;
    /// let law = ctl.law(&ctl.law_input(&r, &m)).unwrap();
    /// assert_eq!(law.tau, ctl.compute(&r, &m).unwrap().tau);
    /// ```
    pub fn law_input<'a>(&'a self, r: &RefPoint, m: &Measurement) -> LawInput<'a, f64> {
        LawInput {
            eta_d: r.eta,
            eta_d_dot: r.eta_dot,
            eta_d_ddot: r.eta_ddot,
            eta: m.eta,
            nu: m.nu,
            eps: m.eps,
            eps_dot: m.eps_dot,
            integral: self.state.integral,
            beta: &self.state.beta,
        }
    }

    /// [`Controller::law`], leaving the memberships $Q(z_{2i})$ of $\mathcal F$ in
    /// `memberships` (`L` a DOF, DOF by DOF) for the adaptation step.
    fn law_into<T: Scalar>(
        &self,
        x: &LawInput<'_, T>,
        memberships: &mut Vec<T>,
    ) -> Result<Law<T>, ModelError> {
        let s = &self.settings;
        let l = s.fuzzy.rules();
        if x.beta.len() != 6 * l {
            return Err(ModelError::Shape {
                what: "β of the law (6 × L)",
                expected: 6 * l,
                found: x.beta.len(),
            });
        }
        let lift6 = |a: &[f64; 6]| Vector6::from_fn(|i, _| lift::<T>(a[i]));
        let (k1, k2, kappa) = (lift6(&s.k1), lift6(&s.k2), lift6(&s.kappa));
        // the model's terms and the kinematics from one evaluation of the sines and cosines;
        // J, J⁻¹ and d/dt J⁻¹ are block diagonal, so their products are the two 3×3 ones
        let (terms, j_inv, j_inv_dot): (ModelTerms<T>, _, _) =
            model_terms_with_rates(&self.params, s.form, &x.eta, &x.nu, &x.eps)?;
        let j = terms.j;
        let mut et = x.eta - x.eta_d;
        et[5] = wrap(et[5]);
        let et_dot = block_diagonal_mul(&j, &x.nu) - x.eta_d_dot;
        let z1 = et + kappa.component_mul(&x.integral);
        let z1_dot = et_dot + kappa.component_mul(&et);
        let inner = x.eta_d_dot - k1.component_mul(&z1) - kappa.component_mul(&et);
        let alpha = block_diagonal_mul(&j_inv, &inner);
        let alpha_dot = block_diagonal_mul(
            &j_inv,
            &(x.eta_d_ddot - k1.component_mul(&z1_dot) - kappa.component_mul(&et_dot)),
        ) + block_diagonal_mul(&j_inv_dot, &inner);
        let z2 = x.nu - alpha;
        memberships.clear();
        memberships.resize(6 * l, lift::<T>(0.0));
        let fuzzy = Vector6::from_fn(|i, _| {
            let q = &mut memberships[i * l..(i + 1) * l];
            s.fuzzy.q(z2[i], q);
            q.iter()
                .zip(&x.beta[i * l..(i + 1) * l])
                .fold(lift::<T>(0.0), |acc, (a, b)| acc + *a * *b)
        });
        let cc = terms.coriolis();
        let model = model_force_of(&terms, &cc, &x.nu, &x.eps_dot);
        let mut tau = model.mass * alpha_dot - cc * z2
            + model.c_nu
            + model.d_nu
            + model.g
            + model.t_eps_dot
            + fuzzy
            - k2.component_mul(&z2)
            - block_diagonal_mul(&j.transpose(), &z1);
        if s.mdot_compensation {
            tau -= mass_matrix_rate(&self.params, s.form, &x.eps, &x.eps_dot) * z2 * lift::<T>(0.5);
        }
        Ok(Law {
            tau,
            eta_tilde: et,
            eta_tilde_dot: et_dot,
            z1,
            z2,
            alpha,
            alpha_dot,
            fuzzy,
            model,
            j,
        })
    }

    /// The control law of Sec. IV at one sample (no state change): [`Controller::law`] on
    /// `f64`, plus the ε-loops and the Lyapunov bookkeeping.
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// assert!(out.tau[0] > 0.0); // push forward, towards the reference
    /// assert_eq!(out.eta_tilde[0], -1.0);
    /// ```
    pub fn compute(&self, r: &RefPoint, m: &Measurement) -> Result<ControlOutput, ModelError> {
        self.output(r, m, None)
    }

    /// [`Controller::compute`] and the controller's model at the measurement, as its law
    /// evaluated it: with the plant's $\dot\nu$, [`ModelForce::at`] is
    /// [`Controller::model_force`] without evaluating the model again (a logged sample needs
    /// both; the model is not carried in [`ControlOutput`], whose copies every sample pays for).
    ///
    /// # Example
    /// ```
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// use nalgebra::Vector6;
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.nu[0] = 0.5;
    /// let (out, model) = ctl.compute_with_model(&r, &m).unwrap();
    /// assert_eq!(out, ctl.compute(&r, &m).unwrap());
    /// let nu_dot = Vector6::new(0.01, 0.0, 0.0, 0.0, 0.002, 0.0);
    /// assert_eq!(model.at(&nu_dot), ctl.model_force(&m, &nu_dot).unwrap());
    /// ```
    pub fn compute_with_model(
        &self,
        r: &RefPoint,
        m: &Measurement,
    ) -> Result<(ControlOutput, ModelForce), ModelError> {
        let mut model = None;
        let out = self.output(r, m, Some(&mut model))?;
        Ok((
            out,
            model.expect("output() writes the model it is asked for"),
        ))
    }

    /// The body of [`Controller::compute`], writing the model into `model` when given (an
    /// out-parameter: returned with the output, the model's copy cost every sample ≈ 2 %; a
    /// generic `keep: FnOnce(ModelForce) -> K` returning `(ControlOutput, K)` cost 1.6 % of
    /// `rk4_step`'s instructions, so the double `Option` stays).
    fn output(
        &self,
        r: &RefPoint,
        m: &Measurement,
        model: Option<&mut Option<ModelForce>>,
    ) -> Result<ControlOutput, ModelError> {
        let s = &self.settings;
        let k1 = Vector6::from(s.k1);
        let k2 = Vector6::from(s.k2);
        let mut memberships = Vec::new();
        let law = self.law_into(&self.law_input(r, m), &mut memberships)?;
        let (z1, z2, j) = (law.z1, law.z2, law.j);
        if let Some(dst) = model {
            *dst = Some(law.model);
        }
        let p = &self.params;
        let e_depth = r.eta[2] - m.eta[2];
        let e_pitch = r.eta[4] - m.eta[4];
        let el = &s.eps_loops;
        let (b_rate, sat_b) =
            self.state
                .pi_depth
                .output(e_depth, el.kp_depth, el.ki_depth, p.eps_b_rate_max);
        let (p_rate, sat_p) =
            self.state
                .pi_pitch
                .output(e_pitch, el.kp_pitch, el.ki_pitch, p.eps_p_rate_max);
        let act: [bool; 6] = std::array::from_fn(|i| self.services[i].is_actuated());
        let mask = |v: &Vector6<f64>, keep: bool| {
            Vector6::from_fn(|i, _| if act[i] == keep { v[i] } else { 0.0 })
        };
        let (z1a, z2a) = (mask(&z1, true), mask(&z2, true));
        let (z1p, z2p) = (mask(&z1, false), mask(&z2, false));
        let z1_k1_z1 = z1a.dot(&k1.component_mul(&z1a));
        let z1_j_z2 = z1a.dot(&block_diagonal_mul(&j, &z2a));
        Ok(ControlOutput {
            tau: law.tau,
            // nose up needs the battery aft: the pitch loop's sign is negative
            eps_cmd: EpsCommand {
                p_rate: -p_rate,
                b_rate,
            },
            eta_tilde: law.eta_tilde,
            eta_tilde_dot: law.eta_tilde_dot,
            z1,
            z2,
            alpha: law.alpha,
            alpha_dot: law.alpha_dot,
            fuzzy: law.fuzzy,
            actuated: act,
            v1: 0.5 * z1a.dot(&z1a),
            v2: 0.5 * (z2a.transpose() * law.model.mass * z2a)[0],
            v_internal: 0.5 * z1p.dot(&z1p) + 0.5 * (z2p.transpose() * law.model.mass * z2p)[0],
            rhs9: -z1_k1_z1 + z1_j_z2,
            z1_k1_z1,
            z2_k2_z2: z2a.dot(&k2.component_mul(&z2a)),
            z1_j_z2,
            rho: s.rho(),
            eps_saturated: (sat_b, sat_p),
            memberships: Memberships { z2, q: memberships },
        })
    }

    /// $\dot M(\epsilon) = \partial M_{RB}/\partial\epsilon\cdot\dot\epsilon$ of the controller's
    /// model ([`hauv_model::mass_matrix_rate`], closed form).
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// let mut pumping = m;
    /// pumping.eps_dot = hauv_model::Epsilon::new(nalgebra::Vector3::zeros(), 0.02);
    /// assert!((ctl.mass_matrix_rate(&pumping)[(0, 0)] - 0.02).abs() < 1e-15); // ṁ = ε̇_b
    /// assert_eq!(ctl.mass_matrix_rate(&m).norm(), 0.0);
    /// ```
    pub fn mass_matrix_rate(&self, m: &Measurement) -> Matrix6<f64> {
        mass_matrix_rate(&self.params, self.settings.form, &m.eps, &m.eps_dot)
    }

    /// $M\dot\nu + C\nu + D\nu + g + T\dot\epsilon$ on the controller's model: with the plant's
    /// actual $\dot\nu$, $\tau$ minus this is the disturbance $d$ the controller sees (Eq. 6).
    ///
    /// # Example
    /// ```
    /// # use nalgebra::Vector6;
    /// # let p = hauv_model::ValidParams::folaga();
    /// # let (r, mut m) = hauv_control::doc_fixture::hold_at_5_m(&p);
    /// use hauv_control::{Controller, ControllerSettings};
    /// let ctl = Controller::new(ControllerSettings::default(), (*p).clone());
    /// m.eta[0] = -1.0; // a metre behind the reference
    /// let out = ctl.compute(&r, &m).unwrap();
    /// // at rest and trimmed, the model needs no force to stay
    /// assert!(ctl.model_force(&m, &Vector6::zeros()).unwrap().norm() < 1e-9);
    /// ```
    pub fn model_force(
        &self,
        m: &Measurement,
        nu_dot: &Vector6<f64>,
    ) -> Result<Vector6<f64>, ModelError> {
        let t = model_terms(&self.params, self.settings.form, &m.eta, &m.nu, &m.eps)?;
        Ok(model_force_of(&t, &t.coriolis(), &m.nu, &m.eps_dot).at(nu_dot))
    }

    /// Advances the state by one sample period after `out` was applied: the integral of
    /// $\tilde\eta$, the adaptation law $\dot\beta_i = -\Gamma_i(Q(z_{2i})z_{2i} + \sigma_m\beta_i)$
    /// (Eq. 14, with the dot the print lost: claim `eq14`), projection if enabled, and the PI
    /// integrals (forward Euler at the sample rate, as a digital controller does).
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings, Measurement, RefPoint};
    /// use hauv_model::{Epsilon, VehicleParams};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let mut ctl = Controller::new(ControllerSettings::default(), p.clone());
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let r = RefPoint { eta, eta_dot: Vector6::zeros(), eta_ddot: Vector6::zeros() };
    /// eta[0] = -1.0;
    /// let m = Measurement { eta, nu: Vector6::zeros(), eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()), eps_dot: Epsilon::zero() };
    /// let out = ctl.compute(&r, &m).unwrap();
    /// ctl.advance(&out, &r, &m);
    /// assert_eq!(ctl.state.integral[0], -1.0 * ctl.settings.sample_time); // ∫η̃ by one step
    /// ```
    pub fn advance(&mut self, out: &ControlOutput, r: &RefPoint, m: &Measurement) {
        self.advance_with(out, r, m, &Vector6::zeros());
    }

    /// [`Controller::advance`] with the allocation's shortfall (the part of $\tau_d$ the
    /// actuators cannot deliver, per DOF): conditional integration of $\int\tilde\eta$ and
    /// $\beta$ ([`crate::windup`]). With every DOF actuated and no shortfall it is
    /// [`Controller::advance`], bit for bit.
    ///
    /// # Example
    /// ```
    /// use hauv_control::{Controller, ControllerSettings, Measurement, RefPoint};
    /// use hauv_model::{Epsilon, VehicleParams, dof_services};
    /// use nalgebra::Vector6;
    /// let p = VehicleParams::folaga();
    /// let mut ctl = Controller::new(ControllerSettings::default(), p.clone())
    ///     .with_services(dof_services(&p));
    /// let mut eta = Vector6::zeros();
    /// eta[2] = 5.0;
    /// let r = RefPoint { eta, eta_dot: Vector6::zeros(), eta_ddot: Vector6::zeros() };
    /// eta[3] = 0.05; // rolled: nothing can act on roll
    /// let m = Measurement { eta, nu: Vector6::zeros(), eps: Epsilon::new(p.eps_p_mid.into(), p.eps_b_neutral()), eps_dot: Epsilon::zero() };
    /// let out = ctl.compute(&r, &m).unwrap();
    /// let short = Vector6::new(0.0, 0.0, 0.0, out.tau[3], 0.0, 0.0);
    /// ctl.advance_with(&out, &r, &m, &short);
    /// assert_eq!(ctl.state.integral[3], 0.0); // no integral action on a passive DOF
    /// assert!(ctl.state.held.beta[3]);
    /// ```
    pub fn advance_with(
        &mut self,
        out: &ControlOutput,
        r: &RefPoint,
        m: &Measurement,
        shortfall: &Vector6<f64>,
    ) {
        let s = &self.settings;
        let dt = s.sample_time;
        let ideal = self.services == IDEAL_SERVICES && shortfall.iter().all(|x| *x == 0.0);
        let mut held = Held::default();
        if ideal {
            self.state.integral += out.eta_tilde * dt;
        } else {
            // J(η) is finite where compute() succeeded on this η
            let j = jacobian(&m.eta).unwrap_or_else(|_| nalgebra::Matrix6::identity());
            let j_inv = jacobian_inverse(&m.eta).unwrap_or_else(|_| nalgebra::Matrix6::identity());
            let (d, h) = integral_increment(
                &self.services,
                shortfall,
                &j,
                &j_inv,
                &Vector6::from(s.k1),
                &Vector6::from(s.k2),
                &Vector6::from(s.kappa),
                &out.eta_tilde,
                dt,
            );
            self.state.integral += d;
            held.integral = h;
        }
        let allowed = if ideal {
            [true; 6]
        } else {
            adaptation_allowed(&self.services, shortfall, &out.z2)
        };
        let l = s.fuzzy.rules();
        let mut scratch = Vec::new();
        for (i, ok) in allowed.into_iter().enumerate() {
            if !ok {
                held.beta[i] = true;
                if !self.services[i].is_actuated() {
                    self.state.beta[i * l..(i + 1) * l].fill(0.0);
                }
                continue;
            }
            let q = out.memberships.of(&s.fuzzy, i, out.z2[i], &mut scratch);
            for (b, qj) in self.state.beta[i * l..(i + 1) * l].iter_mut().zip(q) {
                *b -= dt * s.fuzzy.gamma[i] * (qj * out.z2[i] + s.fuzzy.sigma_mod * *b);
                if let Some(bx) = s.fuzzy.beta_box {
                    *b = b.clamp(-bx, bx);
                }
            }
        }
        let p = &self.params;
        let el = &s.eps_loops;
        self.state.pi_depth.advance(
            r.eta[2] - m.eta[2],
            el.kp_depth,
            el.ki_depth,
            p.eps_b_rate_max,
            dt,
        );
        self.state.pi_pitch.advance(
            r.eta[4] - m.eta[4],
            el.kp_pitch,
            el.ki_pitch,
            p.eps_p_rate_max,
            dt,
        );
        self.state.held = held;
    }
}
