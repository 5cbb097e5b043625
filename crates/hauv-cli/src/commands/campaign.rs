//! `hauv campaign [--spec FILE] [--runs N] [--seed S] [--threads T] [--out DIR] [--shard K/N]
//! [--resume]` and `hauv campaign merge DIR… --out DIR`.

use super::CliError;
use hauv_campaign::store::{self, ShardSpec, StoreError};
use hauv_campaign::{CampaignSpec, RunResult, RunsWriter, Shard, read_runs_of, summarise};
use hauv_report::write_file_atomic;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Mutex;

#[derive(clap::Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct Args {
    #[command(subcommand)]
    merge: Option<Sub>,
    /// Campaign spec (JSON); default: the built-in spec (every range with its reason).
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Number of runs (overrides the spec's).
    #[arg(long)]
    runs: Option<usize>,
    /// Campaign seed (overrides the spec's); run i uses ChaCha8 on stream i.
    #[arg(long)]
    seed: Option<u64>,
    /// Worker threads (results do not depend on it).
    #[arg(long, default_value_t = 2)]
    threads: usize,
    /// Output directory (claimed; runs.jsonl grows there run by run).
    #[arg(long, default_value = "hauv-campaign")]
    out: PathBuf,
    /// Run only the runs i with i mod N = K (0 ≤ K < N); default from SLURM_ARRAY_TASK_ID and
    /// SLURM_ARRAY_TASK_COUNT when set.
    #[arg(long)]
    shard: Option<String>,
    /// Continue a campaign in an existing --out (same spec), skipping the finished runs.
    #[arg(long)]
    resume: bool,
    /// Skip the three long parameter-drift runs.
    #[arg(long)]
    no_drift: bool,
}

#[derive(clap::Subcommand)]
enum Sub {
    /// Combine the runs.jsonl of shard directories into one campaign.
    Merge {
        /// Shard directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory of the merged campaign.
        #[arg(long, default_value = "hauv-campaign")]
        out: PathBuf,
        /// Merge even when runs are missing (a shard absent or unfinished); they are listed in
        /// campaign.json's `missing` and on stderr. Without it an incomplete merge exits 2.
        #[arg(long)]
        allow_incomplete: bool,
    },
}

fn io(p: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Output(format!("{}: {e}", p.display()))
}

/// An input file that cannot be read is the user's input: exit 2.
fn input_io(p: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Input(format!("{}: {e}", p.display()))
}

impl From<StoreError> for CliError {
    fn from(e: StoreError) -> Self {
        match e {
            StoreError::Input(m) => CliError::Input(m),
            StoreError::Output(m) => CliError::Output(m),
        }
    }
}

fn report(e: hauv_report::ReportError) -> CliError {
    match e {
        hauv_report::ReportError::Exists { .. } => CliError::Input(e.to_string()),
        hauv_report::ReportError::NonFinite { .. } => CliError::Failed(e.to_string()),
        _ => CliError::Output(e.to_string()),
    }
}

/// Creates `out` exclusively: of two campaigns into one new directory exactly one proceeds.
fn claim(out: &Path, hint: &str) -> Result<(), CliError> {
    match std::fs::create_dir(out) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && !out.is_dir() => Err(
            CliError::Output(format!("{}: exists and is not a directory", out.display())),
        ),
        Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => Err(CliError::Input(format!(
            "{}: already exists; {hint}",
            out.display()
        ))),
        Err(e) => Err(io(out)(e)),
    }
}

fn shard_of(args: &Args) -> Result<Shard, CliError> {
    if let Some(s) = &args.shard {
        return Shard::parse(s).map_err(|e| CliError::Input(format!("--shard: {e}")));
    }
    match (
        std::env::var("SLURM_ARRAY_TASK_ID"),
        std::env::var("SLURM_ARRAY_TASK_COUNT"),
    ) {
        (Ok(k), Ok(n)) => Shard::parse(&format!("{k}/{n}")).map_err(|e| {
            CliError::Input(format!(
                "SLURM_ARRAY_TASK_ID/COUNT: {e} (use --array=0-(N-1))"
            ))
        }),
        (Ok(k), Err(_)) => Err(CliError::Input(format!(
            "SLURM_ARRAY_TASK_ID is {k} but SLURM_ARRAY_TASK_COUNT is not set: not an array of \
             shards this command can place (pass --shard K/N, or submit with --array=0-(N-1))"
        ))),
        _ => Ok(Shard::ALL),
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if let Some(Sub::Merge {
        dirs,
        out,
        allow_incomplete,
    }) = &args.merge
    {
        return merge(dirs, out, *allow_incomplete);
    }
    let mut spec = match &args.spec {
        Some(p) => CampaignSpec::from_file(p)?,
        None => CampaignSpec::default(),
    };
    if let Some(n) = args.runs {
        spec.runs = n;
    }
    if let Some(s) = args.seed {
        spec.seed = s;
    }
    let spec = spec.validated("campaign spec (after --runs/--seed)")?;
    if args.threads == 0 || args.threads > 256 {
        return Err(CliError::Input(format!(
            "--threads: expected 1 … 256, found {}",
            args.threads
        )));
    }
    let shard = shard_of(args)?;
    let resolved = ShardSpec {
        spec: spec.clone(),
        shard,
    };
    let out = &args.out;
    let runs_path = out.join(store::RUNS_FILE);
    let mut done: Vec<RunResult> = Vec::new();
    if args.resume {
        let resumed = store::resume(out, &resolved, &mut |e| {
            eprintln!(
                "hauv: warning: {}: {e} (the run is redone)",
                runs_path.display()
            )
        })?;
        let read = resumed.read;
        if resumed.compacted {
            eprintln!(
                "hauv: {}: rewritten with the {} good line(s) ({} unreadable, {} repeated removed)",
                runs_path.display(),
                read.runs.len(),
                read.bad_lines,
                read.duplicates
            );
        }
        done = read.runs;
    } else {
        claim(out, "pass --resume to continue it, or choose another --out")?;
        write_file_atomic(&out.join(store::SPEC_FILE), &resolved.to_json())
            .map_err(|e| CliError::Output(e.to_string()))?;
    }
    let finished: std::collections::BTreeSet<u64> = done.iter().map(|r| r.index).collect();
    let todo: Vec<u64> = resolved.owned().filter(|i| !finished.contains(i)).collect();
    let total = resolved.owned().count() as u64;
    let writer = Mutex::new(RunsWriter::open(&runs_path).map_err(io(&runs_path))?);
    let failed_write = Mutex::new(None::<String>);
    let finished = std::sync::atomic::AtomicUsize::new(0);
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} runs, {per_sec}, ETA {eta}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(format!("campaign (shard {}/{})", shard.k, shard.count));
    bar.set_position(total - todo.len() as u64);
    let params = hauv_model::ValidParams::folaga();
    let stop = crate::signals::stop_flag();
    hauv_campaign::run_indices(
        &spec,
        spec.seed,
        &todo,
        &params,
        args.threads,
        stop,
        &|r, _| {
            finished.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
            let mut failed = failed_write.lock().expect("flag");
            if failed.is_some() {
                return; // the first failed append stopped the campaign
            }
            if let Err(e) = writer.lock().expect("writer").append(&r) {
                *failed = Some(e.to_string());
                // stop at once: a campaign that cannot record its runs must not fly them
                stop.store(true, std::sync::atomic::Ordering::SeqCst);
            }
            bar.inc(1);
        },
    )
    .map_err(CliError::Failed)?;
    bar.finish_and_clear();
    if let Some(e) = failed_write.into_inner().expect("flag") {
        return Err(CliError::Output(format!(
            "{}: {e}; the campaign stopped at the first run it could not record, after {} of the {} runs to do (the runs before it are kept; continue with --resume)",
            runs_path.display(),
            finished.load(std::sync::atomic::Ordering::SeqCst),
            todo.len()
        )));
    }
    if crate::signals::stopped() {
        return Err(CliError::Interrupted(format!(
            "interrupted: the finished runs are in {}; continue with --resume",
            runs_path.display()
        )));
    }
    let drift = if args.no_drift || shard.k != 0 {
        Vec::new()
    } else {
        let d = hauv_campaign::drift_runs(&spec, &params, stop);
        if crate::signals::stopped() {
            return Err(CliError::Interrupted(format!(
                "interrupted during the parameter-drift runs: every campaign run is in {}; \
                 drift.json and the report are not written (continue with --resume)",
                runs_path.display()
            )));
        }
        d
    };
    let read = read_runs_of(&runs_path, Some(resolved.owner())).map_err(input_io(&runs_path))?;
    for e in &read.errors {
        eprintln!("hauv: warning: {}: {e} (left out)", runs_path.display());
    }
    let mut staged = hauv_report::StagedFiles::new(out).map_err(report)?;
    if !drift.is_empty() {
        staged
            .write(
                store::DRIFT_FILE,
                &serde_json::to_string_pretty(&drift).expect("serialisable"),
            )
            .map_err(report)?;
    }
    let missing = store::missing_runs(&read.runs, spec.runs as u64, shard);
    let summary = finish(
        &mut staged,
        &spec,
        read.runs,
        read.bad_lines,
        missing,
        drift,
        &params,
    )?;
    staged.commit().map_err(report)?;
    super::print_stdout(&headline(&summary, out))
}

/// What the command prints when it is done: the summary's headline (every run counted).
fn headline(summary: &hauv_campaign::CampaignSummary, out: &Path) -> String {
    let mut extra = String::new();
    if summary.unreadable_lines > 0 {
        extra += &format!("; {} unreadable line(s)", summary.unreadable_lines);
    }
    format!("{}{extra}\nwrote {}", summary.headline(), out.display())
}

/// The summary, figures, report and replays of a campaign, staged into `sink` (renamed into
/// place together by the caller). Checks the stop flag between outputs: an interrupt leaves
/// the previous set untouched.
fn finish(
    sink: &mut dyn Sink,
    spec: &CampaignSpec,
    runs: Vec<RunResult>,
    unreadable_lines: usize,
    missing: Vec<u64>,
    drift: Vec<hauv_campaign::DriftSeries>,
    params: &hauv_model::VehicleParams,
) -> Result<hauv_campaign::CampaignSummary, CliError> {
    let interrupted = || {
        CliError::Interrupted(
            "interrupted while writing the summary: nothing of it is written (the runs are kept)"
                .into(),
        )
    };
    let mut summary = summarise(&runs, drift);
    summary.missing = missing;
    summary.unreadable_lines = unreadable_lines;
    let json = serde_json::to_value(&summary).expect("serialisable");
    if let Some(field) = hauv_report::first_null(&json) {
        return Err(CliError::Failed(format!(
            "campaign.json: `{field}` is not a finite number"
        )));
    }
    sink.put(
        "campaign.json",
        &serde_json::to_string_pretty(&json).expect("serialisable"),
    )?;
    let figures =
        hauv_report::campaign::campaign_figures(&runs, &summary).map_err(CliError::Failed)?;
    for (name, svg) in &figures {
        if crate::signals::stopped() {
            return Err(interrupted());
        }
        sink.put(name, svg)?;
    }
    sink.put(
        "report.html",
        &hauv_report::campaign::campaign_html(&summary, &figures, spec.seed),
    )?;
    // the resolved mission of every run the report names, for `hauv simulate --mission`
    for i in &store::replayed_runs(&summary) {
        if crate::signals::stopped() {
            return Err(interrupted());
        }
        let m = hauv_campaign::draw::resolved_mission(spec, spec.seed, *i, params);
        sink.put(
            &format!("replays/run-{i}.json"),
            &serde_json::to_string_pretty(&m).expect("serialisable"),
        )?;
    }
    if crate::signals::stopped() {
        return Err(interrupted());
    }
    Ok(summary)
}

/// Where a campaign's derived files go: a whole new directory (merge) or the staged files of
/// an existing one (campaign).
trait Sink {
    fn put(&mut self, name: &str, text: &str) -> Result<(), CliError>;
}

impl Sink for hauv_report::StagedFiles {
    fn put(&mut self, name: &str, text: &str) -> Result<(), CliError> {
        self.write(name, text).map_err(report)
    }
}

impl Sink for hauv_report::OutputDir {
    fn put(&mut self, name: &str, text: &str) -> Result<(), CliError> {
        self.write(name, text).map_err(report)
    }
}

fn merge(dirs: &[PathBuf], out: &Path, allow_incomplete: bool) -> Result<(), CliError> {
    // the same directory named twice (by any path) would count its runs twice
    let mut ids: Vec<(hauv_report::FileId, &PathBuf)> = Vec::new();
    for d in dirs {
        if !d.is_dir() {
            return Err(CliError::Input(format!(
                "{}: not a campaign directory",
                d.display()
            )));
        }
        if let Some(id) = hauv_report::FileId::of(d) {
            if let Some((_, first)) = ids.iter().find(|(i, _)| *i == id) {
                return Err(CliError::Input(format!(
                    "{} and {} are the same directory",
                    first.display(),
                    d.display()
                )));
            }
            ids.push((id, d));
        }
    }
    let merged = store::merge_shards(dirs, &mut |p, e| {
        eprintln!(
            "hauv: warning: {}: {e} (left out of the merge)",
            p.display()
        )
    })?;
    if let Some(what) = merged.incomplete() {
        if !allow_incomplete {
            return Err(CliError::Input(format!(
                "merge: the campaign is incomplete: {what} (finish the shards with --resume, or pass --allow-incomplete)"
            )));
        }
        eprintln!("hauv: warning: merge: {what}; listed in campaign.json's `missing`");
    }
    let mut dir = hauv_report::OutputDir::claim(out, false).map_err(report)?;
    dir.put(store::SPEC_FILE, &merged.shard_spec().to_json())?;
    dir.put(store::RUNS_FILE, &store::runs_jsonl(&merged.runs))?;
    if !merged.drift.is_empty() {
        dir.put(
            store::DRIFT_FILE,
            &serde_json::to_string_pretty(&merged.drift).expect("serialisable"),
        )?;
    }
    // campaigns fly the built-in Fòlaga (the replays are resolved on it)
    let params = hauv_model::ValidParams::folaga();
    let summary = finish(
        &mut dir,
        &merged.spec,
        merged.runs,
        merged.unreadable,
        merged.missing,
        merged.drift,
        &params,
    )?;
    dir.commit().map_err(report)?;
    super::print_stdout(&headline(&summary, out))
}
