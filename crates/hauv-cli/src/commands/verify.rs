//! `hauv verify [--samples N] [--seed S] [--json FILE] [--report FILE] [--dir DIR]… [--only ID…]`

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
    /// Read `*.hauv` transcriptions from these directories instead of the built-in ones.
    #[arg(long = "dir")]
    dirs: Vec<PathBuf>,
    /// Check only these claims (an ID, or a prefix such as `eq5` for eq5.*).
    #[arg(long, num_args = 1..)]
    only: Vec<String>,
}

fn write(path: &PathBuf, text: &str) -> Result<(), CliError> {
    let tmp = path.with_extension("tmp~");
    std::fs::write(&tmp, text)
        .and_then(|_| std::fs::rename(&tmp, path))
        .map_err(|e| CliError::Output(format!("{}: {e}", path.display())))
}

pub fn run(args: &Args) -> Result<(), CliError> {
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
    print_stdout(&report.table())
}
