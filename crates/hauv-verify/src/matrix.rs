//! What the evaluator needs of a value, so that one evaluator and one set of builtins serve
//! both paths: the float path ([`crate::value::Value`]: jets of `f64` with magnitudes) and
//! exact mode ([`crate::exact::FMat`]: series over $\mathrm{GF}(p)$).
//!
//! An [`Entry`] is one matrix entry with its arithmetic; the float entry's arithmetic also
//! propagates the magnitude used for the rounding tolerance. A [`Mat`] is a row-major matrix
//! of entries; the structural operations (products, transposes, blocks, cross products, …) are
//! written once here.

use crate::error::{Pos, VerifyError};
use crate::value::{Shape, Value};
use nalgebra::SMatrix;

/// One entry of a value.
pub trait Entry: Copy + std::fmt::Debug {
    /// The scalar `hauv-model` runs on for this path.
    type T: hauv_model::Scalar;
    /// A model result as an entry.
    fn lift(t: Self::T) -> Self;
    /// The entry as the model's scalar.
    fn lower(self) -> Self::T;
    /// A literal.
    fn constant(x: f64) -> Self;
    /// A decimal literal whose double `x` is not the number written, `d`: the float path
    /// takes the double, exact mode the number.
    fn decimal(x: f64, _d: crate::ast::Decimal) -> Self {
        Self::constant(x)
    }
    /// $\pi$ (exact mode has no such element).
    fn pi() -> Self;
    /// Sum.
    fn add(self, o: Self) -> Self;
    /// Difference.
    fn sub(self, o: Self) -> Self;
    /// Product.
    fn mul(self, o: Self) -> Self;
    /// Quotient.
    fn div(self, o: Self) -> Self;
    /// Negation.
    fn neg(self) -> Self;
    /// Time derivative.
    fn ddt(self) -> Self;
    /// A smooth function `f` with derivative `df` (the float path uses `df` for the magnitude).
    fn apply(self, f: impl Fn(Self::T) -> Self::T, df: impl Fn(Self::T) -> Self::T) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Power with a constant exponent.
    fn powf(self, n: f64) -> Self;
    /// The square root that ends a norm (float: of value and magnitude).
    fn sqrt_norm(self) -> Self;
    /// The value as an `f64` when it is one: for indices, dimensions, exponents and flags.
    fn as_f64(self) -> Option<f64>;
}

/// A matrix of entries, row-major.
pub trait Mat: Clone + Sized {
    /// Its entries.
    type E: Entry;
    /// Rows.
    fn rows(&self) -> usize;
    /// Columns.
    fn cols(&self) -> usize;
    /// Entry `i` in row-major order.
    fn get(&self, i: usize) -> Self::E;
    /// A matrix from its entries in row-major order.
    fn from_fn(rows: usize, cols: usize, f: impl FnMut(usize) -> Self::E) -> Self;
    /// Matrix inverse (each path has its own elimination).
    fn inverse(&self, pos: &Pos) -> Result<Self, VerifyError>;
    /// The float value, for the builtins that exist only there (`min_eig`, `maxentry`, …).
    fn as_float(&self) -> Option<&Value>;
    /// A float result as a value of this path (`None` in exact mode).
    fn from_float(v: Value) -> Option<Self>;
    /// Checks the path's state after an operation (exact mode: non-rational operation,
    /// division by zero); the float path has none.
    fn status(pos: &Pos) -> Result<(), VerifyError>;

    /// Shape.
    fn shape(&self) -> Shape {
        Shape(self.rows(), self.cols())
    }
    /// Is it 1×1?
    fn is_scalar(&self) -> bool {
        self.rows() == 1 && self.cols() == 1
    }
    /// Entry (r, c), 0-based.
    fn at(&self, r: usize, c: usize) -> Self::E {
        self.get(r * self.cols() + c)
    }
    /// A constant scalar.
    fn scalar(x: f64) -> Self {
        Self::from_fn(1, 1, |_| Self::E::constant(x))
    }
    /// Zero matrix.
    fn zeros(rows: usize, cols: usize) -> Self {
        Self::from_fn(rows, cols, |_| Self::E::constant(0.0))
    }
    /// Identity.
    fn identity(n: usize) -> Self {
        Self::from_fn(n, n, |i| {
            Self::E::constant(if i % (n + 1) == 0 { 1.0 } else { 0.0 })
        })
    }
    /// Entrywise map.
    fn map(&self, mut f: impl FnMut(Self::E) -> Self::E) -> Self {
        Self::from_fn(self.rows(), self.cols(), |i| f(self.get(i)))
    }
    /// Entrywise combination of two same-shape values.
    fn zip(&self, o: &Self, f: impl Fn(Self::E, Self::E) -> Self::E) -> Self {
        Self::from_fn(self.rows(), self.cols(), |i| f(self.get(i), o.get(i)))
    }
    /// Sum (shapes checked by the caller).
    fn add(&self, o: &Self) -> Self {
        self.zip(o, Entry::add)
    }
    /// Difference.
    fn sub(&self, o: &Self) -> Self {
        self.zip(o, Entry::sub)
    }
    /// Negation.
    fn neg(&self) -> Self {
        self.map(Entry::neg)
    }
    /// Scalar times matrix.
    fn scale(&self, s: Self::E) -> Self {
        self.map(|a| a.mul(s))
    }
    /// Matrix product (inner dimensions checked by the caller).
    fn matmul(&self, o: &Self) -> Self {
        let (k, p) = (self.cols(), o.cols());
        Self::from_fn(self.rows(), p, |ij| {
            let (i, j) = (ij / p, ij % p);
            (1..k).fold(self.get(i * k).mul(o.get(j)), |s, l| {
                s.add(self.get(i * k + l).mul(o.get(l * p + j)))
            })
        })
    }
    /// Transpose.
    fn transpose(&self) -> Self {
        let (r, c) = (self.rows(), self.cols());
        Self::from_fn(c, r, |i| self.get((i % r) * c + i / r))
    }
    /// Cross product of two 3-vectors.
    fn cross(&self, o: &Self) -> Self {
        let idx = [(1, 2), (2, 0), (0, 1)];
        Self::from_fn(3, 1, |i| {
            let (j, k) = idx[i];
            self.get(j).mul(o.get(k)).sub(self.get(k).mul(o.get(j)))
        })
    }
    /// Time derivative of every entry.
    fn ddt(&self) -> Self {
        self.map(Entry::ddt)
    }
    /// The model's scalars, row-major.
    fn lowered(&self) -> Vec<<Self::E as Entry>::T> {
        (0..self.rows() * self.cols())
            .map(|i| self.get(i).lower())
            .collect()
    }
    /// A model matrix as a value.
    fn from_model<const R: usize, const C: usize>(
        m: &SMatrix<<Self::E as Entry>::T, R, C>,
    ) -> Self {
        Self::from_fn(R, C, |i| Self::E::lift(m[(i / C, i % C)]))
    }
}
