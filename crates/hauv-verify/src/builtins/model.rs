//! The vehicle of the builtins and its model: the Fòlaga parameters the model builtins use
//! ([`params`], [`parameter`]), the deliberately different plant that `nudot_plant` simulates
//! ([`plant_params`], [`plant`]), and the model builtins themselves — `hauv-model`'s and
//! `hauv-control`'s own generic code, run on the path's scalar (float jets, or
//! $\mathrm{GF}(p)$ series in exact mode).

use super::{R, T, want, want_shape};
use crate::error::{Pos, VerifyError};
use crate::matrix::{Entry, Mat};
use crate::value::Shape;
use hauv_model::VehicleParams;
use hauv_model::{Epsilon, ModelForm};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use std::sync::OnceLock;

/// The parameter set model builtins use.
///
/// # Example
/// ```
/// assert_eq!(hauv_verify::builtins::params().m_p, 9.0); // the Fòlaga
/// ```
pub fn params() -> &'static VehicleParams {
    static P: OnceLock<VehicleParams> = OnceLock::new();
    P.get_or_init(VehicleParams::folaga)
}

/// The parameters of the *plant* that `nudot_plant` simulates: the Fòlaga, deliberately unlike
/// the controller's model (which is [`params`]): hull 0.2 kg lighter, COG 5 mm aft and 3 mm low,
/// inertia +8 %, added mass +15 %, linear damping +30 %, quadratic damping −20 %.
///
/// # Example
/// ```
/// let (p, c) = (hauv_verify::builtins::plant_params(), hauv_verify::builtins::params());
/// assert!((p.d_l[0] / c.d_l[0] - 1.3).abs() < 1e-12); // the plant's damping is 30 % more
/// ```
pub fn plant_params() -> &'static hauv_model::ValidParams {
    static P: OnceLock<hauv_model::ValidParams> = OnceLock::new();
    P.get_or_init(|| {
        let mut p = VehicleParams::folaga();
        p.lambda = [
            p.lambda[0] - 0.005 * p.m_s,
            p.lambda[1],
            p.lambda[2] + 0.003 * p.m_s,
        ];
        p.m_s -= 0.2;
        p.i_s = p.i_s.map(|r| r.map(|x| x * 1.08));
        p.m_a = p.m_a.map(|r| r.map(|x| x * 1.15));
        p.d_l = p.d_l.map(|x| x * 1.3);
        p.d_q = p.d_q.map(|x| x * 0.8);
        p.validated("the checker's plant parameters")
            .expect("a valid variation of the Fòlaga")
    })
}

/// The plant `nudot_plant` evaluates: [`plant_params`], corrected form, neglected dynamics on,
/// a current of (0.15, −0.1, 0.05) m/s in NED as a relative velocity.
///
/// # Example
/// ```
/// use hauv_model::SeaCurrent;
/// assert!(matches!(hauv_verify::builtins::plant().current(), SeaCurrent::RelativeVelocity { .. }));
/// ```
pub fn plant() -> &'static hauv_model::Plant {
    static P: OnceLock<hauv_model::Plant> = OnceLock::new();
    P.get_or_init(|| {
        hauv_model::Plant::new(plant_params().clone())
            .with_current(hauv_model::SeaCurrent::RelativeVelocity {
                v_n: [0.15, -0.1, 0.05],
            })
            .with_neglected_dynamics(true)
    })
}

/// A Fòlaga parameter as a constant value.
///
/// # Example
/// ```
/// let pos = hauv_verify::Pos { file: "doc".into(), line: 1, col: 1 };
/// use hauv_verify::{builtins::parameter, value::Value};
/// let m_p: Value = parameter("m_p", &pos).unwrap();
/// assert_eq!(m_p.re(), vec![9.0]);
/// assert!(parameter::<Value>("m_q", &pos).is_err()); // no such parameter: an error at the place
/// ```
pub fn parameter<M: Mat>(name: &str, pos: &Pos) -> R<M> {
    let p = params();
    let s = |x: f64| M::scalar(x);
    let v = |x: [f64; 3]| M::from_fn(3, 1, |i| M::E::constant(x[i]));
    Ok(match name {
        "m_s" => s(p.m_s),
        "m_p" => s(p.m_p),
        "eps_b_max" => s(p.eps_b_max),
        "rho" => s(p.rho),
        "g" => s(p.g),
        "volume" => s(p.volume),
        "eps_p_travel" => s(p.eps_p_travel),
        "eps_b_rate_max" => s(p.eps_b_rate_max),
        "eps_p_rate_max" => s(p.eps_p_rate_max),
        "r_b" => v(p.r_b),
        "Lambda" => v(p.lambda),
        "eps_p_mid" => v(p.eps_p_mid),
        "I_s" => M::from_fn(3, 3, |i| M::E::constant(p.i_s[i / 3][i % 3])),
        _ => {
            return Err(VerifyError::Unknown {
                pos: pos.clone(),
                what: "parameter",
                name: name.into(),
            });
        }
    })
}

fn v3<M: Mat>(v: &M) -> Vector3<T<M>> {
    Vector3::from_fn(|i, _| v.get(i).lower())
}
fn v6<M: Mat>(v: &M) -> Vector6<T<M>> {
    Vector6::from_fn(|i, _| v.get(i).lower())
}
fn eps_of<M: Mat>(args: &[M], i: usize, pos: &Pos, name: &str) -> R<Epsilon<T<M>>> {
    want_shape(name, &args[i], Shape(3, 1), pos)?;
    want_shape(name, &args[i + 1], Shape(1, 1), pos)?;
    Ok(Epsilon::new(v3(&args[i]), args[i + 1].get(0).lower()))
}
fn model_err(pos: &Pos, e: hauv_model::ModelError) -> VerifyError {
    VerifyError::invalid(pos, format!("model: {e}"))
}
fn form(name: &str) -> ModelForm {
    if name.ends_with("_printed") {
        ModelForm::AsPrinted
    } else {
        ModelForm::Corrected
    }
}

/// Calls model builtin `name` (the others are in [`super::call`]).
pub(super) fn call<M: Mat>(name: &str, args: &[M], pos: &Pos) -> R<M> {
    match name {
        "Rzyx" | "Tinv" => {
            want(name, args, 1, pos)?;
            let th = &args[0];
            want_shape(name, th, Shape(3, 1), pos)?;
            let z: T<M> = nalgebra::convert(0.0);
            let t = v3(th);
            let eta = Vector6::new(z, z, z, t[0], t[1], t[2]);
            if name == "Rzyx" {
                Ok(M::from_model(&hauv_model::rotation_body_to_ned(&eta)))
            } else {
                let j = hauv_model::jacobian_inverse(&eta).map_err(|e| model_err(pos, e))?;
                let t: Matrix3<T<M>> = j.fixed_view::<3, 3>(3, 3).into_owned();
                Ok(M::from_model(&t))
            }
        }
        "J" | "Jinv" => {
            want(name, args, 1, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let e = v6(&args[0]);
            let m: Matrix6<T<M>> = if name == "J" {
                hauv_model::jacobian(&e)
            } else {
                hauv_model::jacobian_inverse(&e)
            }
            .map_err(|er| model_err(pos, er))?;
            Ok(M::from_model(&m))
        }
        "MRB" | "MRB_printed" => {
            want(name, args, 2, pos)?;
            let eps = eps_of(args, 0, pos, name)?;
            let rb = hauv_model::rigid_body(params(), form(name), &Vector6::zeros(), &eps);
            Ok(M::from_model(&rb.m_rb))
        }
        "CRB" | "CRB_printed" | "Tact" | "Tact_printed" => {
            want(name, args, 3, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let eps = eps_of(args, 1, pos, name)?;
            let rb = hauv_model::rigid_body(params(), form(name), &v6(&args[0]), &eps);
            Ok(if name.starts_with('C') {
                M::from_model(&rb.c_rb)
            } else {
                M::from_model(&rb.t)
            })
        }
        "MA" => {
            want(name, args, 0, pos)?;
            Ok(M::from_model(&params().m_a_matrix().map(nalgebra::convert)))
        }
        "CA" | "Dmat" => {
            want(name, args, 1, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let n = v6(&args[0]);
            Ok(if name == "CA" {
                M::from_model(&hauv_model::coriolis_added_mass(
                    &params().m_a_matrix().map(nalgebra::convert),
                    &n,
                ))
            } else {
                M::from_model(&hauv_model::damping(params(), &n))
            })
        }
        "grest" => {
            want(name, args, 3, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let eps = eps_of(args, 1, pos, name)?;
            Ok(M::from_model(&hauv_model::restoring_forces(
                params(),
                &v6(&args[0]),
                &eps,
            )))
        }
        "momentum" => {
            want(name, args, 5, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let eps = eps_of(args, 1, pos, name)?;
            let eps_dot = eps_of(args, 3, pos, name)?;
            let (l, h) = hauv_model::corrected::momentum(params(), &v6(&args[0]), &eps, &eps_dot);
            Ok(M::from_model(&Vector6::new(l.x, l.y, l.z, h.x, h.y, h.z)))
        }
        "tau_law" => tau_law(args, pos),
        "fuzzy_Q" => {
            want(name, args, 1, pos)?;
            want_shape(name, &args[0], Shape(1, 1), pos)?;
            let rules = hauv_control::FuzzySettings::default();
            let mut q = vec![nalgebra::convert::<f64, T<M>>(0.0); rules.rules()];
            rules.q(args[0].get(0).lower(), &mut q);
            Ok(M::from_fn(q.len(), 1, |i| M::E::lift(q[i])))
        }
        "nudot_plant" => {
            want(name, args, 9, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            want_shape(name, &args[1], Shape(6, 1), pos)?;
            want_shape(name, &args[8], Shape(6, 1), pos)?;
            let motion = hauv_model::Motion {
                state: hauv_model::PlantState {
                    eta: v6(&args[0]),
                    nu: v6(&args[1]),
                    eps: eps_of(args, 2, pos, name)?,
                    eps_dot: eps_of(args, 4, pos, name)?,
                },
                eps_ddot: eps_of(args, 6, pos, name)?,
            };
            let (nu_dot, _) = plant()
                .acceleration(&motion, &v6(&args[8]))
                .map_err(|e| model_err(pos, e))?;
            Ok(M::from_model(&nu_dot))
        }
        "Fm" => {
            want(name, args, 2, pos)?;
            want_shape(name, &args[0], Shape(3, 1), pos)?;
            want_shape(name, &args[1], Shape(3, 1), pos)?;
            let z: T<M> = nalgebra::convert(0.0);
            let eps = Epsilon::new(v3(&args[0]), z);
            let acc = Epsilon::new(v3(&args[1]), z);
            Ok(M::from_model(&hauv_model::corrected::neglected_dynamics(
                params(),
                &eps,
                &acc,
            )))
        }
        _ => Err(VerifyError::Unknown {
            pos: pos.clone(),
            what: "function",
            name: name.to_string(),
        }),
    }
}

/// `tau_law(form, comp, eta, nu, eps_p, eps_b, epsd_p, epsd_b, zeta, etad, etad_dot,
/// etad_ddot, Beta, K1, K2, kappa)`: hauv-control's law on the path's scalar.
fn tau_law<M: Mat>(args: &[M], pos: &Pos) -> R<M> {
    let name = "tau_law";
    want(name, args, 16, pos)?;
    let flag = |i: usize, what: &str| -> R<bool> {
        match args[i].get(0).as_f64() {
            Some(x) if args[i].is_scalar() && (x == 0.0 || x == 1.0) => Ok(x == 1.0),
            _ => Err(VerifyError::invalid(
                pos,
                format!("`tau_law`: argument {} ({what}) must be 0 or 1", i + 1),
            )),
        }
    };
    let form = if flag(0, "form: 0 printed, 1 corrected")? {
        ModelForm::Corrected
    } else {
        ModelForm::AsPrinted
    };
    let comp = flag(1, "comp: 1 adds −½Ṁz₂")?;
    for (i, s) in [(2, 6), (3, 6), (8, 6), (9, 6), (10, 6), (11, 6)] {
        want_shape(name, &args[i], Shape(s, 1), pos)?;
    }
    want_shape(name, &args[12], Shape(6, 3), pos)?;
    let gains = |i: usize| -> R<[f64; 6]> {
        want_shape(name, &args[i], Shape(6, 6), pos)?;
        let g: Vec<f64> = (0..6)
            .map(|k| {
                args[i].at(k, k).as_f64().ok_or_else(|| {
                    crate::exact::not_rational_error(
                        pos,
                        "tau_law with sampled gains (the controller's settings are f64)",
                    )
                })
            })
            .collect::<R<_>>()?;
        Ok(std::array::from_fn(|k| g[k]))
    };
    let mut settings = hauv_control::ControllerSettings {
        k1: gains(13)?,
        k2: gains(14)?,
        kappa: gains(15)?,
        form,
        mdot_compensation: comp,
        ..Default::default()
    };
    settings.fuzzy.gamma = [1.0; 6];
    settings
        .validate()
        .map_err(|e| VerifyError::invalid(pos, format!("`tau_law`: {e}")))?;
    let ctrl = hauv_control::Controller::new(settings, params().clone());
    let law = ctrl
        .law(&hauv_control::LawInput {
            eta_d: v6(&args[9]),
            eta_d_dot: v6(&args[10]),
            eta_d_ddot: v6(&args[11]),
            eta: v6(&args[2]),
            nu: v6(&args[3]),
            eps: eps_of(args, 4, pos, name)?,
            eps_dot: eps_of(args, 6, pos, name)?,
            integral: v6(&args[8]),
            beta: &args[12].lowered(),
        })
        .map_err(|e| model_err(pos, e))?;
    Ok(M::from_model(&law.tau))
}
