//! Benchmarks: every claim with 10 000 float samples each (target < 10 s in release mode), and
//! every exact verdict of the whole transcription (target ≤ 2 s).

use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let prog = hauv_verify::builtin().unwrap();
    let mut g = c.benchmark_group("verify");
    g.sample_size(10).measurement_time(Duration::from_secs(70));
    g.bench_function("all_claims_10k_samples", |b| {
        b.iter(|| {
            hauv_verify::run(
                &prog,
                &hauv_verify::Settings {
                    samples: 10_000,
                    ..Default::default()
                },
                &[],
            )
        })
    });
    g.finish();
    let mut g = c.benchmark_group("exact");
    g.sample_size(10).measurement_time(Duration::from_secs(20));
    g.bench_function("all_exact_verdicts", |b| {
        b.iter(|| hauv_verify::exact::check_program(&prog, 1))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
