//! Trim the Fòlaga for straight and level flight at 0.5, 1 and 1.5 m/s and for a 45° glide,
//! then linearise at each trim and print its slowest and its unstable modes.
//!
//! Run with `cargo run --release --example trim_and_modes`.

use hauv_model::{InputSet, Plant, TrimSpec, linearize, modes, trim};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let plant = Plant::new(hauv_model::ValidParams::folaga());
    let cases = [
        ("hover", TrimSpec::level(0.0)),
        ("level 0.5 m/s", TrimSpec::level(0.5)),
        ("level 1.0 m/s", TrimSpec::level(1.0)),
        ("level 1.5 m/s", TrimSpec::level(1.5)),
        ("glide −45°", TrimSpec::glide(-45f64.to_radians())),
    ];
    for (name, spec) in cases {
        let t = trim(&plant, &spec, InputSet::Jets)?;
        println!(
            "{name}: U = {:.3} m/s, θ = {:.2}°, ε_b = {:.3} kg, ε_p,x = {:+.1} mm, thrusts {:?} N, {}",
            t.speed,
            t.state.eta[4].to_degrees(),
            t.state.eps.b,
            t.state.eps.p.x * 1e3,
            t.input[..3]
                .iter()
                .map(|f| (f * 100.0).round() / 100.0)
                .collect::<Vec<_>>(),
            if t.reachable() {
                "reachable"
            } else {
                "a limit binds"
            }
        );
        let lin = linearize(&plant, &t.state, &t.input, InputSet::Jets)?;
        let m = modes(&lin)?;
        for md in m
            .modes
            .iter()
            .filter(|md| md.re > 1e-9 || md.natural_frequency.is_some())
        {
            println!(
                "    λ = {:+.4} {:+.4}i  ω_n = {}  ζ = {}  ({})",
                md.re,
                md.im,
                md.natural_frequency
                    .map_or("-".into(), |w| format!("{w:.3}")),
                md.damping_ratio.map_or("-".into(), |z| format!("{z:.3}")),
                md.dominant.join(",")
            );
        }
        println!("    controllable subspace: {} of 20", m.controllable_rank);
    }
    Ok(())
}
