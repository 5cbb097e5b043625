//! The prime fields $\mathrm{GF}(p)$ of exact mode: machine arithmetic, no bignums. The
//! modulus is per thread ([`with_modulus`]): the reference prime [`P`] $= 2^{61} - 1$ by
//! default, and a fresh random prime of $[2^{60}, 2^{61})$ ([`random_prime`]) at every point
//! of a certificate, so that no constant of a claim can be chosen to vanish modulo the prime
//! that tests it. Every `f64` is a dyadic rational $m\,2^e$ and maps exactly into the field.

use std::cell::Cell;

/// The reference prime $2^{61} - 1$ (a Mersenne prime), each thread's modulus outside
/// [`with_modulus`].
pub const P: u64 = (1 << 61) - 1;

/// The range of the random primes: $[2^{60}, 2^{61})$.
pub const PRIME_RANGE: (u64, u64) = (1 << 60, 1 << 61);

thread_local! {
    static MODULUS: Cell<u64> = const { Cell::new(P) };
}

/// This thread's modulus.
///
/// # Example
/// ```
/// use hauv_verify::exact::field::{modulus, with_modulus};
/// assert_eq!(modulus(), hauv_verify::exact::P);
/// assert_eq!(with_modulus(1_000_000_007, modulus), 1_000_000_007);
/// ```
#[inline]
pub fn modulus() -> u64 {
    MODULUS.with(|m| m.get())
}

/// Runs `f` with the modulus `p` on this thread (restored afterwards, also on a panic). `p`
/// must be an odd prime below $2^{63}$; the field's values made under one modulus mean
/// nothing under another.
///
/// # Example
/// ```
/// use hauv_verify::exact::{Fp, field::with_modulus};
/// assert_eq!(with_modulus(7, || (Fp::new(5) * Fp::new(3)).raw()), 1); // 15 mod 7
/// assert_eq!((Fp::new(5) * Fp::new(3)).raw(), 15); // the reference prime again
/// ```
pub fn with_modulus<R>(p: u64, f: impl FnOnce() -> R) -> R {
    struct Restore(u64);
    impl Drop for Restore {
        fn drop(&mut self) {
            MODULUS.with(|m| m.set(self.0));
        }
    }
    let _restore = Restore(MODULUS.with(|m| m.replace(p)));
    f()
}

/// Is `n` prime? Deterministic Miller–Rabin: the first twelve primes as bases decide every
/// `n` below $3.3\cdot 10^{24}$, so every `u64`.
///
/// # Example
/// ```
/// use hauv_verify::exact::field::is_prime;
/// assert!(is_prime((1 << 61) - 1) && !is_prime((1 << 61) + 1) && !is_prime(1));
/// assert!(!is_prime(3_215_031_751)); // a strong pseudoprime to bases 2, 3, 5 and 7
/// ```
pub fn is_prime(n: u64) -> bool {
    const BASES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];
    if n < 2 {
        return false;
    }
    for b in BASES {
        if n.is_multiple_of(b) {
            return n == b;
        }
    }
    let mulmod = |a: u64, b: u64| (a as u128 * b as u128 % n as u128) as u64;
    let powmod = |mut b: u64, mut e: u64| {
        let mut acc = 1u64;
        while e > 0 {
            if e & 1 == 1 {
                acc = mulmod(acc, b);
            }
            b = mulmod(b, b);
            e >>= 1;
        }
        acc
    };
    let s = (n - 1).trailing_zeros();
    let d = (n - 1) >> s;
    BASES.iter().all(|&a| {
        let mut x = powmod(a, d);
        if x == 1 || x == n - 1 {
            return true;
        }
        (1..s).any(|_| {
            x = mulmod(x, x);
            x == n - 1
        })
    })
}

/// A prime drawn uniformly from the primes of [`PRIME_RANGE`]: uniform odd candidates until
/// one is prime (about 21 on average), so each prime of the range is equally likely.
///
/// # Example
/// ```
/// use hauv_verify::exact::field::{PRIME_RANGE, is_prime, random_prime};
/// let p = random_prime(&mut hauv_verify::sample::rng_for(1, "p"));
/// assert!(is_prime(p) && (PRIME_RANGE.0..PRIME_RANGE.1).contains(&p));
/// ```
pub fn random_prime(rng: &mut rand_chacha::ChaCha8Rng) -> u64 {
    use rand::RngExt;
    loop {
        let n = rng.random_range(PRIME_RANGE.0..PRIME_RANGE.1) | 1;
        if is_prime(n) {
            return n;
        }
    }
}

/// A lower bound on the number of primes in [`PRIME_RANGE`], $\pi(2^{61}) - \pi(2^{60})$,
/// from Rosser and Schoenfeld (1962, eqs. 3.5–3.6): $\pi(x) > x/\ln x$ for $x \ge 17$ and
/// $\pi(x) < 1.25506\,x/\ln x$ for $x > 1$. About $2^{54.1}$.
///
/// # Example
/// ```
/// let n = hauv_verify::exact::field::primes_in_range_lower_bound();
/// assert!(n.log2() > 54.0 && n.log2() < 54.2);
/// ```
pub fn primes_in_range_lower_bound() -> f64 {
    let (a, b) = (PRIME_RANGE.0 as f64, PRIME_RANGE.1 as f64);
    b / b.ln() - 1.25506 * a / a.ln()
}

/// $|x| = m\,2^e$ for a finite `f64` (the integer mantissa and the exponent of its bits;
/// $m = 0$ for zero).
///
/// # Example
/// ```
/// use hauv_verify::exact::field::dyadic;
/// assert_eq!(dyadic(-0.75), (3 << 51, -53)); // 0.75 = (3·2^51)·2^-53
/// assert_eq!(dyadic(f64::from_bits(1)), (1, -1074)); // the smallest subnormal
/// ```
pub fn dyadic(x: f64) -> (u64, i64) {
    let bits = x.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i64;
    let frac = bits & ((1 << 52) - 1);
    // normal: (2^52 + frac) 2^(exp − 1075); subnormal: frac 2^(−1074)
    if exp == 0 {
        (frac, -1074)
    } else {
        (frac | (1 << 52), exp - 1075)
    }
}

/// An element of $\mathrm{GF}(p)$ for this thread's [`modulus`], kept reduced in $[0, p)$.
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
    /// assert_eq!(Fp::pow2(-1) * Fp::new(2), Fp::ONE);
    /// assert_eq!(Fp::pow2(61), Fp::ONE); // 2⁶¹ ≡ 1 modulo the reference prime
    /// ```
    pub fn pow2(e: i64) -> Fp {
        let two = Fp::new(2);
        let base = if e >= 0 {
            two
        } else {
            two.inv().expect("2 ≠ 0 for an odd prime")
        };
        base.pow(e.unsigned_abs())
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
        let (m, e) = dyadic(x);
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
        (!self.is_zero()).then(|| self.pow(modulus() - 2))
    }
}

#[inline]
fn reduce(x: u128) -> u64 {
    let p = modulus();
    if p == P {
        // x = hi·2^61 + lo ≡ hi + lo (mod 2^61 − 1); twice brings any product of two
        // residues below 2p
        let fold = |x: u128| (x & P as u128) + (x >> 61);
        let y = fold(fold(x)) as u64;
        if y >= P { y - P } else { y }
    } else {
        (x % p as u128) as u64
    }
}

impl std::ops::Add for Fp {
    type Output = Fp;
    #[inline]
    fn add(self, o: Fp) -> Fp {
        let p = modulus();
        let s = self.0 + o.0;
        Fp(if s >= p { s - p } else { s })
    }
}
impl std::ops::Sub for Fp {
    type Output = Fp;
    #[inline]
    fn sub(self, o: Fp) -> Fp {
        Fp(if self.0 >= o.0 {
            self.0 - o.0
        } else {
            self.0 + modulus() - o.0
        })
    }
}
impl std::ops::Mul for Fp {
    type Output = Fp;
    #[inline]
    fn mul(self, o: Fp) -> Fp {
        Fp(reduce(self.0 as u128 * o.0 as u128))
    }
}
impl std::ops::Neg for Fp {
    type Output = Fp;
    #[inline]
    fn neg(self) -> Fp {
        Fp(if self.0 == 0 { 0 } else { modulus() - self.0 })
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

    #[test]
    fn arithmetic_under_a_random_prime_matches_u128_reference() {
        let mut rng = crate::sample::rng_for(9, "field");
        for _ in 0..8 {
            let p = random_prime(&mut rng);
            assert!(p % 2 == 1 && (PRIME_RANGE.0..PRIME_RANGE.1).contains(&p));
            with_modulus(p, || {
                assert_eq!(modulus(), p);
                let xs = [0u64, 1, 2, p - 1, p - 2, 1 << 60, p / 3, u64::MAX];
                for &a in &xs {
                    for &b in &xs {
                        let r = |x: u128| (x % p as u128) as u64;
                        let (fa, fb) = (Fp::new(a), Fp::new(b));
                        assert_eq!(fa.raw(), r(a as u128));
                        assert_eq!((fa * fb).raw(), r(a as u128 * b as u128));
                        assert_eq!(
                            (fa + fb).raw(),
                            r(r(a as u128) as u128 + r(b as u128) as u128)
                        );
                        assert_eq!(
                            (fa - fb).raw(),
                            r(r(a as u128) as u128 + p as u128 - r(b as u128) as u128)
                        );
                        assert_eq!((-fa + fa).raw(), 0);
                    }
                    if a % p != 0 {
                        assert_eq!(Fp::new(a) * Fp::new(a).inv().unwrap(), Fp::ONE);
                    }
                }
                // 2^e both ways, and a double's exact image
                assert_eq!(Fp::pow2(-7) * Fp::new(128), Fp::ONE);
                assert_eq!(Fp::pow2(70), Fp::new(1 << 35) * Fp::new(1 << 35));
                assert_eq!(Fp::from_f64(0.375).unwrap() * Fp::new(8), Fp::new(3));
            });
        }
        assert_eq!(modulus(), P, "restored");
    }

    #[test]
    fn primality_agrees_with_trial_division() {
        let trial = |n: u64| {
            n >= 2
                && (2..)
                    .take_while(|d| d * d <= n)
                    .all(|d| !n.is_multiple_of(d))
        };
        for n in 0..5000u64 {
            assert_eq!(is_prime(n), trial(n), "{n}");
        }
        // strong pseudoprimes to several small bases, a Carmichael number with no factor among
        // the bases (43·127·211: a Fermat test alone would call it prime), and primes near the
        // range's ends
        for n in [
            1_152_271,
            3_215_031_751u64,
            2_152_302_898_747,
            3_474_749_660_383,
            341_550_071_728_321,
        ] {
            assert!(!is_prime(n), "{n}");
        }
        assert!(is_prime(P) && is_prime((1 << 60) + 33) && !is_prime((1 << 60) + 1));
        // the bound on the number of primes of the range is below the prime number theorem's
        // estimate (2^60 / ln 2^61 ≈ 2^54.6) and positive
        let n = primes_in_range_lower_bound();
        assert!(n > 0.0 && n < 2f64.powi(60) / (61.0 * std::f64::consts::LN_2));
    }
}
