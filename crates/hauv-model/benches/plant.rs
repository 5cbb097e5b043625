//! Benchmark: the complete plant's derivative at a typical cruising state (target ≤ 300 ns).

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_model::{EpsCommand, Plant, PlantInput, PlantState, SeaCurrent, VehicleParams};
use nalgebra::Vector6;
use std::hint::black_box;

fn typical() -> (Plant, PlantState, PlantInput) {
    let p = VehicleParams::folaga();
    let plant = Plant::new(p.clone().validated("test").unwrap()).with_current(SeaCurrent::Force {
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
    (plant, x, u)
}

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
