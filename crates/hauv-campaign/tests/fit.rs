//! The Chebyshev fit: the LP's ω* against a brute-force minimisation over a grid of β and
//! against the least-squares bound; constraint generation against the full LP; the spec's
//! validation; the draw's determinism.

use hauv_campaign::fit::{
    Samples, chebyshev, chebyshev_and_least_squares, chebyshev_lp, least_squares,
};
use hauv_campaign::{CampaignSpec, Range};
use proptest::prelude::*;

/// Normalised Gaussian memberships of `z` for centres (-0.2, 0, 0.2), width 0.2 (the default).
fn q_of(z: f64) -> [f64; 3] {
    let mut q = [0.0; 3];
    hauv_control::FuzzySettings::default().q(z, &mut q);
    q
}

fn samples(zs: &[f64], ds: &[f64]) -> (Vec<f64>, Vec<f64>) {
    (zs.iter().flat_map(|z| q_of(*z)).collect(), ds.to_vec())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// No β on a global grid, on a fine local grid around β*, or from least squares does
    /// better than ω*, and β* attains ω*.
    #[test]
    fn lp_minimax_is_below_every_grid_point_and_the_ls_fit(
        zd in prop::collection::vec((-0.6f64..0.6, -2.0f64..2.0), 5..40),
    ) {
        let (zs, ds): (Vec<f64>, Vec<f64>) = zd.into_iter().unzip();
        let (q, d) = samples(&zs, &ds);
        let s = Samples { q: &q, d: &d, l: 3 };
        let fit = chebyshev(&s).unwrap();
        let ls = least_squares(&s).unwrap();
        // the LP's tolerance (1e-8 relative) on a problem of scale |d| ≤ 2
        let tol = 1e-7;
        prop_assert!((s.max_error(&fit.beta) - fit.omega).abs() <= tol);
        prop_assert!(fit.omega <= ls.omega + tol, "ω* {} > LS {}", fit.omega, ls.omega);
        let mut best_grid = f64::INFINITY;
        let n = 24;
        for i in 0..=n {
            for j in 0..=n {
                for k in 0..=n {
                    let b = [-3.0 + 6.0 * i as f64 / n as f64, -3.0 + 6.0 * j as f64 / n as f64, -3.0 + 6.0 * k as f64 / n as f64];
                    best_grid = best_grid.min(s.max_error(&b));
                }
            }
        }
        prop_assert!(fit.omega <= best_grid + tol, "grid {best_grid} beats ω* {}", fit.omega);
        // a local grid (spacing 0.01) around β*: β* is a minimum, not just below a coarse grid
        for i in -3..=3 {
            for j in -3..=3 {
                for k in -3..=3 {
                    let b = [fit.beta[0] + 0.01 * i as f64, fit.beta[1] + 0.01 * j as f64, fit.beta[2] + 0.01 * k as f64];
                    prop_assert!(s.max_error(&b) >= fit.omega - tol, "local grid beats ω*");
                }
            }
        }
    }

    /// Constraint generation (used above 256 samples) finds the full LP's optimum.
    #[test]
    fn constraint_generation_equals_the_full_lp(
        zd in prop::collection::vec((-0.6f64..0.6, -2.0f64..2.0), 300..900),
    ) {
        let (zs, ds): (Vec<f64>, Vec<f64>) = zd.into_iter().unzip();
        let (q, d) = samples(&zs, &ds);
        let s = Samples { q: &q, d: &d, l: 3 };
        let a = chebyshev(&s).unwrap();
        let b = chebyshev_lp(&s).unwrap();
        prop_assert!((a.omega - b.omega).abs() <= 1e-6 * (1.0 + b.omega), "{} vs {}", a.omega, b.omega);
    }

    /// The two fits from one SVD are each function's own, bit for bit: short and long sample
    /// sets (the direct LP and constraint generation), rules that never fire (z₂ kept on one
    /// side), and z₂ at one value (rank 1).
    #[test]
    fn both_fits_from_one_svd_are_each_fit_alone(
        zd in prop::collection::vec((-0.6f64..0.6, -2.0f64..2.0), 2..400),
        shape in 0usize..3,
    ) {
        let (mut zs, ds): (Vec<f64>, Vec<f64>) = zd.into_iter().unzip();
        match shape {
            // the left rule never fires: its membership over the right one is e^{−10 z}
            1 => zs.iter_mut().for_each(|z| *z = 1.5 + z.abs()),
            2 => zs.iter_mut().for_each(|z| *z = 0.1), // every row the same
            _ => {}
        }
        let (q, d) = samples(&zs, &ds);
        let s = Samples { q: &q, d: &d, l: 3 };
        if shape == 1 {
            prop_assert!(zs.iter().all(|z| q_of(*z)[0] < hauv_campaign::fit::MIN_FIRING));
        }
        let (cheb, ls) = chebyshev_and_least_squares(&s);
        prop_assert_eq!(cheb, chebyshev(&s));
        prop_assert_eq!(ls, least_squares(&s));
    }
}

/// Rank-deficient and short problems, which a settled window of a real run can be: z₂ at one
/// value makes every row of Q the same (rank 1), so the best the rules can do is one
/// constant — least squares the mean, the minimax fit the midrange; fewer samples than rules
/// are fitted exactly. (Before the SVD, least squares gave a max error of 2·10¹⁵ on the first and
/// panicked on the second.)
#[test]
fn rank_deficient_and_short_samples_fit_what_one_constant_can() {
    let d = [0.3, -1.2, 2.0, 0.7, 0.1];
    let (q, _) = samples(&[0.05; 5], &d);
    let s = Samples { q: &q, d: &d, l: 3 };
    let mean = d.iter().sum::<f64>() / 5.0;
    let ls = least_squares(&s).unwrap();
    let worst = d.iter().map(|x| (x - mean).abs()).fold(0.0, f64::max);
    // rounding of a 3-term product on O(1) values
    assert!((ls.omega - worst).abs() < 1e-12, "{} vs {worst}", ls.omega);
    // the minimum-norm solution: β of the size of d, not of 1/rounding
    assert!(ls.beta.iter().all(|b| b.abs() < 10.0), "{:?}", ls.beta);
    let cheb = chebyshev(&s).unwrap();
    // (max + min)/2 attains (max − min)/2 = 1.6; the LP's tolerance 1e-8 relative
    assert!((cheb.omega - 1.6).abs() < 1e-7, "{}", cheb.omega);
    // two samples, three rules: an exact fit
    let (q, d) = samples(&[-0.1, 0.15], &[1.0, -2.0]);
    let s = Samples { q: &q, d: &d, l: 3 };
    assert!(least_squares(&s).unwrap().omega < 1e-12);
    assert!(chebyshev(&s).unwrap().omega < 1e-7);
}

#[test]
fn bad_specs_are_rejected_naming_the_field() {
    let check = |f: &dyn Fn(&mut CampaignSpec), field: &str| {
        let mut s = CampaignSpec::default();
        f(&mut s);
        let e = s.validated("spec.json").unwrap_err();
        assert_eq!(e.field(), Some(field), "{e}");
    };
    check(&|s| s.runs = 0, "runs");
    check(
        &|s| {
            s.mass_scale = Range {
                min: 1.1,
                max: 0.9,
                why: String::new(),
            }
        },
        "mass_scale",
    );
    check(&|s| s.inertia_scale.min = -0.5, "inertia_scale");
    check(&|s| s.cog_offset.max = f64::NAN, "cog_offset");
    check(&|s| s.allocation_fraction = 1.5, "allocation_fraction");
    check(&|s| s.current_force.max = 1e9, "current_force");
    check(&|s| s.drift_duration = 0.0, "drift_duration");
    // and the file path: JSON errors name the field and line:column
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("spec.json");
    let mut v = serde_json::to_value(CampaignSpec::default()).unwrap();
    v["added_mass_scale"]["min"] = serde_json::json!("a lot");
    std::fs::write(&p, v.to_string()).unwrap();
    let e = CampaignSpec::from_file(&p).unwrap_err().to_string();
    assert!(
        e.contains("added_mass_scale.min") && e.contains("spec.json:1:"),
        "{e}"
    );
}

#[test]
fn a_run_is_the_same_mission_whatever_else_is_drawn() {
    let spec = CampaignSpec::default();
    let a = hauv_campaign::draw::draw_mission(&spec, 7, 42);
    let _ = hauv_campaign::draw::draw_mission(&spec, 7, 41);
    let b = hauv_campaign::draw::draw_mission(&spec, 7, 42);
    assert_eq!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&b).unwrap()
    );
    let c = hauv_campaign::draw::draw_mission(&spec, 8, 42);
    assert_ne!(
        serde_json::to_string(&a).unwrap(),
        serde_json::to_string(&c).unwrap()
    );
    // every drawn mission validates
    for i in 0..200 {
        let m = hauv_campaign::draw::draw_mission(&spec, 3, i);
        m.clone().validated("draw").unwrap();
    }
}

/// A replay file (the resolved mission as JSON) flies the run again bit for bit: the same
/// measurements as the campaign's own run.
#[test]
fn a_replay_file_reproduces_the_run_bit_for_bit() {
    let spec = CampaignSpec::default();
    let p = hauv_model::ValidParams::folaga();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let (r, m) = hauv_campaign::run_one(&spec, 1, 3, &p, &stop);
    let text = serde_json::to_string_pretty(&m).unwrap();
    let back: hauv_sim::Mission = hauv_model::from_json_str(&text, "replay").unwrap();
    let back = back.validated("replay").unwrap();
    let run = hauv_sim::simulate(&back, &p, &mut |_| {});
    let mut again = hauv_campaign::analyse(3, &run, &back, &p);
    // what was drawn is the campaign's record of the run, not something the replay measures
    assert!(again.drawn.is_empty() && r.drawn.len() > 10);
    again.drawn = hauv_campaign::draw::draw(&spec, 1, 3).1;
    assert_eq!(
        serde_json::to_string(&r).unwrap(),
        serde_json::to_string(&again).unwrap()
    );
}

/// A rule that never fires on the samples (z₂ stays near 0.75, the rule centred at −0.2 has
/// a weight below 10⁻⁶) keeps the consequent 0, and both fits equal the fits over the other
/// two rules alone.
#[test]
fn rules_that_never_fire_keep_a_zero_consequent() {
    let zs = [0.72, 0.75, 0.8, 0.74, 0.78];
    let d = [0.3, -0.2, 0.1, 0.4, 0.0];
    let (q, _) = samples(&zs, &d);
    assert!(
        zs.iter()
            .all(|z| q_of(*z)[0] < hauv_campaign::fit::MIN_FIRING)
    );
    assert!(
        zs.iter()
            .all(|z| q_of(*z)[1] >= hauv_campaign::fit::MIN_FIRING)
    );
    let s = Samples { q: &q, d: &d, l: 3 };
    // the same samples with the first column left out
    let q2: Vec<f64> = zs.iter().flat_map(|z| q_of(*z)[1..].to_vec()).collect();
    let s2 = Samples {
        q: &q2,
        d: &d,
        l: 2,
    };
    for (full, two) in [
        (chebyshev(&s).unwrap(), chebyshev(&s2).unwrap()),
        (least_squares(&s).unwrap(), least_squares(&s2).unwrap()),
    ] {
        assert_eq!(full.beta[0], 0.0);
        assert_eq!(full.beta[1..], two.beta[..]);
        // ω over all three columns: the first contributes q·0, below 10⁻⁶ · 0 = 0
        assert!(
            (full.omega - two.omega).abs() < 1e-15,
            "{} vs {}",
            full.omega,
            two.omega
        );
    }
}

/// Rows equal to within rounding are one row: two samples of 1000·(1, 1) and 1000·(1, 1 + 2
/// ulp) have singular values 2000 and ≈ 1e-13, below the threshold max(n, L)·ε·σ_max = 8.9e-13,
/// so least squares fits them as the one row they are — β along (1, 1), the mean of d, an error
/// of 0.5 — instead of dividing by the rounding (β ≈ 10¹³).
#[test]
fn rows_equal_to_within_rounding_are_fitted_as_one() {
    let a = 1000.0f64;
    let b = f64::from_bits(a.to_bits() + 2);
    let q = [a, a, a, b];
    let d = [1.0, 2.0];
    let s = Samples { q: &q, d: &d, l: 2 };
    let ls = least_squares(&s).unwrap();
    // β = 1.5/2000 in each entry (to rounding: 1e-12 relative)
    for bj in &ls.beta {
        assert!((bj - 7.5e-4).abs() < 1e-15, "{:?}", ls.beta);
    }
    assert!((ls.omega - 0.5).abs() < 1e-12, "{}", ls.omega);
}
