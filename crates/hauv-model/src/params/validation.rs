//! The validation rules of [`VehicleParams::validated`].

use super::{FIELD_NAMES, VehicleParams};
use crate::error::{FieldError, ParamError};
use crate::input::fmt_num;
use crate::kinematics::skew;
use nalgebra::{Matrix3, Vector3};

struct Check<'a> {
    source: &'a str,
}

impl Check<'_> {
    fn fail(&self, field: impl Into<String>, reason: impl Into<String>) -> ParamError {
        ParamError::Invalid {
            source_name: self.source.to_string(),
            field: field.into(),
            reason: reason.into(),
        }
    }
    fn finite(&self, field: &str, xs: &[f64]) -> Result<(), ParamError> {
        for (i, &x) in xs.iter().enumerate() {
            FieldError::check(x.is_finite(), entry(field, xs, i), "a finite number", x)
                .map_err(|e| ParamError::invalid(self.source, e))?;
        }
        Ok(())
    }
    fn positive(&self, field: &str, xs: &[f64]) -> Result<(), ParamError> {
        self.sign(field, xs, true)
    }
    fn non_negative(&self, field: &str, xs: &[f64]) -> Result<(), ParamError> {
        self.sign(field, xs, false)
    }
    fn sign(&self, field: &str, xs: &[f64], strict: bool) -> Result<(), ParamError> {
        self.finite(field, xs)?;
        let what = if strict {
            "a number > 0"
        } else {
            "a number >= 0"
        };
        for (i, &x) in xs.iter().enumerate() {
            let ok = if strict { x > 0.0 } else { x >= 0.0 };
            FieldError::check(ok, entry(field, xs, i), what, x)
                .map_err(|e| ParamError::invalid(self.source, e))?;
        }
        Ok(())
    }
}

/// The name of entry `i` of `field`: the field itself when it holds one number.
fn entry(field: &str, xs: &[f64], i: usize) -> String {
    if xs.len() == 1 {
        field.to_string()
    } else {
        format!("{field}[{i}]")
    }
}

fn flat3(m: &[[f64; 3]; 3]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}
fn flat6(m: &[[f64; 6]; 6]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Longest hull accepted \[m\]: 200 m, beyond the largest submarine.
pub const MAX_HULL_LENGTH: f64 = 200.0;
/// Largest jet thrust accepted, either way \[N\]: 10⁴ N, a tonne-force.
pub const MAX_JET_THRUST: f64 = 1e4;

pub(super) fn validate(p: &VehicleParams, source: &str) -> Result<(), ParamError> {
    let ck = Check { source };
    for (name, v) in [
        ("rho", p.rho),
        ("g", p.g),
        ("length", p.length),
        ("diameter", p.diameter),
        ("volume", p.volume),
        ("m_s", p.m_s),
        ("m_p", p.m_p),
        ("eps_p_travel", p.eps_p_travel),
        ("eps_b_max", p.eps_b_max),
        ("eps_b_rate_max", p.eps_b_rate_max),
        ("eps_p_rate_max", p.eps_p_rate_max),
        ("tau_servo_b", p.tau_servo_b),
        ("tau_servo_p", p.tau_servo_p),
    ] {
        ck.positive(name, &[v])?;
    }
    ck.finite("Lambda", &p.lambda)?;
    ck.finite("I_s", &flat3(&p.i_s))?;
    ck.finite("eps_p_mid", &p.eps_p_mid)?;
    ck.finite("r_b", &p.r_b)?;
    ck.finite("M_A", &flat6(&p.m_a))?;
    ck.positive("D_l", &p.d_l)?;
    ck.non_negative("D_q", &p.d_q)?;
    ck.non_negative("tau_max", &p.tau_max)?;

    if p.m_p >= p.m_s {
        return Err(ck.fail(
            "m_p",
            format!(
                "the battery ({} kg) must weigh less than the static mass m_s = {} kg, which includes it",
                p.m_p, p.m_s
            ),
        ));
    }
    if p.length > MAX_HULL_LENGTH {
        return Err(ck.fail(
            "length",
            format!(
                "expected at most {MAX_HULL_LENGTH} m (the largest submarines are under 200 m), found {}",
                fmt_num(p.length)
            ),
        ));
    }
    if p.diameter > p.length {
        return Err(ck.fail(
            "diameter",
            format!(
                "expected at most the length {} m (a torpedo-shaped hull), found {}",
                fmt_num(p.length),
                fmt_num(p.diameter)
            ),
        ));
    }
    let (half_l, radius) = (p.length / 2.0, p.diameter / 2.0);
    let (x_lo, x_hi) = p.eps_p_x_range();
    if x_lo < -half_l || x_hi > half_l {
        return Err(ck.fail(
            "eps_p_travel",
            format!(
                "battery travel x_p ∈ [{x_lo}, {x_hi}] m leaves the hull (|x| ≤ L/2 = {half_l} m)"
            ),
        ));
    }
    if p.eps_p_mid[1].hypot(p.eps_p_mid[2]) >= radius {
        return Err(ck.fail(
            "eps_p_mid",
            format!("battery lies outside the hull radius {radius} m"),
        ));
    }
    if p.r_b[0].abs() > half_l || p.r_b[1].hypot(p.r_b[2]) >= radius {
        return Err(ck.fail(
            "r_b",
            format!("ballast tank lies outside the hull (|x| ≤ {half_l} m, radius < {radius} m)"),
        ));
    }
    if p.eps_b_max / p.rho >= p.volume {
        return Err(ck.fail(
            "eps_b_max",
            format!(
                "a tank of {} kg of water ({:.4} m³) cannot fit in a hull displacing {} m³",
                p.eps_b_max,
                p.eps_b_max / p.rho,
                p.volume
            ),
        ));
    }

    let cylinder = std::f64::consts::PI * radius * radius * p.length;
    if p.volume > cylinder {
        return Err(ck.fail(
            "volume",
            format!(
                "{} m³ is more than the hull's bounding cylinder π(D/2)²L = {} m³ can displace",
                fmt_num(p.volume),
                fmt_num(cylinder)
            ),
        ));
    }
    let neutral = p.eps_b_neutral();
    if !(0.0..=p.eps_b_max).contains(&neutral) {
        return Err(ck.fail(
            "volume",
            format!(
                "no neutral trim is reachable: weight equals buoyancy at ε_b = ρ∇ − m_s = {} kg, outside the tank range [0, {}] kg (ρ∇ = {} kg against m_s = {} kg)",
                fmt_num(neutral),
                fmt_num(p.eps_b_max),
                fmt_num(p.rho * p.volume),
                fmt_num(p.m_s)
            ),
        ));
    }

    let i_s = p.i_s_matrix();
    let sym_tol = 1e-12 * i_s.abs().max().max(1.0); // rounding of a hand-typed symmetric matrix
    if (i_s - i_s.transpose()).abs().max() > sym_tol {
        return Err(ck.fail("I_s", "expected a symmetric matrix"));
    }
    let m_h = p.m_s - p.m_p;
    let s_l = skew(&Vector3::from(p.lambda));
    let centroidal: Matrix3<f64> = i_s + s_l * s_l / m_h;
    let lmin = centroidal.symmetric_eigenvalues().min();
    if lmin <= 0.0 {
        return Err(ck.fail(
            "I_s",
            format!(
                "the hull's inertia about its own centre of mass, I_s + S(Λ)²/(m_s − m_p), is not positive definite (smallest eigenvalue {lmin:.3e}); then M(ε) is not positive definite"
            ),
        ));
    }
    let m_a = p.m_a_matrix();
    if (m_a - m_a.transpose()).abs().max() > 1e-12 * m_a.abs().max().max(1.0) {
        return Err(ck.fail("M_A", "expected a symmetric matrix"));
    }
    let amin = m_a.symmetric_eigenvalues().min();
    // Eigenvalues of a symmetric matrix are computed to ~ eps·‖M_A‖; a zero entry (the roll
    // added mass of a spheroid) must not be rejected for rounding.
    if amin < -1e-12 * m_a.abs().max().max(1.0) {
        return Err(ck.fail(
            "M_A",
            format!(
                "expected a positive semidefinite matrix (smallest eigenvalue {amin:.3e}); then M(ε) may not be positive definite"
            ),
        ));
    }
    for (j, jet) in p.jets.iter().enumerate() {
        let f = |n: &str| format!("jets[{j}].{n}");
        ck.finite(&f("position"), &jet.position)?;
        ck.finite(&f("direction"), &jet.direction)?;
        ck.finite(&f("thrust_min"), &[jet.thrust_min])?;
        ck.finite(&f("thrust_max"), &[jet.thrust_max])?;
        ck.positive(&f("slew_rate"), &[jet.slew_rate])?;
        let n = Vector3::from(jet.direction).norm();
        if (n - 1.0).abs() > 1e-9 {
            return Err(ck.fail(
                f("direction"),
                format!("expected a unit vector, found one of length {}", fmt_num(n)),
            ));
        }
        for (name, v) in [
            ("thrust_min", jet.thrust_min),
            ("thrust_max", jet.thrust_max),
        ] {
            if v.abs() > MAX_JET_THRUST {
                return Err(ck.fail(
                    f(name),
                    format!(
                        "expected |thrust| ≤ {MAX_JET_THRUST} N (a tonne-force: far beyond any AUV's jet), found {}",
                        fmt_num(v)
                    ),
                ));
            }
        }
        if !(jet.thrust_min <= 0.0 && 0.0 <= jet.thrust_max && jet.thrust_min < jet.thrust_max) {
            return Err(ck.fail(
                f("thrust_min"),
                format!(
                    "expected thrust_min ≤ 0 ≤ thrust_max with thrust_min < thrust_max (zero thrust is always possible), found [{}, {}] N",
                    fmt_num(jet.thrust_min),
                    fmt_num(jet.thrust_max)
                ),
            ));
        }
        let r = jet.position;
        if r[0].abs() > half_l || r[1].hypot(r[2]) > radius {
            return Err(ck.fail(
                f("position"),
                format!("the jet lies outside the hull (|x| ≤ {half_l} m, radius ≤ {radius} m)"),
            ));
        }
    }
    for key in p.provenance.keys() {
        if !FIELD_NAMES.contains(&key.as_str()) {
            return Err(ck.fail(
                format!("provenance.{key}"),
                format!("no parameter is named `{key}`"),
            ));
        }
    }
    Ok(())
}
