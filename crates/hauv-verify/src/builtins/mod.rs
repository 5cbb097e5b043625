//! Builtin functions: linear algebra, elementary functions, frames, and the vehicle model of
//! `hauv-model` with the built-in Fòlaga parameters (evaluated on jets, so `ddt` of a model
//! term is its exact time derivative). Every builtin is written once for both paths
//! ([`Mat`]): on floats, and in exact mode, where the model's own generic code runs on
//! $\mathrm{GF}(p)$ series and anything not rational is reported as such.

use crate::error::{Pos, VerifyError};
use crate::limits::MAX_DIM;
use crate::matrix::{Entry, Mat};
use crate::value::Shape;
use nalgebra::{ComplexField, DMatrix};

mod model;

pub use model::{parameter, params, plant, plant_params};

type R<T> = Result<T, VerifyError>;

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
    (
        "maxentry(x), minentry(x)",
        "largest / smallest entry (the first of equal ones)",
    ),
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
///
/// # Example
/// ```
/// use hauv_verify::builtins::is_builtin;
/// assert!(is_builtin("S") && is_builtin("ddt") && !is_builtin("Sp"));
/// ```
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

fn want<M>(name: &str, args: &[M], n: usize, pos: &Pos) -> R<()> {
    if args.len() != n {
        return Err(VerifyError::invalid(
            pos,
            format!("`{name}` takes {n} argument(s), given {}", args.len()),
        ));
    }
    Ok(())
}

fn want_shape<M: Mat>(name: &str, v: &M, s: Shape, pos: &Pos) -> R<()> {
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

fn square<M: Mat>(name: &str, v: &M, pos: &Pos) -> R<usize> {
    if v.rows() != v.cols() {
        return Err(VerifyError::shape(
            pos,
            &format!("argument of `{name}` (needs a square matrix)"),
            Shape(v.rows(), v.rows()),
            v.shape(),
        ));
    }
    Ok(v.rows())
}

type T<M> = <<M as Mat>::E as Entry>::T;

fn entrywise<M: Mat>(v: &M, f: impl Fn(T<M>) -> T<M>, df: impl Fn(T<M>) -> T<M>) -> M {
    v.map(|x| x.apply(&f, &df))
}

/// A number argument (index, dimension, exponent, flag): exact mode has one only for
/// constants.
fn number<M: Mat>(name: &str, v: &M, what: &str, pos: &Pos) -> R<f64> {
    if !v.is_scalar() {
        return Err(VerifyError::shape(
            pos,
            &format!("{what} of `{name}`"),
            Shape(1, 1),
            v.shape(),
        ));
    }
    v.get(0).as_f64().ok_or_else(|| {
        VerifyError::invalid(
            pos,
            format!("`{name}`: the {what} must be a number, not a sampled value"),
        )
    })
}

/// The float value of a float-only builtin's argument; exact mode reports the builtin as not
/// rational.
fn float_only<'v, M: Mat>(name: &str, v: &'v M, pos: &Pos) -> R<&'v crate::value::Value> {
    v.as_float()
        .ok_or_else(|| crate::exact::not_rational_error(pos, name))
}

/// A matrix dimension argument: a whole number from 1 to [`MAX_DIM`].
fn dim<M: Mat>(name: &str, v: &M, pos: &Pos) -> R<usize> {
    let x = number(name, v, "dimension", pos)?;
    if x.fract() != 0.0 || !(1.0..=MAX_DIM as f64).contains(&x) {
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
///
/// # Example
/// ```
/// let pos = hauv_verify::Pos { file: "doc".into(), line: 1, col: 1 };
/// use hauv_verify::{builtins::call, value::{Jet, Value}};
/// let x = Value::from_jets(3, 1, [1.0, 2.0, 3.0].map(Jet::from_re).to_vec());
/// let s: Value = call("S", &[x], &pos).unwrap();
/// assert_eq!((s.rows, s.cols, s.re()[1]), (3, 3, -3.0)); // S(x)₁₂ = −x₃
/// ```
pub fn call<M: Mat>(name: &str, args: &[M], pos: &Pos) -> R<M> {
    fn first<'v, M>(name: &str, args: &'v [M], pos: &Pos) -> R<&'v M> {
        want(name, args, 1, pos)?;
        Ok(&args[0])
    }
    match name {
        "S" => {
            let x = first(name, args, pos)?;
            want_shape(name, x, Shape(3, 1), pos)?;
            let (a, b, c) = (x.get(0), x.get(1), x.get(2));
            let z = M::E::constant(0.0);
            let e = [z, c.neg(), b, c, z, a.neg(), b.neg(), a, z];
            Ok(M::from_fn(3, 3, |i| e[i]))
        }
        "cross" => {
            want(name, args, 2, pos)?;
            crate::eval::binary(crate::ast::Op::Cross, &args[0], &args[1], pos)
        }
        "dot" => {
            want(name, args, 2, pos)?;
            if args[0].shape() != args[1].shape() || args[0].cols() != 1 {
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
            let n = x.rows() * x.cols();
            let sq = (1..n).fold(x.get(0).mul(x.get(0)), |s, i| s.add(x.get(i).mul(x.get(i))));
            Ok(M::from_fn(1, 1, |_| sq.sqrt_norm()))
        }
        "abs" => Ok(first(name, args, pos)?.map(Entry::abs)),
        "exp" => Ok(entrywise(first(name, args, pos)?, |x| x.exp(), |x| x.exp())),
        "sqrt" => Ok(entrywise(
            first(name, args, pos)?,
            |x| x.sqrt(),
            |x| x.sqrt().recip() * nalgebra::convert::<f64, T<M>>(0.5),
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
            let n = number(name, &args[1], "exponent", pos)?;
            Ok(args[0].map(|x| x.powf(n)))
        }
        "inv" => {
            let a = first(name, args, pos)?;
            square(name, a, pos)?;
            a.inverse(pos)
        }
        "I" => {
            let n = dim(name, first(name, args, pos)?, pos)?;
            Ok(M::identity(n))
        }
        "zeros" => {
            want(name, args, 2, pos)?;
            Ok(M::zeros(
                dim(name, &args[0], pos)?,
                dim(name, &args[1], pos)?,
            ))
        }
        "diag" => {
            let x = first(name, args, pos)?;
            if x.cols() != 1 {
                return Err(VerifyError::shape(
                    pos,
                    "diag (needs a vector)",
                    Shape(x.rows(), 1),
                    x.shape(),
                ));
            }
            let n = x.rows();
            let z = M::E::constant(0.0);
            Ok(M::from_fn(n, n, |i| {
                if i % (n + 1) == 0 { x.get(i / n) } else { z }
            }))
        }
        "blkdiag" => {
            want(name, args, 2, pos)?;
            let (a, b) = (&args[0], &args[1]);
            let (r, c) = (a.rows() + b.rows(), a.cols() + b.cols());
            check_dims(r, c, pos)?;
            let z = M::E::constant(0.0);
            Ok(M::from_fn(r, c, |i| {
                let (i, j) = (i / c, i % c);
                if i < a.rows() && j < a.cols() {
                    a.at(i, j)
                } else if i >= a.rows() && j >= a.cols() {
                    b.at(i - a.rows(), j - a.cols())
                } else {
                    z
                }
            }))
        }
        "trace" => {
            let a = first(name, args, pos)?;
            let n = square(name, a, pos)?;
            let s = (1..n).fold(a.at(0, 0), |s, i| s.add(a.at(i, i)));
            Ok(M::from_fn(1, 1, |_| s))
        }
        "sumall" => {
            let a = first(name, args, pos)?;
            let s = (1..a.rows() * a.cols()).fold(a.get(0), |s, i| s.add(a.get(i)));
            Ok(M::from_fn(1, 1, |_| s))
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
            Ok(args[0].zip(&args[1], Entry::mul))
        }
        "row" | "col" => {
            want(name, args, 2, pos)?;
            let a = &args[0];
            let k = number(name, &args[1], "index", pos)? as usize;
            let lim = if name == "row" { a.rows() } else { a.cols() };
            if k < 1 || k > lim {
                return Err(VerifyError::invalid(
                    pos,
                    format!("{name} {k} of a {}", a.shape()),
                ));
            }
            Ok(if name == "row" {
                M::from_fn(a.cols(), 1, |c| a.at(k - 1, c))
            } else {
                M::from_fn(a.rows(), 1, |r| a.at(r, k - 1))
            })
        }
        "min_eig" | "max_eig" => {
            let a = float_only(name, first(name, args, pos)?, pos)?;
            let n = square(name, a, pos)?;
            let m = DMatrix::from_row_slice(n, n, &a.re());
            let e = m.symmetric_eigenvalues();
            let x = if name == "min_eig" { e.min() } else { e.max() };
            let scale = a.mag.iter().map(|j| j.re).fold(0.0, f64::max);
            // value only: the eigenvalue's derivatives are not propagated (NaN guards against ddt)
            let nan = crate::value::Jet::new(x, f64::NAN, f64::NAN, f64::NAN);
            let v = crate::value::Value::scalar_jet(nan, crate::value::Jet::from_re(scale));
            M::from_float(v).ok_or_else(|| crate::exact::not_rational_error(pos, name))
        }
        "maxentry" | "minentry" => {
            let a = float_only(name, first(name, args, pos)?, pos)?;
            let better = |x: f64, y: f64| if name == "maxentry" { x > y } else { x < y };
            let k = (0..a.v.len()).fold(0, |k, i| if better(a.v[i].re, a.v[k].re) { i } else { k });
            Ok(M::from_fn(1, 1, |_| args[0].get(k)))
        }
        _ => model::call(name, args, pos),
    }
}
