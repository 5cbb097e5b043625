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

/// Unreadable lines reported before reading stops (the rest of the file is then left out,
/// and a resume redoes its runs).
pub const MAX_BAD_LINES: usize = 100;

/// Reads every well-formed line of a runs.jsonl (a later line for the same index replaces an
/// earlier one), and reports the others by line number: a line longer than
/// [`MAX_LINE_BYTES`] is skipped unread, more than [`crate::spec::MAX_RUNS`] distinct runs or
/// [`MAX_BAD_LINES`] bad lines end the reading with one more error saying where.
///
/// # Example
/// ```
/// let (runs, bad) = hauv_campaign::read_runs(std::path::Path::new("/no/runs.jsonl"))
///     .unwrap_or_default();
/// assert!(runs.is_empty() && bad.is_empty());
/// ```
pub fn read_runs(path: &Path) -> std::io::Result<(Vec<RunResult>, Vec<LineError>)> {
    read_at_most(path, crate::spec::MAX_RUNS)
}

/// [`read_runs`] with its run bound as a parameter (a test can reach it with a small file).
fn read_at_most(path: &Path, max_runs: usize) -> std::io::Result<(Vec<RunResult>, Vec<LineError>)> {
    let f = std::fs::File::open(path)?;
    let mut runs: std::collections::BTreeMap<u64, RunResult> = Default::default();
    let mut errors = Vec::new();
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
            errors.push(LineError {
                line: k,
                message: format!("longer than {MAX_LINE_BYTES} bytes: not read"),
            });
        }
        if line.len() <= MAX_LINE_BYTES && !line.iter().all(|b| b.is_ascii_whitespace()) {
            match std::str::from_utf8(&line)
                .map_err(|e| e.to_string())
                .and_then(|s| serde_json::from_str::<RunResult>(s).map_err(|e| e.to_string()))
            {
                Ok(r) => {
                    runs.insert(r.index, r);
                }
                Err(message) => errors.push(LineError { line: k, message }),
            }
        }
        let stop = if runs.len() > max_runs {
            Some(format!("more than {max_runs} runs"))
        } else if errors.len() >= MAX_BAD_LINES {
            Some(format!("{MAX_BAD_LINES} unreadable lines"))
        } else {
            None
        };
        if let Some(why) = stop {
            errors.push(LineError {
                line: k,
                message: format!("{why}: the rest of the file is not read"),
            });
            break;
        }
    }
    Ok((runs.into_values().collect(), errors))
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
        let mut line = serde_json::to_string(r).map_err(std::io::Error::other)?;
        line.push('\n');
        self.file.write_all(line.as_bytes())?;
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
                stats: None,
            };
            serde_json::to_string(&r).unwrap() + "\n"
        };
        // runs 0, 1, 2 and run 1 again: three runs
        std::fs::write(&path, line(0) + &line(1) + &line(2) + &line(1)).unwrap();
        let (runs, bad) = read_at_most(&path, 3).unwrap();
        assert_eq!((runs.len(), bad.len()), (3, 0), "{bad:?}");
        std::fs::write(&path, line(0) + &line(1) + &line(2) + &line(3) + &line(4)).unwrap();
        let (runs, bad) = read_at_most(&path, 3).unwrap();
        assert_eq!(runs.len(), 4);
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0].line, 4);
        assert_eq!(
            bad[0].message,
            "more than 3 runs: the rest of the file is not read"
        );
    }
}
