//! The complete plant of Sec. V: Eq. 6–7 with $d = F_m - F_c$, ε-servo dynamics and current.

use crate::actuator::{EpsCommand, servo_acceleration};
use crate::current::{SeaCurrent, wrench_at};
use crate::error::ModelError;
use crate::hydro::{coriolis_force, damping_force};
use crate::kinematics::{block_diagonal_mul, rotation_and_jacobian};
use crate::linalg::spd_solve6;
use crate::mass::{Epsilon, mass_distribution};
use crate::model::not_positive_definite;
use crate::params::{CachedParams, PhysicalParams, ValidParams, VehicleParams};
use crate::restoring::restoring_forces_from;
use crate::rigid_body::{ModelForm, corrected, neglected_dynamics, rigid_body};
use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Matrix6, SVector, Vector3, Vector6};

/// Length of the flat plant state vector: $\eta$ (6), $\nu$ (6), $\epsilon_p$ (3),
/// $\epsilon_b$ (1), $\dot\epsilon_p$ (3), $\dot\epsilon_b$ (1).
pub const STATE_DIM: usize = 20;

/// The plant state $(\eta, \nu, \epsilon, \dot\epsilon)$, on `f64` or on any [`Scalar`] (dual
/// numbers for exact derivatives): the one place the flat layout of [`STATE_DIM`] is written
/// ([`PlantState::to_vector`]) and read ([`PlantState::from_vector`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantState<T: Scalar = f64> {
    /// Position and Euler angles in NED, $\eta = (x, y, z, \phi, \theta, \psi)$.
    pub eta: Vector6<T>,
    /// Body velocities $\nu = (v_o^b, \omega^b)$.
    pub nu: Vector6<T>,
    /// Internal masses $\epsilon$.
    pub eps: Epsilon<T>,
    /// Their rates $\dot\epsilon$.
    pub eps_dot: Epsilon<T>,
}

/// The motion the force balance of Eq. 6 needs: the state and the internal masses'
/// acceleration $\ddot\epsilon$ (from the servos, or given).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion<T: Scalar = f64> {
    /// $(\eta, \nu, \epsilon, \dot\epsilon)$.
    pub state: PlantState<T>,
    /// $\ddot\epsilon$.
    pub eps_ddot: Epsilon<T>,
}

impl<T: Scalar> PlantState<T> {
    /// Flattens to the layout of [`STATE_DIM`].
    ///
    /// # Example
    /// ```
    /// use hauv_model::{PlantState, ValidParams};
    /// let mut x = PlantState::at_rest(&ValidParams::folaga());
    /// x.nu[0] = 1.2;
    /// let v = x.to_vector(); // η, ν, ε_p, ε_b, ε̇_p, ε̇_b
    /// assert_eq!((v.len(), v[6]), (20, 1.2));
    /// assert_eq!(PlantState::from_vector(&v), x);
    /// ```
    pub fn to_vector(&self) -> SVector<T, STATE_DIM> {
        let mut x = SVector::<T, STATE_DIM>::zeros();
        x.fixed_rows_mut::<6>(0).copy_from(&self.eta);
        x.fixed_rows_mut::<6>(6).copy_from(&self.nu);
        x.fixed_rows_mut::<3>(12).copy_from(&self.eps.p);
        x[15] = self.eps.b;
        x.fixed_rows_mut::<3>(16).copy_from(&self.eps_dot.p);
        x[19] = self.eps_dot.b;
        x
    }
    /// Inverse of [`PlantState::to_vector`].
    ///
    /// # Example
    /// ```
    /// use hauv_model::{PlantState, STATE_DIM};
    /// let mut v = nalgebra::SVector::<f64, STATE_DIM>::zeros();
    /// v[2] = 10.0; // depth
    /// v[15] = 0.5; // ε_b
    /// let x = PlantState::from_vector(&v);
    /// assert_eq!((x.eta[2], x.eps.b), (10.0, 0.5));
    /// ```
    pub fn from_vector(x: &SVector<T, STATE_DIM>) -> Self {
        PlantState {
            eta: x.fixed_rows::<6>(0).into_owned(),
            nu: x.fixed_rows::<6>(6).into_owned(),
            eps: Epsilon::new(x.fixed_rows::<3>(12).into_owned(), x[15]),
            eps_dot: Epsilon::new(x.fixed_rows::<3>(16).into_owned(), x[19]),
        }
    }
}

impl PlantState {
    /// Vehicle at rest at the surface, level, battery at mid-travel, tank at neutral buoyancy.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{PlantState, ValidParams};
    /// let p = ValidParams::folaga();
    /// let x = PlantState::at_rest(&p);
    /// // neutral: tank at the neutral fill, battery at mid-travel, nothing moving
    /// assert_eq!((x.eps.b, x.eps.p.x, x.nu.norm()), (p.eps_b_neutral(), p.eps_p_mid[0], 0.0));
    /// ```
    pub fn at_rest(p: &VehicleParams) -> Self {
        PlantState {
            eta: Vector6::zeros(),
            nu: Vector6::zeros(),
            eps: Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral()),
            eps_dot: Epsilon::zero(),
        }
    }
}

/// Inputs of the plant: generalised force $\tau$ and the ε-servo rate commands.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantInput {
    /// $\tau$, applied as a generalised force (ideal actuation, as in the paper).
    pub tau: Vector6<f64>,
    /// Rate commands of the ballast pump and the battery drive.
    pub eps_cmd: EpsCommand,
}

/// Time derivative of the plant state, with the disturbance that produced it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlantDerivative {
    /// $\dot\eta = J(\eta)\nu$.
    pub eta_dot: Vector6<f64>,
    /// $\dot\nu$ from Eq. 6.
    pub nu_dot: Vector6<f64>,
    /// $\dot\epsilon$ (the state's rates).
    pub eps_dot: Epsilon<f64>,
    /// $\ddot\epsilon$ from the servos.
    pub eps_ddot: Epsilon<f64>,
    /// $d$ of Eq. 6 *as the control-oriented model sees it*: everything the plant adds on the
    /// left-hand side beyond $M\dot\nu + C\nu + D\nu + g + T\dot\epsilon$ evaluated at the
    /// absolute velocity (the neglected dynamics, minus the current's effect).
    pub d: Vector6<f64>,
}

impl PlantDerivative {
    /// Flattens to the layout of [`STATE_DIM`].
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, PlantInput, PlantState, ValidParams};
    /// let p = ValidParams::folaga();
    /// let plant = Plant::new(p.clone());
    /// let x = PlantState::at_rest(&p);
    /// let dx = plant.derivative(&x, &PlantInput::default()).unwrap();
    /// assert_eq!(dx.to_vector(), plant.rhs(&x.to_vector(), &PlantInput::default()).unwrap());
    /// ```
    pub fn to_vector(&self) -> SVector<f64, STATE_DIM> {
        PlantState {
            eta: self.eta_dot,
            nu: self.nu_dot,
            eps: self.eps_dot,
            eps_dot: self.eps_ddot,
        }
        .to_vector()
    }
}

/// Whether every number of the slices is finite, without a branch per number: 0·x is ±0 for a
/// finite x and NaN for ±∞ and NaN, so the products sum to ±0 exactly when all are finite (a
/// chain of `is_finite` tests with early exits cost the plant ≈ 8 % of its instructions).
/// `hauv_sim::Record::is_finite` is the same test written for its array of `Vector6`, with six
/// accumulators: a slice form with six, shared by both, made that test 90 → 147 M instructions
/// in a 2-run campaign (a chunk loop per slice), the campaign +0.6 %.
#[inline(always)]
fn all_finite(slices: &[&[f64]]) -> bool {
    let mut acc = 0.0f64;
    for xs in slices {
        for x in xs.iter() {
            acc += x * 0.0;
        }
    }
    acc == 0.0
}

/// The SPD solve of the generic paths (nalgebra's Cholesky, which dual numbers differentiate).
fn cholesky_solve<T: Scalar>(m: &Matrix6<T>, b: &Vector6<T>) -> Option<Vector6<T>> {
    m.cholesky().map(|ch| ch.solve(b))
}

/// $(\dot\nu, d, J(\eta))$ of [`Plant::acceleration`]'s body.
type Accel<T> = (Vector6<T>, Vector6<T>, Matrix6<T>);

/// Which terms of [`Plant::balance_terms`] to evaluate.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Terms {
    /// $M(\epsilon)$ (depends on ε).
    pub mass: bool,
    /// $C_{RB}(\nu)\nu$ (ε, ν).
    pub rigid: bool,
    /// $C_A\nu_r + D\nu_r$ and the current's velocity shift (ν, attitude).
    pub hydro: bool,
    /// $g(\eta, \epsilon)$ and the current's force $F_c$ (attitude, ε).
    pub restoring: bool,
    /// $T\dot\epsilon$ and $F_m$ (ν, ε, ε̇, ε̈).
    pub internal: bool,
    /// $J(\eta)$, returned for $\dot\eta = J\nu$.
    pub kinematics: bool,
}

impl Terms {
    /// Every term.
    pub const ALL: Terms = Terms {
        mass: true,
        rigid: true,
        hydro: true,
        restoring: true,
        internal: true,
        kinematics: true,
    };
}

/// Eq. 6 before the solve: $M\dot\nu = \tau + \text{rhs}$ (see [`Plant::balance_terms`]).
pub(crate) struct Balance<T: Scalar> {
    /// $M_{RB}(\epsilon) + M_A$ (when [`Terms::mass`]).
    pub m: Option<Matrix6<T>>,
    /// Everything on the right of Eq. 6 but $\tau$.
    pub rhs: Vector6<T>,
    /// The disturbance $d$.
    pub d: Vector6<T>,
    /// $J(\eta)$ (when [`Terms::kinematics`]).
    pub j: Option<Matrix6<T>>,
}

/// The "complete vehicle dynamics" the paper simulates against (Sec. V).
///
/// Built with [`Plant::new`] and the `with_*` methods, which precompute what is constant
/// ($M_A$, the current in NED) so that [`Plant::derivative`] does no repeated work.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    params: ValidParams,
    /// `params` as the f64 path reads them (derived from `params`, rebuilt with it)
    cached: CachedParams,
    form: ModelForm,
    current: SeaCurrent,
    neglected: bool,
    current_force_ned: Vector3<f64>,
    current_velocity_ned: Vector3<f64>,
}

impl Plant {
    /// The corrected plant with the given (validated) parameters, no current, neglected
    /// dynamics on.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{ModelForm, Plant, SeaCurrent, ValidParams};
    /// let plant = Plant::new(ValidParams::folaga());
    /// assert_eq!(plant.form(), ModelForm::Corrected);
    /// assert_eq!(*plant.current(), SeaCurrent::None);
    /// assert!(plant.neglected_dynamics());
    /// ```
    pub fn new(params: ValidParams) -> Self {
        Plant {
            cached: CachedParams::from(&*params),
            params,
            form: ModelForm::Corrected,
            current: SeaCurrent::None,
            neglected: true,
            current_force_ned: Vector3::zeros(),
            current_velocity_ned: Vector3::zeros(),
        }
    }
    /// Chooses the rigid-body form (simulations use [`ModelForm::Corrected`]).
    ///
    /// # Example
    /// ```
    /// use hauv_model::{ModelForm, Plant, ValidParams};
    /// let printed = Plant::new(ValidParams::folaga()).with_form(ModelForm::AsPrinted);
    /// assert_eq!(printed.form(), ModelForm::AsPrinted);
    /// ```
    pub fn with_form(mut self, form: ModelForm) -> Self {
        self.form = form;
        self
    }
    /// The same plant (form, current, neglected dynamics) with other parameters — a fit's
    /// next iterate, a perturbed vehicle. Pass them through [`VehicleParams::validated`] first.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, VehicleParams};
    /// let plant = Plant::new(hauv_model::ValidParams::folaga()).with_neglected_dynamics(false);
    /// let mut draggier = plant.params().clone().into_inner();
    /// draggier.d_q[0] *= 1.5;
    /// let other = plant.with_params(draggier.validated("example").unwrap());
    /// assert!(!other.neglected_dynamics() && other.params().d_q[0] > plant.params().d_q[0]);
    /// ```
    pub fn with_params(&self, params: ValidParams) -> Self {
        Plant {
            cached: CachedParams::from(&*params),
            params,
            ..self.clone()
        }
    }
    /// Sets the sea current.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, PlantInput, PlantState, SeaCurrent, ValidParams};
    /// let p = ValidParams::folaga();
    /// let c = SeaCurrent::Force { f_w: [1.0, 0.0, 0.0], angles_w: [0.0; 3] }; // 1 N towards north
    /// let plant = Plant::new(p.clone()).with_current(c);
    /// let dx = plant.derivative(&PlantState::at_rest(&p), &PlantInput::default()).unwrap();
    /// assert!(dx.nu_dot[0] > 0.0); // pushed forward from rest
    /// ```
    pub fn with_current(mut self, current: SeaCurrent) -> Self {
        self.current_force_ned = current.force_ned();
        self.current_velocity_ned = current.velocity_ned();
        self.current = current;
        self
    }
    /// Includes (default) or drops the neglected dynamics $F_m$ (Eq. 19–20).
    ///
    /// # Example
    /// ```
    /// use hauv_model::{EpsCommand, Plant, PlantInput, PlantState, ValidParams};
    /// let p = ValidParams::folaga();
    /// let x = PlantState::at_rest(&p);
    /// let u = PlantInput { eps_cmd: EpsCommand { p_rate: 5e-4, b_rate: 0.0 }, ..Default::default() };
    /// // the battery starting to move: F_m = m_p ε̈_p is the disturbance, or nothing without it
    /// let with = Plant::new(p.clone()).derivative(&x, &u).unwrap();
    /// let without = Plant::new(p).with_neglected_dynamics(false).derivative(&x, &u).unwrap();
    /// assert!(with.d[0] > 0.0 && without.d.norm() == 0.0);
    /// ```
    pub fn with_neglected_dynamics(mut self, on: bool) -> Self {
        self.neglected = on;
        self
    }
    /// The vehicle parameters.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, ValidParams};
    /// let plant = Plant::new(ValidParams::folaga());
    /// assert_eq!(plant.params().m_p, 9.0);
    /// ```
    pub fn params(&self) -> &ValidParams {
        &self.params
    }
    /// The rigid-body form.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{ModelForm, Plant, ValidParams};
    /// assert_eq!(Plant::new(ValidParams::folaga()).form(), ModelForm::Corrected);
    /// ```
    pub fn form(&self) -> ModelForm {
        self.form
    }
    /// The sea current.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, SeaCurrent, ValidParams};
    /// let c = SeaCurrent::RelativeVelocity { v_n: [0.1, 0.0, 0.0] };
    /// assert_eq!(*Plant::new(ValidParams::folaga()).with_current(c).current(), c);
    /// ```
    pub fn current(&self) -> &SeaCurrent {
        &self.current
    }
    /// Whether $F_m$ is included.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, ValidParams};
    /// assert!(!Plant::new(ValidParams::folaga()).with_neglected_dynamics(false).neglected_dynamics());
    /// ```
    pub fn neglected_dynamics(&self) -> bool {
        self.neglected
    }

    /// The state derivative at $x$ under input $u$.
    ///
    /// $$ M(\epsilon)\dot\nu = \tau - C_{RB}\nu - C_A(\nu_r)\nu_r - D(\nu_r)\nu_r - g(\eta,\epsilon)
    ///    - T(\nu,\epsilon)\dot\epsilon - F_m(\ddot\epsilon) + F_c $$
    ///
    /// with $\nu_r = \nu$ unless the current is [`SeaCurrent::RelativeVelocity`] (then also the
    /// term $M_A(\omega\wedge v_c^b, 0)$ from $\dot\nu_r$). $M(\epsilon)$ is factorised ($LDL^T$),
    /// never inverted. Errors: non-finite state, pitch singularity, $M$ not positive definite.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, PlantInput, PlantState, VehicleParams};
    /// let p = hauv_model::ValidParams::folaga();
    /// let plant = Plant::new(p.clone());
    /// let dx = plant.derivative(&PlantState::at_rest(&p), &PlantInput::default()).unwrap();
    /// assert!(dx.nu_dot.norm() < 1e-9); // trimmed and at rest: an equilibrium
    /// ```
    pub fn derivative(
        &self,
        x: &PlantState,
        u: &PlantInput,
    ) -> Result<PlantDerivative, ModelError> {
        let p = &self.params;
        let state = [
            x.eta.as_slice(),
            x.nu.as_slice(),
            x.eps.p.as_slice(),
            x.eps_dot.p.as_slice(),
            &[x.eps.b, x.eps_dot.b],
        ];
        if !all_finite(&state) {
            return Err(ModelError::NonFinite {
                what: "plant state",
            });
        }
        if !all_finite(&[u.tau.as_slice(), &[u.eps_cmd.p_rate, u.eps_cmd.b_rate]]) {
            return Err(ModelError::NonFinite {
                what: "plant input",
            });
        }
        let eps_ddot = servo_acceleration(p, &x.eps, &x.eps_dot, &u.eps_cmd);
        let (nu_dot, d, j) =
            self.acceleration_with(&self.cached, x, &eps_ddot, &u.tau, spd_solve6)?;
        Ok(PlantDerivative {
            // J(η) is block diagonal: the two 3×3 products, not the 6×6 one
            eta_dot: block_diagonal_mul(&j, &x.nu),
            nu_dot,
            eps_dot: x.eps_dot,
            eps_ddot,
            d,
        })
    }

    /// $\dot\nu$ and $d$ of [`Plant::derivative`] with the internal-mass acceleration
    /// $\ddot\epsilon$ given instead of the servo commands, on any [`Scalar`] — `f64`, or a
    /// dual number for exact derivatives of the plant (the checker's Section IV builtins
    /// evaluate it on Taylor jets). The same code as the simulation's: [`Plant::derivative`]
    /// calls it with `f64`.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Epsilon, Motion, Plant, PlantState};
    /// use nalgebra::Vector6;
    /// let p = hauv_model::ValidParams::folaga();
    /// let state = PlantState::at_rest(&p);
    /// let (nu_dot, d) = Plant::new(p)
    ///     .acceleration(&Motion { state, eps_ddot: Epsilon::zero() }, &Vector6::zeros())
    ///     .unwrap();
    /// assert!(nu_dot.norm() < 1e-9 && d.norm() < 1e-12);
    /// ```
    pub fn acceleration<T: Scalar>(
        &self,
        motion: &Motion<T>,
        tau: &Vector6<T>,
    ) -> Result<(Vector6<T>, Vector6<T>), ModelError> {
        let (nu_dot, d, _) = self.acceleration_with(
            &self.params,
            &motion.state,
            &motion.eps_ddot,
            tau,
            cholesky_solve,
        )?;
        Ok((nu_dot, d))
    }

    /// The whole state derivative $\dot x = f(x, u)$ on any scalar, in the flat layout of
    /// [`STATE_DIM`], with $u = (\tau, \dot\epsilon_{p,x}^{cmd}, \dot\epsilon_b^{cmd})$: what
    /// [`Plant::derivative`] computes, in a form dual numbers differentiate (linearisation,
    /// trim, sensitivities). The linear solve is nalgebra's Cholesky.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, PlantInput, PlantState, ValidParams};
    /// use nalgebra::Vector6;
    /// let p = ValidParams::folaga();
    /// let plant = Plant::new(p.clone());
    /// let mut x = PlantState::at_rest(&p);
    /// x.nu[0] = 1.0;
    /// let f = plant.state_derivative(&x.to_vector(), &Vector6::zeros(), 0.0, 0.0).unwrap();
    /// assert!((f - plant.rhs(&x.to_vector(), &PlantInput::default()).unwrap()).amax() < 1e-12);
    /// ```
    pub fn state_derivative<T: Scalar>(
        &self,
        x: &SVector<T, STATE_DIM>,
        tau: &Vector6<T>,
        p_rate: T,
        b_rate: T,
    ) -> Result<SVector<T, STATE_DIM>, ModelError> {
        self.state_derivative_with_params(&self.params, x, tau, p_rate, b_rate)
    }

    /// [`Plant::state_derivative`] with the physical parameters given on the scalar `T`
    /// instead of the plant's own: a [`crate::LiftedParams`] seeded with derivative directions
    /// gives $\partial\dot x/\partial\theta$ exactly ([`crate::sensitivity`]). The servo
    /// limits, the current and the form are the plant's.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{LiftedParams, Parameter, Plant, PlantState, VehicleParams};
    /// use nalgebra::{SVector, Vector6};
    /// use num_dual::Dual64;
    /// let p = hauv_model::ValidParams::folaga();
    /// let plant = Plant::new(p.clone());
    /// let mut x = PlantState::at_rest(&p);
    /// x.nu[0] = 1.0;
    /// let mut theta = LiftedParams::<Dual64>::lift(&p);
    /// theta.seed(Parameter::DL(0), Dual64::new(p.d_l[0], 1.0));
    /// let xd = x.to_vector().map(Dual64::from_re);
    /// let zero = Dual64::from_re(0.0);
    /// let dx = plant
    ///     .state_derivative_with_params(&theta, &xd, &Vector6::from_element(zero), zero, zero)
    ///     .unwrap();
    /// // ∂ν̇/∂D_l[0] = −M⁻¹e₀·u: at u = 1 m/s, u̇ changes by −(M⁻¹)₀₀ per unit of D_l[0]
    /// let t = hauv_model::model_terms(&p, hauv_model::ModelForm::Corrected, &x.eta, &x.nu, &x.eps)
    ///     .unwrap();
    /// let m_inv = t.mass_matrix().try_inverse().unwrap();
    /// assert!((dx[6].eps + m_inv[(0, 0)]).abs() < 1e-12);
    /// ```
    pub fn state_derivative_with_params<T: Scalar>(
        &self,
        params: &impl PhysicalParams<T>,
        x: &SVector<T, STATE_DIM>,
        tau: &Vector6<T>,
        p_rate: T,
        b_rate: T,
    ) -> Result<SVector<T, STATE_DIM>, ModelError> {
        let state = PlantState::from_vector(x);
        let eps_ddot = crate::actuator::servo_acceleration_of(
            &self.params,
            &state.eps,
            &state.eps_dot,
            p_rate,
            b_rate,
        );
        let (nu_dot, _, j) =
            self.acceleration_with(params, &state, &eps_ddot, tau, cholesky_solve)?;
        // the derivative in the state's own layout: (η̇, ν̇, ε̇, ε̈)
        Ok(PlantState {
            eta: j * state.nu,
            nu: nu_dot,
            eps: state.eps_dot,
            eps_dot: eps_ddot,
        }
        .to_vector())
    }

    /// The body of [`Plant::acceleration`], with the 6×6 SPD solve passed in (the `f64` path
    /// uses [`spd_solve6`]); also returns $J(\eta)$.
    #[inline(always)]
    fn acceleration_with<T: Scalar>(
        &self,
        p: &impl PhysicalParams<T>,
        state: &PlantState<T>,
        eps_ddot: &Epsilon<T>,
        tau: &Vector6<T>,
        solve: impl Fn(&Matrix6<T>, &Vector6<T>) -> Option<Vector6<T>>,
    ) -> Result<Accel<T>, ModelError> {
        let eps = &state.eps;
        let b = self.balance_terms(p, state, eps_ddot, Terms::ALL)?;
        let (Some(m), Some(j)) = (b.m, b.j) else {
            unreachable!("Terms::ALL forms M and J")
        };
        let nu_dot = solve(&m, &(tau + b.rhs)).ok_or_else(|| not_positive_definite(eps))?;
        if !nu_dot.iter().all(|v| v.is_finite()) {
            return Err(ModelError::NonFinite {
                what: "ν̇ of the plant (overflow)",
            });
        }
        Ok((nu_dot, b.d, j))
    }

    /// The force balance of Eq. 6 before the solve: $M(\epsilon)$, the right-hand side without
    /// $\tau$, $d$ and $J(\eta)$ — $M\dot\nu = \tau + \text{rhs}$ — with only the chosen terms
    /// (the others, and $d$, left at zero); [`Terms::ALL`] for the whole plant. The
    /// linearisation differentiates each block of variables through the terms that depend on
    /// it ([`crate::linearize`]), and its test checks the result against the whole balance.
    #[inline(always)]
    pub(crate) fn balance_terms<T: Scalar>(
        &self,
        p: &impl PhysicalParams<T>,
        state: &PlantState<T>,
        eps_ddot: &Epsilon<T>,
        terms: Terms,
    ) -> Result<Balance<T>, ModelError> {
        let PlantState {
            eta,
            nu,
            eps,
            eps_dot,
        } = state;
        let relative = matches!(self.current, SeaCurrent::RelativeVelocity { .. });
        // what each term needs: R(η) and J(η) only for the attitude's terms (the f64 path, and
        // with it the pitch guard, always asks for them), the mass distribution for M, g, F_c
        // and the printed T
        let needs_r = terms.kinematics || terms.restoring || (terms.hydro && relative);
        let (r, j) = if needs_r {
            let (r, j) = rotation_and_jacobian(eta)?;
            (r, terms.kinematics.then_some(j))
        } else {
            (Matrix3::identity(), None)
        };
        let printed = self.form == ModelForm::AsPrinted;
        let md = (terms.mass || terms.rigid || terms.restoring || (terms.internal && printed))
            .then(|| mass_distribution(p, eps));
        let mut rhs = Vector6::zeros();
        let mut m = None;
        if let Some(md) = md
            .as_ref()
            .filter(|_| terms.mass || terms.rigid || terms.internal)
        {
            let (m_rb, c_rb_nu, t_eps_dot) = match self.form {
                ModelForm::Corrected => {
                    let m_rb = corrected::mass_matrix_from(md);
                    let c_rb_nu = if terms.rigid {
                        coriolis_force(&m_rb, nu)
                    } else {
                        Vector6::zeros()
                    };
                    (m_rb, c_rb_nu, Vector6::zeros())
                }
                ModelForm::AsPrinted => {
                    let rb = rigid_body(p, self.form, nu, eps);
                    (rb.m_rb, rb.c_rb * nu, rb.t * eps_dot.stacked())
                }
            };
            if terms.mass {
                m = Some(m_rb + p.m_a());
            }
            if terms.rigid {
                rhs -= c_rb_nu;
            }
            if terms.internal {
                rhs -= t_eps_dot;
            }
        }
        if terms.internal && !printed {
            rhs -= corrected::actuation_force(p, nu, eps, eps_dot);
        }
        let mut d = Vector6::zeros();
        if terms.hydro {
            let m_a = p.m_a();
            let hydro = coriolis_force(&m_a, nu) + damping_force(p, nu);
            if relative {
                let v_c = r.transpose() * self.current_velocity_ned.map(lift::<T>);
                let zero = lift::<T>(0.0);
                let nu_r = nu - Vector6::new(v_c.x, v_c.y, v_c.z, zero, zero, zero);
                let wc = Vector3::new(nu[3], nu[4], nu[5]).cross(&v_c);
                d += coriolis_force(&m_a, &nu_r)
                    + damping_force(p, &nu_r)
                    + m_a * Vector6::new(wc.x, wc.y, wc.z, zero, zero, zero)
                    - hydro;
            }
            rhs -= hydro;
        }
        if terms.internal && self.neglected {
            d += neglected_dynamics(p, self.form, nu, eps, eps_dot, eps_ddot);
        }
        if let Some(md) = md.as_ref().filter(|_| terms.restoring) {
            d -= wrench_at(
                &(r.transpose() * self.current_force_ned.map(lift::<T>)),
                &md.r_g,
            );
            rhs -= restoring_forces_from(p, &r, md);
        }
        Ok(Balance {
            m,
            rhs: rhs - d,
            d,
            j,
        })
    }

    /// [`Plant::derivative`] on the flat state vector, for integrators.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Plant, PlantInput, PlantState, ValidParams};
    /// let p = ValidParams::folaga();
    /// let plant = Plant::new(p.clone());
    /// let x = PlantState::at_rest(&p).to_vector();
    /// assert!(plant.rhs(&x, &PlantInput::default()).unwrap().norm() < 1e-9); // rest is an equilibrium
    /// ```
    pub fn rhs(
        &self,
        x: &SVector<f64, STATE_DIM>,
        u: &PlantInput,
    ) -> Result<SVector<f64, STATE_DIM>, ModelError> {
        Ok(self.derivative(&PlantState::from_vector(x), u)?.to_vector())
    }
}

#[cfg(test)]
#[path = "plant_tests.rs"]
mod tests;
