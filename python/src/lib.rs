//! `hauv._native`: the Rust side of the Python package `hauv` (PyO3, stable ABI ≥ 3.9).
//!
//! Every function checks its input and raises the package's exceptions (`InputError` and
//! its subclasses `ParamError`, `StateError`, `MissionError`, all `ValueError`s; `ModelError`,
//! an `ArithmeticError`), each with a `field` attribute; nothing here panics on user input.
//! The Python layer (`python/hauv/`) adds the state helpers, the PVS vehicle and the stubs.

mod convert;
mod frames;
mod params;
mod plant;
mod sim;

use pyo3::prelude::*;

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("InputError", py.get_type::<convert::InputError>())?;
    m.add("ParamError", py.get_type::<convert::ParamError>())?;
    m.add("StateError", py.get_type::<convert::StateError>())?;
    m.add("MissionError", py.get_type::<convert::MissionError>())?;
    m.add("ModelError", py.get_type::<convert::ModelError>())?;
    m.add_class::<params::Params>()?;
    m.add_class::<plant::PyPlant>()?;
    m.add_function(wrap_pyfunction!(plant::model_terms, m)?)?;
    m.add_function(wrap_pyfunction!(sim::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim::trim, m)?)?;
    m.add_function(wrap_pyfunction!(sim::verify, m)?)?;
    for f in [
        wrap_pyfunction!(frames::world_ned_to_enu, m)?,
        wrap_pyfunction!(frames::body_frd_to_flu, m)?,
        wrap_pyfunction!(frames::twist_frd_to_flu, m)?,
        wrap_pyfunction!(frames::eta_ned_to_enu, m)?,
        wrap_pyfunction!(frames::eta_enu_to_ned, m)?,
        wrap_pyfunction!(frames::attitude_ned_to_enu, m)?,
        wrap_pyfunction!(frames::pose_covariance_ned_to_enu, m)?,
        wrap_pyfunction!(frames::twist_covariance_frd_to_flu, m)?,
    ] {
        m.add_function(f)?;
    }
    m.add("STATE_NAMES", hauv_model::STATE_NAMES.to_vec())?;
    m.add("STATE_DIM", hauv_model::STATE_DIM)?;
    m.add("MAX_BATCH", plant::MAX_BATCH)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
