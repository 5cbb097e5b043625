//! One run's bound constants on a constructed log, every number worked out by hand: which
//! samples are settled (from T_s after a phase starts to its end, both ends included), ω* and
//! the least-squares error when z₂ stays at one value (Q is then constant, so the best fit is
//! the constant (max d + min d)/2 and least squares the mean), the three φ and radii, the
//! tightness, the integrated Eq. 16 between consecutive settled samples (gaps skipped), the
//! fraction outside the printed ball and the largest ‖β‖ over the whole log.

use hauv_campaign::radii::{level_radius, region_radius};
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
    // τ* from the closed loop (the slowest of the sway and heave loops, ≈ 96 s), T_s = 3 τ*
    let (tau, dof) = hauv_campaign::settling::slowest(&m, &p).unwrap();
    assert!(
        tau > 95.0 && tau < 97.0 && (dof == 1 || dof == 2),
        "{tau} {dof}"
    );
    let ts = settling_time(&m, &p).unwrap();
    assert_eq!(ts, 3.0 * tau);
    // the log interval is max(log_every 0.5, controller sample time 0.05) = 0.5 s
    let rho = 0.1; // min over K₁ and K₂
    // three contiguous phases: A settled on [a, eA]; B holds from aB, settled from eA + T_s;
    // C (the last) starts at eB and settles long after the log ends
    let a = 10.0 + ts;
    let e_a = a + 2.75;
    let a_b = e_a + 10.0;
    let e_b = a_b + 10.0 * tau + 1.0;
    let w = |name: &str, start: f64, arrive: f64, end: f64| PhaseWindow {
        name: name.into(),
        start,
        arrive,
        end,
    };
    run.phases = vec![
        w("A", 10.0, 20.0, e_a),
        w("B", e_a, a_b, e_b),
        w("C", e_b, e_b + 5000.0, e_b + 5000.0),
    ];
    // settled: A a, a + 0.5, a + 1, a + 2 (a gap of 2 dt: no pair), a + 2.5 | B aB + 3τ*
    // (alone: no pair) | eB − 1, eB − 0.5, eB; unsettled: a − 0.5, eA + 0.25, eB + 0.5
    let settled_t = [
        a,
        a + 0.5,
        a + 1.0,
        a + 2.0,
        a + 2.5,
        a_b + 3.0 * tau,
        e_b - 1.0,
        e_b - 0.5,
        e_b,
    ];
    // ‖z‖ (z₁ only, z₂ = 0) against the printed radius 6 · max ω* / ϱ = 6 · 6 / 0.1 = 360:
    // four samples beyond it; the largest is B's lone sample, in the 3τ* window but not in
    // the 10τ* one
    let zn = [100.0, 370.0, 950.0, 50.0, 10.0, 980.0, 900.0, 20.0, 355.0];
    let phi = 36.0;
    let rhs = |z: f64| z * (phi - rho * z);
    // V changes by the trapezoid bound ± 1: the pairs (a, a + 0.5) and (eB − 0.5, eB)
    // violate Eq. 16; after the gaps V may jump: those are not pairs. The bound is positive on
    // three pairs, a violating and a satisfied one among them, and negative on two
    let pairs = [
        (0, 1, 1.0),
        (1, 2, -1.0),
        (3, 4, -1.0),
        (6, 7, -1.0),
        (7, 8, 1.0),
    ];
    let mut v1 = [0.0; 9];
    v1[3] = -2e3;
    v1[5] = 5e3;
    v1[6] = 7e3;
    for (i, j, extra) in pairs {
        let bound = 0.5 * (rhs(zn[i]) + rhs(zn[j])) * (settled_t[j] - settled_t[i]);
        v1[j] = v1[i] + bound + extra;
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
    // a − 0.5: not settled, but in A's hold from τ* after its arrival
    let mut records = vec![rec(a - 0.5, 5e3, spike, 0.0, big_beta)];
    for k in 0..9 {
        let d = Vector6::from_fn(|i, _| d_of(i, k));
        records.push(rec(settled_t[k], zn[k], d, v1[k], zero_beta.clone()));
        if k == 4 {
            records.push(rec(e_a + 0.25, 5e3, spike, 0.0, zero_beta.clone()));
        }
    }
    records.push(rec(e_b + 0.5, 5e3, spike, 0.0, zero_beta.clone()));
    run.log.records = records;
    run.failure = None;
    run.t_end = e_b + 0.5;

    let r = analyse(11, &run, &m, &p);
    assert_eq!(r.index, 11);
    assert_eq!(r.current_force, 5.0);
    assert_eq!((r.failure.clone(), r.simulated), (None, e_b + 0.5));
    assert_eq!((r.failure_class, r.diverged_dof.clone()), (None, None));
    assert_eq!(r.actuation, m.actuation);
    assert_eq!(r.mdot_compensation, m.controller.mdot_compensation);
    let s = r.stats.expect("9 settled samples");
    assert_eq!((s.tau_star, s.settling_time), (tau, ts));
    assert_eq!(s.settled_samples, 9);
    // Q constant: ω* = (max d − min d)/2 = 2 s_i; least squares fits the mean 4 s_i/9, so its
    // largest error is 4 s_i − 4 s_i/9 = 32 s_i/9; the adapted F = s_i/2 errs by 3.5 s_i
    // (the LP's interior-point tolerance, 1e-8 relative, on |d| ≤ 12)
    for (i, si) in SCALE.iter().enumerate() {
        assert!(
            (s.omega_star[i] - 2.0 * si).abs() < 1e-6,
            "{i}: {:?}",
            s.omega_star
        );
        assert!(
            (s.omega_ls[i] - 32.0 / 9.0 * si).abs() < 1e-9,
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
    assert!(close(s.radii.printed, 360.0));
    assert!(close(s.radii.cauchy_schwarz, l2 / rho));
    // ϱ₁ = min K₁ = 0.1, ϱ₂ = min K₂ = 0.5 ≥ 2ϱ₁: ‖ω‖/(2√(0.1 · 0.4)) = ‖ω‖/0.4
    assert!(close(s.radii.block, l2 / 0.4));
    // the region and level-set radii (their own tests check them against other computations):
    // from this run's ω*, the mission's gains, and the controller's M̂ at the ε flown (one
    // point: the template's ε throughout)
    let (k1, k2) = (m.controller.k1, m.controller.k2);
    assert!(close(
        s.radii.region,
        region_radius(&k1, &k2, &s.omega_star)
    ));
    let est = m.controller_estimates(&p);
    let (xp, eb) = (template.eps_p, template.eps_b);
    assert_eq!(s.eps_range, [[xp, xp], [eb, eb]]);
    let eps = Epsilon::new(Vector3::new(xp, est.eps_p_mid[1], est.eps_p_mid[2]), eb);
    let mt = model_terms(
        &est,
        ModelForm::Corrected,
        &Vector6::zeros(),
        &Vector6::zeros(),
        &eps,
    )
    .unwrap();
    let lv = level_radius(&k1, &k2, &s.omega_star, &[mt.mass_matrix()]);
    assert!(close(s.radii.level, lv));
    assert!(s.radii.region < s.radii.block && s.radii.block < s.radii.cauchy_schwarz);
    // the windows over the holds: from τ* after arrival A's unsettled spike is in; from 3τ*
    // B's lone sample (980) is the largest; from 10τ* only B's last three (900, 20, 355)
    let row: Vec<(f64, usize, f64)> = s
        .windows
        .iter()
        .map(|w| (w.after, w.samples, w.sup))
        .collect();
    assert_eq!(row, vec![(1.0, 10, 5e3), (3.0, 4, 980.0), (10.0, 3, 900.0)]);
    assert_eq!(s.empirical, 900.0);
    assert_eq!(s.empirical_settled, 980.0);
    assert_eq!(
        s.empirical_per_phase,
        vec![("A".to_string(), 950.0), ("B".to_string(), 980.0)]
    );
    let t = &s.tightness;
    assert!(close(t.printed.unwrap(), 900.0 / 360.0));
    assert!(close(t.cauchy_schwarz.unwrap(), 900.0 / (l2 / rho)));
    assert!(close(t.level.unwrap(), 900.0 / lv));
    // the scaled variant: only z₁'s surge component moves (900 at most in the ultimate
    // window), against its own bound on the level set, which is within the level radius
    let mut comp = [0.0; 12];
    comp[0] = 900.0;
    assert_eq!(s.empirical_component, comp);
    assert!(s.level_component[0] <= s.radii.level * (1.0 + 1e-12));
    assert!(close(t.scaled.unwrap(), 900.0 / s.level_component[0]));
    assert_eq!((s.eq16_violations, s.eq16_pairs), (2, 5));
    // Eq. 15's bound here is −K₁₁‖z₁‖², below Eq. 16's by 36 ‖z‖ ≥ 360 per second: every
    // pair that meets Eq. 16 within ± 1 breaks Eq. 15
    assert_eq!(s.eq15_violations, 5);
    assert_eq!(s.outside_fraction, 4.0 / 9.0);
    assert_eq!(s.beta_norm_max, 5.0);
}

#[test]
fn fewer_than_two_settled_samples_measure_nothing() {
    let (m, p, mut run) = setup();
    run.failure = None; // a completed run: what it lacks is said in analysis_error
    let template = run.log.records[0].clone();
    let (tau, _) = hauv_campaign::settling::slowest(&m, &p).unwrap();
    let ts = 3.0 * tau;
    let end = 1.0 + 10.0 * tau + 10.0;
    run.phases = vec![PhaseWindow {
        name: "A".into(),
        start: 0.0,
        arrive: 1.0,
        end,
    }];
    let at = |t: f64| Record {
        t,
        ..template.clone()
    };
    // one settled sample (T_s after the start): no statistics, and the reason
    run.log.records = vec![at(ts - 0.5), at(ts)];
    let r = analyse(0, &run, &m, &p);
    assert!(r.stats.is_none());
    assert!(r.analysis_error.unwrap().starts_with("1 settled sample(s)"));
    // two settled samples, but none 10 τ* after arrival: no ultimate regime
    run.log.records = vec![at(ts), at(ts + 0.5)];
    let r = analyse(0, &run, &m, &p);
    let why = r.analysis_error.expect("no ultimate window");
    assert!(why.starts_with("no hold lasts 10 τ* = "), "{why}");
    // one sample in the ultimate window is not enough either; two are
    run.log.records = vec![at(ts), at(ts + 0.5), at(end)];
    assert!(analyse(0, &run, &m, &p).stats.is_none());
    run.log.records = vec![at(ts), at(ts + 0.5), at(end - 0.5), at(end)];
    let s = analyse(0, &run, &m, &p).stats.expect("two settled samples");
    assert_eq!((s.settled_samples, s.eq16_pairs), (4, 2));
    assert_eq!(s.windows[2].samples, 2);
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
    // one long hold; the samples are its last 3.75 s, settled and in the ultimate window
    let (tau, _) = hauv_campaign::settling::slowest(&m, &p).unwrap();
    let end = 1.0 + 10.0 * tau + 100.0;
    run.phases = vec![PhaseWindow {
        name: "W".into(),
        start: 0.0,
        arrive: 1.0,
        end,
    }];
    // the gap t₃ → t₄ (2 log intervals) is not a pair, t₂ → t₃ (exactly 1.5) is
    let t0 = end - 3.75;
    let t = [0.0, 0.5, 1.0, 1.75, 2.75, 3.25, 3.75].map(|x| t0 + x);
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
    // Eq. 15 with ω* = 0 is −Σ K₁ᵢz₁ᵢ² − Σ K₂ᵢz₂ᵢ² = −0.1 w² − 100.5 z₂² (ΣK₂ = 100.5),
    // below Eq. 16's −0.1 (w² + 6 z₂²): the pairs whose V meets Eq. 16 break it by
    // ≈ 99.9 z₂² dt, the gap pair excepted; counted here from that formula
    let b15 = |k: usize| -0.1 * w[k] * w[k] - 100.5 * z2[k] * z2[k];
    let breaks15 = pairs
        .iter()
        .filter(|(a, b, _)| {
            let dv = vtot[*b] - vtot[*a];
            dv > 0.5 * (b15(*a) + b15(*b)) * (t[*b] - t[*a]) + tol(vtot[*a], vtot[*b])
        })
        .count();
    assert!(
        breaks15 > 2,
        "Eq. 15 is the stricter bound here: {breaks15}"
    );
    assert_eq!(s.eq15_violations, breaks15);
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
