//! Python ↔ Rust: exceptions naming the field, Python objects as JSON (so that a dict goes
//! through the same parser and validation as a file), arrays in and out.

use numpy::{PyArray1, PyArray2, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::exceptions::{PyArithmeticError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;

pyo3::create_exception!(
    _native,
    InputError,
    PyValueError,
    "Bad input: a wrong shape, a number that is not finite, an unknown or invalid field. `field` names it (or is None)."
);
pyo3::create_exception!(
    _native,
    ParamError,
    InputError,
    "An invalid parameter set; `field` names the parameter as spelled in the JSON (e.g. `Lambda[2]`)."
);
pyo3::create_exception!(
    _native,
    StateError,
    InputError,
    "A state outside the model's admissible region (depth, speed, angles, ε ranges); `field` names the component."
);
pyo3::create_exception!(
    _native,
    MissionError,
    InputError,
    "An invalid mission (or limits); `field` names the mission field."
);
pyo3::create_exception!(
    _native,
    ModelError,
    PyArithmeticError,
    "The model cannot be evaluated here (pitch singularity of J(η), M not positive definite, a non-finite result)."
);

/// An exception of type `E` with message `msg` and attribute `field`.
pub fn err_with_field<E: pyo3::PyTypeInfo>(
    py: Python<'_>,
    msg: String,
    field: Option<&str>,
) -> PyErr {
    let e = PyErr::new::<E, _>(msg);
    // setting an attribute on a fresh exception instance cannot fail but for memory
    let _ = e.value(py).setattr("field", field);
    e
}

/// A [`hauv_model::ParamError`] as `hauv.ParamError`.
pub fn param_err(py: Python<'_>, e: hauv_model::ParamError) -> PyErr {
    err_with_field::<ParamError>(py, e.to_string(), e.field())
}

/// A [`hauv_model::StateError`] as `hauv.StateError`.
pub fn state_err(py: Python<'_>, e: hauv_model::StateError) -> PyErr {
    err_with_field::<StateError>(py, e.to_string(), e.field())
}

/// A [`hauv_sim::MissionError`] as `hauv.MissionError`.
pub fn mission_err(py: Python<'_>, e: hauv_sim::MissionError) -> PyErr {
    err_with_field::<MissionError>(py, e.to_string(), e.field())
}

/// An input error about `field`.
pub fn input_err(py: Python<'_>, field: &str, msg: String) -> PyErr {
    err_with_field::<InputError>(py, format!("field `{field}`: {msg}"), Some(field))
}

/// A model failure as `hauv.ModelError`; the pitch singularity names `eta[4]`.
pub fn model_err(py: Python<'_>, what: &str, e: hauv_model::ModelError) -> PyErr {
    let field = matches!(e, hauv_model::ModelError::PitchSingularity { .. }).then_some("eta[4]");
    err_with_field::<ModelError>(py, format!("{what}: {e}"), field)
}

/// Deepest nesting of a Python object turned into JSON (a parameter or mission document
/// is 4 deep; a self-referencing list would recurse for ever).
const MAX_DEPTH: usize = 32;

/// A Python object (dict, list, tuple, str, bool, int, float, None, or anything with
/// `tolist()` such as a numpy array or scalar) as JSON. A float that is not finite, a key
/// that is not a string, or another type is an [`InputError`] naming the path.
pub fn to_json(obj: &Bound<'_, PyAny>, path: &str) -> PyResult<Value> {
    to_json_at(obj, path, 0)
}

fn to_json_at(obj: &Bound<'_, PyAny>, path: &str, depth: usize) -> PyResult<Value> {
    let py = obj.py();
    let shown = if path.is_empty() { "." } else { path };
    if depth > MAX_DEPTH {
        return Err(input_err(
            py,
            shown,
            format!("nested more than {MAX_DEPTH} levels deep"),
        ));
    }
    let join = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    if obj.is_none() {
        return Ok(Value::Null);
    }
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(Value::from(i));
        }
        if let Ok(u) = obj.extract::<u64>() {
            return Ok(Value::from(u));
        }
        return Err(input_err(
            py,
            shown,
            "an integer out of the 64-bit range".into(),
        ));
    }
    if obj.is_instance_of::<PyFloat>() {
        let x: f64 = obj.extract()?;
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| input_err(py, shown, format!("expected a finite number, found {x}")));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut m = serde_json::Map::new();
        for (k, v) in d.iter() {
            let Ok(k) = k.cast::<PyString>() else {
                return Err(input_err(
                    py,
                    shown,
                    format!("expected string keys, found {}", k.repr()?),
                ));
            };
            let k = k.extract::<String>()?;
            let v = to_json_at(&v, &join(&k), depth + 1)?;
            m.insert(k, v);
        }
        return Ok(Value::Object(m));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let mut out = Vec::new();
        for (i, v) in obj.try_iter()?.enumerate() {
            out.push(to_json_at(&v?, &format!("{path}[{i}]"), depth + 1)?);
        }
        return Ok(Value::Array(out));
    }
    if obj.hasattr("tolist")? {
        let l = obj.call_method0("tolist")?;
        if !l.is(obj) {
            return to_json_at(&l, path, depth + 1);
        }
    }
    Err(input_err(
        py,
        shown,
        format!(
            "expected a number, string, list or dict, found {}",
            obj.get_type().name()?
        ),
    ))
}

/// JSON as a Python object (dicts, lists, floats, ints, strings, bools, None), through
/// Python's own `json` module so that every type is the one `json.load` gives.
pub fn from_json<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| PyValueError::new_err(e.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// A float array of exactly `n` values (any array-like: list, tuple, numpy array), each
/// finite, for the argument `what`.
pub fn vector(obj: &Bound<'_, PyAny>, n: usize, what: &str) -> PyResult<Vec<f64>> {
    let (rows, cols, data) = matrix(obj, what)?;
    if rows.is_some() || cols != n {
        let found = match rows {
            Some(r) => format!("shape ({r}, {cols})"),
            None => format!("shape ({cols},)"),
        };
        return Err(input_err(
            obj.py(),
            what,
            format!("expected shape ({n},), found {found}"),
        ));
    }
    Ok(data)
}

/// A 1-D or 2-D float array as (rows if 2-D, columns, row-major data), each value finite.
pub fn matrix(obj: &Bound<'_, PyAny>, what: &str) -> PyResult<(Option<usize>, usize, Vec<f64>)> {
    let py = obj.py();
    // fast path: already a contiguous float64 array (what a loop over states passes), read
    // in place with no conversion call into numpy
    let direct = if let Ok(a) = obj.cast::<PyArray1<f64>>() {
        a.try_readonly()
            .ok()
            .and_then(|ro| ro.as_slice().ok().map(|s| (None, s.len(), s.to_vec())))
    } else if let Ok(a) = obj.cast::<PyArray2<f64>>() {
        let s = a.shape();
        let (r, c) = (s[0], s[1]);
        a.try_readonly()
            .ok()
            .and_then(|ro| ro.as_slice().ok().map(|v| (Some(r), c, v.to_vec())))
    } else {
        None
    };
    if let Some((rows, cols, data)) = direct {
        return finite(py, what, rows, cols, data);
    }
    let np = py.import("numpy")?;
    let arr = np
        .call_method1("asarray", (obj,))
        .and_then(|a| {
            let kw = PyDict::new(py);
            kw.set_item("dtype", "float64")?;
            np.call_method("ascontiguousarray", (a,), Some(&kw))
        })
        .map_err(|e| input_err(py, what, format!("expected an array of numbers ({e})")))?;
    let (rows, cols, data) = if let Ok(a) = arr.cast::<PyArray1<f64>>() {
        let ro = a.readonly();
        (None, a.len(), ro.as_slice()?.to_vec())
    } else if let Ok(a) = arr.cast::<PyArray2<f64>>() {
        let ro = a.readonly();
        let s = a.shape();
        (Some(s[0]), s[1], ro.as_slice()?.to_vec())
    } else {
        let nd: usize = arr.getattr("ndim")?.extract()?;
        return Err(input_err(
            py,
            what,
            format!("expected a 1-D or 2-D array, found {nd}-D"),
        ));
    };
    finite(py, what, rows, cols, data)
}

/// `data` if every value is finite, else an [`InputError`] naming the first that is not.
fn finite(
    py: Python<'_>,
    what: &str,
    rows: Option<usize>,
    cols: usize,
    data: Vec<f64>,
) -> PyResult<(Option<usize>, usize, Vec<f64>)> {
    if let Some(k) = data.iter().position(|x| !x.is_finite()) {
        let at = match rows {
            Some(_) => format!("{what}[{}, {}]", k / cols.max(1), k % cols.max(1)),
            None => format!("{what}[{k}]"),
        };
        return Err(input_err(
            py,
            &at,
            format!("expected a finite number, found {}", data[k]),
        ));
    }
    Ok((rows, cols, data))
}

/// A 1-D numpy array.
pub fn array1<'py>(py: Python<'py>, v: &[f64]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, v).into_any()
}

/// A 2-D numpy array from row-major data.
pub fn array2<'py>(
    py: Python<'py>,
    rows: usize,
    cols: usize,
    v: Vec<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    Ok(PyArray1::from_vec(py, v).reshape([rows, cols])?.into_any())
}

/// A nalgebra matrix as a 2-D numpy array (−0 written as 0, as the CLI prints).
pub fn mat<'py, R: nalgebra::Dim, C: nalgebra::Dim, S: nalgebra::RawStorage<f64, R, C>>(
    py: Python<'py>,
    m: &nalgebra::Matrix<f64, R, C, S>,
) -> PyResult<Bound<'py, PyAny>> {
    let (r, c) = (m.nrows(), m.ncols());
    let v: Vec<f64> = (0..r)
        .flat_map(|i| (0..c).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)] + 0.0)
        .collect();
    array2(py, r, c, v)
}

/// A nalgebra vector as a 1-D numpy array (−0 written as 0).
pub fn vec<'py, R: nalgebra::Dim, S: nalgebra::RawStorage<f64, R>>(
    py: Python<'py>,
    v: &nalgebra::Matrix<f64, R, nalgebra::U1, S>,
) -> Bound<'py, PyAny> {
    let v: Vec<f64> = v.iter().map(|x| x + 0.0).collect();
    array1(py, &v)
}
