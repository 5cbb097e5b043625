//! Claiming an output directory and filling it atomically.
//!
//! A run's files are written into a private staging directory beside the target and renamed
//! into place in one step, so a reader (or the next run) sees either no directory, an empty
//! claimed one (a run in progress), or the complete set — never a mix of two runs or a
//! half-written file. Without `force` the target is claimed with an exclusive `mkdir`, so of
//! two runs into the same new directory exactly one proceeds.

use crate::writers::ReportError;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Paths to remove if the process must exit at once (a second interrupt): staging directories
/// and claimed, still-empty targets. See [`cleanup_on_exit`].
static PENDING: Mutex<Vec<(PathBuf, bool)>> = Mutex::new(Vec::new());

/// Held while staged files are renamed into place: [`cleanup_on_exit`] waits for it, so a
/// second interrupt never exits between two renames of one commit (renames take microseconds).
static COMMITTING: Mutex<()> = Mutex::new(());

fn register(path: &Path, is_staging: bool) {
    if let Ok(mut p) = PENDING.lock() {
        p.push((path.to_path_buf(), is_staging));
    }
}

fn unregister(path: &Path) {
    if let Ok(mut p) = PENDING.lock() {
        p.retain(|(q, _)| q != path);
    }
}

/// Removes every staging directory and every claimed, still-empty output directory of this
/// process. For a signal handler that is about to exit the process without unwinding.
///
/// # Example
/// ```
/// hauv_report::cleanup_on_exit(); // nothing claimed in this process: nothing to remove
/// ```
pub fn cleanup_on_exit() {
    // a commit under way finishes first: the target is then the old set or the new one
    let _commit = COMMITTING.lock();
    if let Ok(p) = PENDING.lock() {
        for (path, staging) in p.iter() {
            let _ = if *staging {
                std::fs::remove_dir_all(path)
            } else {
                std::fs::remove_dir(path) // only if empty
            };
        }
    }
}

/// An output directory being written: claim it, [`OutputDir::write`] the files, then
/// [`OutputDir::commit`]. Dropped without a commit, it leaves nothing behind.
#[derive(Debug)]
pub struct OutputDir {
    target: PathBuf,
    staging: Option<tempfile::TempDir>,
    claimed: bool,
    written: Vec<String>,
}

fn io(path: &Path) -> impl Fn(std::io::Error) -> ReportError + '_ {
    move |e| ReportError::Io {
        path: path.display().to_string(),
        msg: e.to_string(),
    }
}

impl OutputDir {
    /// Claims `target`. Without `force` it must not exist (it is created empty at once, which
    /// fails for every other claimant); with `force` an existing directory is replaced as a
    /// whole at [`OutputDir::commit`].
    ///
    /// # Example
    /// ```
    /// use hauv_report::OutputDir;
    /// let dir = tempfile::tempdir().unwrap();
    /// let target = dir.path().join("run");
    /// let first = OutputDir::claim(&target, false).unwrap();
    /// assert!(OutputDir::claim(&target, false).is_err()); // one claimant per directory
    /// drop(first);
    /// ```
    pub fn claim(target: &Path, force: bool) -> Result<Self, ReportError> {
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .and_then(|n| n.to_str())
            .ok_or_else(|| ReportError::Io {
                path: target.display().to_string(),
                msg: "not a directory name".into(),
            })?
            .to_string();
        std::fs::create_dir_all(&parent).map_err(io(&parent))?;
        if target.exists() && !target.is_dir() {
            // not a taken directory (exit 2) but a path no directory can be written at (exit 3)
            return Err(ReportError::Io {
                path: target.display().to_string(),
                msg: "exists and is not a directory".into(),
            });
        }
        let claimed = match std::fs::create_dir(target) {
            Ok(()) => true,
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                if !force {
                    return Err(ReportError::Exists {
                        path: target.display().to_string(),
                        msg: "already exists; pass --force to replace it, or choose another --out"
                            .into(),
                    });
                }
                false
            }
            Err(e) => return Err(io(target)(e)),
        };
        if claimed {
            register(target, false);
        }
        let staging = tempfile::Builder::new()
            .prefix(&format!(".{name}.staging-"))
            .tempdir_in(&parent)
            .map_err(io(&parent));
        let staging = match staging {
            Ok(s) => s,
            Err(e) => {
                if claimed {
                    let _ = std::fs::remove_dir(target);
                    unregister(target);
                }
                return Err(e);
            }
        };
        register(staging.path(), true);
        Ok(OutputDir {
            target: target.to_path_buf(),
            staging: Some(staging),
            claimed,
            written: Vec::new(),
        })
    }

    /// The directory the files will end up in.
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let out = hauv_report::OutputDir::claim(&dir.path().join("run"), false).unwrap();
    /// assert!(out.target().ends_with("run"));
    /// ```
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// Writes one file into the staging directory.
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let mut out = hauv_report::OutputDir::claim(&dir.path().join("run"), false).unwrap();
    /// out.write("a.txt", "staged").unwrap();
    /// assert!(!dir.path().join("run/a.txt").exists()); // not in place before commit
    /// ```
    pub fn write(&mut self, name: &str, text: &str) -> Result<(), ReportError> {
        let staging = self.staging.as_ref().expect("not committed");
        stage(staging.path(), name, text)?;
        self.written.push(name.to_string());
        Ok(())
    }

    /// The names written so far.
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let mut out = hauv_report::OutputDir::claim(&dir.path().join("run"), false).unwrap();
    /// out.write("a.txt", "1").unwrap();
    /// assert_eq!(out.written(), ["a.txt"]);
    /// ```
    pub fn written(&self) -> &[String] {
        &self.written
    }

    /// Moves the staged files into place in one rename. With `force` and an existing target,
    /// the old directory is first moved aside (and then deleted), so the target is at every
    /// moment either the old complete set or the new one.
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let target = dir.path().join("run");
    /// let mut out = hauv_report::OutputDir::claim(&target, false).unwrap();
    /// out.write("a.txt", "done").unwrap();
    /// assert_eq!(out.commit().unwrap(), ["a.txt"]);
    /// assert_eq!(std::fs::read_to_string(target.join("a.txt")).unwrap(), "done");
    /// ```
    pub fn commit(mut self) -> Result<Vec<String>, ReportError> {
        let staging = self.staging.take().expect("committed once");
        let parent = staging
            .path()
            .parent()
            .map(Path::to_path_buf)
            .unwrap_or_else(|| PathBuf::from("."));
        let _commit = COMMITTING.lock();
        let mut attempts = 0;
        loop {
            attempts += 1;
            // Linux rename(2) replaces an empty directory atomically: our claim, if it is ours.
            match std::fs::rename(staging.path(), &self.target) {
                Ok(()) => break,
                Err(_) if attempts <= 3 && !self.claimed && self.target.exists() => {
                    // --force over an existing directory (or a concurrent --force run's): move
                    // it aside into a private directory that is deleted when `aside` drops
                    let aside = tempfile::Builder::new()
                        .prefix(".hauv-replaced-")
                        .tempdir_in(&parent)
                        .map_err(io(&parent))?;
                    // if another run moved it first, the next rename attempt sorts it out
                    let _ = std::fs::rename(&self.target, aside.path().join("old"));
                    continue;
                }
                Err(e) => {
                    let msg = if self.claimed {
                        format!(
                            "{e}: the claimed directory was written to by someone else meanwhile"
                        )
                    } else {
                        e.to_string()
                    };
                    return Err(ReportError::Io {
                        path: self.target.display().to_string(),
                        msg,
                    });
                }
            }
        }
        unregister(staging.path());
        unregister(&self.target);
        let _ = staging.keep(); // renamed: nothing left to delete
        self.claimed = false;
        Ok(std::mem::take(&mut self.written))
    }
}

/// Writes `name` (which may hold subdirectories) into a staging directory.
fn stage(staging: &Path, name: &str, text: &str) -> Result<(), ReportError> {
    let path = staging.join(name);
    if let Some(sub) = path.parent() {
        std::fs::create_dir_all(sub).map_err(io(sub))?;
    }
    std::fs::write(&path, text).map_err(io(&path))
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if let Some(s) = self.staging.take() {
            unregister(s.path());
            drop(s); // removes the staging directory and its files
        }
        if self.claimed {
            let _ = std::fs::remove_dir(&self.target);
            unregister(&self.target);
        }
    }
}

/// Files written into a private staging directory inside an existing directory and moved into
/// place together at [`StagedFiles::commit`] — for a directory that is not replaced as a whole
/// (a campaign's, whose runs.jsonl grows in place): its derived files are then either all the
/// previous ones or all the new ones, and an interrupt before the commit leaves the previous
/// set untouched. Dropped without a commit, it leaves nothing behind.
#[derive(Debug)]
pub struct StagedFiles {
    dir: PathBuf,
    staging: Option<tempfile::TempDir>,
    written: Vec<String>,
}

impl StagedFiles {
    /// Starts staging files for `dir` (which must exist).
    ///
    /// # Example
    /// ```
    /// let dir = tempfile::tempdir().unwrap();
    /// let mut s = hauv_report::StagedFiles::new(dir.path()).unwrap();
    /// s.write("sub/a.txt", "1").unwrap();
    /// assert!(!dir.path().join("sub/a.txt").exists()); // not before the commit
    /// assert_eq!(s.commit().unwrap(), ["sub/a.txt"]);
    /// assert_eq!(std::fs::read_to_string(dir.path().join("sub/a.txt")).unwrap(), "1");
    /// ```
    pub fn new(dir: &Path) -> Result<Self, ReportError> {
        let staging = tempfile::Builder::new()
            .prefix(".staging-")
            .tempdir_in(dir)
            .map_err(io(dir))?;
        register(staging.path(), true);
        Ok(StagedFiles {
            dir: dir.to_path_buf(),
            staging: Some(staging),
            written: Vec::new(),
        })
    }

    /// Stages one file (`name` may hold subdirectories).
    pub fn write(&mut self, name: &str, text: &str) -> Result<(), ReportError> {
        let staging = self.staging.as_ref().expect("not committed");
        stage(staging.path(), name, text)?;
        self.written.push(name.to_string());
        Ok(())
    }

    /// Renames every staged file into place (each rename atomic; a second interrupt waits for
    /// the last one) and returns their names.
    pub fn commit(mut self) -> Result<Vec<String>, ReportError> {
        let staging = self.staging.take().expect("committed once");
        let _commit = COMMITTING.lock();
        for name in &self.written {
            let to = self.dir.join(name);
            if let Some(sub) = to.parent() {
                std::fs::create_dir_all(sub).map_err(io(sub))?;
            }
            std::fs::rename(staging.path().join(name), &to).map_err(io(&to))?;
        }
        unregister(staging.path());
        drop(staging); // now empty but for subdirectories: removed
        Ok(std::mem::take(&mut self.written))
    }
}

impl Drop for StagedFiles {
    fn drop(&mut self) {
        if let Some(s) = self.staging.take() {
            unregister(s.path());
        }
    }
}
