//! `FJet` as the scalar that hauv-model's generic code runs on in exact mode: the contracts the
//! numeric traits it implements (num-traits, approx, simba, nalgebra) state, each checked on
//! field elements — equality exact on every coefficient, constants converted exactly,
//! conversions to floats only for known constants, and every operation without a meaning in
//! GF(p) (a sign, an order between non-constants) recorded as not rational instead of
//! answering. The model calls some of these only on paths the transcription does not reach,
//! which is why they are tested here and not through a claim.

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use hauv_verify::exact::field::modulus;
use hauv_verify::exact::{FJet, Fp, fjet};
use nalgebra::{ComplexField, RealField, SimdValue};
use num_traits::{FromPrimitive, One, Signed, Zero};
use simba::scalar::SubsetOf;

/// A field element that is not a known constant (an exact residue, as a sampled point is).
fn elem(x: u64) -> FJet {
    FJet::exact(Fp::new(x))
}

/// A sampled jet: value `c0`, derivative `c1` (not a constant).
fn jet(c0: u64, c1: u64) -> FJet {
    FJet::sampled([Fp::new(c0), Fp::new(c1), Fp::ZERO, Fp::ZERO], Fp::new(5))
}

/// Runs `f` from a clean status and returns its result with the operation it recorded.
fn recorded<R>(f: impl FnOnce() -> R) -> (R, Option<&'static str>) {
    fjet::reset();
    let r = f();
    (r, fjet::status().not_rational)
}

#[test]
fn display_shows_a_constant_as_its_number_and_anything_else_as_a_residue() {
    assert_eq!(FJet::constant(2.5).to_string(), "2.5");
    assert_eq!(FJet::constant(-3.0).to_string(), "-3");
    assert_eq!(elem(7).to_string(), format!("7 (mod {})", modulus()));
}

#[test]
fn constants_are_ordered_as_their_numbers_and_nothing_else_is() {
    let (a, b) = (FJet::constant(1.0), FJet::constant(2.0));
    let (r, op) = recorded(|| (a < b, b > a, a.partial_cmp(&a)));
    assert_eq!(r, (true, true, Some(std::cmp::Ordering::Equal)));
    assert_eq!(op, None, "comparing two constants is exact");
    let (r, op) = recorded(|| elem(1).partial_cmp(&elem(2)));
    assert_eq!(r, Some(std::cmp::Ordering::Equal)); // a stand-in
    assert_eq!(op, Some("an order comparison"));
}

#[test]
fn zero_is_the_constant_zero_only() {
    assert!(FJet::zero().is_zero() && FJet::constant(0.0).is_zero() && elem(0).is_zero());
    assert!(!FJet::one().is_zero() && !FJet::constant(-2.0).is_zero() && !elem(3).is_zero());
    // a sampled entry is a variable (degree ≥ 1): not zero even where it is 0 at the point,
    // so that nothing generic skips it as structurally zero
    assert!(!jet(0, 1).is_zero() && !jet(0, 0).is_zero());
}

#[test]
fn primitives_convert_exactly() {
    let p = modulus();
    let m3 = FJet::from_i64(-3).expect("an integer is a field element");
    assert_eq!((m3.value(), m3.konst), (Fp::new(p - 3), Some(-3.0)));
    let five = FJet::from_u64(5).unwrap();
    assert_eq!((five.value(), five.konst), (Fp::new(5), Some(5.0)));
    let half = FJet::from_f64(0.5).unwrap();
    assert_eq!(half.konst, Some(0.5));
    assert_eq!((half * FJet::constant(2.0)).value(), Fp::ONE);
    // one more than the largest f64 integer the field holds exactly is still exact
    let big = FJet::from_u64(1 << 40).unwrap();
    assert_eq!(big.value(), Fp::new(1 << 40));
}

#[test]
fn a_sign_has_no_meaning_in_the_field_and_is_recorded() {
    for (f, name) in [
        (
            (|x: &FJet| x.is_positive()) as fn(&FJet) -> bool,
            "is_positive",
        ),
        (|x: &FJet| x.is_negative(), "is_negative"),
        (|x: &FJet| x.is_sign_positive(), "is_sign_positive"),
        (|x: &FJet| x.is_sign_negative(), "is_sign_negative"),
    ] {
        let (_, op) = recorded(|| f(&FJet::constant(2.0)));
        assert_eq!(op, Some("a sign test"), "{name}");
        let (_, op) = recorded(|| f(&elem(2)));
        assert_eq!(op, Some("a sign test"), "{name}");
    }
    // and the stand-in answers are the documented ones
    fjet::reset();
    assert!(!elem(2).is_positive() && !elem(2).is_negative());
}

#[test]
fn approximate_equality_is_exact_equality_of_every_coefficient() {
    let (a, b) = (jet(4, 9), jet(4, 10));
    let eps = FJet::constant(1e6); // ignored: there is no distance in GF(p)
    assert!(a.abs_diff_eq(&a, eps) && a.relative_eq(&a, eps, eps) && a.ulps_eq(&a, eps, 7));
    // the same value with another derivative is another jet
    assert!(!a.abs_diff_eq(&b, eps) && !a.relative_eq(&b, eps, eps) && !a.ulps_eq(&b, eps, 7));
    assert!(!elem(4).abs_diff_eq(&elem(5), eps));
    assert_eq!(FJet::default_max_ulps(), 0);
    assert!(FJet::default_epsilon().is_zero() && FJet::default_max_relative().is_zero());
    // approx's macros use them
    approx::assert_relative_eq!(elem(4) * elem(2), elem(8));
}

#[test]
fn one_lane_simd_replace_and_select() {
    let mut x = elem(3);
    x.replace(0, elem(11));
    assert_eq!(x.value(), Fp::new(11));
    assert_eq!(FJet::LANES, 1);
    assert_eq!(x.extract(0).value(), Fp::new(11));
    assert_eq!(elem(1).select(true, elem(2)).value(), Fp::ONE);
    assert_eq!(elem(1).select(false, elem(2)).value(), Fp::new(2));
}

#[test]
fn converting_to_floats_succeeds_only_for_known_constants() {
    // FJet ⊂ FJet: always
    assert!(<FJet as SubsetOf<FJet>>::is_in_subset(&elem(5)));
    // f64: a constant is its number; a residue is no float (NaN if forced)
    assert!(<f64 as SubsetOf<FJet>>::is_in_subset(&FJet::constant(2.5)));
    assert!(!<f64 as SubsetOf<FJet>>::is_in_subset(&elem(5)));
    assert_eq!(
        <f64 as SubsetOf<FJet>>::from_superset_unchecked(&FJet::constant(2.5)),
        2.5
    );
    assert!(<f64 as SubsetOf<FJet>>::from_superset_unchecked(&elem(5)).is_nan());
    // what the model's float guards call
    assert_eq!(
        nalgebra::try_convert::<FJet, f64>(FJet::constant(-0.75)),
        Some(-0.75)
    );
    assert_eq!(nalgebra::try_convert::<FJet, f64>(elem(5)), None);
    // f32: only constants an f32 holds exactly
    assert!(<f32 as SubsetOf<FJet>>::is_in_subset(&FJet::constant(0.5)));
    assert!(!<f32 as SubsetOf<FJet>>::is_in_subset(&FJet::constant(0.1)));
    assert!(!<f32 as SubsetOf<FJet>>::is_in_subset(&elem(5)));
    assert_eq!(
        <f32 as SubsetOf<FJet>>::from_superset_unchecked(&FJet::constant(-1.25)),
        -1.25f32
    );
    assert!(<f32 as SubsetOf<FJet>>::from_superset_unchecked(&elem(5)).is_nan());
}

#[test]
fn the_field_operations_of_complex_field_are_exact() {
    let (three, five) = (elem(3), elem(5));
    let ((sq, sc, un, re), op) = recorded(|| {
        (
            three.modulus_squared(),
            three.scale(five),
            FJet::constant(15.0).unscale(five),
            five.recip() * five,
        )
    });
    assert_eq!(op, None);
    assert_eq!(sq.value(), Fp::new(9));
    assert_eq!(sc.value(), Fp::new(15));
    assert_eq!(un.value(), Fp::new(3));
    assert_eq!(re.value(), Fp::ONE);
    assert_eq!(three.mul_add(five, elem(2)).value(), Fp::new(17));
    // the derivative goes along: d/dt (x·x) = 2·x·ẋ
    let x = jet(3, 1);
    assert_eq!(x.modulus_squared().ddt().value(), Fp::new(6));
}

#[test]
fn trigonometry_of_an_angle_is_exact_and_tan_is_sine_over_cosine() {
    // a sampled angle θ with θ̇ = 1: cos and sin are rational in the circle parameter
    let th = FJet::sampled([Fp::new(2), Fp::ONE, Fp::ZERO, Fp::ZERO], Fp::new(5));
    let ((t, s, c, sc), op) = recorded(|| (th.tan(), th.sin(), th.cos(), th.sin_cos()));
    assert_eq!(op, None, "an angle's trigonometry is rational");
    assert_eq!((t * c).value(), s.value());
    assert_eq!((sc.0.value(), sc.1.value()), (s.value(), c.value()));
    assert_eq!((s * s + c * c).value(), Fp::ONE);
    // d/dt tan θ = θ̇ / cos² θ
    assert_eq!((t.ddt() * c * c).value(), Fp::ONE);
}

#[test]
fn integer_powers_are_exact_and_other_powers_are_recorded() {
    let x = elem(3);
    let (r, op) = recorded(|| {
        (
            x.powi(3),
            x.powf(FJet::constant(2.0)),
            x.powc(FJet::constant(-1.0)),
        )
    });
    assert_eq!(op, None);
    assert_eq!(r.0.value(), Fp::new(27));
    assert_eq!(r.1.value(), Fp::new(9));
    assert_eq!((r.2 * x).value(), Fp::ONE);
    for n in [FJet::constant(0.5), FJet::constant(65.0), elem(2)] {
        let (_, op) = recorded(|| x.powf(n));
        assert_eq!(op, Some("a power with a non-integer exponent"));
    }
    // 64 is the largest exponent taken exactly
    let (r, op) = recorded(|| FJet::constant(2.0).powf(FJet::constant(64.0)));
    assert_eq!((r.value(), op), (Fp::new(2).pow(64), None));
}

#[test]
fn real_parts_and_bounds_of_constants() {
    let x = elem(6);
    assert_eq!(FJet::from_real(x).value(), x.value());
    assert_eq!(x.real().value(), x.value());
    assert!(x.imaginary().is_zero());
    assert_eq!(x.conjugate().value(), x.value());
    assert!(x.is_finite());
    let (a, b) = (FJet::constant(-1.5), FJet::constant(4.0));
    let (r, op) = recorded(|| {
        (
            RealField::max(a, b).konst,
            RealField::min(a, b).konst,
            FJet::constant(7.0).clamp(a, b).konst,
            FJet::constant(-7.0).clamp(a, b).konst,
            FJet::constant(1.0).clamp(a, b).konst,
        )
    });
    assert_eq!(op, None);
    assert_eq!(r, (Some(4.0), Some(-1.5), Some(4.0), Some(-1.5), Some(1.0)));
    for (f, name) in [
        (
            (|u, v| RealField::max(u, v)) as fn(FJet, FJet) -> FJet,
            "max",
        ),
        (|u, v| RealField::min(u, v), "min"),
    ] {
        let (_, op) = recorded(|| f(elem(1), b));
        assert_eq!(op, Some(name));
    }
    assert!(FJet::min_value().is_none() && FJet::max_value().is_none());
}

#[test]
fn a_square_root_is_recorded_whichever_way_it_is_asked_for() {
    let (r, op) = recorded(|| elem(4).try_sqrt());
    // `Some` of the stand-in: a `None` would let generic code take another branch silently
    assert_eq!((r.map(|x| x.value()), op), (Some(Fp::ZERO), Some("sqrt")));
    let (r, op) = recorded(|| elem(4).sqrt());
    assert_eq!((r.value(), op), (Fp::ZERO, Some("sqrt")));
}
