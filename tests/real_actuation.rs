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

/// The paper's own mission (1 m/s transit, 0.25 m/s ascent) flown with the real actuators,
/// and *why* it fails, asserted as a mechanism rather than as "tracks badly" (which any
/// regression would also pass): the jets keep surge, sway and yaw (their unmet demand stays
/// below 1 % of their reach) until the coupled heave–pitch mode departs — above the 0.65 m/s
/// where `linearize` puts its sign change (`hauv-model/tests/envelope.rs`) — and within a
/// minute both ε-actuators are at their limits (battery at the end of its travel, tank at a
/// bound): nothing is left to stop the pitch. The idealised mode tracks the same mission to
/// centimetres.
#[test]
fn the_papers_mission_needs_the_idealised_actuators() {
    let params = ValidParams::folaga();
    let mut mission = Mission::sampling();
    let paper = simulate(&mission, &params, &mut |_| {});
    let m = metrics(&paper, &params);
    let rms = m
        .phases
        .iter()
        .find(|p| p.name == "transit")
        .unwrap()
        .rms_position_error;
    assert!(rms < 0.2, "paper mode tracks: {rms}");
    mission.actuation = Actuation::Allocation;
    let real = simulate(&mission, &params, &mut |_| {});
    let recs = &real.log.records;
    let depart = recs
        .iter()
        .position(|r| r.eta[4].abs() > 15f64.to_radians())
        .expect("the pitch departs");
    let t_dep = recs[depart].t;
    // the surge speed at departure is past the linear boundary (measured 0.74 m/s)
    assert!(
        recs[depart].nu[0] > 0.65,
        "u = {} at departure",
        recs[depart].nu[0]
    );
    // before it, the jets meet surge, sway and yaw (measured RMS 0.011 N, 0.005 N, 0.0005 N·m)
    let reach = [20.0, 8.0, 0.0, 0.0, 0.0, 5.6];
    for i in [0, 1, 5] {
        let before = &recs[..depart];
        let rms =
            (before.iter().map(|r| r.unmet[i].powi(2)).sum::<f64>() / before.len() as f64).sqrt();
        assert!(
            rms < 0.01 * reach[i],
            "DOF {}: unmet RMS {rms} before the departure",
            i + 1
        );
    }
    // within a minute, the battery is at the end of its travel and the tank at a bound
    let (lo, hi) = params.eps_p_x_range();
    let window = recs.iter().filter(|r| r.t >= t_dep && r.t <= t_dep + 60.0);
    let (mut battery, mut tank) = (false, false);
    for r in window {
        battery |= r.eps_p >= hi - 1e-3 || r.eps_p <= lo + 1e-3;
        tank |= r.eps_b <= 1e-3 || r.eps_b >= params.eps_b_max - 1e-3;
    }
    assert!(
        battery && tank,
        "battery at its end: {battery}, tank at a bound: {tank} (t = {t_dep} s)"
    );
    let rm = metrics(&real, &params);
    let transit = rm.phases.iter().find(|p| p.name == "transit").unwrap();
    assert!(transit.max_pitch > 30f64.to_radians(), "{transit:?}");
}

/// Two hours of station keeping with the real actuators (`sampling-real`, its sampling hold
/// lengthened to 7200 s): the demand and the adapted consequents stay bounded — compared
/// between the first and the last half hour of the hold, they do not grow — and the roll,
/// which nothing can push, is left out of integral action and adaptation: its demand stays at
/// the PD's few hundredths of a N·m (it reached 860 N·m with β₄ ≈ 920 before the controller
/// knew roll is passive). Bounds, measured / asserted: |τ_d| ≤ 2.4 / 5 N (N·m) in every DOF,
/// |β| ≤ 3.3 / 10, position error while sampling 0.4 mm / 5 mm RMS (it was 0.048 m with the
/// 2-s filter and 10-s horizon before: "no worse than today" with room).
#[test]
fn two_hours_of_station_keeping_keep_demand_and_beta_bounded() {
    let params = ValidParams::folaga();
    let mut mission = Mission::sampling_real();
    mission.phases[1].hold = 7200.0;
    let run = simulate(&mission, &params, &mut |_| {});
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let w = &run.phases[1];
    let hold: Vec<_> = run
        .log
        .records
        .iter()
        .filter(|r| r.t >= w.arrive && r.t <= w.end)
        .collect();
    let beta_max = |r: &&hauv_sim::Record| r.beta.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for r in &hold {
        assert!(r.tau.amax() <= 5.0, "t = {}: τ_d = {}", r.t, r.tau);
        assert!(beta_max(r) <= 10.0, "t = {}: β = {:?}", r.t, r.beta);
        assert!(
            r.tau[3].abs() <= 0.1,
            "t = {}: roll demand {}",
            r.t,
            r.tau[3]
        );
        assert!(!r.actuated[3] && r.held_beta[3]);
    }
    let l = hold[0].beta.len() / 6;
    assert!(
        hold.iter()
            .all(|r| r.beta[3 * l..4 * l].iter().all(|b| *b == 0.0))
    );
    let half_hour = (1800.0 / mission.sim.log_every) as usize;
    let (first, last) = (&hold[..half_hour], &hold[hold.len() - half_hour..]);
    let peak = |s: &[&hauv_sim::Record], f: &dyn Fn(&hauv_sim::Record) -> f64| {
        s.iter().map(|r| f(r)).fold(0.0, f64::max)
    };
    for i in 0..6 {
        let (a, b) = (
            peak(first, &|r| r.tau[i].abs()),
            peak(last, &|r| r.tau[i].abs()),
        );
        // no growth: the last half hour within the first's peak plus 1 % of the 5 N bound
        assert!(b <= a + 0.05, "DOF {}: |τ_d| peak {a} then {b}", i + 1);
    }
    let (a, b) = (
        peak(first, &|r| beta_max(&r)),
        peak(last, &|r| beta_max(&r)),
    );
    assert!(b <= a + 0.1, "β peak {a} then {b}");
    let m = metrics(&run, &params);
    let sampling = m.phases.iter().find(|p| p.name == "sampling").unwrap();
    assert!(sampling.rms_position_error < 0.005, "{sampling:?}");
    assert!(sampling.max_pitch < 1f64.to_radians(), "{sampling:?}");
}

/// A current beyond the lateral jets (12 N from the west on a hull heading 37°: 9.6 N across
/// it against 8 N of sway) pushes the vehicle off its station: the shortfall reaches the
/// controller, and the earth-frame integral that would push sway further is held — it grows
/// by less than 1 % of ∫|ỹ|dt, what the paper's law would have integrated (measured: 6.7 against
/// ≈ 34 000 m·s of error).
#[test]
fn a_current_beyond_the_jets_does_not_wind_up_the_integral() {
    let p = ValidParams::folaga();
    let mut m = Mission::sampling_real();
    m.start = [80.0, 60.0, 10.0, 0.0, 0.0, 0.6435011087932844];
    m.phases.truncate(1);
    m.phases[0].hold = 600.0;
    m.current = hauv_model::SeaCurrent::Force {
        f_w: [12.0, 0.0, 0.0],
        angles_w: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
    };
    let mut cl = ClosedLoop::new(&m, &p);
    let h = m.controller.sample_time;
    let (mut held, mut err) = (0usize, 0.0);
    for _ in 0..(600.0 / h) as usize {
        let rec = cl.step(true).unwrap().expect("recorded");
        held += usize::from(rec.held_integral[1]);
        err += rec.eta_tilde[1].abs() * h;
    }
    assert!(err > 1000.0, "the station is lost: ∫|ỹ| = {err}");
    assert!(held > 1000, "the y integral was held at {held} samples");
    let int_y = cl.controller.state.integral[1].abs();
    assert!(int_y < 0.01 * err, "∫ỹ = {int_y} against ∫|ỹ| = {err}");
}

/// The paper's job with the real actuators (`sampling-pitched`): the paper's station (361 m,
/// 30 m deep) at 0.5 m/s — below the 0.575 m/s the closed loop holds (`transit_sweep`) — four
/// minutes of sampling, and the paper's 0.25 m/s ascent flown along the hull at 30° of pitch.
/// Measured: transit 0.153 m RMS, station 0.4 mm, ascent 0.019 m with the pitch within 0.1° of
/// its 30°, the vertical speed at its 0.25 m/s peak; asserted with room.
#[test]
fn the_papers_job_flown_as_a_pitched_ascent_tracks() {
    let params = ValidParams::folaga();
    let mission = Mission::sampling_pitched();
    assert_eq!(mission.actuation, Actuation::Allocation);
    let run = simulate(&mission, &params, &mut |_| {});
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let m = metrics(&run, &params);
    let phase = |n: &str| m.phases.iter().find(|p| p.name == n).unwrap();
    assert!(
        phase("transit").rms_position_error < 0.3,
        "{:?}",
        phase("transit")
    );
    assert!(
        phase("sampling").rms_position_error < 0.01,
        "{:?}",
        phase("sampling")
    );
    let ascent = phase("ascent");
    assert!(ascent.rms_position_error < 0.1, "{ascent:?}");
    assert!(
        ascent.max_attitude_error[1] < 1f64.to_radians(),
        "{ascent:?}"
    );
    assert!((ascent.max_pitch - 30f64.to_radians()).abs() < 1f64.to_radians());
    // the climb: the paper's 0.25 m/s of ascent rate, reached
    let w = run.phases.iter().find(|p| p.name == "ascent").unwrap();
    let rate = run
        .log
        .records
        .windows(2)
        .filter(|p| p[0].t >= w.start && p[1].t <= w.end)
        .map(|p| -(p[1].eta[2] - p[0].eta[2]) / (p[1].t - p[0].t))
        .fold(f64::NEG_INFINITY, f64::max);
    assert!((rate - 0.25).abs() < 0.02, "peak climb rate {rate} m/s");
    // depth in the water all the way, station at the paper's 30 m
    assert!(run.log.records.iter().all(|r| r.eta[2] > 0.0));
    assert_eq!(mission.phases[1].to[2], 30.0);
    assert_eq!(m.flagged_samples, 0);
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

/// The run's counts of fallback samples: with clarabel allowed one iteration, and jets that
/// slew 0.01 N/s (a slew bound active at every sample, so none is solved in closed form),
/// every sample of the real mission falls back (flagged in its record, and counted once);
/// with the default 50 none does and none is solved at reduced accuracy. 40 samples of the
/// real mission.
#[test]
fn fallback_samples_are_counted_once_each() {
    let mut p = hauv_model::VehicleParams::folaga();
    for j in &mut p.jets {
        j.slew_rate = 0.01;
    }
    let params = p.validated("slow jets").unwrap();
    for max_iter in [1, 50] {
        let mut mission = Mission::sampling_real();
        mission.allocation.max_iter = max_iter;
        let mut cl = ClosedLoop::new(&mission, &params);
        let (mut flagged, mut almost) = (0, 0);
        for _ in 0..40 {
            let rec = cl.step(true).unwrap().expect("recorded");
            flagged += usize::from(rec.flagged);
            almost += usize::from(rec.almost_solved);
        }
        assert_eq!(almost, cl.almost_solved_samples, "max_iter {max_iter}");
        assert_eq!(cl.flagged_samples, flagged, "max_iter {max_iter}");
        assert_eq!(
            flagged,
            if max_iter == 1 { 40 } else { 0 },
            "max_iter {max_iter}"
        );
        assert_eq!(cl.almost_solved_samples, 0, "max_iter {max_iter}");
        assert_eq!(cl.interior_samples, 0, "max_iter {max_iter}");
    }
}
