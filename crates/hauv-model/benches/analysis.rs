//! Benchmarks: linearisation (A and B at a cruising state; target ≤ 5 µs) and a trim solve
//! (level flight at 1 m/s from the default guess; target ≤ 100 µs).

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_model::{InputSet, Plant, TrimSpec, linearize, trim};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let plant = Plant::new(hauv_model::ValidParams::folaga());
    let t = trim(&plant, &TrimSpec::level(1.0), InputSet::Jets).unwrap();
    c.bench_function("linearize_real", |b| {
        b.iter(|| {
            linearize(
                &plant,
                black_box(&t.state),
                black_box(&t.input),
                InputSet::Jets,
            )
            .unwrap()
        })
    });
    let ti = trim(&plant, &TrimSpec::level(1.0), InputSet::Tau).unwrap();
    c.bench_function("linearize_ideal", |b| {
        b.iter(|| {
            linearize(
                &plant,
                black_box(&ti.state),
                black_box(&ti.input),
                InputSet::Tau,
            )
            .unwrap()
        })
    });
    c.bench_function("trim_level_1ms", |b| {
        b.iter(|| trim(&plant, black_box(&TrimSpec::level(1.0)), InputSet::Jets).unwrap())
    });
    c.bench_function("trim_glide_45deg", |b| {
        b.iter(|| {
            trim(
                &plant,
                black_box(&TrimSpec::glide(-45f64.to_radians())),
                InputSet::Jets,
            )
            .unwrap()
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
