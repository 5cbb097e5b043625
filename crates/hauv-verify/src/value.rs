//! Values of the derivation language: real matrices whose entries are truncated Taylor jets
//! (value and three time derivatives, `num_dual::Dual3_64`), each with a magnitude jet that
//! bounds the size of the terms that produced it (for the rounding tolerance).

use crate::error::{Pos, VerifyError};
use crate::matrix::{Entry, Mat};
use nalgebra::DMatrix;
use num_dual::{Dual3_64, DualNum};

/// One entry: the value at $t_0$ and its first three time derivatives.
pub type Jet = Dual3_64;

/// Shape of a value, rows × columns (scalars are 1×1, vectors n×1).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shape(pub usize, pub usize);

impl std::fmt::Display for Shape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Shape(1, 1) => write!(f, "scalar"),
            Shape(n, 1) => write!(f, "{n}-vector"),
            Shape(r, c) => write!(f, "{r}×{c} matrix"),
        }
    }
}

/// A matrix of jets, row-major, with the magnitude of its terms.
///
/// `mag` is a non-negative jet per entry bounding $\sum |\text{term}|$ of the expression tree
/// that computed the entry (sums add magnitudes, products multiply them by Leibniz' rule on
/// absolute values). Rounding error of the value is then at most a modest multiple of
/// $\epsilon_{mach} \cdot$ `mag`, whatever cancellation happened.
#[derive(Debug, Clone, PartialEq)]
pub struct Value {
    /// Rows.
    pub rows: usize,
    /// Columns.
    pub cols: usize,
    /// Entries, row-major.
    pub v: Vec<Jet>,
    /// Magnitudes, row-major.
    pub mag: Vec<Jet>,
}

/// Componentwise absolute value of a jet.
///
/// # Example
/// ```
/// use hauv_verify::value::{Jet, jabs};
/// assert_eq!(jabs(Jet::new(-2.0, 1.0, 0.0, 0.0)).re, 2.0);
/// ```
pub fn jabs(j: Jet) -> Jet {
    Jet::new(j.re.abs(), j.v1.abs(), j.v2.abs(), j.v3.abs())
}

/// The time derivative of a jet (the highest coefficient is lost: truncation).
///
/// # Example
/// ```
/// use hauv_verify::value::{Jet, jdot};
/// // x = 1 + 2t + 3t²/2…: ẋ(t₀) = 2, ẍ(t₀) = 3
/// let d = jdot(Jet::new(1.0, 2.0, 3.0, 4.0));
/// assert_eq!((d.re, d.v1), (2.0, 3.0));
/// ```
pub fn jdot(j: Jet) -> Jet {
    Jet::new(j.v1, j.v2, j.v3, f64::NAN)
}

impl Value {
    /// A value from entries; magnitudes are the entries' absolute values.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::value::{Jet, Value};
    /// let v = Value::from_jets(1, 2, vec![Jet::from_re(-1.0), Jet::from_re(2.0)]);
    /// assert_eq!((v.rows, v.cols, v.mag[0].re), (1, 2, 1.0));
    /// ```
    pub fn from_jets(rows: usize, cols: usize, v: Vec<Jet>) -> Self {
        let mag = v.iter().map(|j| jabs(*j)).collect();
        Value { rows, cols, v, mag }
    }
    /// A jet scalar with its magnitude.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::value::{Jet, Value};
    /// let v = Value::scalar_jet(Jet::from_re(3.0), Jet::from_re(5.0));
    /// assert_eq!((v.re(), v.mag[0].re), (vec![3.0], 5.0));
    /// ```
    pub fn scalar_jet(v: Jet, mag: Jet) -> Self {
        Value {
            rows: 1,
            cols: 1,
            v: vec![v],
            mag: vec![mag],
        }
    }
    /// Largest |entry| of the value part at $t_0$ (NaN if any entry is NaN).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::value::{Jet, Value};
    /// let v = Value::from_jets(2, 1, vec![Jet::from_re(-4.0), Jet::from_re(2.0)]);
    /// assert_eq!(v.max_abs(), 4.0);
    /// ```
    pub fn max_abs(&self) -> f64 {
        self.v.iter().fold(0.0, |acc: f64, j| {
            if j.re.is_nan() || acc.is_nan() {
                f64::NAN
            } else {
                acc.max(j.re.abs())
            }
        })
    }
    /// The value parts at $t_0$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::value::{Jet, Value};
    /// let v = Value::from_jets(2, 1, vec![Jet::new(1.0, 9.0, 0.0, 0.0), Jet::from_re(2.0)]);
    /// assert_eq!(v.re(), vec![1.0, 2.0]);
    /// ```
    pub fn re(&self) -> Vec<f64> {
        self.v.iter().map(|j| j.re).collect()
    }
}

/// Applies a smooth scalar function with derivative `df` to a jet, with magnitude
/// $|f(x)| + |f'(x)|\,\mathrm{mag}(x)$.
///
/// # Example
/// ```
/// use hauv_verify::value::{Jet, apply};
/// use num_dual::DualNum;
/// // sin at x = 0 with magnitude 1: value 0, magnitude |sin 0| + |cos 0|·1 = 1
/// let (v, m) = apply(Jet::from_re(0.0), Jet::from_re(1.0), |x| x.sin(), |x| x.cos());
/// assert_eq!((v.re, m.re), (0.0, 1.0));
/// ```
pub fn apply(x: Jet, mx: Jet, f: impl Fn(Jet) -> Jet, df: impl Fn(Jet) -> Jet) -> (Jet, Jet) {
    let y = f(x);
    (y, jabs(y) + jabs(df(x)) * mx)
}

/// The float entry: a jet and its magnitude jet.
impl Entry for (Jet, Jet) {
    type T = Jet;
    fn lift(t: Jet) -> Self {
        (t, jabs(t))
    }
    fn lower(self) -> Jet {
        self.0
    }
    fn constant(x: f64) -> Self {
        Self::lift(Jet::from_re(x))
    }
    fn pi() -> Self {
        Self::constant(std::f64::consts::PI)
    }
    fn add(self, o: Self) -> Self {
        (self.0 + o.0, self.1 + o.1)
    }
    fn sub(self, o: Self) -> Self {
        (self.0 - o.0, self.1 + o.1)
    }
    fn mul(self, o: Self) -> Self {
        (self.0 * o.0, self.1 * o.1)
    }
    fn div(self, (s, ms): Self) -> Self {
        let q = self.0 / s;
        (q, self.1 / jabs(s) + jabs(q) * ms / jabs(s))
    }
    fn neg(self) -> Self {
        (-self.0, self.1)
    }
    fn ddt(self) -> Self {
        (jdot(self.0), jdot(self.1))
    }
    fn apply(self, f: impl Fn(Jet) -> Jet, df: impl Fn(Jet) -> Jet) -> Self {
        apply(self.0, self.1, f, df)
    }
    fn abs(self) -> Self {
        (if self.0.re < 0.0 { -self.0 } else { self.0 }, self.1)
    }
    fn powf(self, n: f64) -> Self {
        apply(self.0, self.1, |x| x.powf(n), |x| x.powf(n - 1.0) * n)
    }
    fn sqrt_norm(self) -> Self {
        (self.0.sqrt(), self.1.sqrt())
    }
    fn as_f64(self) -> Option<f64> {
        Some(self.0.re)
    }
}

impl Mat for Value {
    type E = (Jet, Jet);
    fn rows(&self) -> usize {
        self.rows
    }
    fn cols(&self) -> usize {
        self.cols
    }
    fn get(&self, i: usize) -> (Jet, Jet) {
        (self.v[i], self.mag[i])
    }
    fn from_fn(rows: usize, cols: usize, f: impl FnMut(usize) -> (Jet, Jet)) -> Self {
        let (v, mag) = (0..rows * cols).map(f).unzip();
        Value { rows, cols, v, mag }
    }
    /// LU inverse of the jets; magnitude $|A^{-1}|\,\mathrm{mag}(A)\,|A^{-1}| + |A^{-1}|$.
    fn inverse(&self, pos: &Pos) -> Result<Self, VerifyError> {
        let inv = DMatrix::from_row_slice(self.rows, self.cols, &self.v)
            .try_inverse()
            .ok_or_else(|| VerifyError::invalid(pos, "inv of a singular matrix"))?;
        let n = self.rows;
        let out = Value::from_fn(n, n, |i| Entry::lift(inv[(i / n, i % n)]));
        let abs_inv = out.map(|(x, _)| (jabs(x), jabs(x)));
        let ma = Value {
            rows: n,
            cols: n,
            v: self.mag.clone(),
            mag: self.mag.clone(),
        };
        let prod = abs_inv.matmul(&ma).matmul(&abs_inv);
        Ok(Value {
            mag: prod.v.iter().zip(&out.mag).map(|(p, s)| *p + *s).collect(),
            ..out
        })
    }
    fn as_float(&self) -> Option<&Value> {
        Some(self)
    }
    fn from_float(v: Value) -> Option<Self> {
        Some(v)
    }
    fn status(_: &Pos) -> Result<(), VerifyError> {
        Ok(())
    }
}
