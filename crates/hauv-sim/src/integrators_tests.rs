//! The integrators against mathematics they must satisfy, not against themselves:
//!
//! - the Dormand–Prince tableau against the nodes of the published method and the
//!   Butcher order conditions (all 17 trees of order ≤ 5 for the 5th-order weights, the 8 of
//!   order ≤ 4 for the embedded weights, which must *fail* the 5th-order quadrature condition
//!   or the error estimate would be zero);
//! - the one-step errors of RK4 and of both Dormand–Prince solutions against the exact
//!   solution $y = y_0 e^{\sin t - \sin t_0}$ of a nonlinear, time-varying equation: halving
//!   the step must divide them by $2^{p+1}$;
//! - the step-size controller against the error it must estimate on $\dot y = t^4$, where the
//!   embedded solution's error is exactly $-\tfrac{71}{270000} h^5$ (worked out with exact
//!   fractions from the published weights), so every accepted step, rejection and returned
//!   step size is known in advance.

use super::*;

type V2 = SVector<f64, 2>;

/// The nodes $c_i$ of Dormand & Prince (1980), typed from the published method.
const NODES: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// The 7×7 stage matrix $a_{ij}$ (stage 0 uses no other stage, and no stage uses the last).
fn a(i: usize, j: usize) -> f64 {
    if i == 0 || j == 6 { 0.0 } else { A[i - 1][j] }
}

fn dot(b: &[f64; 7], v: &[f64; 7]) -> f64 {
    b.iter().zip(v).map(|(x, y)| x * y).sum()
}

fn times_a(v: &[f64; 7]) -> [f64; 7] {
    std::array::from_fn(|i| (0..7).map(|j| a(i, j) * v[j]).sum())
}

fn times(u: &[f64; 7], v: &[f64; 7]) -> [f64; 7] {
    std::array::from_fn(|i| u[i] * v[i])
}

/// The Butcher order conditions $\Phi(t) = 1/\gamma(t)$ of the rooted trees of order 1 to
/// `order` (1, 1, 2, 4, 9 trees), as (name, Φ, 1/γ).
fn order_conditions(b: &[f64; 7], order: usize) -> Vec<(&'static str, f64, f64)> {
    let one = [1.0; 7];
    let c = NODES;
    let c2 = times(&c, &c);
    let c3 = times(&c2, &c);
    let ac = times_a(&c);
    let mut out = vec![("Σb", dot(b, &one), 1.0)];
    if order >= 2 {
        out.push(("Σbc", dot(b, &c), 1.0 / 2.0));
    }
    if order >= 3 {
        out.push(("Σbc²", dot(b, &c2), 1.0 / 3.0));
        out.push(("ΣbAc", dot(b, &ac), 1.0 / 6.0));
    }
    if order >= 4 {
        out.push(("Σbc³", dot(b, &c3), 1.0 / 4.0));
        out.push(("Σb·c·Ac", dot(b, &times(&c, &ac)), 1.0 / 8.0));
        out.push(("ΣbAc²", dot(b, &times_a(&c2)), 1.0 / 12.0));
        out.push(("ΣbAAc", dot(b, &times_a(&ac)), 1.0 / 24.0));
    }
    if order >= 5 {
        let aac = times_a(&ac);
        out.push(("Σbc⁴", dot(b, &times(&c3, &c)), 1.0 / 5.0));
        out.push(("Σb·c²·Ac", dot(b, &times(&c2, &ac)), 1.0 / 10.0));
        out.push(("Σb·c·Ac²", dot(b, &times(&c, &times_a(&c2))), 1.0 / 15.0));
        out.push(("Σb·c·AAc", dot(b, &times(&c, &aac)), 1.0 / 30.0));
        out.push(("Σb(Ac)²", dot(b, &times(&ac, &ac)), 1.0 / 20.0));
        out.push(("ΣbAc³", dot(b, &times_a(&c3)), 1.0 / 20.0));
        out.push(("ΣbA(c·Ac)", dot(b, &times_a(&times(&c, &ac))), 1.0 / 40.0));
        out.push(("ΣbAAc²", dot(b, &times_a(&times_a(&c2))), 1.0 / 60.0));
        out.push(("ΣbAAAc", dot(b, &times_a(&aac)), 1.0 / 120.0));
    }
    out
}

// Entries of A reach 11.6 and sums have up to 7 terms of products of three or four of them:
// a few hundred roundings of numbers ≲ 10, so 1e-13 absolute.
const TABLEAU_TOL: f64 = 1e-13;

#[test]
fn the_stage_rows_sum_to_the_published_nodes() {
    for (i, &ci) in NODES.iter().enumerate() {
        let row: f64 = (0..7).map(|j| a(i, j)).sum();
        assert!(
            (row - ci).abs() < TABLEAU_TOL,
            "stage {i}: Σa = {row}, c = {ci}"
        );
    }
    // FSAL: the last stage is evaluated at the 5th-order solution
    for j in 0..6 {
        assert_eq!(A[5][j], B5[j], "a₇ⱼ = bⱼ at j = {j}");
    }
    assert_eq!(B5[6], 0.0);
}

#[test]
fn the_weights_meet_the_order_conditions_of_a_5_4_pair() {
    for (tree, phi, target) in order_conditions(&B5, 5) {
        assert!(
            (phi - target).abs() < TABLEAU_TOL,
            "5th-order weights, {tree}: {phi} ≠ {target}"
        );
    }
    for (tree, phi, target) in order_conditions(&B4, 4) {
        assert!(
            (phi - target).abs() < TABLEAU_TOL,
            "4th-order weights, {tree}: {phi} ≠ {target}"
        );
    }
    // the embedded weights are only 4th order: Σ b̂ c⁴ − 1/5 = −71/270000 exactly
    let b4c4 = dot(&B4, &std::array::from_fn(|i| NODES[i].powi(4)));
    assert!((b4c4 - 0.2 - E4).abs() < TABLEAU_TOL, "{}", b4c4 - 0.2);
}

/// $\Sigma_j \hat b_j c_j^4 - 1/5$ for the published embedded weights, in exact fractions:
/// the 4th-order solution of $\dot y = t^4$ over one step $h$ is off by $E_4 h^5$, whatever
/// the step's start (lower powers of $t$ are integrated exactly).
const E4: f64 = -71.0 / 270_000.0;

/// $\dot t = 1$, $\dot y = \cos(t)\,y$: nonlinear in the state, time-varying, with the exact
/// solution $y(t) = y_0 e^{\sin t - \sin t_0}$.
fn wave(x: &V2) -> Result<V2, ()> {
    Ok(V2::new(1.0, x[0].cos() * x[1]))
}

fn exact_wave(t0: f64, y0: f64, t: f64) -> f64 {
    y0 * (t.sin() - t0.sin()).exp()
}

/// One-step error of a method on `wave` from t0 = 0.3, y0 = 1.7.
fn one_step_error(method: impl Fn(&V2, f64) -> V2, h: f64) -> f64 {
    let x = method(&V2::new(0.3, 1.7), h);
    assert!(
        (x[0] - (0.3 + h)).abs() < 1e-15,
        "the clock is integrated exactly"
    );
    (x[1] - exact_wave(0.3, 1.7, 0.3 + h)).abs()
}

/// The ratio of the one-step errors at h and h/2: 2^(p+1) for a method of order p.
fn halving_ratio(method: impl Fn(&V2, f64) -> V2, h: f64) -> f64 {
    one_step_error(&method, h) / one_step_error(&method, h / 2.0)
}

// The ratios are asymptotic: at these steps the next term of the local error (one power of
// h higher) still moves them by up to about 15 %, so each is asserted within ±25 % of
// 2^(p+1) — far from the 2^p of a method one order lower.
#[test]
fn one_step_errors_shrink_at_each_methods_order() {
    let rk4 = |x: &V2, h: f64| rk4_step(&wave, x, h).unwrap();
    let dp5 = |x: &V2, h: f64| pair_step(&wave, x, h).unwrap().0;
    let dp4 = |x: &V2, h: f64| pair_step(&wave, x, h).unwrap().1;
    for (name, ratio, p) in [
        ("RK4", halving_ratio(rk4, 0.1), 4),
        ("Dormand–Prince 5", halving_ratio(dp5, 0.2), 5),
        ("Dormand–Prince 4 (embedded)", halving_ratio(dp4, 0.1), 4),
    ] {
        let expected = 2f64.powi(p + 1);
        assert!(
            (ratio / expected - 1.0).abs() < 0.25,
            "{name}: error ratio {ratio}, expected ≈ {expected}"
        );
    }
}

/// $\dot t = 1$, $\dot y = t^4$.
fn quartic(x: &V2) -> Result<V2, ()> {
    Ok(V2::new(1.0, x[0].powi(4)))
}

/// `atol` (with rtol = 0) that makes the error norm of a step of size `h` equal `err`: the
/// clock's two solutions agree (to rounding), so the norm is |E₄| h⁵ / atol / √2.
fn atol_for(err: f64, h: f64) -> f64 {
    E4.abs() * h.powi(5) / (err * 2f64.sqrt())
}

fn tol(atol: f64, rtol: f64, max_steps: usize) -> Tolerances {
    Tolerances {
        rtol,
        atol,
        max_steps,
    }
}

type Outcome = Result<(V2, usize), StepError<()>>;

/// `dopri` on ẏ = t⁴ from `x0` at t = 0 to 1, first trying `h0`: the outcome and the h it
/// returns.
fn on_quartic(x0: V2, h0: f64, tol: Tolerances) -> (Outcome, f64) {
    let mut h = h0;
    let r = dopri(&quartic, &x0, 0.0, 1.0, tol, &mut h);
    (r, h)
}

/// The controller's step factor for an error norm (documented: 0.9·err^(−1/5) in [0.2, 5]).
fn factor(err: f64) -> f64 {
    (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
}

// The error norm is |y₅ − y₄| / atol, a difference of two sums ≈ 1/5 that cancel to
// 2.6e-4 (a loss of ~10 bits): 1e-11 relative covers it, and the step factor is a 5th root.
const CONTROL_TOL: f64 = 1e-11;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= CONTROL_TOL * b.abs().max(1.0)
}

#[test]
fn a_step_within_tolerance_is_accepted_and_sets_the_next_step() {
    // err = 0.7 on the one step from 0 to 1: accepted, and the next step is h·0.9·0.7^(−1/5)
    // (< h). The same when the first step tried (10) is longer than the interval: the clipped
    // step still shrinks h because its factor is below 1.
    for h0 in [1.0, 10.0] {
        let (r, h) = on_quartic(V2::zeros(), h0, tol(atol_for(0.7, 1.0), 0.0, 1));
        let (x, steps) = r.unwrap();
        assert_eq!(steps, 1);
        assert!(close(x[0], 1.0) && close(x[1], 0.2), "{x}");
        assert!(
            close(h, factor(0.7)),
            "h0 = {h0}: h = {h}, expected {}",
            factor(0.7)
        );
    }
}

#[test]
fn a_rejected_step_is_retried_shorter_and_the_last_clipped_step_keeps_h() {
    // err(1) = 2: rejected, h₁ = 0.9·2^(−1/5); err(h₁) = 2h₁⁵ < 1: accepted at t = h₁, with
    // h₂ = h₁·factor(2h₁⁵); the last step 1 − h₁ < h₂ is clipped, with a factor above 1, so
    // h stays h₂. Three attempts, two accepted steps.
    let run =
        |max_steps: usize| on_quartic(V2::zeros(), 1.0, tol(atol_for(2.0, 1.0), 0.0, max_steps));
    let h1 = factor(2.0);
    let h2 = h1 * factor(2.0 * h1.powi(5));
    assert!(1.0 - h1 < h2 && factor(2.0 * (1.0 - h1).powi(5)) > 1.0);
    let (r, h) = run(3);
    let (x, steps) = r.unwrap();
    assert_eq!(steps, 2);
    assert!(close(x[0], 1.0) && close(x[1], 0.2), "{x}");
    assert!(close(h, h2), "h = {h}, expected {h2}");
    // one attempt fewer: stopped at the third, where the second step ended
    match run(2) {
        (Err(StepError::TooManySteps { t }), _) => assert!(close(t, h1), "t = {t}"),
        (r, _) => panic!("expected TooManySteps, found {r:?}"),
    }
}

#[test]
fn an_exact_step_grows_h_fivefold_unless_it_was_clipped() {
    // ẏ = 0: every error is 0, so the factor is the upper clamp 5; the second step (0.75) is
    // clipped at t₁ and leaves h at 5 × 0.25. All in exact binary arithmetic.
    let zero = |_: &SVector<f64, 1>| Ok::<_, ()>(SVector::<f64, 1>::zeros());
    let mut h = 0.25;
    let (x, steps) = dopri(
        &zero,
        &SVector::<f64, 1>::new(3.0),
        0.0,
        1.0,
        tol(1e-9, 1e-9, 2),
        &mut h,
    )
    .unwrap();
    assert_eq!((x[0], steps, h), (3.0, 2, 1.25));
}

#[test]
fn a_large_error_shrinks_h_by_the_lower_clamp() {
    // err(1) = 10⁶: 0.9·err^(−1/5) = 0.057 is clamped to 0.2. One attempt allowed, so the call
    // stops at the second with h = 0.2 exactly.
    let (r, h) = on_quartic(V2::zeros(), 1.0, tol(atol_for(1e6, 1.0), 0.0, 1));
    assert!(
        matches!(r, Err(StepError::TooManySteps { t: 0.0 })),
        "{r:?}"
    );
    assert_eq!(h, 0.2);
}

#[test]
fn the_error_is_relative_to_the_larger_of_the_old_and_new_state() {
    // y₀ = 10: the scale of y's error is atol + rtol·max(|y₀|, |y₅|) = atol + 10.2 rtol. Choose
    // rtol so that the norm is 0.7 with atol = 10⁻⁵, and read the norm back from the step
    // factor. (The clock's scale atol + rtol·1 makes its rounding-level error negligible.)
    let atol = 1e-5;
    let scale = E4.abs() / (0.7 * 2f64.sqrt());
    let rtol = (scale - atol) / 10.2;
    let (r, h) = on_quartic(V2::new(0.0, 10.0), 1.0, tol(atol, rtol, 1));
    let (x, steps) = r.unwrap();
    assert_eq!(steps, 1);
    assert!(close(x[1], 10.2), "{x}");
    assert!(close(h, factor(0.7)), "h = {h}, expected {}", factor(0.7));
}

#[test]
fn a_step_below_its_floor_is_an_error_where_it_happened() {
    // A right-hand side that is NaN everywhere: every error norm is NaN, which rejects the
    // step with the smallest factor 0.2, from h = 4 on [1, 5]. The floor is 10⁻¹²·(5 − 1):
    // 4·0.2¹⁸ = 1.05e-12 is the first h below it, so the 18th attempt fails; with 17 attempts
    // allowed, the attempt bound is met first.
    let nan = |_: &V2| Ok::<_, ()>(V2::repeat(f64::NAN));
    let run = |max_steps: usize| {
        let mut h = 4.0;
        let r = dopri(
            &nan,
            &V2::new(1.0, 0.0),
            1.0,
            5.0,
            tol(1e-9, 1e-9, max_steps),
            &mut h,
        );
        (r, h)
    };
    assert!(4.0 * 0.2f64.powi(17) > 4e-12 && 4.0 * 0.2f64.powi(18) < 4e-12);
    for max_steps in [18, 1000] {
        let (r, h) = run(max_steps);
        assert!(
            matches!(r, Err(StepError::StepTooSmall { t: 1.0 })),
            "{r:?}"
        );
        assert!(close(h, 4.0 * 0.2f64.powi(18)), "h = {h}");
    }
    let (r, h) = run(17);
    assert!(
        matches!(r, Err(StepError::TooManySteps { t: 1.0 })),
        "{r:?}"
    );
    assert!(close(h / 4.0 / 0.2f64.powi(17), 1.0), "h = {h}");
}

#[test]
fn the_global_error_follows_the_tolerance() {
    // 10 s of ẏ = cos(t)·y at rtol = 10⁻⁹: tolerance proportionality puts the global error
    // at a small multiple of rtol·|y| (|y| ≤ e here); 100 × allows for the accumulation over
    // the steps. A tighter tolerance takes more steps and is more accurate.
    let mut last = (f64::INFINITY, 0);
    for rtol in [1e-6, 1e-9] {
        let mut h = 0.1;
        let (x, steps) = dopri(
            &wave,
            &V2::new(0.0, 1.0),
            0.0,
            10.0,
            tol(1e-12, rtol, 100_000),
            &mut h,
        )
        .unwrap();
        let err = (x[1] - exact_wave(0.0, 1.0, 10.0)).abs();
        assert!(err < 100.0 * rtol * 1f64.exp(), "rtol {rtol}: error {err}");
        assert!(
            err < last.0 && steps > last.1,
            "rtol {rtol}: {err}, {steps}"
        );
        last = (err, steps);
    }
}

#[test]
fn a_failing_right_hand_side_stops_the_step() {
    let fail = |x: &V2| {
        if x[0] > 0.5 {
            Err("past 0.5")
        } else {
            Ok(V2::new(1.0, 0.0))
        }
    };
    let mut h = 0.25;
    let r = dopri(&fail, &V2::zeros(), 0.0, 1.0, tol(1e-9, 1e-9, 100), &mut h);
    assert_eq!(r, Err(StepError::Rhs("past 0.5")));
    assert_eq!(rk4_step(&fail, &V2::new(0.4, 0.0), 0.2), Err("past 0.5"));
}
