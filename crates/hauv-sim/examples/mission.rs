//! Runs the built-in sampling mission and prints its metrics.
//!
//! `cargo run --release -p hauv-sim --example mission`

fn main() {
    let mission = hauv_sim::Mission::sampling();
    let params = hauv_model::ValidParams::folaga();
    let t = std::time::Instant::now();
    let run = hauv_sim::simulate(&mission, &params, &mut |_| {});
    let elapsed = t.elapsed();
    let m = hauv_sim::metrics(&run, &params);
    println!("{}", serde_json::to_string_pretty(&m).unwrap());
    if let Some(e) = &run.failure {
        println!("failed: {e}");
    }
    let last = run.log.records.last().unwrap();
    println!("final eta {:?}\nbeta {:?}", last.eta.as_slice(), last.beta);
    eprintln!(
        "simulated {:.0} s in {elapsed:?} ({} plant steps)",
        m.simulated, run.steps
    );
}
