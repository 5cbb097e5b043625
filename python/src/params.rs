//! `hauv.Params`: a validated parameter set (the built-in Fòlaga, a file, a dict, an edit).

use crate::convert::{from_json, param_err, to_json};
use hauv_model::{ValidParams, VehicleParams};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::Value;
use std::path::PathBuf;

/// A validated parameter set of the plant (the JSON document of `hauv model`'s `params`).
#[pyclass(frozen, module = "hauv._native", name = "Params")]
#[derive(Clone)]
pub struct Params {
    pub inner: ValidParams,
    source: String,
}

impl Params {
    pub fn folaga_set() -> Self {
        Params {
            inner: ValidParams::folaga(),
            source: "built-in".into(),
        }
    }

    fn parse(py: Python<'_>, doc: &Value, source: &str) -> PyResult<Self> {
        let text = serde_json::to_string(doc).expect("a JSON value serialises");
        let inner = VehicleParams::from_json_str(&text, source).map_err(|e| param_err(py, e))?;
        Ok(Params {
            inner,
            source: source.into(),
        })
    }

    fn document(&self) -> Value {
        serde_json::to_value(&*self.inner).expect("parameters serialise")
    }

    pub fn from_valid(inner: ValidParams) -> Self {
        Params {
            inner,
            source: "plant".into(),
        }
    }

    /// `params` or the built-in set.
    pub fn or_folaga(params: Option<&Bound<'_, Params>>) -> ValidParams {
        params.map_or_else(ValidParams::folaga, |p| p.get().inner.clone())
    }
}

#[pymethods]
impl Params {
    /// The built-in Fòlaga set, with `changes` (a dict of top-level fields) applied.
    #[new]
    #[pyo3(signature = (changes=None))]
    fn new(py: Python<'_>, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let base = Self::folaga_set();
        match changes {
            Some(c) => base.edited(py, c),
            None => Ok(base),
        }
    }

    /// The built-in Fòlaga set (docs/model.md says where each number comes from).
    #[staticmethod]
    fn folaga() -> Self {
        Self::folaga_set()
    }

    /// A parameter file (JSON), read and validated as `hauv --params FILE` does.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let inner = VehicleParams::from_file(&path).map_err(|e| param_err(py, e))?;
        Ok(Params {
            inner,
            source: path.display().to_string(),
        })
    }

    /// A whole parameter document as a dict (every field, as `to_dict()` gives).
    #[staticmethod]
    fn from_dict(py: Python<'_>, doc: &Bound<'_, PyAny>) -> PyResult<Self> {
        Self::parse(py, &to_json(doc, "")?, "dict")
    }

    /// A copy with the top-level fields of `changes` replaced (e.g. `{"m_p": 9.5}`), validated
    /// again: an unknown field or a bad value raises `ParamError` naming it.
    fn edited(&self, py: Python<'_>, changes: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut doc = self.document();
        let Value::Object(c) = to_json(changes.as_any(), "")? else {
            unreachable!("a dict converts to an object")
        };
        if let Value::Object(m) = &mut doc {
            m.extend(c);
        }
        Self::parse(py, &doc, "edited parameters")
    }

    /// Every field as a dict (JSON types).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        from_json(py, &self.document())
    }

    /// Where the set came from: `built-in`, a path, `dict` or `edited parameters`.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other
            .cast::<Params>()
            .is_ok_and(|o| *o.get().inner == *self.inner)
    }

    fn __repr__(&self) -> String {
        format!(
            "Params(source={:?}, m_s={} kg, m_p={} kg, volume={} m³)",
            self.source, self.inner.m_s, self.inner.m_p, self.inner.volume
        )
    }
}
