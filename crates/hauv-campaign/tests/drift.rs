//! The parameter-drift runs: the three adaptation laws on the same station keeping, ‖β‖
//! sampled every 30 s from t = 0, the position error over the last hour, and the laws
//! themselves told apart — a box the adaptation never reaches changes nothing, the
//! σ-modification does.

use hauv_campaign::{CampaignSpec, drift_runs};
use hauv_model::ValidParams;
use std::sync::atomic::AtomicBool;

#[test]
fn three_laws_on_one_station_keeping() {
    let spec = CampaignSpec {
        drift_duration: 300.0,
        ..Default::default()
    };
    let d = drift_runs(&spec, &ValidParams::folaga(), &AtomicBool::new(false));
    let laws: Vec<&str> = d.iter().map(|s| s.law.as_str()).collect();
    assert_eq!(laws, ["paper", "sigma-modification", "projection"]);
    for s in &d {
        assert_eq!(s.failure, None, "{}", s.law);
        // logged every 5 s, every 6th kept: 0, 30, …, ≥ 270 (the mission's approach adds time)
        let t: Vec<f64> = s.beta_norm.iter().map(|p| p.0).collect();
        assert_eq!(t[0], 0.0);
        assert!(
            t.windows(2).all(|w| (w[1] - w[0] - 30.0).abs() < 1e-6),
            "{t:?}"
        );
        assert!(*t.last().unwrap() >= 270.0, "{t:?}");
        assert!(s.beta_norm.iter().all(|p| p.1.is_finite() && p.1 >= 0.0));
        assert_eq!(s.beta_norm[0].1, 0.0, "β starts at 0");
        assert!(
            s.beta_norm.last().unwrap().1 > 0.0,
            "{}: the current makes β adapt",
            s.law
        );
        // against the current the vehicle is pushed off and held: some error, well under 1 m
        assert!(
            s.max_position_error > 0.0 && s.max_position_error < 1.0,
            "{}",
            s.max_position_error
        );
    }
    // the paper's law flown here on the same station keeping (built as the docs describe
    // it): the series is its ‖β‖₂ every 6th record, its error the largest ‖η̃₁..₃‖
    let mut m = hauv_sim::Mission::sampling();
    let to = [m.start[0], m.start[1], m.start[2], m.start[5]];
    m.phases.truncate(1);
    m.phases[0].to = to;
    m.phases[0].hold = spec.drift_duration;
    m.sim.log_every = 5.0;
    let run = hauv_sim::simulate(&m, &ValidParams::folaga(), &mut |_| {});
    let mine: Vec<(f64, f64)> = run
        .log
        .records
        .iter()
        .step_by(6)
        .map(|r| (r.t, r.beta.iter().map(|b| b * b).sum::<f64>().sqrt()))
        .collect();
    assert_eq!(d[0].beta_norm, mine);
    let err = run
        .log
        .records
        .iter()
        .map(|r| r.eta_tilde.fixed_rows::<3>(0).norm())
        .fold(0.0, f64::max);
    assert_eq!(
        d[0].max_position_error, err,
        "shorter than an hour: the whole run"
    );
    // the box |β_ij| ≤ 5 is never reached in 5 minutes: projection is the paper's law
    assert_eq!(d[2].beta_norm, d[0].beta_norm);
    assert_eq!(d[2].max_position_error, d[0].max_position_error);
    // σ-modification (σ = 0.01) pulls β back: a smaller ‖β‖ at the end
    let end = |k: usize| d[k].beta_norm.last().unwrap().1;
    assert!(end(1) < end(0), "σ-mod {} vs paper {}", end(1), end(0));
}

/// Runs on a pool: every index is run once and recorded, with the result `run_one` gives
/// on its own (the pool's thread count does not change a run), whether it completed or
/// diverged.
#[test]
fn run_indices_records_every_run_as_run_one_gives_it() {
    use hauv_campaign::{run_indices, run_one};
    use std::sync::Mutex;
    let (spec, p) = (CampaignSpec::default(), ValidParams::folaga());
    let never = AtomicBool::new(false);
    let seen = Mutex::new(Vec::new());
    run_indices(&spec, 2, &[5, 3], &p, 2, &never, &|r, m| {
        seen.lock().unwrap().push((r, m))
    })
    .unwrap();
    let mut seen = seen.into_inner().unwrap();
    seen.sort_by_key(|(r, _)| r.index);
    assert_eq!(seen.len(), 2);
    for (r, m) in seen {
        assert_eq!(
            (r.clone(), m.clone()),
            run_one(&spec, 2, r.index, &p, &never)
        );
        // run 5 of seed 2 draws a 20 Hz controller: roll chatters sample for sample from
        // 20.4 s, its adapted fuzzy gain (2.68) past what the sampled loop tolerates (2.24 on
        // the controller's inertia estimate), and it diverges at 46.7 s — recorded, with its
        // cause; run 3 draws 50 Hz (limit 7.2) and completes, its roll gain staying ≤ 2.8
        use hauv_campaign::analyse::FailureClass;
        let rate = r.drawn_value("controller_rate").unwrap();
        let l = r.sampled_loop.clone().expect("the sampled loops");
        if r.index == 5 {
            assert_eq!(rate, 20.0);
            assert_eq!(r.failure_class, Some(FailureClass::Divergence), "{r:?}");
            assert_eq!(r.cause.as_deref(), Some("sampled-data instability (roll)"));
            let hauv_sim::watch::Flag::Chatter { t, dof } = r.flags[0] else {
                panic!("{:?}", r.flags)
            };
            assert!(dof == 3 && t < r.simulated, "{:?}", r.flags);
            assert!(l.slope_at_chatter.unwrap() > l.slope_limit[3], "{l:?}");
        } else {
            assert_eq!((rate, &r.failure, r.stats.is_some()), (50.0, &None, true));
            assert!(
                r.flags.is_empty() && l.slope_max[3] < l.slope_limit[3],
                "{l:?}"
            );
        }
    }
}
