//! `hauv verify [--samples N] [--seed S] [--json FILE] [--report FILE] [--html FILE] [--dir DIR]… [--only ID…]`

use super::{CliError, print_stdout};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Random samples per claim.
    #[arg(long, default_value_t = 2000)]
    samples: usize,
    /// Seed of the sampling (same seed, same report).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Hill-climbing steps per start when searching for a violation of an inequality.
    #[arg(long, default_value_t = 400)]
    search_steps: usize,
    /// Write the verdicts as a JSON array to FILE.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Write the Markdown verification report (table, errata, quasi-static gap) to FILE.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Write the HTML report (one self-contained page, the equations as MathML) to FILE.
    #[arg(long)]
    html: Option<PathBuf>,
    /// Read `*.hauv` transcriptions from these directories instead of the built-in ones.
    #[arg(long = "dir")]
    dirs: Vec<PathBuf>,
    /// Check only these claims (an ID, or a prefix such as `eq5` for eq5.*).
    #[arg(long, num_args = 1..)]
    only: Vec<String>,
    /// Work budget of one evaluation (one claim at one sample), in scalar operations.
    #[arg(long, default_value_t = hauv_verify::limits::DEFAULT_MAX_WORK)]
    max_work: u64,
    /// Work budget of the whole run (every claim at every sample), in scalar operations.
    #[arg(long, default_value_t = hauv_verify::limits::DEFAULT_MAX_RUN_WORK)]
    max_total_work: u64,
}

/// Most samples accepted: 10⁷ (the report uses 10⁴; the checker's time grows linearly).
const MAX_SAMPLES: usize = 10_000_000;

/// Most hill-climbing steps per start: 10⁶ (the default is 400).
const MAX_SEARCH_STEPS: usize = 1_000_000;

fn write(path: &std::path::Path, text: &str) -> Result<(), CliError> {
    hauv_report::write_file_atomic(path, text).map_err(|e| CliError::Output(e.to_string()))
}

pub fn run(args: &Args) -> Result<(), CliError> {
    // every `*.hauv` file of the --dir directories is an input no output may name
    let mut read: Vec<PathBuf> = Vec::new();
    for d in &args.dirs {
        if let Ok(rd) = std::fs::read_dir(d) {
            read.extend(
                rd.filter_map(|e| e.ok().map(|e| e.path()))
                    .filter(|p| p.extension().is_some_and(|x| x == "hauv")),
            );
        }
    }
    let inputs: Vec<(&str, Option<&std::path::Path>)> =
        read.iter().map(|p| ("--dir", Some(p.as_path()))).collect();
    super::distinct(
        &inputs,
        &[
            ("--json", args.json.as_deref()),
            ("--report", args.report.as_deref()),
            ("--html", args.html.as_deref()),
        ],
    )?;
    if args.samples > MAX_SAMPLES {
        return Err(CliError::Input(format!(
            "--samples: at most {MAX_SAMPLES}, found {}",
            args.samples
        )));
    }
    if args.search_steps > MAX_SEARCH_STEPS {
        return Err(CliError::Input(format!(
            "--search-steps: at most {MAX_SEARCH_STEPS}, found {}",
            args.search_steps
        )));
    }
    if args.max_work == 0 {
        return Err(CliError::Input("--max-work: expected at least 1".into()));
    }
    if args.max_total_work == 0 {
        return Err(CliError::Input(
            "--max-total-work: expected at least 1".into(),
        ));
    }
    // one run: the budgets of the flags, stopped by a signal; loading and checking share it
    let ctx = std::sync::Arc::new(hauv_verify::limits::RunContext::new(
        args.max_work,
        args.max_total_work,
        Some(crate::signals::stop_flag()),
    ));
    hauv_verify::limits::within(&ctx, || load_and_check(args))
}

fn load_and_check(args: &Args) -> Result<(), CliError> {
    let prog = if args.dirs.is_empty() {
        hauv_verify::builtin()
    } else {
        let dirs: Vec<&std::path::Path> = args.dirs.iter().map(|d| d.as_path()).collect();
        hauv_verify::load_dirs(&dirs)
    }
    .map_err(|e| CliError::Input(e.to_string()))?;
    for o in &args.only {
        if !prog
            .claims()
            .any(|(_, c)| c.id == *o || c.id.starts_with(&format!("{o}.")))
        {
            return Err(CliError::Input(format!("--only: no claim `{o}`")));
        }
    }
    if args.samples == 0 {
        return Err(CliError::Input("--samples: expected at least 1".into()));
    }
    let settings = hauv_verify::Settings {
        samples: args.samples,
        seed: args.seed,
        search_steps: args.search_steps,
        max_work: args.max_work,
        max_run_work: args.max_total_work,
    };
    let report = hauv_verify::run(&prog, &settings, &args.only);
    // the quasi-static gap is about the Fòlaga's model, so it joins the built-in report only
    let report = if args.dirs.is_empty() {
        report.with_quasi_static_gap()
    } else {
        report
    };
    if crate::signals::stopped() {
        return Err(CliError::Interrupted(
            "interrupted: no verdict is written".into(),
        ));
    }
    if report.cut_short {
        return Err(CliError::Input(format!(
            "the run exceeds the total work limit of {} operations (every claim at every sample; raise it with --max-total-work, or check fewer --samples): no verdict is written",
            args.max_total_work
        )));
    }
    if let Some(p) = &args.json {
        write(
            p,
            &serde_json::to_string_pretty(&report.json())
                .map_err(|e| CliError::Output(e.to_string()))?,
        )?;
    }
    if let Some(p) = &args.report {
        write(p, &hauv_report::verify::markdown(&report))?;
    }
    if let Some(p) = &args.html {
        write(p, &hauv_report::verify::html(&report, &prog))?;
    }
    print_stdout(&hauv_report::verify::table(&report))
}
