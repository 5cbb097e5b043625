//! `hauv model` end to end: output shape, consistency with the library, and bad input.

mod common;
use common::hauv;

use serde_json::Value;
use std::path::PathBuf;

fn example_state() -> String {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/state.json")
        .display()
        .to_string()
}

fn temp(name: &str, text: &str) -> String {
    let dir = std::env::temp_dir().join(format!("hauv-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path.display().to_string()
}

fn matrix(v: &Value, rows: usize, cols: usize) -> Vec<Vec<f64>> {
    let m: Vec<Vec<f64>> = serde_json::from_value(v.clone()).unwrap();
    assert_eq!(m.len(), rows);
    assert!(m.iter().all(|r| r.len() == cols));
    m
}

#[test]
fn prints_every_term_with_the_documented_shapes() {
    let (code, out, err) = hauv(&["model", "--state", &example_state()]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    for key in ["M_RB", "C_RB", "M_A", "C_A", "D", "J", "M"] {
        matrix(&v[key], 6, 6);
    }
    matrix(&v["T"], 6, 4);
    for (key, n) in [("g", 6), ("r_g", 3), ("nu_dot", 6), ("tau", 6)] {
        assert_eq!(v[key].as_array().unwrap().len(), n, "{key}");
    }
    assert!(v["m"].as_f64().unwrap() > 30.0);
    assert_eq!(v["form"], "corrected");
    assert!(v["params"]["provenance"]["m_s"]["kind"].is_string());
    let m = matrix(&v["M"], 6, 6);
    for (i, row) in m.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert_eq!(*x, m[j][i], "M must be symmetric");
        }
    }
}

#[test]
fn nu_dot_agrees_with_the_library() {
    use hauv_model::{Epsilon, ModelForm, VehicleParams, model_terms, solve_nu_dot};
    use nalgebra::{Vector3, Vector6};
    let s: Value =
        serde_json::from_str(&std::fs::read_to_string(example_state()).unwrap()).unwrap();
    let get = |k: &str| -> Vec<f64> { serde_json::from_value(s[k].clone()).unwrap() };
    let p = VehicleParams::folaga();
    let eta = Vector6::from_column_slice(&get("eta"));
    let nu = Vector6::from_column_slice(&get("nu"));
    let eps = Epsilon::new(
        Vector3::from_column_slice(&get("eps_p")),
        s["eps_b"].as_f64().unwrap(),
    );
    let eps_dot = Epsilon::new(
        Vector3::from_column_slice(&get("eps_p_dot")),
        s["eps_b_dot"].as_f64().unwrap(),
    );
    let tau = Vector6::from_column_slice(&get("tau"));
    for (form, name) in [
        (ModelForm::Corrected, "corrected"),
        (ModelForm::AsPrinted, "printed"),
    ] {
        let terms = model_terms(&p, form, &eta, &nu, &eps).unwrap();
        let expected = solve_nu_dot(&terms, &nu, &eps, &eps_dot, &tau, &Vector6::zeros()).unwrap();
        let (code, out, _) = hauv(&["model", "--state", &example_state(), "--form", name]);
        assert_eq!(code, 0);
        let v: Value = serde_json::from_str(&out).unwrap();
        let got: Vec<f64> = serde_json::from_value(v["nu_dot"].clone()).unwrap();
        // printed with serde_json's shortest round-trip formatting: exact
        assert_eq!(Vector6::from_column_slice(&got), expected, "{name}");
    }
}

fn assert_input_error(args: &[&str], needles: &[&str]) {
    let (code, out, err) = hauv(args);
    assert_eq!(code, 2, "stderr: {err}");
    assert!(out.is_empty(), "nothing on stdout, got {out}");
    for n in needles {
        assert!(err.contains(n), "stderr should mention `{n}`: {err}");
    }
}

#[test]
fn bad_state_files_name_the_file_and_field() {
    let f = temp(
        "short.json",
        r#"{"eta":[0,0,0,0,0,0],"nu":[0,0,0,0,0],"eps_p":[0,0,0.02],"eps_b":0.5,"eps_p_dot":[0,0,0],"eps_b_dot":0}"#,
    );
    assert_input_error(&["model", "--state", &f], &[&f, "nu", "1:37", "length 6"]);
    let f = temp(
        "extra.json",
        r#"{"eta":[0,0,0,0,0,0],"nu":[0,0,0,0,0,0],"eps_p":[0,0,0.02],"eps_b":0.5,"eps_p_dot":[0,0,0],"eps_b_dot":0,"speed":3}"#,
    );
    assert_input_error(&["model", "--state", &f], &[&f, "unknown field `speed`"]);
    let f = temp("missing.json", r#"{"eta":[0,0,0,0,0,0]}"#);
    assert_input_error(&["model", "--state", &f], &[&f, "missing field"]);
    let f = temp(
        "tank.json",
        r#"{"eta":[0,0,0,0,0,0],"nu":[0,0,0,0,0,0],"eps_p":[0,0,0.02],"eps_b":5.0,"eps_p_dot":[0,0,0],"eps_b_dot":0}"#,
    );
    assert_input_error(&["model", "--state", &f], &[&f, "eps_b", "tank"]);
    let f = temp(
        "pitch.json",
        r#"{"eta":[0,0,0,0,1.5708,0],"nu":[0,0,0,0,0,0],"eps_p":[0,0,0.02],"eps_b":0.5,"eps_p_dot":[0,0,0],"eps_b_dot":0}"#,
    );
    assert_input_error(&["model", "--state", &f], &[&f, "eta", "Assumption 3"]);
    assert_input_error(
        &["model", "--state", "/nonexistent/s.json"],
        &["/nonexistent/s.json", "cannot read"],
    );
}

#[test]
fn bad_parameter_files_name_the_field() {
    let mut p = serde_json::to_value(hauv_model::VehicleParams::folaga()).unwrap();
    p["m_p"] = serde_json::json!(-2.0);
    let f = temp("neg.json", &serde_json::to_string_pretty(&p).unwrap());
    assert_input_error(
        &["model", "--state", &example_state(), "--params", &f],
        &[&f, "m_p", "> 0"],
    );
    let f = temp("typo.json", "{\n  \"rho\": 1025.0,\n  \"mass\": 3\n}");
    assert_input_error(
        &["model", "--state", &example_state(), "--params", &f],
        &[&f, "3:", "unknown field `mass`"],
    );
}

/// Every matrix `hauv model` prints is the library's, entry for entry (serde_json prints the
/// shortest round-trip decimal, so equality is exact), and a negative zero is printed as 0:
/// at a level attitude R(η) holds −0 entries (−sin ψ cos φ = −0), the output none.
#[test]
fn every_matrix_is_the_librarys_and_no_negative_zero_is_printed() {
    use hauv_model::{Epsilon, ModelForm, VehicleParams, model_terms};
    use nalgebra::{Matrix6, Vector3, Vector6};
    let state = temp(
        "level.json",
        r#"{"eta": [0, 0, 5, 0, 0, 0], "nu": [1.2, 0, 0, 0, 0, 0], "eps_p": [0.012, 0, 0.02],
            "eps_b": 0.62, "eps_p_dot": [0, 0, 0], "eps_b_dot": 0}"#,
    );
    let p = VehicleParams::folaga();
    let eta = Vector6::new(0.0, 0.0, 5.0, 0.0, 0.0, 0.0);
    let nu = Vector6::new(1.2, 0.0, 0.0, 0.0, 0.0, 0.0);
    let eps = Epsilon::new(Vector3::new(0.012, 0.0, 0.02), 0.62);
    let t = model_terms(&p, ModelForm::Corrected, &eta, &nu, &eps).unwrap();
    assert!(
        t.j.iter()
            .any(|x: &f64| *x == 0.0 && f64::is_sign_negative(*x)),
        "the library's J holds a −0 here (else this test could not see one printed)"
    );
    let (code, out, err) = hauv(&["model", "--state", &state]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    // the model's terms (the echoed parameter set is printed as given)
    for key in [
        "M_RB", "C_RB", "T", "M_A", "C_A", "D", "J", "M", "g", "r_g", "nu_dot",
    ] {
        let text = v[key].to_string();
        let negative_zero = text
            .split(|c: char| "[], ".contains(c))
            .any(|w| w == "-0.0" || w == "-0");
        assert!(!negative_zero, "{key}: {text}");
    }
    let same = |key: &str, m: &Matrix6<f64>| {
        let got = matrix(&v[key], 6, 6);
        for (i, row) in got.iter().enumerate() {
            for (j, x) in row.iter().enumerate() {
                assert_eq!(*x, m[(i, j)], "{key}[{i}][{j}]");
            }
        }
    };
    for (key, m) in [
        ("M_RB", t.rigid.m_rb),
        ("C_RB", t.rigid.c_rb),
        ("M_A", t.m_a),
        ("C_A", t.c_a),
        ("D", t.d),
        ("J", t.j),
        ("M", t.mass_matrix()),
    ] {
        same(key, &m);
    }
    let tt = matrix(&v["T"], 6, 4);
    for (i, row) in tt.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            assert_eq!(*x, t.rigid.t[(i, j)], "T[{i}][{j}]");
        }
    }
}
