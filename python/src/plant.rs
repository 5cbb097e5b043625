//! `hauv.Plant` (Eq. 6 with the actuators, batched), `hauv.model_terms` (Eq. 2–5, 18–20
//! term by term), linearisation, modes and parameter sensitivities at a state.

use crate::convert::{
    array2, err_with_field, input_err, mat, matrix, model_err, state_err, to_json, vec, vector,
};
use crate::params::Params;
use hauv_model::{
    InputSet, ModelForm, Parameter, PlantInput, PlantState, STATE_DIM, STATE_NAMES, SeaCurrent,
    ValidParams, check_state, configuration_matrix, model_terms as terms_at, sensitivity,
    solve_nu_dot,
};
use nalgebra::{Matrix6x3, SVector, Vector3, Vector6};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// Most states of one batched call: 10⁷ (1.6 GB of states and derivatives).
pub const MAX_BATCH: usize = 10_000_000;

pub fn form_of(py: Python<'_>, form: &str) -> PyResult<ModelForm> {
    form.parse::<ModelForm>().map_err(|_| {
        input_err(
            py,
            "form",
            format!("expected `printed` or `corrected`, found `{form}`"),
        )
    })
}

pub fn actuation_of(py: Python<'_>, a: &str) -> PyResult<InputSet> {
    match a {
        "ideal" => Ok(InputSet::Tau),
        "real" => Ok(InputSet::Jets),
        _ => Err(input_err(
            py,
            "actuation",
            format!("expected `ideal` (τ, 8 inputs) or `real` (jets, 5 inputs), found `{a}`"),
        )),
    }
}

fn current_of(py: Python<'_>, c: Option<&Bound<'_, PyAny>>) -> PyResult<SeaCurrent> {
    let Some(c) = c else {
        return Ok(SeaCurrent::None);
    };
    if c.is_none() {
        return Ok(SeaCurrent::None);
    }
    let v = to_json(c, "current")?;
    serde_json::from_value(v).map_err(|e| {
        input_err(
            py,
            "current",
            format!("{e} (expected {{\"kind\": \"none\"}}, {{\"kind\": \"relative_velocity\", \"v_n\": [3]}} or {{\"kind\": \"force\", \"f_w\": [3], \"angles_w\": [3]}})"),
        )
    })
}

/// A 20-vector as the plant state, checked against the admissible region (`what` names it).
pub fn state_of(py: Python<'_>, p: &ValidParams, x: &[f64], what: &str) -> PyResult<PlantState> {
    let s = PlantState::from_vector(&SVector::<f64, STATE_DIM>::from_column_slice(x));
    check_state(p, &s, what).map_err(|e| state_err(py, e))?;
    Ok(s)
}

/// The plant of Eq. 6 (the "complete vehicle dynamics"), with either the paper's ideal input
/// (τ ∈ ℝ⁶ and the two ε rate commands: 8 inputs) or the vehicle's actuators (three jet
/// thrusts and the two ε rate commands: 5 inputs).
#[pyclass(frozen, module = "hauv._native", name = "Plant")]
pub struct PyPlant {
    plant: hauv_model::Plant,
    actuation: InputSet,
    b: Matrix6x3<f64>,
}

impl PyPlant {
    fn input(&self, u: &[f64]) -> PlantInput {
        let m = self.actuation.inputs();
        // `actuation_of` makes only these two
        let tau = if self.actuation == InputSet::Jets {
            self.b * Vector3::new(u[0], u[1], u[2])
        } else {
            Vector6::from_column_slice(&u[..6])
        };
        PlantInput {
            tau,
            eps_cmd: hauv_model::EpsCommand {
                p_rate: u[m - 2],
                b_rate: u[m - 1],
            },
        }
    }

    fn inputs(
        &self,
        py: Python<'_>,
        u: Option<&Bound<'_, PyAny>>,
        rows: Option<usize>,
    ) -> PyResult<Vec<f64>> {
        let m = self.actuation.inputs();
        let Some(u) = u.filter(|u| !u.is_none()) else {
            return Ok(vec![0.0; m * rows.unwrap_or(1)]);
        };
        let (r, c, data) = matrix(u, "u")?;
        if r != rows || c != m {
            let want = match rows {
                Some(n) => format!("({n}, {m})"),
                None => format!("({m},)"),
            };
            let found = match r {
                Some(k) => format!("({k}, {c})"),
                None => format!("({c},)"),
            };
            return Err(input_err(
                py,
                "u",
                format!(
                    "expected shape {want} for `{}` actuation, found {found}",
                    self.actuation.name()
                ),
            ));
        }
        Ok(data)
    }

    fn linearization(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        u: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<hauv_model::Linearization> {
        let (s, us) = self.one(py, x, u)?;
        hauv_model::linearize(&self.plant, &s, &us, self.actuation)
            .map_err(|e| model_err(py, "x", e))
    }

    fn one(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        u: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<(PlantState, Vec<f64>)> {
        let x = vector(x, STATE_DIM, "x")?;
        let s = state_of(py, self.plant.params(), &x, "x")?;
        Ok((s, self.inputs(py, u, None)?))
    }
}

#[pymethods]
impl PyPlant {
    #[new]
    #[pyo3(signature = (params=None, current=None, form="corrected", actuation="ideal", neglected_dynamics=true))]
    fn new(
        py: Python<'_>,
        params: Option<&Bound<'_, Params>>,
        current: Option<&Bound<'_, PyAny>>,
        form: &str,
        actuation: &str,
        neglected_dynamics: bool,
    ) -> PyResult<Self> {
        let p = Params::or_folaga(params);
        let b = configuration_matrix(&p.jets);
        let plant = hauv_model::Plant::new(p)
            .with_form(form_of(py, form)?)
            .with_current(current_of(py, current)?)
            .with_neglected_dynamics(neglected_dynamics);
        Ok(PyPlant {
            plant,
            actuation: actuation_of(py, actuation)?,
            b,
        })
    }

    /// ẋ = f(x, u). `x` of shape (20,) or (N, 20) (order: `STATE_NAMES`), `u` of shape (m,) or
    /// (N, m) (order: `input_names`; None is zero). A batch runs without the GIL, in parallel.
    #[pyo3(signature = (x, u=None))]
    fn derivative<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (rows, cols, xs) = matrix(x, "x")?;
        if cols != STATE_DIM {
            return Err(input_err(
                py,
                "x",
                format!("expected {STATE_DIM} columns (the state), found {cols}"),
            ));
        }
        let Some(n) = rows else {
            let s = state_of(py, self.plant.params(), &xs, "x")?;
            let us = self.inputs(py, u, None)?;
            let dx = self
                .plant
                .derivative(&s, &self.input(&us))
                .map_err(|e| model_err(py, "x", e))?;
            return Ok(vec(py, &dx.to_vector()));
        };
        if n > MAX_BATCH {
            return Err(input_err(
                py,
                "x",
                format!("at most {MAX_BATCH} states per call, found {n}"),
            ));
        }
        let us = self.inputs(py, u, Some(n))?;
        let m = self.actuation.inputs();
        let p = self.plant.params();
        let row = |i: usize| &xs[i * STATE_DIM..(i + 1) * STATE_DIM];
        let input = |i: usize| self.input(&us[i * m..(i + 1) * m]);
        // Each row is checked and evaluated in the parallel part (no label is formatted, no
        // Python object made); on any failure the rows are scanned again in order, so the
        // error names the first bad row whatever the thread count.
        let out: Option<Vec<f64>> = py.detach(|| {
            let mut out = vec![0.0; n * STATE_DIM];
            out.par_chunks_mut(STATE_DIM)
                .enumerate()
                .try_for_each(|(i, o)| {
                    let s = PlantState::from_vector(&SVector::from_column_slice(row(i)));
                    check_state(p, &s, "x").ok()?;
                    let dx = self.plant.derivative(&s, &input(i)).ok()?;
                    o.copy_from_slice(dx.to_vector().as_slice());
                    Some(())
                })?;
            Some(out)
        });
        let Some(out) = out else {
            for i in 0..n {
                let s = state_of(py, p, row(i), &format!("x[{i}]"))?;
                self.plant
                    .derivative(&s, &input(i))
                    .map_err(|e| model_err(py, &format!("x[{i}]"), e))?;
            }
            // the two passes evaluate the same pure functions: not reached
            return Err(pyo3::exceptions::PyRuntimeError::new_err(
                "a row failed in the parallel pass and none in the serial one",
            ));
        };
        array2(py, n, STATE_DIM, out)
    }

    /// A = ∂f/∂x and B = ∂f/∂u at (x, u), exact (dual numbers), as a dict with the names of
    /// the rows and columns.
    #[pyo3(signature = (x, u=None))]
    fn linearize<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let lin = self.linearization(py, x, u)?;
        let d = PyDict::new(py);
        d.set_item("A", mat(py, &lin.a)?)?;
        d.set_item("B", mat(py, &lin.b)?)?;
        d.set_item("f", vec(py, &lin.f0))?;
        d.set_item("states", STATE_NAMES.to_vec())?;
        d.set_item("inputs", self.actuation.input_names())?;
        Ok(d)
    }

    /// The modes of the linearisation at (x, u): eigenvalues with multiplicity, natural
    /// frequency, damping ratio, time constant, dominant states, uncontrollable count.
    #[pyo3(signature = (x, u=None))]
    fn modes<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let lin = self.linearization(py, x, u)?;
        modes_dict(py, &lin)
    }

    /// ∂ẋ/∂θ at (x, u) for the named parameters (`m_s`, `Lambda[1]`, `M_A[2][2]`, `D_q[0]`, …):
    /// a (20, len(parameters)) array, exact (dual numbers).
    #[pyo3(signature = (x, parameters, u=None))]
    fn sensitivity<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        parameters: Vec<String>,
        u: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let (s, us) = self.one(py, x, u)?;
        let ps: Vec<Parameter> = parameters
            .iter()
            .enumerate()
            .map(|(i, n)| {
                n.parse::<Parameter>()
                    .map_err(|e| input_err(py, &format!("parameters[{i}]"), e))
            })
            .collect::<PyResult<_>>()?;
        let m =
            sensitivity::state_derivative(&self.plant, &s, &self.input(&us), &ps).map_err(|e| {
                match e {
                    sensitivity::SensitivityError::Model { source, .. } => {
                        model_err(py, "x", source)
                    }
                    e => input_err(py, "parameters", e.to_string()),
                }
            })?;
        mat(py, &m)
    }

    /// `ideal` or `real`.
    #[getter]
    fn actuation(&self) -> &'static str {
        self.actuation.name()
    }

    /// `printed` or `corrected`.
    #[getter]
    fn form(&self) -> &'static str {
        match self.plant.form() {
            ModelForm::AsPrinted => "printed",
            ModelForm::Corrected => "corrected",
        }
    }

    /// The input names, in the order of `u`.
    #[getter]
    fn input_names(&self) -> Vec<&'static str> {
        self.actuation.input_names()
    }

    /// The parameters.
    #[getter]
    fn params(&self) -> Params {
        Params::from_valid(self.plant.params().clone())
    }

    /// The configuration matrix B (6 × 3): τ = B f for jet thrusts f (Eq. 1's τ from the jets).
    #[getter]
    fn configuration<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        mat(py, &self.b)
    }

    /// The state at rest and neutrally buoyant (battery mid-travel, ballast at neutral).
    fn at_rest<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        vec(py, &PlantState::at_rest(self.plant.params()).to_vector())
    }

    fn __repr__(&self) -> String {
        format!(
            "Plant(form={:?}, actuation={:?}, current={:?}, neglected_dynamics={})",
            self.form(),
            self.actuation.name(),
            self.plant.current(),
            self.plant.neglected_dynamics()
        )
    }
}

/// The modes of a linearisation as a dict (the fields of `hauv linearize --json`'s `modes`).
pub fn modes_dict<'py>(
    py: Python<'py>,
    lin: &hauv_model::Linearization,
) -> PyResult<Bound<'py, PyDict>> {
    let m = hauv_model::modes(lin)
        .map_err(|e| err_with_field::<crate::convert::ModelError>(py, e.to_string(), None))?;
    let d = PyDict::new(py);
    d.set_item("controllable_rank", m.controllable_rank)?;
    let list: Vec<Bound<'py, PyDict>> = m
        .modes
        .iter()
        .map(|md| {
            let o = PyDict::new(py);
            o.set_item("re", md.re + 0.0)?;
            o.set_item("im", md.im)?;
            o.set_item("multiplicity", md.multiplicity)?;
            o.set_item("natural_frequency", md.natural_frequency)?;
            o.set_item("damping_ratio", md.damping_ratio)?;
            o.set_item("time_constant", md.time_constant)?;
            o.set_item("dominant", md.dominant.clone())?;
            o.set_item("uncontrollable", md.uncontrollable)?;
            Ok(o)
        })
        .collect::<PyResult<_>>()?;
    d.set_item("modes", list)?;
    Ok(d)
}

/// Every term of the model at a state (the JSON of `hauv model`): `m`, `r_g`, `M_RB`, `C_RB`,
/// `T`, `M_A`, `C_A`, `D`, `g`, `J`, `M`, `tau` and `nu_dot` (Eq. 6 solved with d = 0).
#[pyfunction]
#[pyo3(signature = (x, params=None, form="corrected", tau=None))]
pub fn model_terms<'py>(
    py: Python<'py>,
    x: &Bound<'py, PyAny>,
    params: Option<&Bound<'py, Params>>,
    form: &str,
    tau: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let p = Params::or_folaga(params);
    let form = form_of(py, form)?;
    let xv = vector(x, STATE_DIM, "x")?;
    let s = state_of(py, &p, &xv, "x")?;
    let tau = match tau.filter(|t| !t.is_none()) {
        Some(t) => Vector6::from_column_slice(&vector(t, 6, "tau")?),
        None => Vector6::zeros(),
    };
    let failed = |e| model_err(py, "the model cannot be evaluated at this state", e);
    let t = terms_at(&p, form, &s.eta, &s.nu, &s.eps).map_err(failed)?;
    t.check_finite().map_err(failed)?;
    let nu_dot =
        solve_nu_dot(&t, &s.nu, &s.eps, &s.eps_dot, &tau, &Vector6::zeros()).map_err(failed)?;
    let d = PyDict::new(py);
    d.set_item(
        "form",
        if form == ModelForm::AsPrinted {
            "printed"
        } else {
            "corrected"
        },
    )?;
    d.set_item("m", t.mass.m)?;
    d.set_item("r_g", vec(py, &t.mass.r_g))?;
    d.set_item("M_RB", mat(py, &t.rigid.m_rb)?)?;
    d.set_item("C_RB", mat(py, &t.rigid.c_rb)?)?;
    d.set_item("T", mat(py, &t.rigid.t)?)?;
    d.set_item("M_A", mat(py, &t.m_a)?)?;
    d.set_item("C_A", mat(py, &t.c_a)?)?;
    d.set_item("D", mat(py, &t.d)?)?;
    d.set_item("g", vec(py, &t.g))?;
    d.set_item("J", mat(py, &t.j)?)?;
    d.set_item("M", mat(py, &t.mass_matrix())?)?;
    d.set_item("tau", vec(py, &tau))?;
    d.set_item("nu_dot", vec(py, &nu_dot))?;
    Ok(d)
}
