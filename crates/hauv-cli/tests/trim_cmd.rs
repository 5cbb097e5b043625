//! `hauv trim` and `hauv linearize` end to end: tables, JSON, exit codes.

mod common;
use common::hauv;
use serde_json::Value;

#[test]
fn trim_prints_a_table_and_writes_json() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("trim.json");
    let (code, out, err) = hauv(&["trim", "--speed", "1", "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("thrust_stern") && out.contains("reachable within"),
        "{out}"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["actuation"], "real");
    assert_eq!(v["reachable"], true);
    let thrust = v["inputs"][0]["value"].as_f64().unwrap();
    assert!((thrust - 5.44).abs() < 0.01, "{thrust}");
    assert!(v["residual"].as_f64().unwrap() < 1e-9);
    assert_eq!(v["unique"], false);
    // a glide the hull cannot fly is a failure with the reason (exit 1); one beyond the
    // battery's travel is a finding (exit 0) that names the binding limit
    let (code, _, err) = hauv(&["trim", "--glide", "--flight-path-deg", "-30"]);
    assert_eq!(code, 1);
    assert!(err.contains("no glide"), "{err}");
    let (code, out, _) = hauv(&["trim", "--glide", "--flight-path-deg", "-60"]);
    assert_eq!(code, 0);
    assert!(
        out.contains("BINDS") && out.contains("eps_p_x") && out.contains("NOT reachable"),
        "{out}"
    );
    // bad input: exit 2 with the flag named
    let (code, _, err) = hauv(&["trim", "--depth=-5"]);
    assert_eq!(code, 2);
    assert!(err.contains("--depth"), "{err}");
    let (code, _, err) = hauv(&["trim", "--speed=-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("speed must be in"), "{err}");
}

#[test]
fn linearize_prints_the_modes_and_writes_a_and_b() {
    let dir = tempfile::tempdir().unwrap();
    let json = dir.path().join("lin.json");
    let (code, out, err) = hauv(&["linearize", "--json", json.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("controllable subspace: 16 of 20"), "{out}");
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let a = v["A"].as_array().unwrap();
    assert_eq!(a.len(), 20);
    assert!(a.iter().all(|r| r.as_array().unwrap().len() == 20));
    assert_eq!(v["B"][0].as_array().unwrap().len(), 5);
    assert_eq!(v["states"][4], "theta");
    // the pitch pendulum at rest: 0.713 rad/s
    let pitch = v["modes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["natural_frequency"].as_f64())
        .find(|w| *w < 2.0)
        .unwrap();
    assert!((pitch - 0.713).abs() < 0.002, "{pitch}");
    assert!(!std::fs::read_to_string(&json).unwrap().contains("null"));
    // the modes table: ω_n to 4 decimals, ζ to 3, τ to 2, "-" where a mode has none
    let modes: Vec<&str> = out
        .lines()
        .skip_while(|l| !l.contains("Re λ"))
        .skip(1)
        .take_while(|l| !l.starts_with("controllable"))
        .collect();
    let row = modes
        .iter()
        .find(|l| l.contains("0.7129"))
        .expect("the pitch pendulum's row");
    assert!(row.contains("0.500"), "{row}");
    let surge = modes
        .iter()
        .find(|l| l.contains("20.00"))
        .expect("the 20 s surge mode");
    assert_eq!(
        surge.split_whitespace().filter(|w| *w == "-").count(),
        2,
        "{surge}"
    );
    // A as computed (surge damps itself: ∂u̇/∂u < 0), a negative zero written as 0
    assert!(v["A"][6][6].as_f64().unwrap() < 0.0);
    let a = v["A"].to_string();
    let negative_zero = a.split(|c: char| "[], ".contains(c)).any(|w| w == "-0.0");
    assert!(!negative_zero, "a −0 printed in A: {a}");
    // ideal actuation has 8 inputs
    let (code, _, _) = hauv(&[
        "linearize",
        "--actuation",
        "ideal",
        "--speed",
        "1",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["B"][0].as_array().unwrap().len(), 8);
    assert_eq!(v["trim"]["actuation"], "ideal");
}
