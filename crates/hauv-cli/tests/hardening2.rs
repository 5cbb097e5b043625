//! Hardening, second round: one test per class of the hostile cases that were not handled —
//! outputs that would destroy what they replace or read, campaigns that lose runs, signals
//! that were late or ended in exit 0, exit codes, absurd but finite values.

mod common;
use common::{hauv, kill};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("hauv-hard2-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Exit `code`, a message naming every needle, never a panic.
fn exits(args: &[&str], code: i32, needles: &[&str]) -> String {
    let (c, _, err) = hauv(args);
    assert_eq!(c, code, "{args:?}: exit {c}, stderr: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` not in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    err
}

fn json_edit(text: &str, dir: &Path, name: &str, f: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
    f(&mut v);
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_string(&v).unwrap()).unwrap();
    p
}

fn spec(dir: &Path, name: &str, f: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let v = serde_json::to_string(&hauv_campaign::CampaignSpec::default()).unwrap();
    json_edit(&v, dir, name, f)
}

fn file_type(p: &Path) -> std::fs::FileType {
    std::fs::symlink_metadata(p).unwrap().file_type()
}

/// Class 1: an output path that is not a regular file is written through (a symbolic link, a
/// FIFO) or refused (a directory), never replaced by a rename.
#[test]
fn outputs_write_through_links_and_fifos_and_refuse_directories() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch("c1");
    // a symbolic link: the file it names gets the trim, the link stays a link
    let target = dir.join("trim-latest.json");
    std::fs::write(&target, "old").unwrap();
    let link = dir.join("link.json");
    std::os::unix::fs::symlink(&target, &link).unwrap();
    let (code, _, err) = hauv(&["trim", "--json", s(&link)]);
    assert_eq!(code, 0, "{err}");
    assert!(file_type(&link).is_symlink(), "the link was replaced");
    let t: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&target).unwrap()).unwrap();
    assert!(t.get("limits").is_some() || t.is_object(), "{t}");
    // a dangling link creates the file it names
    let dangling = dir.join("dangling.json");
    std::os::unix::fs::symlink(dir.join("made.json"), &dangling).unwrap();
    let (code, _, err) = hauv(&["trim", "--json", s(&dangling)]);
    assert_eq!(code, 0, "{err}");
    assert!(file_type(&dangling).is_symlink() && dir.join("made.json").is_file());
    // a FIFO: written through to its reader, and still a FIFO afterwards
    let fifo = dir.join("pipe");
    assert!(
        Command::new("mkfifo")
            .arg(&fifo)
            .status()
            .unwrap()
            .success()
    );
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (code, _, err) = hauv(&["trim", "--json", s(&fifo)]);
    assert_eq!(code, 0, "{err}");
    let got = reader.join().unwrap();
    assert!(got.trim_start().starts_with('{'), "{got}");
    assert!(file_type(&fifo).is_fifo(), "the FIFO was replaced");
    // a directory is refused (exit 3) and left alone
    let d = dir.join("adir");
    std::fs::create_dir(&d).unwrap();
    exits(&["trim", "--json", s(&d)], 3, &["is a directory"]);
    assert!(d.is_dir());
    // /dev/null is a character device: written through, still a device
    let (code, _, err) = hauv(&["trim", "--json", "/dev/null"]);
    assert_eq!(code, 0, "{err}");
    assert!(file_type(Path::new("/dev/null")).is_char_device());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 2: an output naming an input (by any spelling, or through a hard link) is refused
/// with exit 2 naming both flags, and the input is untouched.
#[test]
fn an_output_equal_to_an_input_is_refused() {
    let dir = scratch("c2");
    let p = dir.join("p.json");
    std::fs::write(
        &p,
        serde_json::to_string(&hauv_model::VehicleParams::folaga()).unwrap(),
    )
    .unwrap();
    let before = std::fs::read(&p).unwrap();
    std::fs::create_dir(dir.join("d")).unwrap();
    let dotdot = dir.join("d/../p.json");
    let hard = dir.join("hard.json");
    std::fs::hard_link(&p, &hard).unwrap();
    for out in [&p, &dotdot, &hard] {
        exits(
            &["trim", "--params", s(&p), "--json", s(out)],
            2,
            &["--json", "--params"],
        );
        exits(
            &["linearize", "--params", s(&p), "--json", s(out)],
            2,
            &["--json", "--params"],
        );
    }
    assert_eq!(std::fs::read(&p).unwrap(), before, "the input was written");
    // verify: an output naming a transcription file, or two outputs one file
    let v = dir.join("v");
    std::fs::create_dir(&v).unwrap();
    let t = v.join("t.hauv");
    let claim = "symbol x : vec3 in [-2, 2]\nclaim c \"x\": x + x = 2 * x\n";
    std::fs::write(&t, claim).unwrap();
    exits(
        &["verify", "--dir", s(&v), "--json", s(&t)],
        2,
        &["--json", "--dir"],
    );
    assert_eq!(std::fs::read_to_string(&t).unwrap(), claim);
    let r = dir.join("r.out");
    exits(
        &[
            "verify",
            "--only",
            "S",
            "--json",
            s(&r),
            "--html",
            s(&dir.join("d/../r.out")),
        ],
        2,
        &["--json", "--html"],
    );
    // simulate --force over a directory that holds the mission it reads
    let out = dir.join("run");
    std::fs::create_dir(&out).unwrap();
    let m = out.join("m.json");
    std::fs::write(&m, include_str!("../../hauv-sim/missions/sampling.json")).unwrap();
    exits(
        &["simulate", "--mission", s(&m), "--out", s(&out), "--force"],
        2,
        &["--out", "--mission"],
    );
    assert!(m.is_file(), "the mission was deleted");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 3 (and 10): a resume past 150 bad lines reads every run after them, rewrites the
/// file with one good line per run, and a second resume redoes nothing; lines of another
/// shard or beyond the campaign are unreadable, never taken as runs.
#[test]
fn resume_reads_every_run_past_many_bad_lines_and_compacts() {
    let dir = scratch("c3");
    let out = dir.join("c");
    let args = ["campaign", "--runs", "3", "--no-drift", "--seed", "5"];
    let mut a: Vec<&str> = args.to_vec();
    a.extend(["--out", s(&out)]);
    let (code, _, err) = hauv(&a);
    assert_eq!(code, 0, "{err}");
    let runs = out.join("runs.jsonl");
    let good = std::fs::read_to_string(&runs).unwrap();
    let lines: Vec<&str> = good.lines().collect();
    assert_eq!(lines.len(), 3);
    // 150 bad lines between the first run and the other two, and a run of another campaign
    let mut v: serde_json::Value = serde_json::from_str(lines[0]).unwrap();
    v["index"] = 99.into();
    let mut spoiled = format!("{}\n", lines[0]);
    spoiled += &(serde_json::to_string(&v).unwrap() + "\n");
    spoiled += &"not json\n".repeat(150);
    spoiled += &lines[1..].join("\n");
    spoiled += "\n";
    std::fs::write(&runs, &spoiled).unwrap();
    a.push("--resume");
    let (code, out_text, err) = hauv(&a);
    assert_eq!(code, 0, "{err}");
    assert!(out_text.starts_with("3 of 3 runs:"), "{out_text}");
    assert!(err.contains("run 99 is outside the campaign"), "{err}");
    assert!(
        err.contains("rewritten with the 3 good line(s) (151 unreadable"),
        "{err}"
    );
    // each bad line is reported once, by its number in the file as it was
    assert_eq!(err.matches("runs.jsonl: line 3:").count(), 1, "{err}");
    assert_eq!(err.matches("runs.jsonl: line 2:").count(), 1, "{err}");
    let sorted = |t: &str| {
        let mut v: Vec<String> = t.lines().map(String::from).collect();
        v.sort();
        v
    };
    let after = std::fs::read_to_string(&runs).unwrap();
    assert_eq!(
        sorted(&after),
        sorted(&good),
        "one line per run, the same runs"
    );
    // a second resume finds nothing to redo or report
    let (code, _, err) = hauv(&a);
    assert_eq!(code, 0, "{err}");
    assert!(!err.contains("warning"), "{err}");
    assert_eq!(std::fs::read_to_string(&runs).unwrap(), after);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 3 (merge) and 8: a missing shard, mixed shardings, one directory twice and a
/// missing input are each exit 2, and nothing is written.
#[test]
fn merge_refuses_incomplete_or_inconsistent_shards() {
    let dir = scratch("c3m");
    let shard = |k: &str, n: &str| {
        let d = dir.join(format!("s{k}of{n}"));
        let (code, _, err) = hauv(&[
            "campaign",
            "--runs",
            "4",
            "--no-drift",
            "--shard",
            &format!("{k}/{n}"),
            "--out",
            s(&d),
        ]);
        assert_eq!(code, 0, "{err}");
        d
    };
    let (a, b) = (shard("0", "2"), shard("1", "2"));
    let c = shard("0", "4");
    let out = dir.join("m");
    let m = |dirs: &[&Path]| {
        let mut v = vec!["campaign", "merge"];
        v.extend(dirs.iter().map(|d| s(d)));
        v.extend(["--out", s(&out)]);
        v.into_iter().map(String::from).collect::<Vec<_>>()
    };
    let run = |args: Vec<String>, needles: &[&str]| {
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        exits(&a, 2, needles);
        assert!(!out.exists(), "nothing is written");
    };
    run(m(&[&a]), &["2 of 4 runs missing", "shards not given: 1/2"]);
    run(m(&[&a, &c]), &["the shards of one campaign share N"]);
    run(m(&[&a, &a]), &["are the same directory"]);
    run(
        m(&[&a, &dir.join("s1of2/../s0of2")]),
        &["are the same directory"],
    );
    run(
        m(&[&a, &dir.join("nowhere")]),
        &["not a campaign directory"],
    );
    std::fs::remove_file(b.join("runs.jsonl")).unwrap();
    run(m(&[&a, &b]), &["runs.jsonl"]);
    // the complete merge works
    std::fs::remove_dir_all(&b).unwrap();
    let b = shard("1", "2");
    let (code, _, err) = hauv(&m(&[&a, &b]).iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{err}");
    let j: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("campaign.json")).unwrap()).unwrap();
    assert_eq!(
        (j["runs"].as_u64(), j["missing"].as_array().map(Vec::len)),
        (Some(4), Some(0))
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 4: a drift.json of absurd numbers is refused at once (it once made the figure's
/// axis loop forever), naming the field.
#[test]
fn merge_refuses_an_absurd_drift_file_at_once() {
    let dir = scratch("c4");
    let a = dir.join("a");
    let (code, _, err) = hauv(&["campaign", "--runs", "2", "--no-drift", "--out", s(&a)]);
    assert_eq!(code, 0, "{err}");
    std::fs::write(
        a.join("drift.json"),
        r#"[{"law": "paper", "beta_norm": [[0.0, 0.0], [1.0, 1.7e308]], "max_position_error": 0.1}]"#,
    )
    .unwrap();
    let t = Instant::now();
    exits(
        &["campaign", "merge", s(&a), "--out", s(&dir.join("m"))],
        2,
        &["drift.json", "[0].beta_norm[1]"],
    );
    assert!(t.elapsed() < Duration::from_secs(20), "{:?}", t.elapsed());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 5: verify stops within a sample of a signal, and a run whose total work exceeds its
/// budget is refused (exit 2), however heavy its claims.
#[test]
fn verify_stops_per_sample_and_bounds_a_runs_total_work() {
    let dir = scratch("c5");
    // each sample of this claim costs a third of the per-evaluation budget of 10⁷ operations
    let heavy = "symbol a : scalar in [1, 2]\nclaim h \"heavy\": sum(i = 1..10000, sum(j = 1..300, a)) = 3000000 * a\n";
    let d = dir.join("v");
    std::fs::create_dir(&d).unwrap();
    std::fs::write(d.join("h.hauv"), heavy).unwrap();
    let child = Command::new(env!("CARGO_BIN_EXE_hauv"))
        .args(["verify", "--dir", s(&d), "--samples", "100000"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1500));
    let t = Instant::now();
    kill(child.id(), "-INT");
    let out = child.wait_with_output().unwrap();
    // a sample takes ~0.02 s; 5 s is room for a loaded machine, the old delay was 29–48 s
    assert!(t.elapsed() < Duration::from_secs(5), "{:?}", t.elapsed());
    assert_eq!(out.status.code(), Some(130));
    let t = Instant::now();
    exits(
        &[
            "verify",
            "--dir",
            s(&d),
            "--samples",
            "100000",
            "--max-total-work",
            "1000000",
        ],
        2,
        &["total work limit of 1000000", "--max-total-work"],
    );
    assert!(t.elapsed() < Duration::from_secs(20), "{:?}", t.elapsed());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 6: a signal during simulate's comparison runs, or during the campaign's drift runs,
/// ends in exit 130, not 0.
#[test]
fn a_signal_during_comparison_or_drift_runs_exits_130() {
    let dir = scratch("c6");
    // the campaign's drift runs start when its one run is in runs.jsonl (a complete line): the
    // signal is sent 100 ms after that, well inside the drift runs (≈ 1 s in this build), not
    // after a fixed delay, which a faster simulation outran (it finished first and exited 0)
    let camp_runs = dir.join("camp/runs.jsonl");
    let run_logged = move || std::fs::read_to_string(&camp_runs).is_ok_and(|t| t.ends_with('\n'));
    let started = || true;
    // the command, the delay after it is ready, and when it is ready
    type Case<'a> = (Vec<String>, u64, &'a dyn Fn() -> bool);
    let cases: [Case; 2] = [
        (
            vec![
                "simulate".to_string(),
                "--out".into(),
                s(&dir.join("run")).into(),
            ],
            600u64,
            &started,
        ),
        (
            vec![
                "campaign".to_string(),
                "--runs".into(),
                "1".into(),
                "--out".into(),
                s(&dir.join("camp")).into(),
            ],
            100,
            &run_logged,
        ),
    ];
    for (args, wait_ms, ready) in cases {
        let child = Command::new(env!("CARGO_BIN_EXE_hauv"))
            .args(&args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let t = Instant::now();
        while !ready() {
            assert!(
                t.elapsed() < Duration::from_secs(120),
                "{args:?}: never ready"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        std::thread::sleep(Duration::from_millis(wait_ms));
        kill(child.id(), "-INT");
        let out = child.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(130), "{args:?}: {err}");
    }
    // the run's own status is marked where the comparison was cut short
    let run = dir.join("run/run.json");
    if run.exists() {
        let j = std::fs::read_to_string(&run).unwrap();
        assert!(
            j.contains("interrupted"),
            "an interrupted simulate marks what was cut short"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 7: a spec whose ranges draw missions `simulate` would refuse is itself refused,
/// naming the spec's field.
#[test]
fn a_spec_that_draws_invalid_missions_is_refused() {
    let dir = scratch("c7");
    for (field, v) in [
        (
            "cog_offset",
            serde_json::json!({"min": -0.1, "max": 0.1, "why": "x"}),
        ),
        (
            "station_offset",
            serde_json::json!({"min": 0.0, "max": 1e8, "why": "x"}),
        ),
        (
            "start_offset",
            serde_json::json!({"min": 0.0, "max": 1e300, "why": "x"}),
        ),
        (
            "k2_scale",
            serde_json::json!({"min": 5e-324, "max": 1.0, "why": "x"}),
        ),
        (
            "mass_scale",
            serde_json::json!({"min": 1.0, "max": 1e300, "why": "x"}),
        ),
    ] {
        let p = spec(&dir, &format!("{field}.json"), |s| s[field] = v.clone());
        exits(
            &["campaign", "--spec", s(&p), "--out", s(&dir.join("c"))],
            2,
            &[&format!("field `{field}`")],
        );
        assert!(!dir.join("c").exists());
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 8: exit codes as docs/exit-codes.md says — an --out that is a file is 3 (and the campaign
/// does not suggest --resume for it); SLURM_ARRAY_TASK_ID without the count is bad input.
#[test]
fn exit_codes_for_outputs_that_are_files_and_half_slurm_environments() {
    let dir = scratch("c8");
    let f = dir.join("file");
    std::fs::write(&f, "").unwrap();
    exits(&["simulate", "--out", s(&f)], 3, &["not a directory"]);
    let err = exits(&["campaign", "--out", s(&f)], 3, &["not a directory"]);
    assert!(!err.contains("--resume"), "{err}");
    let out = Command::new(env!("CARGO_BIN_EXE_hauv"))
        .args(["campaign", "--runs", "2", "--out", s(&dir.join("c"))])
        .env("SLURM_ARRAY_TASK_ID", "3")
        .env_remove("SLURM_ARRAY_TASK_COUNT")
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("SLURM_ARRAY_TASK_COUNT"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 9 (a part): a runs.jsonl that is not a regular file (a link to /dev/full, which
/// reads as endless zeros) is refused at once instead of being read for ever.
#[test]
fn a_runs_file_that_is_a_device_is_refused_at_once() {
    let dir = scratch("c9");
    let out = dir.join("c");
    let (code, _, err) = hauv(&["campaign", "--runs", "1", "--no-drift", "--out", s(&out)]);
    assert_eq!(code, 0, "{err}");
    std::fs::remove_file(out.join("runs.jsonl")).unwrap();
    std::os::unix::fs::symlink("/dev/full", out.join("runs.jsonl")).unwrap();
    let t = Instant::now();
    exits(
        &[
            "campaign",
            "--runs",
            "1",
            "--no-drift",
            "--out",
            s(&out),
            "--resume",
        ],
        2,
        &["not a regular file"],
    );
    assert!(t.elapsed() < Duration::from_secs(20), "{:?}", t.elapsed());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 9: the first append that fails stops the campaign. The disk is "full" through the
/// child's file-size limit (RLIMIT_FSIZE, 8 kB, with SIGXFSZ ignored so that a write past it
/// fails with EFBIG instead of killing the process): spec.json fits, runs.jsonl takes a few
/// runs' lines (≈ 1.5 kB each) and then refuses. Of 60 runs, only those in flight when the
/// first append failed may still finish; the campaign then exits 3 without flying the rest.
#[test]
fn the_first_failed_append_stops_the_campaign() {
    use std::os::unix::process::CommandExt;
    let dir = scratch("c9full");
    let out = dir.join("c");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_hauv"));
    cmd.args([
        "campaign",
        "--runs",
        "60",
        "--no-drift",
        "--threads",
        "2",
        "--out",
        s(&out),
    ])
    .stdout(Stdio::null())
    .stderr(Stdio::piped());
    // SAFETY: async-signal-safe calls only, between fork and exec
    unsafe {
        cmd.pre_exec(|| {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let lim = libc::rlimit {
                rlim_cur: 8192,
                rlim_max: 8192,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
    let t = Instant::now();
    let o = cmd.output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("stopped at the first run it could not record"),
        "{err}"
    );
    let recorded = std::fs::read_to_string(out.join("runs.jsonl"))
        .unwrap()
        .lines()
        .count();
    // ≈ 1 kB a line under an 8 kB limit: a handful, never the 60
    assert!((1..=16).contains(&recorded), "{recorded} runs recorded");
    // runs finished = those recorded, the one whose append failed, and at most one more in
    // flight on the other thread (before the fix all 60 were flown)
    let flown: usize = err
        .split("after ")
        .nth(1)
        .and_then(|t| t.split(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no count in: {err}"));
    assert!(err.contains("of the 60 runs to do"), "{err}");
    assert!(
        flown <= recorded + 2,
        "{flown} runs flown, {recorded} recorded: {err}"
    );
    eprintln!(
        "stopped after {:?}: {flown} runs flown, {recorded} recorded",
        t.elapsed()
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Class 13: absurd but finite parameters and allocation settings are refused naming the
/// field; a run whose allocation falls back on most samples says so and exits 1.
#[test]
fn absurd_finite_values_are_refused_and_fallbacks_are_reported() {
    let dir = scratch("c13");
    let params = serde_json::to_string(&hauv_model::VehicleParams::folaga()).unwrap();
    let p = json_edit(&params, &dir, "p.json", |v| v["diameter"] = 1e300.into());
    exits(&["trim", "--params", s(&p)], 2, &["diameter"]);
    let p = json_edit(&params, &dir, "j.json", |v| {
        v["jets"][0]["thrust_max"] = 1e308.into()
    });
    exits(&["trim", "--params", s(&p)], 2, &["jets[0].thrust_max"]);
    let real = include_str!("../../hauv-sim/missions/sampling-real.json");
    for (field, val) in [
        ("weights", serde_json::json!([1e308, 0, 0, 0, 0, 0])),
        ("horizon", serde_json::json!(1e308)),
        ("thrust_penalty", serde_json::json!(1e308)),
    ] {
        let m = json_edit(real, &dir, "m.json", |v| {
            v["allocation"][field] = val.clone()
        });
        exits(
            &["simulate", "--mission", s(&m), "--out", s(&dir.join("r"))],
            2,
            &[&format!("allocation.{field}")],
        );
    }
    // one clarabel iteration, and jets that slew 0.01 N/s (their slew bound active at every
    // sample, so that none is solved in closed form): every sample falls back
    let m = json_edit(real, &dir, "m.json", |v| {
        v["allocation"]["max_iter"] = 1.into();
        v["phases"].as_array_mut().unwrap().truncate(1);
        v["phases"][0]["hold"] = 0.0.into();
    });
    let slow = json_edit(&params, &dir, "slow.json", |v| {
        for j in v["jets"].as_array_mut().unwrap() {
            j["slew_rate"] = 0.01.into();
        }
    });
    let (code, out, err) = hauv(&[
        "simulate",
        "--mission",
        s(&m),
        "--params",
        s(&slow),
        "--out",
        s(&dir.join("r")),
        "--no-compare",
    ]);
    assert_eq!(code, 1, "{err}");
    assert!(
        out.contains("samples fell back to clipped least squares"),
        "{out}"
    );
    assert!(err.contains("more than 1 %"), "{err}");
    assert!(dir.join("r/run.json").is_file(), "the run is still written");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Cosmetic: a byte-order mark in a `.hauv` file is skipped; the Markdown report escapes a
/// claim title's HTML.
#[test]
fn a_bom_is_skipped_and_markdown_escapes_titles() {
    let dir = scratch("cos");
    let d = dir.join("v");
    std::fs::create_dir(&d).unwrap();
    let text = "\u{feff}symbol x : vec3 in [-2, 2]\nclaim c \"<script>alert(1)</script>\": x + x = 3 * x\n";
    std::fs::write(d.join("t.hauv"), text).unwrap();
    let md = dir.join("r.md");
    let (code, _, err) = hauv(&[
        "verify",
        "--dir",
        s(&d),
        "--samples",
        "50",
        "--report",
        s(&md),
    ]);
    assert_eq!(code, 0, "{err}");
    let r = std::fs::read_to_string(&md).unwrap();
    // the table is a code block (inert); everything after it is Markdown
    let errata = &r[r.find("## Errata").unwrap()..];
    assert!(!errata.contains("<script>"), "{errata}");
    assert!(errata.contains("&lt;script&gt;"), "{errata}");
    std::fs::remove_dir_all(&dir).unwrap();
}
