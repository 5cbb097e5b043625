//! The identification example (`examples/identify.rs`) recovers the surge and yaw added mass
//! and damping of the Fòlaga from 120 s of noisy ν, each within its reported standard errors.

#[path = "../examples/identify.rs"]
mod example;

#[test]
fn identification_recovers_the_parameters_within_their_standard_errors() {
    for seed in [2026, 7, 123_456] {
        let o = example::run(seed).unwrap();
        let f = &o.fit;
        // the weights are the true noise scales: the weighted residual RMS is 1 up to
        // sampling error (7200 residuals: ±3/√7200 ≈ ±0.035)
        assert!(
            (f.residual_scale - 1.0).abs() < 0.035,
            "seed {seed}: ŝ = {}",
            f.residual_scale
        );
        for k in 0..f.params.len() {
            let (est, se, truth, start) = (f.estimate[k], f.std_error[k], o.truth[k], o.start[k]);
            let z = (est - truth) / se;
            // a 3σ band: six parameters × three seeds leave a 5 % chance of a false alarm
            // if the errors were independent normals (0.27 % each)
            assert!(
                z.abs() < 3.0,
                "seed {seed}, {}: {est} ± {se}, truth {truth} (z = {z:.2})",
                f.params[k]
            );
            // and the check means something: the start was far outside that band
            assert!(
                (start - truth).abs() > 5.0 * se,
                "{}: start {start} already fits",
                f.params[k]
            );
            assert!(
                se > 0.0 && se < 0.2 * truth.abs(),
                "{}: a useful standard error ({se})",
                f.params[k]
            );
        }
    }
}
