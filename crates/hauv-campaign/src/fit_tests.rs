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
/// bounded wiggle that no three rules can follow (the minimax fit has a real support).
fn run(n: usize) -> (Vec<f64>, Vec<f64>) {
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
/// spread of 64 and least squares' 64 worst), each later one with at most 32 more samples;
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
            rounds.rows >= 4 && rounds.rows <= 64 + 64 + 32 * (rounds.lps - 1),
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

/// A run the rules fit exactly (d ≡ 0: β = 0, ω = 0): the first subset's solution satisfies
/// every sample to within rounding, so one LP is enough — the stopping test's absolute
/// allowance (1e-15) is what accepts an optimum of zero, where a relative one cannot.
#[test]
fn an_exact_fit_stops_after_one_lp() {
    let (q, _) = run(1000);
    let d = vec![0.0; 1000];
    let s = Samples { q: &q, d: &d, l: 3 };
    let (fit, rounds) = generate(&s).unwrap();
    assert_eq!(rounds.lps, 1, "{rounds:?}");
    assert!(fit.omega < 1e-12, "{fit:?}");
}
