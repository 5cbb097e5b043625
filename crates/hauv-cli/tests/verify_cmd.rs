//! `hauv verify` end to end.

mod common;
use common::hauv;

use serde_json::Value;

fn tmpdir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("hauv-verify-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn table_json_and_report() {
    let d = tmpdir("ok");
    let json = d.join("v.json");
    let md = d.join("VERIFICATION.md");
    let (code, out, err) = hauv(&[
        "verify",
        "--samples",
        "200",
        "--json",
        json.to_str().unwrap(),
        "--report",
        md.to_str().unwrap(),
        "--only",
        "S",
        "eq4",
        "mass",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("claim"), "{out}");
    assert!(
        out.contains("S.cross") && out.contains("fails") && out.contains("eq4 "),
        "{out}"
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let arr = v.as_array().unwrap();
    assert!(arr.len() >= 5);
    for c in arr {
        for k in [
            "id", "equation", "printed", "verdict", "evidence", "lint", "note", "location",
            "samples", "rejected",
        ] {
            assert!(c.get(k).is_some(), "field {k} missing in {c}");
        }
        // an absent value is an absent key, never null
        assert!(c.as_object().unwrap().values().all(|v| !v.is_null()), "{c}");
        let printed = c["printed"].as_str().unwrap();
        assert!(["holds", "fails", "inconclusive"].contains(&printed), "{c}");
        assert_eq!(printed == "fails", c.get("counterexample").is_some(), "{c}");
        assert_eq!(
            printed == "inconclusive",
            c.get("inconclusive_reason").is_some(),
            "{c}"
        );
        assert!(c["residual"].as_f64().is_none_or(f64::is_finite), "{c}");
    }
    let s = arr.iter().find(|c| c["id"] == "S.cross").unwrap();
    assert_eq!(s["printed"], "fails");
    assert_eq!(s["corrected"], "holds");
    let report = std::fs::read_to_string(&md).unwrap();
    assert!(
        report.contains("## Errata")
            && report.contains("`S.cross`")
            && report.contains("quasi-static gap")
    );
}

#[test]
fn broken_derivation_exits_2_with_position() {
    let d = tmpdir("bad");
    std::fs::write(
        d.join("x.hauv"),
        "symbol a : vec3\nsymbol M : mat6\nclaim t \"x\": M * a = a\n",
    )
    .unwrap();
    let (code, out, err) = hauv(&["verify", "--dir", d.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("x.hauv:3:") && err.contains("6×6 matrix") && err.contains("3-vector"),
        "{err}"
    );
    let (code, _, err) = hauv(&["verify", "--only", "eq99"]);
    assert_eq!(code, 2);
    assert!(err.contains("no claim `eq99`"), "{err}");
}

#[test]
fn same_seed_same_output() {
    let a = hauv(&["verify", "--samples", "100", "--seed", "3", "--only", "eq5"]);
    let b = hauv(&["verify", "--samples", "100", "--seed", "3", "--only", "eq5"]);
    assert_eq!(a.1, b.1);
}
