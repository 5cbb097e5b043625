//! Benchmark: the complete plant's derivative at a typical cruising state (target ≤ 300 ns).

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_model::SeaCurrent;
use nalgebra::Vector6;
use std::hint::black_box;

mod fixtures;
use fixtures::typical;

fn bench(c: &mut Criterion) {
    let (plant, x, u) = typical();
    let xv = x.to_vector();
    c.bench_function("plant_derivative", |b| {
        b.iter(|| plant.rhs(black_box(&xv), black_box(&u)).unwrap())
    });
    let rel = plant.clone().with_current(SeaCurrent::RelativeVelocity {
        v_n: [0.2, 0.1, 0.0],
    });
    c.bench_function("plant_derivative_relative_current", |b| {
        b.iter(|| rel.rhs(black_box(&xv), black_box(&u)).unwrap())
    });
}

criterion_group!(benches, bench);

fn parts(c: &mut Criterion) {
    let (plant, x, _) = typical();
    let p = plant.params().clone();
    let m = hauv_model::corrected::mass_matrix(&p, &x.eps) + p.m_a_matrix();
    let rhs = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
    c.bench_function("part_cholesky_solve", |b| {
        b.iter(|| {
            nalgebra::Cholesky::new(black_box(m))
                .unwrap()
                .solve(black_box(&rhs))
        })
    });
    c.bench_function("part_spd_solve6", |b| {
        b.iter(|| hauv_model::spd_solve6(black_box(&m), black_box(&rhs)).unwrap())
    });
    c.bench_function("part_rotation_and_jacobian", |b| {
        b.iter(|| hauv_model::rotation_and_jacobian(black_box(&x.eta)).unwrap())
    });
    c.bench_function("part_mass_distribution", |b| {
        b.iter(|| hauv_model::mass_distribution(black_box(&p), black_box(&x.eps)))
    });
    c.bench_function("part_actuation", |b| {
        b.iter(|| {
            hauv_model::corrected::actuation(black_box(&p), black_box(&x.nu), black_box(&x.eps))
        })
    });
}

criterion_group!(components, parts);
criterion_main!(benches, components);
