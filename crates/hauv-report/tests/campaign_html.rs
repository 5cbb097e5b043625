//! The campaign report says what the summary holds: failures by cause, how many of them are
//! divergences (an interrupted run is none), every run counted in the headline.

use hauv_campaign::{RunResult, summarise};

fn run(json: &str) -> RunResult {
    serde_json::from_str(json).unwrap()
}

#[test]
fn the_report_counts_divergences_by_cause() {
    let runs = [
        run(
            r#"{"index": 0, "actuation": "paper", "mdot_compensation": false, "current_force": 1.0,
                "simulated": 30.0, "failure": "t = 30 s: diverged", "failure_class": "divergence",
                "diverged_dof": "roll", "cause": "sampled-data instability (roll)"}"#,
        ),
        run(
            r#"{"index": 1, "actuation": "paper", "mdot_compensation": true, "current_force": 1.0,
                "simulated": 5.0, "failure": "t = 5 s: interrupted", "failure_class": "interrupted",
                "cause": "interrupted"}"#,
        ),
        run(
            r#"{"index": 2, "actuation": "allocation", "mdot_compensation": true, "current_force": 1.0,
                "simulated": 9.0, "failure": "t = 9 s: diverged", "failure_class": "divergence",
                "diverged_dof": "pitch", "cause": "divergence (pitch)"}"#,
        ),
    ];
    let s = summarise(&runs, vec![]);
    assert_eq!(s.diverged, vec![0, 2]);
    let html = hauv_report::campaign::campaign_html(&s, &[], 4);
    assert!(
        html.contains("3 of 3 runs (100.0 %) stopped early"),
        "{html}"
    );
    assert!(html.contains(" 2 diverged."), "{html}");
    for line in [
        "sampled-data instability (roll): 1 — run 0 (replays/run-0.json)",
        "interrupted: 1 — run 1 (replays/run-1.json)",
        "divergence (pitch): 1 — run 2 (replays/run-2.json)",
    ] {
        assert!(html.contains(line), "{line}");
    }
    assert!(html.contains(&s.headline()));
    assert!(html.contains("per mode: paper 2, allocation 1)"), "{html}");
}
