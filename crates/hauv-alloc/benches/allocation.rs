//! One allocation solve at a typical state: the jets near their working point, the vehicle
//! pitched and heeled a little, the tank and battery off centre.

use criterion::{Criterion, criterion_group, criterion_main};
use hauv_alloc::{AllocInput, AllocSettings, Allocator};
use hauv_model::{PlantState, VehicleParams};
use nalgebra::Vector6;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let p = VehicleParams::folaga();
    let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    let mut x = PlantState::at_rest(&p);
    x.eta = Vector6::new(10.0, 5.0, 8.0, 0.01, 0.03, 0.6);
    x.eps.b = 0.56;
    x.eps.p.x = 0.004;
    let mut k = 0u32;
    c.bench_function("allocation_solve", |b| {
        b.iter(|| {
            // a demand that changes from sample to sample, as in a run
            k = k.wrapping_add(1);
            let s = (k % 17) as f64 * 0.05;
            let tau_d = Vector6::new(2.0 + s, -2.4 + s, 0.6 - s, 0.05, -0.3 + s, 0.02);
            black_box(alloc.allocate(&AllocInput {
                tau_d,
                eta: x.eta,
                eps: x.eps,
            }))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
