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
    assert!(
        !out.contains("allocation:"),
        "the paper's mode allocates nothing: {out}"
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
    // how many samples were solved in closed form, in the summary and in run.json alike
    let interior = run["metrics"]["interior_samples"].as_u64().unwrap();
    assert!(interior > 1000, "{interior}");
    assert!(
        out.contains(&format!("allocation: {interior} of ")),
        "{out}"
    );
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
    for col in [
        "tau_applied3",
        "thrust1",
        "eps_b_cmd",
        "unmet5",
        "flagged",
        "shortfall3",
        "V_internal",
    ] {
        assert!(header.split(',').any(|h| h == col), "column {col}");
    }
    // the controller knows roll is passive: its β is held at every sample, and the summary,
    // run.json and report.html say so and report attitude per phase
    let cols: Vec<&str> = header.split(',').collect();
    let k = cols
        .iter()
        .position(|h| *h == "held_beta4")
        .expect("held_beta4");
    let cell = |l: &str| l.split(',').nth(k).and_then(|x| x.parse::<f64>().ok());
    assert!(
        csv.lines().skip(1).all(|l| cell(l) == Some(1.0)),
        "{:?}",
        csv.lines().nth(1).map(cell)
    );
    assert!(
        out.contains("attitude error RMS roll") && out.contains("internal (roll)"),
        "{out}"
    );
    assert_eq!(run["metrics"]["services"][3], "passive");
    assert_eq!(run["metrics"]["services"][2], "slow");
    let sampling = &run["metrics"]["phases"][1];
    assert!(sampling["max_pitch"].as_f64().unwrap() < 0.02, "{sampling}");
    assert!(sampling["max_z_internal"].as_f64().unwrap() > 0.0);
    assert!(
        html.contains("max |θ| [°]") && html.contains("roll passive"),
        "report.html"
    );
    // the envelope, computed from the plant: the heave–pitch boundary and the ballast's ascent
    let u = run["envelope"]["heave_pitch_boundary"].as_f64().unwrap();
    assert!((u - 0.65).abs() < 0.01, "{u}");
    let w = run["envelope"]["broadside_ascent_limit"].as_f64().unwrap();
    assert!(w > 0.1 && w < 0.15, "{w}");
    assert!(html.contains("envelope with its real actuators") && html.contains("sampling-pitched"));
    // a mode that does not exist is bad input
    let (code, _, err) = hauv(&["simulate", "--actuation", "magic", "--out", d]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
