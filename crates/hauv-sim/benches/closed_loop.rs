//! Benchmarks: one closed-loop RK4 step (plant + controller); the whole default mission and
//! the whole `sampling-real` mission (allocation at every sample) without writing figures;
//! and the allocation alone, replayed over every control sample of `sampling-real` in order
//! (`allocation_over_sampling_real`: the time per sample, averaged over the mission's
//! states, not one state's).

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_alloc::Allocator;
use hauv_model::ValidParams;
use hauv_sim::{Mission, simulate};
use std::hint::black_box;
use std::time::Duration;

mod fixtures;

fn bench(c: &mut Criterion) {
    let mission = Mission::sampling();
    let params = ValidParams::folaga();
    // a state in mid-transit
    let mid = fixtures::MidTransit::new(&mission, &params);
    c.bench_function("closed_loop_rk4_step", |b| b.iter(|| mid.rk4_sample()));
    // the allocator's inputs at every control sample of sampling-real, as the loop built them
    let real = hauv_sim::Mission::sampling_real();
    let inputs = fixtures::allocation_inputs(&real, &params, usize::MAX);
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
