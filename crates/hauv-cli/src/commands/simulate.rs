//! `hauv simulate [--mission FILE] [--params FILE] [--out DIR] [--seed N] [--force] [limits]`

use super::{CliError, load_params};
use hauv_report::{ModeComparison, OutputDir, ReportError};
use hauv_sim::{Limits, Mission, SimError};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// Mission file (JSON); default: the built-in mission named by --builtin.
    #[arg(long, conflicts_with = "builtin")]
    mission: Option<PathBuf>,
    /// Built-in mission: `sampling` (the paper's Sec. V), `sampling-real` (what the real
    /// actuators can fly; actuation `allocation`) or `sampling-pitched` (the paper's station
    /// and ascent rate with the real actuators: a pitched, powered climb).
    #[arg(long, default_value = "sampling")]
    builtin: String,
    /// Plant parameter file (JSON); default: the built-in Fòlaga set.
    #[arg(long)]
    params: Option<PathBuf>,
    /// Output directory: claimed at once, filled atomically when the run ends.
    #[arg(long, default_value = "hauv-run")]
    out: PathBuf,
    /// Seed, recorded in run.json (the built-in mission has no random element).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// How τ reaches the plant: `paper` (the paper's ideal 6-DOF τ + PI ε-loops), `allocation`
    /// (the real jets, ballast and battery through the clarabel QP), `ideal` (τ only, ε
    /// frozen). Default: the mission's own (`paper` for the built-in ones unless they say).
    #[arg(long)]
    actuation: Option<hauv_sim::Actuation>,
    /// Skip flying the mission in the other two actuation modes for report.html's comparison.
    #[arg(long)]
    no_compare: bool,
    /// Replace an existing output directory (as a whole, atomically).
    #[arg(long)]
    force: bool,
    /// Longest simulated time accepted, in seconds (a longer mission is rejected before it starts).
    #[arg(long, default_value_t = Limits::default().max_sim_time)]
    max_sim_time: f64,
    /// Most plant integration steps accepted (simulated time / sim.dt).
    #[arg(long, default_value_t = Limits::default().max_steps)]
    max_steps: f64,
    /// Most logged samples accepted (simulated time / sim.log_every).
    #[arg(long, default_value_t = Limits::default().max_log_rows)]
    max_log_rows: f64,
}

/// Fraction of allocation samples that may fall back to clipped least squares before a
/// completed run exits 1: 1 %. The built-in missions have none; a run with more is flown by
/// the fallback rather than by the QP, and its numbers are not the allocation's.
pub const MAX_FALLBACK_FRACTION: f64 = 0.01;

fn report_error(e: ReportError) -> CliError {
    match e {
        ReportError::Exists { .. } => CliError::Input(e.to_string()),
        ReportError::NonFinite { .. } => CliError::Failed(e.to_string()),
        _ => CliError::Output(e.to_string()),
    }
}

/// The same mission in every actuation mode (the main run's own included), the other two
/// flown in parallel threads.
fn compare(
    mission: &Mission,
    params: &hauv_model::ValidParams,
    limits: &Limits,
    main: &hauv_sim::Run,
) -> Vec<ModeComparison> {
    let others: Vec<hauv_sim::Run> = std::thread::scope(|s| {
        let handles: Vec<_> = hauv_sim::Actuation::ALL
            .into_iter()
            .filter(|a| *a != mission.actuation)
            .map(|a| {
                let mut m = mission.clone();
                m.actuation = a;
                s.spawn(move || {
                    hauv_sim::simulate_with(
                        &m,
                        params,
                        limits,
                        crate::signals::stop_flag(),
                        &mut |_| {},
                    )
                })
            })
            .collect();
        handles.into_iter().filter_map(|h| h.join().ok()).collect()
    });
    hauv_sim::Actuation::ALL
        .iter()
        .filter_map(|a| {
            if *a == main.actuation {
                Some(ModeComparison::of(main, params))
            } else {
                others
                    .iter()
                    .find(|r| r.actuation == *a)
                    .map(|r| ModeComparison::of(r, params))
            }
        })
        .collect()
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let params = load_params(args.params.as_deref())?;
    let (mut mission, src) = match &args.mission {
        Some(p) => (Mission::from_file(p)?, p.display().to_string()),
        None => (
            Mission::builtin(&args.builtin).ok_or_else(|| {
                CliError::Input(format!(
                    "--builtin: expected sampling, sampling-real or sampling-pitched, found `{}`",
                    args.builtin
                ))
            })?,
            format!("built-in mission {}", args.builtin),
        ),
    };
    if let Some(a) = args.actuation {
        mission.actuation = a;
    }
    let limits = Limits::new(args.max_sim_time, args.max_steps, args.max_log_rows)
        .validated()
        .map_err(CliError::Input)?;
    limits.check(&mission, &src)?;
    for w in mission.warnings() {
        eprintln!("hauv: warning: {src}: {w}");
    }
    // with --force the whole directory is replaced: it must not hold what the run reads
    if args.force {
        let mut inputs: Vec<(&str, &std::path::Path)> = Vec::new();
        if let Some(p) = &args.mission {
            inputs.push(("--mission", p));
        }
        if let Some(p) = &args.params {
            inputs.push(("--params", p));
        }
        hauv_report::check_not_inside(&inputs, ("--out", &args.out)).map_err(CliError::Input)?;
    }
    // claim the directory before the run, so that a taken --out fails at once
    let mut out = OutputDir::claim(&args.out, args.force).map_err(report_error)?;
    let bar = ProgressBar::new(1000);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{bar:40}] {percent:>3}% {elapsed_precise}")
            .expect("valid template")
            .progress_chars("=> "),
    );
    bar.set_message(format!("simulating {:.0} s", mission.duration()));
    let run = hauv_sim::simulate_with(
        &mission,
        &params,
        &limits,
        crate::signals::stop_flag(),
        &mut |f| bar.set_position((f * 1000.0) as u64),
    );
    bar.finish_and_clear();
    let comparison = if args.no_compare || crate::signals::stopped() {
        Vec::new()
    } else {
        compare(&mission, &params, &limits, &run)
    };
    // a signal during the comparison runs cuts them short (each is marked `interrupted` in
    // run.json's `comparison` and in report.html); the command then exits 130 as well
    let compare_cut = comparison.iter().any(|c| {
        c.failure
            .as_deref()
            .is_some_and(|f| f.contains("interrupted"))
    });
    hauv_report::write_run(&mut out, &run, &mission, &params, args.seed, &comparison)
        .map_err(report_error)?;
    let written = out.commit().map_err(report_error)?;
    let m = hauv_sim::metrics(&run, &params);
    let mut text = format!("{}: {:.0} s simulated\n", mission.name, m.simulated);
    let passive: Vec<&str> = (0..6)
        .filter(|i| !m.services[*i].is_actuated())
        .map(|i| hauv_model::DOF_NAMES[i])
        .collect();
    for p in &m.phases {
        text.push_str(&format!(
            "  {:<10} RMS position error {:.3} m, final {:.3} m, max |z2| {:.3}{}\n",
            p.name,
            p.rms_position_error,
            p.final_position_error,
            p.max_z2,
            if p.complete { "" } else { " (stopped inside)" }
        ));
        let deg = |x: f64| x.to_degrees();
        text.push_str(&format!(
            "  {:<10} attitude error RMS roll {:.2}°, pitch {:.2}°, yaw {:.2}° (max {:.2}°, {:.2}°, {:.2}°), max |θ| {:.2}°\n",
            "",
            deg(p.rms_attitude_error[0]),
            deg(p.rms_attitude_error[1]),
            deg(p.rms_attitude_error[2]),
            deg(p.max_attitude_error[0]),
            deg(p.max_attitude_error[1]),
            deg(p.max_attitude_error[2]),
            deg(p.max_pitch),
        ));
        if !passive.is_empty() {
            text.push_str(&format!(
                "  {:<10} max ‖z‖ actuated {:.3}, internal ({}) {:.3}\n",
                "",
                p.max_z_actuated,
                passive.join(", "),
                p.max_z_internal
            ));
        }
    }
    for p in &m.phases_not_reached {
        text.push_str(&format!("  {:<10} not reached\n", p.name));
    }
    let samples = (run.t_end / mission.controller.sample_time)
        .round()
        .max(1.0) as usize;
    if run.actuation == hauv_sim::Actuation::Allocation {
        text.push_str(&format!(
            "  allocation: {} of {samples} samples with no bound active (closed form), the rest by clarabel\n",
            run.interior_samples
        ));
    }
    if run.flagged_samples > 0 || run.almost_solved_samples > 0 {
        text.push_str(&format!(
            "  allocation: {} of {samples} samples fell back to clipped least squares (flagged), {} solved at reduced accuracy\n",
            run.flagged_samples, run.almost_solved_samples
        ));
    }
    let too_many_fallbacks = run.flagged_samples as f64 > MAX_FALLBACK_FRACTION * samples as f64;
    text.push_str(&format!(
        "wrote {} files to {}: {}\n",
        written.len(),
        args.out.display(),
        written.join(", ")
    ));
    super::print_stdout(text.trim_end())?;
    match run.failure {
        None if too_many_fallbacks => Err(CliError::Failed(format!(
            "the allocation fell back to clipped least squares on {} of {samples} samples (more than {} %): the run is not what the QP would fly (the files are written; check the allocation settings)",
            run.flagged_samples,
            100.0 * MAX_FALLBACK_FRACTION
        ))),
        None if compare_cut => Err(CliError::Interrupted(
            "interrupted during the comparison runs: the mission's run is complete; the comparison runs are written cut short, marked `interrupted` in run.json and report.html".into(),
        )),
        None => Ok(()),
        Some(e @ SimError::Interrupted { .. }) => Err(CliError::Interrupted(format!(
            "{e}; the run up to then is written, marked `interrupted` in run.json"
        ))),
        Some(e @ SimError::LimitExceeded(_)) => Err(CliError::Input(format!(
            "the run reached a resource limit (what was simulated is written): {e}"
        ))),
        Some(e) => Err(CliError::Failed(format!(
            "the run stopped early (what was simulated is written): {e}"
        ))),
    }
}
