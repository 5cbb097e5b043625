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
}

/// Most samples accepted: 10⁷ (the report uses 10⁴; the checker's time grows linearly).
const MAX_SAMPLES: usize = 10_000_000;

/// Most hill-climbing steps per start: 10⁶ (the default is 400).
const MAX_SEARCH_STEPS: usize = 1_000_000;

fn write(path: &std::path::Path, text: &str) -> Result<(), CliError> {
    hauv_report::write_file_atomic(path, text).map_err(|e| CliError::Output(e.to_string()))
}

/// Two output flags naming one file would overwrite each other.
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    match (std::path::absolute(a), std::path::absolute(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => a == b,
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let outputs = [
        ("--json", &args.json),
        ("--report", &args.report),
        ("--html", &args.html),
    ];
    for (i, (fa, a)) in outputs.iter().enumerate() {
        for (fb, b) in &outputs[i + 1..] {
            if let (Some(a), Some(b)) = (a, b)
                && same_file(a, b)
            {
                return Err(CliError::Input(format!(
                    "{fa} and {fb} both name {}: they would overwrite each other",
                    a.display()
                )));
            }
        }
    }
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
    hauv_verify::limits::set_max_work(args.max_work);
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
    };
    let report = hauv_verify::run(&prog, &settings, &args.only);
    if crate::signals::stopped() {
        return Err(CliError::Interrupted(
            "interrupted: no verdict is written".into(),
        ));
    }
    if let Some(p) = &args.json {
        write(
            p,
            &serde_json::to_string_pretty(&report.json())
                .map_err(|e| CliError::Output(e.to_string()))?,
        )?;
    }
    if let Some(p) = &args.report {
        write(p, &report.markdown())?;
    }
    if let Some(p) = &args.html {
        write(p, &hauv_verify::html::html(&report, &prog))?;
    }
    print_stdout(&report.table())
}
