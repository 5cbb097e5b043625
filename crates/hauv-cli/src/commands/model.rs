//! `hauv model --state STATE.json [--params PARAMS.json] [--form printed|corrected]`

use super::{CliError, load_params};
use hauv_model::{
    Epsilon, ModelError, ModelForm, PlantState, check_state, model_terms, solve_nu_dot,
};
use nalgebra::{Dim, Matrix, RawStorage, Vector3, Vector6};
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::PathBuf;

#[derive(clap::Args)]
pub struct Args {
    /// State file: eta (6), nu (6), eps_p (3), eps_b, eps_p_dot (3), eps_b_dot, optional tau (6).
    #[arg(long)]
    state: PathBuf,
    /// Parameter file (JSON); default: the built-in Fòlaga set.
    #[arg(long)]
    params: Option<PathBuf>,
    /// Rigid-body form: `printed` (Eq. 2–5 as printed) or `corrected`.
    #[arg(long, default_value = "corrected")]
    form: ModelForm,
}

/// The state file of `hauv model`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct StateFile {
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    eta: [f64; 6],
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    nu: [f64; 6],
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    eps_p: [f64; 3],
    eps_b: f64,
    #[serde(deserialize_with = "hauv_model::fixed_len::array")]
    eps_p_dot: [f64; 3],
    eps_b_dot: f64,
    #[serde(default, deserialize_with = "hauv_model::fixed_len::option_array")]
    tau: Option<[f64; 6]>,
}

fn rows<T: Copy + Into<f64>, R: Dim, C: Dim, S: RawStorage<T, R, C>>(
    m: &Matrix<T, R, C, S>,
) -> Value {
    let out: Vec<Vec<f64>> = (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)].into() + 0.0).collect())
        .collect();
    json!(out)
}

fn vec_json<R: Dim, S: RawStorage<f64, R>>(v: &Matrix<f64, R, nalgebra::U1, S>) -> Value {
    json!(v.iter().map(|x| x + 0.0).collect::<Vec<f64>>()) // + 0.0 prints −0 as 0
}

pub fn run(args: &Args) -> Result<(), CliError> {
    let params = load_params(args.params.as_deref())?;
    let file = args.state.display().to_string();
    let s: StateFile = hauv_model::from_json_file(&args.state)?;
    let x = PlantState {
        eta: Vector6::from(s.eta),
        nu: Vector6::from(s.nu),
        eps: Epsilon::new(Vector3::from(s.eps_p), s.eps_b),
        eps_dot: Epsilon::new(Vector3::from(s.eps_p_dot), s.eps_b_dot),
    };
    check_state(&params, &x, &file)?;
    let tau = Vector6::from(s.tau.unwrap_or([0.0; 6]));
    if let Some(i) = tau.iter().position(|t| !t.is_finite()) {
        return Err(CliError::Input(format!(
            "{file}: field `tau[{i}]`: expected a finite number"
        )));
    }
    let (eta, nu, eps, eps_dot) = (x.eta, x.nu, x.eps, x.eps_dot);
    let failed = |e: ModelError| match e {
        ModelError::PitchSingularity { .. } => {
            CliError::Input(format!("{file}: field `eta[4]`: {e}"))
        }
        e => CliError::Failed(format!(
            "{file}: the model cannot be evaluated at this state: {e}; nothing is printed"
        )),
    };
    let terms = model_terms(&params, args.form, &eta, &nu, &eps).map_err(failed)?;
    terms.check_finite().map_err(failed)?;
    let nu_dot =
        solve_nu_dot(&terms, &nu, &eps, &eps_dot, &tau, &Vector6::zeros()).map_err(failed)?;
    let out = json!({
        "form": args.form,
        "m": terms.mass.m,
        "r_g": vec_json(&terms.mass.r_g),
        "M_RB": rows(&terms.rigid.m_rb),
        "C_RB": rows(&terms.rigid.c_rb),
        "T": rows(&terms.rigid.t),
        "M_A": rows(&terms.m_a),
        "C_A": rows(&terms.c_a),
        "D": rows(&terms.d),
        "g": vec_json(&terms.g),
        "J": rows(&terms.j),
        "M": rows(&terms.mass_matrix()),
        "tau": vec_json(&tau),
        "nu_dot": vec_json(&nu_dot),
        "nu_dot_note": "Eq. 6 solved for nu_dot with d = 0 (no current, no neglected dynamics)",
        "params": params,
    });
    if let Some(path) = super::first_null(&out) {
        return Err(CliError::Failed(format!(
            "{file}: `{path}` is not a finite number at this state; nothing is printed"
        )));
    }
    super::print_stdout(&super::render_json(&out))
}
