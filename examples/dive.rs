//! Trim dive: fill the ballast tank and move the battery forward, and watch the Fòlaga sink
//! and pitch nose-down under the complete plant (no thrust).
//!
//! Run with `cargo run --release --example dive`.

use hauv_model::{EpsCommand, Plant, PlantInput, PlantState, VehicleParams};
use nalgebra::Vector6;

fn rk4(
    plant: &Plant,
    x: &hauv_model::PlantState,
    u: &PlantInput,
    h: f64,
) -> Result<PlantState, hauv_model::ModelError> {
    let x0 = x.to_vector();
    let k1 = plant.rhs(&x0, u)?;
    let k2 = plant.rhs(&(x0 + k1 * (h / 2.0)), u)?;
    let k3 = plant.rhs(&(x0 + k2 * (h / 2.0)), u)?;
    let k4 = plant.rhs(&(x0 + k3 * h), u)?;
    Ok(PlantState::from_vector(
        &(x0 + (k1 + 2.0 * k2 + 2.0 * k3 + k4) * (h / 6.0)),
    ))
}

fn main() -> Result<(), hauv_model::ModelError> {
    let params = VehicleParams::folaga();
    let plant = Plant::new(params.clone().validated("test").unwrap());
    let mut x = PlantState::at_rest(&params);
    let u = PlantInput {
        tau: Vector6::zeros(),
        eps_cmd: EpsCommand {
            p_rate: params.eps_p_rate_max,
            b_rate: params.eps_b_rate_max,
        },
    };
    let h = 0.05;
    println!(
        "{:>6} {:>8} {:>8} {:>8} {:>8} {:>8}",
        "t [s]", "depth", "pitch°", "w [m/s]", "x_p [m]", "ε_b [kg]"
    );
    for step in 0..=1200 {
        if step % 100 == 0 {
            let t = step as f64 * h;
            println!(
                "{t:6.1} {:8.3} {:8.2} {:8.4} {:8.4} {:8.3}",
                x.eta[2],
                x.eta[4].to_degrees(),
                x.nu[2],
                x.eps.p.x,
                x.eps.b
            );
        }
        x = rk4(&plant, &x, &u, h)?;
    }
    Ok(())
}
