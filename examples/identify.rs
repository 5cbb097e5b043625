//! System identification on a simulated Fòlaga: a 120 s manoeuvre (surge thrust steps and a
//! yaw-moment square wave, both within what the jets produce), ν measured at 10 Hz (from a simulation ten times finer than the fit's) with the
//! noise of a DVL and a gyro, then Gauss–Newton from a start 20–40 % off recovers the surge
//! and yaw added mass and damping, with standard errors.
//!
//! Run with `cargo run --release --example identify`. `tests/identify.rs` runs the same
//! experiment and checks that every estimate lies within three standard errors of the truth.

use hauv_model::identify::{Experiment, Fit, FitOptions, fit};
use hauv_model::{Parameter, Plant, PlantInput, PlantState, VehicleParams, sensitivity};
use nalgebra::Vector6;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The parameters fitted: $X_{\dot u}$, $D_{l,u}$, $d_{q,u}$, $N_{\dot r}$, $D_{l,r}$, $d_{q,r}$.
pub const FITTED: [Parameter; 6] = [
    Parameter::MA(0, 0),
    Parameter::DL(0),
    Parameter::DQ(0),
    Parameter::MA(5, 5),
    Parameter::DL(5),
    Parameter::DQ(5),
];

/// Noise of the velocity measurements: 5 mm/s (DVL), 2 mrad/s (gyro).
pub const SIGMA: [f64; 6] = [0.005, 0.005, 0.005, 0.002, 0.002, 0.002];

/// The outcome: the truth, the start and the fit.
pub struct Outcome {
    /// True values.
    pub truth: Vec<f64>,
    /// Starting values.
    pub start: Vec<f64>,
    /// The fit.
    pub fit: Fit,
}

/// Surge thrust 0, 4, 8, 2, 6, 0 N for 20 s each; yaw moment ±0.4 N·m, period 20 s.
fn inputs(dt: f64, steps: usize) -> Vec<PlantInput> {
    (0..steps)
        .map(|k| {
            let t = k as f64 * dt;
            let mut u = PlantInput::default();
            u.tau[0] = [0.0, 4.0, 8.0, 2.0, 6.0, 0.0][((t / 20.0) as usize).min(5)];
            u.tau[5] = if ((t / 10.0) as usize).is_multiple_of(2) {
                0.4
            } else {
                -0.4
            };
            u
        })
        .collect()
}

/// Box–Muller on the seeded ChaCha stream: standard normal draws.
fn normal(rng: &mut ChaCha8Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random_range(0.0..1.0);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// Simulates the experiment with the true parameters, adds noise (seed `seed`) and fits.
pub fn run(seed: u64) -> Result<Outcome, Box<dyn std::error::Error>> {
    let truth_p = VehicleParams::folaga();
    let plant = Plant::new(truth_p.clone().validated("truth")?);
    let (dt, steps) = (0.1, 1200);
    let mut x0 = PlantState::at_rest(&truth_p);
    x0.eta[2] = 10.0;
    let u = inputs(dt, steps);
    // the data: the true vehicle integrated ten times finer than the fit's model (so the fit
    // does not see its own discretisation), sampled every 0.1 s
    let fine: Vec<PlantInput> = u.iter().flat_map(|v| [*v; 10]).collect();
    let clean = sensitivity::trajectory(&plant, &x0, &fine, dt / 10.0, &FITTED[..1])?;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let nu_measured = clean.states[10..]
        .iter()
        .step_by(10)
        .map(|x| Vector6::from_fn(|i, _| x[6 + i] + SIGMA[i] * normal(&mut rng)))
        .collect();
    let exp = Experiment {
        x0,
        inputs: u,
        dt,
        nu_measured,
        nu_sigma: Vector6::from(SIGMA),
    };
    let off = [1.3, 0.7, 1.4, 0.75, 1.25, 0.8];
    let mut start_p = truth_p.clone();
    for (q, f) in FITTED.iter().zip(off) {
        q.set(&mut start_p, q.value(&truth_p) * f);
    }
    let start = FITTED.iter().map(|q| q.value(&start_p)).collect();
    let truth = FITTED.iter().map(|q| q.value(&truth_p)).collect();
    let fit = fit(
        &plant.with_params(start_p.validated("start")?),
        &exp,
        &FITTED,
        &FitOptions::default(),
    )?;
    Ok(Outcome { truth, start, fit })
}

#[allow(dead_code)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let o = run(2026)?;
    let f = &o.fit;
    println!(
        "{} Gauss–Newton iterations, residual scale {:.3} (1 = the noise model), condition {:.1}",
        f.iterations, f.residual_scale, f.condition
    );
    println!(
        "{:<10} {:>10} {:>10} {:>10} {:>9} {:>8}",
        "parameter", "truth", "start", "estimate", "std err", "z"
    );
    for (k, q) in f.params.iter().enumerate() {
        println!(
            "{:<10} {:>10.4} {:>10.4} {:>10.4} {:>9.4} {:>+8.2}",
            q.to_string(),
            o.truth[k],
            o.start[k],
            f.estimate[k],
            f.std_error[k],
            (f.estimate[k] - o.truth[k]) / f.std_error[k]
        );
    }
    Ok(())
}
