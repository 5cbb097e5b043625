//! Values of the derivation language: real matrices whose entries are truncated Taylor jets
//! (value and three time derivatives, `num_dual::Dual3_64`), each with a magnitude jet that
//! bounds the size of the terms that produced it (for the rounding tolerance).

use num_dual::Dual3_64;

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
pub fn jabs(j: Jet) -> Jet {
    Jet::new(j.re.abs(), j.v1.abs(), j.v2.abs(), j.v3.abs())
}

/// The time derivative of a jet (the highest coefficient is lost: truncation).
pub fn jdot(j: Jet) -> Jet {
    Jet::new(j.v1, j.v2, j.v3, f64::NAN)
}

impl Value {
    /// Shape.
    pub fn shape(&self) -> Shape {
        Shape(self.rows, self.cols)
    }
    /// A value from entries; magnitudes are the entries' absolute values.
    pub fn from_jets(rows: usize, cols: usize, v: Vec<Jet>) -> Self {
        let mag = v.iter().map(|j| jabs(*j)).collect();
        Value { rows, cols, v, mag }
    }
    /// A constant scalar.
    pub fn scalar(x: f64) -> Self {
        Value::from_jets(1, 1, vec![Jet::from_re(x)])
    }
    /// A jet scalar with its magnitude.
    pub fn scalar_jet(v: Jet, mag: Jet) -> Self {
        Value {
            rows: 1,
            cols: 1,
            v: vec![v],
            mag: vec![mag],
        }
    }
    /// Zero matrix.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        Value::from_jets(rows, cols, vec![Jet::from_re(0.0); rows * cols])
    }
    /// Identity.
    pub fn identity(n: usize) -> Self {
        let mut z = Value::zeros(n, n);
        for i in 0..n {
            z.v[i * n + i] = Jet::from_re(1.0);
            z.mag[i * n + i] = Jet::from_re(1.0);
        }
        z
    }
    /// Is it 1×1?
    pub fn is_scalar(&self) -> bool {
        self.rows == 1 && self.cols == 1
    }
    /// Entry (r, c).
    pub fn at(&self, r: usize, c: usize) -> Jet {
        self.v[r * self.cols + c]
    }
    /// Applies `f` to value and magnitude entrywise.
    pub fn map(&self, f: impl Fn(Jet, Jet) -> (Jet, Jet)) -> Value {
        let (v, mag) = self.v.iter().zip(&self.mag).map(|(a, m)| f(*a, *m)).unzip();
        Value {
            rows: self.rows,
            cols: self.cols,
            v,
            mag,
        }
    }
    /// Entrywise combination of two same-shape values.
    pub fn zip(&self, o: &Value, f: impl Fn(Jet, Jet, Jet, Jet) -> (Jet, Jet)) -> Value {
        let (v, mag) = (0..self.v.len())
            .map(|i| f(self.v[i], self.mag[i], o.v[i], o.mag[i]))
            .unzip();
        Value {
            rows: self.rows,
            cols: self.cols,
            v,
            mag,
        }
    }
    /// Sum (shapes must agree; checked by the caller).
    pub fn add(&self, o: &Value) -> Value {
        self.zip(o, |a, ma, b, mb| (a + b, ma + mb))
    }
    /// Difference.
    pub fn sub(&self, o: &Value) -> Value {
        self.zip(o, |a, ma, b, mb| (a - b, ma + mb))
    }
    /// Negation.
    pub fn neg(&self) -> Value {
        self.map(|a, m| (-a, m))
    }
    /// Scalar times matrix.
    pub fn scale(&self, s: Jet, ms: Jet) -> Value {
        self.map(|a, m| (a * s, m * ms))
    }
    /// Matrix product (inner dimensions checked by the caller).
    pub fn matmul(&self, o: &Value) -> Value {
        let (n, k, p) = (self.rows, self.cols, o.cols);
        let mut v = vec![Jet::from_re(0.0); n * p];
        let mut mag = vec![Jet::from_re(0.0); n * p];
        for i in 0..n {
            for j in 0..p {
                let mut s = Jet::from_re(0.0);
                let mut m = Jet::from_re(0.0);
                for l in 0..k {
                    s += self.v[i * k + l] * o.v[l * p + j];
                    m += self.mag[i * k + l] * o.mag[l * p + j];
                }
                v[i * p + j] = s;
                mag[i * p + j] = m;
            }
        }
        Value {
            rows: n,
            cols: p,
            v,
            mag,
        }
    }
    /// Transpose.
    pub fn transpose(&self) -> Value {
        let mut out = Value::zeros(self.cols, self.rows);
        for r in 0..self.rows {
            for c in 0..self.cols {
                out.v[c * self.rows + r] = self.v[r * self.cols + c];
                out.mag[c * self.rows + r] = self.mag[r * self.cols + c];
            }
        }
        out
    }
    /// Cross product of two 3-vectors.
    pub fn cross(&self, o: &Value) -> Value {
        let (a, b, ma, mb) = (&self.v, &o.v, &self.mag, &o.mag);
        let idx = [(1, 2), (2, 0), (0, 1)];
        let (v, mag) = idx
            .iter()
            .map(|&(j, k)| (a[j] * b[k] - a[k] * b[j], ma[j] * mb[k] + ma[k] * mb[j]))
            .unzip();
        Value {
            rows: 3,
            cols: 1,
            v,
            mag,
        }
    }
    /// Time derivative of every entry (value and magnitude jets shifted).
    pub fn ddt(&self) -> Value {
        self.map(|a, m| (jdot(a), jdot(m)))
    }
    /// Largest |entry| of the value part at $t_0$ (NaN if any entry is NaN).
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
    pub fn re(&self) -> Vec<f64> {
        self.v.iter().map(|j| j.re).collect()
    }
}

/// Applies a smooth scalar function with derivative `df` to a jet, with magnitude
/// $|f(x)| + |f'(x)|\,\mathrm{mag}(x)$.
pub fn apply(x: Jet, mx: Jet, f: impl Fn(Jet) -> Jet, df: impl Fn(Jet) -> Jet) -> (Jet, Jet) {
    let y = f(x);
    (y, jabs(y) + jabs(df(x)) * mx)
}
