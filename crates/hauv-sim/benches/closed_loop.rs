//! Benchmarks: one closed-loop RK4 step (plant + controller); the whole default mission and
//! the whole `sampling-real` mission (allocation at every sample) without writing figures;
//! and the allocation alone, replayed over every control sample of `sampling-real` in order
//! (`allocation_over_sampling_real`: the time per sample, averaged over the mission's
//! states, not one state's).

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_alloc::{AllocInput, Allocator};
use hauv_control::Measurement;
use hauv_model::{PlantInput, ValidParams};
use hauv_sim::{ClosedLoop, Mission, integrators::rk4_step, simulate};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let mission = Mission::sampling();
    let params = ValidParams::folaga();
    // a state in mid-transit
    let mut cl = ClosedLoop::new(&mission, &params);
    for _ in 0..10_000 {
        cl.step(false).unwrap();
    }
    let t = cl.t;
    let x = cl.state;
    let r = cl.reference.at(t);
    let m = Measurement {
        eta: x.eta,
        nu: x.nu,
        eps: x.eps,
        eps_dot: x.eps_dot,
    };
    let h = mission.sim.dt;
    c.bench_function("closed_loop_rk4_step", |b| {
        b.iter(|| {
            let out = cl.controller.compute(black_box(&r), black_box(&m)).unwrap();
            let u = PlantInput {
                tau: out.tau,
                eps_cmd: out.eps_cmd,
            };
            let f = |y: &nalgebra::SVector<f64, 20>| cl.plant.rhs(y, &u);
            rk4_step(&f, &black_box(x.to_vector()), h).unwrap()
        })
    });
    // the allocator's inputs at every control sample of sampling-real, as the loop built them
    let real = hauv_sim::Mission::sampling_real();
    let mut cl = ClosedLoop::new(&real, &params);
    let mut inputs = Vec::new();
    while cl.t < real.duration() {
        let (eta, eps) = (cl.state.eta, cl.state.eps);
        let rec = cl.step(true).unwrap().unwrap();
        inputs.push(AllocInput {
            tau_d: rec.tau,
            eta,
            eps,
        });
    }
    let ts = real.controller.sample_time;
    let mut alloc = Allocator::new(&params, real.allocation, ts).unwrap();
    let mut k = 0;
    c.bench_function("allocation_over_sampling_real", |b| {
        b.iter(|| {
            if k == inputs.len() {
                k = 0;
                alloc.reset();
            }
            k += 1;
            black_box(alloc.allocate(black_box(&inputs[k - 1])))
        })
    });
    let mut g = c.benchmark_group("mission");
    g.sample_size(10).measurement_time(Duration::from_secs(10));
    g.bench_function("default_mission", |b| {
        b.iter(|| simulate(black_box(&mission), &params, &mut |_| {}))
    });
    g.bench_function("real_mission_allocation", |b| {
        b.iter(|| simulate(black_box(&real), &params, &mut |_| {}))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
