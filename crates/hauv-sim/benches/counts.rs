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
use hauv_control::Measurement;
use hauv_model::{EpsCommand, Plant, PlantInput, PlantState, SeaCurrent, ValidParams};
use hauv_sim::{ClosedLoop, Mission, integrators::rk4_step};
use nalgebra::Vector6;
use std::hint::black_box;

/// Iterations above which the count is refused (the kernels are meant for ≤ 10⁵).
const MAX_ITERATIONS: u64 = 10_000_000;

fn plant(n: u64) {
    let p = ValidParams::folaga();
    let plant = Plant::new(p.clone()).with_current(SeaCurrent::Force {
        f_w: [2.0, 0.5, 0.0],
        angles_w: [0.0, 0.0, 0.8],
    });
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(120.0, 40.0, 25.0, 0.02, -0.08, 0.6);
    x.nu = Vector6::new(1.2, 0.05, -0.03, 0.01, 0.02, -0.015);
    x.eps.p.x = 0.012;
    x.eps.b = 0.62;
    x.eps_dot.p.x = 0.0005;
    x.eps_dot.b = 0.015;
    let u = PlantInput {
        tau: Vector6::new(15.0, 0.5, 0.0, 0.0, 0.0, 0.2),
        eps_cmd: EpsCommand {
            p_rate: 0.0007,
            b_rate: 0.02,
        },
    };
    let xv = x.to_vector();
    for _ in 0..n {
        black_box(plant.rhs(black_box(&xv), black_box(&u)).unwrap());
    }
}

fn rk4(n: u64) {
    let mission = Mission::sampling();
    let params = ValidParams::folaga();
    let mut cl = ClosedLoop::new(&mission, &params);
    for _ in 0..10_000 {
        cl.step(false).unwrap();
    }
    let x = cl.state;
    let r = cl.reference.at(cl.t);
    let m = Measurement {
        eta: x.eta,
        nu: x.nu,
        eps: x.eps,
        eps_dot: x.eps_dot,
    };
    let h = mission.sim.dt;
    for _ in 0..n {
        let out = cl.controller.compute(black_box(&r), black_box(&m)).unwrap();
        let u = PlantInput {
            tau: out.tau,
            eps_cmd: out.eps_cmd,
        };
        let f = |y: &nalgebra::SVector<f64, 20>| cl.plant.rhs(y, &u);
        black_box(rk4_step(&f, &black_box(x.to_vector()), h).unwrap());
    }
}

fn allocation_active(n: u64) {
    let p = ValidParams::folaga();
    let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(10.0, 5.0, 8.0, 0.01, 0.03, 0.6);
    x.eps.b = 0.56;
    x.eps.p.x = 0.004;
    for k in 0..n {
        let s = (k % 17) as f64 * 0.05;
        let tau_d = Vector6::new(2.0 + s, -2.4 + s, 0.6 - s, 0.05, -0.3 + s, 0.02);
        black_box(alloc.allocate(&AllocInput {
            tau_d,
            eta: x.eta,
            eps: x.eps,
        }));
    }
}

fn allocation_replay(n: u64) {
    let real = Mission::sampling_real();
    let params = ValidParams::folaga();
    let mut cl = ClosedLoop::new(&real, &params);
    let inputs: Vec<AllocInput> = (0..3000)
        .map(|_| {
            let (eta, eps) = (cl.state.eta, cl.state.eps);
            let rec = cl.step(true).unwrap().unwrap();
            AllocInput {
                tau_d: rec.tau,
                eta,
                eps,
            }
        })
        .collect();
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
        _ => {
            eprintln!("{usage}");
            return;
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
