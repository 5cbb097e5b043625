//! The closed loop's slowest time constant against a computation that shares nothing with it:
//! the roots of the characteristic polynomial of each DOF's z₁–z₂–s loop, written out by hand,
//! found by Durand–Kerner iteration (the library takes the eigenvalues of the 3 × 3 matrix by
//! nalgebra's Schur decomposition); and the loop's meaning checked by simulating it.

use hauv_campaign::settling::{plant_inertia, slowest, time_constants};
use hauv_control::ControllerSettings;
type Complex64 = nalgebra::Complex<f64>;

/// det(λI − A) = (λ + k₁)[(λ + k₂/m)(λ + Γσ) + Γ‖q‖²/m] + (λ + Γσ)/m, monic, as
/// [c₂, c₁, c₀] of λ³ + c₂λ² + c₁λ + c₀.
fn cubic(k1: f64, k2: f64, m: f64, g: f64, q2: f64, sigma: f64) -> [f64; 3] {
    let (a, b) = (k2 / m, g * sigma);
    let inner = [a + b, a * b + g * q2 / m]; // λ² + inner[0] λ + inner[1]
    // (λ + k₁)(λ² + i₀λ + i₁) + (λ + b)/m
    [
        inner[0] + k1,
        inner[1] + k1 * inner[0] + 1.0 / m,
        k1 * inner[1] + b / m,
    ]
}

fn roots(c: [f64; 3]) -> [Complex64; 3] {
    let p = |z: Complex64| ((z + c[0]) * z + c[1]) * z + c[2];
    let mut r = [
        Complex64::new(0.4, 0.9),
        Complex64::new(0.4, 0.9).powu(2),
        Complex64::new(0.4, 0.9).powu(3),
    ];
    for _ in 0..500 {
        for i in 0..3 {
            let den: Complex64 = (0..3).filter(|&j| j != i).map(|j| r[i] - r[j]).product();
            r[i] -= p(r[i]) / den;
        }
    }
    r
}

/// Every DOF of the built-in controller on the Fòlaga, and of variants (σ-modification,
/// another Γ, other gains): the slowest root's time constant agrees to 1e-9.
#[test]
fn time_constants_are_the_slowest_roots_of_each_loops_cubic() {
    let m = plant_inertia(&hauv_model::VehicleParams::folaga()).unwrap();
    let base = ControllerSettings::default();
    let mut variants = vec![base.clone()];
    let mut s = base.clone();
    s.fuzzy.sigma_mod = 0.05;
    variants.push(s);
    let mut s = base.clone();
    s.fuzzy.gamma = [0.1, 3.0, 1.0, 10.0, 0.5, 2.0];
    variants.push(s);
    let mut s = base.clone();
    s.k1 = [0.3, 0.05, 0.2, 1.0, 0.1, 0.4];
    s.k2 = [5.0, 50.0, 10.0, 2.0, 1.0, 30.0];
    variants.push(s);
    for c in &variants {
        let tc = time_constants(c, &m).unwrap();
        let mut q = vec![0.0; c.fuzzy.rules()];
        c.fuzzy.q(0.0, &mut q);
        let q2: f64 = q.iter().map(|x| x * x).sum();
        for i in 0..6 {
            let r = roots(cubic(
                c.k1[i],
                c.k2[i],
                m[i],
                c.fuzzy.gamma[i],
                q2,
                c.fuzzy.sigma_mod,
            ));
            let slow = r.iter().map(|z| -z.re).fold(f64::INFINITY, f64::min);
            assert!(
                (tc[i] - 1.0 / slow).abs() <= 1e-9 * tc[i],
                "DOF {i}: {} vs {}",
                tc[i],
                1.0 / slow
            );
        }
    }
    // the built-in gains: surge ≈ 74 s, sway and heave ≈ 96 s (the slowest), roll ≈ 7.6 s,
    // pitch ≈ 28 s, yaw ≈ 37 s
    let tc = time_constants(&base, &m).unwrap();
    let want = [73.8, 96.1, 96.1, 7.6, 27.8, 36.7];
    for i in 0..6 {
        assert!((tc[i] - want[i]).abs() < 0.05, "{i}: {}", tc[i]);
    }
    let (tau, dof) = slowest(
        &hauv_sim::Mission::sampling(),
        &hauv_model::VehicleParams::folaga(),
    )
    .unwrap();
    assert!((tau - 96.088).abs() < 1e-3 && dof == 1, "{tau} {dof}");
}

/// What the time constant means: the linear surge loop (z₁, z₂, s) integrated from a 3 N
/// step of disturbance (s(0) = −3, the adaptation's initial error) decays at e^{−t/τ}: the
/// ratio of ‖x‖ at 10 τ and at 5 τ is e^{−5} within the modes' beating (a factor 2), and at
/// 3/min K₁ = 30 s — the settling time used before — the state is still at more than half
/// its largest value.
#[test]
fn the_linear_loop_decays_with_its_time_constant() {
    let m = plant_inertia(&hauv_model::VehicleParams::folaga()).unwrap();
    let c = ControllerSettings::default();
    let tau = time_constants(&c, &m).unwrap()[0];
    let mut q = vec![0.0; 3];
    c.fuzzy.q(0.0, &mut q);
    let q2: f64 = q.iter().map(|x| x * x).sum();
    let (k1, k2, mm) = (c.k1[0], c.k2[0], m[0]);
    let f = |x: [f64; 3]| {
        [
            -k1 * x[0] + x[1],
            (-k2 * x[1] - x[0] + x[2]) / mm,
            -q2 * x[1],
        ]
    };
    let mut x = [0.0, 0.0, -3.0];
    let h = 0.01;
    let norm = |x: &[f64; 3]| (x[0] * x[0] + x[1] * x[1]).sqrt(); // ‖z‖, not s
    let (mut peak, mut at30, mut at5, mut at10) = (0.0f64, 0.0, 0.0, 0.0);
    let n = (10.0 * tau / h).round() as usize;
    for k in 1..=n {
        let add =
            |a: [f64; 3], b: [f64; 3], s: f64| [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]];
        let k1v = f(x);
        let k2v = f(add(x, k1v, h / 2.0));
        let k3v = f(add(x, k2v, h / 2.0));
        let k4v = f(add(x, k3v, h));
        for i in 0..3 {
            x[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i]);
        }
        let t = k as f64 * h;
        peak = peak.max(norm(&x));
        if (t - 30.0).abs() < h / 2.0 {
            at30 = norm(&x);
        }
        if k == n / 2 {
            at5 = norm(&x);
        }
        if k == n {
            at10 = norm(&x);
        }
    }
    assert!(at30 > 0.5 * peak, "{at30} vs peak {peak}");
    let ratio = at10 / at5;
    let e5 = (-5.0f64).exp();
    assert!(ratio > 0.5 * e5 && ratio < 2.0 * e5, "{ratio} vs {e5}");
}

/// An inertia that is not a positive finite number is refused, naming the entry; a loop that
/// is not asymptotically stable (a negative gain) too.
#[test]
fn bad_inertias_and_unstable_loops_are_refused() {
    let c = ControllerSettings::default();
    for bad in [0.0, -1.0, f64::INFINITY, f64::NAN] {
        let mut m = [1.0; 6];
        m[2] = bad;
        let e = time_constants(&c, &m).unwrap_err();
        assert!(
            e.starts_with("M[2][2] = ") && e.ends_with("is not a positive inertia"),
            "{e}"
        );
    }
    assert!(time_constants(&c, &[1e-3; 6]).is_ok()); // a gram of inertia is still an inertia
    let mut c = ControllerSettings::default();
    c.k1[4] = -0.5;
    let e = time_constants(&c, &[1.0; 6]).unwrap_err();
    assert!(e.contains("DOF 5 is not asymptotically stable"), "{e}");
}

/// Without adaptation (Γᵢ = 0) s never moves and never acts: the loop is the (z₁, z₂) block,
/// λ² + (k₁ + k₂/m)λ + (k₁k₂ + 1)/m = 0, whose slower root gives the time constant (the
/// cubic's extra root at 0 is not one z sees).
#[test]
fn without_adaptation_the_loop_is_the_position_velocity_block() {
    let m = plant_inertia(&hauv_model::VehicleParams::folaga()).unwrap();
    let mut c = ControllerSettings::default();
    c.fuzzy.gamma = [0.0, 1.0, 0.0, 0.0, 1.0, 0.0];
    let tc = time_constants(&c, &m).unwrap();
    let with = time_constants(&ControllerSettings::default(), &m).unwrap();
    for i in 0..6 {
        if c.fuzzy.gamma[i] == 0.0 {
            let (b, k) = (c.k1[i] + c.k2[i] / m[i], (c.k1[i] * c.k2[i] + 1.0) / m[i]);
            let disc = b * b - 4.0 * k;
            // a real pair (every DOF here is overdamped) or a complex one (Re = −b/2)
            let slow = if disc >= 0.0 {
                (b - disc.sqrt()) / 2.0
            } else {
                b / 2.0
            };
            assert!(
                (tc[i] - 1.0 / slow).abs() <= 1e-9 * tc[i],
                "DOF {i}: {} vs {}",
                tc[i],
                1.0 / slow
            );
            // the adaptation's pole slows the loop down: without it z settles sooner
            assert!(tc[i] < with[i], "DOF {i}");
        } else {
            assert_eq!(tc[i], with[i], "DOF {i}");
        }
    }
}

/// With the real actuators the passive roll is outside the argument, so its loop does not set
/// τ*: a roll loop made the slowest (K₁ = 0.002) is τ* in the paper's mode and ignored in
/// `allocation`, where the slowest served DOF (sway) sets it.
#[test]
fn a_passive_dof_does_not_set_the_settling_time_with_the_real_actuators() {
    let p = hauv_model::VehicleParams::folaga();
    let mut m = hauv_sim::Mission::sampling();
    m.controller.k1[3] = 0.002;
    let (tau_paper, dof_paper) = slowest(&m, &p).unwrap();
    assert_eq!(dof_paper, 3, "roll is the slowest loop: {tau_paper} s");
    assert!(tau_paper > 200.0);
    m.actuation = hauv_sim::Actuation::Allocation;
    let (tau, dof) = slowest(&m, &p).unwrap();
    assert_eq!(dof, 1, "sway, not the passive roll");
    assert!((tau - 96.088).abs() < 1e-3, "{tau}");
}
