//! `hauv`: the command-line front end of the hauv workspace.

mod commands;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Reference model and verification workbench for hybrid AUVs (Caiti & Calabrò).
#[derive(Parser)]
#[command(name = "hauv", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Fly the water-sampling mission of Sec. V and write run.json, timeseries.csv, Figs. 3–8, report.html.
    Simulate(commands::simulate::Args),
    /// Print the model's matrices and vectors at one state, as JSON.
    Model(commands::model::Args),
    /// Check every transcribed equation of the paper: a verdict per claim, as printed and corrected.
    Verify(commands::verify::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => commands::simulate::run(&args),
        Command::Model(args) => commands::model::run(&args),
        Command::Verify(args) => commands::verify::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hauv: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}
