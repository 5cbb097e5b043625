//! The campaign summary on five constructed runs, every field worked out by hand: which runs
//! are measured (completed, with statistics), the groups by actuation mode and by law, the
//! nearest-rank quantiles, the runs that exceed each radius (ties do not), the Eq. 16 rates
//! (failed runs with statistics included), the dominant DOF (ties go to the first), and the
//! LP ≤ least-squares cross-check at its tolerance.

use hauv_campaign::summary::{DOF, Tightness};
use hauv_campaign::{Distribution, DriftSeries, RunResult, RunStats, summarise};
use hauv_sim::Actuation;

#[derive(Clone)]
struct Run {
    index: u64,
    actuation: Actuation,
    mdot: bool,
    failure: Option<&'static str>,
    /// (printed, l2, level) tightness
    tight: (f64, f64, f64),
    /// (empirical, radius_printed, radius_level)
    radii: (f64, f64, f64),
    outside: f64,
    /// (violations, pairs)
    eq16: (usize, usize),
    omega_star: [f64; 6],
    omega_ls: [f64; 6],
}

fn result(r: &Run, with_stats: bool) -> RunResult {
    let stats = RunStats {
        settled_samples: 100,
        omega_star: r.omega_star,
        omega_ls: r.omega_ls,
        omega_adapted: r.omega_ls,
        rho: 0.5,
        phi_printed: 1.0,
        phi_sqrt6: 1.0,
        phi_l2: 1.0,
        radius_printed: r.radii.1,
        radius_l2: 1.0,
        level_factor: 1.0,
        radius_level: r.radii.2,
        empirical: r.radii.0,
        empirical_per_phase: vec![],
        tightness_printed: r.tight.0,
        tightness_l2: r.tight.1,
        tightness_level: r.tight.2,
        eq16_violations: r.eq16.0,
        eq16_pairs: r.eq16.1,
        outside_fraction: r.outside,
        beta_norm_max: 1.0,
    };
    RunResult {
        index: r.index,
        actuation: r.actuation,
        mdot_compensation: r.mdot,
        current_force: 3.0,
        simulated: 100.0,
        failure: r.failure.map(String::from),
        stats: with_stats.then_some(stats),
        analysis_error: None,
    }
}

fn dist(n: usize, min: f64, median: f64, p90: f64, max: f64) -> Option<Distribution> {
    Some(Distribution {
        n,
        min,
        median,
        p90,
        max,
    })
}

/// Five runs given out of order: 0, 1, 4 measured; 2 failed with statistics; 3 failed without.
fn runs() -> Vec<RunResult> {
    let w = |a: f64, b: f64| [a, b, 0.5, 0.0, 0.0, 0.0];
    // ω_ls just below ω* by 5e-7 relative: within the LP's 1e-6 tolerance, not "above LS"
    let below = 2.0 / (1.0 + 5e-7);
    let r0 = Run {
        index: 0,
        actuation: Actuation::Paper,
        mdot: false,
        failure: None,
        tight: (0.2, 0.5, 0.1),
        radii: (5.0, 5.0, 10.0), // empirical exactly at the printed radius: not exceeding
        outside: 0.0,
        eq16: (0, 10),
        // the heave DOF dominates here (2.5 against 1 and 2): the dominant DOF is the largest
        // anywhere, not a comparison of neighbours
        omega_star: [1.0, 2.0, 2.5, 0.0, 0.0, 0.0],
        omega_ls: [1.0, below, 2.5, 0.0, 0.0, 0.0],
    };
    let r1 = Run {
        index: 1,
        actuation: Actuation::Allocation,
        mdot: true,
        failure: None,
        tight: (0.4, 0.9, 0.3),
        radii: (6.0, 5.0, 6.0), // exceeds the printed radius, exactly at the level one
        outside: 1.0,
        eq16: (2, 8),
        omega_star: w(3.0, 1.0),
        omega_ls: w(2.0, 1.0), // the LP above least squares: flagged
    };
    let r2 = Run {
        index: 2,
        actuation: Actuation::Paper,
        mdot: true,
        failure: Some("diverged at t = 50 s"),
        tight: (9.0, 9.0, 9.0),
        radii: (90.0, 1.0, 1.0),
        outside: 1.0,
        eq16: (1, 4),
        omega_star: w(0.0, 9.0),
        omega_ls: w(0.0, 0.0),
    };
    let r3 = Run {
        index: 3,
        failure: Some("interrupted"),
        ..r2.clone()
    };
    let r4 = Run {
        index: 4,
        actuation: Actuation::Allocation,
        mdot: false,
        failure: None,
        tight: (0.8, 0.6, 1.2),
        radii: (12.0, 4.0, 11.0), // exceeds both
        outside: 0.5,
        eq16: (3, 6),
        omega_star: w(2.0, 2.0), // a tie: the first DOF is the dominant one
        omega_ls: w(2.0, 2.0),   // equal: not above
    };
    vec![
        result(&r3, false),
        result(&r1, true),
        result(&r4, true),
        result(&r0, true),
        result(&r2, true),
    ]
}

#[test]
fn every_field_of_the_summary_is_what_the_runs_give() {
    let drift = vec![DriftSeries {
        law: "paper".into(),
        beta_norm: vec![(0.0, 1.0)],
        max_position_error: 0.1,
        failure: None,
    }];
    let s = summarise(&runs(), drift.clone());
    assert_eq!(s.runs, 5);
    assert_eq!(s.failed, vec![2, 3]);
    assert_eq!(s.measured, 3);
    assert_eq!(
        s.per_mode,
        vec![("paper".to_string(), 3), ("allocation".to_string(), 2)]
    );
    // runs 0, 1, 4: printed tightness 0.2, 0.4, 0.8 (nearest rank: median the 2nd, p90 the 3rd)
    assert_eq!(
        s.tightness,
        Tightness {
            printed: dist(3, 0.2, 0.4, 0.8, 0.8),
            l2: dist(3, 0.5, 0.6, 0.9, 0.9),
            level: dist(3, 0.1, 0.3, 1.2, 1.2),
        }
    );
    let paper_only = Tightness {
        printed: dist(1, 0.2, 0.2, 0.2, 0.2),
        l2: dist(1, 0.5, 0.5, 0.5, 0.5),
        level: dist(1, 0.1, 0.1, 0.1, 0.1),
    };
    let allocation = Tightness {
        printed: dist(2, 0.4, 0.4, 0.8, 0.8),
        l2: dist(2, 0.6, 0.6, 0.9, 0.9),
        level: dist(2, 0.3, 0.3, 1.2, 1.2),
    };
    assert_eq!(
        s.tightness_per_mode,
        vec![
            ("paper".to_string(), paper_only),
            ("allocation".to_string(), allocation)
        ]
    );
    // the paper's law: runs 0 and 4; −½Ṁz₂: run 1 (run 2 failed)
    assert_eq!(s.tightness_per_law[0].0, "paper law");
    assert_eq!(
        s.tightness_per_law[0].1.printed,
        dist(2, 0.2, 0.2, 0.8, 0.8)
    );
    assert_eq!(
        s.tightness_per_law[1].1.printed,
        dist(1, 0.4, 0.4, 0.4, 0.4)
    );
    assert_eq!(s.tightness_per_law[1].1.level, dist(1, 0.3, 0.3, 0.3, 0.3));
    assert_eq!(s.exceeds_printed, vec![1, 4]);
    assert_eq!(s.exceeds_level, vec![4]);
    assert_eq!(s.never_inside, vec![1]);
    // Eq. 16 over every run with statistics: paper law 0 + 3 of 10 + 6, −½Ṁz₂ 2 + 1 of 8 + 4
    assert_eq!(s.eq16_violating_paper_law, vec![4]);
    assert_eq!(s.eq16_violating_mdot_law, vec![1, 2]);
    assert_eq!(s.eq16_rate_paper_law, 3.0 / 16.0);
    assert_eq!(s.eq16_rate_mdot_law, 3.0 / 12.0);
    let dominant: Vec<usize> = s.dominant_dof.iter().map(|(_, c)| *c).collect();
    assert_eq!(dominant, vec![2, 0, 1, 0, 0, 0]);
    assert_eq!(s.dominant_dof[2].0, DOF[2]);
    assert_eq!(s.omega_star.len(), 6);
    assert_eq!(
        s.omega_star[0],
        ("surge".to_string(), dist(3, 1.0, 2.0, 3.0, 3.0).unwrap())
    );
    assert_eq!(s.omega_star[1].1, dist(3, 1.0, 2.0, 2.0, 2.0).unwrap());
    assert_eq!(s.lp_above_ls, vec![1]);
    assert_eq!(s.radius_printed, dist(3, 4.0, 5.0, 5.0, 5.0));
    assert_eq!(s.empirical, dist(3, 5.0, 6.0, 12.0, 12.0));
    assert_eq!(s.drift, drift);
}

#[test]
fn no_measured_run_leaves_the_statistics_empty() {
    let all = runs();
    let failed: Vec<RunResult> = all.into_iter().filter(|r| r.failure.is_some()).collect();
    let s = summarise(&failed, vec![]);
    assert_eq!((s.runs, s.measured), (2, 0));
    assert_eq!(s.tightness.printed, None);
    assert!(s.omega_star.is_empty() && s.radius_printed.is_none() && s.empirical.is_none());
    // run 2 still counts for Eq. 16 (1 of 4 pairs); no paper-law run has statistics
    assert_eq!((s.eq16_rate_mdot_law, s.eq16_rate_paper_law), (0.25, 0.0));
    assert_eq!(s.dominant_dof.iter().map(|(_, c)| c).sum::<usize>(), 0);
}

#[test]
fn quantiles_are_nearest_rank() {
    // n = 10: the median is the 5th value, p90 the 9th; n = 11: the 6th and the 10th
    let ten: Vec<f64> = (1..=10).rev().map(f64::from).collect();
    assert_eq!(Distribution::of(ten), dist(10, 1.0, 5.0, 9.0, 10.0));
    let eleven: Vec<f64> = (1..=11).map(f64::from).collect();
    assert_eq!(Distribution::of(eleven), dist(11, 1.0, 6.0, 10.0, 11.0));
    assert_eq!(Distribution::of(vec![7.0]), dist(1, 7.0, 7.0, 7.0, 7.0));
    assert_eq!(
        Distribution::of(vec![f64::INFINITY, 2.0, f64::NEG_INFINITY]),
        dist(1, 2.0, 2.0, 2.0, 2.0)
    );
}
