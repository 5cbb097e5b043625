//! `hauv simulate [--mission FILE] [--params FILE] [--out DIR] [--seed N] [--force]`

use super::{CliError, load_params};
use hauv_sim::Mission;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Mission file (JSON); default: the built-in water-sampling mission.
    #[arg(long)]
    mission: Option<PathBuf>,
    /// Plant parameter file (JSON); default: the built-in Fòlaga set.
    #[arg(long)]
    params: Option<PathBuf>,
    /// Output directory.
    #[arg(long, default_value = "hauv-run")]
    out: PathBuf,
    /// Seed, recorded in run.json (the built-in mission has no random element).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Write into an existing output directory, replacing its files.
    #[arg(long)]
    force: bool,
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let params = load_params(args.params.as_deref())?;
    let mission = match &args.mission {
        Some(p) => Mission::from_file(p)?,
        None => Mission::sampling(),
    };
    if args.out.exists() && !args.force {
        return Err(CliError::Input(format!(
            "{}: already exists; pass --force to replace its files, or choose another --out",
            args.out.display()
        )));
    }
    std::fs::create_dir_all(&args.out)
        .map_err(|e| CliError::Output(format!("{}: {e}", args.out.display())))?;
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed_precise}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(format!("simulating {:.0} s", mission.duration()));
    let run = hauv_sim::simulate(&mission, &params, &mut |f| {
        bar.set_position((f * 1000.0) as u64)
    });
    bar.finish_and_clear();
    let written = hauv_report::write_run(&args.out, &run, &mission, &params, args.seed)
        .map_err(|e| CliError::Output(e.to_string()))?;
    let m = hauv_sim::metrics(&run, &params.tau_max, params.g);
    let mut text = format!("{}: {:.0} s simulated\n", mission.name, m.simulated);
    for p in &m.phases {
        text.push_str(&format!(
            "  {:<10} RMS position error {:.3} m, final {:.3} m, max |z2| {:.3}\n",
            p.name, p.rms_position_error, p.final_position_error, p.max_z2
        ));
    }
    text.push_str(&format!(
        "wrote {} files to {}: {}\n",
        written.len(),
        args.out.display(),
        written.join(", ")
    ));
    super::print_stdout(text.trim_end())?;
    match run.failure {
        None => Ok(()),
        Some(e) => Err(CliError::Output(format!(
            "the run stopped early (what was simulated is written): {e}"
        ))),
    }
}
