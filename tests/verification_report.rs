//! VERIFICATION.md is what the checker computes now (10 000 samples, seed 1): a change to the
//! model, the transcriptions or the checker that alters a verdict or a residual shows here.

#[test]
fn committed_report_is_current() {
    let prog = hauv_verify::builtin().unwrap();
    let report = hauv_verify::run(
        &prog,
        &hauv_verify::Settings {
            samples: 10_000,
            ..Default::default()
        },
        &[],
    )
    .with_quasi_static_gap();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/VERIFICATION.md");
    let committed = std::fs::read_to_string(path).unwrap();
    assert!(
        committed == hauv_report::verify::markdown(&report),
        "VERIFICATION.md is stale: review the change, then regenerate it with\n  cargo run --release -p hauv-cli -- verify --samples 10000 --report VERIFICATION.md"
    );
}
