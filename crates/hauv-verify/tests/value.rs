//! The float path's entries, operation by operation: each value with its magnitude (the
//! bound on the size of the terms that produced it, which sets the rounding tolerance), on
//! numbers worked out by hand. A magnitude that came out too small would let rounding pass
//! for a failure; one too large would hide a real one.

use hauv_verify::Pos;
use hauv_verify::matrix::{Entry, Mat};
use hauv_verify::value::{Jet, Shape, Value, jabs, jdot};
use num_dual::DualNum;

type E = (Jet, Jet);

fn e(v: f64, m: f64) -> E {
    (Jet::from_re(v), Jet::from_re(m))
}

fn re(x: E) -> (f64, f64) {
    (x.0.re, x.1.re)
}

#[test]
fn each_operation_carries_its_magnitude() {
    assert_eq!(re(e(2.0, 3.0).add(e(5.0, 7.0))), (7.0, 10.0));
    // a difference keeps the sum of the magnitudes: cancellation does not shrink it
    assert_eq!(re(e(2.0, 3.0).sub(e(5.0, 7.0))), (-3.0, 10.0));
    assert_eq!(re(e(2.0, 3.0).mul(e(5.0, 7.0))), (10.0, 21.0));
    // q = 6/2 = 3, magnitude 3/|2| + |3|·4/|2| = 7.5 (no magnitude 1, where · and / agree)
    assert_eq!(re(e(6.0, 3.0).div(e(2.0, 4.0))), (3.0, 7.5));
    assert_eq!(re(e(6.0, 3.0).div(e(-2.0, 4.0))), (-3.0, 7.5));
    assert_eq!(re(e(2.0, 3.0).neg()), (-2.0, 3.0));
    assert_eq!(re(e(-2.0, 3.0).abs()), (2.0, 3.0));
    assert_eq!(re(e(2.0, 3.0).abs()), (2.0, 3.0));
    // x³ at 2 with magnitude 2: 8, and |8| + |3·2²|·2 = 32
    assert_eq!(re(e(2.0, 2.0).powf(3.0)), (8.0, 32.0));
    // a smooth function: |f(x)| + |f'(x)|·mag(x); exp at 0 with magnitude 3: 1 + 1·3
    let (v, m) = hauv_verify::value::apply(
        Jet::from_re(0.0),
        Jet::from_re(3.0),
        |x| x.exp(),
        |x| x.exp(),
    );
    assert_eq!((v.re, m.re), (1.0, 4.0));
    let (v, m) =
        hauv_verify::value::apply(Jet::from_re(2.0), Jet::from_re(3.0), |x| x * x, |x| x * 2.0);
    assert_eq!((v.re, m.re), (4.0, 16.0));
    assert_eq!(re(e(4.0, 9.0).sqrt_norm()), (2.0, 3.0));
    assert_eq!(re(<E as Entry>::constant(-1.5)), (-1.5, 1.5));
    assert_eq!(
        re(<E as Entry>::pi()),
        (std::f64::consts::PI, std::f64::consts::PI)
    );
    assert_eq!(e(-1.5, 2.0).as_f64(), Some(-1.5));
    // lifting takes the absolute value of every coefficient of the jet
    let t = Jet::new(-1.0, 2.0, -3.0, 4.0);
    let l = <E as Entry>::lift(t);
    assert_eq!((l.0, l.1), (t, Jet::new(1.0, 2.0, 3.0, 4.0)));
    assert_eq!(l.lower(), t);
    assert_eq!(jabs(t), Jet::new(1.0, 2.0, 3.0, 4.0));
    // d/dt shifts the coefficients of value and magnitude alike; the last is unknown
    let d = (Jet::new(1.0, 2.0, 3.0, 4.0), Jet::new(5.0, 6.0, 7.0, 8.0)).ddt();
    assert_eq!((d.0.re, d.0.v1, d.0.v2), (2.0, 3.0, 4.0));
    assert_eq!((d.1.re, d.1.v1, d.1.v2), (6.0, 7.0, 8.0));
    assert!(d.0.v3.is_nan() && jdot(t).v3.is_nan());
    // a jet's derivatives go through the operations (x(t) = 1 + t, y(t) = 2 − t: (xy)˙ = 1)
    let x = (Jet::new(1.0, 1.0, 0.0, 0.0), Jet::from_re(1.0));
    let y = (Jet::new(2.0, -1.0, 0.0, 0.0), Jet::from_re(2.0));
    let p = x.mul(y);
    assert_eq!((p.0.re, p.0.v1, p.0.v2), (2.0, 1.0, -2.0));
}

#[test]
fn the_inverse_carries_its_magnitude_and_refuses_a_singular_matrix() {
    let pos = Pos::default();
    // A = [1 2; 0 1], A⁻¹ = [1 −2; 0 1]; magnitude |A⁻¹| |A| |A⁻¹| + |A⁻¹| = [2 8; 0 2]
    let a = Value::from_jets(2, 2, [1.0, 2.0, 0.0, 1.0].map(Jet::from_re).to_vec());
    let inv = a.inverse(&pos).unwrap();
    assert_eq!(inv.re(), vec![1.0, -2.0, 0.0, 1.0]);
    let mag: Vec<f64> = inv.mag.iter().map(|m| m.re).collect();
    assert_eq!(mag, vec![2.0, 8.0, 0.0, 2.0]);
    let s = Value::from_jets(2, 2, [1.0, 2.0, 2.0, 4.0].map(Jet::from_re).to_vec());
    let err = s.inverse(&pos).unwrap_err().to_string();
    assert!(err.contains("singular"), "{err}");
}

#[test]
fn values_report_their_shape_size_and_largest_entry() {
    assert_eq!(Shape(1, 1).to_string(), "scalar");
    assert_eq!(Shape(3, 1).to_string(), "3-vector");
    assert_eq!(Shape(1, 3).to_string(), "1×3 matrix");
    assert_eq!(Shape(2, 3).to_string(), "2×3 matrix");
    let v = Value::from_jets(1, 3, [-4.0, 2.0, 3.0].map(Jet::from_re).to_vec());
    assert_eq!((v.rows(), v.cols(), v.max_abs()), (1, 3, 4.0));
    assert_eq!(re(v.get(0)), (-4.0, 4.0));
    // a NaN anywhere makes the largest entry NaN, first or last
    for vals in [[f64::NAN, 1.0], [1.0, f64::NAN]] {
        let v = Value::from_jets(2, 1, vals.map(Jet::from_re).to_vec());
        assert!(v.max_abs().is_nan(), "{vals:?}");
    }
    let f = Value::from_fn(2, 2, |i| e(i as f64, 2.0 * i as f64));
    assert_eq!(f.re(), vec![0.0, 1.0, 2.0, 3.0]);
    assert_eq!(f.mag[3].re, 6.0);
    assert!(f.as_float().is_some() && Value::from_float(f.clone()) == Some(f));
}
