//! `hauv simulate` end to end: the files, and no silent clobbering.

mod common;
use common::hauv;

#[test]
fn writes_every_output_and_refuses_to_clobber() {
    let dir = std::env::temp_dir().join(format!("hauv-sim-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, out, err) = hauv(&["simulate", "--out", d, "--seed", "5"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("sampling") && out.contains("RMS position error"),
        "{out}"
    );
    for f in [
        "run.json",
        "timeseries.csv",
        "fig3_trajectory.svg",
        "fig4_errors.svg",
        "fig5_eps.svg",
        "fig6_beta.svg",
        "fig7_z.svg",
        "fig8_tau.svg",
        "report.html",
    ] {
        let p = dir.join(f);
        assert!(
            p.metadata().map(|m| m.len() > 100).unwrap_or(false),
            "{f} missing or empty"
        );
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["seed"], 5);
    assert!(run["metrics"]["phases"].as_array().unwrap().len() == 3);
    assert!(run["failure"].is_null());
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in [
        "t", "eta1", "eta_d3", "nu6", "eps_p", "eps_b", "z1_1", "z2_6", "beta1_1", "tau1", "V",
        "rhs9", "rhs16",
    ] {
        assert!(header.split(',').any(|h| h == col), "column {col}");
    }
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("<svg") && html.contains("Summary"));
    // an existing directory is not silently clobbered
    let (code, out, err) = hauv(&["simulate", "--out", d]);
    assert_eq!(code, 2);
    assert!(
        out.is_empty() && err.contains("already exists") && err.contains("--force"),
        "{err}"
    );
    let (code, _, err) = hauv(&["simulate", "--out", d, "--force"]);
    assert_eq!(code, 0, "{err}");
    // a bad mission file names the field
    let bad = dir.join("bad.json");
    std::fs::write(&bad, "{\"name\": 3}").unwrap();
    let (code, _, err) = hauv(&[
        "simulate",
        "--out",
        dir.join("x").to_str().unwrap(),
        "--mission",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("bad.json") && err.contains("name"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
