//! The real vehicle: the built-in `sampling-real` mission flown with the jets, ballast and
//! battery through the allocation QP, and what the paper's idealisation hides.

use hauv_model::ValidParams;
use hauv_sim::{Actuation, ClosedLoop, Mission, metrics, simulate};

#[test]
fn real_mission_with_allocation_reaches_holds_and_resurfaces() {
    let mission = Mission::sampling_real();
    assert_eq!(mission.actuation, Actuation::Allocation);
    let params = ValidParams::folaga();
    let run = simulate(&mission, &params, &mut |_| {});
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let m = metrics(&run, &params);
    let phase = |n: &str| m.phases.iter().find(|p| p.name == n).unwrap();
    // reaches the station: within 0.5 m at the end of the transit (measured 0.015 m)
    assert!(
        phase("transit").final_position_error < 0.5,
        "{:?}",
        phase("transit")
    );
    // holds it while sampling: every logged error below 0.25 m (measured max ≈ 0.02 m, RMS 0.011)
    assert!(
        phase("sampling").max_position_error < 0.25,
        "{:?}",
        phase("sampling")
    );
    // resurfaces on the vertical axis to within 0.5 m of the 0.5 m target depth
    let last = run.log.records.last().unwrap();
    assert!(
        (last.eta[2] - 0.5).abs() < 0.5,
        "final depth {}",
        last.eta[2]
    );
    assert!(
        phase("resurface").max_position_error < 1.0,
        "{:?}",
        phase("resurface")
    );
    // the solver never fell back
    assert_eq!(m.flagged_samples, 0);
    // ε within its limits
    let (lo, hi) = params.eps_p_x_range();
    assert!(m.eps_p_range[0] >= lo && m.eps_p_range[1] <= hi);
    assert!(m.eps_b_range[0] >= 0.0 && m.eps_b_range[1] <= params.eps_b_max);
    // the plant only ever received what the jets produce: nothing in heave, roll or pitch,
    // and in surge, sway, yaw exactly B u of the logged thrusts
    let b = hauv_model::configuration_matrix(&params.jets);
    for r in &run.log.records {
        for i in [2, 3, 4] {
            assert_eq!(
                r.tau_applied[i],
                0.0,
                "t = {}: τ_{} = {}",
                r.t,
                i + 1,
                r.tau_applied[i]
            );
        }
        let bu = b * nalgebra::Vector3::from(r.thrust);
        assert!((bu - r.tau_applied).amax() <= 1e-12, "t = {}", r.t);
        for (j, jet) in params.jets.iter().enumerate() {
            assert!(r.thrust[j] >= jet.thrust_min && r.thrust[j] <= jet.thrust_max);
        }
        assert!((r.unmet - (r.tau - r.tau_applied)).amax() <= 1e-9);
    }
    // the ε-subsystem did the depth work: water was pumped and the battery moved
    assert!(m.ballast_pumped > 0.1 && m.battery_travel > 0.005, "{m:?}");
}

/// The paper's own mission (1 m/s transit, 0.25 m/s vertical ascent) cannot be flown by the
/// real actuators: with allocation it does not track (the hull is unstable in pitch above
/// ≈ 0.45 m/s without a pitch thruster, and the ascent needs ≈ 15 N the ballast cannot give),
/// while the idealised modes track it to centimetres. This is the finding, asserted so that a
/// change that hides it is noticed.
#[test]
fn the_papers_mission_needs_the_idealised_actuators() {
    let params = ValidParams::folaga();
    let mut mission = Mission::sampling();
    let rms = |mission: &Mission| {
        let run = simulate(mission, &params, &mut |_| {});
        let m = metrics(&run, &params);
        m.phases
            .iter()
            .find(|p| p.name == "transit")
            .map(|p| p.rms_position_error)
            .unwrap_or(f64::INFINITY)
    };
    let paper = rms(&mission);
    mission.actuation = Actuation::Allocation;
    let real = rms(&mission);
    assert!(paper < 0.2, "paper mode tracks: {paper}");
    assert!(
        real > 10.0 * paper.max(0.1),
        "allocation cannot: {real} m RMS vs {paper}"
    );
}

#[test]
fn ideal_mode_freezes_eps() {
    let params = ValidParams::folaga();
    let mut mission = Mission::sampling_real();
    mission.actuation = Actuation::Ideal;
    let run = simulate(&mission, &params, &mut |_| {});
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let m = metrics(&run, &params);
    assert!(m.ballast_pumped < 1e-9 && m.battery_travel < 1e-9, "{m:?}");
    // tracks like the paper mode: the start's sway transient against the current is the
    // largest error (measured 0.59 m), then centimetres
    assert!(
        m.phases.iter().all(|p| p.max_position_error < 1.0),
        "{:?}",
        m.phases
    );
    assert!(m.phases[1].max_position_error < 0.05, "{:?}", m.phases[1]);
}

/// The run's counts of fallback samples: with clarabel allowed one iteration every sample of
/// the real mission falls back (flagged in its record, and counted once), with the default 50
/// none does and none is solved at reduced accuracy. 40 samples (2 s) of the real mission.
#[test]
fn fallback_samples_are_counted_once_each() {
    let params = ValidParams::folaga();
    for max_iter in [1, 50] {
        let mut mission = Mission::sampling_real();
        mission.allocation.max_iter = max_iter;
        let mut cl = ClosedLoop::new(&mission, &params);
        let mut flagged = 0;
        for _ in 0..40 {
            let rec = cl.step(true).unwrap().expect("recorded");
            flagged += usize::from(rec.flagged);
        }
        assert_eq!(cl.flagged_samples, flagged, "max_iter {max_iter}");
        assert_eq!(
            flagged,
            if max_iter == 1 { 40 } else { 0 },
            "max_iter {max_iter}"
        );
        assert_eq!(cl.almost_solved_samples, 0, "max_iter {max_iter}");
    }
}
