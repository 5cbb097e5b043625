//! `hauv.simulate` (the closed loop on a mission), `hauv.trim`, `hauv.linearize` (at a trim)
//! and `hauv.verify` (the claim table).

use crate::convert::{array1, err_with_field, from_json, input_err, mission_err, to_json};
use crate::params::Params;
use crate::plant::actuation_of;
use hauv_model::{Plant, TrimError, TrimSpec};
use hauv_sim::{Limits, Mission, SimError};
use pyo3::exceptions::{PyKeyboardInterrupt, PyUserWarning};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// How often a running simulation looks for Ctrl-C and reports progress.
const POLL: Duration = Duration::from_millis(100);

fn mission_of(
    py: Python<'_>,
    mission: Option<&Bound<'_, PyAny>>,
    builtin: &str,
) -> PyResult<(Mission, String)> {
    let Some(m) = mission.filter(|m| !m.is_none()) else {
        let mission = Mission::builtin(builtin).ok_or_else(|| {
            input_err(
                py,
                "builtin",
                format!("expected sampling, sampling-real or sampling-pitched, found `{builtin}`"),
            )
        })?;
        return Ok((mission, format!("built-in mission {builtin}")));
    };
    if m.is_instance_of::<PyDict>() {
        let text = serde_json::to_string(&to_json(m, "")?).expect("JSON serialises");
        let parsed: Mission =
            hauv_model::from_json_str(&text, "mission").map_err(|e| mission_err(py, e.into()))?;
        let mission = parsed
            .validated("mission")
            .map_err(|e| mission_err(py, e))?;
        return Ok((mission, "mission".into()));
    }
    let path: std::path::PathBuf = m.extract().map_err(|_| {
        input_err(
            py,
            "mission",
            "expected None, a dict or a path to a mission file".into(),
        )
    })?;
    let mission = Mission::from_file(&path).map_err(|e| mission_err(py, e))?;
    Ok((mission, path.display().to_string()))
}

/// Flies a mission in closed loop (the paper's controller, Sec. III–V) and returns the time
/// series (columns as in `timeseries.csv`), the metrics (as in run.json) and how the run ended.
#[pyfunction]
#[pyo3(signature = (mission=None, builtin="sampling", actuation=None, params=None, progress=None))]
pub fn simulate<'py>(
    py: Python<'py>,
    mission: Option<&Bound<'py, PyAny>>,
    builtin: &str,
    actuation: Option<&str>,
    params: Option<&Bound<'py, Params>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = Params::or_folaga(params);
    let (mut mission, src) = mission_of(py, mission, builtin)?;
    if let Some(a) = actuation {
        mission.actuation = a.parse().map_err(|_| {
            input_err(
                py,
                "actuation",
                format!("expected paper, allocation or ideal, found `{a}`"),
            )
        })?;
    }
    let limits = Limits::default();
    limits
        .check(&mission, &src)
        .map_err(|e| mission_err(py, e))?;
    for w in mission.warnings() {
        PyErr::warn(
            py,
            &py.get_type::<PyUserWarning>(),
            &std::ffi::CString::new(format!("{src}: {w}")).unwrap_or_default(),
            1,
        )?;
    }
    let stop = AtomicBool::new(false);
    let pending: Mutex<Option<PyErr>> = Mutex::new(None);
    let run = py.detach(|| {
        let mut last = Instant::now();
        hauv_sim::simulate_with(&mission, &p, &limits, &stop, &mut |f| {
            if last.elapsed() < POLL {
                return;
            }
            last = Instant::now();
            Python::attach(|py| {
                let r = py.check_signals().and_then(|()| match &progress {
                    Some(cb) => cb.call1(py, (f,)).map(|_| ()),
                    None => Ok(()),
                });
                if let Err(e) = r {
                    *pending.lock().expect("not poisoned") = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            });
        })
    });
    if let Some(e) = pending.into_inner().expect("not poisoned") {
        return Err(e);
    }
    if let Some(SimError::Interrupted { .. }) = run.failure {
        return Err(PyKeyboardInterrupt::new_err("simulation interrupted"));
    }
    if let Some(e @ SimError::LimitExceeded(_)) = &run.failure {
        return Err(err_with_field::<crate::convert::MissionError>(
            py,
            e.to_string(),
            None,
        ));
    }
    let names = run.log.column_names();
    let mut cols: Vec<Vec<f64>> = vec![Vec::with_capacity(run.log.records.len()); names.len()];
    for r in &run.log.records {
        for (c, v) in cols.iter_mut().zip(r.values()) {
            c.push(v);
        }
    }
    let ts = PyDict::new(py);
    for (n, c) in names.iter().zip(&cols) {
        ts.set_item(n, array1(py, c))?;
    }
    let metrics = serde_json::to_value(hauv_sim::metrics(&run, &p)).expect("metrics serialise");
    let out = PyDict::new(py);
    out.set_item("mission", mission.name.as_str())?;
    out.set_item("actuation", run.actuation.name())?;
    out.set_item("timeseries", ts)?;
    out.set_item("metrics", from_json(py, &metrics)?)?;
    out.set_item("failure", run.failure.as_ref().map(|e| e.to_string()))?;
    out.set_item("t_end", run.t_end)?;
    out.set_item("steps", run.steps)?;
    out.set_item("interior_samples", run.interior_samples)?;
    out.set_item("flagged_samples", run.flagged_samples)?;
    out.set_item("almost_solved_samples", run.almost_solved_samples)?;
    Ok(out)
}

/// The steady motion of `hauv trim`: the internal masses, thrusts and attitude that make it an
/// equilibrium, as a dict (the fields of `hauv trim --json`, plus `state` and `input` arrays).
#[pyfunction]
#[pyo3(signature = (speed=None, glide=false, flight_path_deg=0.0, heading_deg=0.0, turn_rate_deg=0.0, depth=10.0, thrusters=true, actuation="real", params=None))]
#[allow(clippy::too_many_arguments)] // the keyword arguments of `hauv trim`, one for one
pub fn trim<'py>(
    py: Python<'py>,
    speed: Option<f64>,
    glide: bool,
    flight_path_deg: f64,
    heading_deg: f64,
    turn_rate_deg: f64,
    depth: f64,
    thrusters: bool,
    actuation: &str,
    params: Option<&Bound<'py, Params>>,
) -> PyResult<Bound<'py, PyAny>> {
    for (name, v) in [
        ("speed", speed.unwrap_or(0.0)),
        ("flight_path_deg", flight_path_deg),
        ("heading_deg", heading_deg),
        ("turn_rate_deg", turn_rate_deg),
        ("depth", depth),
    ] {
        if !v.is_finite() {
            return Err(input_err(
                py,
                name,
                format!("expected a finite number, found {v}"),
            ));
        }
    }
    if glide && speed.is_some() {
        return Err(input_err(
            py,
            "speed",
            "a glide finds its own speed: give speed or glide, not both".into(),
        ));
    }
    if !(0.0..=hauv_model::MAX_DEPTH).contains(&depth) {
        return Err(input_err(
            py,
            "depth",
            format!("expected 0 to {} m, found {depth}", hauv_model::MAX_DEPTH),
        ));
    }
    let mut spec = if glide {
        TrimSpec::glide(flight_path_deg.to_radians())
    } else {
        let mut s = TrimSpec::level(speed.unwrap_or(0.0));
        s.flight_path = flight_path_deg.to_radians();
        s.thrusters = thrusters;
        s
    }
    .with_turn_rate(turn_rate_deg.to_radians())
    .with_depth(depth);
    spec.heading = heading_deg.to_radians();
    let plant = Plant::new(Params::or_folaga(params));
    let t = hauv_model::trim(&plant, &spec, actuation_of(py, actuation)?).map_err(|e| match e {
        TrimError::Spec(_) => err_with_field::<crate::convert::InputError>(py, e.to_string(), None),
        e => err_with_field::<crate::convert::ModelError>(py, e.to_string(), None),
    })?;
    trim_dict(py, &t)
}

fn trim_dict<'py>(py: Python<'py>, t: &hauv_model::Trim) -> PyResult<Bound<'py, PyAny>> {
    let d = from_json(py, &t.to_json())?;
    d.set_item("state", array1(py, t.state.to_vector().as_slice()))?;
    d.set_item("input", array1(py, &t.input))?;
    Ok(d)
}

/// Raised to stop the checker at its next sample (Ctrl-C during `verify`).
static VERIFY_STOP: AtomicBool = AtomicBool::new(false);

/// Most samples per claim `verify` accepts (as the CLI's `--samples`).
const MAX_SAMPLES: usize = 1_000_000;

/// `hauv verify`: every claim of the paper checked; `claims` is the list `--json` writes (the
/// verdict per form, the evidence, counterexamples), `table` the text table it prints.
#[pyfunction]
#[pyo3(signature = (samples=2000, seed=1, search_steps=400, only=None))]
pub fn verify<'py>(
    py: Python<'py>,
    samples: usize,
    seed: u64,
    search_steps: usize,
    only: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(input_err(
            py,
            "samples",
            format!("expected 1 to {MAX_SAMPLES}, found {samples}"),
        ));
    }
    let prog = hauv_verify::builtin()
        .map_err(|e| err_with_field::<crate::convert::InputError>(py, e.to_string(), None))?;
    let only = only.unwrap_or_default();
    for (i, o) in only.iter().enumerate() {
        if !prog
            .claims()
            .any(|(_, c)| c.id == *o || c.id.starts_with(&format!("{o}.")))
        {
            return Err(input_err(
                py,
                &format!("only[{i}]"),
                format!("no claim `{o}`"),
            ));
        }
    }
    let settings = hauv_verify::Settings {
        samples,
        seed,
        search_steps,
        ..Default::default()
    };
    // a run of its own, stopped by the flag this thread raises on Ctrl-C
    let ctx = std::sync::Arc::new(hauv_verify::limits::RunContext::new(
        settings.max_work,
        settings.max_run_work,
        Some(&VERIFY_STOP),
    ));
    VERIFY_STOP.store(false, Ordering::Relaxed);
    let mut interrupted: Option<PyErr> = None;
    // the checker runs on its own thread; this one polls for Ctrl-C and raises its stop flag
    let report = py.detach(|| {
        std::thread::scope(|s| {
            let h = s.spawn(|| {
                hauv_verify::limits::within(&ctx, || hauv_verify::run(&prog, &settings, &only))
            });
            while !h.is_finished() {
                std::thread::sleep(POLL / 5);
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    interrupted.get_or_insert(e);
                    VERIFY_STOP.store(true, Ordering::Relaxed);
                }
            }
            h.join()
        })
    });
    VERIFY_STOP.store(false, Ordering::Relaxed);
    if let Some(e) = interrupted {
        return Err(e);
    }
    let report = report.map_err(|_| {
        pyo3::exceptions::PyRuntimeError::new_err(
            "the checker stopped on an internal error (a defect: please report it)",
        )
    })?;
    if report.cut_short {
        return Err(err_with_field::<crate::convert::InputError>(
            py,
            "the run exceeds the total work limit (check fewer samples)".into(),
            Some("samples"),
        ));
    }
    let d = PyDict::new(py);
    d.set_item("claims", from_json(py, &report.json())?)?;
    d.set_item(
        "table",
        PyString::new(py, &hauv_report::verify::table(&report)),
    )?;
    Ok(d)
}
