//! `hauv campaign` end to end: determinism across thread counts and shards, merge, corrupt
//! lines, resume after a crash, bad specs, and the report's files.

mod common;
use common::hauv;

use std::path::{Path, PathBuf};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hauv-camp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The lines of runs.jsonl sorted by run index (the order in the file is completion order).
fn sorted_runs(dir: &Path) -> Vec<String> {
    let text = std::fs::read_to_string(dir.join("runs.jsonl")).unwrap();
    let mut lines: Vec<(u64, String)> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (v["index"].as_u64().unwrap(), l.to_string())
        })
        .collect();
    lines.sort();
    lines.dedup_by_key(|x| x.0);
    lines.into_iter().map(|x| x.1).collect()
}

const RUNS: &str = "6";

#[test]
fn same_results_for_any_thread_count_and_sharding_and_merge_equals_unsharded() {
    let dir = scratch("det");
    let (one, two) = (dir.join("t1"), dir.join("t2"));
    let (code, out, err) = hauv(&[
        "campaign",
        "--runs",
        RUNS,
        "--seed",
        "11",
        "--threads",
        "1",
        "--out",
        s(&one),
        "--no-drift",
    ]);
    assert_eq!(code, 0, "{err}");
    // the headline counts every run
    assert!(
        out.contains(" of 6 runs: ultimate sup‖z‖ inside φ/ϱ as printed"),
        "{out}"
    );
    let (code, _, err) = hauv(&[
        "campaign",
        "--runs",
        RUNS,
        "--seed",
        "11",
        "--threads",
        "2",
        "--out",
        s(&two),
        "--no-drift",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        sorted_runs(&one),
        sorted_runs(&two),
        "per-run results depend on the thread count"
    );
    assert_eq!(
        std::fs::read_to_string(one.join("campaign.json")).unwrap(),
        std::fs::read_to_string(two.join("campaign.json")).unwrap()
    );
    // two shards as separate processes, merged
    let (a, b) = (dir.join("s0"), dir.join("s1"));
    for (k, d) in [("0/2", &a), ("1/2", &b)] {
        let (code, _, err) = hauv(&[
            "campaign",
            "--runs",
            RUNS,
            "--seed",
            "11",
            "--shard",
            k,
            "--out",
            s(d),
            "--no-drift",
        ]);
        assert_eq!(code, 0, "{err}");
    }
    assert_eq!(sorted_runs(&a).len(), 3);
    let merged = dir.join("merged");
    let (code, _, err) = hauv(&["campaign", "merge", s(&a), s(&b), "--out", s(&merged)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        sorted_runs(&merged),
        sorted_runs(&one),
        "merge of shards ≠ unsharded"
    );
    assert_eq!(
        std::fs::read_to_string(merged.join("campaign.json")).unwrap(),
        std::fs::read_to_string(one.join("campaign.json")).unwrap()
    );
    for f in [
        "campaign.json",
        "tightness.svg",
        "bound_vs_empirical.svg",
        "omega.svg",
        "drift.svg",
        "report.html",
    ] {
        assert!(
            one.join(f)
                .metadata()
                .map(|m| m.len() > 100)
                .unwrap_or(false),
            "{f}"
        );
    }
    let html = std::fs::read_to_string(one.join("report.html")).unwrap();
    for q in [
        "What is measured",
        "Is the ultimate bound consistent with φ/ϱ?",
        "The radii side by side",
        "The β̃ caveat.",
        "How much the window matters",
        "Which DOF's ω dominates φ?",
        "Do Eq. 15 and Eq. 16 hold along the trajectories, and with which law?",
        "Does β drift?",
    ] {
        assert!(html.contains(q), "{q}");
    }
    let j = std::fs::read_to_string(one.join("campaign.json")).unwrap();
    let summary: serde_json::Value = serde_json::from_str(&j).unwrap();
    // no statistic came out as JSON's null (what serde writes for NaN and ±∞)
    fn no_null(v: &serde_json::Value, at: &str) {
        match v {
            serde_json::Value::Null => panic!("{at} is null"),
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .for_each(|(i, x)| no_null(x, &format!("{at}[{i}]"))),
            serde_json::Value::Object(m) => {
                m.iter().for_each(|(k, x)| no_null(x, &format!("{at}.{k}")))
            }
            _ => {}
        }
    }
    no_null(&summary, "campaign.json");
    // the five radii, loosest first, and the three windows of the sensitivity row
    let names: Vec<&str> = summary["radii"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r[0].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["printed", "cauchy_schwarz", "block", "region", "level"]
    );
    let after: Vec<f64> = summary["windows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["after"].as_f64().unwrap())
        .collect();
    assert_eq!(after, [1.0, 3.0, 10.0]);
    assert_eq!(
        summary["lp_above_ls"],
        serde_json::json!([]),
        "the LP's ω* must not exceed least squares"
    );
    // a corrupt line is reported with its number, and the rest still merges
    let text = std::fs::read_to_string(a.join("runs.jsonl")).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let cut = &lines[1][..lines[1].len() / 2];
    lines[1] = cut;
    std::fs::write(a.join("runs.jsonl"), lines.join("\n") + "\n").unwrap();
    let m2 = dir.join("merged2");
    // the run of that line is missing: an incomplete merge exits 2, writing nothing
    let (code, _, err) = hauv(&["campaign", "merge", s(&a), s(&b), "--out", s(&m2)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("runs.jsonl: line 2:"), "{err}");
    assert!(err.contains("1 of 6 runs missing"), "{err}");
    assert!(!m2.exists(), "an incomplete merge leaves no output");
    let (code, _, err) = hauv(&[
        "campaign",
        "merge",
        s(&a),
        s(&b),
        "--out",
        s(&m2),
        "--allow-incomplete",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(sorted_runs(&m2).len(), 5, "the other runs still merge");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(m2.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(
        j["missing"].as_array().unwrap().len(),
        1,
        "{}",
        j["missing"]
    );
    assert_eq!(j["unreadable_lines"], 1);
    let missing = j["missing"][0].as_u64().unwrap();
    let html = std::fs::read_to_string(m2.join("report.html")).unwrap();
    assert!(
        html.contains("Runs without measurements"),
        "the report names them"
    );
    assert!(html.contains(&format!("Missing (no result in runs.jsonl: an unfinished, interrupted or incompletely merged campaign): 1 — run {missing}.")));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn resume_after_a_crash_gives_the_same_result() {
    let dir = scratch("resume");
    let full = dir.join("full");
    let (code, _, err) = hauv(&[
        "campaign",
        "--runs",
        RUNS,
        "--seed",
        "5",
        "--threads",
        "1",
        "--out",
        s(&full),
        "--no-drift",
    ]);
    assert_eq!(code, 0, "{err}");
    let part = dir.join("part");
    let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_hauv"))
        .args([
            "campaign",
            "--runs",
            RUNS,
            "--seed",
            "5",
            "--threads",
            "1",
            "--out",
            s(&part),
            "--no-drift",
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // kill it (SIGKILL: no clean-up) once it has finished a run or two
    for _ in 0..400 {
        std::thread::sleep(std::time::Duration::from_millis(10));
        let n = std::fs::read_to_string(part.join("runs.jsonl"))
            .map(|t| t.lines().count())
            .unwrap_or(0);
        if n >= 2 {
            break;
        }
    }
    c.kill().unwrap();
    c.wait().unwrap();
    let before = sorted_runs(&part).len();
    assert!(
        before < 6,
        "the kill came too late to test anything ({before} runs)"
    );
    let (code, _, err) = hauv(&[
        "campaign",
        "--runs",
        RUNS,
        "--seed",
        "5",
        "--threads",
        "2",
        "--out",
        s(&part),
        "--no-drift",
        "--resume",
    ]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(sorted_runs(&part), sorted_runs(&full));
    // resuming with another seed is refused
    let (code, _, err) = hauv(&[
        "campaign",
        "--runs",
        RUNS,
        "--seed",
        "6",
        "--out",
        s(&part),
        "--resume",
    ]);
    assert_eq!(code, 2, "{err}");
    // and an existing --out without --resume too
    let (code, _, err) = hauv(&["campaign", "--runs", RUNS, "--out", s(&full)]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--resume"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_specs_name_the_field() {
    let dir = scratch("spec");
    let base = serde_json::to_value(hauv_campaign_spec()).unwrap();
    for (ptr, val, field) in [
        ("/runs", serde_json::json!(0), "`runs`"),
        ("/mass_scale/min", serde_json::json!(2.0), "`mass_scale`"),
        (
            "/linear_damping_scale/min",
            serde_json::json!(-1.0),
            "`linear_damping_scale`",
        ),
        (
            "/current_direction/max",
            serde_json::json!("NaN"),
            "current_direction.max",
        ),
    ] {
        let mut v = base.clone();
        *v.pointer_mut(ptr).unwrap() = val;
        let p = dir.join("spec.json");
        std::fs::write(&p, v.to_string()).unwrap();
        let (code, out, err) = hauv(&["campaign", "--spec", s(&p), "--out", s(&dir.join("o"))]);
        assert_eq!(code, 2, "{err}");
        assert!(out.is_empty() && err.contains(field), "{field}: {err}");
        assert!(!dir.join("o").exists());
    }
    let (code, _, err) = hauv(&["campaign", "--runs", "0", "--out", s(&dir.join("o"))]);
    assert_eq!(code, 2, "{err}");
    let (code, _, err) = hauv(&["campaign", "--shard", "3/2", "--out", s(&dir.join("o"))]);
    assert_eq!(code, 2, "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A valid spec file (the built-in ranges, short reasons).
fn hauv_campaign_spec() -> serde_json::Value {
    serde_json::json!({
        "runs": 4, "seed": 1, "allocation_fraction": 0.2,
        "current_force": {"min": 0.0, "max": 6.0, "why": "w"},
        "current_direction": {"min": -3.0, "max": 3.0, "why": "w"},
        "start_offset": {"min": -2.0, "max": 2.0, "why": "w"},
        "station_offset": {"min": -20.0, "max": 20.0, "why": "w"},
        "depth_offset": {"min": -3.0, "max": 3.0, "why": "w"},
        "mass_scale": {"min": 0.95, "max": 1.05, "why": "w"},
        "inertia_scale": {"min": 0.8, "max": 1.2, "why": "w"},
        "added_mass_scale": {"min": 0.7, "max": 1.3, "why": "w"},
        "linear_damping_scale": {"min": 0.6, "max": 1.4, "why": "w"},
        "quadratic_damping_scale": {"min": 0.7, "max": 1.3, "why": "w"},
        "cog_offset": {"min": -0.003, "max": 0.003, "why": "w"},
        "drift_duration": 7200.0
    })
}

/// The shipped Slurm script, run as two array tasks would run it (the environment Slurm
/// sets), then merged: the same campaign as one process.
#[test]
fn the_slurm_array_script_shards_and_merges() {
    let dir = scratch("slurm");
    let script = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../slurm/campaign.sbatch");
    for k in ["0", "1"] {
        let st = std::process::Command::new("bash")
            .arg(&script)
            .current_dir(&dir)
            .env("SLURM_ARRAY_TASK_ID", k)
            .env("SLURM_ARRAY_TASK_COUNT", "2")
            .env("RUNS", "4")
            .env("SEED", "9")
            .env("HAUV", env!("CARGO_BIN_EXE_hauv"))
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
    }
    let shards = dir.join("campaign-shards");
    let merged = dir.join("merged");
    let (code, _, err) = hauv(&[
        "campaign",
        "merge",
        s(&shards.join("shard-0")),
        s(&shards.join("shard-1")),
        "--out",
        s(&merged),
    ]);
    assert_eq!(code, 0, "{err}");
    let whole = dir.join("whole");
    let (code, _, err) = hauv(&["campaign", "--runs", "4", "--seed", "9", "--out", s(&whole)]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(sorted_runs(&merged), sorted_runs(&whole));
    std::fs::remove_dir_all(&dir).unwrap();
}
