//! Linearisation of the complete plant: $A = \partial f/\partial x$ and
//! $B = \partial f/\partial u$ of $\dot x = f(x, u)$ (Eq. 6–7 with the ε-servos), exact.
//!
//! Block by block rather than one wide dual evaluation: with $M(\epsilon)\dot\nu = \tau +
//! \text{rhs}$, $\;M\,\delta\dot\nu = \delta\tau + \delta\text{rhs} - \delta M\,\dot\nu_0$, and each
//! block of variables is differentiated through only the terms of the balance that depend on
//! it — the attitude (3 duals: $g$, $F_c$, $J\nu$, the relative current), the internal masses
//! (4 duals: $M$, $C_{RB}$, $g$, $T$, $F_m$), and in the corrected form the velocity and the
//! internal-mass rates in closed form ([`crate::coriolis_jacobian`], [`crate::damping_jacobian`],
//! $T$ bilinear, $F_m$ linear; dual blocks for the printed form and the relative current).
//! $\ddot\epsilon$ is differentiated through the servo law; positions enter nothing. One
//! evaluation of the whole plant on 25 duals took ≈ 32 µs, mostly moving 200-byte numbers;
//! this takes ≈ 4 µs (`cargo bench -p hauv-model --bench analysis`), and a test checks it
//! against that evaluation over both forms, every current, $F_m$ on and off and both
//! actuations.
//!
//! The inputs depend on the [`InputSet`]: the paper's idealised 6-DOF $\tau$ plus the two
//! ε rate commands, or what the Fòlaga really has — the three jet pumps' thrusts ($\tau = B_j f$,
//! [`crate::configuration_matrix`]) plus the two ε rate commands.

use crate::error::ModelError;
use crate::jets::{N_JETS, configuration_matrix};
use crate::mass::Epsilon;
use crate::plant::{Plant, PlantState, STATE_DIM, Terms};
use crate::rigid_body::ModelForm;
use nalgebra::{Const, DMatrix, SMatrix, SVector, Vector6};
use num_dual::{Derivative, DualSVec64};

/// Which inputs the linearisation (and the trim) uses: the input vector $u$ of
/// $\dot x = f(x, u)$. (A run's actuation *mode* — how the controller's demand reaches the
/// plant — is `hauv_sim::Actuation`, another thing.)
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum InputSet {
    /// The paper's idealisation: any $\tau \in \mathbb{R}^6$, plus the ε rate commands (8 inputs).
    Tau,
    /// The vehicle's actuators: three jet-pump thrusts, plus the ε rate commands (5 inputs).
    #[default]
    Jets,
}

impl InputSet {
    /// Number of inputs.
    ///
    /// # Example
    /// ```
    /// use hauv_model::InputSet;
    /// assert_eq!((InputSet::Tau.inputs(), InputSet::Jets.inputs()), (8, 5));
    /// ```
    pub fn inputs(self) -> usize {
        match self {
            InputSet::Tau => 8,
            InputSet::Jets => N_JETS + 2,
        }
    }
    /// Input names, in order.
    ///
    /// # Example
    /// ```
    /// use hauv_model::InputSet;
    /// assert_eq!(InputSet::Jets.input_names()[0], "thrust_stern");
    /// assert_eq!(InputSet::Tau.input_names().len(), InputSet::Tau.inputs());
    /// ```
    pub fn input_names(self) -> Vec<&'static str> {
        let tail = ["eps_p_rate_cmd", "eps_b_rate_cmd"];
        match self {
            InputSet::Tau => ["tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N"]
                .into_iter()
                .chain(tail)
                .collect(),
            InputSet::Jets => ["thrust_stern", "thrust_fore", "thrust_aft"]
                .into_iter()
                .chain(tail)
                .collect(),
        }
    }
    /// The name in JSON, on the command line (`--actuation`) and in the Python package:
    /// `ideal` ([`InputSet::Tau`]) or `real` ([`InputSet::Jets`]), kept as published.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_model::InputSet::default().name(), "real");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            InputSet::Tau => "ideal",
            InputSet::Jets => "real",
        }
    }
}

/// Names of the 20 state components, in the layout of [`STATE_DIM`].
pub const STATE_NAMES: [&str; STATE_DIM] = [
    "x",
    "y",
    "z",
    "phi",
    "theta",
    "psi",
    "u",
    "v",
    "w",
    "p",
    "q",
    "r",
    "eps_p_x",
    "eps_p_y",
    "eps_p_z",
    "eps_b",
    "eps_p_x_dot",
    "eps_p_y_dot",
    "eps_p_z_dot",
    "eps_b_dot",
];

/// $\dot x \approx f(x_0, u_0) + A (x - x_0) + B (u - u_0)$ at an operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// $f(x_0, u_0)$ (zero at a trim).
    pub f0: SVector<f64, STATE_DIM>,
    /// $A = \partial f / \partial x$, 20 × 20.
    pub a: SMatrix<f64, STATE_DIM, STATE_DIM>,
    /// $B = \partial f / \partial u$, 20 × (number of inputs).
    pub b: DMatrix<f64>,
    /// The inputs' meaning.
    pub actuation: InputSet,
}

/// The generalised force of an input vector: $\tau$ itself, or $B_j f$ for the jets.
fn tau_of<T: crate::Scalar>(plant: &Plant, actuation: InputSet, u: &[T]) -> Vector6<T> {
    match actuation {
        InputSet::Tau => Vector6::from_fn(|i, _| u[i]),
        InputSet::Jets => {
            let b = configuration_matrix(&plant.params().jets).map(crate::lift::<T>);
            b * nalgebra::Vector3::new(u[0], u[1], u[2])
        }
    }
}

/// $f(x, u)$ for an input vector of the actuation's layout.
///
/// # Example
/// ```
/// use hauv_model::{InputSet, Plant, PlantState, ValidParams, state_derivative_with};
/// let p = ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let x = PlantState::at_rest(&p).to_vector();
/// // 10 N from the stern jet: surge acceleration, and the same as τ = (10, 0, …) ideally
/// let real = state_derivative_with(&plant, InputSet::Jets, &x, &[10.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
/// let ideal = state_derivative_with(&plant, InputSet::Tau, &x, &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
/// assert!(real[6] > 0.0 && (real - ideal).norm() < 1e-12);
/// ```
pub fn state_derivative_with<T: crate::Scalar>(
    plant: &Plant,
    actuation: InputSet,
    x: &SVector<T, STATE_DIM>,
    u: &[T],
) -> Result<SVector<T, STATE_DIM>, ModelError> {
    let m = actuation.inputs();
    if u.len() != m {
        return Err(ModelError::Shape {
            what: "input vector of the actuation",
            expected: m,
            found: u.len(),
        });
    }
    let tau = tau_of(plant, actuation, u);
    plant.state_derivative(x, &tau, u[m - 2], u[m - 1])
}

/// `values` as dual numbers seeded with the unit directions $e_0, e_1, …$ of $\mathbb{R}^N$.
pub(crate) fn seeded<const N: usize>(values: &[f64]) -> Vec<DualSVec64<N>> {
    values
        .iter()
        .enumerate()
        .map(|(i, v)| {
            DualSVec64::<N>::new(
                *v,
                Derivative::derivative_generic(Const::<N>, Const::<1>, i),
            )
        })
        .collect()
}

/// The gradient carried by a dual number.
pub(crate) fn gradient<const N: usize>(d: &DualSVec64<N>) -> SVector<f64, N> {
    d.eps.unwrap_generic(Const::<N>, Const::<1>)
}

/// The f64 inputs of [`Plant::balance_terms`], flattened: $\eta$ (0–5), $\nu$ (6–11), $\epsilon$
/// (12–15), $\dot\epsilon$ (16–19), $\ddot\epsilon$ (20–23).
type BalanceInputs = SVector<f64, 24>;

/// $\partial(\text{rhs} - M\dot\nu_0)/\partial z$ and $\partial(J\nu)/\partial z$ (6 × N each)
/// for the N inputs of the balance starting at `offset`, the others held constant — one
/// evaluation of the `terms` of [`Plant::balance_terms`] that depend on them, on N-component dual
/// numbers.
fn balance_block<const N: usize>(
    plant: &Plant,
    z: &BalanceInputs,
    offset: usize,
    terms: Terms,
    nu_dot0: &Vector6<f64>,
) -> Result<(SMatrix<f64, 6, N>, SMatrix<f64, 6, N>), ModelError> {
    let d = SVector::<DualSVec64<N>, 24>::from_fn(|i, _| {
        if (offset..offset + N).contains(&i) {
            DualSVec64::<N>::new(
                z[i],
                Derivative::derivative_generic(Const::<N>, Const::<1>, i - offset),
            )
        } else {
            DualSVec64::<N>::from_re(z[i])
        }
    });
    // the balance's inputs: the state's layout (its first 20), then ε̈
    let state = PlantState::from_vector(&d.fixed_rows::<STATE_DIM>(0).into_owned());
    let eps_ddot = Epsilon::new(d.fixed_rows::<3>(20).into_owned(), d[23]);
    let nu = state.nu;
    let b = plant.balance_terms(plant.params(), &state, &eps_ddot, terms)?;
    let force = match b.m {
        Some(m) => b.rhs - m * nu_dot0.map(DualSVec64::<N>::from_re),
        None => b.rhs,
    };
    let eta_dot = b.j.map(|j| j * nu).unwrap_or_else(Vector6::zeros);
    let rows = |v: &Vector6<DualSVec64<N>>| {
        let mut out = SMatrix::<f64, 6, N>::zeros();
        for (i, vi) in v.iter().enumerate() {
            out.set_row(i, &gradient(vi).transpose());
        }
        out
    };
    Ok((rows(&force), rows(&eta_dot)))
}

/// The blocks of $\partial\,\text{rhs}$ with respect to $\nu$, $\dot\epsilon$ and $\ddot\epsilon$
/// in closed form, for the corrected form without a relative-velocity current, where
/// $\text{rhs} = -C(\nu)\nu - D(\nu)\nu - T(\nu, \epsilon)\dot\epsilon - F_m(\epsilon,
/// \ddot\epsilon) + \ldots$ with $C$ of $M = M_{RB} + M_A$ ([`crate::coriolis_jacobian`]),
/// $D$ ([`crate::damping_jacobian`]), $T\dot\epsilon$ bilinear in $(\nu, \dot\epsilon)$ and
/// $F_m$ linear in $\ddot\epsilon$ — so their columns are the functions themselves at the unit
/// directions. Nothing else depends on these variables there (the dual-number blocks of the
/// other forms, and the test against the whole plant's dual Jacobian, confirm it).
fn velocity_blocks_corrected(
    plant: &Plant,
    x: &PlantState,
    m: &nalgebra::Matrix6<f64>,
) -> VelocityBlocks {
    use crate::rigid_body::corrected::{actuation_force, neglected_dynamics};
    let p = plant.params();
    let unit = |k: usize| {
        let mut e = [0.0; 4];
        e[k] = 1.0;
        Epsilon::new(nalgebra::Vector3::new(e[0], e[1], e[2]), e[3])
    };
    let mut f_nu = -crate::coriolis_jacobian(m, &x.nu) - crate::damping_jacobian(p, &x.nu);
    for k in 0..6 {
        let e = Vector6::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
        let mut col = f_nu.column_mut(k);
        col -= actuation_force(p, &e, &x.eps, &x.eps_dot);
    }
    let f_eps_dot = SMatrix::<f64, 6, 4>::from_columns(
        &[0, 1, 2, 3].map(|k| -actuation_force(p, &x.nu, &x.eps, &unit(k))),
    );
    let f_eps_ddot = if plant.neglected_dynamics() {
        SMatrix::<f64, 6, 4>::from_columns(
            &[0, 1, 2, 3].map(|k| -neglected_dynamics(p, &x.eps, &unit(k))),
        )
    } else {
        SMatrix::<f64, 6, 4>::zeros()
    };
    VelocityBlocks {
        nu: f_nu,
        eps_dot: f_eps_dot,
        eps_ddot: f_eps_ddot,
    }
}

/// $\partial\,\text{rhs}$ with respect to $\nu$, $\dot\epsilon$ and $\ddot\epsilon$.
struct VelocityBlocks {
    nu: SMatrix<f64, 6, 6>,
    eps_dot: SMatrix<f64, 6, 4>,
    eps_ddot: SMatrix<f64, 6, 4>,
}

/// $A$ and $B$ assembled from the blocks of the balance: $M\,\delta\dot\nu = \delta\tau +
/// \delta\text{rhs} - \delta M\,\dot\nu_0$, with $\ddot\epsilon$ differentiated through the servo
/// law. Positions enter nothing (the current is uniform), so their columns are exactly zero.
fn jacobians(
    plant: &Plant,
    actuation: InputSet,
    x0: &SVector<f64, STATE_DIM>,
    u0: &[f64],
) -> Result<Linearization, ModelError> {
    let m = u0.len();
    let x = PlantState::from_vector(x0);
    let (p_rate, b_rate) = (u0[m - 2], u0[m - 1]);
    // the servo law on 10-component duals: ∂ε̈/∂(ε, ε̇, rate commands), 4 × 10
    let s = {
        let mut z = [0.0; 10];
        z[..3].copy_from_slice(x.eps.p.as_slice());
        z[3] = x.eps.b;
        z[4..7].copy_from_slice(x.eps_dot.p.as_slice());
        z[7] = x.eps_dot.b;
        (z[8], z[9]) = (p_rate, b_rate);
        let d = seeded::<10>(&z);
        let e = Epsilon::new(nalgebra::Vector3::new(d[0], d[1], d[2]), d[3]);
        let ed = Epsilon::new(nalgebra::Vector3::new(d[4], d[5], d[6]), d[7]);
        let acc = crate::actuator::servo_acceleration_of(plant.params(), &e, &ed, d[8], d[9]);
        let g = [acc.p.x, acc.p.y, acc.p.z, acc.b].map(|v| gradient(&v));
        SMatrix::<f64, 4, 10>::from_fn(|i, j| g[i][j])
    };
    let eps_ddot =
        crate::actuator::servo_acceleration_of(plant.params(), &x.eps, &x.eps_dot, p_rate, b_rate);
    let b0 = plant.balance_terms(plant.params(), &x, &eps_ddot, Terms::ALL)?;
    let (Some(m0), Some(j0)) = (b0.m, b0.j) else {
        unreachable!("Terms::ALL forms M and J")
    };
    let tau0 = tau_of(plant, actuation, u0);
    let chol = m0
        .cholesky()
        .ok_or_else(|| crate::model::not_positive_definite(&x.eps))?;
    let nu_dot0 = chol.solve(&(tau0 + b0.rhs));
    // M⁻¹ once, from its Cholesky factor, for the 20 + m columns
    let m_inv = chol.inverse();
    if !nu_dot0.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFinite {
            what: "ν̇ of the plant (overflow)",
        });
    }
    let mut z = BalanceInputs::zeros();
    z.fixed_rows_mut::<20>(0).copy_from(x0);
    let eps_ddot4 = nalgebra::Vector4::new(eps_ddot.p.x, eps_ddot.p.y, eps_ddot.p.z, eps_ddot.b);
    z.fixed_rows_mut::<4>(20).copy_from(&eps_ddot4);
    // each block of variables through the terms that depend on it (Terms' documentation)
    let only = |mass, hydro, restoring, internal| Terms {
        mass,
        rigid: mass,
        hydro,
        restoring,
        internal,
        kinematics: false,
    };
    let relative = matches!(plant.current(), crate::SeaCurrent::RelativeVelocity { .. });
    let (f_ang, jnu_ang) = balance_block::<3>(
        plant,
        &z,
        3,
        Terms {
            kinematics: true,
            ..only(false, relative, true, false)
        },
        &nu_dot0,
    )?;
    let (f_nu, f_eps_dot, f_eps_ddot) = if plant.form() == ModelForm::Corrected && !relative {
        let v = velocity_blocks_corrected(plant, &x, &m0);
        (v.nu, v.eps_dot, v.eps_ddot)
    } else {
        let (f_nu, _) = balance_block::<6>(
            plant,
            &z,
            6,
            // ν enters C_RB, C_A, D and T, not M: written out in full, since `mass: false`
            // over a base would only save work (and its deletion is a mutant no test can see)
            Terms {
                mass: false,
                rigid: true,
                hydro: true,
                restoring: false,
                internal: true,
                kinematics: false,
            },
            &nu_dot0,
        )?;
        let (f_rates, _) =
            balance_block::<8>(plant, &z, 16, only(false, false, false, true), &nu_dot0)?;
        (
            f_nu,
            f_rates.fixed_columns::<4>(0).into_owned(),
            f_rates.fixed_columns::<4>(4).into_owned(),
        )
    };
    let (f_eps, _) = balance_block::<4>(plant, &z, 12, only(true, false, true, true), &nu_dot0)?;
    // the force's derivative with respect to the state (columns 0–19) and the inputs
    let mut force = SMatrix::<f64, 6, STATE_DIM>::zeros();
    force.fixed_columns_mut::<3>(3).copy_from(&f_ang);
    force.fixed_columns_mut::<6>(6).copy_from(&f_nu);
    force.fixed_columns_mut::<4>(12).copy_from(&f_eps);
    force.fixed_columns_mut::<4>(16).copy_from(&f_eps_dot);
    // ε̈ = servo(ε, ε̇, commands): the chain rule through the servo law
    let chain = f_eps_ddot * s.fixed_columns::<8>(0);
    let mut tail = force.fixed_columns_mut::<8>(12);
    tail += chain;
    let mut force_u = DMatrix::<f64>::zeros(6, m);
    match actuation {
        InputSet::Tau => force_u
            .view_mut((0, 0), (6, 6))
            .copy_from(&nalgebra::Matrix6::identity()),
        InputSet::Jets => force_u
            .view_mut((0, 0), (6, N_JETS))
            .copy_from(&configuration_matrix(&plant.params().jets)),
    }
    force_u
        .view_mut((0, m - 2), (6, 2))
        .copy_from(&(f_eps_ddot * s.fixed_columns::<2>(8)));
    let mut a = SMatrix::<f64, STATE_DIM, STATE_DIM>::zeros();
    a.fixed_view_mut::<6, 3>(0, 3).copy_from(&jnu_ang);
    a.fixed_view_mut::<6, 6>(0, 6).copy_from(&j0);
    a.fixed_view_mut::<6, STATE_DIM>(6, 0)
        .copy_from(&(m_inv * force));
    for k in 0..4 {
        a[(12 + k, 16 + k)] = 1.0;
    }
    a.fixed_view_mut::<4, 8>(16, 12)
        .copy_from(&s.fixed_columns::<8>(0));
    let mut b = DMatrix::<f64>::zeros(STATE_DIM, m);
    let nu_u = m_inv * force_u;
    b.view_mut((6, 0), (6, m)).copy_from(&nu_u);
    b.view_mut((16, m - 2), (4, 2))
        .copy_from(&s.fixed_columns::<2>(8));
    let jac_ok = a
        .as_slice()
        .iter()
        .chain(b.as_slice())
        .all(|v| v.is_finite());
    if !jac_ok {
        return Err(ModelError::NonFinite {
            what: "Jacobian of the plant",
        });
    }
    let f0 = PlantState {
        eta: j0 * x.nu,
        nu: nu_dot0,
        eps: x.eps_dot,
        eps_dot: eps_ddot,
    }
    .to_vector();
    Ok(Linearization {
        f0,
        a,
        b,
        actuation,
    })
}

/// Linearises the plant at state `x` and input `u` (the actuation's layout: τ or thrusts, then
/// the two ε rate commands): exact $A$ and $B$, assembled block by block (module documentation).
///
/// # Example
/// ```
/// use hauv_model::{InputSet, Plant, PlantState, VehicleParams, linearize};
/// let p = hauv_model::ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let x = PlantState::at_rest(&p);
/// let lin = linearize(&plant, &x, &[0.0; 5], InputSet::Jets).unwrap();
/// // at rest the heave velocity w is not restored: ∂ẇ/∂z = 0 at neutral buoyancy
/// assert!(lin.a[(8, 2)].abs() < 1e-9);
/// assert!(lin.f0.norm() < 1e-9); // rest is an equilibrium
/// ```
pub fn linearize(
    plant: &Plant,
    x: &PlantState,
    u: &[f64],
    actuation: InputSet,
) -> Result<Linearization, ModelError> {
    if u.len() != actuation.inputs() {
        return Err(ModelError::Shape {
            what: "linearisation input",
            expected: actuation.inputs(),
            found: u.len(),
        });
    }
    if !u.iter().all(|v| v.is_finite()) {
        return Err(ModelError::NonFinite {
            what: "linearisation input",
        });
    }
    let x0 = x.to_vector();
    jacobians(plant, actuation, &x0, u)
}
