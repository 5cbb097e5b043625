//! `hauv linearize [trim options] [--json FILE]`: A, B and the modes at a trim (default: at
//! rest, neutral).

use super::trim::SpecArgs;
use super::{CliError, print_stdout};
use hauv_model::{Modes, linearize, modes};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    spec: SpecArgs,
    /// Write the trim, A, B and the modes as JSON to FILE.
    #[arg(long)]
    json: Option<PathBuf>,
}

fn opt(x: Option<f64>, prec: usize) -> String {
    x.map_or("-".into(), |v| format!("{v:.prec$}"))
}

/// The modes as a table.
pub fn modes_table(m: &Modes) -> String {
    let mut out = format!(
        "{:>11} {:>10} {:>4}  {:>9} {:>7} {:>9}  {:<28} {}\n",
        "Re λ [1/s]", "Im λ", "mult", "ω_n", "ζ", "τ [s]", "dominant", "uncontrollable"
    );
    for md in &m.modes {
        out.push_str(&format!(
            "{:>11.4} {:>10.4} {:>4}  {:>9} {:>7} {:>9}  {:<28} {}\n",
            md.re + 0.0,
            md.im,
            md.multiplicity,
            opt(md.natural_frequency, 4),
            opt(md.damping_ratio, 3),
            opt(md.time_constant, 2),
            md.dominant.join(","),
            md.uncontrollable
        ));
    }
    out.push_str(&format!(
        "controllable subspace: {} of 20 states\n",
        m.controllable_rank
    ));
    out
}

pub fn run(args: &Args) -> Result<(), CliError> {
    super::distinct(
        &[("--params", args.spec.params_path())],
        &[("--json", args.json.as_deref())],
    )?;
    let (plant, t) = args.spec.solve()?;
    let lin = linearize(&plant, &t.state, &t.input, t.actuation)
        .map_err(|e| CliError::Failed(format!("linearisation failed: {e}")))?;
    let m = modes(&lin).map_err(|e| CliError::Failed(e.to_string()))?;
    if let Some(p) = &args.json {
        let rows = |r: usize, c: usize, f: &dyn Fn(usize, usize) -> f64| -> Vec<Vec<f64>> {
            (0..r)
                .map(|i| (0..c).map(|j| f(i, j) + 0.0).collect())
                .collect()
        };
        let v = json!({
            "trim": t.to_json(),
            "states": hauv_model::STATE_NAMES,
            "inputs": t.actuation.input_names(),
            "A": rows(20, 20, &|i, j| lin.a[(i, j)]),
            "B": rows(20, lin.b.ncols(), &|i, j| lin.b[(i, j)]),
            "controllable_rank": m.controllable_rank,
            "modes": m.modes.iter().map(|md| {
                let mut o = json!({
                    "re": md.re + 0.0, "im": md.im, "multiplicity": md.multiplicity,
                    "natural_frequency": md.natural_frequency, "damping_ratio": md.damping_ratio,
                    "time_constant": md.time_constant, "dominant": md.dominant,
                    "uncontrollable": md.uncontrollable,
                });
                if let serde_json::Value::Object(m) = &mut o { m.retain(|_, v| !v.is_null()); }
                o
            }).collect::<Vec<_>>(),
        });
        if let Some(path) = super::first_null(&v) {
            return Err(CliError::Failed(format!(
                "non-finite value at {path}; nothing written"
            )));
        }
        let text = serde_json::to_string_pretty(&v).map_err(|e| CliError::Output(e.to_string()))?;
        hauv_report::write_file_atomic(p, &text).map_err(|e| CliError::Output(e.to_string()))?;
    }
    print_stdout(&format!(
        "{}\n{}",
        super::trim::trim_table(&t),
        modes_table(&m)
    ))
}
