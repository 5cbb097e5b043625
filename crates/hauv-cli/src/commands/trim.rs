//! `hauv trim [--speed U | --glide] [--flight-path-deg G] [--heading-deg H] [--turn-rate-deg R]
//! [--depth Z] [--thrusters-off] [--actuation real|ideal] [--params FILE] [--json FILE]`

use super::{CliError, load_params, print_stdout};
use hauv_model::{InputSet, Plant, Trim, TrimError, TrimSpec};
use std::path::PathBuf;

/// Which inputs the vehicle has.
#[derive(Clone, Copy, clap::ValueEnum)]
pub enum ActuationArg {
    /// The three jet pumps (and ballast and battery).
    Real,
    /// The paper's idealised 6-DOF τ (and ballast and battery).
    Ideal,
}

impl From<ActuationArg> for InputSet {
    fn from(a: ActuationArg) -> Self {
        match a {
            ActuationArg::Real => InputSet::Jets,
            ActuationArg::Ideal => InputSet::Tau,
        }
    }
}

/// The steady motion (shared by `trim` and `linearize`).
#[derive(clap::Args, Clone)]
pub struct SpecArgs {
    /// Speed along the path (m/s) (default 0: hover).
    #[arg(long, conflicts_with = "glide")]
    speed: Option<f64>,
    /// A glide: thrusters off, speed left to the trim (give --flight-path-deg, negative).
    #[arg(long)]
    glide: bool,
    /// Flight-path angle (degrees), positive climbing.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    flight_path_deg: f64,
    /// Heading (degrees).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    heading_deg: f64,
    /// Turn rate (degrees/s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    turn_rate_deg: f64,
    /// Depth (m).
    #[arg(long, default_value_t = 10.0)]
    depth: f64,
    /// Thrusters off (a trim on ballast and battery alone).
    #[arg(long)]
    thrusters_off: bool,
    /// Actuators: the real jets or the paper's ideal τ.
    #[arg(long, value_enum, default_value = "real")]
    actuation: ActuationArg,
    /// Parameter file (JSON); default: the built-in Fòlaga set.
    #[arg(long)]
    params: Option<PathBuf>,
}

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    spec: SpecArgs,
    /// Write the trim as JSON to FILE.
    #[arg(long)]
    json: Option<PathBuf>,
}

impl SpecArgs {
    fn spec(&self) -> TrimSpec {
        let base = if self.glide {
            TrimSpec::glide(self.flight_path_deg.to_radians())
        } else {
            let mut s = TrimSpec::level(self.speed.unwrap_or(0.0));
            s.flight_path = self.flight_path_deg.to_radians();
            s.thrusters = !self.thrusters_off;
            s
        };
        let mut s = base
            .with_turn_rate(self.turn_rate_deg.to_radians())
            .with_depth(self.depth);
        s.heading = self.heading_deg.to_radians();
        s
    }
    /// The plant and the solved trim.
    pub fn solve(&self) -> Result<(Plant, Trim), CliError> {
        if !(0.0..=hauv_model::MAX_DEPTH).contains(&self.depth) {
            return Err(CliError::Input(format!(
                "--depth: expected 0 to {} m, found {}",
                hauv_model::MAX_DEPTH,
                self.depth
            )));
        }
        let plant = Plant::new(load_params(self.params.as_deref())?);
        let t =
            hauv_model::trim(&plant, &self.spec(), self.actuation.into()).map_err(|e| match e {
                TrimError::Spec(_) => CliError::Input(e.to_string()),
                e => CliError::Failed(e.to_string()),
            })?;
        Ok((plant, t))
    }
}

/// The trim as a table.
pub fn trim_table(t: &Trim) -> String {
    let s = &t.state;
    let mut out = format!(
        "trim ({} actuation): U = {:.3} m/s, γ = {:.1}°, ψ̇ = {:.2}°/s, depth {} m; Newton {} iterations, residual {:.1e}; rank {} of {} unknowns{}\n",
        t.actuation.name(),
        t.speed,
        t.spec.flight_path.to_degrees(),
        t.spec.turn_rate.to_degrees(),
        t.spec.depth,
        t.iterations,
        t.residual,
        t.rank,
        t.unknowns,
        if t.rank < t.unknowns {
            " (not unique: the member of the family reached from level, neutral, centred, no thrust)"
        } else {
            ""
        }
    );
    out.push_str(&format!(
        "  attitude   φ = {:.3}°, θ = {:.3}°\n  velocity   u = {:.4}, v = {:.4}, w = {:.4} m/s; p, q, r = {:.4}, {:.4}, {:.4} rad/s\n",
        s.eta[3].to_degrees(),
        s.eta[4].to_degrees(),
        s.nu[0], s.nu[1], s.nu[2], s.nu[3], s.nu[4], s.nu[5]
    ));
    out.push_str(&format!(
        "{:<16} {:>10} {:>10} {:>10}  {}\n",
        "actuator", "value", "min", "max", "status"
    ));
    for l in &t.limits {
        out.push_str(&format!(
            "{:<16} {:>10.4} {:>10.4} {:>10.4}  {}\n",
            l.name,
            l.value + 0.0,
            l.lo,
            l.hi,
            if l.excess > 0.0 {
                format!("BINDS: beyond the limit by {:.4}", l.excess)
            } else {
                "ok".into()
            }
        ));
    }
    out.push_str(if t.reachable() {
        "reachable within the actuator limits\n"
    } else {
        "NOT reachable within the actuator limits\n"
    });
    out
}

impl SpecArgs {
    /// The parameter file, if any (an input no output may name).
    pub fn params_path(&self) -> Option<&std::path::Path> {
        self.params.as_deref()
    }
}

pub fn run(args: &Args) -> Result<(), CliError> {
    super::distinct(
        &[("--params", args.spec.params_path())],
        &[("--json", args.json.as_deref())],
    )?;
    let (_, t) = args.spec.solve()?;
    if let Some(p) = &args.json {
        let text = serde_json::to_string_pretty(&t.to_json())
            .map_err(|e| CliError::Output(e.to_string()))?;
        hauv_report::write_file_atomic(p, &text).map_err(|e| CliError::Output(e.to_string()))?;
    }
    print_stdout(&trim_table(&t))
}
