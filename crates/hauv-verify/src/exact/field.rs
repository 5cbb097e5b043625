//! The prime field $\mathrm{GF}(p)$, $p = 2^{61} - 1$ (a Mersenne prime): machine arithmetic,
//! no bignums. Every `f64` is a dyadic rational $m\,2^e$ and maps exactly into the field
//! ($2^{61} \equiv 1$, so $2^e = 2^{e \bmod 61}$).

/// The modulus $p = 2^{61} - 1$. $p \equiv 3 \pmod 4$, so $-1$ is not a square and
/// $1 + t^2 \ne 0$ for every $t$: the rational parametrisation of the circle never divides by
/// zero.
pub const P: u64 = (1 << 61) - 1;

/// An element of $\mathrm{GF}(p)$, kept reduced in $[0, p)$.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Fp(u64);

impl Fp {
    /// Zero.
    pub const ZERO: Fp = Fp(0);
    /// One.
    pub const ONE: Fp = Fp(1);

    /// The residue of `x`.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert_eq!(Fp::new(P + 5).raw(), 5);
    /// ```
    pub fn new(x: u64) -> Fp {
        Fp(reduce(x as u128))
    }
    /// The representative in $[0, p)$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert_eq!((Fp::new(3) - Fp::new(5)).raw(), P - 2); // −2 mod p
    /// ```
    pub fn raw(self) -> u64 {
        self.0
    }
    /// Is it zero?
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert!(Fp::new(P).is_zero() && !Fp::ONE.is_zero());
    /// ```
    pub fn is_zero(self) -> bool {
        self.0 == 0
    }
    /// $2^e$ for any integer exponent.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert_eq!(Fp::pow2(-1) * Fp::new(2), Fp::ONE); // 2⁻¹ exists: 2⁶¹ ≡ 1
    /// ```
    pub fn pow2(e: i64) -> Fp {
        Fp(1 << e.rem_euclid(61))
    }
    /// The exact image of a finite `f64` ($m\,2^e$ with integer $m$); `None` for NaN or ±inf.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert_eq!(Fp::from_f64(0.75).unwrap() * Fp::new(4), Fp::new(3)); // 3/4 exactly
    /// assert_eq!(Fp::from_f64(-2.0), Some(-Fp::new(2)));
    /// assert_eq!(Fp::from_f64(f64::NAN), None);
    /// ```
    pub fn from_f64(x: f64) -> Option<Fp> {
        if !x.is_finite() {
            return None;
        }
        if x == 0.0 {
            return Some(Fp::ZERO);
        }
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i64;
        let frac = bits & ((1 << 52) - 1);
        // normal: (2^52 + frac) 2^(exp − 1075); subnormal: frac 2^(−1074)
        let (m, e) = if exp == 0 {
            (frac, -1074)
        } else {
            (frac | (1 << 52), exp - 1075)
        };
        let v = Fp::new(m) * Fp::pow2(e);
        Some(if x < 0.0 { -v } else { v })
    }
    /// The exact image of the decimal $D\cdot 10^{k}$ (the number a literal such as `0.1`
    /// denotes, not its double).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::Fp;
    /// let tenth = Fp::from_decimal(1, -1);
    /// assert_eq!(tenth * Fp::new(10), Fp::ONE); // 1/10 exactly, unlike Fp::from_f64(0.1)
    /// assert_ne!(Some(tenth), Fp::from_f64(0.1));
    /// assert_eq!(Fp::from_decimal(25, 2), Fp::new(2500));
    /// ```
    pub fn from_decimal(digits: u128, exp10: i64) -> Fp {
        // any u128 folds below 2p in reduce's two folds: 2^67 + 2^61, then 2^61 + 65
        let d = Fp(reduce(digits));
        let ten = Fp::new(10).pow(exp10.unsigned_abs());
        if exp10 >= 0 {
            d * ten
        } else {
            d * ten.inv().expect("10^k ≠ 0 in GF(p)")
        }
    }
    /// $x^n$ by squaring.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// assert_eq!(Fp::new(3).pow(P - 1), Fp::ONE); // Fermat
    /// ```
    pub fn pow(self, mut n: u64) -> Fp {
        let (mut base, mut acc) = (self, Fp::ONE);
        while n > 0 {
            if n & 1 == 1 {
                acc = acc * base;
            }
            base = base * base;
            n >>= 1;
        }
        acc
    }
    /// The inverse ($x^{p-2}$, Fermat), `None` for zero.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, P};
    /// let x = Fp::new(123_456_789);
    /// assert_eq!(x * x.inv().unwrap(), Fp::ONE);
    /// assert_eq!(Fp::ZERO.inv(), None);
    /// ```
    pub fn inv(self) -> Option<Fp> {
        (!self.is_zero()).then(|| self.pow(P - 2))
    }
}

fn reduce(x: u128) -> u64 {
    // x = hi·2^61 + lo ≡ hi + lo (mod p); twice brings any product of two residues below 2p
    let fold = |x: u128| (x & P as u128) + (x >> 61);
    let y = fold(fold(x)) as u64;
    if y >= P { y - P } else { y }
}

impl std::ops::Add for Fp {
    type Output = Fp;
    fn add(self, o: Fp) -> Fp {
        let s = self.0 + o.0;
        Fp(if s >= P { s - P } else { s })
    }
}
impl std::ops::Sub for Fp {
    type Output = Fp;
    fn sub(self, o: Fp) -> Fp {
        Fp(if self.0 >= o.0 {
            self.0 - o.0
        } else {
            self.0 + P - o.0
        })
    }
}
impl std::ops::Mul for Fp {
    type Output = Fp;
    fn mul(self, o: Fp) -> Fp {
        Fp(reduce(self.0 as u128 * o.0 as u128))
    }
}
impl std::ops::Neg for Fp {
    type Output = Fp;
    fn neg(self) -> Fp {
        Fp(if self.0 == 0 { 0 } else { P - self.0 })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_matches_u128_reference() {
        let xs = [
            0u64,
            1,
            2,
            P - 1,
            P - 2,
            1 << 60,
            123_456_789_012_345,
            P / 3,
        ];
        for &a in &xs {
            for &b in &xs {
                let (fa, fb) = (Fp::new(a), Fp::new(b));
                let r = |x: u128| (x % P as u128) as u64;
                assert_eq!((fa * fb).raw(), r(a as u128 * b as u128));
                assert_eq!((fa + fb).raw(), r(a as u128 + b as u128));
                assert_eq!((fa - fb).raw(), r(a as u128 + P as u128 - b as u128));
            }
            if a % P != 0 {
                assert_eq!(Fp::new(a) * Fp::new(a).inv().unwrap(), Fp::ONE);
            }
        }
        assert_eq!(Fp::ZERO.inv(), None);
    }

    #[test]
    fn floats_map_to_their_exact_dyadic_value() {
        // 0.375 = 3/8; 1e-300 and 1e300 are dyadic too; 0.1 is 3602879701896397 / 2^55
        let eighth = Fp::new(8).inv().unwrap();
        assert_eq!(Fp::from_f64(0.375), Some(Fp::new(3) * eighth));
        assert_eq!(Fp::from_f64(-2.0), Some(-Fp::new(2)));
        let tenth = Fp::new(3_602_879_701_896_397) * Fp::pow2(-55);
        assert_eq!(Fp::from_f64(0.1), Some(tenth));
        for x in [1e-300, 1e300, 5e-324, -7.25] {
            let y = Fp::from_f64(x).unwrap();
            let z = Fp::from_f64(x * 2.0).unwrap();
            assert_eq!(y + y, z, "{x}");
        }
        assert_eq!(Fp::from_f64(f64::NAN), None);
    }

    #[test]
    fn residues_are_canonical_at_the_fold_edges() {
        // reduce's folds end in [p, 2p) exactly for these inputs: the last subtraction must
        // bring them to [0, p)
        for (x, r) in [
            (P, 0),
            (2 * P, 0),
            ((1 << 62) - 2, 0),
            (P + 1, 1),
            (P + 5, 5),
            (u64::MAX, 7),
        ] {
            assert_eq!(Fp::new(x).raw(), r, "{x}");
            assert_eq!(Fp::new(x).raw(), x % P, "{x}");
        }
        assert!(Fp::new(P).is_zero());
        // a sum that reaches p exactly, and a product that reaches 2^61 ≡ 1
        assert_eq!((Fp::new(P - 1) + Fp::ONE).raw(), 0);
        assert_eq!((Fp::new(1 << 31) * Fp::new(1 << 30)).raw(), 1);
    }

    #[test]
    fn subnormals_map_to_their_negative_powers_of_two() {
        // the smallest subnormal is 2^-1074 (not 2^+1074), the largest subnormal plus the
        // smallest one is the smallest normal 2^-1022
        let tiny = Fp::from_f64(f64::from_bits(1)).unwrap();
        assert_eq!(tiny * Fp::pow2(1074), Fp::ONE);
        assert_ne!(tiny, Fp::pow2(1074));
        let largest_sub = Fp::from_f64(f64::from_bits((1 << 52) - 1)).unwrap();
        assert_eq!(largest_sub + tiny, Fp::pow2(-1022));
        assert_eq!(Fp::from_f64(f64::MIN_POSITIVE), Some(Fp::pow2(-1022)));
        assert_eq!(
            Fp::from_f64(-f64::from_bits(3)),
            Some(-(Fp::new(3) * Fp::pow2(-1074)))
        );
    }

    #[test]
    fn decimals_are_their_rationals_and_any_u128_reduces() {
        // 0.1 as 1/10 satisfies 10 · x = 1; the double 0.1 does not
        assert_eq!(Fp::from_decimal(1, -1) * Fp::new(10), Fp::ONE);
        assert_ne!(Fp::from_f64(0.1).unwrap() * Fp::new(10), Fp::ONE);
        // D ≥ 2^64 (two limbs) and near 2^128: compared with the u128 remainder
        for d in [
            u128::MAX,
            (1u128 << 64) + 7,
            (P as u128) * (P as u128),
            P as u128,
        ] {
            let r = (d % P as u128) as u64;
            assert_eq!(Fp::from_decimal(d, 0).raw(), r, "{d}");
            assert_eq!(Fp::from_decimal(d, 2), Fp::new(r) * Fp::new(100), "{d}");
        }
    }
}
