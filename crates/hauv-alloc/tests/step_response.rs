//! The slow channel's step response: a constant extra heave or pitch force asked of the
//! allocation, with the ε-actuators following their commanded rates and the controller's
//! compensation of g(η, ε) taking back what the ε-subsystem delivers, as in the closed loop.
//! The delivered force is −(g(ε) − g(ε₀)), computed by `restoring_forces` (not by G).

use hauv_alloc::{AllocInput, AllocSettings, Allocator};
use hauv_model::{Epsilon, VehicleParams, restoring_forces};
use nalgebra::{Vector3, Vector6};

/// Seconds until the force delivered in DOF `dof` first reaches 63 % of `target`, and the
/// largest force delivered in the other slow DOF meanwhile.
fn rise_time(dof: usize, target: f64, settings: AllocSettings) -> (f64, f64) {
    let p = VehicleParams::folaga();
    let ts = 0.02;
    let mut a = Allocator::new(&p, settings, ts).unwrap();
    let eta = Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
    let mut eps = Epsilon::new(Vector3::from(p.eps_p_mid), p.eps_b_neutral());
    let g0 = restoring_forces(&p, &eta, &eps);
    let other = if dof == 2 { 4 } else { 2 };
    let mut cross = 0.0f64;
    for k in 0..20_000 {
        let delivered = -(restoring_forces(&p, &eta, &eps) - g0);
        if delivered[dof] >= 0.632 * target {
            return (k as f64 * ts, cross);
        }
        cross = cross.max(delivered[other].abs());
        let mut tau_d = Vector6::zeros();
        tau_d[dof] = target - delivered[dof];
        tau_d[other] = -delivered[other];
        let al = a.allocate(&AllocInput { tau_d, eta, eps });
        eps.p.x += al.eps_rate.p_rate * ts;
        eps.b += al.eps_rate.b_rate * ts;
    }
    (f64::INFINITY, cross)
}

/// With each ε-rate's penalty scaled to its authority, heave (ballast) and pitch (battery,
/// with the bow tank's help) close a small step with the same time constant,
/// H·(1 + eps_penalty) = 3 s × 1.26 ≈ 3.8 s (first-order: 63 % at one time constant), up to
/// the 0.1-s filter and the sampling (±0.5 s); measured 3.72 s and 3.70 s. One absolute
/// penalty for both rates, H = 10 s and T_f = 2 s (before) gave 11.3 s in heave and 269 s in
/// pitch in this same harness: the battery's pitch authority was 26× below its penalty. The step keeps clear of the rate limits (0.5 N in heave needs ≤ 0.13 N/s of the
/// pump's 0.2; 0.1 N·m in pitch ≤ 0.03 of the battery's 0.06 N·m/s), and the other DOF stays
/// within 10 % of the step.
#[test]
fn heave_and_pitch_close_a_step_with_the_documented_time_constant() {
    let s = AllocSettings::default();
    let tc = s.horizon * (1.0 + s.eps_penalty);
    for (dof, target, unit) in [(2, 0.5, "N"), (4, 0.1, "N·m")] {
        let (t63, cross) = rise_time(dof, target, s);
        println!(
            "DOF {}: 63 % of {target} {unit} after {t63:.2} s (cross-coupling {cross:.4})",
            dof + 1
        );
        assert!(
            (t63 - tc).abs() < 0.5,
            "DOF {}: {t63} s against {tc} s",
            dof + 1
        );
        assert!(
            cross <= 0.1 * target,
            "DOF {}: cross-coupling {cross}",
            dof + 1
        );
    }
}
