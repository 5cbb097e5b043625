//! What the closed loop reports besides the trajectory, each against a value known
//! independently: the disturbance its controller sees (Eq. 6's d), its divergence guard, the
//! adaptive integrator's step count and limit, and a run's samples, log rows and progress.

use hauv_model::{SeaCurrent, ValidParams, mass_distribution, rotation_body_to_ned};
use hauv_sim::{ClosedLoop, Integrator, Mission, ParamScale, SimError, simulate};
use nalgebra::Vector6;

/// The built-in mission with the controller's model exact and no neglected dynamics.
fn exact_model(mut m: Mission) -> Mission {
    m.controller_params = ParamScale {
        m_s: 1.0,
        i_s: 1.0,
        m_a: 1.0,
        d_l: 1.0,
        d_q: 1.0,
        cog_offset: [0.0; 3],
        why: None,
    };
    m.neglected_dynamics = false;
    m
}

/// With the controller's model equal to the plant, Eq. 6 leaves only what the model lacks:
/// nothing without a current, and the current's wrench (with the opposite sign, d being on
/// the left of Eq. 6) with one. The wrench is written out here: the NED force in the body
/// frame, acting at the centre of gravity.
#[test]
fn the_disturbance_the_controller_sees_is_what_its_model_lacks() {
    let params = ValidParams::folaga();
    let force = SeaCurrent::Force {
        f_w: [3.0, -2.0, 1.5],
        angles_w: [0.1, -0.2, 0.3],
    };
    for current in [SeaCurrent::None, force] {
        let mut m = exact_model(Mission::sampling());
        m.current = current;
        let mut cl = ClosedLoop::new(&m, &params);
        let mut checked = 0;
        for k in 0..400 {
            let x = cl.state;
            let Some(rec) = cl.step(k % 10 == 0).unwrap() else {
                continue;
            };
            let fb = rotation_body_to_ned(&x.eta).transpose() * current.force_ned();
            let mo = mass_distribution(&*params, &x.eps).r_g.cross(&fb);
            let f_c = Vector6::new(fb.x, fb.y, fb.z, mo.x, mo.y, mo.z);
            // two assemblies of the same forces (the plant's fast path and the controller's
            // model_terms) of magnitude ≲ 10² N, solved and re-multiplied by M (cond ≲ 10²)
            let scale = rec.tau.amax().max(f_c.amax()).max(1.0);
            assert!(
                (rec.d + f_c).amax() <= 1e-10 * scale,
                "t = {}: d = {:?}, −f_c = {:?}",
                rec.t,
                rec.d.as_slice(),
                (-f_c).as_slice()
            );
            checked += 1;
        }
        assert_eq!(checked, 40);
    }
}

/// The guard of the documented divergence test: a sample that ends faster than 20 m/s or
/// turning faster than 20 rad/s stops the run, naming which. (Surge and roll: the DOFs whose
/// damping is mild enough that 25 m/s or rad/s is integrated without overflow.)
#[test]
fn a_sample_ending_beyond_20_m_s_or_20_rad_s_is_divergence() {
    let params = ValidParams::folaga();
    for (i, v, what) in [
        (0, 25.0, "speed"),
        (0, -25.0, "speed"),
        (3, 25.0, "angular rate"),
        (3, -25.0, "angular rate"),
    ] {
        let mut cl = ClosedLoop::new(&Mission::sampling(), &params);
        cl.state.nu[i] = v;
        match cl.step(false) {
            Err(e @ SimError::Diverged { .. }) => {
                assert!(e.to_string().contains(what), "ν[{i}] = {v}: {e}")
            }
            r => panic!("ν[{i}] = {v}: expected divergence, found {r:?}"),
        }
    }
}

/// The adaptive integrator starts each sample at a quarter of the sample time. With loose
/// tolerances (10⁻², far above the first sample's error) that step is accepted and grows at
/// least threefold, so a second step, clipped, ends the sample: 2 steps, where a first try of
/// the whole sample would take 1. Its steps are counted against the run's limit: one attempt
/// short of the next sample's need is `LimitExceeded`.
#[test]
fn the_adaptive_integrator_counts_its_steps_against_the_limit() {
    let params = ValidParams::folaga();
    let mut m = Mission::sampling();
    m.sim.integrator = Integrator::Dopri;
    m.sim.rtol = 1e-2;
    m.sim.atol = 1e-2;
    let mut cl = ClosedLoop::new(&m, &params);
    cl.step(false).unwrap();
    assert_eq!(cl.adaptive_steps, 2);
    for _ in 0..20 {
        cl.step(false).unwrap();
    }
    let used = cl.adaptive_steps;
    assert!(used >= 42, "{used}");
    cl.max_adaptive_steps = used + 1;
    match cl.step(false) {
        Err(SimError::LimitExceeded(msg)) => {
            assert!(msg.contains("adaptive integrator"), "{msg}")
        }
        r => panic!("expected the step limit, found {r:?}"),
    }
}

/// A run takes ⌈duration / T_s⌉ samples, logs every `log_every / T_s`-th, counts
/// `T_s / dt` plant steps a sample, and reports its progress once per percent: 0 first, then
/// strictly increasing fractions below 1, then 1.
#[test]
fn a_run_takes_its_samples_logs_its_rows_and_reports_progress_once_a_percent() {
    let params = ValidParams::folaga();
    let m = Mission::sampling();
    let ts = m.controller.sample_time;
    let mut seen = Vec::new();
    let run = simulate(&m, &params, &mut |f| seen.push(f));
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let n = (m.duration() / ts).ceil() as usize;
    assert!(n > 100, "{n} samples: every percent is reached");
    // n sums of T_s (rounding of each addition)
    assert!((run.t_end - n as f64 * ts).abs() <= 1e-12 * n as f64 * ts);
    let every = (m.sim.log_every / ts).round() as usize;
    assert_eq!(run.log.records.len(), n.div_ceil(every));
    assert_eq!(run.steps, n * (ts / m.sim.dt).round() as usize);
    assert_eq!(seen.len(), 101, "0 %, …, 99 %, then done");
    assert_eq!((seen[0], seen[100]), (0.0, 1.0));
    assert!(seen.windows(2).all(|w| w[0] < w[1]), "{seen:?}");
    assert!(seen[99] < 1.0);
}
