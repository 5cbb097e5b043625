//! One run's bound constants on a constructed log, every number worked out by hand: which
//! samples are settled (from T_s after a phase starts to its end, both ends included), ω* and
//! the least-squares error when z₂ stays at one value (Q is then constant, so the best fit is
//! the constant (max d + min d)/2 and least squares the mean), the three φ and radii, the
//! tightness, the integrated Eq. 16 between consecutive settled samples (gaps skipped), the
//! fraction outside the printed ball and the largest ‖β‖ over the whole log.

use hauv_campaign::{analyse, settling_time};
use hauv_model::{Epsilon, ModelForm, SeaCurrent, ValidParams, model_terms};
use hauv_sim::{Limits, Mission, PhaseWindow, Record, Run, simulate_with};
use nalgebra::{Vector3, Vector6};
use std::sync::atomic::{AtomicBool, Ordering};

/// The sampling mission with a known current and log interval, and a real run of it stopped
/// at its first progress report (its first record is the template of the constructed log).
fn setup() -> (Mission, ValidParams, Run) {
    let mut m = Mission::sampling();
    m.current = SeaCurrent::Force {
        f_w: [3.0, 4.0, 0.0],
        angles_w: [0.0, 0.0, 0.0],
    };
    m.sim.log_every = 0.5;
    let p = ValidParams::folaga();
    let stop = AtomicBool::new(false);
    let run = simulate_with(&m, &p, &Limits::default(), &stop, &mut |_| {
        stop.store(true, Ordering::Relaxed)
    });
    assert!(
        !run.log.records.is_empty(),
        "a stopped run keeps what it logged"
    );
    (m, p, run)
}

/// Disturbance of DOF `i` at settled sample `k` (of 8): a spike of 4 s_i at the last one.
const SCALE: [f64; 6] = [1.0, 2.0, 0.5, 0.0, 0.25, 3.0];
fn d_of(i: usize, k: usize) -> f64 {
    if k == 7 { 4.0 * SCALE[i] } else { 0.0 }
}

#[test]
fn every_bound_constant_is_what_the_log_gives() {
    let (m, p, mut run) = setup();
    let ts = settling_time(&m);
    assert_eq!(ts, 30.0); // 3 / min K₁ = 3 / 0.1
    // the log interval is max(log_every 0.5, controller sample time 0.05) = 0.5 s
    let rho = 0.1; // min over K₁ and K₂
    // two phases; settled: A [10 + 30, 45], B [45 + 30, 1031]
    run.phases = vec![
        PhaseWindow {
            name: "A".into(),
            start: 10.0,
            arrive: 20.0,
            end: 45.0,
        },
        // B starts where A ends (phases are contiguous): A's samples are not B's
        PhaseWindow {
            name: "B".into(),
            start: 45.0,
            arrive: 1010.0,
            end: 1031.0,
        },
    ];
    // settled times: 40 (= start + T_s), 40.5, 41, 42 (a gap of 2 dt: no pair), 42.5 | 1030,
    // 1030.5, 1031 (= end); unsettled: 39.5, 45.5, 1031.5
    let settled_t = [40.0, 40.5, 41.0, 42.0, 42.5, 1030.0, 1030.5, 1031.0];
    // ‖z‖ (z₁ only, z₂ = 0) against the printed radius 6 · max ω* / ϱ = 6 · 6 / 0.1 = 360:
    // three samples beyond it; A's largest is above B's, so a window of B that reached back
    // into A would report A's
    let zn = [100.0, 370.0, 950.0, 50.0, 10.0, 900.0, 20.0, 355.0];
    let phi = 36.0;
    let rhs = |z: f64| z * (phi - rho * z);
    // V changes by the trapezoid bound ± 1: the pairs (40, 40.5) and (1030.5, 1031) violate;
    // after the gaps (41 → 42, 42.5 → 1030) V may jump: those are not pairs. The bound is
    // positive on three pairs, a violating and a satisfied one among them, and negative on
    // two, so a wrong bound of either sign changes the count
    let pairs = [
        (0, 1, 1.0),
        (1, 2, -1.0),
        (3, 4, -1.0),
        (5, 6, -1.0),
        (6, 7, 1.0),
    ];
    let mut v1 = [0.0; 8];
    v1[3] = -2e3;
    v1[5] = 7e3;
    for (a, b, extra) in pairs {
        let bound = 0.5 * (rhs(zn[a]) + rhs(zn[b])) * (settled_t[b] - settled_t[a]);
        v1[b] = v1[a] + bound + extra;
    }
    let template = run.log.records[0].clone();
    let l = m.controller.fuzzy.rules();
    let rec = |t: f64, z: f64, d: Vector6<f64>, v1: f64, beta: Vec<f64>| {
        let mut r: Record = template.clone();
        r.t = t;
        r.z1 = Vector6::new(z, 0.0, 0.0, 0.0, 0.0, 0.0);
        r.z2 = Vector6::zeros();
        r.d = d;
        r.fuzzy = Vector6::from_fn(|i, _| 0.5 * SCALE[i]);
        r.v1 = v1;
        r.v2 = 0.0;
        r.beta = beta;
        r
    };
    let zero_beta = vec![0.0; 6 * l];
    let mut big_beta = zero_beta.clone();
    big_beta[0] = 3.0;
    big_beta[1] = 4.0;
    let spike = Vector6::repeat(1e3);
    let mut records = vec![rec(39.5, 5e3, spike, 0.0, big_beta)];
    for k in 0..8 {
        let d = Vector6::from_fn(|i, _| d_of(i, k));
        records.push(rec(settled_t[k], zn[k], d, v1[k], zero_beta.clone()));
        if k == 4 {
            records.push(rec(45.5, 5e3, spike, 0.0, zero_beta.clone()));
        }
    }
    records.push(rec(1031.5, 5e3, spike, 0.0, zero_beta.clone()));
    run.log.records = records;
    run.failure = None;
    run.t_end = 1031.5;

    let r = analyse(11, &run, &m, &p);
    assert_eq!(r.index, 11);
    assert_eq!(r.current_force, 5.0);
    assert_eq!((r.failure.clone(), r.simulated), (None, 1031.5));
    assert_eq!(r.actuation, m.actuation);
    assert_eq!(r.mdot_compensation, m.controller.mdot_compensation);
    let s = r.stats.expect("8 settled samples");
    assert_eq!(s.settled_samples, 8);
    // Q constant: ω* = (max d − min d)/2 = 2 s_i; least squares fits the mean s_i/2, so its
    // largest error is 4 s_i − s_i/2 = 3.5 s_i; the adapted F = s_i/2 errs by 3.5 s_i too
    // (the LP's interior-point tolerance, 1e-8 relative, on |d| ≤ 12)
    for (i, si) in SCALE.iter().enumerate() {
        assert!(
            (s.omega_star[i] - 2.0 * si).abs() < 1e-6,
            "{i}: {:?}",
            s.omega_star
        );
        assert!(
            (s.omega_ls[i] - 3.5 * si).abs() < 1e-9,
            "{i}: {:?}",
            s.omega_ls
        );
        assert!((s.omega_adapted[i] - 3.5 * si).abs() < 1e-12);
    }
    let w = [2.0, 4.0, 1.0, 0.0, 0.5, 6.0];
    let l2 = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs().max(1.0);
    assert_eq!(s.rho, rho);
    assert!(close(s.phi_printed, 36.0), "{}", s.phi_printed);
    assert!(close(s.phi_sqrt6, 6f64.sqrt() * 6.0));
    assert!(close(s.phi_l2, l2));
    assert!(close(s.radius_printed, 360.0));
    assert!(close(s.radius_l2, l2 / rho));
    // the level-set factor from the controller's M̂ at neutral ε
    let est = m.controller_estimates(&p);
    let eps = Epsilon::new(
        Vector3::from(est.eps_p_mid),
        est.eps_b_neutral().clamp(0.0, est.eps_b_max),
    );
    let mt = model_terms(
        &est,
        ModelForm::Corrected,
        &Vector6::zeros(),
        &Vector6::zeros(),
        &eps,
    )
    .unwrap();
    let ev = mt.mass_matrix().symmetric_eigenvalues();
    let factor = (ev.max().max(1.0) / ev.min().min(1.0)).sqrt();
    assert!(factor > 1.0 && close(s.level_factor, factor));
    assert!(close(s.radius_level, factor * l2 / rho));
    assert_eq!(s.empirical, 950.0);
    assert_eq!(
        s.empirical_per_phase,
        vec![("A".to_string(), 950.0), ("B".to_string(), 900.0)]
    );
    assert!(close(s.tightness_printed, 950.0 / 360.0));
    assert!(close(s.tightness_l2, 950.0 / (l2 / rho)));
    assert!(close(s.tightness_level, 950.0 / (factor * l2 / rho)));
    assert_eq!((s.eq16_violations, s.eq16_pairs), (2, 5));
    assert_eq!(s.outside_fraction, 3.0 / 8.0);
    assert_eq!(s.beta_norm_max, 5.0);
}

#[test]
fn fewer_than_two_settled_samples_measure_nothing() {
    let (m, p, mut run) = setup();
    let template = run.log.records[0].clone();
    run.phases = vec![PhaseWindow {
        name: "A".into(),
        start: 0.0,
        arrive: 1.0,
        end: 100.0,
    }];
    let at = |t: f64| Record {
        t,
        ..template.clone()
    };
    // one settled sample (30 s is T_s after the start): no statistics
    run.log.records = vec![at(29.5), at(30.0)];
    assert!(analyse(0, &run, &m, &p).stats.is_none());
    // two are enough
    run.log.records = vec![at(30.0), at(30.5)];
    let s = analyse(0, &run, &m, &p).stats.expect("two settled samples");
    assert_eq!((s.settled_samples, s.eq16_pairs), (2, 1));
}

/// Eq. 16 integrated with β moving: V = V₁ + V₂ + ½‖β − β*‖², with β* the LP's minimiser,
/// which is exact and unique when d is what the rules can represent (ω* = 0, so φ = 0 and
/// the bound is −ϱ‖z‖² dt); ‖z‖ counts z₂ as well as z₁; a pair 1.5 log intervals apart
/// still counts, one further apart does not.
#[test]
fn eq16_integrates_v_with_the_lp_beta_star_and_z_whole() {
    let (m, p, mut run) = setup();
    let fz = m.controller.fuzzy.clone();
    let l = fz.rules();
    assert_eq!(l, 3);
    let rho = 0.1;
    run.phases = vec![PhaseWindow {
        name: "W".into(),
        start: 0.0,
        arrive: 1.0,
        end: 100.0,
    }];
    // settled from 30 s; the gap 31.75 → 32.75 (2 log intervals) is not a pair, 31 → 31.75
    // (exactly 1.5) is
    let t = [30.0, 30.5, 31.0, 31.75, 32.75, 33.25, 33.75];
    let z2: [f64; 7] = [-0.2, 0.0, 0.2, 0.1, -0.1, 0.05, 0.15];
    let w: [f64; 7] = [0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5];
    let beta_true = |i: usize| [1.0 + i as f64, 2.0 - i as f64, 0.5 * i as f64];
    let q_of = |z: f64| {
        let mut q = [0.0; 3];
        fz.q(z, &mut q);
        q
    };
    // ‖z‖ = √(w² + 6 z₂²) (z₂ the same in every DOF)
    let zn: Vec<f64> = (0..7)
        .map(|k| (w[k] * w[k] + 6.0 * z2[k] * z2[k]).sqrt())
        .collect();
    // β_k = β* + k/2 in every entry: ½‖β_k − β*‖² = ½ · 18 · k²/4
    let half_beta = |k: usize| 0.5 * 18.0 * (k as f64 / 2.0).powi(2);
    let v2 = |k: usize| 0.1 * k as f64;
    // V near 10⁹, so the rounding allowance 10⁻¹² (|V_a| + |V_b|) ≈ 2·10⁻³ is far above both
    // the float rounding of V (10⁻⁷) and the LP's error in β* (≈ 10⁻⁵ in ½‖β − β*‖²):
    // margins ±1, and two at the allowance — half of it (allowed) and twice it (a violation)
    let tol = |a: f64, b: f64| 1e-12 * (a.abs() + b.abs());
    let mut vtot = [0.0; 7];
    vtot[0] = 1e9;
    vtot[4] = 1e9 + 50.0; // after the gap V may jump
    let pairs: [(usize, usize, f64); 5] = [
        (0, 1, 1.0),
        (1, 2, -1.0),
        (2, 3, 0.5),
        (4, 5, 2.0),
        (5, 6, -1.0),
    ];
    for (a, b, extra) in pairs {
        let bound = 0.5 * (-rho * zn[a] * zn[a] - rho * zn[b] * zn[b]) * (t[b] - t[a]);
        let v_b = vtot[a] + bound;
        vtot[b] = v_b
            + if extra.abs() == 1.0 {
                extra
            } else {
                extra * tol(vtot[a], v_b)
            };
    }
    let template = run.log.records[0].clone();
    run.log.records = (0..7)
        .map(|k| {
            let mut r = template.clone();
            r.t = t[k];
            r.z1 = Vector6::new(w[k], 0.0, 0.0, 0.0, 0.0, 0.0);
            r.z2 = Vector6::repeat(z2[k]);
            let q = q_of(z2[k]);
            r.d = Vector6::from_fn(|i, _| (0..3).map(|j| q[j] * beta_true(i)[j]).sum());
            r.beta = (0..6 * l)
                .map(|n| beta_true(n / l)[n % l] + k as f64 / 2.0)
                .collect();
            r.v2 = v2(k);
            r.v1 = vtot[k] - v2(k) - half_beta(k);
            r
        })
        .collect();
    let s = analyse(0, &run, &m, &p).stats.expect("7 settled samples");
    // d is exactly representable: the LP's error is its tolerance (1e-8 relative on |d| ≤ 6)
    assert!(s.omega_star.iter().all(|w| *w < 1e-6), "{:?}", s.omega_star);
    // the pairs with +1 and with twice the allowance
    assert_eq!((s.eq16_violations, s.eq16_pairs), (2, 5));
    let emp = zn.iter().copied().fold(0.0, f64::max);
    assert!(
        (s.empirical - emp).abs() < 1e-12,
        "{} vs {emp}",
        s.empirical
    );
    // ‖β‖ of the last sample: β* + 3 in every entry
    let last: f64 = (0..18)
        .map(|n| (beta_true(n / 3)[n % 3] + 3.0).powi(2))
        .sum::<f64>()
        .sqrt();
    assert!((s.beta_norm_max - last).abs() < 1e-12);
}
