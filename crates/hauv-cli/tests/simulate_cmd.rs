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

#[test]
fn real_actuators_write_the_allocation_figures_and_the_mode_comparison() {
    let dir = std::env::temp_dir().join(format!("hauv-sim-real-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let d = dir.to_str().unwrap();
    let (code, out, err) = hauv(&["simulate", "--builtin", "sampling-real", "--out", d]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("wrote 11 files"), "{out}");
    for f in ["fig9_allocation.svg", "fig10_actuators.svg"] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap();
        assert!(svg.contains("<svg") && svg.len() > 1000, "{f}");
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["actuation"], "allocation");
    let modes: Vec<&str> = run["comparison"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["actuation"].as_str().unwrap())
        .collect();
    assert_eq!(modes, ["paper", "allocation", "ideal"]);
    let html = std::fs::read_to_string(dir.join("report.html")).unwrap();
    assert!(html.contains("Actuation modes on this mission") && html.contains("unmet RMS heave"));
    let csv = std::fs::read_to_string(dir.join("timeseries.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    for col in ["tau_applied3", "thrust1", "eps_b_cmd", "unmet5", "flagged"] {
        assert!(header.split(',').any(|h| h == col), "column {col}");
    }
    // a mode that does not exist is bad input
    let (code, _, err) = hauv(&["simulate", "--actuation", "magic", "--out", d]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
