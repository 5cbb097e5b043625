//! Truncated Taylor series over $\mathrm{GF}(p)$ with a degree bound: the exact counterpart of
//! the float path's jets.
//!
//! A value $f(\tau) = \sum_{k<4} a_k \tau^k$ holds the normalised coefficients
//! $a_k = f^{(k)}(t_0)/k!$ of a function of time along the sampled trajectory. Its entries
//! are rational functions of the sampled field variables (each symbol entry's value and its
//! three derivatives, each angle's circle parameter). Viewing the whole series as one rational
//! function $N/D$ of those variables **and** $\tau$, [`Series::num`] and [`Series::den`] bound
//! $\deg N$ and $\deg D$ (total degree; a sampled entry $x_0 + x_1\tau + x_2\tau^2 + x_3\tau^3$
//! has degree 4). Sums give $(\max(n_1 + d_2, n_2 + d_1), d_1 + d_2)$, products
//! $(n_1 + n_2, d_1 + d_2)$, quotients $(n_1 + d_2, d_1 + n_2)$, and the time derivative
//! $(N'D - ND')/D^2$ gives $(n + d, 2d)$. The value at $t_0$ (coefficient 0, the one a claim
//! compares) is that function at $\tau = 0$, whose numerator has degree at most `num`: the
//! bound the Schwartz–Zippel lemma needs.

use super::field::{Fp, modulus};
use super::height::Height;

/// Number of coefficients: value and three derivatives, like the float path.
pub const ORDER: usize = 4;

/// A truncated series with its degree bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Series {
    /// Normalised Taylor coefficients $a_k = f^{(k)}/k!$.
    pub c: [Fp; ORDER],
    /// How many leading coefficients are exact (each `ddt` loses the last one).
    pub known: u8,
    /// Degree bound of the numerator.
    pub num: u64,
    /// Degree bound of the denominator.
    pub den: u64,
    /// Bound on the size of the integers behind the value ([`Height`]).
    pub height: Height,
}

impl Series {
    /// A constant.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let c = Series::constant(Fp::new(7));
    /// assert!(c.is_constant() && c.ddt().value() == Some(Fp::ZERO));
    /// ```
    pub fn constant(x: Fp) -> Series {
        // a residue near 0 or near p is the small integer it denotes; any other element has
        // no known fraction behind it (use `rational`)
        const SMALL: u64 = 1 << 32;
        let p = modulus();
        let height = match x.raw() {
            r if r < SMALL => Height::integer(r as u128),
            r if r > p - SMALL => Height::integer((p - r) as u128),
            _ => Height::UNKNOWN,
        };
        Series::rational(x, height)
    }
    /// A constant whose fraction has the given height (a decimal, a double).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, height::Height, series::Series};
    /// let half = Series::rational(Fp::new(2).inv().unwrap(), Height::of_f64(0.5));
    /// assert!(half.height.den_bits() >= 1.0 && half.is_constant());
    /// ```
    pub fn rational(x: Fp, height: Height) -> Series {
        Series {
            c: [x, Fp::ZERO, Fp::ZERO, Fp::ZERO],
            known: ORDER as u8,
            num: 0,
            den: 0,
            height,
        }
    }
    /// A sampled entry: value and normalised derivative coefficients, all independent
    /// variables (degree 1 when the entry does not vary, else 4 with $\tau$).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// // x(t) = 2 + 3t + …: value 2, derivative 3
    /// let x = Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]);
    /// assert_eq!((x.value(), x.ddt().value(), x.num), (Some(Fp::new(2)), Some(Fp::new(3)), 4));
    /// ```
    pub fn sampled(c: [Fp; ORDER]) -> Series {
        Series::sampled_with(c, [Height::ZERO; ORDER])
    }
    /// A sampled entry whose coefficients have the given heights: [`Height::ZERO`] for a
    /// sampled variable, a constant's fraction for a fixed one. The series
    /// $\sum_k (a_k/b_k)\tau^k$ is $\big(\sum_k a_k \prod_{j\ne k} b_j\,\tau^k\big)/\prod_j b_j$.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, height::Height, series::Series};
    /// // a value fixed to 2^70 is not a small number
    /// let h = Height::of_f64(2f64.powi(70));
    /// let x = Series::sampled_with([Fp::pow2(70), Fp::ZERO, Fp::ZERO, Fp::ZERO], [h, Height::ZERO, Height::ZERO, Height::ZERO]);
    /// assert!(x.height.num_bits() >= 70.0);
    /// ```
    pub fn sampled_with(c: [Fp; ORDER], h: [Height; ORDER]) -> Series {
        let varying = c[1..].iter().any(|x| !x.is_zero());
        // Σ_k a_k τ^k / b_k as a sum of fractions: the sum rule gives the common denominator;
        // an entry that does not vary is its value alone (as its degree is)
        let height = if varying {
            h[1..].iter().fold(h[0], |acc, hk| acc.sum(*hk))
        } else {
            h[0]
        };
        Series {
            c,
            known: ORDER as u8,
            num: if varying { 4 } else { 1 },
            den: 0,
            height,
        }
    }
    /// Is it known to be a constant (degree 0)?
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// assert!(!Series::sampled([Fp::ONE, Fp::ONE, Fp::ZERO, Fp::ZERO]).is_constant());
    /// ```
    pub fn is_constant(&self) -> bool {
        self.num == 0 && self.den == 0
    }
    /// The value at $t_0$, if it is still known.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let x = Series::sampled([Fp::ONE; 4]);
    /// // four derivatives exhaust a 4-coefficient series: the value is no longer known
    /// assert!(x.ddt().ddt().ddt().ddt().value().is_none());
    /// ```
    pub fn value(&self) -> Option<Fp> {
        (self.known > 0).then_some(self.c[0])
    }
    fn degrees_sum(&self, o: &Series) -> (u64, u64) {
        (
            self.num
                .saturating_add(o.den)
                .max(o.num.saturating_add(self.den)),
            self.den.saturating_add(o.den),
        )
    }
    /// Sum.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// assert_eq!(x.add(&y).value(), Some(Fp::new(7)));
    /// ```
    pub fn add(&self, o: &Series) -> Series {
        let (num, den) = self.degrees_sum(o);
        Series {
            c: std::array::from_fn(|k| self.c[k] + o.c[k]),
            known: self.known.min(o.known),
            num,
            den,
            height: self.height.sum(o.height),
        }
    }
    /// Difference.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// assert_eq!(x.sub(&y).value(), Some(-Fp::new(3)));
    /// ```
    pub fn sub(&self, o: &Series) -> Series {
        self.add(&o.neg())
    }
    /// Negation.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// assert_eq!(x.neg().ddt().value(), Some(-Fp::new(3)));
    /// ```
    pub fn neg(&self) -> Series {
        Series {
            c: self.c.map(|x| -x),
            ..*self
        }
    }
    /// Product (Cauchy product, truncated).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// // (x y)' = x' y for a constant y: 15
    /// assert_eq!(x.mul(&y).ddt().value(), Some(Fp::new(15)));
    /// ```
    pub fn mul(&self, o: &Series) -> Series {
        Series {
            c: std::array::from_fn(|k| (0..=k).fold(Fp::ZERO, |s, i| s + self.c[i] * o.c[k - i])),
            known: self.known.min(o.known),
            num: self.num.saturating_add(o.num),
            den: self.den.saturating_add(o.den),
            height: self.height.product(o.height),
        }
    }
    /// Quotient; `None` when the divisor's value is zero (the sample must be redrawn).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// let q = y.div(&x).unwrap(); // 5/x: value 5/2, derivative −5·3/4
    /// assert_eq!(q.value().unwrap() * Fp::new(2), Fp::new(5));
    /// assert_eq!(q.ddt().value().unwrap() * Fp::new(4), -Fp::new(15));
    /// assert!(x.div(&Series::constant(Fp::ZERO)).is_none());
    /// ```
    pub fn div(&self, o: &Series) -> Option<Series> {
        let inv0 = o.c[0].inv()?;
        let mut q = [Fp::ZERO; ORDER];
        for k in 0..ORDER {
            let s = (1..=k).fold(self.c[k], |s, i| s - o.c[i] * q[k - i]);
            q[k] = s * inv0;
        }
        Some(Series {
            c: q,
            known: self.known.min(o.known),
            num: self.num.saturating_add(o.den),
            den: self.den.saturating_add(o.num),
            height: self.height.quotient(o.height),
        })
    }
    /// Time derivative: $a'_k = (k+1)\,a_{k+1}$; the last coefficient is lost.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let (x, y) = (Series::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO]), Series::constant(Fp::new(5)));
    /// assert_eq!(x.ddt().value(), Some(Fp::new(3)));
    /// ```
    pub fn ddt(&self) -> Series {
        let mut c = [Fp::ZERO; ORDER];
        for (k, x) in c.iter_mut().take(ORDER - 1).enumerate() {
            *x = Fp::new(k as u64 + 1) * self.c[k + 1];
        }
        Series {
            c,
            known: self.known.saturating_sub(1),
            num: self.num.saturating_add(self.den),
            den: self.den.saturating_mul(2),
            height: self.height.ddt(self.num.saturating_add(self.den)),
        }
    }
    /// Cosine and sine of a sampled angle whose value is the point
    /// $\big((1-t^2)/(1+t^2),\ 2t/(1+t^2)\big)$ of the unit circle and whose derivatives are
    /// this series' coefficients 1–3: with $\delta = \theta - \theta_0$,
    /// $\cos\theta = c_0(1 - \delta^2/2) - s_0(\delta - \delta^3/6)$ and
    /// $\sin\theta = s_0(1 - \delta^2/2) + c_0(\delta - \delta^3/6)$ to order 3, which is
    /// what the recurrences $s' = c\,\theta'$, $c' = -s\,\theta'$ give. `None` where
    /// $1 + t^2 = 0$ (two values of $t$ when $p \equiv 1 \pmod 4$, none otherwise): the point
    /// is redrawn, like any vanishing denominator.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{Fp, series::Series};
    /// let th = Series::sampled([Fp::ZERO, Fp::ONE, Fp::ZERO, Fp::ZERO]); // θ(t) with θ' = 1
    /// let (c, s) = th.trig(Fp::new(3)).unwrap();
    /// // on the unit circle, and (sin θ)' = cos θ · θ'
    /// assert_eq!(c.mul(&c).add(&s.mul(&s)).value(), Some(Fp::ONE));
    /// assert_eq!(s.ddt().value(), c.value());
    /// ```
    pub fn trig(&self, t: Fp) -> Option<(Series, Series)> {
        let t2 = t * t;
        let inv = (Fp::ONE + t2).inv()?;
        // (1 − t²)/(1 + t²) and 2t/(1 + t²): integer coefficients of 1-norm 2 over 2. (The
        // numerator's 2 is not what keeps the result's bound true: the circle's terms reach
        // it only through c₀·cd ∓ s₀·sd, whose sum bound adds the other term's denominator,
        // the same 1 + t², to each numerator — so a 0 here would still give true, tighter
        // bounds over the shared denominator; the 2 states the circle's own degree.)
        let circle = |x: Fp| {
            let r = Series::rational(x * inv, Height::from_bits(1.0, 1.0));
            Series {
                c: r.c,
                known: r.known,
                num: 2,
                den: 2,
                height: r.height,
            }
        };
        let (c0, s0) = (circle(Fp::ONE - t2), circle(Fp::new(2) * t));
        let mut d = *self;
        d.c[0] = Fp::ZERO;
        let half = Series::rational(Fp::new(2).inv().expect("2 ≠ 0"), Height::of_f64(0.5));
        let sixth = Series::rational(
            Fp::new(6).inv().expect("6 ≠ 0"),
            Height::from_bits(0.0, 6f64.log2()),
        );
        let d2 = d.mul(&d);
        let cd = Series::constant(Fp::ONE).sub(&d2.mul(&half));
        let sd = d.sub(&d2.mul(&d).mul(&sixth));
        Some((c0.mul(&cd).sub(&s0.mul(&sd)), s0.mul(&cd).add(&c0.mul(&sd))))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(c: [u64; 4]) -> Series {
        Series::sampled(c.map(Fp::new))
    }

    #[test]
    fn product_rule_and_quotient_invert_each_other() {
        let (a, b) = (s([3, 5, 7, 11]), s([2, 13, 17, 19]));
        // (ab)' = a'b + ab' on the coefficients that stay known
        let lhs = a.mul(&b).ddt();
        let rhs = a.ddt().mul(&b).add(&a.mul(&b.ddt()));
        assert_eq!(lhs.c[..3], rhs.c[..3]);
        assert_eq!(lhs.known, 3);
        let q = a.mul(&b).div(&b).unwrap();
        assert_eq!(q.c, a.c);
        assert!(a.div(&s([0, 1, 0, 0])).is_none());
    }

    #[test]
    fn trig_satisfies_the_circle_and_the_recurrences() {
        let th = s([0, 3, 5, 7]);
        let (c, sn) = th.trig(Fp::new(12345)).unwrap();
        let one = c.mul(&c).add(&sn.mul(&sn));
        assert_eq!(one.c, Series::constant(Fp::ONE).c);
        // s' = c θ', c' = −s θ' on the known coefficients
        let (sd, cd) = (sn.ddt(), c.ddt());
        assert_eq!(sd.c[..3], c.mul(&th.ddt()).c[..3]);
        assert_eq!(cd.c[..3], sn.neg().mul(&th.ddt()).c[..3]);
    }

    #[test]
    fn degrees_follow_the_rules() {
        let (a, b) = (s([1, 1, 1, 1]), s([2, 0, 0, 0]));
        assert_eq!((a.num, b.num), (4, 1));
        let q = a.div(&b).unwrap();
        assert_eq!((q.num, q.den), (4, 1));
        assert_eq!((q.add(&a).num, q.add(&a).den), (5, 1));
        assert_eq!((q.ddt().num, q.ddt().den), (5, 2));
    }

    #[test]
    fn constants_know_their_height_only_when_small() {
        use crate::exact::height::Height;
        assert_eq!(Series::constant(Fp::new(5)).height, Height::integer(5));
        assert_eq!(Series::constant(-Fp::new(5)).height, Height::integer(5));
        let below = (1u64 << 32) - 1;
        assert_eq!(
            Series::constant(Fp::new(below)).height,
            Height::integer(below as u128)
        );
        assert_eq!(
            Series::constant(-Fp::new(below)).height,
            Height::integer(below as u128)
        );
        assert_eq!(Series::constant(Fp::new(1 << 32)).height, Height::UNKNOWN);
        assert_eq!(Series::constant(-Fp::new(1 << 32)).height, Height::UNKNOWN);
        // a time-constant sampled entry is its value alone; a varying one the sum of four
        let h = [Height::from_bits(3.0, 0.0); 4];
        let still = Series::sampled_with([Fp::ONE, Fp::ZERO, Fp::ZERO, Fp::ZERO], h);
        assert_eq!(still.height, h[0]);
        let moving = Series::sampled_with([Fp::ONE; 4], h);
        assert!(
            (moving.height.num_bits() - 5.0).abs() < 1e-3,
            "{:?}",
            moving.height
        );
    }
}
