//! [`FJet`]: the scalar of exact mode — a [`Series`] over $\mathrm{GF}(p)$, the cosine and
//! sine series when the value is an angle, and its `f64` value when it is a known constant.
//!
//! Operations that have no meaning in the field (a square root, `exp`, `abs`, an order
//! comparison, the sine of a value that is not a sampled angle, …) do not panic: they record
//! the first such operation in a per-thread [`Status`] and return zero, and the evaluator stops
//! with "not rational: …" at the end of the operation that used it. A division by zero is
//! recorded the same way and makes the checker redraw the point.

use super::field::Fp;
use super::height::Height;
use super::series::Series;
use std::cell::Cell;

/// What happened during the current exact evaluation (per thread).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Status {
    /// The first operation that is not rational, if any.
    pub not_rational: Option<&'static str>,
    /// A division by zero happened (the point must be redrawn).
    pub div_zero: bool,
    /// A coefficient beyond the series' order was needed (`ddt` nested four times).
    pub truncated: bool,
    /// Sum of the numerator degree bounds of every divisor (the points where a denominator
    /// vanishes, which are redrawn, have density at most this over $p$).
    pub divisor_degree: u64,
}

thread_local! {
    static STATUS: Cell<Status> = Cell::new(Status::default());
}

/// The status so far.
///
/// # Example
/// ```
/// use hauv_verify::exact::{FJet, Fp, fjet};
/// fjet::reset();
/// let _ = fjet::not_rational("sqrt");
/// assert_eq!(fjet::status().not_rational, Some("sqrt"));
/// ```
pub fn status() -> Status {
    STATUS.with(|s| s.get())
}

/// Clears the status (before each exact evaluation).
///
/// # Example
/// ```
/// use hauv_verify::exact::{FJet, Fp, fjet};
/// let _ = fjet::not_rational("exp");
/// fjet::reset();
/// assert_eq!(fjet::status().not_rational, None);
/// ```
pub fn reset() {
    STATUS.with(|s| s.set(Status::default()));
}

fn update(f: impl FnOnce(&mut Status)) {
    STATUS.with(|s| {
        let mut st = s.get();
        f(&mut st);
        s.set(st);
    });
}

/// Records a non-rational operation and returns the zero that stands in for its result.
///
/// # Example
/// ```
/// use hauv_verify::exact::{FJet, Fp, fjet};
/// fjet::reset();
/// let z = fjet::not_rational("abs");
/// assert_eq!(z.value(), Fp::ZERO); // a stand-in; the status says the result means nothing
/// assert_eq!(fjet::status().not_rational, Some("abs"));
/// ```
pub fn not_rational(op: &'static str) -> FJet {
    update(|s| {
        s.not_rational.get_or_insert(op);
    });
    // a plain zero: no known constant, so no float guard downstream acts on it
    FJet {
        konst: None,
        trig: None,
        ..FJet::zero()
    }
}

/// An exact scalar: series, angle trigonometry, known constant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FJet {
    /// The series.
    pub s: Series,
    /// $(\cos, \sin)$ of this value as series, when it is an angle (a sampled entry, or an
    /// integer combination of such): what `sin`/`cos` return.
    pub trig: Option<(Series, Series)>,
    /// The value as an `f64` when it is a constant computed exactly from literals (indices,
    /// dimensions, exponents, flags).
    pub konst: Option<f64>,
}

impl FJet {
    /// Zero (an angle: cos 0 = 1, sin 0 = 0).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// let z = FJet::zero();
    /// assert_eq!(z.cos().value(), Fp::ONE);
    /// ```
    pub fn zero() -> FJet {
        FJet::constant(0.0)
    }
    /// The exact image of a finite `f64`; non-finite values are not rational.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(1.5).times(FJet::constant(2.0)).value(), Fp::new(3));
    /// ```
    pub fn constant(x: f64) -> FJet {
        let Some(v) = Fp::from_f64(x) else {
            return not_rational("a non-finite constant");
        };
        FJet {
            s: Series::rational(v, Height::of_f64(x)),
            trig: (x == 0.0).then(|| (Series::constant(Fp::ONE), Series::constant(Fp::ZERO))),
            konst: Some(x),
        }
    }
    /// A constant given by its field value only: no `f64` is known for it, and no angle
    /// ($\sin$ of a non-zero rational is not rational). Its height is that of the small
    /// integer it denotes, else unknown (a claim resting on it is never certified): give a
    /// decimal with [`FJet::decimal`].
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp};
    /// let tenth = FJet::exact(Fp::from_decimal(1, -1));
    /// assert_eq!(tenth.times(FJet::constant(10.0)).value(), Fp::ONE);
    /// assert_eq!(tenth.konst, None);
    /// assert_eq!(tenth.s.height, hauv_verify::exact::height::Height::UNKNOWN);
    /// ```
    pub fn exact(v: Fp) -> FJet {
        FJet::exact_with(v, Series::constant(v).height)
    }
    /// The decimal $D\cdot 10^k$ exactly, with the height of that fraction.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp};
    /// let tenth = FJet::decimal(1, -1);
    /// assert_eq!(tenth.value(), Fp::from_decimal(1, -1));
    /// assert!(tenth.s.height.den_bits() >= 10f64.log2()); // 1/10, not the residue of 1/10
    /// ```
    pub fn decimal(digits: u128, exp10: i64) -> FJet {
        FJet::exact_with(
            Fp::from_decimal(digits, exp10),
            Height::decimal(digits, exp10),
        )
    }
    fn exact_with(v: Fp, h: Height) -> FJet {
        FJet {
            s: Series::rational(v, h),
            trig: v
                .is_zero()
                .then(|| (Series::constant(Fp::ONE), Series::constant(Fp::ZERO))),
            konst: None,
        }
    }
    /// A sampled entry with normalised coefficients `c` and, for its trigonometry, the circle
    /// parameter `t`.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// let th = FJet::sampled([Fp::ZERO, Fp::ONE, Fp::ZERO, Fp::ZERO], Fp::new(5));
    /// let (c, s) = (th.cos(), th.sin());
    /// assert_eq!(c.times(c).plus(s.times(s)).value(), Fp::ONE);
    /// ```
    pub fn sampled(c: [Fp; 4], t: Fp) -> FJet {
        FJet::from_series(Series::sampled(c), Some(t))
    }
    /// A sampled entry from its series (after `with` overrides) and circle parameter (`None`:
    /// a fixed value whose sine is not rational).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// use hauv_verify::exact::series::Series;
    /// let x = FJet::from_series(Series::constant(Fp::new(2)), None);
    /// assert_eq!(x.value(), Fp::new(2));
    /// ```
    pub fn from_series(s: Series, t: Option<Fp>) -> FJet {
        FJet {
            s,
            trig: t.map(|t| {
                // the denominator 1 + t² (degree 2) joins the redrawn ones where it can vanish:
                // −1 is a square only when p ≡ 1 (mod 4)
                if super::field::modulus() % 4 == 1 {
                    update(|st| st.divisor_degree = st.divisor_degree.saturating_add(2));
                }
                s.trig(t).unwrap_or_else(|| {
                    update(|st| st.div_zero = true);
                    (Series::constant(Fp::ONE), Series::constant(Fp::ZERO))
                })
            }),
            konst: None,
        }
    }
    /// The value at $t_0$; records truncation if `ddt` went beyond the order.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(4.0).value(), Fp::new(4));
    /// ```
    pub fn value(&self) -> Fp {
        self.s.value().unwrap_or_else(|| {
            update(|s| s.truncated = true);
            Fp::ZERO
        })
    }
    fn exact_konst(x: Option<f64>, s: &Series) -> Option<f64> {
        // keep the f64 only if it is the exact value (rounding would make it another number)
        x.filter(|v| Fp::from_f64(*v) == Some(s.c[0]))
    }
    /// Sum.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(1.0).plus(FJet::constant(2.0)).value(), Fp::new(3));
    /// ```
    pub fn plus(self, o: FJet) -> FJet {
        let s = self.s.add(&o.s);
        let trig = match (self.trig, o.trig) {
            (Some((c1, s1)), Some((c2, s2))) => {
                Some((c1.mul(&c2).sub(&s1.mul(&s2)), s1.mul(&c2).add(&c1.mul(&s2))))
            }
            _ => None,
        };
        let konst = Self::exact_konst(self.konst.zip(o.konst).map(|(a, b)| a + b), &s);
        FJet { s, trig, konst }
    }
    /// Negation.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(1.0).negated().value(), -Fp::ONE);
    /// ```
    pub fn negated(self) -> FJet {
        FJet {
            s: self.s.neg(),
            trig: self.trig.map(|(c, s)| (c, s.neg())),
            konst: self.konst.map(|x| -x),
        }
    }
    /// Difference.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(1.0).minus(FJet::constant(1.0)).value(), Fp::ZERO);
    /// ```
    pub fn minus(self, o: FJet) -> FJet {
        self.plus(o.negated())
    }
    /// Product; an angle times a small integer stays an angle.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(3.0).times(FJet::constant(-2.0)).value(), -Fp::new(6));
    /// ```
    pub fn times(self, o: FJet) -> FJet {
        let s = self.s.mul(&o.s);
        let int = |k: Option<f64>| k.filter(|x| x.fract() == 0.0 && x.abs() <= 8.0);
        let trig = match (int(self.konst), o.trig, self.trig, int(o.konst)) {
            (Some(n), Some(t), _, _) | (_, _, Some(t), Some(n)) => multiple(t, n as i64),
            _ => None,
        };
        let konst = Self::exact_konst(self.konst.zip(o.konst).map(|(a, b)| a * b), &s);
        FJet { s, trig, konst }
    }
    /// Quotient; a zero divisor is recorded (the point is redrawn) and gives zero.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// fjet::reset();
    /// assert_eq!(FJet::constant(1.0).over(FJet::constant(4.0)).value() * Fp::new(4), Fp::ONE);
    /// let _ = FJet::constant(1.0).over(FJet::zero());
    /// assert!(fjet::status().div_zero);
    /// ```
    pub fn over(self, o: FJet) -> FJet {
        update(|st| st.divisor_degree = st.divisor_degree.saturating_add(o.s.num));
        match self.s.div(&o.s) {
            Some(s) => {
                let konst = Self::exact_konst(self.konst.zip(o.konst).map(|(a, b)| a / b), &s);
                FJet {
                    s,
                    trig: None,
                    konst,
                }
            }
            None => {
                update(|st| st.div_zero = true);
                FJet::zero()
            }
        }
    }
    /// Time derivative.
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// let x = FJet::sampled([Fp::new(2), Fp::new(3), Fp::ZERO, Fp::ZERO], Fp::ONE);
    /// assert_eq!(x.ddt().value(), Fp::new(3));
    /// ```
    pub fn ddt(self) -> FJet {
        FJet {
            s: self.s.ddt(),
            trig: None,
            konst: self.konst.map(|_| 0.0),
        }
    }
    /// Integer power (negative through the inverse).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// assert_eq!(FJet::constant(2.0).powi(10).value(), Fp::new(1024));
    /// ```
    pub fn powi(self, n: i32) -> FJet {
        let mut acc = FJet::constant(1.0);
        for _ in 0..n.unsigned_abs() {
            acc = acc.times(self);
        }
        if n < 0 {
            FJet::constant(1.0).over(acc)
        } else {
            acc
        }
    }
    /// Sine (of an angle).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// fjet::reset();
    /// let _ = FJet::constant(0.5).sin(); // the sine of a literal is not rational
    /// assert!(fjet::status().not_rational.is_some());
    /// ```
    pub fn sin(self) -> FJet {
        match self.trig {
            Some((_, s)) => FJet::plain(s),
            None => not_rational("sin of a value that is not an angle"),
        }
    }
    /// Cosine (of an angle).
    ///
    /// # Example
    /// ```
    /// use hauv_verify::exact::{FJet, Fp, fjet};
    /// let th = FJet::sampled([Fp::ZERO, Fp::ONE, Fp::ZERO, Fp::ZERO], Fp::new(2));
    /// // (cos θ)' = −sin θ · θ'
    /// assert_eq!(th.cos().ddt().value(), th.sin().negated().value());
    /// ```
    pub fn cos(self) -> FJet {
        match self.trig {
            Some((c, _)) => FJet::plain(c),
            None => not_rational("cos of a value that is not an angle"),
        }
    }
    fn plain(s: Series) -> FJet {
        FJet {
            s,
            trig: None,
            konst: None,
        }
    }
}

/// $(\cos n\theta, \sin n\theta)$ by the addition formulas.
fn multiple((c, s): (Series, Series), n: i64) -> Option<(Series, Series)> {
    let mut acc = (Series::constant(Fp::ONE), Series::constant(Fp::ZERO));
    for _ in 0..n.unsigned_abs() {
        acc = (
            acc.0.mul(&c).sub(&acc.1.mul(&s)),
            acc.1.mul(&c).add(&acc.0.mul(&s)),
        );
    }
    Some(if n < 0 { (acc.0, acc.1.neg()) } else { acc })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn angle_sums_keep_exact_trigonometry() {
        reset();
        let a = FJet::sampled([3, 1, 4, 1].map(Fp::new), Fp::new(77));
        let b = FJet::sampled([5, 9, 2, 6].map(Fp::new), Fp::new(1234));
        // sin(a + b) = sin a cos b + cos a sin b; sin(2a) = 2 sin a cos a
        let lhs = a.plus(b).sin();
        let rhs = a.sin().times(b.cos()).plus(a.cos().times(b.sin()));
        assert_eq!(lhs.s.c, rhs.s.c);
        let two = FJet::constant(2.0);
        assert_eq!(
            two.times(a).sin().s.c,
            two.times(a.sin()).times(a.cos()).s.c
        );
        // nothing recorded (the reference prime is 3 mod 4: 1 + t² never vanishes)
        assert_eq!(status(), Status::default());
        // the sine of a non-angle is recorded, not a panic
        let _ = a.times(b).sin();
        assert_eq!(
            status().not_rational,
            Some("sin of a value that is not an angle")
        );
        reset();
        let _ = a.over(FJet::zero());
        assert!(status().div_zero);
        reset();
    }

    #[test]
    fn constants_stay_exact_or_are_forgotten() {
        let third = FJet::constant(1.0).over(FJet::constant(3.0));
        assert_eq!(third.konst, None, "1/3 is not a float");
        assert_eq!(
            FJet::constant(2.0).plus(FJet::constant(3.0)).konst,
            Some(5.0)
        );
        assert_eq!(third.times(FJet::constant(3.0)).s.c[0], Fp::ONE);
    }

    #[test]
    fn the_circle_denominator_is_redrawn_only_where_it_vanishes() {
        use crate::exact::field::with_modulus;
        // modulo 13, 5² = 25 ≡ −1: the circle parameter 5 has no point on the circle
        with_modulus(13, || {
            reset();
            let _ = FJet::sampled([Fp::ONE, Fp::ZERO, Fp::ZERO, Fp::ZERO], Fp::new(5));
            let st = status();
            assert!(st.div_zero && st.divisor_degree == 2, "{st:?}");
            reset();
            let _ = FJet::sampled([Fp::ONE, Fp::ZERO, Fp::ZERO, Fp::ZERO], Fp::new(4));
            assert_eq!(
                status(),
                Status {
                    divisor_degree: 2,
                    ..Status::default()
                }
            );
        });
        // modulo 7 ≡ 3 (mod 4), −1 is no square: nothing to redraw, nothing counted
        with_modulus(7, || {
            reset();
            let _ = FJet::sampled([Fp::ONE, Fp::ZERO, Fp::ZERO, Fp::ZERO], Fp::new(5));
            assert_eq!(status(), Status::default());
        });
        reset();
    }
}
