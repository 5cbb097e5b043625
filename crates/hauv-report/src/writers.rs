//! run.json, timeseries.csv, report.html.

use hauv_model::VehicleParams;
use hauv_sim::{Metrics, Mission, Run};
use serde_json::json;
use std::path::Path;
use thiserror::Error;

/// A file could not be written.
#[derive(Debug, Error)]
pub enum ReportError {
    /// I/O failure.
    #[error("{path}: {msg}")]
    Io {
        /// The file.
        path: String,
        /// The OS message.
        msg: String,
    },
    /// A figure could not be drawn.
    #[error("figure {name}: {msg}")]
    Figure {
        /// The figure.
        name: String,
        /// Why.
        msg: String,
    },
}

/// Writes `text` to `path` atomically: a temporary file in the same directory, then a rename.
pub fn write_atomic(path: &Path, text: &str) -> Result<(), ReportError> {
    let io = |e: std::io::Error| ReportError::Io {
        path: path.display().to_string(),
        msg: e.to_string(),
    };
    let tmp = path.with_file_name(format!(
        ".{}.tmp",
        path.file_name().and_then(|n| n.to_str()).unwrap_or("out")
    ));
    std::fs::write(&tmp, text).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(io)
}

/// The time series as CSV with a header row.
pub fn timeseries_csv(run: &Run) -> String {
    let mut w = csv::Writer::from_writer(Vec::new());
    let l = run
        .log
        .records
        .first()
        .map(|r| r.beta.len() / 6)
        .unwrap_or(0);
    let six = |p: &str| -> Vec<String> { (1..=6).map(|i| format!("{p}{i}")).collect() };
    let mut header: Vec<String> = vec!["t".into()];
    for p in ["eta", "eta_d", "nu"] {
        header.extend(six(p));
    }
    header.extend(["eps_p", "eps_b", "eps_p_dot", "eps_b_dot"].map(String::from));
    header.extend(six("z1_"));
    header.extend(six("z2_"));
    for i in 1..=6 {
        for j in 1..=l {
            header.push(format!("beta{i}_{j}"));
        }
    }
    header.extend(six("tau"));
    header.extend(["V1", "V2", "V", "rhs9", "rhs12", "rhs15", "rhs16"].map(String::from));
    header.extend(six("d"));
    header.extend(six("F"));
    w.write_record(&header).expect("in-memory");
    for r in &run.log.records {
        let mut row: Vec<f64> = vec![r.t];
        row.extend(r.eta.iter().chain(r.eta_d.iter()).chain(r.nu.iter()));
        row.extend([r.eps_p, r.eps_b, r.eps_p_dot, r.eps_b_dot]);
        row.extend(r.z1.iter().chain(r.z2.iter()));
        row.extend(&r.beta);
        row.extend(r.tau.iter());
        row.extend([r.v1, r.v2, r.v1 + r.v2, r.rhs9, r.rhs12, r.rhs15, r.rhs16]);
        row.extend(r.d.iter().chain(r.fuzzy.iter()));
        w.write_record(row.iter().map(|x| format!("{x}")))
            .expect("in-memory");
    }
    String::from_utf8(w.into_inner().expect("in-memory")).expect("utf-8")
}

fn html(run: &Run, metrics: &Metrics, figures: &[(&str, String)], mission: &Mission) -> String {
    let mut rows = String::new();
    for p in &metrics.phases {
        rows.push_str(&format!(
            "<tr><td>{}</td><td>{:.0}–{:.0}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.3}</td><td>{:.4}</td></tr>\n",
            p.name, p.start, p.end, p.rms_position_error, p.max_position_error, p.final_position_error, p.max_z1, p.max_z2
        ));
    }
    let status = match &run.failure {
        None => "completed".to_string(),
        Some(e) => format!("<b style='color:#b00'>stopped: {e}</b>"),
    };
    let figs: String = figures
        .iter()
        .map(|(n, svg)| format!("<figure><figcaption>{n}</figcaption>{svg}</figure>\n"))
        .collect();
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>hauv — {name}</title>\n<style>body{{font-family:sans-serif;max-width:1250px;margin:auto;padding:1em}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:4px 8px;text-align:right}}figure{{margin:1em 0}}figcaption{{color:#555}}</style></head><body>\n<h1>{name}</h1>\n<p>Caiti &amp; Calabrò, Sec. V: the adaptive backstepping controller with fuzzy compensation against the complete vehicle dynamics. Status: {status}; {sim:.0} s simulated.</p>\n<h2>Summary</h2>\n<table><tr><th>phase</th><th>time [s]</th><th>RMS pos. error [m]</th><th>max [m]</th><th>final [m]</th><th>max |z₁|</th><th>max |z₂|</th></tr>\n{rows}</table>\n<p>Thruster demand beyond limits: {sat:.1} s; ballast loop saturated {bs:.1} s, battery loop {ps:.1} s; thruster energy {e:.0} J; water pumped {w:.3} kg (ideal pump work {be:.0} J); battery travel {bt:.3} m; ε_b ∈ [{b0:.3}, {b1:.3}] kg, ε_p ∈ [{p0:.4}, {p1:.4}] m.</p>\n<h2>Figures</h2>\n{figs}</body></html>\n",
        name = mission.name,
        sim = metrics.simulated,
        sat = metrics.thruster_saturation_time,
        bs = metrics.ballast_saturation_time,
        ps = metrics.battery_saturation_time,
        e = metrics.thruster_energy,
        w = metrics.ballast_pumped,
        be = metrics.ballast_energy,
        bt = metrics.battery_travel,
        b0 = metrics.eps_b_range[0],
        b1 = metrics.eps_b_range[1],
        p0 = metrics.eps_p_range[0],
        p1 = metrics.eps_p_range[1],
    )
}

/// Writes run.json, timeseries.csv, the six figures and report.html into `dir` (which must
/// exist). Returns the file names written.
pub fn write_run(
    dir: &Path,
    run: &Run,
    mission: &Mission,
    params: &VehicleParams,
    seed: u64,
) -> Result<Vec<String>, ReportError> {
    let metrics = hauv_sim::metrics(run, &params.tau_max, params.g);
    let figures = crate::figures::all_figures(run).map_err(|msg| ReportError::Figure {
        name: "figures".into(),
        msg,
    })?;
    let summary = json!({
        "mission": mission,
        "parameters": params,
        "controller_parameters": mission.controller_estimates(params),
        "versions": { "hauv": env!("CARGO_PKG_VERSION") },
        "seed": seed,
        "seed_note": "the built-in mission has no random element; the seed is recorded for campaigns",
        "rho": mission.controller.rho(),
        "phases": run.phases,
        "metrics": metrics,
        "final_state": { "eta": run.final_state.eta.as_slice(), "nu": run.final_state.nu.as_slice(), "eps_p": run.final_state.eps.p.as_slice(), "eps_b": run.final_state.eps.b },
        "failure": run.failure.as_ref().map(|e| e.to_string()),
    });
    let mut written = Vec::new();
    let mut put = |name: &str, text: &str| -> Result<(), ReportError> {
        write_atomic(&dir.join(name), text)?;
        written.push(name.to_string());
        Ok(())
    };
    put(
        "run.json",
        &serde_json::to_string_pretty(&summary).expect("serialisable"),
    )?;
    put("timeseries.csv", &timeseries_csv(run))?;
    for (name, svg) in &figures {
        put(name, svg)?;
    }
    put("report.html", &html(run, &metrics, &figures, mission))?;
    Ok(written)
}
