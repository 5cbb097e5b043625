//! The numeric traits `hauv-model` needs of a scalar (`nalgebra::RealField + Copy`), for
//! [`FJet`], so that the model's own generic code runs in $\mathrm{GF}(p)$.
//!
//! Field operations are exact. Everything else — square roots, exponentials, logarithms,
//! absolute values, order comparisons, rounding, inverse trigonometry — records "not rational"
//! ([`super::fjet::not_rational`]) and yields zero, so a claim that reaches one of them is
//! reported as not qualifying for exact mode, with the operation named. `sin`/`cos` are exact
//! for angles. Converting to `f64` (`nalgebra::try_convert`) succeeds only for known constants:
//! a floating-point guard in the model (the pitch-singularity margin) then does not apply,
//! and a zero denominator shows as a division by zero instead.

use super::fjet::{FJet, not_rational};
use std::ops::{
    Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign,
};

impl std::fmt::Display for FJet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.konst {
            Some(x) => write!(f, "{x}"),
            None => write!(f, "{} (mod {})", self.s.c[0].raw(), super::field::modulus()),
        }
    }
}

impl PartialOrd for FJet {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        match (self.konst, o.konst) {
            (Some(a), Some(b)) => a.partial_cmp(&b),
            _ => {
                not_rational("an order comparison");
                Some(std::cmp::Ordering::Equal)
            }
        }
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $tra:ident, $fa:ident, $body:expr) => {
        impl $tr for FJet {
            type Output = FJet;
            fn $f(self, o: FJet) -> FJet {
                let g: fn(FJet, FJet) -> FJet = $body;
                g(self, o)
            }
        }
        impl $tra for FJet {
            fn $fa(&mut self, o: FJet) {
                *self = $tr::$f(*self, o);
            }
        }
    };
}
binop!(Add, add, AddAssign, add_assign, |a, b| FJet::plus(a, b));
binop!(Sub, sub, SubAssign, sub_assign, |a, b| FJet::minus(a, b));
binop!(Mul, mul, MulAssign, mul_assign, |a, b| FJet::times(a, b));
binop!(Div, div, DivAssign, div_assign, |a, b| FJet::over(a, b));
binop!(Rem, rem, RemAssign, rem_assign, |_, _| not_rational("%"));

impl Neg for FJet {
    type Output = FJet;
    fn neg(self) -> FJet {
        FJet::negated(self)
    }
}

impl num_traits::Zero for FJet {
    fn zero() -> Self {
        FJet::zero()
    }
    fn is_zero(&self) -> bool {
        self.s.c[0].is_zero() && self.s.is_constant()
    }
}
impl num_traits::One for FJet {
    fn one() -> Self {
        FJet::constant(1.0)
    }
}
impl num_traits::Num for FJet {
    type FromStrRadixErr = ();
    fn from_str_radix(s: &str, radix: u32) -> Result<Self, ()> {
        i64::from_str_radix(s, radix)
            .map(|x| FJet::constant(x as f64))
            .map_err(|_| ())
    }
}
impl num_traits::FromPrimitive for FJet {
    fn from_i64(n: i64) -> Option<Self> {
        Some(FJet::constant(n as f64))
    }
    fn from_u64(n: u64) -> Option<Self> {
        Some(FJet::constant(n as f64))
    }
    fn from_f64(x: f64) -> Option<Self> {
        Some(FJet::constant(x))
    }
}
impl num_traits::Signed for FJet {
    fn abs(&self) -> Self {
        not_rational("abs")
    }
    fn abs_sub(&self, _: &Self) -> Self {
        not_rational("abs_sub")
    }
    fn signum(&self) -> Self {
        not_rational("signum")
    }
    fn is_positive(&self) -> bool {
        not_rational("a sign test");
        false
    }
    fn is_negative(&self) -> bool {
        not_rational("a sign test");
        false
    }
}

impl approx::AbsDiffEq for FJet {
    type Epsilon = FJet;
    fn default_epsilon() -> FJet {
        FJet::zero()
    }
    fn abs_diff_eq(&self, o: &Self, _: FJet) -> bool {
        self.s.c == o.s.c
    }
}
impl approx::RelativeEq for FJet {
    fn default_max_relative() -> FJet {
        FJet::zero()
    }
    fn relative_eq(&self, o: &Self, _: FJet, _: FJet) -> bool {
        self.s.c == o.s.c
    }
}
impl approx::UlpsEq for FJet {
    fn default_max_ulps() -> u32 {
        0
    }
    fn ulps_eq(&self, o: &Self, _: FJet, _: u32) -> bool {
        self.s.c == o.s.c
    }
}

impl nalgebra::SimdValue for FJet {
    const LANES: usize = 1;
    type Element = FJet;
    type SimdBool = bool;
    fn splat(val: FJet) -> Self {
        val
    }
    fn extract(&self, _: usize) -> FJet {
        *self
    }
    unsafe fn extract_unchecked(&self, _: usize) -> FJet {
        *self
    }
    fn replace(&mut self, _: usize, val: FJet) {
        *self = val;
    }
    unsafe fn replace_unchecked(&mut self, _: usize, val: FJet) {
        *self = val;
    }
    fn select(self, cond: bool, other: Self) -> Self {
        if cond { self } else { other }
    }
}

impl simba::scalar::SubsetOf<FJet> for FJet {
    fn to_superset(&self) -> FJet {
        *self
    }
    fn from_superset_unchecked(e: &FJet) -> FJet {
        *e
    }
    fn is_in_subset(_: &FJet) -> bool {
        true
    }
}
impl simba::scalar::SubsetOf<FJet> for f64 {
    fn to_superset(&self) -> FJet {
        FJet::constant(*self)
    }
    fn from_superset_unchecked(e: &FJet) -> f64 {
        e.konst.unwrap_or(f64::NAN)
    }
    fn is_in_subset(e: &FJet) -> bool {
        e.konst.is_some()
    }
}
impl simba::scalar::SubsetOf<FJet> for f32 {
    fn to_superset(&self) -> FJet {
        FJet::constant(*self as f64)
    }
    fn from_superset_unchecked(e: &FJet) -> f32 {
        e.konst.unwrap_or(f64::NAN) as f32
    }
    fn is_in_subset(e: &FJet) -> bool {
        e.konst.is_some_and(|x| x as f32 as f64 == x)
    }
}

impl nalgebra::Field for FJet {}

macro_rules! unsupported_consts {
    ($($f:ident),*) => {$(
        fn $f() -> Self {
            not_rational(concat!("the transcendental constant ", stringify!($f)))
        }
    )*};
}

macro_rules! unsupported {
    ($($f:ident),*) => {$(
        fn $f(self) -> Self {
            not_rational(stringify!($f))
        }
    )*};
}

impl nalgebra::ComplexField for FJet {
    type RealField = FJet;
    fn from_real(re: FJet) -> Self {
        re
    }
    fn real(self) -> FJet {
        self
    }
    fn imaginary(self) -> FJet {
        FJet::zero()
    }
    fn modulus(self) -> FJet {
        not_rational("modulus")
    }
    fn modulus_squared(self) -> FJet {
        self * self
    }
    fn argument(self) -> FJet {
        not_rational("argument")
    }
    fn norm1(self) -> FJet {
        not_rational("norm1")
    }
    fn scale(self, factor: FJet) -> Self {
        self * factor
    }
    fn unscale(self, factor: FJet) -> Self {
        self / factor
    }
    unsupported!(
        floor, ceil, round, trunc, fract, asin, acos, atan, sinh, cosh, tanh, asinh, acosh, atanh,
        log2, log10, ln, ln_1p, sqrt, exp, exp2, exp_m1, cbrt
    );
    fn mul_add(self, a: Self, b: Self) -> Self {
        self * a + b
    }
    fn abs(self) -> FJet {
        not_rational("abs")
    }
    fn hypot(self, _: Self) -> FJet {
        not_rational("hypot")
    }
    fn recip(self) -> Self {
        FJet::constant(1.0) / self
    }
    fn conjugate(self) -> Self {
        self
    }
    fn sin(self) -> Self {
        FJet::sin(self)
    }
    fn cos(self) -> Self {
        FJet::cos(self)
    }
    fn sin_cos(self) -> (Self, Self) {
        (FJet::sin(self), FJet::cos(self))
    }
    fn tan(self) -> Self {
        FJet::sin(self) / FJet::cos(self)
    }
    fn log(self, _: FJet) -> Self {
        not_rational("log")
    }
    fn powi(self, n: i32) -> Self {
        FJet::powi(self, n)
    }
    fn powf(self, n: FJet) -> Self {
        match n.konst {
            Some(x) if x.fract() == 0.0 && x.abs() <= 64.0 => FJet::powi(self, x as i32),
            _ => not_rational("a power with a non-integer exponent"),
        }
    }
    fn powc(self, n: Self) -> Self {
        self.powf(n)
    }
    fn is_finite(&self) -> bool {
        true
    }
    fn try_sqrt(self) -> Option<Self> {
        Some(not_rational("sqrt"))
    }
}

impl nalgebra::RealField for FJet {
    fn is_sign_positive(&self) -> bool {
        not_rational("a sign test");
        true
    }
    fn is_sign_negative(&self) -> bool {
        not_rational("a sign test");
        false
    }
    fn copysign(self, _: Self) -> Self {
        not_rational("copysign")
    }
    fn max(self, o: Self) -> Self {
        match (self.konst, o.konst) {
            (Some(a), Some(b)) => FJet::constant(a.max(b)),
            _ => not_rational("max"),
        }
    }
    fn min(self, o: Self) -> Self {
        match (self.konst, o.konst) {
            (Some(a), Some(b)) => FJet::constant(a.min(b)),
            _ => not_rational("min"),
        }
    }
    fn clamp(self, lo: Self, hi: Self) -> Self {
        self.max(lo).min(hi)
    }
    fn atan2(self, _: Self) -> Self {
        not_rational("atan2")
    }
    fn min_value() -> Option<Self> {
        None
    }
    fn max_value() -> Option<Self> {
        None
    }
    unsupported_consts!(
        pi,
        two_pi,
        frac_pi_2,
        frac_pi_3,
        frac_pi_4,
        frac_pi_6,
        frac_pi_8,
        frac_1_pi,
        frac_2_pi,
        frac_2_sqrt_pi,
        e,
        log2_e,
        log10_e,
        ln_2,
        ln_10
    );
}
