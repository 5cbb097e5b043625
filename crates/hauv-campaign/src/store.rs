//! A campaign directory on disk, as a library: what a Slurm array or a Python driver needs to
//! start, resume and merge campaigns without the `hauv` binary (which keeps only its flags,
//! messages on the terminal and exit codes).
//!
//! A directory holds
//! - [`SPEC_FILE`] (`spec.json`): the resolved spec and the shard ([`ShardSpec`]), written once
//!   when the directory is claimed; resuming and merging compare against it;
//! - [`RUNS_FILE`] (`runs.jsonl`): one line per finished run ([`crate::runs`]), appended and
//!   flushed at once;
//! - [`DRIFT_FILE`] (`drift.json`, shard 0 only): the long station keepings
//!   ([`crate::campaign::drift_runs`]);
//! - the derived files (`campaign.json`, the figures, `report.html`, `replays/`), rewritten
//!   from the runs whenever the campaign finishes or is merged.

use crate::analyse::RunResult;
use crate::campaign::{DriftSeries, Shard};
use crate::runs::{LineError, Owner, RunsRead, compact, read_runs_of};
use crate::spec::CampaignSpec;
use crate::summary::CampaignSummary;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The resolved spec and shard of a campaign directory.
pub const SPEC_FILE: &str = "spec.json";
/// The finished runs, one JSON line each.
pub const RUNS_FILE: &str = "runs.jsonl";
/// The parameter-drift series of shard 0.
pub const DRIFT_FILE: &str = "drift.json";
/// Most runs of one campaign that get a replay file (`replays/run-<i>.json`): the report names
/// at most this many.
pub const MAX_REPLAYS: usize = 1000;

/// Why a campaign directory cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StoreError {
    /// The directories, their `spec.json` or their files are not what the operation needs
    /// (the user's input: `hauv` exits 2).
    #[error("{0}")]
    Input(String),
    /// A file could not be written (`hauv` exits 3).
    #[error("{0}")]
    Output(String),
}

impl From<hauv_model::InputError> for StoreError {
    fn from(e: hauv_model::InputError) -> Self {
        StoreError::Input(e.to_string())
    }
}

/// What `spec.json` records: the spec with every override applied, and the shard the
/// directory runs. Two directories are one campaign's shards when their specs are equal and
/// their shards share a count.
///
/// # Example
/// ```
/// use hauv_campaign::store::ShardSpec;
/// use hauv_campaign::{CampaignSpec, Shard};
/// let dir = tempfile::tempdir().unwrap();
/// let s = ShardSpec { spec: CampaignSpec::default(), shard: Shard { k: 1, count: 4 } };
/// std::fs::write(dir.path().join("spec.json"), s.to_json()).unwrap();
/// assert_eq!(ShardSpec::read(dir.path()).unwrap(), s);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardSpec {
    /// The resolved spec.
    pub spec: CampaignSpec,
    /// Which runs the directory holds.
    pub shard: Shard,
}

impl ShardSpec {
    /// Reads `dir`'s `spec.json`.
    pub fn read(dir: &Path) -> Result<Self, StoreError> {
        Ok(hauv_model::from_json_file(&dir.join(SPEC_FILE))?)
    }

    /// The text of `spec.json` (pretty-printed JSON).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a spec and a shard serialise")
    }

    /// Which run indices the directory's runs.jsonl may hold.
    pub fn owner(&self) -> Owner {
        Owner {
            runs: self.spec.runs as u64,
            shard: self.shard,
        }
    }

    /// The runs the shard owns, in order.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::store::ShardSpec;
    /// use hauv_campaign::{CampaignSpec, Shard};
    /// let spec = CampaignSpec { runs: 10, ..CampaignSpec::default() };
    /// let s = ShardSpec { spec, shard: Shard { k: 1, count: 4 } };
    /// assert_eq!(s.owned().collect::<Vec<_>>(), [1, 5, 9]);
    /// ```
    pub fn owned(&self) -> impl Iterator<Item = u64> + '_ {
        (0..self.spec.runs as u64).filter(|i| self.shard.owns(*i))
    }
}

/// The runs of `shard` (of a campaign of `runs`) that have no result in `have`, in order.
///
/// # Example
/// ```
/// use hauv_campaign::{Shard, store::missing_runs};
/// assert_eq!(missing_runs(&[], 5, Shard { k: 0, count: 2 }), [0, 2, 4]);
/// ```
pub fn missing_runs(have: &[RunResult], runs: u64, shard: Shard) -> Vec<u64> {
    let have: BTreeSet<u64> = have.iter().map(|r| r.index).collect();
    (0..runs)
        .filter(|i| shard.owns(*i) && !have.contains(i))
        .collect()
}

/// What [`resume`] found in a directory.
#[derive(Debug, Clone, PartialEq)]
pub struct Resumed {
    /// The runs.jsonl read with the directory's [`ShardSpec::owner`] (empty when there is no
    /// runs.jsonl yet).
    pub read: RunsRead,
    /// Whether runs.jsonl was rewritten with one good line per run (it had unreadable or
    /// repeated lines).
    pub compacted: bool,
}

/// Opens the campaign in `dir` to continue it as `expected`: its `spec.json` must be equal to
/// `expected` (the same spec, seed, run count and shard), and its runs.jsonl is read and, when
/// it has bad or repeated lines, rewritten atomically with one good line per run, so that a bad
/// line is reported once and no number of them can hide the runs appended later. `on_bad_line`
/// sees each unreadable line listed ([`crate::runs::MAX_BAD_LINES`] at most) before the rewrite.
///
/// # Example
/// ```
/// use hauv_campaign::store::{ShardSpec, resume};
/// use hauv_campaign::{CampaignSpec, Shard};
/// let dir = tempfile::tempdir().unwrap();
/// let s = ShardSpec { spec: CampaignSpec::default(), shard: Shard::ALL };
/// std::fs::write(dir.path().join("spec.json"), s.to_json()).unwrap();
/// std::fs::write(dir.path().join("runs.jsonl"), "garbage\n").unwrap();
/// let mut bad = Vec::new();
/// let r = resume(dir.path(), &s, &mut |e| bad.push(e.line)).unwrap();
/// assert!(r.read.runs.is_empty() && r.compacted && bad == [1]);
/// assert_eq!(std::fs::read_to_string(dir.path().join("runs.jsonl")).unwrap(), "");
/// // another seed is another campaign
/// let other = ShardSpec { spec: CampaignSpec { seed: 8, ..CampaignSpec::default() }, ..s };
/// assert!(resume(dir.path(), &other, &mut |_| {}).is_err());
/// ```
pub fn resume(
    dir: &Path,
    expected: &ShardSpec,
    on_bad_line: &mut dyn FnMut(&LineError),
) -> Result<Resumed, StoreError> {
    if ShardSpec::read(dir)? != *expected {
        return Err(StoreError::Input(format!(
            "{}: --resume with a different spec, seed, run count or shard than the campaign there",
            dir.display()
        )));
    }
    let path = dir.join(RUNS_FILE);
    if !path.exists() {
        return Ok(Resumed {
            read: RunsRead::default(),
            compacted: false,
        });
    }
    let read = read_runs_of(&path, Some(expected.owner()))
        .map_err(|e| StoreError::Input(format!("{}: {e}", path.display())))?;
    read.errors.iter().for_each(&mut *on_bad_line);
    let compacted = read.bad_lines > 0 || read.duplicates > 0;
    if compacted {
        compact(&path, &read.runs)
            .map_err(|e| StoreError::Output(format!("{}: {e}", path.display())))?;
    }
    Ok(Resumed { read, compacted })
}

/// Most drift series a drift.json may hold (a campaign writes three).
pub const MAX_DRIFT_SERIES: usize = 16;
/// Most points of one drift series (a campaign writes one every 30 s: 24 h is 2880).
pub const MAX_DRIFT_POINTS: usize = 100_000;

/// Reads a drift.json as a campaign writes it: at most [`MAX_DRIFT_SERIES`] series of finite
/// numbers within what a station keeping can produce (t within a day, ‖β‖ and the error below
/// 10¹²), so that a hand-edited file cannot blow up the figure's axes.
///
/// # Example
/// ```
/// let dir = tempfile::tempdir().unwrap();
/// let p = dir.path().join("drift.json");
/// std::fs::write(&p, r#"[{"law": "paper", "beta_norm": [[0, 1], [90000, 1]], "max_position_error": 0.1}]"#).unwrap();
/// let e = hauv_campaign::store::read_drift(&p).unwrap_err();
/// assert!(e.to_string().ends_with("[0].beta_norm[1]: t = 90000 s is outside 0 … 86400 s"));
/// ```
pub fn read_drift(path: &Path) -> Result<Vec<DriftSeries>, StoreError> {
    let d: Vec<DriftSeries> = hauv_model::from_json_file(path)?;
    let bad = |what: String| StoreError::Input(format!("{}: {what}", path.display()));
    if d.len() > MAX_DRIFT_SERIES {
        return Err(bad(format!(
            "expected at most {MAX_DRIFT_SERIES} series, found {}",
            d.len()
        )));
    }
    for (k, s) in d.iter().enumerate() {
        if s.beta_norm.len() > MAX_DRIFT_POINTS {
            return Err(bad(format!(
                "[{k}].beta_norm: at most {MAX_DRIFT_POINTS} points, found {}",
                s.beta_norm.len()
            )));
        }
        for (j, (t, b)) in s.beta_norm.iter().enumerate() {
            if !(t.is_finite() && (0.0..=86_400.0).contains(t)) {
                return Err(bad(format!(
                    "[{k}].beta_norm[{j}]: t = {} s is outside 0 … 86400 s",
                    hauv_model::fmt_num(*t)
                )));
            }
            if !(b.is_finite() && (0.0..=1e12).contains(b)) {
                return Err(bad(format!(
                    "[{k}].beta_norm[{j}]: ‖β‖ = {} is outside 0 … 1e12",
                    hauv_model::fmt_num(*b)
                )));
            }
        }
        let e = s.max_position_error;
        if !(e.is_finite() && (0.0..=1e12).contains(&e)) {
            return Err(bad(format!(
                "[{k}].max_position_error: {} is outside 0 … 1e12 m",
                hauv_model::fmt_num(e)
            )));
        }
    }
    Ok(d)
}

/// The shards of one campaign read together by [`merge_shards`].
#[derive(Debug, Clone, PartialEq)]
pub struct Merged {
    /// The campaign's spec (every shard's).
    pub spec: CampaignSpec,
    /// The shard count the directories share.
    pub count: u64,
    /// The shards given, each with its directory.
    pub shards: BTreeMap<u64, PathBuf>,
    /// Every readable run, by index.
    pub runs: Vec<RunResult>,
    /// Shard 0's drift series (empty when shard 0 is absent or has none).
    pub drift: Vec<DriftSeries>,
    /// Unreadable lines over all the shards' runs.jsonl.
    pub unreadable: usize,
    /// The campaign's runs with no result: of an absent shard, unfinished, or on a bad line.
    pub missing: Vec<u64>,
}

impl Merged {
    /// The shards of the count that were not given, as `k/N`.
    pub fn absent_shards(&self) -> Vec<String> {
        (0..self.count)
            .filter(|k| !self.shards.contains_key(k))
            .map(|k| format!("{k}/{}", self.count))
            .collect()
    }

    /// What is missing, in words (`None` when every run is there): how many runs, the first
    /// ten, the shards not given, the unreadable lines.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::store::Merged;
    /// let m = Merged {
    ///     spec: hauv_campaign::CampaignSpec { runs: 4, ..Default::default() },
    ///     count: 2,
    ///     shards: [(0, "a".into())].into(),
    ///     runs: vec![],
    ///     drift: vec![],
    ///     unreadable: 0,
    ///     missing: vec![1, 3],
    /// };
    /// assert_eq!(m.incomplete().unwrap(), "2 of 4 runs missing (runs 1, 3); shards not given: 1/2");
    /// ```
    pub fn incomplete(&self) -> Option<String> {
        if self.missing.is_empty() {
            return None;
        }
        let absent = self.absent_shards();
        let first: Vec<String> = self
            .missing
            .iter()
            .take(10)
            .map(|i| i.to_string())
            .collect();
        Some(format!(
            "{} of {} runs missing (runs {}{}){}{}",
            self.missing.len(),
            self.spec.runs,
            first.join(", "),
            if self.missing.len() > 10 { ", …" } else { "" },
            if absent.is_empty() {
                String::new()
            } else {
                format!("; shards not given: {}", absent.join(", "))
            },
            if self.unreadable > 0 {
                format!("; {} unreadable line(s)", self.unreadable)
            } else {
                String::new()
            }
        ))
    }

    /// The merged campaign's `spec.json`: the spec, as one shard.
    pub fn shard_spec(&self) -> ShardSpec {
        ShardSpec {
            spec: self.spec.clone(),
            shard: Shard::ALL,
        }
    }
}

/// Reads the shard directories of one campaign: their `spec.json` must hold the same spec and
/// shard count and no shard may come twice (the first disagreement is the error, naming both
/// directories). Each runs.jsonl is read with its shard's owner; `on_bad_line` sees each
/// unreadable line listed (with its file), which is left out. Runs missing from the result are
/// listed in [`Merged::missing`], not an error: whether an incomplete merge is acceptable is
/// the caller's choice ([`Merged::incomplete`] says what is missing). The directories must be
/// distinct (the caller checks identity: the same directory by two paths counts its runs
/// twice).
///
/// # Example
/// ```
/// use hauv_campaign::store::{ShardSpec, merge_shards};
/// use hauv_campaign::{CampaignSpec, Shard};
/// let root = tempfile::tempdir().unwrap();
/// let spec = CampaignSpec { runs: 4, ..CampaignSpec::default() };
/// let a = root.path().join("a");
/// std::fs::create_dir(&a).unwrap();
/// let s = ShardSpec { spec, shard: Shard { k: 0, count: 2 } };
/// std::fs::write(a.join("spec.json"), s.to_json()).unwrap();
/// std::fs::write(a.join("runs.jsonl"), "").unwrap();
/// let m = merge_shards(&[a], &mut |_, _| {}).unwrap();
/// assert_eq!(m.missing, [0, 1, 2, 3]); // no run of shard 0 finished; shard 1 absent
/// assert_eq!(m.absent_shards(), ["1/2"]);
/// ```
pub fn merge_shards(
    dirs: &[PathBuf],
    on_bad_line: &mut dyn FnMut(&Path, &LineError),
) -> Result<Merged, StoreError> {
    let mut spec: Option<CampaignSpec> = None;
    let mut count: Option<u64> = None;
    let mut shards: BTreeMap<u64, PathBuf> = BTreeMap::new();
    let mut all: BTreeMap<u64, RunResult> = BTreeMap::new();
    let mut drift = Vec::new();
    let mut unreadable = 0;
    for d in dirs {
        let r = ShardSpec::read(d)?;
        match &spec {
            None => spec = Some(r.spec.clone()),
            Some(s) if *s != r.spec => {
                return Err(StoreError::Input(format!(
                    "{}: a different campaign spec than {}",
                    d.display(),
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        match count {
            None => count = Some(r.shard.count),
            Some(n) if n != r.shard.count => {
                return Err(StoreError::Input(format!(
                    "{}: shard {}/{}, but {} is one of {n} shards: the shards of one campaign share N",
                    d.display(),
                    r.shard.k,
                    r.shard.count,
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        if let Some(first) = shards.insert(r.shard.k, d.clone()) {
            return Err(StoreError::Input(format!(
                "{} and {} are both shard {}/{}",
                first.display(),
                d.display(),
                r.shard.k,
                r.shard.count
            )));
        }
        let p = d.join(RUNS_FILE);
        let read = read_runs_of(&p, Some(r.owner()))
            .map_err(|e| StoreError::Input(format!("{}: {e}", p.display())))?;
        for e in &read.errors {
            on_bad_line(&p, e);
        }
        unreadable += read.bad_lines;
        for run in read.runs {
            // shards own disjoint runs, so no run comes twice
            all.insert(run.index, run);
        }
        let dp = d.join(DRIFT_FILE);
        if r.shard.k == 0 && dp.exists() {
            drift = read_drift(&dp)?;
        }
    }
    let spec = spec.ok_or_else(|| StoreError::Input("merge: no directory".into()))?;
    let runs: Vec<RunResult> = all.into_values().collect();
    let missing = missing_runs(&runs, spec.runs as u64, Shard::ALL);
    Ok(Merged {
        spec,
        count: count.unwrap_or(1),
        shards,
        runs,
        drift,
        unreadable,
        missing,
    })
}

/// The text of a runs.jsonl holding `runs`, one line each in the given order.
pub fn runs_jsonl(runs: &[RunResult]) -> String {
    runs.iter()
        .map(|r| crate::runs::run_line(r).expect("a run serialises"))
        .collect()
}

/// The runs the report names (exceeding the printed bound, never inside, violating Eq. 16
/// under either law, failed, exceeding the level-set radius, unanalysable), each once, in
/// order, at most [`MAX_REPLAYS`]: those that get a `replays/run-<i>.json` for
/// `hauv simulate --mission`.
pub fn replayed_runs(summary: &CampaignSummary) -> Vec<u64> {
    let mut named: Vec<u64> = summary
        .exceeds_printed
        .iter()
        .chain(&summary.never_inside)
        .chain(&summary.eq16_violating_paper_law)
        .chain(&summary.eq16_violating_mdot_law)
        .chain(&summary.failed)
        .chain(&summary.exceeds_level)
        .chain(&summary.unanalysable)
        .copied()
        .collect();
    named.sort_unstable();
    named.dedup();
    named.truncate(MAX_REPLAYS);
    named
}
