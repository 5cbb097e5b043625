//! The physical parameters the dynamics read, on any scalar: what makes exact parameter
//! sensitivities possible.
//!
//! Every model function that needs a mass, an inertia, a damping coefficient… takes
//! `p: &impl PhysicalParams<T>`. [`VehicleParams`] implements it for every [`Scalar`] by lifting
//! its `f64` values (zero derivative, no cost for `f64`); [`LiftedParams`] carries its own values
//! in `T`, so a dual number seeded in, say, $X_{\dot u}$ gives $\partial\dot\nu/\partial X_{\dot u}$
//! through the *same* model code ([`crate::sensitivity`]).

use crate::kinematics::skew;
use crate::params::{ValidParams, VehicleParams};
use crate::scalar::{Scalar, lift};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::fmt;

/// The physical parameters of Eq. 1–7 as the dynamics read them, on the scalar `T`.
///
/// Servo limits, travel ranges and the jets stay `f64` on [`VehicleParams`]: they enter as
/// bounds, not as smooth functions of the state.
pub trait PhysicalParams<T: Scalar> {
    /// Static mass $m_s$ (hull and battery pack, tank empty) \[kg\].
    fn m_s(&self) -> T;
    /// Battery-pack mass $m_p$ \[kg\].
    fn m_p(&self) -> T;
    /// Static first moment $\Lambda$ about the COB \[kg·m\].
    fn lambda(&self) -> Vector3<T>;
    /// Static inertia $I_s$ about the COB \[kg·m²\].
    fn i_s(&self) -> Matrix3<T>;
    /// Ballast tank position $r_b$ \[m\].
    fn r_b(&self) -> Vector3<T>;
    /// Gravitational acceleration $g$ \[m/s²\].
    fn g(&self) -> T;
    /// Buoyancy $B = \rho g\nabla$ \[N\].
    fn buoyancy(&self) -> T;
    /// Added-mass matrix $M_A$.
    fn m_a(&self) -> Matrix6<T>;
    /// Linear damping, the diagonal of $D_l$.
    fn d_l(&self) -> Vector6<T>;
    /// Quadratic damping coefficients $d_{q,i}$.
    fn d_q(&self) -> Vector6<T>;
    /// $S(r_b)^2$, the tank's contribution to $I_o$ per kilogram of water (Eq. 3:
    /// $I_o = I_s - m_p S(\epsilon_p)^2 - \epsilon_b S(r_b)^2$). Constant, so the `f64` path's
    /// cache keeps it instead of multiplying it out at every evaluation.
    #[inline]
    fn skew_r_b_squared(&self) -> Matrix3<T> {
        let sb = skew(&self.r_b());
        sb * sb
    }
}

impl<T: Scalar> PhysicalParams<T> for VehicleParams {
    #[inline]
    fn m_s(&self) -> T {
        lift(self.m_s)
    }
    #[inline]
    fn m_p(&self) -> T {
        lift(self.m_p)
    }
    #[inline]
    fn lambda(&self) -> Vector3<T> {
        Vector3::from(self.lambda).map(lift::<T>)
    }
    #[inline]
    fn i_s(&self) -> Matrix3<T> {
        Matrix3::from_fn(|r, col| lift::<T>(self.i_s[r][col]))
    }
    #[inline]
    fn r_b(&self) -> Vector3<T> {
        Vector3::from(self.r_b).map(lift::<T>)
    }
    #[inline]
    fn g(&self) -> T {
        lift(self.g)
    }
    #[inline]
    fn buoyancy(&self) -> T {
        // each factor lifted, the product taken in T: the same double in f64, and the exact
        // product (not the rounded one) where T is exact (the checker's field)
        lift::<T>(self.rho) * lift(self.g) * lift(self.volume)
    }
    #[inline]
    fn m_a(&self) -> Matrix6<T> {
        Matrix6::from_fn(|r, col| lift::<T>(self.m_a[r][col]))
    }
    #[inline]
    fn d_l(&self) -> Vector6<T> {
        Vector6::from(self.d_l).map(lift::<T>)
    }
    #[inline]
    fn d_q(&self) -> Vector6<T> {
        Vector6::from(self.d_q).map(lift::<T>)
    }
}

/// The `f64` values of [`PhysicalParams`] laid out as the dynamics read them (column-major
/// nalgebra matrices, $B$ multiplied out), built once per [`crate::Plant`] so that the
/// simulation's hot path does not transpose $M_A$ and $I_s$ from their row-major JSON arrays
/// at every evaluation. Every accessor returns the value [`VehicleParams`]' own impl computes,
/// bit for bit (`cached_params_read_as_the_vehicle_params` checks each one).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CachedParams {
    m_s: f64,
    m_p: f64,
    lambda: Vector3<f64>,
    i_s: Matrix3<f64>,
    r_b: Vector3<f64>,
    g: f64,
    buoyancy: f64,
    m_a: Matrix6<f64>,
    d_l: Vector6<f64>,
    d_q: Vector6<f64>,
    skew_r_b_squared: Matrix3<f64>,
}

impl From<&VehicleParams> for CachedParams {
    fn from(p: &VehicleParams) -> Self {
        CachedParams {
            m_s: PhysicalParams::<f64>::m_s(p),
            m_p: PhysicalParams::<f64>::m_p(p),
            lambda: PhysicalParams::<f64>::lambda(p),
            i_s: PhysicalParams::<f64>::i_s(p),
            r_b: PhysicalParams::<f64>::r_b(p),
            g: PhysicalParams::<f64>::g(p),
            buoyancy: PhysicalParams::<f64>::buoyancy(p),
            m_a: PhysicalParams::<f64>::m_a(p),
            d_l: PhysicalParams::<f64>::d_l(p),
            d_q: PhysicalParams::<f64>::d_q(p),
            skew_r_b_squared: PhysicalParams::<f64>::skew_r_b_squared(p),
        }
    }
}

impl PhysicalParams<f64> for CachedParams {
    #[inline(always)]
    fn m_s(&self) -> f64 {
        self.m_s
    }
    #[inline(always)]
    fn m_p(&self) -> f64 {
        self.m_p
    }
    #[inline(always)]
    fn lambda(&self) -> Vector3<f64> {
        self.lambda
    }
    #[inline(always)]
    fn i_s(&self) -> Matrix3<f64> {
        self.i_s
    }
    #[inline(always)]
    fn r_b(&self) -> Vector3<f64> {
        self.r_b
    }
    #[inline(always)]
    fn g(&self) -> f64 {
        self.g
    }
    #[inline(always)]
    fn buoyancy(&self) -> f64 {
        self.buoyancy
    }
    #[inline(always)]
    fn m_a(&self) -> Matrix6<f64> {
        self.m_a
    }
    #[inline(always)]
    fn d_l(&self) -> Vector6<f64> {
        self.d_l
    }
    #[inline(always)]
    fn d_q(&self) -> Vector6<f64> {
        self.d_q
    }
    #[inline(always)]
    fn skew_r_b_squared(&self) -> Matrix3<f64> {
        self.skew_r_b_squared
    }
}

/// Validated parameters read exactly as the [`VehicleParams`] they hold.
impl<T: Scalar> PhysicalParams<T> for ValidParams {
    fn m_s(&self) -> T {
        PhysicalParams::<T>::m_s(&**self)
    }
    fn m_p(&self) -> T {
        PhysicalParams::<T>::m_p(&**self)
    }
    fn lambda(&self) -> Vector3<T> {
        PhysicalParams::<T>::lambda(&**self)
    }
    fn i_s(&self) -> Matrix3<T> {
        PhysicalParams::<T>::i_s(&**self)
    }
    fn r_b(&self) -> Vector3<T> {
        PhysicalParams::<T>::r_b(&**self)
    }
    fn g(&self) -> T {
        PhysicalParams::<T>::g(&**self)
    }
    fn buoyancy(&self) -> T {
        PhysicalParams::<T>::buoyancy(&**self)
    }
    fn m_a(&self) -> Matrix6<T> {
        PhysicalParams::<T>::m_a(&**self)
    }
    fn d_l(&self) -> Vector6<T> {
        PhysicalParams::<T>::d_l(&**self)
    }
    fn d_q(&self) -> Vector6<T> {
        PhysicalParams::<T>::d_q(&**self)
    }
}

/// One scalar physical parameter, by the name its JSON field has (an entry of a vector or a
/// matrix by its indices; a symmetric matrix entry moves both $(i,j)$ and $(j,i)$).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[non_exhaustive]
pub enum Parameter {
    /// $m_s$.
    MS,
    /// $m_p$.
    MP,
    /// $\Lambda_i$.
    Lambda(usize),
    /// $I_{s,ij} = I_{s,ji}$.
    IS(usize, usize),
    /// $r_{b,i}$.
    RB(usize),
    /// $\nabla$ (through $B = \rho g\nabla$).
    Volume,
    /// $M_{A,ij} = M_{A,ji}$.
    MA(usize, usize),
    /// $D_{l,i}$.
    DL(usize),
    /// $d_{q,i}$.
    DQ(usize),
}

impl Parameter {
    /// Whether the indices are in range (vectors of 3 or 6, matrices 3×3 or 6×6).
    ///
    /// # Example
    /// ```
    /// use hauv_model::Parameter;
    /// assert!(Parameter::MA(5, 0).is_valid() && !Parameter::Lambda(3).is_valid());
    /// ```
    pub fn is_valid(&self) -> bool {
        match *self {
            Parameter::Lambda(i) | Parameter::RB(i) => i < 3,
            Parameter::IS(i, j) => i < 3 && j < 3,
            Parameter::MA(i, j) => i < 6 && j < 6,
            Parameter::DL(i) | Parameter::DQ(i) => i < 6,
            Parameter::MS | Parameter::MP | Parameter::Volume => true,
        }
    }

    /// The parameter's value in `p`.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Parameter, VehicleParams};
    /// let p = VehicleParams::folaga();
    /// assert_eq!(Parameter::DL(0).value(&p), p.d_l[0]);
    /// assert_eq!(Parameter::MA(5, 5).to_string(), "M_A[5][5]");
    /// ```
    pub fn value(&self, p: &VehicleParams) -> f64 {
        match *self {
            Parameter::MS => p.m_s,
            Parameter::MP => p.m_p,
            Parameter::Lambda(i) => p.lambda[i],
            Parameter::IS(i, j) => p.i_s[i][j],
            Parameter::RB(i) => p.r_b[i],
            Parameter::Volume => p.volume,
            Parameter::MA(i, j) => p.m_a[i][j],
            Parameter::DL(i) => p.d_l[i],
            Parameter::DQ(i) => p.d_q[i],
        }
    }

    /// Writes `v` into `p` (both entries of a symmetric pair). `p` is not re-validated: pass it
    /// through [`VehicleParams::validated`] before building a plant from it.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{Parameter, VehicleParams};
    /// let mut p = VehicleParams::folaga();
    /// Parameter::MA(1, 5).set(&mut p, 0.3);
    /// assert_eq!((p.m_a[1][5], p.m_a[5][1]), (0.3, 0.3)); // M_A stays symmetric
    /// ```
    pub fn set(&self, p: &mut VehicleParams, v: f64) {
        match *self {
            Parameter::MS => p.m_s = v,
            Parameter::MP => p.m_p = v,
            Parameter::Lambda(i) => p.lambda[i] = v,
            Parameter::IS(i, j) => {
                p.i_s[i][j] = v;
                p.i_s[j][i] = v;
            }
            Parameter::RB(i) => p.r_b[i] = v,
            Parameter::Volume => p.volume = v,
            Parameter::MA(i, j) => {
                p.m_a[i][j] = v;
                p.m_a[j][i] = v;
            }
            Parameter::DL(i) => p.d_l[i] = v,
            Parameter::DQ(i) => p.d_q[i] = v,
        }
    }
}

impl fmt::Display for Parameter {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Parameter::MS => write!(f, "m_s"),
            Parameter::MP => write!(f, "m_p"),
            Parameter::Lambda(i) => write!(f, "Lambda[{i}]"),
            Parameter::IS(i, j) => write!(f, "I_s[{i}][{j}]"),
            Parameter::RB(i) => write!(f, "r_b[{i}]"),
            Parameter::Volume => write!(f, "volume"),
            Parameter::MA(i, j) => write!(f, "M_A[{i}][{j}]"),
            Parameter::DL(i) => write!(f, "D_l[{i}]"),
            Parameter::DQ(i) => write!(f, "D_q[{i}]"),
        }
    }
}

/// Reads the names [`Parameter`]'s `Display` writes (`m_s`, `Lambda[1]`, `I_s[0][2]`, `M_A[4][4]`,
/// `D_q[0]`, …); an index out of range or an unknown name is an error saying what is expected.
///
/// # Example
/// ```
/// use hauv_model::Parameter;
/// assert_eq!("M_A[4][2]".parse::<Parameter>(), Ok(Parameter::MA(4, 2)));
/// assert!("M_A[6][0]".parse::<Parameter>().is_err());
/// ```
impl std::str::FromStr for Parameter {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        let expected = || {
            format!(
                "expected m_s, m_p, volume, Lambda[i], r_b[i] (i < 3), I_s[i][j] (i, j < 3), M_A[i][j] (i, j < 6), D_l[i] or D_q[i] (i < 6), found `{s}`"
            )
        };
        let (name, rest) = s.split_once('[').map_or((s, ""), |(n, r)| (n, r));
        let mut idx = Vec::new();
        if !rest.is_empty() {
            for part in format!("[{rest}").split_inclusive(']') {
                let i = part
                    .strip_prefix('[')
                    .and_then(|p| p.strip_suffix(']'))
                    .and_then(|p| p.parse::<usize>().ok())
                    .ok_or_else(expected)?;
                idx.push(i);
            }
        }
        let p = match (name, idx.as_slice()) {
            ("m_s", []) => Parameter::MS,
            ("m_p", []) => Parameter::MP,
            ("volume", []) => Parameter::Volume,
            ("Lambda", [i]) => Parameter::Lambda(*i),
            ("r_b", [i]) => Parameter::RB(*i),
            ("I_s", [i, j]) => Parameter::IS(*i, *j),
            ("M_A", [i, j]) => Parameter::MA(*i, *j),
            ("D_l", [i]) => Parameter::DL(*i),
            ("D_q", [i]) => Parameter::DQ(*i),
            _ => return Err(expected()),
        };
        if p.is_valid() { Ok(p) } else { Err(expected()) }
    }
}

/// The physical parameters of a [`VehicleParams`] carried in the scalar `T`, so that each can
/// be seeded with a derivative direction.
///
/// # Example
/// ```
/// use hauv_model::{LiftedParams, Parameter, PhysicalParams, VehicleParams};
/// use num_dual::Dual64;
/// let p = VehicleParams::folaga();
/// let mut lp = LiftedParams::<Dual64>::lift(&p);
/// lp.seed(Parameter::DL(0), Dual64::new(p.d_l[0], 1.0));
/// assert_eq!(lp.d_l()[0].eps, 1.0); // ∂D_l[0]/∂D_l[0]
/// assert_eq!(lp.d_l()[1].eps, 0.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct LiftedParams<T: Scalar> {
    m_s: T,
    m_p: T,
    lambda: Vector3<T>,
    i_s: Matrix3<T>,
    r_b: Vector3<T>,
    g: T,
    rho_g: T,
    volume: T,
    m_a: Matrix6<T>,
    d_l: Vector6<T>,
    d_q: Vector6<T>,
}

impl<T: Scalar> LiftedParams<T> {
    /// The values of `p`, as constants of `T`.
    ///
    /// # Example
    /// ```
    /// use hauv_model::{LiftedParams, PhysicalParams, VehicleParams};
    /// let p = VehicleParams::folaga();
    /// let lp = LiftedParams::<f64>::lift(&p);
    /// assert_eq!(lp.m_a(), PhysicalParams::<f64>::m_a(&p));
    /// assert_eq!(lp.buoyancy(), p.rho * p.g * p.volume);
    /// ```
    pub fn lift(p: &VehicleParams) -> Self {
        LiftedParams {
            m_s: p.m_s(),
            m_p: PhysicalParams::<T>::m_p(p),
            lambda: p.lambda(),
            i_s: p.i_s(),
            r_b: p.r_b(),
            g: lift(p.g),
            rho_g: lift::<T>(p.rho) * lift(p.g),
            volume: lift(p.volume),
            m_a: p.m_a(),
            d_l: p.d_l(),
            d_q: p.d_q(),
        }
    }

    /// Replaces one parameter by `v` (both entries of a symmetric pair). An out-of-range
    /// index is ignored; check with [`Parameter::is_valid`].
    ///
    /// # Example
    /// ```
    /// use hauv_model::{LiftedParams, Parameter, PhysicalParams, VehicleParams};
    /// let mut lp = LiftedParams::<f64>::lift(&VehicleParams::folaga());
    /// lp.seed(Parameter::MA(0, 5), 0.2);
    /// assert_eq!((lp.m_a()[(0, 5)], lp.m_a()[(5, 0)]), (0.2, 0.2));
    /// lp.seed(Parameter::DL(9), 1.0); // out of range: ignored
    /// ```
    pub fn seed(&mut self, which: Parameter, v: T) {
        if !which.is_valid() {
            return;
        }
        match which {
            Parameter::MS => self.m_s = v,
            Parameter::MP => self.m_p = v,
            Parameter::Lambda(i) => self.lambda[i] = v,
            Parameter::IS(i, j) => {
                self.i_s[(i, j)] = v;
                self.i_s[(j, i)] = v;
            }
            Parameter::RB(i) => self.r_b[i] = v,
            Parameter::Volume => self.volume = v,
            Parameter::MA(i, j) => {
                self.m_a[(i, j)] = v;
                self.m_a[(j, i)] = v;
            }
            Parameter::DL(i) => self.d_l[i] = v,
            Parameter::DQ(i) => self.d_q[i] = v,
        }
    }
}

impl<T: Scalar> PhysicalParams<T> for LiftedParams<T> {
    fn m_s(&self) -> T {
        self.m_s
    }
    fn m_p(&self) -> T {
        self.m_p
    }
    fn lambda(&self) -> Vector3<T> {
        self.lambda
    }
    fn i_s(&self) -> Matrix3<T> {
        self.i_s
    }
    fn r_b(&self) -> Vector3<T> {
        self.r_b
    }
    fn g(&self) -> T {
        self.g
    }
    fn buoyancy(&self) -> T {
        self.rho_g * self.volume
    }
    fn m_a(&self) -> Matrix6<T> {
        self.m_a
    }
    fn d_l(&self) -> Vector6<T> {
        self.d_l
    }
    fn d_q(&self) -> Vector6<T> {
        self.d_q
    }
}
