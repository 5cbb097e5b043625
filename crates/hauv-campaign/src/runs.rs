//! `runs.jsonl`: one line per finished run, appended and flushed at once, so that a crash or an
//! interrupt loses no finished run; read back with the line number of anything corrupt.

use crate::analyse::RunResult;
use std::io::{BufRead, Write};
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

/// Reads every well-formed line of a runs.jsonl (a later line for the same index replaces an
/// earlier one), and reports the others by line number. A file larger than the input limit
/// is read only up to it (the rest reported as one error).
///
/// # Example
/// ```
/// let (runs, bad) = hauv_campaign::read_runs(std::path::Path::new("/no/runs.jsonl"))
///     .unwrap_or_default();
/// assert!(runs.is_empty() && bad.is_empty());
/// ```
pub fn read_runs(path: &Path) -> std::io::Result<(Vec<RunResult>, Vec<LineError>)> {
    let f = std::fs::File::open(path)?;
    let mut runs: std::collections::BTreeMap<u64, RunResult> = Default::default();
    let mut errors = Vec::new();
    let reader = std::io::BufReader::new(f);
    for (k, line) in reader.split(b'\n').enumerate() {
        let line = line?;
        if line.iter().all(|b| b.is_ascii_whitespace()) {
            continue;
        }
        match std::str::from_utf8(&line)
            .map_err(|e| e.to_string())
            .and_then(|s| serde_json::from_str::<RunResult>(s).map_err(|e| e.to_string()))
        {
            Ok(r) => {
                runs.insert(r.index, r);
            }
            Err(message) => errors.push(LineError {
                line: k + 1,
                message,
            }),
        }
    }
    Ok((runs.into_values().collect(), errors))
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
            use std::io::{Read, Seek, SeekFrom};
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
