//! The fastest transit the closed loop holds with the real actuators: `sampling-real` flown
//! with its transit speed swept (allocation mode, built-in gains). A speed is *held* when the
//! run completes, the position error stays below 1 m and |θ| below 10° over the transit.
//!
//! `cargo run --release -p hauv-sim --example transit_sweep [-- SPEED …]`
use hauv_model::ValidParams;
use hauv_sim::{Mission, metrics, simulate};

fn main() {
    let speeds: Vec<f64> = {
        let given: Result<Vec<f64>, _> = std::env::args().skip(1).map(|s| s.parse()).collect();
        match given {
            Ok(v) if v.iter().all(|s| s.is_finite() && *s > 0.0 && *s <= 2.0) => v,
            _ => {
                eprintln!("transit_sweep: SPEED: expected speeds in (0, 2] m/s");
                std::process::exit(2);
            }
        }
    };
    let speeds = if speeds.is_empty() {
        vec![0.4, 0.5, 0.6, 0.65, 0.7, 0.75, 0.8, 0.9, 1.0]
    } else {
        speeds
    };
    let params = ValidParams::folaga();
    println!("speed [m/s]  held  transit RMS / max error [m]  max |θ| [°]  status");
    for v in speeds {
        let mut mission = Mission::sampling_real();
        mission.phases[0].v_max = v;
        let run = simulate(&mission, &params, &mut |_| {});
        let m = metrics(&run, &params);
        let Some(t) = m.phases.iter().find(|p| p.name == "transit") else {
            println!("{v:11.3}  no    transit not reached");
            continue;
        };
        let held =
            run.failure.is_none() && t.max_position_error < 1.0 && t.max_pitch < 10f64.to_radians();
        println!(
            "{v:11.3}  {:<4}  {:12.3} / {:<12.3}  {:11.2}  {}",
            if held { "yes" } else { "no" },
            t.rms_position_error,
            t.max_position_error,
            t.max_pitch.to_degrees(),
            run.failure
                .map_or("completed".to_string(), |e| e.to_string())
        );
    }
}
