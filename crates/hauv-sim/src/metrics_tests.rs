//! The metrics of a hand-made log of three records, 0.5 s apart, starting at t = 10 s (a log
//! need not start at 0): every number below is worked out by hand from the records.

use super::*;
use crate::closed_loop::{ClosedLoop, SimError};
use crate::log::Record;
use crate::mission::{Mission, PhaseWindow};
use hauv_model::VehicleParams;
use nalgebra::Vector6;

// sums of three products of short decimals: a few roundings
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-14 * b.abs().max(1.0)
}

fn v6(x: [f64; 6]) -> Vector6<f64> {
    Vector6::from(x)
}

/// A record with every field metrics reads set, from a real record (for β and the rest).
#[allow(clippy::too_many_arguments)]
fn record(
    base: &Record,
    t: f64,
    pos_err: [f64; 3],
    z: (f64, f64),
    saturated: (bool, bool, bool),
    tau_nu: ([f64; 6], [f64; 6]),
    depth: f64,
    eps: (f64, f64, f64, f64),
    unmet: [f64; 6],
    thrust: [f64; 3],
) -> Record {
    let mut r = base.clone();
    r.t = t;
    r.eta_tilde = v6([pos_err[0], pos_err[1], pos_err[2], 0.0, 0.0, 0.0]);
    r.z1 = v6([0.0, -z.0, 0.0, 0.0, 0.0, 0.0]);
    r.z2 = v6([0.0, 0.0, 0.0, z.1, 0.0, 0.0]);
    r.saturated = saturated.0;
    r.eps_saturated = (saturated.1, saturated.2);
    r.tau_applied = v6(tau_nu.0);
    r.nu = v6(tau_nu.1);
    r.eta = v6([0.0, 0.0, depth, 0.0, 0.0, 0.0]);
    (r.eps_b, r.eps_b_dot, r.eps_p, r.eps_p_dot) = eps;
    r.unmet = v6(unmet);
    r.thrust = thrust;
    // the Fòlaga with its real actuators: roll passive
    r.actuated = [true, true, true, false, true, true];
    r
}

fn run(failure: Option<SimError>, n: usize) -> (Run, VehicleParams) {
    let p = hauv_model::ValidParams::folaga();
    let mut cl = ClosedLoop::new(&Mission::sampling(), &p);
    let base = cl.step(true).unwrap().unwrap();
    let recs = [
        record(
            &base,
            10.0,
            [3.0, 4.0, 0.0],
            (0.1, 0.2),
            (true, true, false),
            (
                [2.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                [1.0, 0.0, 0.0, 0.0, 0.0, 0.5],
            ),
            10.0,
            (0.4, 0.01, 0.01, 0.001),
            [1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
        ),
        record(
            &base,
            10.5,
            [0.0, 0.0, 0.0],
            (0.3, 0.05),
            (false, true, true),
            // τ₃ν₃ = 3 is heave, which no thruster produces: not counted
            (
                [0.0, 4.0, 3.0, 0.0, 0.0, 0.0],
                [0.0, 0.5, 1.0, 0.0, 0.0, 0.5],
            ),
            -1.0,
            (0.6, -0.02, -0.02, -0.002),
            [0.0, -2.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
        ),
        record(
            &base,
            11.0,
            [1.0, 0.0, 0.0],
            (0.0, 0.0),
            (true, false, false),
            ([0.0; 6], [0.0; 6]),
            5.0,
            (0.5, 0.0, 0.0, 0.0),
            [0.0, 0.0, 0.0, 0.0, 0.0, 3.0],
            [0.0; 3],
        ),
    ];
    let window = |name: &str, start: f64, end: f64| PhaseWindow {
        name: name.into(),
        start,
        arrive: start,
        end,
    };
    let mut final_state = cl.state;
    final_state.eps.b = 0.45;
    final_state.eps.p.x = 0.03;
    let run = Run {
        log: crate::log::Log {
            records: recs[..n].to_vec(),
        },
        phases: vec![
            window("A", 0.0, 10.2),
            window("B", 10.2, 30.0),
            window("C", 40.0, 50.0),
        ],
        final_state,
        failure,
        steps: 0,
        t_end: 11.5,
        actuation: crate::Actuation::Allocation,
        flagged_samples: 7,
        almost_solved_samples: 2,
        interior_samples: 5,
        flags: vec![crate::watch::Flag::HeadingLoss { t: 3.0, error: 0.7 }],
        services: hauv_model::dof_services(&p),
    };
    (run, (*p).clone())
}

#[test]
fn the_integrals_and_extremes_of_a_log_are_its_left_point_sums() {
    let (r, p) = run(None, 3);
    // the Fòlaga's thrusters act in surge, sway and yaw (τ_max > 0)
    assert_eq!(p.tau_max, [20.0, 8.0, 0.0, 0.0, 0.0, 5.6]);
    let m = metrics(&r, &p);
    assert_eq!(m.phases.len(), 2);
    assert_eq!(m.phases_not_reached.len(), 1);
    assert_eq!(m.phases_not_reached[0].name, "C");
    let (a, b) = (&m.phases[0], &m.phases[1]);
    assert_eq!((a.samples, b.samples), (1, 2));
    assert!(close(a.rms_position_error, 5.0) && close(a.max_position_error, 5.0));
    assert!(close(a.final_position_error, 5.0));
    assert!(close(b.rms_position_error, 0.5f64.sqrt()) && close(b.max_position_error, 1.0));
    assert!(close(b.final_position_error, 1.0));
    assert_eq!(
        (a.max_z1, a.max_z2, b.max_z1, b.max_z2),
        (0.1, 0.2, 0.3, 0.05)
    );
    assert!(
        a.complete && b.complete,
        "a run that did not fail covers every phase it reached"
    );
    assert_eq!((m.max_z1, m.max_z2), (0.3, 0.2));
    // dt = 0.5 s: two saturated samples of the thrusters and of the depth loop, one of pitch
    assert!(close(m.thruster_saturation_time, 1.0));
    assert!(close(m.ballast_saturation_time, 1.0));
    assert!(close(m.battery_saturation_time, 0.5));
    // Σ |τᵢνᵢ| over surge, sway, yaw: (2·1 + 1·0.5) + 4·0.5 + 0, times dt
    assert!(close(m.thruster_energy, 2.25), "{}", m.thruster_energy);
    assert!(close(m.ballast_pumped, 0.015) && close(m.battery_travel, 0.0015));
    // pump work only below the surface: g·10 m·0.01 kg/s for one sample
    assert!(
        close(m.ballast_energy, p.g * 10.0 * 0.01 * 0.5),
        "{}",
        m.ballast_energy
    );
    // the ranges include the final state
    assert_eq!((m.eps_b_range, m.eps_p_range), ([0.4, 0.6], [-0.02, 0.03]));
    let rms = [1.0 / 3.0, 4.0 / 3.0, 0.0, 0.0, 0.0, 3.0].map(f64::sqrt);
    assert!(
        (0..6).all(|i| close(m.unmet_rms[i], rms[i])),
        "{:?}",
        m.unmet_rms
    );
    assert_eq!(m.unmet_max, [1.0, 2.0, 0.0, 0.0, 0.0, 3.0]);
    // stern jet 2 N at 1 m/s (its yaw-induced velocity is across its axis); fore jet 1 N at
    // 0.5 m/s sideways plus 0.5 rad/s of yaw at 0.7 m ahead, 0.85 m/s
    assert!(close(m.jet_energy, (2.0 + 0.85) * 0.5), "{}", m.jet_energy);
    assert_eq!(
        (m.simulated, m.actuation),
        (11.5, crate::Actuation::Allocation)
    );
    assert_eq!(
        (
            m.flagged_samples,
            m.almost_solved_samples,
            m.interior_samples
        ),
        (7, 2, 5)
    );
    assert_eq!(
        m.flags,
        vec![crate::watch::Flag::HeadingLoss { t: 3.0, error: 0.7 }]
    );
}

#[test]
fn a_failed_run_completes_only_the_phases_it_covered() {
    let stop = SimError::Interrupted {
        t: 11.5,
        state: String::new(),
    };
    let (mut r, p) = run(Some(stop), 3);
    let m = metrics(&r, &p);
    // the last record (11 s) plus one interval reaches past A's end (10.2 s), not B's (30 s)
    assert!(m.phases[0].complete && !m.phases[1].complete);
    // a window ending within that interval is covered; one ending exactly where it ends is
    // not (the run stopped somewhere in it, perhaps before the window's end)
    r.phases = ["within", "at"]
        .iter()
        .zip([11.2, 11.5])
        .map(|(name, end)| PhaseWindow {
            name: name.to_string(),
            start: 10.9,
            arrive: 10.9,
            end,
        })
        .collect();
    let m = metrics(&r, &p);
    assert_eq!(m.phases.len(), 2);
    assert!(
        m.phases[0].complete && !m.phases[1].complete,
        "{:?}",
        m.phases
    );
}

#[test]
fn a_single_record_has_no_interval_to_integrate() {
    let (r, p) = run(None, 1);
    let m = metrics(&r, &p);
    assert_eq!(m.phases.len(), 1);
    assert_eq!(
        (m.thruster_energy, m.ballast_pumped, m.jet_energy),
        (0.0, 0.0, 0.0)
    );
    assert_eq!(m.max_z2, 0.2);
}

/// Attitude errors, pitch and the split of z and V between actuated and passive DOF, per
/// phase, worked out by hand: the records' z₁ lies in sway (actuated), their z₂ in roll
/// (passive on the Fòlaga), so ‖z‖ actuated is |z₁,₂| and internal |z₂,₄|.
#[test]
fn attitude_errors_and_the_actuated_and_internal_parts_of_z_are_per_phase() {
    let (mut r, p) = run(None, 3);
    let att = [[0.1, -0.2, 0.3], [0.0, 0.4, -0.1], [-0.3, 0.0, 0.2]];
    for (rec, a) in r.log.records.iter_mut().zip(att) {
        for (k, x) in a.iter().enumerate() {
            rec.eta_tilde[3 + k] = *x;
        }
        rec.eta[4] = 2.0 * a[1];
        rec.v1 = a[0].abs();
        rec.v2 = a[1].abs();
        rec.v_internal = a[2].abs();
    }
    let m = metrics(&r, &p);
    use hauv_model::Service::*;
    assert_eq!(m.services, [Fast, Fast, Slow, Passive, Slow, Fast]);
    let (a, b) = (&m.phases[0], &m.phases[1]);
    // phase A holds the first record alone, B the other two
    assert_eq!(a.max_attitude_error, [0.1, 0.2, 0.3]);
    assert!((0..3).all(|k| close(a.rms_attitude_error[k], att[0][k].abs())));
    assert!(close(a.max_pitch, 0.4));
    assert_eq!(b.max_attitude_error, [0.3, 0.4, 0.2]);
    let rms = |x: f64, y: f64| ((x * x + y * y) / 2.0).sqrt();
    assert!(close(b.rms_attitude_error[0], rms(0.0, 0.3)));
    assert!(close(b.rms_attitude_error[1], rms(0.4, 0.0)));
    assert!(close(b.rms_attitude_error[2], rms(0.1, 0.2)));
    assert!(close(b.max_pitch, 0.8));
    // z: records (0.1, 0.2), (0.3, 0.05), (0, 0) in (sway z₁, roll z₂)
    assert_eq!((a.max_z_actuated, a.max_z_internal), (0.1, 0.2));
    assert_eq!((b.max_z_actuated, b.max_z_internal), (0.3, 0.05));
    assert_eq!((a.max_v_internal, b.max_v_internal), (0.3, 0.2));
    // V₁ + V₂ = |φ̃| + |θ̃| by construction: 0.3; then max(0.4, 0.3)
    assert!(close(a.max_v_actuated, 0.3) && close(b.max_v_actuated, 0.4));
}
