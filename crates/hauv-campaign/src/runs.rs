//! `runs.jsonl`: one line per finished run, appended and flushed at once, so that a crash or an
//! interrupt loses no finished run; read back with the line number of anything corrupt.

use crate::analyse::RunResult;
use std::io::{BufRead, Read, Write};
use std::path::Path;

/// A line of runs.jsonl that could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct LineError {
    /// 1-based line number.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl std::fmt::Display for LineError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "line {}: {}", self.line, self.message)
    }
}

/// Longest line read from runs.jsonl: a run's line is ≈ 1.5 kB, so 1 MiB is room for any
/// failure message and phase list, and bounds what one corrupt line can make us hold.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// Unreadable lines listed one by one; reading goes on past them (every later run is still
/// read) and the rest are counted ([`RunsRead::bad_lines`]).
pub const MAX_BAD_LINES: usize = 100;

/// What reading a runs.jsonl found.
#[derive(Debug, Default, Clone, PartialEq)]
pub struct RunsRead {
    /// The runs, by index (of several lines for one run, the last one read).
    pub runs: Vec<RunResult>,
    /// The first [`MAX_BAD_LINES`] unreadable lines, by number, and why.
    pub errors: Vec<LineError>,
    /// Every unreadable line, listed or not.
    pub bad_lines: usize,
    /// Lines that repeated a run already read (the later one is kept).
    pub duplicates: usize,
}

/// Which run indices a runs.jsonl may hold: those below `runs` that `shard` owns. A line for
/// any other index is unreadable (it belongs to another campaign or shard).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Owner {
    /// Runs in the campaign.
    pub runs: u64,
    /// The shard whose file it is.
    pub shard: crate::campaign::Shard,
}

/// Reads every well-formed line of a runs.jsonl (a later line for the same index replaces an
/// earlier one), and reports the others by line number: a line longer than
/// [`MAX_LINE_BYTES`] is skipped unread; more than [`crate::spec::MAX_RUNS`] distinct runs end
/// the reading with one more error saying where. Bad lines do not stop it.
///
/// # Example
/// ```
/// let (runs, bad) = hauv_campaign::read_runs(std::path::Path::new("/no/runs.jsonl"))
///     .unwrap_or_default();
/// assert!(runs.is_empty() && bad.is_empty());
/// ```
pub fn read_runs(path: &Path) -> std::io::Result<(Vec<RunResult>, Vec<LineError>)> {
    let r = read_runs_of(path, None)?;
    Ok((r.runs, r.errors))
}

/// [`read_runs`] with the whole account ([`RunsRead`]) and, with `owner`, every line whose
/// index the campaign or shard does not own counted as unreadable.
///
/// # Example
/// ```
/// use hauv_campaign::runs::{Owner, read_runs_of};
/// use hauv_campaign::Shard;
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("runs.jsonl");
/// std::fs::write(&path, "garbage\n").unwrap();
/// let owner = Owner { runs: 10, shard: Shard { k: 1, count: 2 } };
/// let r = read_runs_of(&path, Some(owner)).unwrap();
/// assert_eq!((r.runs.len(), r.bad_lines), (0, 1));
/// ```
pub fn read_runs_of(path: &Path, owner: Option<Owner>) -> std::io::Result<RunsRead> {
    read_at_most(path, crate::spec::MAX_RUNS, owner)
}

/// Rewrites runs.jsonl atomically with one line per run (sorted by index): what `--resume`
/// does after a read that found bad or repeated lines, so that they are reported once and a
/// file with many bad lines cannot hide the runs appended after them.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("runs.jsonl");
/// std::fs::write(&path, "garbage\n").unwrap();
/// hauv_campaign::runs::compact(&path, &[]).unwrap();
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "");
/// ```
pub fn compact(path: &Path, runs: &[RunResult]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut sorted: Vec<&RunResult> = runs.iter().collect();
    sorted.sort_by_key(|r| r.index);
    let mut tmp = tempfile::Builder::new()
        .prefix(".runs.jsonl.")
        .suffix(".tmp")
        .tempfile_in(dir)?;
    for r in sorted {
        tmp.write_all(run_line(r)?.as_bytes())?;
    }
    tmp.as_file().sync_data()?;
    tmp.persist(path).map_err(|e| e.error)?;
    Ok(())
}

/// A run's line of runs.jsonl: its JSON on one line, and the newline.
pub(crate) fn run_line(r: &RunResult) -> std::io::Result<String> {
    let mut line = serde_json::to_string(r).map_err(std::io::Error::other)?;
    line.push('\n');
    Ok(line)
}

/// [`read_runs_of`] with its run bound as a parameter (a test can reach it with a small file).
fn read_at_most(path: &Path, max_runs: usize, owner: Option<Owner>) -> std::io::Result<RunsRead> {
    let f = std::fs::File::open(path)?;
    // a device or FIFO (a link to /dev/zero) would be read for ever
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::other("not a regular file"));
    }
    let mut runs: std::collections::BTreeMap<u64, RunResult> = Default::default();
    let mut out = RunsRead::default();
    let bad = |out: &mut RunsRead, e: LineError| {
        out.bad_lines += 1;
        if out.errors.len() < MAX_BAD_LINES {
            out.errors.push(e);
        }
    };
    let mut reader = std::io::BufReader::new(f);
    let mut line = Vec::new();
    let mut k = 0;
    loop {
        line.clear();
        let n = (&mut reader)
            .take(MAX_LINE_BYTES as u64 + 1)
            .read_until(b'\n', &mut line)?;
        if n == 0 {
            break;
        }
        k += 1;
        if line.last() == Some(&b'\n') {
            line.pop();
        } else if line.len() > MAX_LINE_BYTES {
            skip_line(&mut reader)?;
            bad(
                &mut out,
                LineError {
                    line: k,
                    message: format!("longer than {MAX_LINE_BYTES} bytes: not read"),
                },
            );
        }
        if line.len() <= MAX_LINE_BYTES && !line.iter().all(|b| b.is_ascii_whitespace()) {
            let parsed = std::str::from_utf8(&line)
                .map_err(|e| e.to_string())
                .and_then(|s| serde_json::from_str::<RunResult>(s).map_err(|e| e.to_string()))
                .and_then(|r| match owner {
                    Some(o) if r.index >= o.runs => Err(format!(
                        "run {} is outside the campaign's runs 0 … {}",
                        r.index,
                        o.runs.saturating_sub(1)
                    )),
                    Some(o) if !o.shard.owns(r.index) => Err(format!(
                        "run {} does not belong to shard {}/{}",
                        r.index, o.shard.k, o.shard.count
                    )),
                    _ => Ok(r),
                });
            match parsed {
                Ok(r) => {
                    if runs.insert(r.index, r).is_some() {
                        out.duplicates += 1;
                    }
                }
                Err(message) => bad(&mut out, LineError { line: k, message }),
            }
        }
        if runs.len() > max_runs {
            out.bad_lines += 1;
            out.errors.push(LineError {
                line: k,
                message: format!("more than {max_runs} runs: the rest of the file is not read"),
            });
            break;
        }
    }
    if out.bad_lines > out.errors.len() {
        let more = out.bad_lines - out.errors.len();
        out.errors.push(LineError {
            line: k,
            message: format!("and {more} more unreadable line(s) up to here, not listed"),
        });
    }
    out.runs = runs.into_values().collect();
    Ok(out)
}

/// Consumes the reader up to and including the next newline, holding at most one buffer.
fn skip_line(r: &mut impl BufRead) -> std::io::Result<()> {
    loop {
        let buf = r.fill_buf()?;
        if buf.is_empty() {
            return Ok(());
        }
        let (used, done) = match buf.iter().position(|b| *b == b'\n') {
            Some(i) => (i + 1, true),
            None => (buf.len(), false),
        };
        r.consume(used);
        if done {
            return Ok(());
        }
    }
}

/// The appending writer of runs.jsonl.
pub struct RunsWriter {
    file: std::fs::File,
}

impl RunsWriter {
    /// Opens (creating if needed) for appending. A file whose last line was cut by a crash gets
    /// a newline first, so the next run starts a line of its own.
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let path = dir.path().join("runs.jsonl");
    /// let w = hauv_campaign::RunsWriter::open(&path).unwrap();
    /// drop(w);
    /// assert!(path.exists());
    /// ```
    pub fn open(path: &Path) -> std::io::Result<Self> {
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .read(true)
            .open(path)?;
        let len = file.metadata()?.len();
        if len > 0 {
            use std::io::{Seek, SeekFrom};
            let mut last = [0u8; 1];
            let mut r = std::fs::File::open(path)?;
            r.seek(SeekFrom::Start(len - 1))?;
            r.read_exact(&mut last)?;
            if last[0] != b'\n' {
                file.write_all(b"\n")?;
            }
        }
        Ok(RunsWriter { file })
    }

    /// Appends one run as one line and hands it to the operating system at once.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::{CampaignSpec, RunsWriter, read_runs, run_one};
    /// use std::sync::atomic::AtomicBool;
    /// let dir = tempfile::tempdir().unwrap();
    /// let path = dir.path().join("runs.jsonl");
    /// let (r, _) = run_one(&CampaignSpec::default(), 1, 0, &hauv_model::ValidParams::folaga(), &AtomicBool::new(true));
    /// RunsWriter::open(&path).unwrap().append(&r).unwrap();
    /// let (back, bad) = read_runs(&path).unwrap();
    /// assert_eq!((back, bad.len()), (vec![r], 0));
    /// ```
    pub fn append(&mut self, r: &RunResult) -> std::io::Result<()> {
        self.file.write_all(run_line(r)?.as_bytes())?;
        self.file.flush()?;
        self.file.sync_data()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The run bound at a small size: exactly the bound is read whole; one run more stops
    /// there with the reason, keeping what was read (replacing lines do not count twice).
    #[test]
    fn reading_stops_just_past_the_run_bound() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("runs.jsonl");
        let line = |i: u64| {
            let r = RunResult {
                index: i,
                actuation: hauv_sim::Actuation::Paper,
                mdot_compensation: false,
                current_force: 1.0,
                simulated: 1.0,
                failure: None,
                failure_class: None,
                diverged_dof: None,
                cause: None,
                flags: vec![],
                sampled_loop: None,
                drawn: vec![],
                stats: None,
                analysis_error: None,
            };
            serde_json::to_string(&r).unwrap() + "\n"
        };
        // runs 0, 1, 2 and run 1 again: three runs
        std::fs::write(&path, line(0) + &line(1) + &line(2) + &line(1)).unwrap();
        let r = read_at_most(&path, 3, None).unwrap();
        assert_eq!((r.runs.len(), r.errors.len(), r.duplicates), (3, 0, 1));
        std::fs::write(&path, line(0) + &line(1) + &line(2) + &line(3) + &line(4)).unwrap();
        let r = read_at_most(&path, 3, None).unwrap();
        let (runs, bad) = (r.runs, r.errors);
        assert_eq!(runs.len(), 4);
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].line, 4);
        assert_eq!(
            bad[0].message,
            "more than 3 runs: the rest of the file is not read"
        );
    }
}
