//! A campaign directory driven as a library, without the `hauv` binary: two shards of a
//! Slurm-like array run, written and merged give the runs of the campaign run whole; resume
//! rewrites a damaged runs.jsonl once; merge refuses shards that are not one campaign's, naming
//! both directories; drift.json's bounds; the replays the report names.

use hauv_campaign::store::{
    self, MAX_DRIFT_POINTS, MAX_DRIFT_SERIES, MAX_REPLAYS, ShardSpec, StoreError, merge_shards,
    missing_runs, read_drift, replayed_runs, resume,
};
use hauv_campaign::{CampaignSpec, RunResult, RunsWriter, Shard, run_indices, summarise};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::AtomicBool;

fn small_spec() -> CampaignSpec {
    CampaignSpec {
        runs: 4,
        seed: 11,
        ..CampaignSpec::default()
    }
}

/// Runs shard `shard` of `spec` into a new directory `dir`, as `hauv campaign --shard` does.
fn run_shard(dir: &Path, spec: &CampaignSpec, shard: Shard) {
    std::fs::create_dir(dir).unwrap();
    let s = ShardSpec {
        spec: spec.clone(),
        shard,
    };
    std::fs::write(dir.join(store::SPEC_FILE), s.to_json()).unwrap();
    let writer = Mutex::new(RunsWriter::open(&dir.join(store::RUNS_FILE)).unwrap());
    let todo: Vec<u64> = s.owned().collect();
    fly(spec, &todo, 2, &|r| {
        writer.lock().unwrap().append(&r).unwrap()
    });
}

/// Flies runs `todo` of `spec` on `threads` threads, handing each result to `done`.
fn fly(spec: &CampaignSpec, todo: &[u64], threads: usize, done: &(dyn Fn(RunResult) + Sync)) {
    let p = hauv_model::ValidParams::folaga();
    let never = AtomicBool::new(false);
    run_indices(spec, spec.seed, todo, &p, threads, &never, &|r, _| done(r)).unwrap();
}

fn whole(spec: &CampaignSpec) -> Vec<RunResult> {
    let all = Mutex::new(Vec::new());
    let todo: Vec<u64> = (0..spec.runs as u64).collect();
    fly(spec, &todo, 1, &|r| all.lock().unwrap().push(r));
    let mut v = all.into_inner().unwrap();
    v.sort_by_key(|r| r.index);
    v
}

fn json(runs: &[RunResult]) -> Vec<String> {
    runs.iter()
        .map(|r| serde_json::to_string(r).unwrap())
        .collect()
}

#[test]
fn two_shards_merged_are_the_campaign_run_whole() {
    let root = tempfile::tempdir().unwrap();
    let spec = small_spec();
    let dirs: Vec<PathBuf> = (0..2).map(|k| root.path().join(format!("s{k}"))).collect();
    for (k, d) in dirs.iter().enumerate() {
        run_shard(
            d,
            &spec,
            Shard {
                k: k as u64,
                count: 2,
            },
        );
    }
    let mut bad = 0;
    // given in the other order: the merge is by run index, not by directory
    let rev: Vec<PathBuf> = dirs.iter().rev().cloned().collect();
    let m = merge_shards(&rev, &mut |_, _| bad += 1).unwrap();
    assert_eq!(bad, 0);
    assert!(m.missing.is_empty() && m.incomplete().is_none() && m.absent_shards().is_empty());
    assert_eq!((m.count, m.unreadable), (2, 0));
    assert_eq!(m.shards.keys().copied().collect::<Vec<_>>(), [0, 1]);
    // identical, bit for bit, to the runs of one process over the whole campaign (and so
    // independent of the thread count: 2 per shard there, 1 here)
    assert_eq!(json(&m.runs), json(&whole(&spec)));
    assert_eq!(
        m.shard_spec(),
        ShardSpec {
            spec,
            shard: Shard::ALL
        }
    );
    // the merged runs.jsonl reads back as the same runs
    let out = root.path().join("runs.jsonl");
    std::fs::write(&out, store::runs_jsonl(&m.runs)).unwrap();
    let (back, errors) = hauv_campaign::read_runs(&out).unwrap();
    assert!(errors.is_empty());
    assert_eq!(json(&back), json(&m.runs));
}

#[test]
fn a_missing_shard_and_an_unfinished_one_are_listed_not_dropped() {
    let root = tempfile::tempdir().unwrap();
    let spec = CampaignSpec {
        runs: 30,
        ..small_spec()
    };
    // shard 0 of 3 with no run finished, one bad line; shards 1 and 2 not given
    let d = root.path().join("s0");
    std::fs::create_dir(&d).unwrap();
    let s = ShardSpec {
        spec: spec.clone(),
        shard: Shard { k: 0, count: 3 },
    };
    std::fs::write(d.join(store::SPEC_FILE), s.to_json()).unwrap();
    std::fs::write(d.join(store::RUNS_FILE), "{cut by a crash\n").unwrap();
    let mut seen = Vec::new();
    let m = merge_shards(std::slice::from_ref(&d), &mut |p, e| {
        seen.push((p.to_path_buf(), e.line))
    })
    .unwrap();
    assert_eq!(seen, [(d.join(store::RUNS_FILE), 1)]);
    assert_eq!(m.missing, (0..30).collect::<Vec<u64>>());
    assert_eq!(m.absent_shards(), ["1/3", "2/3"]);
    assert_eq!(
        m.incomplete().unwrap(),
        "30 of 30 runs missing (runs 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, …); shards not given: 1/3, 2/3; 1 unreadable line(s)"
    );
}

fn shard_dir(root: &Path, name: &str, spec: &CampaignSpec, shard: Shard) -> PathBuf {
    let d = root.join(name);
    std::fs::create_dir(&d).unwrap();
    let s = ShardSpec {
        spec: spec.clone(),
        shard,
    };
    std::fs::write(d.join(store::SPEC_FILE), s.to_json()).unwrap();
    std::fs::write(d.join(store::RUNS_FILE), "").unwrap();
    d
}

fn input_error(r: Result<store::Merged, StoreError>) -> String {
    match r {
        Err(StoreError::Input(m)) => m,
        other => panic!("expected an input error, got {other:?}"),
    }
}

#[test]
fn shards_of_different_campaigns_are_refused_naming_both() {
    let root = tempfile::tempdir().unwrap();
    let spec = small_spec();
    let a = shard_dir(root.path(), "a", &spec, Shard { k: 0, count: 2 });
    let other_seed = CampaignSpec {
        seed: 12,
        ..spec.clone()
    };
    let b = shard_dir(root.path(), "b", &other_seed, Shard { k: 1, count: 2 });
    let c = shard_dir(root.path(), "c", &spec, Shard { k: 1, count: 3 });
    let d = shard_dir(root.path(), "d", &spec, Shard { k: 0, count: 2 });
    for (second, want) in [
        (
            &b,
            format!(
                "{}: a different campaign spec than {}",
                b.display(),
                a.display()
            ),
        ),
        (
            &c,
            format!(
                "{}: shard 1/3, but {} is one of 2 shards: the shards of one campaign share N",
                c.display(),
                a.display()
            ),
        ),
        (
            &d,
            format!("{} and {} are both shard 0/2", a.display(), d.display()),
        ),
    ] {
        let got = input_error(merge_shards(&[a.clone(), second.clone()], &mut |_, _| {}));
        assert_eq!(got, want);
    }
    assert_eq!(
        input_error(merge_shards(&[], &mut |_, _| {})),
        "merge: no directory"
    );
    // a directory without spec.json is not a campaign's
    let empty = root.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    assert!(input_error(merge_shards(&[empty], &mut |_, _| {})).contains("spec.json"));
}

#[test]
fn shard_zeros_drift_is_merged_and_checked() {
    let root = tempfile::tempdir().unwrap();
    let spec = small_spec();
    let a = shard_dir(root.path(), "a", &spec, Shard { k: 0, count: 2 });
    let b = shard_dir(root.path(), "b", &spec, Shard { k: 1, count: 2 });
    let series =
        r#"[{"law": "paper", "beta_norm": [[0, 1.5], [30, 2]], "max_position_error": 0.25}]"#;
    std::fs::write(a.join(store::DRIFT_FILE), series).unwrap();
    // another shard's drift.json is not read (only shard 0 flies the drift runs)
    std::fs::write(b.join(store::DRIFT_FILE), "not json").unwrap();
    let m = merge_shards(&[b.clone(), a.clone()], &mut |_, _| {}).unwrap();
    assert_eq!(m.drift.len(), 1);
    assert_eq!(m.drift[0].beta_norm, [(0.0, 1.5), (30.0, 2.0)]);
    assert_eq!(m.drift[0].max_position_error, 0.25);
    std::fs::write(a.join(store::DRIFT_FILE), "[1]").unwrap();
    assert!(input_error(merge_shards(&[a, b], &mut |_, _| {})).contains("drift.json"));
}

fn drift_file(text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("drift.json");
    std::fs::write(&p, text).unwrap();
    (dir, p)
}

fn drift_error(text: &str) -> String {
    let (_dir, p) = drift_file(text);
    match read_drift(&p) {
        Err(StoreError::Input(m)) => {
            let prefix = format!("{}: ", p.display());
            m.strip_prefix(&prefix).expect("names the file").to_string()
        }
        other => panic!("expected an input error, got {other:?}"),
    }
}

fn series(points: &str, err: &str) -> String {
    format!(r#"{{"law": "paper", "beta_norm": [{points}], "max_position_error": {err}}}"#)
}

#[test]
fn drift_json_is_bounded_at_each_edge() {
    // the edges themselves are accepted: t = 0 and one day, ‖β‖ and the error 0 and 10¹²
    let ok = series("[0, 0], [86400, 1e12]", "1e12");
    let (_d, p) = drift_file(&format!("[{ok}, {}]", series("", "0")));
    assert_eq!(read_drift(&p).unwrap().len(), 2);
    for (points, err, want) in [
        (
            "[-1e-9, 1]",
            "0",
            "[0].beta_norm[0]: t = -1e-9 s is outside 0 … 86400 s",
        ),
        (
            "[0, 1], [86400.001, 1]",
            "0",
            "[0].beta_norm[1]: t = 86400.001 s is outside 0 … 86400 s",
        ),
        (
            "[0, -1e-9]",
            "0",
            "[0].beta_norm[0]: ‖β‖ = -1e-9 is outside 0 … 1e12",
        ),
        (
            "[0, 1.000001e12]",
            "0",
            "[0].beta_norm[0]: ‖β‖ = 1.000001e12 is outside 0 … 1e12",
        ),
        (
            "[0, 1]",
            "-1",
            "[0].max_position_error: -1 is outside 0 … 1e12 m",
        ),
        (
            "[0, 1]",
            "2e12",
            "[0].max_position_error: 2e12 is outside 0 … 1e12 m",
        ),
    ] {
        assert_eq!(
            drift_error(&format!("[{}]", series(points, err))),
            want,
            "{points} / {err}"
        );
    }
    // the second series is checked too
    assert!(drift_error(&format!("[{ok}, {}]", series("[0, 1]", "-1"))).starts_with("[1]."));
    // the series count and the points of one series
    let many = vec![series("", "0"); MAX_DRIFT_SERIES + 1].join(", ");
    assert_eq!(
        drift_error(&format!("[{many}]")),
        format!(
            "expected at most {MAX_DRIFT_SERIES} series, found {}",
            MAX_DRIFT_SERIES + 1
        )
    );
    let (_d, p) = drift_file(&format!(
        "[{}]",
        vec![series("", "0"); MAX_DRIFT_SERIES].join(", ")
    ));
    assert_eq!(read_drift(&p).unwrap().len(), MAX_DRIFT_SERIES);
    let pts = |n: usize| vec!["[0, 0]"; n].join(", ");
    assert_eq!(
        drift_error(&format!("[{}]", series(&pts(MAX_DRIFT_POINTS + 1), "0"))),
        format!(
            "[0].beta_norm: at most {MAX_DRIFT_POINTS} points, found {}",
            MAX_DRIFT_POINTS + 1
        )
    );
    let (_d, p) = drift_file(&format!("[{}]", series(&pts(MAX_DRIFT_POINTS), "0")));
    assert_eq!(read_drift(&p).unwrap()[0].beta_norm.len(), MAX_DRIFT_POINTS);
}

#[test]
fn resume_rewrites_a_damaged_runs_file_once_and_keeps_every_good_run() {
    let root = tempfile::tempdir().unwrap();
    let spec = small_spec();
    let d = root.path().join("c");
    run_shard(&d, &spec, Shard::ALL);
    let s = ShardSpec {
        spec: spec.clone(),
        shard: Shard::ALL,
    };
    let runs_path = d.join(store::RUNS_FILE);
    let clean = hauv_campaign::read_runs(&runs_path).unwrap().0;
    assert_eq!(clean.len(), 4);
    // a clean file is left as it is
    let before = std::fs::read(&runs_path).unwrap();
    let r = resume(&d, &s, &mut |_| panic!("no bad line")).unwrap();
    assert!(!r.compacted);
    assert_eq!(std::fs::read(&runs_path).unwrap(), before);
    // a repeated run, a line cut by a crash and a run of another campaign's index
    let mut text = String::from_utf8(before).unwrap();
    let first = text.lines().next().unwrap().to_string();
    let foreign = first.replacen("\"index\":", "\"index\":4", 1);
    text = format!("{text}{first}\n{{\"index\": 1, \"cut\n{foreign}\n");
    std::fs::write(&runs_path, &text).unwrap();
    let mut bad = Vec::new();
    let r = resume(&d, &s, &mut |e| bad.push(e.line)).unwrap();
    assert!(r.compacted);
    assert_eq!((r.read.bad_lines, r.read.duplicates), (2, 1));
    assert_eq!(bad, [6, 7]);
    let mut got = r.read.runs.clone();
    got.sort_by_key(|r| r.index);
    assert_eq!(json(&got), json(&clean));
    // rewritten: one line per run, sorted, and a second resume finds nothing to report
    assert_eq!(
        std::fs::read_to_string(&runs_path).unwrap(),
        store::runs_jsonl(&clean)
    );
    let r = resume(&d, &s, &mut |_| panic!("reported twice")).unwrap();
    assert!(!r.compacted && r.read.bad_lines == 0);
    // either kind of damage alone is rewritten too: a repeated run, then an unreadable line
    let clean_text = store::runs_jsonl(&clean);
    for (extra, counts) in [(format!("{first}\n"), (0, 1)), ("x\n".to_string(), (1, 0))] {
        std::fs::write(&runs_path, format!("{clean_text}{extra}")).unwrap();
        let r = resume(&d, &s, &mut |_| {}).unwrap();
        assert_eq!((r.read.bad_lines, r.read.duplicates), counts);
        assert!(r.compacted, "{extra}");
        assert_eq!(std::fs::read_to_string(&runs_path).unwrap(), clean_text);
    }
    // another shard is another campaign; a directory with no runs.jsonl yet has no runs
    let other = ShardSpec {
        shard: Shard { k: 0, count: 2 },
        ..s.clone()
    };
    match resume(&d, &other, &mut |_| {}) {
        Err(StoreError::Input(m)) => assert!(m.contains("--resume with a different spec")),
        other => panic!("{other:?}"),
    }
    std::fs::remove_file(&runs_path).unwrap();
    let r = resume(&d, &s, &mut |_| {}).unwrap();
    assert!(r.read.runs.is_empty() && !r.compacted);
}

#[test]
fn missing_runs_are_those_of_the_shard_without_a_result() {
    let spec = small_spec();
    let runs = whole(&CampaignSpec { runs: 3, ..spec });
    // runs 0, 1, 2 of 7 present: shard 1/2 owns 1, 3, 5
    assert_eq!(missing_runs(&runs, 7, Shard { k: 1, count: 2 }), [3, 5]);
    assert_eq!(missing_runs(&runs, 7, Shard::ALL), [3, 4, 5, 6]);
    assert!(missing_runs(&runs, 3, Shard::ALL).is_empty());
}

#[test]
fn the_replays_are_every_run_the_report_names_once_in_order() {
    let mut s = summarise(&[], Vec::new());
    s.exceeds_printed = vec![9, 2];
    s.never_inside = vec![2, 5];
    s.eq16_violating_paper_law = vec![7];
    s.eq16_violating_mdot_law = vec![8];
    s.failed = vec![1];
    s.exceeds_level = vec![3];
    s.unanalysable = vec![4, 9];
    assert_eq!(replayed_runs(&s), [1, 2, 3, 4, 5, 7, 8, 9]);
    s.failed = (0..(MAX_REPLAYS as u64 + 5)).rev().collect();
    let r = replayed_runs(&s);
    assert_eq!(r.len(), MAX_REPLAYS);
    assert_eq!(r, (0..MAX_REPLAYS as u64).collect::<Vec<_>>());
}
