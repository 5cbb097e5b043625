//! The closed loop of Sec. V: the default mission does what the paper describes, the fixed
//! step is converged, failures stop cleanly, α̇ is the derivative of α.

use hauv_control::{Controller, ControllerSettings, Measurement, Reference, SigmoidLeg};
use hauv_model::{Epsilon, ValidParams};
use hauv_sim::{ClosedLoop, Integrator, Mission, metrics, simulate};
use nalgebra::{Vector3, Vector6};

#[test]
fn default_mission_reaches_samples_and_resurfaces() {
    let mission = Mission::sampling();
    let params = ValidParams::folaga();
    let run = simulate(&mission, &params, &mut |_| {});
    assert!(run.failure.is_none(), "{:?}", run.failure);
    let m = metrics(&run, &params);
    let phase = |n: &str| m.phases.iter().find(|p| p.name == n).unwrap();
    // reaches the sampling point: within 0.1 m at the end of the transit (measured ≈ 0.004 m)
    assert!(
        phase("transit").final_position_error < 0.1,
        "{:?}",
        phase("transit")
    );
    // holds station while sampling: every logged position error below 0.05 m (measured ≈ 0.002)
    assert!(
        phase("sampling").max_position_error < 0.05,
        "{:?}",
        phase("sampling")
    );
    // resurfaces: ends near 0.5 m depth, same horizontal position, without horizontal drift
    let last = run.log.records.last().unwrap();
    assert!(
        (last.eta[2] - 0.5).abs() < 0.1,
        "final depth {}",
        last.eta[2]
    );
    assert!((last.eta[0] - 300.0).abs() < 0.1 && (last.eta[1] - 200.0).abs() < 0.1);
    let resurf = &run.phases[2];
    let drift = run
        .log
        .records
        .iter()
        .filter(|r| r.t >= resurf.start)
        .map(|r| ((r.eta[0] - 300.0).powi(2) + (r.eta[1] - 200.0).powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(
        drift < 0.1,
        "horizontal drift {drift} m while resurfacing on the vertical axis"
    );
    // ε stays inside its limits
    let (lo, hi) = params.eps_p_x_range();
    assert!(
        m.eps_p_range[0] >= lo && m.eps_p_range[1] <= hi,
        "{:?}",
        m.eps_p_range
    );
    assert!(
        m.eps_b_range[0] >= 0.0 && m.eps_b_range[1] <= params.eps_b_max,
        "{:?}",
        m.eps_b_range
    );
    for r in &run.log.records {
        assert!(r.eps_p_dot.abs() <= params.eps_p_rate_max * (1.0 + 1e-9));
        assert!(r.eps_b_dot.abs() <= params.eps_b_rate_max * (1.0 + 1e-9));
    }
}

#[test]
fn beta_adapts_in_transit_and_settles_while_sampling() {
    // Fig. 6: the consequents move during the transit, and the adaptation "terminates" while
    // sampling: their change over the sampling phase is a small fraction of the transit's.
    let mission = Mission::sampling();
    let run = simulate(&mission, &ValidParams::folaga(), &mut |_| {});
    let at = |t: f64| {
        &run.log
            .records
            .iter()
            .min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs()))
            .unwrap()
            .beta
    };
    let change = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let w = &run.phases;
    let transit = change(at(w[0].start), at(w[0].end));
    let sampling = change(at(w[1].start + 30.0), at(w[1].end));
    assert!(transit > 1.0, "β barely moved in transit ({transit})");
    assert!(
        sampling < 0.05 * transit,
        "β still adapting while sampling: {sampling} vs {transit}"
    );
}

fn end_state(mut m: Mission, samples: usize) -> Vector6<f64> {
    let mut cl = ClosedLoop::new(&m.clone(), &ValidParams::folaga());
    m.sim.tail = 0.0;
    for _ in 0..samples {
        cl.step(false).unwrap();
    }
    cl.state.eta
}

#[test]
fn fixed_step_is_converged() {
    // 300 s of the transit (15 000 controller samples at 50 Hz), including the start transient.
    let base = Mission::sampling();
    let n = (300.0 / base.controller.sample_time).round() as usize;
    let coarse = end_state(base.clone(), n);
    let mut half = base.clone();
    half.sim.dt = base.sim.dt / 2.0;
    let fine = end_state(half, n);
    let mut adaptive = base.clone();
    adaptive.sim.integrator = Integrator::Dopri;
    adaptive.sim.rtol = 1e-10;
    adaptive.sim.atol = 1e-12;
    let reference = end_state(adaptive, n);
    // RK4 at h = 20 ms (one step a controller sample): global error ~ C h⁴, measured
    // ≈ 6e-11 m against both the half step and the adaptive 5(4) solution at 1e-10 relative
    // tolerance (3e-12 m at 10 ms: 20×, fourth order); 1e-9 m leaves room for other
    // machines' rounding and would still catch a first- or second-order slip.
    let d_half = (coarse - fine).amax();
    let d_ref = (coarse - reference).amax();
    eprintln!("dt vs dt/2: {d_half:e}, RK4 vs DoPri: {d_ref:e}");
    assert!(d_half < 1e-9, "dt vs dt/2: {d_half:e}");
    assert!(d_ref < 1e-9, "RK4 vs Dormand–Prince: {d_ref:e}");
    // guard: the vehicle really moved
    assert!(
        (coarse - Vector6::from(base.start))
            .fixed_rows::<3>(0)
            .norm()
            > 5.0
    );
}

#[test]
fn divergence_stops_with_time_and_state_and_keeps_the_log() {
    let mut m = Mission::sampling();
    // a velocity gain far beyond what a 50 Hz zero-order hold can take on the roll axis
    // (h·K₂/I_x ≈ 0.02 · 50 / 0.074 ≈ 13.5, against 2)
    m.controller.k2[3] = 50.0;
    let run = simulate(&m, &ValidParams::folaga(), &mut |_| {});
    let e = run.failure.expect("must fail");
    let msg = e.to_string();
    assert!(msg.starts_with("t = ") && msg.contains("η = "), "{msg}");
    assert!(
        !run.log.records.is_empty(),
        "what was simulated before the failure is kept"
    );
}

#[test]
fn bad_mission_files_name_the_field() {
    let dir = std::env::temp_dir().join(format!("hauv-mission-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = serde_json::to_value(Mission::sampling()).unwrap();
    let write = |name: &str, v: &serde_json::Value| {
        let p = dir.join(name);
        std::fs::write(&p, serde_json::to_string_pretty(v).unwrap()).unwrap();
        p
    };
    let mut v = good.clone();
    v["phases"][1]["v_max"] = serde_json::json!(-1.0);
    let e = Mission::from_file(&write("a.json", &v))
        .unwrap_err()
        .to_string();
    assert!(e.contains("phases[1].v_max"), "{e}");
    let mut v = good.clone();
    v["sim"]["dt"] = serde_json::json!(0.015); // ≤ the 0.02 s sample, but no divisor of it
    let e = Mission::from_file(&write("b.json", &v))
        .unwrap_err()
        .to_string();
    assert!(e.contains("sim.dt") && e.contains("divisor"), "{e}");
    let mut v = good.clone();
    v["controller"]["k2"][0] = serde_json::json!(0.0);
    let e = Mission::from_file(&write("c.json", &v))
        .unwrap_err()
        .to_string();
    assert!(e.contains("controller.k2[0]"), "{e}");
    let mut v = good.clone();
    v["sim"]["dtt"] = serde_json::json!(0.01);
    let e = Mission::from_file(&write("d.json", &v))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("unknown field `dtt`") && e.contains("sim"),
        "{e}"
    );
}

#[test]
fn alpha_dot_is_the_derivative_of_alpha() {
    // Along η(t) = η₀ + a t + b t², ν(t) = J⁻¹(η)η̇ (so Eq. 7 holds), with the integral state
    // advanced exactly, α̇ from the controller matches central differences of α.
    let params = ValidParams::folaga();
    let c0 = Controller::new(ControllerSettings::default(), (*params).clone());
    let leg = SigmoidLeg::between(
        &[0.0; 6],
        &[50.0, 20.0, 10.0, 0.0, 0.0, 0.3],
        0.0,
        1.0,
        0.05,
    );
    let reference = Reference {
        start: [0.0; 6],
        legs: vec![leg],
    };
    let a = Vector6::new(0.9, 0.3, 0.1, 0.02, -0.01, 0.03);
    let b = Vector6::new(0.01, -0.02, 0.005, 0.001, 0.002, -0.001);
    let eta0 = Vector6::new(1.0, 2.0, 5.0, 0.05, -0.1, 0.2);
    let meas = |t: f64| {
        let eta = eta0 + a * t + b * (t * t);
        let eta_dot = a + b * (2.0 * t);
        let nu = hauv_model::jacobian_inverse(&eta).unwrap() * eta_dot;
        Measurement {
            eta,
            nu,
            eps: Epsilon::new(Vector3::from(params.eps_p_mid), 0.5),
            eps_dot: Epsilon::zero(),
        }
    };
    // ∫η̃ from 0 to t by Simpson on a fine grid (exact to ~1e-12 for these smooth signals)
    let integral = |t: f64| {
        let n = 2000;
        let h = t / n as f64;
        let f = |s: f64| meas(s).eta - reference.at(s).eta;
        let mut acc = f(0.0) + f(t);
        for k in 1..n {
            acc += f(k as f64 * h) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        acc * (h / 3.0)
    };
    let alpha = |t: f64| {
        let mut c = c0.clone();
        c.state.integral = integral(t);
        c.compute(&reference.at(t), &meas(t)).unwrap()
    };
    let t = 7.0;
    let h = 1e-3;
    let fd = (alpha(t + h).alpha - alpha(t - h).alpha) / (2.0 * h);
    let exact = alpha(t).alpha_dot;
    // central differences: error O(h²)·|α'''| ≈ 1e-6·O(1), plus roundoff eps/h ≈ 2e-13
    assert!((fd - exact).amax() < 1e-6, "{}", (fd - exact).amax());
    // guard: α̇ is not trivially small
    assert!(exact.amax() > 1e-3);
}

#[test]
fn robust_modifications_bound_beta() {
    // projection keeps every consequent in its box; σ-modification pulls β towards 0
    let params = ValidParams::folaga();
    let mut m = Mission::sampling();
    m.controller.fuzzy.beta_box = Some(1.0);
    let run = simulate(&m, &params, &mut |_| {});
    assert!(run.failure.is_none());
    assert!(
        run.log
            .records
            .iter()
            .all(|r| r.beta.iter().all(|b| b.abs() <= 1.0))
    );
    let plain = simulate(&Mission::sampling(), &params, &mut |_| {});
    let peak = |r: &hauv_sim::Run| {
        r.log
            .records
            .iter()
            .flat_map(|x| x.beta.iter())
            .fold(0.0f64, |a, b| a.max(b.abs()))
    };
    assert!(
        peak(&plain) > 1.0,
        "guard: without projection β leaves the box ({})",
        peak(&plain)
    );
    let mut s = Mission::sampling();
    s.controller.fuzzy.sigma_mod = 0.05;
    let run_s = simulate(&s, &params, &mut |_| {});
    assert!(run_s.failure.is_none());
    assert!(
        peak(&run_s) < peak(&plain),
        "σ-modification must shrink β: {} vs {}",
        peak(&run_s),
        peak(&plain)
    );
}
