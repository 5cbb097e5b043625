//! Builtin functions: linear algebra, elementary functions, frames, and the vehicle model of
//! `hauv-model` with the built-in Fòlaga parameters (evaluated on jets, so `ddt` of a model
//! term is its exact time derivative).

use crate::error::{Pos, VerifyError};
use crate::limits::MAX_DIM;
use crate::value::{Jet, Shape, Value, apply, jabs};
use hauv_model::{Epsilon, ModelForm, VehicleParams};
use nalgebra::{DMatrix, Matrix3, Matrix6, SMatrix, Vector3, Vector6};
use num_dual::DualNum;
use std::sync::OnceLock;

type R<T> = Result<T, VerifyError>;

/// The parameter set model builtins use.
pub fn params() -> &'static VehicleParams {
    static P: OnceLock<VehicleParams> = OnceLock::new();
    P.get_or_init(VehicleParams::folaga)
}

/// The parameters of the *plant* that `nudot_plant` simulates: the Fòlaga, deliberately unlike
/// the controller's model (which is [`params`]): hull 0.2 kg lighter, COG 5 mm aft and 3 mm low,
/// inertia +8 %, added mass +15 %, linear damping +30 %, quadratic damping −20 %.
pub fn plant_params() -> &'static VehicleParams {
    static P: OnceLock<VehicleParams> = OnceLock::new();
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

/// Every builtin with its signature, for error messages and documentation.
pub const BUILTINS: &[(&str, &str)] = &[
    ("S(x)", "cross-product matrix of a 3-vector, S(x)y = x∧y"),
    ("cross(a, b)", "a ∧ b"),
    ("dot(a, b)", "aᵀb"),
    (
        "norm(x)",
        "Euclidean norm of a vector (Frobenius for a matrix)",
    ),
    ("abs(x)", "entrywise absolute value"),
    (
        "exp(x), sqrt(x), sin(x), cos(x), tan(x), ln(x)",
        "entrywise",
    ),
    ("pow(x, n)", "entrywise power with a constant exponent"),
    ("inv(A)", "matrix inverse"),
    ("I(n), zeros(r, c)", "identity, zero matrix"),
    ("diag(v)", "diagonal matrix from a vector"),
    ("blkdiag(A, B)", "block-diagonal matrix"),
    ("trace(A), sumall(A)", "trace, sum of all entries"),
    ("emul(A, B)", "entrywise product"),
    (
        "row(A, i), col(A, j)",
        "i-th row (as a column vector), j-th column",
    ),
    (
        "min_eig(A), max_eig(A)",
        "extreme eigenvalues of a symmetric matrix (value only: no ddt)",
    ),
    ("maxentry(x), minentry(x)", "largest / smallest entry"),
    (
        "Rzyx(Theta)",
        "rotation body→NED from ZYX Euler angles (3-vector)",
    ),
    ("Tinv(Theta)", "T_Θ⁻¹, with ω = T_Θ⁻¹ Θ̇"),
    ("J(eta), Jinv(eta)", "Eq. 7 kinematics of a 6-vector η"),
    (
        "MRB(eps_p, eps_b), MRB_printed(eps_p, eps_b)",
        "rigid-body mass matrix, corrected / as printed",
    ),
    (
        "CRB(nu, eps_p, eps_b), CRB_printed(…)",
        "rigid-body Coriolis matrix",
    ),
    ("Tact(nu, eps_p, eps_b), Tact_printed(…)", "T(ν, ε), 6×4"),
    (
        "MA(), CA(nu), Dmat(nu)",
        "added mass, its Coriolis, damping",
    ),
    ("grest(eta, eps_p, eps_b)", "restoring forces g(η, ε)"),
    (
        "momentum(nu, eps_p, eps_b, eps_p_dot, eps_b_dot)",
        "(l, h_o) of hull + battery + water",
    ),
    (
        "Fm(eps_p, eps_p_ddot)",
        "neglected dynamics, corrected form",
    ),
    (
        "tau_law(form, comp, eta, nu, eps_p, eps_b, epsd_p, epsd_b, zeta, etad, etad_dot, etad_ddot, Beta, K1, K2, kappa)",
        "τ of hauv-control's law (the code the simulator runs): form 0 = printed model, 1 = corrected; comp 1 adds −½Ṁz₂; diagonal gains, β 6×3, the controller's rules",
    ),
    (
        "fuzzy_Q(s)",
        "hauv-control's normalised firing strengths Q(s) of its 3 rules (ξ = −0.2, 0, 0.2; σ = 0.2)",
    ),
    (
        "nudot_plant(eta, nu, eps_p, eps_b, epsd_p, epsd_b, epsdd_p, epsdd_b, tau)",
        "ν̇ of hauv-model's complete plant (corrected, F_m on, current 0.15/−0.1/0.05 m/s NED) with parameters deliberately unlike the controller's (see `plant_params`)",
    ),
    (
        "par(name)",
        "a Fòlaga parameter: m_s, m_p, r_b, Lambda, I_s, eps_b_max, …",
    ),
];

/// Is `name` a builtin function (the names before `(` in [`BUILTINS`], plus `ddt`, `par`, `sum`)?
pub fn is_builtin(name: &str) -> bool {
    ["ddt", "par", "sum"].contains(&name)
        || BUILTINS.iter().any(|(sig, _)| {
            sig.split('(').rev().skip(1).any(|head| {
                head.rsplit(|c: char| !(c.is_alphanumeric() || c == '_'))
                    .next()
                    == Some(name)
            })
        })
}

fn want(name: &str, args: &[Value], n: usize, pos: &Pos) -> R<()> {
    if args.len() != n {
        return Err(VerifyError::invalid(
            pos,
            format!("`{name}` takes {n} argument(s), given {}", args.len()),
        ));
    }
    Ok(())
}

fn want_shape(name: &str, v: &Value, s: Shape, pos: &Pos) -> R<()> {
    if v.shape() != s {
        return Err(VerifyError::shape(
            pos,
            &format!("argument of `{name}`"),
            s,
            v.shape(),
        ));
    }
    Ok(())
}

fn square(name: &str, v: &Value, pos: &Pos) -> R<usize> {
    if v.rows != v.cols {
        return Err(VerifyError::shape(
            pos,
            &format!("argument of `{name}` (needs a square matrix)"),
            Shape(v.rows, v.rows),
            v.shape(),
        ));
    }
    Ok(v.rows)
}

fn entrywise(v: &Value, f: impl Fn(Jet) -> Jet, df: impl Fn(Jet) -> Jet) -> Value {
    v.map(|x, m| apply(x, m, &f, &df))
}

fn v3(v: &Value) -> Vector3<Jet> {
    Vector3::new(v.v[0], v.v[1], v.v[2])
}
fn v6(v: &Value) -> Vector6<Jet> {
    Vector6::from_fn(|i, _| v.v[i])
}
fn from_mat<const RR: usize, const C: usize>(m: &SMatrix<Jet, RR, C>) -> Value {
    Value::from_jets(
        RR,
        C,
        (0..RR)
            .flat_map(|r| (0..C).map(move |c| m[(r, c)]))
            .collect(),
    )
}
fn eps_of(args: &[Value], i: usize, pos: &Pos, name: &str) -> R<Epsilon<Jet>> {
    want_shape(name, &args[i], Shape(3, 1), pos)?;
    want_shape(name, &args[i + 1], Shape(1, 1), pos)?;
    Ok(Epsilon::new(v3(&args[i]), args[i + 1].v[0]))
}
fn model_err(pos: &Pos, e: hauv_model::ModelError) -> VerifyError {
    VerifyError::invalid(pos, format!("model: {e}"))
}
fn to_dmatrix(v: &Value) -> DMatrix<Jet> {
    DMatrix::from_row_slice(v.rows, v.cols, &v.v)
}
fn from_dmatrix(m: &DMatrix<Jet>) -> Value {
    Value::from_jets(
        m.nrows(),
        m.ncols(),
        (0..m.nrows())
            .flat_map(|r| (0..m.ncols()).map(move |c| m[(r, c)]))
            .collect(),
    )
}

/// A Fòlaga parameter as a constant value.
pub fn parameter(name: &str, pos: &Pos) -> R<Value> {
    let p = params();
    let s = |x: f64| Value::scalar(x);
    let v = |x: [f64; 3]| Value::from_jets(3, 1, x.iter().map(|a| Jet::from_re(*a)).collect());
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
        "I_s" => Value::from_jets(
            3,
            3,
            p.i_s.iter().flatten().map(|a| Jet::from_re(*a)).collect(),
        ),
        _ => {
            return Err(VerifyError::Unknown {
                pos: pos.clone(),
                what: "parameter",
                name: name.into(),
            });
        }
    })
}

/// A matrix dimension argument: a whole number from 1 to [`MAX_DIM`].
fn dim(name: &str, v: &Value, pos: &Pos) -> R<usize> {
    let x = v.v[0].re;
    if !v.is_scalar() || x.fract() != 0.0 || !(1.0..=MAX_DIM as f64).contains(&x) {
        return Err(VerifyError::invalid(
            pos,
            format!("{name}: a dimension must be a whole number from 1 to {MAX_DIM}, found {x}"),
        ));
    }
    Ok(x as usize)
}

/// Rejects a result larger than [`MAX_DIM`] in either direction.
pub(crate) fn check_dims(rows: usize, cols: usize, pos: &Pos) -> R<()> {
    if rows > MAX_DIM || cols > MAX_DIM {
        return Err(VerifyError::invalid(
            pos,
            format!("a {rows} × {cols} matrix exceeds the limit of {MAX_DIM} × {MAX_DIM}"),
        ));
    }
    Ok(())
}

/// Calls builtin `name`.
pub fn call(name: &str, args: &[Value], pos: &Pos) -> R<Value> {
    fn first<'v>(name: &str, args: &'v [Value], pos: &Pos) -> R<&'v Value> {
        want(name, args, 1, pos)?;
        Ok(&args[0])
    }
    let nan = Jet::new(0.0, f64::NAN, f64::NAN, f64::NAN);
    match name {
        "S" => {
            let x = first(name, args, pos)?;
            want_shape(name, x, Shape(3, 1), pos)?;
            let (a, b, c) = (x.v[0], x.v[1], x.v[2]);
            let (ma, mb, mc) = (x.mag[0], x.mag[1], x.mag[2]);
            let zero = Jet::from_re(0.0);
            Ok(Value {
                rows: 3,
                cols: 3,
                v: vec![zero, -c, b, c, zero, -a, -b, a, zero],
                mag: vec![zero, mc, mb, mc, zero, ma, mb, ma, zero],
            })
        }
        "cross" => {
            want(name, args, 2, pos)?;
            crate::eval::binary(crate::ast::Op::Cross, &args[0], &args[1], pos)
        }
        "dot" => {
            want(name, args, 2, pos)?;
            if args[0].shape() != args[1].shape() || args[0].cols != 1 {
                return Err(VerifyError::shape(
                    pos,
                    "dot (two vectors of one length)",
                    args[0].shape(),
                    args[1].shape(),
                ));
            }
            Ok(args[0].transpose().matmul(&args[1]))
        }
        "norm" => {
            let x = first(name, args, pos)?;
            let sq = x.v.iter().fold(Jet::from_re(0.0), |s, a| s + *a * *a);
            let msq = x.mag.iter().fold(Jet::from_re(0.0), |s, a| s + *a * *a);
            let n = sq.sqrt();
            Ok(Value::scalar_jet(n, msq.sqrt()))
        }
        "abs" => Ok(first(name, args, pos)?.map(|x, m| (if x.re < 0.0 { -x } else { x }, m))),
        "exp" => Ok(entrywise(first(name, args, pos)?, |x| x.exp(), |x| x.exp())),
        "sqrt" => Ok(entrywise(
            first(name, args, pos)?,
            |x| x.sqrt(),
            |x| x.sqrt().recip() * 0.5,
        )),
        "sin" => Ok(entrywise(first(name, args, pos)?, |x| x.sin(), |x| x.cos())),
        "cos" => Ok(entrywise(first(name, args, pos)?, |x| x.cos(), |x| x.sin())),
        "tan" => Ok(entrywise(
            first(name, args, pos)?,
            |x| x.tan(),
            |x| x.cos().powi(2).recip(),
        )),
        "ln" => Ok(entrywise(
            first(name, args, pos)?,
            |x| x.ln(),
            |x| x.recip(),
        )),
        "pow" => {
            want(name, args, 2, pos)?;
            let n = args[1].v[0].re;
            if !args[1].is_scalar() {
                return Err(VerifyError::shape(
                    pos,
                    "pow exponent",
                    Shape(1, 1),
                    args[1].shape(),
                ));
            }
            Ok(entrywise(&args[0], |x| x.powf(n), |x| x.powf(n - 1.0) * n))
        }
        "inv" => {
            let a = first(name, args, pos)?;
            square(name, a, pos)?;
            let inv = to_dmatrix(a)
                .try_inverse()
                .ok_or_else(|| VerifyError::invalid(pos, "inv of a singular matrix"))?;
            let mut out = from_dmatrix(&inv);
            let abs_inv = out.map(|x, _| (jabs(x), jabs(x)));
            let ma = Value {
                rows: a.rows,
                cols: a.cols,
                v: a.mag.clone(),
                mag: a.mag.clone(),
            };
            out.mag = abs_inv
                .matmul(&ma)
                .matmul(&abs_inv)
                .v
                .iter()
                .zip(&out.mag)
                .map(|(p, s)| *p + *s)
                .collect();
            Ok(out)
        }
        "I" => {
            let n = dim(name, first(name, args, pos)?, pos)?;
            Ok(Value::identity(n))
        }
        "zeros" => {
            want(name, args, 2, pos)?;
            Ok(Value::zeros(
                dim(name, &args[0], pos)?,
                dim(name, &args[1], pos)?,
            ))
        }
        "diag" => {
            let x = first(name, args, pos)?;
            if x.cols != 1 {
                return Err(VerifyError::shape(
                    pos,
                    "diag (needs a vector)",
                    Shape(x.rows, 1),
                    x.shape(),
                ));
            }
            let n = x.rows;
            let mut out = Value::zeros(n, n);
            for i in 0..n {
                out.v[i * n + i] = x.v[i];
                out.mag[i * n + i] = x.mag[i];
            }
            Ok(out)
        }
        "blkdiag" => {
            want(name, args, 2, pos)?;
            let (a, b) = (&args[0], &args[1]);
            let (r, c) = (a.rows + b.rows, a.cols + b.cols);
            check_dims(r, c, pos)?;
            let mut out = Value::zeros(r, c);
            for (blk, r0, c0) in [(a, 0, 0), (b, a.rows, a.cols)] {
                for i in 0..blk.rows {
                    for j in 0..blk.cols {
                        out.v[(r0 + i) * c + c0 + j] = blk.v[i * blk.cols + j];
                        out.mag[(r0 + i) * c + c0 + j] = blk.mag[i * blk.cols + j];
                    }
                }
            }
            Ok(out)
        }
        "trace" => {
            let a = first(name, args, pos)?;
            let n = square(name, a, pos)?;
            let (s, m) = (0..n).fold((Jet::from_re(0.0), Jet::from_re(0.0)), |(s, m), i| {
                (s + a.v[i * n + i], m + a.mag[i * n + i])
            });
            Ok(Value::scalar_jet(s, m))
        }
        "sumall" => {
            let a = first(name, args, pos)?;
            let s = a.v.iter().fold(Jet::from_re(0.0), |s, x| s + *x);
            let m = a.mag.iter().fold(Jet::from_re(0.0), |s, x| s + *x);
            Ok(Value::scalar_jet(s, m))
        }
        "emul" => {
            want(name, args, 2, pos)?;
            if args[0].shape() != args[1].shape() {
                return Err(VerifyError::shape(
                    pos,
                    "emul",
                    args[0].shape(),
                    args[1].shape(),
                ));
            }
            Ok(args[0].zip(&args[1], |a, ma, b, mb| (a * b, ma * mb)))
        }
        "row" | "col" => {
            want(name, args, 2, pos)?;
            let a = &args[0];
            let k = args[1].v[0].re as usize;
            let lim = if name == "row" { a.rows } else { a.cols };
            if k < 1 || k > lim {
                return Err(VerifyError::invalid(
                    pos,
                    format!("{name} {k} of a {}", a.shape()),
                ));
            }
            let idx: Vec<usize> = if name == "row" {
                (0..a.cols).map(|c| (k - 1) * a.cols + c).collect()
            } else {
                (0..a.rows).map(|r| r * a.cols + k - 1).collect()
            };
            Ok(Value {
                rows: idx.len(),
                cols: 1,
                v: idx.iter().map(|i| a.v[*i]).collect(),
                mag: idx.iter().map(|i| a.mag[*i]).collect(),
            })
        }
        "min_eig" | "max_eig" => {
            let a = first(name, args, pos)?;
            let n = square(name, a, pos)?;
            let m = DMatrix::from_row_slice(n, n, &a.re());
            let e = m.symmetric_eigenvalues();
            let x = if name == "min_eig" { e.min() } else { e.max() };
            let scale = a.mag.iter().map(|j| j.re).fold(0.0, f64::max);
            // value only: the eigenvalue's derivatives are not propagated (NaN guards against ddt)
            Ok(Value::scalar_jet(nan + x, Jet::from_re(scale)))
        }
        "maxentry" | "minentry" => {
            let a = first(name, args, pos)?;
            let better = |x: f64, y: f64| if name == "maxentry" { x > y } else { x < y };
            let k = (0..a.v.len()).fold(0, |k, i| if better(a.v[i].re, a.v[k].re) { i } else { k });
            Ok(Value::scalar_jet(a.v[k], a.mag[k]))
        }
        "Rzyx" | "Tinv" => {
            let th = first(name, args, pos)?;
            want_shape(name, th, Shape(3, 1), pos)?;
            let z = Jet::from_re(0.0);
            let eta = Vector6::new(z, z, z, th.v[0], th.v[1], th.v[2]);
            if name == "Rzyx" {
                Ok(from_mat(&hauv_model::rotation_body_to_ned(&eta)))
            } else {
                let j = hauv_model::jacobian_inverse(&eta).map_err(|e| model_err(pos, e))?;
                let t: Matrix3<Jet> = j.fixed_view::<3, 3>(3, 3).into_owned();
                Ok(from_mat(&t))
            }
        }
        "J" | "Jinv" => {
            let eta = first(name, args, pos)?;
            want_shape(name, eta, Shape(6, 1), pos)?;
            let e = v6(eta);
            let m: Matrix6<Jet> = if name == "J" {
                hauv_model::jacobian(&e)
            } else {
                hauv_model::jacobian_inverse(&e)
            }
            .map_err(|er| model_err(pos, er))?;
            Ok(from_mat(&m))
        }
        "MRB" | "MRB_printed" => {
            want(name, args, 2, pos)?;
            let eps = eps_of(args, 0, pos, name)?;
            let form = if name == "MRB" {
                ModelForm::Corrected
            } else {
                ModelForm::AsPrinted
            };
            Ok(from_mat(
                &hauv_model::rigid_body(params(), form, &Vector6::zeros(), &eps).m_rb,
            ))
        }
        "CRB" | "CRB_printed" | "Tact" | "Tact_printed" => {
            want(name, args, 3, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let eps = eps_of(args, 1, pos, name)?;
            let form = if name.ends_with("_printed") {
                ModelForm::AsPrinted
            } else {
                ModelForm::Corrected
            };
            let rb = hauv_model::rigid_body(params(), form, &v6(&args[0]), &eps);
            Ok(if name.starts_with('C') {
                from_mat(&rb.c_rb)
            } else {
                from_mat(&rb.t)
            })
        }
        "MA" => {
            want(name, args, 0, pos)?;
            Ok(from_mat(&params().m_a_matrix().map(Jet::from_re)))
        }
        "CA" | "Dmat" => {
            let nu = first(name, args, pos)?;
            want_shape(name, nu, Shape(6, 1), pos)?;
            let n = v6(nu);
            Ok(if name == "CA" {
                from_mat(&hauv_model::coriolis_added_mass(
                    &params().m_a_matrix().map(Jet::from_re),
                    &n,
                ))
            } else {
                from_mat(&hauv_model::damping(params(), &n))
            })
        }
        "grest" => {
            want(name, args, 3, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            let eps = eps_of(args, 1, pos, name)?;
            Ok(from_mat(&hauv_model::restoring_forces(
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
            let (l, h) = hauv_model::rigid_body::corrected::momentum(
                params(),
                &v6(&args[0]),
                &eps,
                &eps_dot,
            );
            Ok(from_mat(&Vector6::new(l.x, l.y, l.z, h.x, h.y, h.z)))
        }
        "tau_law" => {
            want(name, args, 16, pos)?;
            let flag = |i: usize, what: &str| -> R<bool> {
                match args[i].v.first().map(|j| j.re) {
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
                Ok(std::array::from_fn(|k| args[i].at(k, k).re))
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
                    beta: &args[12].v,
                })
                .map_err(|e| model_err(pos, e))?;
            Ok(from_mat(&law.tau))
        }
        "fuzzy_Q" => {
            let s = first(name, args, pos)?;
            want_shape(name, s, Shape(1, 1), pos)?;
            let rules = hauv_control::FuzzySettings::default();
            let mut q = vec![Jet::from_re(0.0); rules.rules()];
            rules.q(s.v[0], &mut q);
            Ok(Value::from_jets(q.len(), 1, q))
        }
        "nudot_plant" => {
            want(name, args, 9, pos)?;
            want_shape(name, &args[0], Shape(6, 1), pos)?;
            want_shape(name, &args[1], Shape(6, 1), pos)?;
            want_shape(name, &args[8], Shape(6, 1), pos)?;
            let (nu_dot, _) = plant()
                .acceleration(
                    &v6(&args[0]),
                    &v6(&args[1]),
                    &eps_of(args, 2, pos, name)?,
                    &eps_of(args, 4, pos, name)?,
                    &eps_of(args, 6, pos, name)?,
                    &v6(&args[8]),
                )
                .map_err(|e| model_err(pos, e))?;
            Ok(from_mat(&nu_dot))
        }
        "Fm" => {
            want(name, args, 2, pos)?;
            want_shape(name, &args[0], Shape(3, 1), pos)?;
            want_shape(name, &args[1], Shape(3, 1), pos)?;
            let z = Jet::from_re(0.0);
            let eps = Epsilon::new(v3(&args[0]), z);
            let acc = Epsilon::new(v3(&args[1]), z);
            Ok(from_mat(
                &hauv_model::rigid_body::corrected::neglected_dynamics(params(), &eps, &acc),
            ))
        }
        _ => Err(VerifyError::Unknown {
            pos: pos.clone(),
            what: "function",
            name: name.to_string(),
        }),
    }
}
