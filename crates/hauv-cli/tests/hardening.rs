//! Hostile but fair input, one test per class of defect (issue: hardening): every bad input a
//! clear error with the right exit code, never a panic; no NaN, ∞ or `null` in any output;
//! escaped HTML; atomic, exclusive output directories; bounded work; clean interrupts.

mod common;
use common::{hauv, kill};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hauv-hard-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The built-in mission as JSON, edited by `f`, written to `dir/name`.
fn mission(dir: &Path, name: &str, f: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let text = include_str!("../../hauv-sim/missions/sampling.json");
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    f(&mut v);
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    p
}

/// The example state, edited by `f`.
fn state(dir: &Path, f: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let text = include_str!("../../../examples/state.json");
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    f(&mut v);
    let p = dir.join("state.json");
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    p
}

/// A bad input: exit 2, nothing on stdout, a message naming `needle`; never a panic (101) or
/// an abort (signal, code −1).
fn rejects(args: &[&str], needle: &str) {
    let (code, out, err) = hauv(args);
    assert_eq!(code, 2, "{args:?}: exit {code}, stderr: {err}");
    assert!(out.is_empty(), "{args:?}: stdout not empty: {out}");
    assert!(err.contains(needle), "{args:?}: `{needle}` not in: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

fn verify_dir(dir: &Path, name: &str, text: &str) -> PathBuf {
    let d = dir.join(name);
    std::fs::create_dir_all(&d).unwrap();
    std::fs::write(d.join("x.hauv"), text).unwrap();
    d
}

#[test]
fn class1_deep_or_huge_derivations_are_errors_not_crashes() {
    let dir = scratch("c1");
    let chain = format!(
        "symbol a : scalar\nclaim x \"t\": {} = a\n",
        vec!["a"; 1400].join("+")
    );
    let parens = format!(
        "symbol a : scalar\nclaim x \"t\": {}a{} = a\n",
        "(".repeat(5000),
        ")".repeat(5000)
    );
    let minus = format!(
        "symbol a : scalar\nclaim x \"t\": {}a = a\n",
        "-".repeat(100_000)
    );
    for (name, text, needle) in [
        ("chain", chain.as_str(), "x.hauv:2:"),
        ("parens", parens.as_str(), "nested deeper than 200"),
        ("minus", minus.as_str(), "nested deeper than 200"),
        (
            "ident",
            "symbol a : scalar\nclaim x \"t\": I(1000000000) = I(1000000000)\n",
            "x.hauv:2:14: I: a dimension must be a whole number from 1 to 64",
        ),
        (
            "zeros",
            "symbol a : scalar\nclaim x \"t\": zeros(100000, 100000) = a\n",
            "zeros: a dimension",
        ),
        (
            "block",
            "symbol a : mat64\nclaim x \"t\": [a, a] = [a, a]\n",
            "exceeds the limit of 64",
        ),
        (
            "shape",
            "symbol a : mat100\nclaim x \"t\": a = a\n",
            "unknown shape `mat100`",
        ),
    ] {
        let d = verify_dir(&dir, name, text);
        rejects(&["verify", "--dir", s(&d), "--samples", "5"], needle);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class2_no_non_finite_number_in_any_output() {
    let dir = scratch("c2");
    // an overflowing state is an input error naming the field, not `null` in the output
    for (edit, field) in [
        (("nu", serde_json::json!([1e154, 0, 0, 0, 0, 0])), "`nu`"),
        (("nu", serde_json::json!([0, 0, 0, 1e160, 0, 0])), "`nu`"),
    ] {
        let p = state(&dir, |v| v[edit.0] = edit.1.clone());
        rejects(&["model", "--state", s(&p)], field);
    }
    // a run that diverges: exit 1, outputs written, and none of them holds NaN, inf or null
    let m = mission(&dir, "unstable.json", |v| {
        v["controller"]["k2"][3] = 500.0.into()
    });
    let out = dir.join("run");
    let (code, _, err) = hauv(&["simulate", "--mission", s(&m), "--out", s(&out)]);
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("diverged") && err.contains("last finite state"),
        "{err}"
    );
    assert!(!err.contains("NaN") && !err.contains("inf"), "{err}");
    for f in std::fs::read_dir(&out).unwrap() {
        let p = f.unwrap().path();
        let text = std::fs::read_to_string(&p).unwrap();
        for bad in ["NaN", "inf", "null"] {
            assert!(!text.contains(bad), "{} contains {bad}", p.display());
        }
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    assert_eq!(run["status"], "failed");
    let missed: Vec<&str> = run["metrics"]["phases_not_reached"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["name"].as_str().unwrap())
        .collect();
    assert_eq!(missed, ["sampling", "resurface"]);
    assert_eq!(run["metrics"]["phases"][0]["complete"], false);
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        html.contains("not reached"),
        "the report says which phases were not reached"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class3_report_escapes_user_text() {
    let dir = scratch("c3");
    let m = mission(&dir, "m.json", |v| {
        v["name"] = "</title><script>alert(1)</script>".into();
        v["phases"][0]["name"] = "<img src=x onerror=alert(2)>".into();
        v["phases"][2]["hold"] = 0.0.into();
    });
    let out = dir.join("run");
    let (code, _, err) = hauv(&["simulate", "--mission", s(&m), "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let html = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(
        !html.contains("<script>") && !html.contains("<img"),
        "unescaped user text"
    );
    assert!(html.contains("&lt;/title&gt;&lt;script&gt;alert(1)&lt;/script&gt;"));
    assert!(html.contains("&lt;img src=x onerror=alert(2)&gt;"));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn spawn(args: &[&str]) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_hauv"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

fn leftovers(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with('.'))
        .collect()
}

#[test]
fn class4_output_directory_is_claimed_once_and_filled_atomically() {
    let dir = scratch("c4");
    let out = dir.join("run");
    // two runs into one new directory: exactly one wins, the other is refused
    let a = spawn(&["simulate", "--out", s(&out)]);
    let b = spawn(&["simulate", "--out", s(&out)]);
    let mut codes = [a, b].map(|c| c.wait_with_output().unwrap().status.code().unwrap());
    codes.sort();
    assert_eq!(codes, [0, 2], "exactly one run claims the directory");
    // two --force runs with different missions: the directory holds one run's files, whole
    let short = mission(&dir, "short.json", |v| v["sim"]["tail"] = 5.0.into());
    let long = mission(&dir, "long.json", |v| v["sim"]["tail"] = 60.0.into());
    let a = spawn(&[
        "simulate",
        "--mission",
        s(&short),
        "--out",
        s(&out),
        "--force",
    ]);
    let b = spawn(&[
        "simulate",
        "--mission",
        s(&long),
        "--out",
        s(&out),
        "--force",
    ]);
    for c in [a, b] {
        assert_eq!(c.wait_with_output().unwrap().status.code(), Some(0));
    }
    let run: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap()).unwrap();
    let tail = run["mission"]["sim"]["tail"].as_f64().unwrap();
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let last_t: f64 = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let simulated = run["metrics"]["simulated"].as_f64().unwrap();
    assert!(
        (simulated - last_t) < 0.6 && (simulated - 1715.0 - tail).abs() < 1.0,
        "run.json (tail {tail}, {simulated} s) and timeseries.csv (last t {last_t}) are one run's"
    );
    assert!(
        leftovers(&dir).is_empty(),
        "temporary files left: {:?}",
        leftovers(&dir)
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class5_unbounded_work_is_refused_with_the_field_and_an_override() {
    let dir = scratch("c5");
    let out = dir.join("run");
    for (edit, field) in [
        (("/phases/0/v_max", serde_json::json!(1e-9)), "`phases[0]`"),
        (
            ("/phases/1/hold", serde_json::json!(1e12)),
            "`phases[1].hold`",
        ),
        (("/sim/dt", serde_json::json!(1e-7)), "`sim.dt`"),
    ] {
        let m = mission(&dir, "m.json", |v| {
            *v.pointer_mut(edit.0).unwrap() = edit.1.clone()
        });
        rejects(&["simulate", "--mission", s(&m), "--out", s(&out)], field);
        assert!(!out.exists(), "a refused run claims nothing");
    }
    // 6 h logged every sample (20 Hz) is 4.3e5 rows
    let m = mission(&dir, "m.json", |v| {
        v["phases"][1]["hold"] = 20000.0.into();
        v["sim"]["log_every"] = 0.05.into();
    });
    rejects(
        &["simulate", "--mission", s(&m), "--out", s(&out)],
        "`sim.log_every`",
    );
    // the limit is explicit and can be raised
    let m = mission(&dir, "m.json", |v| v["phases"][1]["hold"] = 2000.0.into());
    rejects(
        &[
            "simulate",
            "--mission",
            s(&m),
            "--out",
            s(&out),
            "--max-sim-time",
            "3000",
        ],
        "--max-sim-time",
    );
    let m = mission(&dir, "m.json", |v| v["phases"][1]["hold"] = 100.0.into());
    let (code, _, err) = hauv(&[
        "simulate",
        "--mission",
        s(&m),
        "--out",
        s(&out),
        "--max-sim-time",
        "1700",
    ]);
    assert_eq!(code, 0, "{err}");
    // the adaptive integrator's steps count against --max-steps as the run goes
    let m = mission(&dir, "m.json", |v| {
        v["sim"]["integrator"] = "dopri".into();
        v["sim"]["rtol"] = 1e-14.into();
        v["sim"]["atol"] = 1e-300.into();
    });
    let (code, _, err) = hauv(&[
        "simulate",
        "--mission",
        s(&m),
        "--out",
        s(&out),
        "--force",
        "--max-steps",
        "5000",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("adaptive integrator needs more than 5000 steps"),
        "{err}"
    );
    let m = mission(&dir, "m.json", |v| v["sim"]["rtol"] = 1e-20.into());
    rejects(
        &["simulate", "--mission", s(&m), "--out", s(&dir.join("x"))],
        "`sim.rtol`",
    );
    // an endless input file is read only up to the limit
    rejects(
        &["model", "--state", "/dev/zero"],
        "larger than the input limit",
    );
    // checker work
    let d = verify_dir(
        &dir,
        "sum",
        "symbol a : scalar\nclaim x \"t\": sum(i = 1..100000000, a) = a\n",
    );
    rejects(&["verify", "--dir", s(&d)], "more than 10000 terms");
    let d = verify_dir(
        &dir,
        "work",
        "symbol a : scalar\nlet A = sum(i = 1..60, sum(j = 1..60, I(60)))\nclaim x \"t\": A * A = A * A\n",
    );
    rejects(&["verify", "--dir", s(&d)], "work limit");
    let (_, help, _) = hauv(&["--help"]);
    assert!(
        help.contains("Limits:") && help.contains("Exit codes:"),
        "{help}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class6_interrupts_leave_a_complete_marked_result_or_nothing() {
    let dir = scratch("c6");
    let m = mission(&dir, "long.json", |v| {
        v["phases"][1]["hold"] = 40000.0.into()
    });
    for (sig, twice) in [("-INT", false), ("-TERM", false), ("-INT", true)] {
        let out = dir.join(format!("run{sig}{twice}"));
        let c = spawn(&[
            "simulate",
            "--mission",
            s(&m),
            "--out",
            s(&out),
            "--max-sim-time",
            "1e5",
        ]);
        // wait until it has claimed the directory (the run is then integrating)
        for _ in 0..200 {
            if out.exists() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        std::thread::sleep(std::time::Duration::from_millis(300));
        kill(c.id(), sig);
        if twice {
            kill(c.id(), sig);
        }
        let o = c.wait_with_output().unwrap();
        assert_eq!(
            o.status.code(),
            Some(130),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        if twice {
            // quit at once: nothing left, not even the claimed directory
            assert!(!out.exists() || std::fs::read_dir(&out).unwrap().count() == 9);
        } else {
            let run: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(out.join("run.json")).unwrap())
                    .unwrap();
            assert_eq!(run["status"], "interrupted");
            assert_eq!(
                std::fs::read_dir(&out).unwrap().count(),
                9,
                "the complete set"
            );
        }
        assert!(leftovers(&dir).is_empty(), "left: {:?}", leftovers(&dir));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class7_physically_impossible_input_is_rejected_naming_the_field() {
    let dir = scratch("c7");
    for (key, val, field) in [
        ("eps_p", serde_json::json!([0, 5, -3]), "`eps_p[1]`"),
        (
            "eps_p_dot",
            serde_json::json!([100, 0, 0]),
            "`eps_p_dot[0]`",
        ),
        (
            "eps_p_dot",
            serde_json::json!([0, 0.0001, 0]),
            "`eps_p_dot[1]`",
        ),
        ("eps_b_dot", serde_json::json!(-50), "`eps_b_dot`"),
        ("eps_b", serde_json::json!(7), "`eps_b`"),
        ("eta", serde_json::json!([0, 0, -100, 0, 0, 0]), "`eta[2]`"),
    ] {
        let p = state(&dir, |v| v[key] = val.clone());
        rejects(&["model", "--state", s(&p)], field);
    }
    // a hull that cannot be trimmed, or displaces more than it holds
    let (_, out, _) = hauv(&["model", "--state", s(&state(&dir, |_| {}))]);
    let params: serde_json::Value = serde_json::from_str(&out).unwrap();
    for (key, val, needle) in [
        ("volume", serde_json::json!(10.0), "bounding cylinder"),
        (
            "m_s",
            serde_json::json!(1e308),
            "no neutral trim is reachable",
        ),
        (
            "m_s",
            serde_json::json!(25.0),
            "no neutral trim is reachable",
        ),
    ] {
        let mut p = params["params"].clone();
        p[key] = val;
        let f = dir.join("p.json");
        std::fs::write(&f, p.to_string()).unwrap();
        let st = state(&dir, |_| {});
        rejects(&["model", "--state", s(&st), "--params", s(&f)], needle);
    }
    let out = dir.join("run");
    for (ptr, val, field) in [
        ("/start/2", serde_json::json!(-50), "`start[2]`"),
        ("/phases/0/to/2", serde_json::json!(-5), "`phases[0].to[2]`"),
        (
            "/phases/0/to/0",
            serde_json::json!(1e300),
            "`phases[0].to[0]`",
        ),
        (
            "/phases/0/v_max",
            serde_json::json!(1e6),
            "`phases[0].v_max`",
        ),
        ("/current/f_w/0", serde_json::json!(1e9), "`current.f_w`"),
        (
            "/controller/fuzzy/xi",
            serde_json::json!(vec![0.0; 1000]),
            "`controller.fuzzy.xi`",
        ),
    ] {
        let m = mission(&dir, "m.json", |v| {
            *v.pointer_mut(ptr).unwrap() = val.clone()
        });
        rejects(&["simulate", "--mission", s(&m), "--out", s(&out)], field);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class8_unevaluable_derivations_are_rejected_with_the_place() {
    let dir = scratch("c8");
    for (name, text, needle) in [
        (
            "i",
            "symbol a : scalar\nclaim x \"t\": I(-3) = I(-3)\n",
            "x.hauv:2:14",
        ),
        (
            "z",
            "symbol a : scalar\nclaim x \"t\": zeros(-1, 3) = zeros(0, 3)\n",
            "x.hauv:2:14",
        ),
        (
            "b",
            "symbol a : vec3 in ball(-1)\nclaim x \"t\": a = a\n",
            "x.hauv:1:20: ball(r) needs a radius r > 0",
        ),
        (
            "n",
            "symbol a : scalar in [0, 1e999]\nclaim x \"t\": a = a\n",
            "x.hauv:1:26: syntax error: number `1e999`",
        ),
        (
            "c",
            "symbol a : scalar\n",
            "x.hauv:1:1: the file has no `claim`",
        ),
    ] {
        let d = verify_dir(&dir, name, text);
        rejects(&["verify", "--dir", s(&d)], needle);
    }
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    rejects(&["verify", "--dir", s(&empty)], "no `*.hauv` file");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn class9_messages_and_exit_codes() {
    let dir = scratch("c9");
    // the same message for a short and a long array
    let short = state(&dir, |v| v["eta"] = serde_json::json!([0, 0, 1, 0, 0]));
    rejects(
        &["model", "--state", s(&short)],
        "invalid length 5, expected an array of length 6",
    );
    let long = state(&dir, |v| {
        v["eta"] = serde_json::json!([0, 0, 1, 0, 0, 0, 0])
    });
    rejects(
        &["model", "--state", s(&long)],
        "invalid length 7, expected an array of length 6",
    );
    // a byte-order mark is accepted; an empty file is reported at 1:1
    let st = state(&dir, |_| {});
    let bom = dir.join("bom.json");
    let mut bytes = vec![0xEF, 0xBB, 0xBF];
    bytes.extend(std::fs::read(&st).unwrap());
    std::fs::write(&bom, bytes).unwrap();
    let (code, _, err) = hauv(&["model", "--state", s(&bom)]);
    assert_eq!(code, 0, "{err}");
    let empty = dir.join("empty.json");
    std::fs::write(&empty, "").unwrap();
    rejects(
        &["model", "--state", s(&empty)],
        "empty.json:1:1: field `.`: the file is empty",
    );
    // an unwritable output is exit 3, distinct from a failed run (1) and bad input (2)
    let ro = dir.join("ro");
    std::fs::create_dir_all(&ro).unwrap();
    std::fs::write(ro.join("file"), "").unwrap();
    let blocked = ro.join("file").join("out");
    let (code, _, err) = hauv(&["simulate", "--out", s(&blocked)]);
    assert_eq!(code, 3, "{err}");
    let (code, _, err) = hauv(&[
        "verify",
        "--only",
        "S",
        "--samples",
        "10",
        "--json",
        s(&blocked),
    ]);
    assert_eq!(code, 3, "{err}");
    let j = dir.join("v.out");
    rejects(
        &["verify", "--only", "S", "--json", s(&j), "--report", s(&j)],
        "would overwrite each other",
    );
    // shortest round-trip floats in the CSV: no 174-digit decimals
    let out = dir.join("run");
    let (code, _, err) = hauv(&["simulate", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    let csv = std::fs::read_to_string(out.join("timeseries.csv")).unwrap();
    let longest = csv.split([',', '\n']).map(str::len).max().unwrap();
    assert!(longest <= 24, "a CSV field of {longest} characters");
    for line in csv.lines().skip(1).take(50) {
        for x in line.split(',') {
            let v: f64 = x.parse().unwrap();
            assert_eq!(hauv_report_fmt(v), x, "round trip");
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The CSV's float text must read back as the same number and print the same way again.
fn hauv_report_fmt(v: f64) -> String {
    let mut b = ryu::Buffer::new();
    b.format_finite(v + 0.0).to_string()
}
