//! Constraint generation's bookkeeping, which the public results cannot show (every path ends
//! at the full LP's optimum): when it runs, how many LPs it solves and how large they are.

use super::*;

/// Normalised Gaussian memberships of `z` for centres (-0.2, 0, 0.2), width 0.2 (the default).
fn rows(zs: &[f64]) -> Vec<f64> {
    let f = hauv_control::FuzzySettings::default();
    zs.iter()
        .flat_map(|z| {
            let mut q = [0.0; 3];
            f.q(*z, &mut q);
            q
        })
        .collect()
}

/// A deterministic, irregular run: z₂ sweeping ±0.5, d a smooth function of z₂ plus a
/// bounded wiggle that no three rules can follow (the minimax fit has a real support). The
/// rows are in the orthonormal basis of Q's columns, as [`chebyshev_of`] hands them to
/// [`generate`].
fn run(n: usize) -> (Vec<f64>, Vec<f64>) {
    let (q, d) = raw_run(n);
    let basis = Basis::of(&Samples { q: &q, d: &d, l: 3 }).unwrap();
    assert_eq!(basis.rank(), 3);
    (basis.u, d)
}

/// [`run`] in the memberships themselves.
fn raw_run(n: usize) -> (Vec<f64>, Vec<f64>) {
    let zs: Vec<f64> = (0..n)
        .map(|k| 0.5 * (0.013 * k as f64).sin() * (0.0021 * k as f64).cos())
        .collect();
    let ds: Vec<f64> = zs
        .iter()
        .enumerate()
        .map(|(k, z)| (3.0 * z).tanh() + 0.1 * (1.7 * k as f64).sin())
        .collect();
    (rows(&zs), ds)
}

/// Up to 256 samples the LP is solved at once, on every sample; one more and constraint
/// generation takes over, on a subset.
#[test]
fn the_direct_lp_stops_at_256_samples() {
    for (n, direct) in [(DIRECT_LP, true), (DIRECT_LP + 1, false)] {
        let (q, d) = run(n);
        let s = Samples { q: &q, d: &d, l: 3 };
        let (fit, rounds) = generate(&s).unwrap();
        if direct {
            assert_eq!(rounds, Rounds { lps: 1, rows: n });
        } else {
            assert!(rounds.rows < n, "{rounds:?}");
        }
        // the same optimum either way (clarabel's 1e-8 relative gap on |d| ≤ 1.1)
        assert!((fit.omega - lp(&s).unwrap().omega).abs() < 1e-6);
    }
}

/// On a long run constraint generation solves a few small LPs: the first on the seeds (an even
/// spread of 64 and least squares' 64 worst), each later one with at most 64 more samples;
/// MAX_ROUNDS (100) rounds would be the fallback to the full LP. The minimax optimum is
/// supported on L + 1 = 4 samples, so the subset must keep at least that many.
#[test]
fn constraint_generation_solves_few_small_lps() {
    for n in [300, 2000, 20_000] {
        let (q, d) = run(n);
        let s = Samples { q: &q, d: &d, l: 3 };
        let (fit, rounds) = generate(&s).unwrap();
        let full = lp(&s).unwrap();
        assert!(
            (fit.omega - full.omega).abs() < 1e-6,
            "{n}: {fit:?} {full:?}"
        );
        // the returned ω is the error over every sample, not only the subset's
        assert_eq!(fit.omega, s.max_error(&fit.beta));
        assert!(rounds.lps <= 5, "{n}: {rounds:?}");
        assert!(
            rounds.rows >= 4 && rounds.rows <= 2 * START + ADD * (rounds.lps - 1),
            "{n}: {rounds:?}"
        );
    }
}

/// Samples the subset's solution violates are added, the worst first: a run whose d has a
/// few narrow spikes that neither the seeds nor least squares' worst 64 residuals all
/// contain needs a second round, which adds them.
#[test]
fn violated_samples_join_the_next_lp() {
    let n = 4000;
    let (q, mut d) = run(n);
    // 100 spikes of growing height on a flat run, away from the even spread's indices
    let spread = n.div_ceil(64);
    for i in 0..100 {
        let k = i * 37 + 5;
        let k = if k % spread == 0 { k + 1 } else { k };
        d[k] += 0.5 + 0.01 * i as f64;
    }
    let s = Samples { q: &q, d: &d, l: 3 };
    let (fit, rounds) = generate(&s).unwrap();
    assert!(rounds.lps >= 2 && rounds.lps <= 5, "{rounds:?}");
    assert!((fit.omega - lp(&s).unwrap().omega).abs() < 1e-6);
}

/// A run the rules fit exactly: with d ≡ 0 the least-squares start leaves nothing to fit
/// (ω̄ = 0), so no LP is solved and ω = 0; with d in the rules' span (d = U·(1, −2, 3)) it
/// leaves rounding, which the LPs fit to rounding.
#[test]
fn an_exact_fit_needs_no_lp() {
    let (q, _) = run(1000);
    let d = vec![0.0; 1000];
    let s = Samples { q: &q, d: &d, l: 3 };
    let (fit, rounds) = generate(&s).unwrap();
    assert_eq!(rounds, Rounds { lps: 0, rows: 0 });
    assert_eq!(fit.omega, 0.0);
    let d: Vec<f64> = q
        .chunks_exact(3)
        .map(|r| r[0] - 2.0 * r[1] + 3.0 * r[2])
        .collect();
    let s = Samples { q: &q, d: &d, l: 3 };
    let (fit, _) = generate(&s).unwrap();
    // |d| ≤ 6/√1000: the span's rounding, ε · |d| · a few
    assert!(fit.omega < 1e-15, "{fit:?}");
}

/// Where z₂ barely moves, Q's columns are nearly collinear and β is large: the basis is
/// $QV\Sigma^{-1}$ computed from Q, so $U\gamma$ and $Q\beta$ ($\beta = V\Sigma^{-1}\gamma$)
/// agree to the rounding of the products, a few ε·|β|, and an error the LP attains in U is
/// the error β attains on Q. (faer's own U differs from $QV\Sigma^{-1}$ by its backward error,
/// which |β| amplified into 1.6·10⁻⁴ of a roll ω*.)
#[test]
fn the_basis_maps_errors_onto_q_to_rounding() {
    let n = 5000;
    let zs: Vec<f64> = (0..n).map(|k| 0.003 * (0.01 * k as f64).sin()).collect();
    let q = rows(&zs);
    let d = vec![0.0; n];
    let b = Basis::of(&Samples { q: &q, d: &d, l: 3 }).unwrap();
    let r = b.rank();
    assert_eq!(r, 3);
    // ill-conditioned for real: σmin/σmax below 10⁻⁴
    assert!(b.sigma[2] / b.sigma[0] < 1e-4, "{:?}", b.sigma);
    let gamma = [0.03, -0.02, 1.0];
    let beta = b.beta(&gamma);
    let big = beta.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    assert!(big > 1e2, "{beta:?} {:?}", b.sigma);
    let worst = (0..n)
        .map(|k| {
            let ug: f64 = (0..r).map(|j| b.u[k * r + j] * gamma[j]).sum();
            let qb: f64 = (0..3).map(|i| q[k * 3 + i] * beta[i]).sum();
            (ug - qb).abs()
        })
        .fold(0.0f64, f64::max);
    // six products and sums of terms up to |β|: 8 ε |β|
    assert!(
        worst <= 8.0 * f64::EPSILON * big,
        "{worst:e} against |β| = {big:e}"
    );
}

/// A fit whose optimum is far below its data, as a roll ω* (3·10⁻⁵ against |d| ≈ 0.05): d is
/// in the rules' span up to ±η with signs that no correction can improve on (every direction
/// meets a sample where it points against the sign), so ω* = η exactly. clarabel's gap is
/// 10⁻⁸ absolute for |w| < 1: unscaled, that allows 10 % of this η (it came out 9·10⁻⁵
/// above it); centred on the least-squares fit and scaled by what it leaves, ω* comes out to
/// 10⁻⁶ of itself.
#[test]
fn a_small_optimum_is_found_relative_to_itself() {
    let (q, _) = run(3000);
    let eta = 1e-7;
    let d: Vec<f64> = q
        .chunks_exact(3)
        .enumerate()
        .map(|(k, r)| {
            let sign = if (k * 7919) % 13 < 6 { 1.0 } else { -1.0 };
            40.0 * r[0] - 25.0 * r[1] + 30.0 * r[2] + sign * eta
        })
        .collect();
    let s = Samples { q: &q, d: &d, l: 3 };
    let (fit, _) = generate(&s).unwrap();
    assert!((fit.omega - eta).abs() <= 1e-6 * eta, "{:e}", fit.omega);
}

/// The worst samples are the `take` largest errors strictly above the threshold, the lower
/// index first among equal errors, and all of them when fewer are above it; checked against a
/// full sort of (error descending, index ascending).
#[test]
fn the_worst_samples_are_the_largest_errors_above_the_threshold() {
    let r = [0.5, 2.0, 1.0, 2.0, 0.1, 3.0, 1.0, 2.0, 0.7];
    let sorted = |mut v: Vec<usize>| {
        v.sort_unstable();
        v
    };
    // 3.0, then the three 2.0s by index: the first two of them
    assert_eq!(sorted(worst_samples(&r, 0.0, 3)), vec![1, 3, 5]);
    assert_eq!(sorted(worst_samples(&r, 0.0, 4)), vec![1, 3, 5, 7]);
    // ties at the cut: of the 1.0s (indices 2 and 6), the lower
    assert_eq!(sorted(worst_samples(&r, 0.0, 5)), vec![1, 2, 3, 5, 7]);
    // the threshold is strict: 1.0 itself is not above 1.0
    assert_eq!(sorted(worst_samples(&r, 1.0, 9)), vec![1, 3, 5, 7]);
    assert_eq!(sorted(worst_samples(&r, 3.0, 9)), Vec::<usize>::new());
    assert_eq!(worst_samples(&r, 0.0, 0), Vec::<usize>::new());
    // every order of a random vector with ties, against the sort
    let mut x = 12345u64;
    for _ in 0..50 {
        let v: Vec<f64> = (0..200)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((x >> 33) % 17) as f64
            })
            .collect();
        let mut by: Vec<usize> = (0..v.len()).filter(|k| v[*k] > 3.0).collect();
        by.sort_by(|a, b| v[*b].total_cmp(&v[*a]).then(a.cmp(b)));
        by.truncate(40);
        assert_eq!(sorted(worst_samples(&v, 3.0, 40)), sorted(by));
    }
}

/// A sample ranks above another by its larger error, and among equal errors by its lower
/// index; equality agrees with that order (one error and one index).
#[test]
fn worse_ranks_the_larger_error_then_the_lower_index() {
    use std::cmp::Ordering;
    assert_eq!(Worse(2.0, 7).cmp(&Worse(1.0, 0)), Ordering::Greater);
    assert_eq!(Worse(1.0, 3).cmp(&Worse(1.0, 4)), Ordering::Greater);
    assert_eq!(
        Worse(1.0, 4).partial_cmp(&Worse(1.0, 3)),
        Some(Ordering::Less)
    );
    assert!(Worse(1.0, 4) == Worse(1.0, 4));
    assert!(Worse(1.0, 4) != Worse(1.0, 5) && Worse(1.0, 4) != Worse(2.0, 4));
}
