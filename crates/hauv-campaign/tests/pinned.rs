//! The first runs of the built-in campaign (seed 1), pinned: what each drew, how it ended,
//! and its measurements. A change to the drawing, the simulation or the analysis that moves
//! any of them fails here and must be said (docs/campaign.md, report) — the published campaign's
//! numbers are these runs' numbers. Floats agree to 1e-9 relative: the runs are deterministic
//! for a given build; the margin allows a different compiler's contraction of a few products.

use hauv_campaign::{CampaignSpec, run_one, run_one_reusing};
use std::sync::atomic::AtomicBool;

#[test]
fn the_first_runs_of_seed_1_are_pinned() {
    let (spec, p) = (CampaignSpec::default(), hauv_model::ValidParams::folaga());
    let never = AtomicBool::new(false);
    // (rate [Hz], ω*, ultimate sup‖z‖, printed radius, level-set radius, Eq. 15–16 pairs,
    // simulated [s]); every run is the paper's mission, completes, and breaks neither Eq. 15
    // nor Eq. 16 at any pair of controller samples
    // (re-pinned when ω*'s LP was centred on least squares and scaled, in a basis computed
    // from Q: every ω* came out lower, the fit closer to its optimum — by 10⁻⁹–10⁻⁷ relative,
    // run 0's roll ω* by 8·10⁻⁵ — and the radii built on them with it; and again when the
    // built-in missions went from two RK4 steps of 10 ms to one of 20 ms a 50 Hz sample, three
    // of 16.7 ms a 20 Hz one: every value moved by ≤ 4·10⁻⁷ relative; and again when
    // constraint generation added 64 violators a round instead of 32 and clarabel stopped
    // refining its KKT solves: every ω* moved by ≤ 3.9·10⁻⁹ relative, up or down, within the
    // LP's stopping gap of 10⁻⁸ ω̄, and the radii with them)
    type Pin = (f64, [f64; 6], f64, f64, f64, usize, f64);
    let pins: [Pin; 4] = [
        (
            50.0,
            [
                0.35131577449958484,
                0.001542804825708205,
                0.09450448819278168,
                6.106305287728597e-05,
                0.01050031802656104,
                0.002400044994676054,
            ],
            0.0002434240840417637,
            21.078946469975087,
            0.5089483892253228,
            91428,
            2693.4199999978405,
        ),
        (
            20.0,
            [
                0.29234836174881773,
                0.08177507484522595,
                0.20109710873390974,
                0.0006999078067247977,
                0.04757804895573159,
                0.020948680954712466,
            ],
            0.0016958112169713168,
            17.540901704929063,
            0.572558460288404,
            37136,
            2721.750000001136,
        ),
        (
            20.0,
            [
                0.23821540989625017,
                0.039816146422928966,
                0.1443688189478758,
                0.00035221853981098894,
                0.20004258022695254,
                0.06285216285969096,
            ],
            0.0007463492152608976,
            14.29292459377501,
            0.6019512752041303,
            35828,
            2656.400000000898,
        ),
        (
            50.0,
            [
                0.456502745034431,
                0.17197639739541293,
                0.16191484955854096,
                0.0009691071406849466,
                0.2259240518172209,
                0.22869218303343095,
            ],
            0.00018051564621979763,
            27.39016470206586,
            1.0306002445427758,
            90575,
            2676.399999997856,
        ),
    ];
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs();
    // the runs share one log buffer, as a campaign's worker does: run 1 onwards logs into the
    // capacity an earlier run left, and is what a fresh run gives, bit for bit
    let mut buffer = Vec::new();
    for (i, pin) in pins.iter().enumerate() {
        let (r, _) = run_one_reusing(&spec, 1, i as u64, &p, &never, &mut buffer);
        assert!(buffer.is_empty() && buffer.capacity() > 0, "run {i}");
        if i == 1 {
            assert_eq!(r, run_one(&spec, 1, 1, &p, &never).0);
        }
        let rate = r.drawn_value("controller_rate").unwrap();
        assert_eq!(rate, pin.0, "run {i}");
        assert_eq!(
            (r.actuation.name(), &r.failure, &r.cause),
            ("paper", &None, &None),
            "run {i}"
        );
        let s = r.stats.as_ref().expect("measured");
        // τ* = 96.088 s (sway and heave) for every run: the drawn model errors are the
        // controller's, and τ* is taken on the plant
        assert!(
            close(s.tau_star, 96.08804713391373),
            "run {i}: {}",
            s.tau_star
        );
        for k in 0..6 {
            assert!(
                close(s.omega_star[k], pin.1[k]),
                "run {i} ω*[{k}] = {:e}",
                s.omega_star[k]
            );
        }
        assert!(close(s.empirical, pin.2), "run {i}: sup {:e}", s.empirical);
        assert!(
            close(s.radii.printed, pin.3),
            "run {i}: {:e}",
            s.radii.printed
        );
        assert!(close(s.radii.level, pin.4), "run {i}: {:e}", s.radii.level);
        assert_eq!(
            (s.eq15_violations, s.eq16_violations, s.eq16_pairs),
            (0, 0, pin.5),
            "run {i}"
        );
        assert!(close(r.simulated, pin.6), "run {i}: {}", r.simulated);
    }
}
