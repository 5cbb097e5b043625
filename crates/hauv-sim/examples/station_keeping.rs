//! Station keeping with the real actuators: `sampling-real` with its sampling hold lengthened
//! (default 2 h), in allocation mode; prints the largest demand and adapted consequent per DOF
//! over the hold, the attitude, and the tracking.
//!
//! `cargo run --release -p hauv-sim --example station_keeping [-- HOLD_SECONDS]`
use hauv_model::ValidParams;
use hauv_sim::{Mission, metrics, simulate};

fn main() {
    let hold = match std::env::args().nth(1).map(|s| s.parse::<f64>()) {
        None => 7200.0,
        Some(Ok(h)) if h.is_finite() && (0.0..=86400.0).contains(&h) => h,
        _ => {
            eprintln!("station_keeping: HOLD_SECONDS: expected a number of seconds in [0, 86400]");
            std::process::exit(2);
        }
    };
    let mut mission = Mission::sampling_real();
    mission.phases[1].hold = hold;
    let params = ValidParams::folaga();
    let run = simulate(&mission, &params, &mut |_| {});
    if let Some(f) = &run.failure {
        println!("failed: {f}");
    }
    let m = metrics(&run, &params);
    let w = &run.phases[1];
    let recs: Vec<_> = run
        .log
        .records
        .iter()
        .filter(|r| r.t >= w.start && r.t <= w.end)
        .collect();
    let l = recs[0].beta.len() / 6;
    println!("sampling hold {hold} s, {} logged samples", recs.len());
    for i in 0..6 {
        let tau = recs.iter().map(|r| r.tau[i].abs()).fold(0.0, f64::max);
        let beta = recs
            .iter()
            .map(|r| {
                r.beta[i * l..(i + 1) * l]
                    .iter()
                    .fold(0.0f64, |a, b| a.max(b.abs()))
            })
            .fold(0.0, f64::max);
        let eta_t = recs
            .iter()
            .map(|r| r.eta_tilde[i].abs())
            .fold(0.0, f64::max);
        println!(
            "DOF {}: max |τ_d| {tau:.4}, max |β| {beta:.4}, max |η̃| {eta_t:.4}",
            i + 1
        );
    }
    for p in &m.phases {
        println!(
            "{:<10} RMS pos {:.4} m, max {:.4} m",
            p.name, p.rms_position_error, p.max_position_error
        );
    }
    println!(
        "water pumped {:.2} kg, battery travel {:.3} m, fallback samples {}",
        m.ballast_pumped, m.battery_travel, m.flagged_samples
    );
    let held = |f: &dyn Fn(&hauv_sim::Record) -> [bool; 6]| -> [usize; 6] {
        std::array::from_fn(|i| run.log.records.iter().filter(|r| f(r)[i]).count())
    };
    println!(
        "logged samples with the integral held {:?}, β held {:?} (of {})",
        held(&|r| r.held_integral),
        held(&|r| r.held_beta),
        run.log.records.len()
    );
    let theta = run
        .log
        .records
        .iter()
        .map(|r| r.eta[4].abs())
        .fold(0.0, f64::max);
    println!("max |θ| over the run {:.2}°", theta.to_degrees());
    for p in &run.phases {
        let th = run
            .log
            .records
            .iter()
            .filter(|r| r.t >= p.start && r.t <= p.end)
            .map(|r| r.eta[4].abs())
            .fold(0.0, f64::max);
        println!("  {}: max |θ| {:.2}°", p.name, th.to_degrees());
    }
}
