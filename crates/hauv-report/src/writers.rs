//! run.json, timeseries.csv, report.html.

use crate::output_dir::OutputDir;
use hauv_model::VehicleParams;
use hauv_sim::{Metrics, Mission, Run};
use serde_json::json;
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
    /// The output path is taken (exists without `--force`, or is not a directory).
    #[error("{path}: {msg}")]
    Exists {
        /// The path.
        path: String,
        /// Why it cannot be used.
        msg: String,
    },
    /// An output would contain a number that is not finite (a bug: every producer checks).
    #[error("{file}: `{field}` is not a finite number; the file is not written")]
    NonFinite {
        /// The file.
        file: String,
        /// The JSON path or CSV column.
        field: String,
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

/// The JSON path (`metrics.phases[2].max_z1`) of the first `null` in `v`. serde_json writes
/// NaN and ±∞ as `null`, and no output of hauv uses `null` for anything, so a `null` is a number
/// that is not finite.
///
/// # Example
/// ```
/// let v = serde_json::json!({"a": [1.0, null], "b": 2});
/// assert_eq!(hauv_report::first_null(&v).as_deref(), Some("a[1]"));
/// assert_eq!(hauv_report::first_null(&serde_json::json!({"a": 1})), None);
/// ```
pub fn first_null(v: &serde_json::Value) -> Option<String> {
    use serde_json::Value;
    // iterative: a JSON value's depth is bounded here, but there is no need to recurse
    let mut stack: Vec<(String, &Value)> = vec![(String::new(), v)];
    while let Some((path, v)) = stack.pop() {
        match v {
            Value::Null => return Some(if path.is_empty() { ".".into() } else { path }),
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate().rev() {
                    stack.push((format!("{path}[{i}]"), x));
                }
            }
            Value::Object(m) => {
                let items: Vec<_> = m.iter().collect();
                for (k, x) in items.into_iter().rev() {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    stack.push((p, x));
                }
            }
            _ => {}
        }
    }
    None
}

/// Shortest text that reads back as the same `f64` (`1e-170`, not 174 digits), via `ryu`.
///
/// # Example
/// ```
/// assert_eq!(hauv_report::fmt_f64(1e-170), "1e-170");
/// assert_eq!(hauv_report::fmt_f64(0.1), "0.1");
/// ```
pub fn fmt_f64(x: f64) -> String {
    let mut b = ryu::Buffer::new();
    let s = b.format_finite(x);
    // ryu writes 1.0 as "1.0" and 1e-7 as "1e-7"; both parse back exactly
    s.to_string()
}

/// The time series as CSV with a header row; every number in the shortest round-trip form.
/// A record with a number that is not finite is an error naming its column (the simulator
/// never logs one, so this is a guard, not a path).
///
/// # Example
/// ```
/// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
/// let csv = hauv_report::timeseries_csv(&run).unwrap();
/// assert!(csv.starts_with("t,"));
/// assert_eq!(csv.lines().count(), run.log.records.len() + 1); // header + one row per record
/// ```
pub fn timeseries_csv(run: &Run) -> Result<String, ReportError> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let header = run.log.column_names();
    w.write_record(&header).expect("in-memory");
    for r in &run.log.records {
        let row = r.values();
        if let Some(k) = row.iter().position(|x| !x.is_finite()) {
            return Err(ReportError::NonFinite {
                file: "timeseries.csv".into(),
                field: format!("{} at t = {}", header[k], fmt_f64(r.t)),
            });
        }
        w.write_record(row.iter().map(|x| fmt_f64(*x)))
            .expect("in-memory");
    }
    Ok(String::from_utf8(w.into_inner().expect("in-memory")).expect("utf-8"))
}

/// The mission page's own rules, after [`crate::page::BASE_STYLE`]: a wide page, numbers
/// right-aligned in the tables.
const STYLE: &str = "body{max-width:1250px}td,th{padding:4px 8px;text-align:right}td:first-child{text-align:left}.fail{color:#b00;font-weight:bold}";

/// `x` with `d` decimals; the caller guarantees finiteness (checked before the page is built).
fn f(x: f64, d: usize) -> String {
    format!("{:.*}", d, x + 0.0)
}

/// report.html: built with maud, which escapes every interpolated string (mission and phase
/// names come from the user's file); only the SVG figures, which plotters generated and
/// escaped itself, are inserted as markup.
/// The plant's envelope with its real actuators, for report.html and run.json.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Level-flight speed above which the open-loop heave–pitch mode grows
    /// ([`hauv_model::heave_pitch_boundary`], 0.3–1 m/s to 5 mm/s) \[m/s\], or why it was
    /// not found.
    pub heave_pitch_boundary: Result<f64, String>,
    /// Fastest broadside ascent the ballast alone holds ([`hauv_model::broadside_ascent_limit`])
    /// \[m/s\]; `None` without heave damping.
    pub broadside_ascent_limit: Option<f64>,
}

/// [`Envelope`] of a plant.
///
/// # Example
/// ```
/// let e = hauv_report::envelope(&hauv_model::VehicleParams::folaga());
/// assert!((e.heave_pitch_boundary.unwrap() - 0.65).abs() < 0.01);
/// assert!(e.broadside_ascent_limit.unwrap() < 0.25); // the paper's ascent rate, out of reach broadside
/// ```
pub fn envelope(params: &VehicleParams) -> Envelope {
    let boundary = params
        .clone()
        .validated("the plant")
        .map_err(|e| e.to_string())
        .and_then(|p| {
            hauv_model::heave_pitch_boundary(&hauv_model::Plant::new(p), 0.3, 1.0, 0.005)
        });
    Envelope {
        heave_pitch_boundary: boundary,
        broadside_ascent_limit: hauv_model::broadside_ascent_limit(params),
    }
}

fn html(
    run: &Run,
    metrics: &Metrics,
    figures: &[(&str, String)],
    mission: &Mission,
    comparison: &[ModeComparison],
    envelope: &Envelope,
) -> String {
    use maud::{PreEscaped, html};
    let body = html! {
                h1 { (mission.name) }
                p {
                    "Caiti & Calabrò, Sec. V: the adaptive backstepping controller with fuzzy compensation against the complete vehicle dynamics. Status: "
                    @match &run.failure {
                        None => "completed",
                        Some(e) => span class="fail" { "stopped: " (e.to_string()) },
                    }
                    "; " (f(metrics.simulated, 0)) " s simulated."
                }
                h2 { "Summary" }
                table {
                    tr { th { "phase" } th { "time [s]" } th { "RMS pos. error [m]" } th { "max [m]" } th { "final [m]" } th { "max |z₁|" } th { "max |z₂|" }
                         th { "RMS roll / pitch / yaw error [°]" } th { "max |θ| [°]" } th { "max ‖z‖ actuated" } th { "max ‖z‖ internal" } th { "samples" } }
                    @for p in &metrics.phases {
                        tr {
                            td { (p.name) @if !p.complete { " (run stopped inside this phase)" } }
                            td { (f(p.start, 0)) "–" (f(p.end, 0)) }
                            td { (f(p.rms_position_error, 3)) }
                            td { (f(p.max_position_error, 3)) }
                            td { (f(p.final_position_error, 3)) }
                            td { (f(p.max_z1, 3)) }
                            td { (f(p.max_z2, 4)) }
                            td { (f(p.rms_attitude_error[0].to_degrees(), 2)) " / " (f(p.rms_attitude_error[1].to_degrees(), 2)) " / " (f(p.rms_attitude_error[2].to_degrees(), 2)) }
                            td { (f(p.max_pitch.to_degrees(), 2)) }
                            td { (f(p.max_z_actuated, 4)) }
                            td { (f(p.max_z_internal, 4)) }
                            td { (p.samples) }
                        }
                    }
                    @for p in &metrics.phases_not_reached {
                        tr {
                            td { (p.name) }
                            td { (f(p.start, 0)) "–" (f(p.end, 0)) }
                            td colspan="10" { "not reached: the run stopped before this phase" }
                        }
                    }
                }
                p {
                    "Thruster demand beyond limits: " (f(metrics.thruster_saturation_time, 1)) " s; ballast loop saturated "
                    (f(metrics.ballast_saturation_time, 1)) " s, battery loop " (f(metrics.battery_saturation_time, 1))
                    " s; thruster energy " (f(metrics.thruster_energy, 0)) " J; water pumped " (f(metrics.ballast_pumped, 3))
                    " kg (ideal pump work " (f(metrics.ballast_energy, 0)) " J); battery travel " (f(metrics.battery_travel, 3))
                    " m; ε_b ∈ [" (f(metrics.eps_b_range[0], 3)) ", " (f(metrics.eps_b_range[1], 3)) "] kg, ε_p ∈ ["
                    (f(metrics.eps_p_range[0], 4)) ", " (f(metrics.eps_p_range[1], 4)) "] m. Actuation: "
                    (run.actuation.name())
                    "; DOF served: "
                    @for (i, s) in metrics.services.iter().enumerate() {
                        @if i > 0 { ", " }
                        (hauv_model::DOF_NAMES[i]) " " (s.name())
                    }
                    @if metrics.services.iter().any(|s| !s.is_actuated()) {
                        " (passive DOF are internal dynamics: no integral action, no adaptation, outside V and ‖z‖ actuated)"
                    }
                    @if run.actuation == hauv_sim::Actuation::Allocation {
                        "; allocation samples flagged (fallback): " (metrics.flagged_samples)
                        ", solved at reduced accuracy: " (metrics.almost_solved_samples)
                        ", with no bound active (closed form): " (metrics.interior_samples)
                    }
                    "."
                }
                h2 { "The vehicle's envelope with its real actuators" }
                p {
                    "Level flight: the open-loop heave–pitch mode (jets, ballast and battery as inputs) "
                    @match &envelope.heave_pitch_boundary {
                        Ok(u) => { "loses stability above " (f(*u, 3)) " m/s (trim and linearisation swept, bisected to 5 mm/s)" }
                        Err(e) => { "has no stability boundary between 0.3 and 1 m/s here: " (e) }
                    }
                    "; for the Fòlaga the closed loop holds a transit up to 0.575 m/s (position error < 1 m, |θ| < 10°: "
                    code { "cargo run --release -p hauv-sim --example transit_sweep" } "). "
                    @if let Some(w) = envelope.broadside_ascent_limit {
                        "Ascent: the ballast alone lifts a level, broadside hull at most " (f(w, 3)) " m/s; "
                    }
                    "the paper's 0.25 m/s is flown as a powered climb along the hull's axis at 30° of pitch (the built-in "
                    code { "sampling-pitched" } " mission)."
                }
                @if !comparison.is_empty() {
                    h2 { "Actuation modes on this mission" }
                    p {
                        "paper: the paper's Sec. V, τ applied ideally in all six DOF and the ε-subsystem moved by PI loops; "
                        "allocation: the real jets (surge, sway, yaw) and the ballast and battery through the allocation QP, nothing else reaches the plant; "
                        "ideal: τ in all six DOF, ε frozen. The difference between the first two is what the paper's idealisation hides."
                    }
                    table {
                        tr {
                            th { "mode" } th { "status" }
                            @for p in &metrics.phases { th { "RMS pos. " (p.name) " [m]" } }
                            th { "thruster energy [J]" } th { "jet energy [J]" } th { "ballast pumped [kg]" }
                            th { "battery travel [m]" } th { "unmet RMS heave [N]" } th { "unmet RMS pitch [N·m]" }
                            th { "unmet RMS roll [N·m]" } th { "flagged samples" }
                        }
                        @for c in comparison {
                            tr {
                                td { (c.actuation.name()) }
                                td { @match &c.failure { None => "completed", Some(e) => span class="fail" title=(e) { "stopped" } } }
                                @for p in &metrics.phases {
                                    td {
                                        @match c.metrics.phases.iter().find(|q| q.name == p.name) {
                                            Some(q) => (f(q.rms_position_error, 3)),
                                            None => "not reached",
                                        }
                                    }
                                }
                                td { (f(c.metrics.thruster_energy, 0)) }
                                td { (f(c.metrics.jet_energy, 0)) }
                                td { (f(c.metrics.ballast_pumped, 3)) }
                                td { (f(c.metrics.battery_travel, 3)) }
                                td { (f(c.metrics.unmet_rms[2], 2)) }
                                td { (f(c.metrics.unmet_rms[4], 2)) }
                                td { (f(c.metrics.unmet_rms[3], 2)) }
                                td { (c.metrics.flagged_samples) }
                            }
                        }
                    }
                }
                h2 { "Figures" }
                @for (n, svg) in figures {
                    figure { figcaption { (n) } (PreEscaped(svg)) }
                }
    };
    crate::page::page(&mission.name, STYLE, body)
}

/// One actuation mode flown on the same mission, for the comparison table.
#[derive(Debug, Clone, serde::Serialize)]
pub struct ModeComparison {
    /// The mode.
    pub actuation: hauv_sim::Actuation,
    /// Its metrics.
    pub metrics: Metrics,
    /// Why it stopped early, if it did.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

impl ModeComparison {
    /// Summarises a run.
    ///
    /// # Example
    /// ```
    /// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
    /// let c = hauv_report::ModeComparison::of(&run, &p);
    /// assert_eq!(c.actuation, m.actuation);
    /// assert!(c.failure.is_none() && !c.metrics.phases.is_empty());
    /// ```
    pub fn of(run: &Run, params: &VehicleParams) -> Self {
        ModeComparison {
            actuation: run.actuation,
            metrics: hauv_sim::metrics(run, params),
            failure: run.failure.as_ref().map(|e| e.to_string()),
        }
    }
}

/// Writes run.json, timeseries.csv, the six figures and report.html into the staging area of
/// `out` (commit it to put them in place). Every number is checked finite first: a run that
/// failed is written with its last finite state and without metrics for phases it never
/// reached, never with NaN or `null`.
///
/// # Example
/// ```
/// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
/// let dir = tempfile::tempdir().unwrap();
/// let mut out = hauv_report::OutputDir::claim(&dir.path().join("run"), false).unwrap();
/// hauv_report::write_run(&mut out, &run, &m, &p, 1, &[]).unwrap();
/// let files = out.commit().unwrap();
/// assert!(files.iter().any(|f| f == "run.json") && files.iter().any(|f| f == "report.html"));
/// ```
pub fn write_run(
    out: &mut OutputDir,
    run: &Run,
    mission: &Mission,
    params: &VehicleParams,
    seed: u64,
    comparison: &[ModeComparison],
) -> Result<(), ReportError> {
    let metrics = hauv_sim::metrics(run, params);
    let figures = crate::figures::all_figures(run).map_err(|msg| ReportError::Figure {
        name: "figures".into(),
        msg,
    })?;
    let env = envelope(params);
    let mut summary = json!({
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
        "actuation": run.actuation,
        "comparison": comparison,
        "envelope": {},
        "status": match &run.failure {
            None => "completed",
            Some(hauv_sim::SimError::Interrupted { .. }) => "interrupted",
            Some(_) => "failed",
        },
    });
    if let Some(e) = &run.failure {
        summary["failure"] = json!(e.to_string());
    }
    match &env.heave_pitch_boundary {
        Ok(u) => summary["envelope"]["heave_pitch_boundary"] = json!(u),
        Err(e) => summary["envelope"]["heave_pitch_boundary_error"] = json!(e),
    }
    if let Some(w) = env.broadside_ascent_limit {
        summary["envelope"]["broadside_ascent_limit"] = json!(w);
    }
    if let Some(field) = first_null(&summary) {
        return Err(ReportError::NonFinite {
            file: "run.json".into(),
            field,
        });
    }
    let csv = timeseries_csv(run)?;
    out.write(
        "run.json",
        &serde_json::to_string_pretty(&summary).expect("serialisable"),
    )?;
    out.write("timeseries.csv", &csv)?;
    for (name, svg) in &figures {
        out.write(name, svg)?;
    }
    out.write(
        "report.html",
        &html(run, &metrics, &figures, mission, comparison, &env),
    )?;
    Ok(())
}
