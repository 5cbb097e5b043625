//! `hauv campaign [--spec FILE] [--runs N] [--seed S] [--threads T] [--out DIR] [--shard K/N]
//! [--resume]` and `hauv campaign merge DIR… --out DIR`.

use super::CliError;
use hauv_campaign::{CampaignSpec, RunResult, RunsWriter, Shard, read_runs, summarise};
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
    },
}

/// What spec.json records: the resolved spec and the shard.
#[derive(serde::Serialize, serde::Deserialize, PartialEq)]
struct Resolved {
    spec: CampaignSpec,
    shard: Shard,
}

fn io(p: &Path) -> impl Fn(std::io::Error) -> CliError + '_ {
    move |e| CliError::Output(format!("{}: {e}", p.display()))
}

/// Creates `out` exclusively: of two campaigns into one new directory exactly one proceeds.
fn claim(out: &Path, hint: &str) -> Result<(), CliError> {
    match std::fs::create_dir(out) {
        Ok(()) => Ok(()),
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
        _ => Ok(Shard::ALL),
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    if let Some(Sub::Merge { dirs, out }) = &args.merge {
        return merge(dirs, out);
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
    let resolved = Resolved {
        spec: spec.clone(),
        shard,
    };
    let out = &args.out;
    let runs_path = out.join("runs.jsonl");
    let mut done: Vec<RunResult> = Vec::new();
    if args.resume {
        let prev: Resolved = hauv_model::from_json_file(&out.join("spec.json"))?;
        if prev != resolved {
            return Err(CliError::Input(format!(
                "{}: --resume with a different spec, seed, run count or shard than the campaign there",
                out.display()
            )));
        }
        if runs_path.exists() {
            let (runs, errors) = read_runs(&runs_path).map_err(io(&runs_path))?;
            for e in &errors {
                eprintln!(
                    "hauv: warning: {}: {e} (the run is redone)",
                    runs_path.display()
                );
            }
            done = runs;
        }
    } else {
        claim(out, "pass --resume to continue it, or choose another --out")?;
        write_file_atomic(
            &out.join("spec.json"),
            &serde_json::to_string_pretty(&resolved).expect("serialisable"),
        )
        .map_err(|e| CliError::Output(e.to_string()))?;
    }
    let finished: std::collections::BTreeSet<u64> = done.iter().map(|r| r.index).collect();
    let todo: Vec<u64> = (0..spec.runs as u64)
        .filter(|i| shard.owns(*i) && !finished.contains(i))
        .collect();
    let total = (0..spec.runs as u64).filter(|i| shard.owns(*i)).count() as u64;
    let writer = Mutex::new(RunsWriter::open(&runs_path).map_err(io(&runs_path))?);
    let failed_write = Mutex::new(None::<String>);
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
            if let Err(e) = writer.lock().expect("writer").append(&r) {
                *failed_write.lock().expect("flag") = Some(e.to_string());
            }
            bar.inc(1);
        },
    )
    .map_err(CliError::Failed)?;
    bar.finish_and_clear();
    if let Some(e) = failed_write.into_inner().expect("flag") {
        return Err(CliError::Output(format!("{}: {e}", runs_path.display())));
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
        write_file_atomic(
            &out.join("drift.json"),
            &serde_json::to_string_pretty(&d).expect("serialisable"),
        )
        .map_err(|e| CliError::Output(e.to_string()))?;
        d
    };
    finish(out, &spec, drift)
}

/// Reads runs.jsonl of `out`, writes the summary, figures, report and replays.
fn finish(
    out: &Path,
    spec: &CampaignSpec,
    drift: Vec<hauv_campaign::DriftSeries>,
) -> Result<(), CliError> {
    let runs_path = out.join("runs.jsonl");
    let (runs, errors) = read_runs(&runs_path).map_err(io(&runs_path))?;
    for e in &errors {
        eprintln!("hauv: warning: {}: {e} (left out)", runs_path.display());
    }
    let summary = summarise(&runs, drift);
    let put = |name: &str, text: &str| {
        write_file_atomic(&out.join(name), text).map_err(|e| CliError::Output(e.to_string()))
    };
    let json = serde_json::to_value(&summary).expect("serialisable");
    if let Some(field) = hauv_report::first_null(&json) {
        return Err(CliError::Failed(format!(
            "campaign.json: `{field}` is not a finite number"
        )));
    }
    put(
        "campaign.json",
        &serde_json::to_string_pretty(&json).expect("serialisable"),
    )?;
    let figures =
        hauv_report::campaign::campaign_figures(&runs, &summary).map_err(CliError::Failed)?;
    for (name, svg) in &figures {
        put(name, svg)?;
    }
    put(
        "report.html",
        &hauv_report::campaign::campaign_html(&summary, &figures, spec.seed),
    )?;
    // the resolved mission of every run the report names, for `hauv simulate --mission`
    let mut named: Vec<u64> = summary
        .exceeds_printed
        .iter()
        .chain(&summary.never_inside)
        .chain(&summary.eq16_violating_paper_law)
        .chain(&summary.eq16_violating_mdot_law)
        .chain(&summary.failed)
        .chain(&summary.exceeds_level)
        .copied()
        .collect();
    named.sort_unstable();
    named.dedup();
    if !named.is_empty() {
        std::fs::create_dir_all(out.join("replays")).map_err(io(out))?;
    }
    for i in named.iter().take(1000) {
        let m = hauv_campaign::draw::draw_mission(spec, spec.seed, *i);
        put(
            &format!("replays/run-{i}.json"),
            &serde_json::to_string_pretty(&m).expect("serialisable"),
        )?;
    }
    let t = &summary.tightness.printed;
    let msg = match t {
        Some(d) => format!(
            "{} runs ({} measured): sup‖z‖ inside φ/ϱ as printed in {} of them; tightness median {:.4}, worst {:.4}\nwrote {}",
            summary.runs,
            summary.measured,
            summary.measured - summary.exceeds_printed.len(),
            d.median,
            d.max,
            out.display()
        ),
        None => format!(
            "{} runs, none measured\nwrote {}",
            summary.runs,
            out.display()
        ),
    };
    super::print_stdout(&msg)
}

fn merge(dirs: &[PathBuf], out: &Path) -> Result<(), CliError> {
    let mut spec: Option<CampaignSpec> = None;
    let mut all: std::collections::BTreeMap<u64, RunResult> = Default::default();
    let mut drift = Vec::new();
    for d in dirs {
        let r: Resolved = hauv_model::from_json_file(&d.join("spec.json"))?;
        match &spec {
            None => spec = Some(r.spec.clone()),
            Some(s) if *s != r.spec => {
                return Err(CliError::Input(format!(
                    "{}: a different campaign spec than {}",
                    d.display(),
                    dirs[0].display()
                )));
            }
            _ => {}
        }
        let p = d.join("runs.jsonl");
        let (runs, errors) = read_runs(&p).map_err(io(&p))?;
        for e in &errors {
            eprintln!(
                "hauv: warning: {}: {e} (left out of the merge)",
                p.display()
            );
        }
        for r in runs {
            all.entry(r.index).or_insert(r);
        }
        let dp = d.join("drift.json");
        if drift.is_empty() && dp.exists() {
            drift = hauv_model::from_json_file(&dp)?;
        }
    }
    let spec = spec.ok_or_else(|| CliError::Input("merge: no directory".into()))?;
    claim(out, "choose another --out")?;
    let resolved = Resolved {
        spec: spec.clone(),
        shard: Shard::ALL,
    };
    write_file_atomic(
        &out.join("spec.json"),
        &serde_json::to_string_pretty(&resolved).expect("serialisable"),
    )
    .map_err(|e| CliError::Output(e.to_string()))?;
    let lines: String = all
        .values()
        .map(|r| serde_json::to_string(r).expect("serialisable") + "\n")
        .collect();
    write_file_atomic(&out.join("runs.jsonl"), &lines)
        .map_err(|e| CliError::Output(e.to_string()))?;
    if !drift.is_empty() {
        write_file_atomic(
            &out.join("drift.json"),
            &serde_json::to_string_pretty(&drift).expect("serialisable"),
        )
        .map_err(|e| CliError::Output(e.to_string()))?;
    }
    finish(out, &spec, drift)
}
