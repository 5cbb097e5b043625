//! The campaign summary on five constructed runs, every field worked out by hand: which runs
//! are measured (completed, with statistics), the groups by actuation mode and by law, the
//! nearest-rank quantiles, the runs that exceed each radius (ties do not), the Eq. 16 rates
//! (failed runs with statistics included), the dominant DOF (ties go to the first), and the
//! LP ≤ least-squares cross-check at its tolerance.

use hauv_campaign::analyse::{FailureClass, Radii, RunTightness, Window};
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
        tau_star: 96.0,
        tau_dof: "sway".into(),
        settling_time: 288.0,
        settled_samples: 100,
        omega_star: r.omega_star,
        omega_ls: r.omega_ls,
        omega_adapted: r.omega_ls,
        rho: 0.5,
        phi_printed: 1.0,
        phi_sqrt6: 1.0,
        phi_l2: 1.0,
        radii: Radii {
            printed: r.radii.1,
            cauchy_schwarz: 1.0,
            block: 0.5,
            region: 0.25,
            level: r.radii.2,
        },
        level_component: [1.0; 12],
        empirical_component: [0.0; 12],
        eps_range: [[0.0, 0.0], [0.0, 0.0]],
        empirical: r.radii.0,
        // the sensitivity row: the 1× window sees twice the ultimate sup, the 3× window 1.5×
        windows: [(1.0, 2.0), (3.0, 1.5), (10.0, 1.0)]
            .iter()
            .map(|(after, k)| Window {
                after: *after,
                samples: 10,
                sup: k * r.radii.0,
            })
            .collect(),
        empirical_settled: 3.0 * r.radii.0,
        empirical_per_phase: vec![],
        tightness: RunTightness {
            printed: Some(r.tight.0),
            cauchy_schwarz: Some(r.tight.1),
            block: Some(r.tight.1),
            // run 4's region radius is taken as 0: an infinite tightness
            region: (r.index != 4).then_some(r.tight.2),
            level: Some(r.tight.2),
            scaled: Some(2.0 * r.tight.2),
        },
        eq15_violations: r.eq16.0 / 2,
        eq16_violations: r.eq16.0,
        eq16_pairs: r.eq16.1,
        outside_fraction: r.outside,
        beta_norm_max: 1.0,
    };
    let class = r.failure.map(|f| {
        if f.contains("interrupted") {
            FailureClass::Interrupted
        } else {
            FailureClass::Divergence
        }
    });
    RunResult {
        index: r.index,
        actuation: r.actuation,
        mdot_compensation: r.mdot,
        current_force: 3.0,
        simulated: 100.0,
        failure: r.failure.map(String::from),
        failure_class: class,
        diverged_dof: (class == Some(FailureClass::Divergence)).then(|| "roll".to_string()),
        cause: class.map(|c| hauv_campaign::failure::cause(c, Some("roll"), &[])),
        flags: vec![],
        sampled_loop: None,
        drawn: vec![],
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
    assert_eq!(s.diverged, vec![2], "run 3 was interrupted, not diverged");
    assert_eq!(
        s.failure_classes,
        vec![
            ("divergence (roll)".to_string(), vec![2]),
            ("interrupted".to_string(), vec![3])
        ]
    );
    assert_eq!(s.measured, 3);
    assert_eq!(
        s.headline(),
        "1 of 5 runs: ultimate sup‖z‖ inside φ/ϱ as printed (2 failed: 1 divergence (roll), 1 interrupted; 2 outside); tightness median 0.4000, worst 0.8000"
    );
    assert_eq!(
        s.per_mode,
        vec![("paper".to_string(), 3), ("allocation".to_string(), 2)]
    );
    // runs 0, 1, 4: printed tightness 0.2, 0.4, 0.8 (nearest rank: median the 2nd, p90 the 3rd)
    let inf = |region: usize| -> Vec<(String, usize)> {
        [
            "printed",
            "cauchy_schwarz",
            "block",
            "region",
            "level",
            "scaled",
        ]
        .iter()
        .map(|n| (n.to_string(), if *n == "region" { region } else { 0 }))
        .collect()
    };
    assert_eq!(
        s.tightness,
        Tightness {
            printed: dist(3, 0.2, 0.4, 0.8, 0.8),
            cauchy_schwarz: dist(3, 0.5, 0.6, 0.9, 0.9),
            block: dist(3, 0.5, 0.6, 0.9, 0.9),
            // run 4's infinite tightness is counted apart, not in the distribution
            region: dist(2, 0.1, 0.1, 0.3, 0.3),
            level: dist(3, 0.1, 0.3, 1.2, 1.2),
            scaled: dist(3, 0.2, 0.6, 2.4, 2.4),
            infinite: inf(1),
        }
    );
    let paper_only = Tightness {
        printed: dist(1, 0.2, 0.2, 0.2, 0.2),
        cauchy_schwarz: dist(1, 0.5, 0.5, 0.5, 0.5),
        block: dist(1, 0.5, 0.5, 0.5, 0.5),
        region: dist(1, 0.1, 0.1, 0.1, 0.1),
        level: dist(1, 0.1, 0.1, 0.1, 0.1),
        scaled: dist(1, 0.2, 0.2, 0.2, 0.2),
        infinite: inf(0),
    };
    let allocation = Tightness {
        printed: dist(2, 0.4, 0.4, 0.8, 0.8),
        cauchy_schwarz: dist(2, 0.6, 0.6, 0.9, 0.9),
        block: dist(2, 0.6, 0.6, 0.9, 0.9),
        region: dist(1, 0.3, 0.3, 0.3, 0.3),
        level: dist(2, 0.3, 0.3, 1.2, 1.2),
        scaled: dist(2, 0.6, 0.6, 2.4, 2.4),
        infinite: inf(1),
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
    // Eq. 15: half the Eq. 16 count (rounded down): paper law 0 + 1, −½Ṁz₂ 1 + 0
    assert_eq!(s.eq15_violating_paper_law, vec![4]);
    assert_eq!(s.eq15_violating_mdot_law, vec![1]);
    assert_eq!(s.eq15_rate_paper_law, 1.0 / 16.0);
    assert_eq!(s.eq15_rate_mdot_law, 1.0 / 12.0);
    // the sensitivity row over runs 0, 1, 4 (ultimate sup 5, 6, 12; printed radii 5, 5, 4;
    // level radii 10, 6, 11): at 1× the sups double, every run is outside the printed radius
    // and two (1: 12 > 6, 4: 24 > 11) outside the level set; at 10× it is the ultimate row
    let row: Vec<(f64, usize, usize)> = s
        .windows
        .iter()
        .map(|w| (w.after, w.exceeds_printed, w.exceeds_level))
        .collect();
    assert_eq!(row, vec![(1.0, 3, 2), (3.0, 3, 2), (10.0, 2, 1)]);
    assert_eq!(s.windows[0].sup, dist(3, 10.0, 12.0, 24.0, 24.0));
    assert_eq!(s.windows[2].sup, s.empirical);
    assert_eq!(s.windows[2].tightness_printed, dist(3, 1.0, 1.2, 3.0, 3.0));
    assert_eq!(s.empirical_settled, dist(3, 15.0, 18.0, 36.0, 36.0));
    assert_eq!(s.tau_star, dist(3, 96.0, 96.0, 96.0, 96.0));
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
    let names: Vec<&str> = s.radii.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        ["printed", "cauchy_schwarz", "block", "region", "level"]
    );
    assert_eq!(s.radii[0].1, dist(3, 4.0, 5.0, 5.0, 5.0).unwrap());
    assert_eq!(s.radii[4].1, dist(3, 6.0, 10.0, 11.0, 11.0).unwrap());
    assert_eq!(s.empirical, dist(3, 5.0, 6.0, 12.0, 12.0));
    assert_eq!(s.drift, drift);
}

#[test]
fn no_measured_run_leaves_the_statistics_empty() {
    let all = runs();
    let failed: Vec<RunResult> = all.into_iter().filter(|r| r.failure.is_some()).collect();
    let s = summarise(&failed, vec![]);
    assert_eq!((s.runs, s.measured), (2, 0));
    assert_eq!(
        s.headline(),
        "0 of 2 runs: ultimate sup‖z‖ inside φ/ϱ as printed (2 failed: 1 divergence (roll), 1 interrupted)"
    );
    // two measured runs, one outside the printed radius: one inside
    let some: Vec<RunResult> = runs().into_iter().filter(|r| r.index != 4).collect();
    let h = summarise(&some, vec![]).headline();
    assert!(
        h.starts_with("1 of 4 runs: ultimate sup‖z‖ inside φ/ϱ as printed (2 failed: "),
        "{h}"
    );
    assert!(h.contains("; 1 outside)"), "{h}");
    assert_eq!(s.tightness.printed, None);
    assert!(s.omega_star.is_empty() && s.radii.is_empty() && s.empirical.is_none());
    assert!(
        s.windows
            .iter()
            .all(|w| w.sup.is_none() && w.exceeds_printed == 0)
    );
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

/// The rate rows, the chatter table and the flagged lists: runs 0 (20 Hz, chattered in roll,
/// then diverged), 1 (50 Hz, completed but chattering in pitch, heading lost once), 4 (20 Hz,
/// completed, clean); runs without a drawn rate are in no rate row.
#[test]
fn rates_chatter_and_flags_are_summarised_from_each_run() {
    use hauv_campaign::failure::SampledLoop;
    use hauv_sim::watch::Flag;
    let all = runs();
    let pick = |i: u64| all.iter().find(|r| r.index == i).unwrap().clone();
    let loop_ = |h: f64| SampledLoop {
        sample_time: h,
        slope_limit: [1.0, 2.0, 3.0, 4.0, 5.0, 6.0],
        slope_limit_plant: [0.5, 1.5, 2.5, 3.5, 4.5, 5.5],
        slope_max: [0.0; 6],
        slope_at_chatter: Some(4.25),
    };
    let mut r0 = pick(0);
    r0.failure = Some("t = 40 s: diverged".into());
    r0.failure_class = Some(FailureClass::Divergence);
    r0.drawn = vec![("controller_rate".into(), 20.0)];
    r0.flags = vec![Flag::Chatter { t: 30.0, dof: 3 }];
    r0.sampled_loop = Some(loop_(0.05));
    let mut r1 = pick(1);
    r1.drawn = vec![("mass_scale".into(), 1.0), ("controller_rate".into(), 50.0)];
    r1.flags = vec![
        Flag::HeadingLoss { t: 5.0, error: 0.6 },
        Flag::Chatter { t: 9.0, dof: 4 },
    ];
    r1.sampled_loop = Some(loop_(0.02));
    let mut r4 = pick(4);
    r4.drawn = vec![("controller_rate".into(), 20.0)];
    let s = summarise(&[r4, r1, r0, pick(2)], vec![]);
    assert_eq!(s.chattering, vec![1], "completed runs only");
    assert_eq!(s.heading_lost, vec![1]);
    let rows: Vec<(f64, usize, Vec<u64>, Vec<u64>)> = s
        .per_rate
        .iter()
        .map(|r| (r.rate, r.runs, r.diverged.clone(), r.chattering.clone()))
        .collect();
    assert_eq!(
        rows,
        vec![(20.0, 2, vec![0], vec![]), (50.0, 1, vec![], vec![1])]
    );
    // run 4's printed tightness 0.8 is the 20 Hz row's only completed run
    assert_eq!(s.per_rate[0].tightness_printed, dist(1, 0.8, 0.8, 0.8, 0.8));
    // (run, DOF, rate, onset, g_F, g_lim, g_lim on the plant, diverged)
    type Row<'a> = (u64, &'a str, f64, f64, f64, f64, f64, bool);
    let table: Vec<Row> = s
        .chatter
        .iter()
        .map(|c| {
            (
                c.run,
                c.dof.as_str(),
                c.rate,
                c.onset,
                c.gain,
                c.limit,
                c.limit_plant,
                c.diverged,
            )
        })
        .collect();
    assert_eq!(
        table,
        vec![
            (0, "roll", 20.0, 30.0, 4.25, 4.0, 3.5, true),
            (1, "pitch", 50.0, 9.0, 4.25, 5.0, 4.5, false),
        ]
    );
}
