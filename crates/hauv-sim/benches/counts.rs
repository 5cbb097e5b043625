//! Kernels for instruction counting under callgrind (`.ci/instruction-gate`): not a criterion
//! benchmark but a plain program, `counts KERNEL N`, that builds the kernel's input (setup) and
//! then runs it N times. The gate runs it under callgrind with N = 0 and N = K and divides the
//! difference by K: the instructions of one iteration, setup subtracted. Instruction counts
//! repeat exactly for the same binary and input whatever the machine's load, which timings do
//! not. The kernels and their budgets are listed in `instruction-budgets.txt` beside this file.
//!
//! - `plant`: one complete-plant derivative at a cruising state with current, servos and F_m
//!   (the state of `hauv-model`'s `plant_derivative` benchmark).
//! - `rk4_step`: one controller sample and one RK4 step of the plant, mid-transit on the
//!   default mission (`closed_loop_rk4_step`).
//! - `allocation_active`: one allocation with bounds active, over the 17 demands that the
//!   `allocation_solve` benchmark cycles through (clarabel's path).
//! - `allocation_replay`: one allocation of the first 3000 control samples of `sampling-real`,
//!   replayed in order (the path a mission takes: mostly in closed form).
//! - `mission_100s`: 100 s of the default mission (5000 controller samples with their plant
//!   steps), no logging.

use hauv_alloc::{AllocInput, AllocSettings, Allocator};
use hauv_model::ValidParams;
use hauv_sim::{ClosedLoop, Mission};
use std::hint::black_box;

#[path = "../../hauv-alloc/benches/fixtures/mod.rs"]
mod alloc_fixtures;
mod fixtures;
#[path = "../../hauv-model/benches/fixtures/mod.rs"]
mod plant_fixtures;

/// Iterations above which the count is refused (the kernels are meant for ≤ 10⁵).
const MAX_ITERATIONS: u64 = 10_000_000;

fn plant(n: u64) {
    let (plant, x, u) = plant_fixtures::typical();
    let xv = x.to_vector();
    for _ in 0..n {
        black_box(plant.rhs(black_box(&xv), black_box(&u)).unwrap());
    }
}

fn rk4(n: u64) {
    let mid = fixtures::MidTransit::new(&Mission::sampling(), &ValidParams::folaga());
    for _ in 0..n {
        black_box(mid.rk4_sample());
    }
}

fn allocation_active(n: u64) {
    let p = ValidParams::folaga();
    let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    let (eta, eps) = alloc_fixtures::typical_state(&p);
    for k in 0..n {
        black_box(alloc.allocate(&AllocInput {
            tau_d: alloc_fixtures::typical_demand(k),
            eta,
            eps,
        }));
    }
}

fn allocation_replay(n: u64) {
    let real = Mission::sampling_real();
    let params = ValidParams::folaga();
    let inputs = fixtures::allocation_inputs(&real, &params, 3000);
    let ts = real.controller.sample_time;
    let mut alloc = Allocator::new(&params, real.allocation, ts).unwrap();
    for k in 0..n as usize {
        if k % inputs.len() == 0 {
            alloc.reset();
        }
        black_box(alloc.allocate(black_box(&inputs[k % inputs.len()])));
    }
}

fn mission_100s(n: u64) {
    let mission = Mission::sampling();
    let params = ValidParams::folaga();
    for _ in 0..n {
        let mut cl = ClosedLoop::new(black_box(&mission), &params);
        for _ in 0..5000 {
            cl.step(false).unwrap();
        }
        black_box(cl.state);
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    // `cargo bench` passes `--bench`: there is nothing to time here, so say how to use it
    let usage = "usage: counts KERNEL N (KERNEL: plant, rk4_step, allocation_active, allocation_replay, mission_100s; N ≤ 10⁷)";
    let (kernel, n) = match args.as_slice() {
        [k, n] if !k.starts_with('-') => match n.parse::<u64>() {
            Ok(n) if n <= MAX_ITERATIONS => (k.as_str(), n),
            _ => {
                eprintln!("counts: N must be an integer from 0 to {MAX_ITERATIONS}; {usage}");
                std::process::exit(2);
            }
        },
        // no argument, or the `--bench` that `cargo bench` passes: nothing to count here
        [] => {
            eprintln!("{usage}");
            return;
        }
        [flag] if flag == "--bench" => {
            eprintln!("{usage}");
            return;
        }
        _ => {
            eprintln!("counts: expected a kernel and an iteration count; {usage}");
            std::process::exit(2);
        }
    };
    match kernel {
        "plant" => plant(n),
        "rk4_step" => rk4(n),
        "allocation_active" => allocation_active(n),
        "allocation_replay" => allocation_replay(n),
        "mission_100s" => mission_100s(n),
        other => {
            eprintln!("counts: unknown kernel `{other}`; {usage}");
            std::process::exit(2);
        }
    }
}
