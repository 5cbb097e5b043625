//! runs.jsonl read back: good lines kept (a later line for an index replacing an earlier
//! one), blank lines skipped, every bad line reported by its number — unparsable, cut by a
//! crash, or longer than MAX_LINE_BYTES (skipped without being held) — and reading going on
//! past any number of bad lines (the first MAX_BAD_LINES listed, the rest counted).

use hauv_campaign::runs::{MAX_BAD_LINES, MAX_LINE_BYTES};
use hauv_campaign::{RunResult, RunsWriter, read_runs};
use hauv_sim::Actuation;
use std::io::Write;

fn run(index: u64, simulated: f64) -> RunResult {
    RunResult {
        index,
        actuation: Actuation::Paper,
        mdot_compensation: false,
        current_force: 1.0,
        simulated,
        failure: Some("interrupted".into()),
        failure_class: Some(hauv_campaign::analyse::FailureClass::Interrupted),
        diverged_dof: None,
        cause: None,
        flags: vec![],
        sampled_loop: None,
        drawn: vec![],
        stats: None,
        analysis_error: None,
    }
}

fn line(r: &RunResult) -> String {
    serde_json::to_string(r).unwrap() + "\n"
}

#[test]
fn bad_lines_are_reported_by_number_and_good_ones_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.jsonl");
    let long = format!(
        "{{\"index\": 9, \"x\": \"{}\"}}\n",
        "y".repeat(MAX_LINE_BYTES)
    );
    let text = [
        line(&run(3, 1.0)),                   // 1
        "\n".into(),                          // 2: blank
        "{\"index\": oops}\n".into(),         // 3: not JSON
        long,                                 // 4: too long
        line(&run(1, 2.0)),                   // 5
        line(&run(3, 5.0)),                   // 6: replaces line 1
        "   \n".into(),                       // 7: blank
        line(&run(2, 3.0))[..20].to_string(), // 8: cut by a crash (no newline)
    ]
    .concat();
    std::fs::write(&path, &text).unwrap();
    let (runs, bad) = read_runs(&path).unwrap();
    assert_eq!(runs, vec![run(1, 2.0), run(3, 5.0)]);
    let lines: Vec<usize> = bad.iter().map(|e| e.line).collect();
    assert_eq!(lines, vec![3, 4, 8], "{bad:?}");
    assert!(
        bad[1]
            .message
            .contains(&format!("longer than {MAX_LINE_BYTES} bytes"))
    );
    assert!(bad[0].to_string().starts_with("line 3: "));
    // the writer starts a new line after the cut one, and the next run reads back
    let mut w = RunsWriter::open(&path).unwrap();
    w.append(&run(2, 4.0)).unwrap();
    drop(w);
    let (runs, bad) = read_runs(&path).unwrap();
    assert_eq!(runs, vec![run(1, 2.0), run(2, 4.0), run(3, 5.0)]);
    assert_eq!(
        bad.iter().map(|e| e.line).collect::<Vec<_>>(),
        vec![3, 4, 8]
    );
}

/// Bad lines do not stop the reading: 300 of them between two runs, and the run after them
/// is read; the first MAX_BAD_LINES are listed by number, the rest counted in one more entry.
#[test]
fn reading_goes_on_past_many_bad_lines() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.jsonl");
    let mut f = std::fs::File::create(&path).unwrap();
    f.write_all(line(&run(0, 1.0)).as_bytes()).unwrap();
    for _ in 0..3 * MAX_BAD_LINES {
        f.write_all(b"garbage\n").unwrap();
    }
    f.write_all(line(&run(1, 1.0)).as_bytes()).unwrap();
    drop(f);
    let r = hauv_campaign::read_runs_of(&path, None).unwrap();
    assert_eq!(
        r.runs,
        vec![run(0, 1.0), run(1, 1.0)],
        "the run after them is read"
    );
    assert_eq!(r.bad_lines, 3 * MAX_BAD_LINES);
    assert_eq!(r.errors.len(), MAX_BAD_LINES + 1);
    assert_eq!(r.errors[MAX_BAD_LINES - 1].line, MAX_BAD_LINES + 1);
    let last = r.errors.last().unwrap();
    assert!(
        last.message.contains(&format!(
            "and {} more unreadable line(s)",
            2 * MAX_BAD_LINES
        )),
        "{last}"
    );
    // compaction leaves one good line per run, so a second read finds nothing bad
    hauv_campaign::runs::compact(&path, &r.runs).unwrap();
    let again = hauv_campaign::read_runs_of(&path, None).unwrap();
    assert_eq!((again.runs, again.bad_lines), (r.runs, 0));
    // one bad line fewer than the bound: each listed, no summary entry
    let mut text = line(&run(0, 1.0));
    text += &"garbage\n".repeat(MAX_BAD_LINES - 1);
    text += &line(&run(1, 1.0));
    std::fs::write(&path, text).unwrap();
    let (runs, bad) = read_runs(&path).unwrap();
    assert_eq!((runs.len(), bad.len()), (2, MAX_BAD_LINES - 1));
}

/// With the campaign's owner, a line for a run outside the campaign or another shard's is
/// unreadable, named by its index.
#[test]
fn lines_the_shard_does_not_own_are_unreadable() {
    use hauv_campaign::{Owner, Shard};
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.jsonl");
    std::fs::write(
        &path,
        line(&run(1, 1.0)) + &line(&run(2, 1.0)) + &line(&run(7, 1.0)),
    )
    .unwrap();
    let owner = Owner {
        runs: 6,
        shard: Shard { k: 1, count: 2 },
    };
    let r = hauv_campaign::read_runs_of(&path, Some(owner)).unwrap();
    assert_eq!(r.runs, vec![run(1, 1.0)]);
    assert_eq!(r.bad_lines, 2);
    assert_eq!(r.errors[0].line, 2);
    assert!(
        r.errors[0]
            .message
            .contains("run 2 does not belong to shard 1/2"),
        "{:?}",
        r.errors
    );
    assert!(
        r.errors[1]
            .message
            .contains("run 7 is outside the campaign's runs 0 … 5"),
        "{:?}",
        r.errors
    );
    // the same file read for the whole campaign of 8 runs: all three are its
    let all = Owner {
        runs: 8,
        shard: Shard::ALL,
    };
    assert_eq!(
        hauv_campaign::read_runs_of(&path, Some(all))
            .unwrap()
            .runs
            .len(),
        3
    );
}

/// The line bound is inclusive: a last line (no newline: a campaign killed after writing it)
/// of exactly MAX_LINE_BYTES bytes — a run padded with spaces — is read, with no error.
#[test]
fn a_last_line_of_exactly_the_bound_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.jsonl");
    let mut text = serde_json::to_string(&run(7, 2.5)).unwrap();
    text += &" ".repeat(MAX_LINE_BYTES - text.len());
    assert_eq!(text.len(), MAX_LINE_BYTES);
    std::fs::write(&path, &text).unwrap();
    let (runs, bad) = read_runs(&path).unwrap();
    assert!(bad.is_empty(), "{bad:?}");
    assert_eq!(runs, vec![run(7, 2.5)]);
}

/// Appending to a file that exists but is empty (created by a shard that died at once) adds
/// no separator line: the first run is line 1.
#[test]
fn appending_to_an_empty_file_starts_at_line_one() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("runs.jsonl");
    std::fs::write(&path, "").unwrap();
    let mut w = RunsWriter::open(&path).unwrap();
    w.append(&run(0, 1.0)).unwrap();
    drop(w);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), line(&run(0, 1.0)));
}

/// Only a regular file is read: a device (a link to /dev/zero would be endless zeros) or a
/// directory is an error, not a loop.
#[test]
fn only_a_regular_file_is_read() {
    for p in ["/dev/null", "/dev/zero", "/"] {
        let e = read_runs(std::path::Path::new(p)).unwrap_err();
        assert!(
            e.to_string().contains("not a regular file")
                || e.kind() == std::io::ErrorKind::IsADirectory,
            "{p}: {e}"
        );
    }
}

/// A bare file name (no directory) is compacted in the current directory. (This test moves
/// the process into a scratch directory and back; every other test here uses absolute paths.)
#[test]
fn a_bare_file_name_compacts_in_the_current_directory() {
    let dir = tempfile::tempdir().unwrap();
    let back = std::env::current_dir().unwrap();
    std::env::set_current_dir(dir.path()).unwrap();
    std::fs::write("runs.jsonl", "garbage\n").unwrap();
    let r = hauv_campaign::runs::compact(std::path::Path::new("runs.jsonl"), &[run(2, 1.0)]);
    let text = std::fs::read_to_string("runs.jsonl");
    std::env::set_current_dir(back).unwrap();
    r.unwrap();
    assert_eq!(text.unwrap(), line(&run(2, 1.0)));
}
