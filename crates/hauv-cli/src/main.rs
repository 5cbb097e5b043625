//! `hauv`: the command-line front end of the hauv workspace.

mod commands;
mod signals;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Reference model and verification workbench for hybrid AUVs (Caiti & Calabrò).
#[derive(Parser)]
#[command(name = "hauv", version, about, long_about = None, after_help = AFTER_HELP)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

const AFTER_HELP: &str = "\
Exit codes: 0 success; 1 a run or computation failed (numerical failure, a result that is not
finite; what was computed is still written); 2 bad input (file, field, line:column), a limit
exceeded, or a CPU without the instruction set of the build (x86-64-v3); 3 an output could not
be written; 130 interrupted (SIGINT/SIGTERM).

Limits: input files at most 16 MiB; simulate: 24 h simulated, 2e7 plant steps, 2e5 logged
samples (override with --max-sim-time, --max-steps, --max-log-rows); verify: expressions nest
at most 200 deep, matrices at most 64 x 64, sums at most 10000 terms, 1e7 operations per claim
and sample (override with --max-work).";

#[derive(Subcommand)]
enum Command {
    /// Fly the water-sampling mission of Sec. V and write run.json, timeseries.csv, Figs. 3–8, report.html.
    Simulate(commands::simulate::Args),
    /// Print the model's matrices and vectors at one state, as JSON.
    Model(commands::model::Args),
    /// Trim: the ballast, battery, thrusts and attitude of a steady motion (hover, level flight, turn, glide).
    Trim(commands::trim::Args),
    /// Linearise at a trim: A, B, the modes (frequency, damping, time constant) and controllability.
    Linearize(commands::linearize::Args),
    /// Check every transcribed equation of the paper: a verdict per claim, as printed and corrected.
    Verify(commands::verify::Args),
    /// Monte Carlo campaign: how tight is the ultimate bound φ/ϱ (runs.jsonl, campaign.json, figures, report.html).
    Campaign(commands::campaign::Args),
}

fn main() -> ExitCode {
    // before anything else: a build for x86-64-v3 on an older CPU would stop at its first
    // AVX2 instruction with SIGILL and no word of why
    hauv_model::cpu::exit_unless_cpu_supports_build("hauv");
    let cli = Cli::parse();
    signals::install();
    let result = match cli.command {
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Model(args) => commands::model::run(&args),
        Command::Verify(args) => commands::verify::run(&args),
        Command::Trim(args) => commands::trim::run(&args),
        Command::Linearize(args) => commands::linearize::run(&args),
        Command::Campaign(args) => commands::campaign::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hauv: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
