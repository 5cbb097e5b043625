//! Writing one output file without destroying what the path names, and telling whether two
//! paths name the same file.
//!
//! A regular file (or a path that does not exist yet) is replaced atomically: a uniquely
//! named temporary file in the same directory, then a rename over it, so a reader sees the old
//! content or the new, never half. Whatever else sits at the path is *not* replaced by a
//! rename, which would destroy it: a symbolic link is followed (the file it points at is
//! replaced atomically, the link stays), a character device or a FIFO is written through
//! (`--json /dev/stdout`; `/dev/full` reports "no space left", exit 3), and a directory, block
//! device or socket is refused.

use crate::writers::ReportError;
use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};

/// Symbolic links followed before a path is refused as a loop (Linux's own limit, `ELOOP`).
pub const MAX_SYMLINK_HOPS: usize = 40;

fn io_err(path: &Path, msg: impl std::fmt::Display) -> ReportError {
    ReportError::Io {
        path: path.display().to_string(),
        msg: msg.to_string(),
    }
}

/// What a path names, after following symbolic links (a dangling link names the file it
/// would create).
#[derive(Debug)]
enum Target {
    /// Nothing there yet, or a regular file: replace atomically at this (resolved) path.
    Replace(PathBuf),
    /// A character device or a FIFO: write through.
    WriteThrough(PathBuf),
}

fn resolve(path: &Path) -> Result<Target, ReportError> {
    let mut p = path.to_path_buf();
    for _ in 0..=MAX_SYMLINK_HOPS {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::Replace(p)),
            Err(e) => return Err(io_err(path, e)),
        };
        let ft = meta.file_type();
        if ft.is_symlink() {
            let link = std::fs::read_link(&p).map_err(|e| io_err(path, e))?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            continue;
        }
        if ft.is_file() {
            return Ok(Target::Replace(p));
        }
        if ft.is_char_device() || ft.is_fifo() {
            return Ok(Target::WriteThrough(p));
        }
        let what = if ft.is_dir() {
            "a directory"
        } else if ft.is_block_device() {
            "a block device"
        } else if ft.is_socket() {
            "a socket"
        } else {
            "not a regular file"
        };
        return Err(io_err(
            path,
            format!("is {what}: refusing to write over it (name a file)"),
        ));
    }
    Err(io_err(
        path,
        format!("more than {MAX_SYMLINK_HOPS} symbolic links (a loop?)"),
    ))
}

/// Writes one file without destroying what the path names: a regular file (or a new path) is
/// replaced atomically through a uniquely named temporary file in its directory (two writers
/// never share one; the old file's permissions are kept); a symbolic link is followed and its
/// target replaced (the link stays); a character device or FIFO is written through; a
/// directory, block device or socket is refused.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let path = dir.path().join("summary.json");
/// hauv_report::write_file_atomic(&path, "{}").unwrap();
/// hauv_report::write_file_atomic(&path, "{\"v\": 2}").unwrap(); // replaced whole
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"v\": 2}");
/// // a link is written through, not replaced by a file
/// let link = dir.path().join("latest.json");
/// std::os::unix::fs::symlink(&path, &link).unwrap();
/// hauv_report::write_file_atomic(&link, "{\"v\": 3}").unwrap();
/// assert!(std::fs::symlink_metadata(&link).unwrap().file_type().is_symlink());
/// assert_eq!(std::fs::read_to_string(&path).unwrap(), "{\"v\": 3}");
/// // a device is written through, and stays a device
/// use std::os::unix::fs::FileTypeExt;
/// let null = std::path::Path::new("/dev/null");
/// hauv_report::write_file_atomic(null, "x").unwrap();
/// assert!(std::fs::symlink_metadata(null).unwrap().file_type().is_char_device());
/// ```
pub fn write_file_atomic(path: &Path, text: &str) -> Result<(), ReportError> {
    use std::io::Write;
    match resolve(path)? {
        Target::WriteThrough(p) => {
            let mut f = std::fs::OpenOptions::new()
                .write(true)
                .open(&p)
                .map_err(|e| io_err(path, e))?;
            f.write_all(text.as_bytes())
                .and_then(|()| f.flush())
                .map_err(|e| io_err(path, e))
        }
        Target::Replace(p) => {
            let dir = match p.parent() {
                Some(d) if !d.as_os_str().is_empty() => d,
                _ => Path::new("."),
            };
            let name = p.file_name().and_then(|n| n.to_str()).unwrap_or("out");
            let mut tmp = tempfile::Builder::new()
                .prefix(&format!(".{name}."))
                .suffix(".tmp")
                .tempfile_in(dir)
                .map_err(|e| io_err(path, e))?;
            tmp.write_all(text.as_bytes())
                .and_then(|()| tmp.flush())
                .map_err(|e| io_err(path, e))?;
            if let Ok(old) = std::fs::metadata(&p) {
                std::fs::set_permissions(tmp.path(), old.permissions())
                    .map_err(|e| io_err(path, e))?;
            }
            tmp.persist(&p).map_err(|e| io_err(path, e.error))?;
            Ok(())
        }
    }
}

/// A file's identity for "is this the same file?": (device, inode) of what the path names
/// after following links, or, for a path that does not exist yet, its canonical directory
/// and name (so `d/../r.out` and `r.out` agree).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum FileId {
    /// An existing file or directory.
    Inode(u64, u64),
    /// A path that does not exist yet.
    Path(PathBuf),
}

impl FileId {
    /// The identity of `path` (see [`FileId`]); `None` where even the directory cannot be
    /// resolved (the write will then fail on its own, with its own message).
    ///
    /// # Example
    /// ```
    /// use hauv_report::FileId;
    /// let dir = tempfile::tempdir().unwrap();
    /// std::fs::create_dir(dir.path().join("d")).unwrap();
    /// let a = FileId::of(&dir.path().join("r.out"));
    /// let b = FileId::of(&dir.path().join("d/../r.out"));
    /// assert_eq!(a, b); // not yet there, still the same path
    /// std::fs::write(dir.path().join("r.out"), "").unwrap();
    /// assert_eq!(FileId::of(&dir.path().join("r.out")), FileId::of(&dir.path().join("d/../r.out")));
    /// ```
    pub fn of(path: &Path) -> Option<FileId> {
        use std::os::unix::fs::MetadataExt;
        if let Ok(m) = std::fs::metadata(path) {
            return Some(FileId::Inode(m.dev(), m.ino()));
        }
        // not there (or a dangling link): where it would be created
        let target = match resolve(path) {
            Ok(Target::Replace(p)) | Ok(Target::WriteThrough(p)) => p,
            Err(_) => path.to_path_buf(),
        };
        let abs = std::path::absolute(&target).ok()?;
        let dir = abs.parent()?;
        let name = abs.file_name()?;
        let dir = std::fs::canonicalize(dir).unwrap_or_else(|_| dir.to_path_buf());
        Some(FileId::Path(dir.join(name)))
    }
}

/// Refuses a command whose outputs name one of its inputs or each other: `flag` and path of
/// every input file, of every output file. Two paths are the same file when their
/// [`FileId`]s are equal (hard links, symbolic links and `..` included). The error names both
/// flags and the path.
///
/// # Example
/// ```
/// use std::path::Path;
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("p.json");
/// std::fs::write(&p, "{}").unwrap();
/// let err = hauv_report::check_distinct(&[("--params", &p)], &[("--json", &p)]).unwrap_err();
/// assert!(err.contains("--json") && err.contains("--params"), "{err}");
/// let other = dir.path().join("trim.json");
/// assert!(hauv_report::check_distinct(&[("--params", &p)], &[("--json", &other)]).is_ok());
/// ```
pub fn check_distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> Result<(), String> {
    let ids = |v: &[(&str, &Path)]| -> Vec<Option<FileId>> {
        v.iter().map(|(_, p)| FileId::of(p)).collect()
    };
    let (inp, out) = (ids(inputs), ids(outputs));
    for (i, (fo, po)) in outputs.iter().enumerate() {
        let Some(id) = &out[i] else { continue };
        for (j, (fi, _)) in inputs.iter().enumerate() {
            if inp[j].as_ref() == Some(id) {
                return Err(format!(
                    "{fo} names {}, which is also the input {fi}: writing it would destroy the input",
                    po.display()
                ));
            }
        }
        for (j, (fb, _)) in outputs.iter().enumerate().skip(i + 1) {
            if out[j].as_ref() == Some(id) {
                return Err(format!(
                    "{fo} and {fb} both name {}: they would overwrite each other",
                    po.display()
                ));
            }
        }
    }
    Ok(())
}

/// Refuses an output directory that would be replaced as a whole (`--out DIR --force`) while
/// it holds one of the inputs (or is one): replacing it would delete the input.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let m = dir.path().join("mission.json");
/// std::fs::write(&m, "{}").unwrap();
/// let err = hauv_report::check_not_inside(&[("--mission", &m)], ("--out", dir.path())).unwrap_err();
/// assert!(err.contains("--mission") && err.contains("--out"), "{err}");
/// ```
pub fn check_not_inside(inputs: &[(&str, &Path)], dir: (&str, &Path)) -> Result<(), String> {
    let Ok(d) = std::fs::canonicalize(dir.1) else {
        return Ok(()); // not there yet: it holds nothing
    };
    for (flag, p) in inputs {
        if let Ok(c) = std::fs::canonicalize(p)
            && c.starts_with(&d)
        {
            return Err(format!(
                "{} {} holds the input {flag} {}: replacing it would delete the input",
                dir.0,
                dir.1.display(),
                p.display()
            ));
        }
    }
    Ok(())
}
