//! Linearisation of the complete plant: $A = \partial f/\partial x$ and
//! $B = \partial f/\partial u$ of $\dot x = f(x, u)$ (Eq. 6–7 with the ε-servos), exact, from
//! one evaluation of [`Plant::state_derivative`] on multi-component dual numbers.
//!
//! The inputs depend on the [`Actuation`]: the paper's idealised 6-DOF $\tau$ plus the two
//! ε rate commands, or what the Fòlaga really has — the three jet pumps' thrusts ($\tau = B_j f$,
//! [`crate::configuration_matrix`]) plus the two ε rate commands.

use crate::error::ModelError;
use crate::jets::{N_JETS, configuration_matrix};
use crate::plant::{Plant, PlantState, STATE_DIM};
use nalgebra::{Const, DMatrix, SMatrix, SVector, Vector6};
use num_dual::{Derivative, DualSVec64};

/// Which inputs the linearisation (and the trim) uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Actuation {
    /// The paper's idealisation: any $\tau \in \mathbb{R}^6$, plus the ε rate commands (8 inputs).
    Ideal,
    /// The vehicle's actuators: three jet-pump thrusts, plus the ε rate commands (5 inputs).
    #[default]
    Real,
}

impl Actuation {
    /// Number of inputs.
    ///
    /// # Example
    /// ```
    /// use hauv_model::Actuation;
    /// assert_eq!((Actuation::Ideal.inputs(), Actuation::Real.inputs()), (8, 5));
    /// ```
    pub fn inputs(self) -> usize {
        match self {
            Actuation::Ideal => 8,
            Actuation::Real => N_JETS + 2,
        }
    }
    /// Input names, in order.
    ///
    /// # Example
    /// ```
    /// use hauv_model::Actuation;
    /// assert_eq!(Actuation::Real.input_names()[0], "thrust_stern");
    /// assert_eq!(Actuation::Ideal.input_names().len(), Actuation::Ideal.inputs());
    /// ```
    pub fn input_names(self) -> Vec<&'static str> {
        let tail = ["eps_p_rate_cmd", "eps_b_rate_cmd"];
        match self {
            Actuation::Ideal => ["tau_X", "tau_Y", "tau_Z", "tau_K", "tau_M", "tau_N"]
                .into_iter()
                .chain(tail)
                .collect(),
            Actuation::Real => ["thrust_stern", "thrust_fore", "thrust_aft"]
                .into_iter()
                .chain(tail)
                .collect(),
        }
    }
    /// `ideal` or `real`.
    ///
    /// # Example
    /// ```
    /// assert_eq!(hauv_model::Actuation::default().name(), "real");
    /// ```
    pub fn name(self) -> &'static str {
        match self {
            Actuation::Ideal => "ideal",
            Actuation::Real => "real",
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
    pub actuation: Actuation,
}

/// The generalised force of an input vector: $\tau$ itself, or $B_j f$ for the jets.
fn tau_of<T: crate::Scalar>(plant: &Plant, actuation: Actuation, u: &[T]) -> Vector6<T> {
    match actuation {
        Actuation::Ideal => Vector6::from_fn(|i, _| u[i]),
        Actuation::Real => {
            let b = configuration_matrix(&plant.params().jets).map(crate::c::<T>);
            b * nalgebra::Vector3::new(u[0], u[1], u[2])
        }
    }
}

/// $f(x, u)$ for an input vector of the actuation's layout.
///
/// # Example
/// ```
/// use hauv_model::{Actuation, Plant, PlantState, ValidParams, state_derivative_with};
/// let p = ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let x = PlantState::at_rest(&p).to_vector();
/// // 10 N from the stern jet: surge acceleration, and the same as τ = (10, 0, …) ideally
/// let real = state_derivative_with(&plant, Actuation::Real, &x, &[10.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
/// let ideal = state_derivative_with(&plant, Actuation::Ideal, &x, &[10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
/// assert!(real[6] > 0.0 && (real - ideal).norm() < 1e-12);
/// ```
pub fn state_derivative_with<T: crate::Scalar>(
    plant: &Plant,
    actuation: Actuation,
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

fn jacobians<const N: usize>(
    plant: &Plant,
    actuation: Actuation,
    x0: &SVector<f64, STATE_DIM>,
    u0: &[f64],
) -> Result<Linearization, ModelError> {
    let all: Vec<f64> = x0.iter().chain(u0).copied().collect();
    let d = seeded::<N>(&all);
    let x = SVector::<DualSVec64<N>, STATE_DIM>::from_fn(|i, _| d[i]);
    let u = &d[STATE_DIM..];
    let f = state_derivative_with(plant, actuation, &x, u)?;
    let m = u0.len();
    let mut a = SMatrix::<f64, STATE_DIM, STATE_DIM>::zeros();
    let mut b = DMatrix::<f64>::zeros(STATE_DIM, m);
    for (i, fi) in f.iter().enumerate() {
        let g = gradient(fi);
        for j in 0..STATE_DIM {
            a[(i, j)] = g[j];
        }
        for k in 0..m {
            b[(i, k)] = g[STATE_DIM + k];
        }
    }
    let jac_ok = a.iter().chain(b.iter()).all(|v| v.is_finite());
    if !jac_ok {
        return Err(ModelError::NonFinite {
            what: "Jacobian of the plant",
        });
    }
    Ok(Linearization {
        f0: f.map(|v| v.re),
        a,
        b,
        actuation,
    })
}

/// Linearises the plant at state `x` and input `u` (the actuation's layout: τ or thrusts, then
/// the two ε rate commands): exact $A$ and $B$ from one dual-number evaluation.
///
/// # Example
/// ```
/// use hauv_model::{Actuation, Plant, PlantState, VehicleParams, linearize};
/// let p = hauv_model::ValidParams::folaga();
/// let plant = Plant::new(p.clone());
/// let x = PlantState::at_rest(&p);
/// let lin = linearize(&plant, &x, &[0.0; 5], Actuation::Real).unwrap();
/// // at rest the heave velocity w is not restored: ∂ẇ/∂z = 0 at neutral buoyancy
/// assert!(lin.a[(8, 2)].abs() < 1e-9);
/// assert!(lin.f0.norm() < 1e-9); // rest is an equilibrium
/// ```
pub fn linearize(
    plant: &Plant,
    x: &PlantState,
    u: &[f64],
    actuation: Actuation,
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
    match actuation {
        Actuation::Ideal => jacobians::<28>(plant, actuation, &x0, u),
        Actuation::Real => jacobians::<25>(plant, actuation, &x0, u),
    }
}
