//! One campaign run's measurements, recomputed from what a user gets: the run's resolved
//! mission flown by `hauv simulate` and its timeseries.csv — not from the campaign's records
//! in memory. The settled and ultimate windows are selected here from the CSV's times and the
//! mission's phases; ω* is one LP over every settled sample (the campaign solves a sequence
//! of small LPs by constraint generation); the radii come from the formulas; the empirical
//! sup from the CSV's z columns.

mod common;
use common::hauv;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT};
use std::collections::HashMap;

/// min w s.t. |Qβ − d| ≤ w over all samples, one LP; the error the minimiser attains. Where
/// z₂ barely moves Q's columns are nearly collinear and an interior-point solve in β stops
/// short of the optimum (0.02 % above it here), so the LP is solved in γ = Rβ, Q = Q̃R
/// (nalgebra's QR; the campaign uses faer's SVD), whose columns are orthonormal.
fn chebyshev(q_rows: &[Vec<f64>], d: &[f64]) -> f64 {
    let (n, l) = (d.len(), q_rows[0].len());
    let qm = nalgebra::DMatrix::from_fn(n, l, |k, j| q_rows[k][j]);
    let qr = qm.clone().qr();
    let (qt, r) = (qr.q(), qr.r());
    let q: Vec<Vec<f64>> = (0..n)
        .map(|k| (0..l).map(|j| qt[(k, j)]).collect())
        .collect();
    // variables (β, w); rows Qβ − w ≤ d and −Qβ − w ≤ −d
    let mut colptr = vec![0usize];
    let (mut rows, mut vals) = (Vec::new(), Vec::new());
    for j in 0..l {
        for (k, qk) in q.iter().enumerate() {
            rows.push(k);
            vals.push(qk[j]);
        }
        for (k, qk) in q.iter().enumerate() {
            rows.push(n + k);
            vals.push(-qk[j]);
        }
        colptr.push(rows.len());
    }
    for k in 0..2 * n {
        rows.push(k);
        vals.push(-1.0);
    }
    colptr.push(rows.len());
    let a = CscMatrix::new(2 * n, l + 1, colptr, rows, vals);
    let p = CscMatrix::zeros((l + 1, l + 1));
    let mut c = vec![0.0; l + 1];
    c[l] = 1.0;
    let b: Vec<f64> = d.iter().copied().chain(d.iter().map(|x| -x)).collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .unwrap();
    let mut s = DefaultSolver::new(&p, &c, &a, &b, &[NonnegativeConeT(2 * n)], settings).unwrap();
    s.solve();
    let gamma = nalgebra::DVector::from_column_slice(&s.solution.x[..l]);
    let beta = r
        .solve_upper_triangular(&gamma)
        .expect("R invertible: every rule fires");
    q_rows
        .iter()
        .zip(d)
        .map(|(qk, dk)| (qk.iter().zip(beta.iter()).map(|(a, b)| a * b).sum::<f64>() - dk).abs())
        .fold(0.0, f64::max)
}

#[test]
fn a_runs_measurements_are_recomputed_from_its_replay_timeseries() {
    let dir = tempfile::tempdir().unwrap();
    let camp = dir.path().join("c");
    let s = |p: &std::path::Path| p.to_str().unwrap().to_string();
    let (code, _, err) = hauv(&[
        "campaign",
        "--runs",
        "1",
        "--seed",
        "1",
        "--no-drift",
        "--out",
        &s(&camp),
    ]);
    assert_eq!(code, 0, "{err}");
    let line = std::fs::read_to_string(camp.join("runs.jsonl")).unwrap();
    let r: hauv_campaign::RunResult = serde_json::from_str(line.trim()).unwrap();
    assert!(
        r.failure.is_none(),
        "run 0 of seed 1 completes: {:?}",
        r.failure
    );
    let st = r.stats.expect("measured");
    // its resolved mission, as the campaign flew it, replayed by `hauv simulate`
    let p = hauv_model::ValidParams::folaga();
    let spec = hauv_campaign::CampaignSpec::default();
    let m = hauv_campaign::draw::resolved_mission(&spec, 1, 0, &p);
    let mfile = dir.path().join("run-0.json");
    std::fs::write(&mfile, serde_json::to_string_pretty(&m).unwrap()).unwrap();
    let out = dir.path().join("replay");
    let (code, _, err) = hauv(&[
        "simulate",
        "--mission",
        &s(&mfile),
        "--out",
        &s(&out),
        "--no-compare",
    ]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col: HashMap<&str, usize> = header.iter().enumerate().map(|(i, h)| (*h, i)).collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    let get = |row: &Vec<f64>, name: &str| row[col[name]];
    // one row per controller sample: the campaign's analysis saw every one
    let h = m.controller.sample_time;
    assert!((get(&rows[1], "t") - get(&rows[0], "t") - h).abs() < 1e-9);
    let t_end = get(rows.last().unwrap(), "t");
    let (_, phases) = m.reference();
    let (tau, ts) = (st.tau_star, st.settling_time);
    assert_eq!(ts, 3.0 * tau);
    let last = phases.len() - 1;
    let end_of = |k: usize| {
        if k == last {
            phases[k].end.max(t_end)
        } else {
            phases[k].end
        }
    };
    let settled: Vec<&Vec<f64>> = rows
        .iter()
        .filter(|r| {
            let t = get(r, "t");
            (0..phases.len()).any(|k| t >= phases[k].start + ts && t <= end_of(k))
        })
        .collect();
    assert_eq!(settled.len(), st.settled_samples);
    // ω* per DOF: one LP over every settled sample
    let fz = &m.controller.fuzzy;
    let l = fz.rules();
    let mut omega = [0.0; 6];
    for (i, w) in omega.iter_mut().enumerate() {
        let q: Vec<Vec<f64>> = settled
            .iter()
            .map(|r| {
                let mut q = vec![0.0; l];
                fz.q(get(r, &format!("z2_{}", i + 1)), &mut q);
                q
            })
            .collect();
        let d: Vec<f64> = settled
            .iter()
            .map(|r| get(r, &format!("d{}", i + 1)))
            .collect();
        *w = chebyshev(&q, &d);
        // both LPs, well scaled, stop at clarabel's duality gap: 10⁻⁸ absolute, or relative
        // to max(1, |w|) — so 10⁻⁸ absolute for every ω* < 1 (a roll ω* of 6·10⁻⁵ is known
        // to ≈ 10⁻⁴ of itself); the errors their β attain agree to a gap each, or 10⁻⁶
        assert!(
            (*w - st.omega_star[i]).abs() <= 2e-8 + 1e-6 * *w,
            "DOF {i}: {w} vs {}",
            st.omega_star[i]
        );
    }
    // the radii from their formulas, with this test's ω*
    let c = &m.controller;
    let rho =
        c.k1.iter()
            .chain(&c.k2)
            .copied()
            .fold(f64::INFINITY, f64::min);
    let (r1, r2) = (
        c.k1.iter().copied().fold(f64::INFINITY, f64::min),
        c.k2.iter().copied().fold(f64::INFINITY, f64::min),
    );
    let wmax = omega.iter().copied().fold(0.0, f64::max);
    let wl2 = omega.iter().map(|w| w * w).sum::<f64>().sqrt();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs();
    assert!(close(st.radii.printed, 6.0 * wmax / rho));
    assert!(close(st.radii.cauchy_schwarz, wl2 / rho));
    assert!(r2 >= 2.0 * r1, "the built-in gains take the first branch");
    assert!(close(st.radii.block, wl2 / (2.0 * (r1 * (r2 - r1)).sqrt())));
    // the empirical sup over the holds from 10 τ* after arrival (the ultimate bound), and
    // over every settled sample
    let znorm = |r: &Vec<f64>| {
        (1..=6)
            .map(|i| get(r, &format!("z1_{i}")).powi(2) + get(r, &format!("z2_{i}")).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let ultimate = rows
        .iter()
        .filter(|r| {
            let t = get(r, "t");
            (0..phases.len()).any(|k| t >= phases[k].arrive + 10.0 * tau && t <= end_of(k))
        })
        .map(znorm)
        .fold(0.0, f64::max);
    let settled_sup = settled.iter().map(|r| znorm(r)).fold(0.0, f64::max);
    // the same numbers summed in another order: a few ulps
    assert!(
        (st.empirical - ultimate).abs() <= 1e-14 * ultimate,
        "{} vs {ultimate}",
        st.empirical
    );
    assert!((st.empirical_settled - settled_sup).abs() <= 1e-14 * settled_sup);
    assert!(
        ultimate > 0.0 && ultimate < settled_sup,
        "{ultimate} vs {settled_sup}"
    );
    // the ε range flown
    let span = |name: &str| {
        rows.iter()
            .map(|r| get(r, name))
            .fold([f64::INFINITY, f64::NEG_INFINITY], |[a, b], x| {
                [a.min(x), b.max(x)]
            })
    };
    assert_eq!(st.eps_range, [span("eps_p"), span("eps_b")]);
}
