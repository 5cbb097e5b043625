//! One allocation solve at a typical state: the jets near their working point, the vehicle
//! pitched and heeled a little, the tank and battery off centre.

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_alloc::{AllocInput, AllocSettings, Allocator};
use hauv_model::VehicleParams;
use std::hint::black_box;

mod fixtures;

fn bench(c: &mut Criterion) {
    let p = VehicleParams::folaga();
    let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    let (eta, eps) = fixtures::typical_state(&p);
    let mut k = 0u64;
    c.bench_function("allocation_solve", |b| {
        b.iter(|| {
            k += 1;
            black_box(alloc.allocate(&AllocInput {
                tau_d: fixtures::typical_demand(k),
                eta,
                eps,
            }))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
