//! The solver on systems whose every iterate is known by hand. Linear equations $r(z) = z$
//! with a Jacobian chosen on purpose ($J = kI$, exact or not) make each Newton step
//! $\Delta = -z/k$ exact in binary arithmetic, so iterates, residuals and counts are exact.

use super::*;
use std::cell::Cell;

/// $r(z) = z$ in 8 unknowns, with the Jacobian $kI$, counting evaluations.
fn linear(k: f64, calls: &Cell<usize>) -> impl Fn(&[f64]) -> Result<Equations, ()> + '_ {
    move |z: &[f64]| {
        calls.set(calls.get() + 1);
        let mut r = [0.0; 8];
        r.copy_from_slice(z);
        let mut j = faer::Mat::<f64>::zeros(8, 8);
        for i in 0..8 {
            j[(i, i)] = k;
        }
        Ok((r, j))
    }
}

/// The rank threshold is relative: 1e-10 of the largest singular value (here 100), so a
/// singular value of 1e-9 is a direction the equations do not see and gets no step.
#[test]
fn the_step_drops_singular_values_below_1e_10_of_the_largest() {
    let mut j = faer::Mat::<f64>::zeros(8, 8);
    for i in 0..8 {
        j[(i, i)] = if i == 7 { 1e-9 } else { 100.0 };
    }
    let r = [1.0; 8];
    let (dz, rank) = step(&j, &r, &[1.0; 8]).unwrap();
    assert_eq!(rank, 7);
    assert_eq!(dz[7], 0.0);
    // the kept directions: −r/σ exactly (a diagonal J's SVD is exact up to a sign)
    for d in &dz[..7] {
        assert!((d + 0.01).abs() < 1e-15, "{dz:?}");
    }
    // scaling the unknowns leaves a full-rank direction's step as it is: S·(JS)⁺ = J⁻¹
    let (dz2, _) = step(&j, &r, &[2.0; 8]).unwrap();
    assert!((dz2[0] + 0.01).abs() < 1e-15, "{dz2:?}");
}

/// Equations that see no unknown at all: rank 0 and no step (not a division by zero).
#[test]
fn a_zero_jacobian_gives_rank_0_and_no_step() {
    let j = faer::Mat::<f64>::zeros(8, 7);
    let (dz, rank) = step(&j, &[1.0; 8], &[1.0; 7]).unwrap();
    assert_eq!(rank, 0);
    assert!(dz.iter().all(|d| *d == 0.0), "{dz:?}");
}

/// The exact Jacobian converges at once on linear equations: one step, one candidate.
#[test]
fn linear_equations_take_one_full_step() {
    let calls = Cell::new(0);
    let o = solve(linear(1.0, &calls), vec![0.5; 8], &[1.0; 8]).unwrap();
    assert!(o.converged());
    assert_eq!((o.iterations, o.rank, calls.get()), (1, 8, 2));
    assert!(o.z.iter().all(|v| *v == 0.0), "{:?}", o.z);
}

/// A step that lowers the residual by 1 % only (J = 100 I for r = z) is always accepted and
/// never converges: Newton stops at exactly [`MAX_ITER`] iterations, at 0.99⁶⁰ of the start.
#[test]
fn newton_stops_at_max_iter() {
    let calls = Cell::new(0);
    let o = solve(linear(100.0, &calls), vec![1.0; 8], &[1.0; 8]).unwrap();
    assert!(!o.converged());
    assert_eq!(o.iterations, MAX_ITER);
    assert_eq!(
        calls.get(),
        1 + MAX_ITER,
        "one candidate per step: t = 1 every time"
    );
    // 60 multiplications by 0.99, each rounded: within 60 ε relative
    let expected = 0.99f64.powi(MAX_ITER as i32);
    assert!(
        (o.residual - expected).abs() < 60.0 * f64::EPSILON,
        "{}",
        o.residual
    );
}

/// A candidate no better than the iterate is refused: with J = ½ I the full step lands on
/// −z, whose residual is the same, so the line search halves to t = ½, which is the root.
/// (Accepting the tie would swing between ±z until the iteration bound.)
#[test]
fn a_step_must_lower_the_residual_strictly() {
    let calls = Cell::new(0);
    let o = solve(linear(0.5, &calls), vec![0.25; 8], &[1.0; 8]).unwrap();
    assert!(o.converged(), "residual {}", o.residual);
    assert_eq!((o.iterations, calls.get()), (1, 3));
    assert!(o.z.iter().all(|v| *v == 0.0), "{:?}", o.z);
}

/// A Jacobian of the wrong sign makes every fraction worse: the line search tries
/// t = 1, ½, …, 2⁻¹³ (the last above 1e-4), 14 candidates, then Newton gives up where it is.
#[test]
fn no_descent_tries_14_fractions_and_stops_where_it_is() {
    let calls = Cell::new(0);
    let o = solve(linear(-1.0, &calls), vec![0.25; 8], &[1.0; 8]).unwrap();
    assert!(!o.converged());
    assert_eq!((o.iterations, calls.get()), (1, 1 + 14));
    assert_eq!(o.z, vec![0.25; 8]);
    assert_eq!(o.residual, 0.25);
}

/// A model that fails at a candidate halves the step as a worse residual would; a model
/// that fails at the start is the solver's error.
#[test]
fn a_failed_evaluation_halves_the_step_and_a_failed_start_is_an_error() {
    let calls = Cell::new(0);
    let exact = linear(1.0, &calls);
    // r = z − 1 on z ≤ 0.75, the model undefined beyond: from 0, t = 1 (z = 1) fails,
    // t = ½ (z = ½) is taken, then the next full step (z = 1) fails again and its half
    // (z = ¾) is taken, …
    let bounded = |z: &[f64]| {
        if z[0] > 0.75 {
            return Err(());
        }
        let (mut r, j) = exact(z)?;
        r.iter_mut().for_each(|v| *v -= 1.0);
        Ok((r, j))
    };
    let o = solve(bounded, vec![0.0; 8], &[1.0; 8]).unwrap();
    assert!(!o.converged());
    assert_eq!(
        o.z[0], 0.75,
        "the iterate moves to the edge of the model and stays"
    );
    assert_eq!(o.residual, 0.25);
    let fails = |_: &[f64]| -> Result<Equations, &str> { Err("no model here") };
    assert_eq!(
        solve(fails, vec![0.0; 8], &[1.0; 8]).err(),
        Some("no model here")
    );
}

/// NaN is never within the tolerance, and any NaN residual makes the largest one NaN.
#[test]
fn a_nan_residual_is_not_converged() {
    let mut r = [0.0; 8];
    r[3] = f64::NAN;
    assert!(max_abs(&r).is_nan());
    assert_eq!(max_abs(&[1.0, -3.0, 2.0]), 3.0);
}
