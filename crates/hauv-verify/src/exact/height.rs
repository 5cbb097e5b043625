//! [`Height`]: how large the integers behind a value can be — the second half of what makes a
//! zero in $\mathrm{GF}(p)$ a zero over $\mathbb Q$.
//!
//! Schwartz–Zippel bounds the chance that a **non-zero polynomial over the field** vanishes
//! at a random point. A claim is a statement over $\mathbb Q$: its difference is $N/D$ with
//! $N$ a polynomial with integer coefficients (the claim's constants cleared into it). If
//! every coefficient of $N$ is a multiple of $p$, $N$ is zero in the field although it is
//! not zero — the constants *alias*: $2^{61} - 1 \equiv 0$, so `pow(2, 61) = 1` would pass
//! every point. A non-zero integer $c$ with $|c| < p$ is not a multiple of $p$; since every
//! coefficient is at most the 1-norm $\|N\|_1$, a certificate needs $\|N\|_1 < p$.
//!
//! A [`Height`] bounds $\log_2\|N\|_1$ and $\log_2\|D\|_1$ for the representation the
//! evaluation builds, by the same rules as the degree: $\|PQ\|_1 \le \|P\|_1\|Q\|_1$ and
//! $\|P + Q\|_1 \le \|P\|_1 + \|Q\|_1$, so a sum $N_1D_2 + N_2D_1$ gets
//! $\log_2(2^{n_1+d_2} + 2^{n_2+d_1})$, a product $n_1 + n_2$, a quotient swaps, and the time
//! derivative $(N'D - ND')/D^2$ adds $\log_2(\deg N + \deg D)$ (a derivative multiplies each
//! coefficient by at most its degree). A sampled variable is $x$ (coefficient 1); a constant
//! is the fraction it is: a decimal $D\cdot 10^k$, a double $m\cdot 2^e$. A field element of
//! unknown origin has no known height ([`Height::UNKNOWN`]) and can never be certified.
//!
//! Heights are fixed-point ($2^{-16}$ bit), rounded up at every step, and saturate.

/// Units of a bit.
const UNIT: f64 = 65536.0;

/// Upper bounds on $\log_2\|N\|_1$ and $\log_2\|D\|_1$, in $2^{-16}$ bit.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Height {
    /// Numerator.
    pub num: u64,
    /// Denominator.
    pub den: u64,
}

/// Rounds a non-negative number of bits up to units (saturating; negative is 0).
fn units(bits: f64) -> u64 {
    if bits.is_nan() {
        return u64::MAX;
    }
    // one unit more than the ceiling covers the rounding of the f64 logarithm (its relative
    // error is below 2^-50 on values below 2^12 bits)
    let u = (bits.max(0.0) * UNIT).ceil() + 1.0;
    if u >= u64::MAX as f64 {
        u64::MAX
    } else {
        u as u64
    }
}

/// $\log_2(2^a + 2^b)$ in units, rounded up.
fn log_sum(a: u64, b: u64) -> u64 {
    let (hi, lo) = (a.max(b), a.min(b));
    if hi == u64::MAX {
        return u64::MAX;
    }
    let gap = (hi - lo) as f64 / UNIT;
    // log2(1 + 2^-gap) ≤ 1; at least one unit for the rounding
    hi.saturating_add(units((-gap).exp2().ln_1p() / std::f64::consts::LN_2))
}

fn bits(u: u64) -> f64 {
    if u == u64::MAX {
        f64::INFINITY
    } else {
        u as f64 / UNIT
    }
}

impl Height {
    /// A sampled variable, or an integer of magnitude at most 1: $\|N\|_1, \|D\|_1 \le 1$.
    pub const ZERO: Height = Height { num: 0, den: 0 };
    /// No known bound: a value built from it is never certified.
    pub const UNKNOWN: Height = Height {
        num: u64::MAX,
        den: u64::MAX,
    };

    /// From bit counts (rounded up).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::height::Height;
    /// let h = Height::from_bits(3.0, 0.0);
    /// assert!(h.num_bits() >= 3.0 && h.num_bits() < 3.001);
    /// ```
    pub fn from_bits(num: f64, den: f64) -> Height {
        Height {
            num: units(num),
            den: units(den),
        }
    }
    /// The integer $n$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::height::Height;
    /// assert!(Height::integer(1 << 61).num_bits() >= 61.0);
    /// ```
    pub fn integer(n: u128) -> Height {
        Height::from_bits((n.max(1) as f64).log2(), 0.0)
    }
    /// The decimal $D\cdot 10^{k}$ as the fraction $D\cdot 10^k / 1$ or $D / 10^{-k}$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::height::Height;
    /// let tenth = Height::decimal(1, -1);
    /// assert!(tenth.num_bits() < 0.01 && tenth.den_bits() >= 10f64.log2());
    /// ```
    pub fn decimal(digits: u128, exp10: i64) -> Height {
        let d = (digits.max(1) as f64).log2();
        let t = exp10.unsigned_abs() as f64 * std::f64::consts::LOG2_10;
        if exp10 >= 0 {
            Height::from_bits(d + t, 0.0)
        } else {
            Height::from_bits(d, t)
        }
    }
    /// A finite double $m\cdot 2^{e}$ ($m$ odd) as $m\cdot 2^e/1$ or $m/2^{-e}$; a
    /// non-finite one has no height.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::height::Height;
    /// assert_eq!(Height::of_f64(0.5), Height::from_bits(0.0, 1.0));
    /// assert!(Height::of_f64(2f64.powi(61)).num_bits() >= 61.0);
    /// ```
    pub fn of_f64(x: f64) -> Height {
        if !x.is_finite() {
            return Height::UNKNOWN;
        }
        if x == 0.0 {
            return Height::ZERO;
        }
        let (m, e) = super::field::dyadic(x);
        let tz = m.trailing_zeros() as i64;
        let (m, e) = (m >> tz, e + tz);
        let mb = (m as f64).log2();
        if e >= 0 {
            Height::from_bits(mb + e as f64, 0.0)
        } else {
            Height::from_bits(mb, -e as f64)
        }
    }
    /// Bits of the numerator bound; infinite once saturated (no bound known).
    pub fn num_bits(self) -> f64 {
        bits(self.num)
    }
    /// Bits of the denominator bound; infinite once saturated.
    pub fn den_bits(self) -> f64 {
        bits(self.den)
    }
    /// $N_1/D_1 \pm N_2/D_2 = (N_1D_2 \pm N_2D_1)/(D_1D_2)$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::height::Height;
    /// let one = Height::ZERO;
    /// let two = one.sum(one); // 1 + 1: at most 2
    /// assert!(two.num_bits() >= 1.0 && two.num_bits() < 1.001);
    /// ```
    pub fn sum(self, o: Height) -> Height {
        Height {
            num: log_sum(
                self.num.saturating_add(o.den),
                o.num.saturating_add(self.den),
            ),
            den: self.den.saturating_add(o.den),
        }
    }
    /// $N_1N_2/(D_1D_2)$.
    pub fn product(self, o: Height) -> Height {
        Height {
            num: self.num.saturating_add(o.num),
            den: self.den.saturating_add(o.den),
        }
    }
    /// $N_1D_2/(D_1N_2)$.
    pub fn quotient(self, o: Height) -> Height {
        Height {
            num: self.num.saturating_add(o.den),
            den: self.den.saturating_add(o.num),
        }
    }
    /// $(N'D - ND')/D^2$ for $\deg N + \deg D \le$ `degree`: each coefficient of a
    /// derivative is at most its degree times the coefficient it comes from.
    pub fn ddt(self, degree: u64) -> Height {
        let scale = units((degree.max(1) as f64).log2());
        Height {
            num: self.num.saturating_add(self.den).saturating_add(scale),
            den: self.den.saturating_mul(2),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ‖·‖₁ of an explicit integer polynomial in one variable.
    fn norm(c: &[i128]) -> f64 {
        c.iter().map(|x| x.unsigned_abs() as f64).sum()
    }
    fn mul(a: &[i128], b: &[i128]) -> Vec<i128> {
        let mut r = vec![0; a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                r[i + j] += x * y;
            }
        }
        r
    }
    fn add(a: &[i128], b: &[i128]) -> Vec<i128> {
        (0..a.len().max(b.len()))
            .map(|i| a.get(i).unwrap_or(&0) + b.get(i).unwrap_or(&0))
            .collect()
    }

    #[test]
    fn heights_bound_the_norms_of_explicit_polynomials() {
        // (3x + 5)/(7) + (2x² − 1)/(4x + 3), and its product with itself: the bound is at
        // least log2 of the true 1-norm of the numerator and the denominator
        let (n1, d1) = (vec![5i128, 3], vec![7i128]);
        let (n2, d2) = (vec![-1i128, 0, 2], vec![3i128, 4]);
        let h = |n: &[i128], d: &[i128]| Height::from_bits(norm(n).log2(), norm(d).log2());
        let (h1, h2) = (h(&n1, &d1), h(&n2, &d2));
        let sn = add(&mul(&n1, &d2), &mul(&n2, &d1));
        let sd = mul(&d1, &d2);
        let s = h1.sum(h2);
        assert!(s.num_bits() >= norm(&sn).log2() && s.den_bits() >= norm(&sd).log2());
        // the rule itself: ‖N1‖‖D2‖ + ‖N2‖‖D1‖ = 8·7 + 3·7 = 77 (the true norm is 63: like
        // terms combine), to the rounding
        assert!((s.num_bits() - 77f64.log2()).abs() < 1e-3);
        let p = s.product(s);
        assert!(p.num_bits() >= norm(&mul(&sn, &sn)).log2());
        let q = h1.quotient(h2);
        assert!(q.num_bits() >= norm(&mul(&n1, &d2)).log2());
        assert!(q.den_bits() >= norm(&mul(&d1, &n2)).log2());
        // d/dx of (2x² − 1)/(4x + 3): (4x(4x + 3) − 4(2x² − 1))/(4x + 3)²
        let dn = add(&mul(&[0, 4], &d2), &mul(&[-4], &n2));
        let dd = mul(&d2, &d2);
        let dh = h2.ddt(3);
        assert!(dh.num_bits() >= norm(&dn).log2() && dh.den_bits() >= norm(&dd).log2());
    }

    #[test]
    fn constants_have_the_height_of_their_fraction() {
        assert!(Height::of_f64(1.0).num_bits() < 1e-3 && Height::of_f64(-1.0).den_bits() < 1e-3);
        assert!(Height::of_f64(3.0).num_bits() >= 3f64.log2());
        // 0.1 as a double is 3602879701896397/2^55
        let h = Height::of_f64(0.1);
        assert!(h.den_bits() >= 55.0 && h.den_bits() < 55.001);
        assert!(h.num_bits() >= 3602879701896397f64.log2());
        assert_eq!(Height::of_f64(f64::NAN), Height::UNKNOWN);
        assert!(Height::of_f64(-5e-324).den_bits() >= 1074.0);
        assert!(Height::decimal(25, 2).num_bits() >= 2500f64.log2());
        // saturation, not overflow
        let big = Height::UNKNOWN
            .sum(Height::ZERO)
            .product(Height::UNKNOWN)
            .ddt(u64::MAX);
        assert_eq!(big.num, u64::MAX);
        assert_eq!(big.num_bits(), f64::INFINITY); // saturated means unknown, not 2^48
        let mut h = Height::of_f64(3.0);
        for _ in 0..62 {
            h = h.product(h);
        }
        assert_eq!(h.num_bits(), f64::INFINITY);
    }

    #[test]
    fn bounds_are_rounded_up_and_saturate() {
        // never below the number of bits, at any exact power of two
        for k in [0u32, 1, 3, 10, 52, 61, 100] {
            let h = Height::integer(1u128 << k.min(127));
            assert!(
                h.num_bits() >= k as f64 && h.num_bits() < k as f64 + 1e-3,
                "{k}"
            );
            let f = Height::from_bits(k as f64, k as f64);
            assert!(f.num_bits() >= k as f64 && f.den_bits() >= k as f64, "{k}");
        }
        assert_eq!(Height::from_bits(1e30, 0.0).num, u64::MAX);
        assert_eq!(Height::from_bits(f64::NAN, 0.0).num, u64::MAX);
        assert_eq!(Height::from_bits(-5.0, 0.0), Height::from_bits(0.0, 0.0));
        // one unit above the ceiling
        assert_eq!(Height::from_bits(1.0, 0.0).num, 65536 + 1);
        // a sum's bound with one side saturated is saturated
        assert_eq!(Height::UNKNOWN.sum(Height::ZERO).num, u64::MAX);
        assert_eq!(Height::ZERO.sum(Height::UNKNOWN).num, u64::MAX);
        // the decimal 10^k as 10^k / 1, and 10^-k as 1 / 10^k
        let d = Height::decimal(1, 3);
        assert!(d.num_bits() >= 1000f64.log2() && d.den_bits() < 1e-3);
        let d = Height::decimal(7, -3);
        assert!(d.num_bits() >= 7f64.log2() && d.num_bits() < 7f64.log2() + 1e-3);
        assert!(d.den_bits() >= 1000f64.log2() && d.den_bits() < 1000f64.log2() + 1e-3);
        // a double with trailing zero bits: 6.0 = 3·2 as 6/1, 0.75 = 3/4
        let h = Height::of_f64(6.0);
        assert!(h.num_bits() >= 6f64.log2() && h.num_bits() < 6f64.log2() + 1e-3);
        let h = Height::of_f64(0.75);
        assert!(h.num_bits() < 3f64.log2() + 1e-3 && (h.den_bits() - 2.0).abs() < 1e-3);
        // the derivative's degree factor: a constant (degree 0) scales by 1, degree 4 by 4
        let x = Height::from_bits(3.0, 1.0);
        assert!((x.ddt(0).num_bits() - 4.0).abs() < 1e-3);
        assert!(
            (x.ddt(4).num_bits() - 6.0).abs() < 1e-3 && (x.ddt(4).den_bits() - 2.0).abs() < 1e-3
        );
        // a quotient swaps: (N1/D1)/(N2/D2) = N1 D2 / (D1 N2)
        let q = Height::from_bits(1.0, 2.0).quotient(Height::from_bits(3.0, 5.0));
        assert!((q.num_bits() - 6.0).abs() < 1e-3 && (q.den_bits() - 5.0).abs() < 1e-3);
    }
}
