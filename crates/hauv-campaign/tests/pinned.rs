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
    type Pin = (f64, [f64; 6], f64, f64, f64, usize, f64);
    let pins: [Pin; 4] = [
        (
            50.0,
            [
                0.35131577558220606,
                0.0015428048863471745,
                0.09450448815521076,
                6.106800077475272e-5,
                0.01050031835714016,
                0.002400045047449395,
            ],
            0.00024342408407810156,
            21.078946534932363,
            0.508948390776172,
            91428,
            2693.4199999978405,
        ),
        (
            20.0,
            [
                0.29234836671547093,
                0.08177507570378573,
                0.20109710881807918,
                0.00069990799360653,
                0.04757805061427778,
                0.020948680903168704,
            ],
            0.0016958112169945228,
            17.540902002928256,
            0.5725584680216947,
            37136,
            2721.750000001136,
        ),
        (
            20.0,
            [
                0.23821541020201176,
                0.03981615338703026,
                0.14436881924374179,
                0.00035221860898970725,
                0.20004258106639172,
                0.06285216281578525,
            ],
            0.0007463492151238043,
            14.292924612120705,
            0.6019512775567366,
            35828,
            2656.400000000898,
        ),
        (
            50.0,
            [
                0.4565027656158369,
                0.1719764050238508,
                0.1619148503964294,
                0.0009691071475789112,
                0.22592405314255573,
                0.22869218365178012,
            ],
            0.00018051564621838522,
            27.390165936950215,
            1.0306002704380546,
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
