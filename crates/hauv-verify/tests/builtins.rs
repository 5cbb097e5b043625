//! The builtins' own tables, against what they document (mutation testing found them
//! unchecked, issue 31): the checker's plant is the Fòlaga varied as its docs say, each
//! `par(name)` is that parameter of the Fòlaga, and the list of builtin names is the one the
//! signatures give.

use hauv_model::VehicleParams;
use hauv_verify::Pos;
use hauv_verify::builtins::{BUILTINS, is_builtin, parameter, params, plant_params};
use hauv_verify::value::Value;

#[test]
fn the_checkers_plant_is_the_folaga_varied_as_documented() {
    let (p, c) = (plant_params(), VehicleParams::folaga());
    // hull 0.2 kg lighter; COG 5 mm aft and 3 mm low: the first moment Λ = m_s r moves by
    // m_s·(−0.005, 0, +0.003) with the Fòlaga's m_s
    assert_eq!(p.m_s, c.m_s - 0.2);
    assert_eq!(p.lambda[0], c.lambda[0] - 0.005 * c.m_s);
    assert_eq!(p.lambda[1], c.lambda[1]);
    assert_eq!(p.lambda[2], c.lambda[2] + 0.003 * c.m_s);
    for r in 0..3 {
        for k in 0..3 {
            assert_eq!(p.i_s[r][k], c.i_s[r][k] * 1.08, "I_s[{r}][{k}]: +8 %");
        }
    }
    for r in 0..6 {
        for k in 0..6 {
            assert_eq!(p.m_a[r][k], c.m_a[r][k] * 1.15, "M_A[{r}][{k}]: +15 %");
        }
        assert_eq!(p.d_l[r], c.d_l[r] * 1.3, "D_l[{r}]: +30 %");
        assert_eq!(p.d_q[r], c.d_q[r] * 0.8, "D_q[{r}]: −20 %");
    }
    // the rest is the Fòlaga's
    assert_eq!((p.m_p, p.rho, p.g, p.volume), (c.m_p, c.rho, c.g, c.volume));
    assert_eq!((p.r_b, p.eps_b_max), (c.r_b, c.eps_b_max));
    // and the plant `nudot_plant` flies: these parameters, F_m on, the documented current
    let plant = hauv_verify::builtins::plant();
    assert_eq!(plant.params(), p);
    assert!(plant.neglected_dynamics());
    assert_eq!(plant.form(), hauv_model::ModelForm::Corrected);
    assert_eq!(
        *plant.current(),
        hauv_model::SeaCurrent::RelativeVelocity {
            v_n: [0.15, -0.1, 0.05]
        }
    );
}

#[test]
fn each_parameter_is_the_folagas() {
    let pos = Pos {
        file: "t".into(),
        line: 1,
        col: 1,
    };
    let c = params();
    let get = |n: &str| parameter::<Value>(n, &pos).unwrap().re();
    for (name, want) in [
        ("m_s", vec![c.m_s]),
        ("m_p", vec![c.m_p]),
        ("eps_b_max", vec![c.eps_b_max]),
        ("rho", vec![c.rho]),
        ("g", vec![c.g]),
        ("volume", vec![c.volume]),
        ("eps_p_travel", vec![c.eps_p_travel]),
        ("eps_b_rate_max", vec![c.eps_b_rate_max]),
        ("eps_p_rate_max", vec![c.eps_p_rate_max]),
        ("r_b", c.r_b.to_vec()),
        ("Lambda", c.lambda.to_vec()),
        ("eps_p_mid", c.eps_p_mid.to_vec()),
    ] {
        assert_eq!(get(name), want, "{name}");
    }
    // I_s row by row
    let i_s = get("I_s");
    assert_eq!(i_s.len(), 9);
    for (k, x) in i_s.iter().enumerate() {
        assert_eq!(*x, c.i_s[k / 3][k % 3], "I_s entry {k}");
    }
    // the parameters differ from one another, so a crossed arm would show
    let mut scalars: Vec<f64> = [
        "m_s",
        "m_p",
        "eps_b_max",
        "rho",
        "g",
        "volume",
        "eps_p_travel",
    ]
    .iter()
    .map(|n| get(n)[0])
    .collect();
    scalars.sort_by(f64::total_cmp);
    scalars.dedup();
    assert_eq!(scalars.len(), 7);
    assert!(parameter::<Value>("m_q", &pos).is_err());
}

#[test]
fn builtin_names_are_those_of_the_signatures() {
    for name in [
        "ddt",
        "par",
        "sum",
        "S",
        "cross",
        "dot",
        "norm",
        "abs",
        "exp",
        "sqrt",
        "sin",
        "cos",
        "tan",
        "ln",
        "pow",
        "inv",
        "I",
        "zeros",
        "diag",
        "blkdiag",
        "trace",
        "sumall",
        "emul",
        "row",
        "col",
        "min_eig",
        "max_eig",
        "maxentry",
        "minentry",
        "Rzyx",
        "Tinv",
        "J",
        "Jinv",
        "MRB",
        "MRB_printed",
        "CRB",
        "CRB_printed",
        "Tact",
        "Tact_printed",
        "MA",
        "CA",
        "Dmat",
        "grest",
        "momentum",
        "Fm",
        "tau_law",
        "fuzzy_Q",
        "nudot_plant",
    ] {
        assert!(is_builtin(name), "{name}");
    }
    // argument names, parts of names and words of the descriptions are not builtins
    for name in [
        "eps_p", "nu", "MR", "Tac", "printed", "A", "x", "of", "ddtx", "",
    ] {
        assert!(!is_builtin(name), "{name:?}");
    }
    // every signature's head is one
    for (sig, _) in BUILTINS {
        let head = sig.split('(').next().unwrap().trim();
        assert!(is_builtin(head), "{sig}");
    }
}

/// A unit of `src` (symbols and a placeholder claim) and one sample of its symbols.
fn sampled(src: &str, id: &str) -> (hauv_verify::Unit, hauv_verify::sample::Sample) {
    let text = format!("{src}\nclaim placeholder \"a unit needs a claim\": 1 = 1\n");
    let unit = hauv_verify::load_text("b.hauv", &text).unwrap();
    let rng = &mut hauv_verify::sample::rng_for(3, id);
    let s = hauv_verify::sample::draw_sample(rng, &unit.symbols);
    (unit, s)
}

/// The value of the expression `src` at the sample `s`.
fn value_at(unit: &hauv_verify::Unit, s: &hauv_verify::sample::Sample, src: &str) -> Value {
    try_value_at(unit, s, src).unwrap()
}

/// [`value_at`], or the evaluation's error as text.
fn try_value_at(
    unit: &hauv_verify::Unit,
    s: &hauv_verify::sample::Sample,
    src: &str,
) -> Result<Value, String> {
    let e = hauv_verify::parse_expr("b.hauv", src).unwrap();
    let env: hauv_verify::eval::Env<'_, Value> = hauv_verify::eval::Env::new(s, &unit.lets);
    env.eval(&e).map_err(|e| e.to_string())
}

/// The model builtins are the library's functions, each form the one its name says: evaluated
/// through the language at a random sample and compared with hauv-model called directly.
#[test]
fn model_builtins_are_the_librarys_functions_in_the_form_named() {
    use hauv_model::{ModelForm, jacobian, jacobian_inverse, rigid_body};
    use nalgebra::{Vector3, Vector6};
    let (unit, s) = sampled(
        "symbol eta : vec6 in [-0.4, 0.4]\nsymbol nu : vec6 in [-1, 1]
symbol ep : vec3 in [-0.02, 0.02]\nsymbol eb : scalar in [0.3, 0.7]",
        "model builtins",
    );
    let eval = |src: &str| value_at(&unit, &s, src).re();
    let eta = Vector6::from_column_slice(&s["eta"].re());
    let nu = Vector6::from_column_slice(&s["nu"].re());
    let eps = hauv_model::Epsilon::new(Vector3::from_column_slice(&s["ep"].re()), s["eb"].re()[0]);
    // the language's matrices are read row by row
    let rows = |m: &nalgebra::DMatrix<f64>| -> Vec<f64> { m.transpose().iter().copied().collect() };
    let dm = |m: nalgebra::Matrix6<f64>| nalgebra::DMatrix::from_iterator(6, 6, m.iter().copied());
    assert_eq!(eval("J(eta)"), rows(&dm(jacobian(&eta).unwrap())));
    assert_eq!(
        eval("Jinv(eta)"),
        rows(&dm(jacobian_inverse(&eta).unwrap()))
    );
    assert_ne!(
        eval("J(eta)"),
        eval("Jinv(eta)"),
        "J and J⁻¹ differ at this attitude"
    );
    let crb = |form| dm(rigid_body(params(), form, &nu, &eps).c_rb);
    assert_eq!(eval("CRB(nu, ep, eb)"), rows(&crb(ModelForm::Corrected)));
    assert_eq!(
        eval("CRB_printed(nu, ep, eb)"),
        rows(&crb(ModelForm::AsPrinted))
    );
    assert_ne!(
        eval("CRB(nu, ep, eb)"),
        eval("CRB_printed(nu, ep, eb)"),
        "the two forms differ here (else the names could be swapped unseen)"
    );
}

/// `tau_law`'s flags are scalars that are 0 or 1; anything else is refused by name.
#[test]
fn tau_law_flags_are_zero_or_one_scalars() {
    let pos = Pos {
        file: "t".into(),
        line: 1,
        col: 1,
    };
    let (unit, s) = sampled("symbol a : scalar", "tau_law flags");
    let val = |src: &str| value_at(&unit, &s, src);
    for first in ["0.5", "[0; 0]", "2"] {
        let mut args = vec![val(first)];
        args.extend((1..16).map(|_| val("0")));
        let err = hauv_verify::builtins::call::<Value>("tau_law", &args, &pos)
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("argument 1") && err.contains("must be 0 or 1"),
            "{first}: {err}"
        );
    }
}

/// `tau_law` is hauv-control's law with the gains, form and compensation it is given: through
/// the language at a random sample (gains drawn away from the defaults) against the
/// controller called directly, for the four (form, comp) flags — which give four different τ.
#[test]
fn tau_law_is_the_controllers_law_with_the_settings_given() {
    use hauv_control::{Controller, ControllerSettings, LawInput};
    use hauv_model::{Epsilon, ModelForm};
    use nalgebra::{Vector3, Vector6};
    let (unit, s) = sampled(
        "symbol eta : vec6 in [-0.3, 0.3]\nsymbol nu : vec6 in [-0.5, 0.5]
symbol eps_p : vec3 in [-0.01, 0.01]\nsymbol eps_b : scalar in [0.4, 0.6]
symbol epsd_p : vec3 in [-0.001, 0.001]\nsymbol epsd_b : scalar in [-0.01, 0.01]
symbol zeta : vec6 in [-0.1, 0.1]\nsymbol etad : vec6 in [-0.3, 0.3]
symbol etad_dot : vec6 in [-0.1, 0.1]\nsymbol etad_ddot : vec6 in [-0.01, 0.01]
symbol Beta : mat6x3 in [0, 0]\nsymbol K1 : mat6 in diag(0.5, 2)
symbol K2 : mat6 in diag(0.5, 2)\nsymbol kappa : mat6 in diag(0.1, 1)",
        "tau_law",
    );
    let re = |k: &str| s[k].re();
    let v6 = |k: &str| Vector6::from_column_slice(&re(k));
    let eps = |p: &str, b: &str| Epsilon::new(Vector3::from_column_slice(&re(p)), re(b)[0]);
    let diag = |k: &str| -> [f64; 6] { std::array::from_fn(|i| re(k)[7 * i]) };
    let mut seen: Vec<Vec<f64>> = Vec::new();
    for (f, form) in [(0, ModelForm::AsPrinted), (1, ModelForm::Corrected)] {
        for comp in [false, true] {
            let src = format!(
                "tau_law({f}, {}, eta, nu, eps_p, eps_b, epsd_p, epsd_b, zeta, etad, etad_dot, etad_ddot, Beta, K1, K2, kappa)",
                comp as u8
            );
            let got = value_at(&unit, &s, &src).re();
            let mut settings = ControllerSettings {
                k1: diag("K1"),
                k2: diag("K2"),
                kappa: diag("kappa"),
                form,
                mdot_compensation: comp,
                ..Default::default()
            };
            settings.fuzzy.gamma = [1.0; 6];
            let beta = vec![0.0; re("Beta").len()];
            let want = Controller::new(settings, params().clone())
                .law(&LawInput {
                    eta_d: v6("etad"),
                    eta_d_dot: v6("etad_dot"),
                    eta_d_ddot: v6("etad_ddot"),
                    eta: v6("eta"),
                    nu: v6("nu"),
                    eps: eps("eps_p", "eps_b"),
                    eps_dot: eps("epsd_p", "epsd_b"),
                    integral: v6("zeta"),
                    beta: &beta,
                })
                .unwrap()
                .tau;
            // the language evaluates on Taylor jets, whose arithmetic rounds in another order
            // than f64's: a few hundred operations on forces of ~10 N, so 1e-12 × magnitude
            let dist = |a: &[f64], b: &[f64]| {
                a.iter()
                    .zip(b)
                    .map(|(x, y)| (x - y).abs())
                    .fold(0.0, f64::max)
            };
            let tol = 1e-12 * want.amax().max(1.0);
            assert!(
                dist(&got, want.as_slice()) <= tol,
                "form {f}, comp {comp}: {got:?} vs {want:?}"
            );
            assert!(
                seen.iter().all(|o| dist(o, &got) > 1e3 * tol),
                "form {f}, comp {comp}: the same τ as another"
            );
            seen.push(got);
        }
    }
    // the gains drawn are not the defaults (else dropping one could not be seen)
    let d = ControllerSettings::default();
    assert!(diag("K1") != d.k1 && diag("K2") != d.k2 && diag("kappa") != d.kappa);
}

/// `blkdiag` builds up to the 64 × 64 limit in each direction and refuses one more in either.
#[test]
fn blkdiag_is_bounded_in_each_direction_at_the_limit() {
    use hauv_verify::limits::MAX_DIM;
    let (unit, s) = sampled("symbol a : scalar", "blkdiag");
    let eval = |src: &str| try_value_at(&unit, &s, src).map(|v| v.re().len());
    let (n, h) = (MAX_DIM, MAX_DIM / 2);
    assert_eq!(
        eval(&format!("blkdiag(zeros({h}, {h}), zeros({h}, {h}))")).unwrap(),
        n * n
    );
    assert_eq!(
        eval(&format!("blkdiag(zeros({}, 1), zeros(1, 1))", n - 1)).unwrap(),
        n * 2
    );
    for src in [
        format!("blkdiag(zeros({}, {h}), zeros({h}, {h}))", h + 1),
        format!("blkdiag(zeros({n}, 1), zeros(1, 1))"),
        format!("blkdiag(zeros(1, {n}), zeros(1, 1))"),
    ] {
        let err = eval(&src).unwrap_err().to_string();
        assert!(
            err.contains(&format!("exceeds the limit of {n} × {n}")),
            "{src}: {err}"
        );
    }
}

/// The elementary builtins compute what their names say, at a random sample against f64 and
/// nalgebra (one rounding each, so 4 ε × magnitude), and `dot` refuses what is not two vectors
/// of one length.
#[test]
fn elementary_builtins_are_their_functions() {
    let (unit, s) = sampled(
        "symbol a : scalar in [-1, 1]\nsymbol b : scalar in [0.5, 3]
symbol u : vec3 in [-2, 2]\nsymbol w : vec3 in [-2, 2]\nsymbol M : mat3 in [-1, 1]",
        "elementary",
    );
    let eval = |src: &str| value_at(&unit, &s, src).re();
    let re = |k: &str| s[k].re();
    let close = |got: Vec<f64>, want: Vec<f64>, what: &str| {
        assert_eq!(got.len(), want.len(), "{what}");
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 4.0 * f64::EPSILON * w.abs().max(1.0),
                "{what}: {got:?} vs {want:?}"
            );
        }
    };
    let (a, b) = (re("a")[0], re("b")[0]);
    close(eval("tan(a)"), vec![a.tan()], "tan");
    close(eval("ln(b)"), vec![b.ln()], "ln");
    let (u, w) = (
        nalgebra::Vector3::from_column_slice(&re("u")),
        nalgebra::Vector3::from_column_slice(&re("w")),
    );
    close(
        eval("cross(u, w)"),
        u.cross(&w).as_slice().to_vec(),
        "cross",
    );
    close(
        eval("diag(u)"),
        vec![u[0], 0.0, 0.0, 0.0, u[1], 0.0, 0.0, 0.0, u[2]],
        "diag",
    );
    let m = re("M");
    close(eval("trace(M)"), vec![m[0] + m[4] + m[8]], "trace");
    close(eval("norm(u)"), vec![u.norm()], "norm");
    let mut bd = vec![0.0; 16];
    for i in 0..3 {
        for j in 0..3 {
            bd[4 * i + j] = m[3 * i + j];
        }
    }
    bd[15] = a;
    close(eval("blkdiag(M, a)"), bd, "blkdiag");
    for bad in ["dot(M, M)", "dot(u, [1; 2])"] {
        let err = try_value_at(&unit, &s, bad).unwrap_err();
        assert!(
            err.contains("dot (two vectors of one length)"),
            "{bad}: {err}"
        );
    }
}

/// Each entrywise function's magnitude is the first-order bound the tolerance rests on,
/// $|f(x)| + |f'(x)|\,\mathrm{mag}(x)$ (a sampled symbol's magnitude is its absolute value),
/// with $f'$ written here from calculus, not from the builtin's table; and `norm` of a matrix
/// is its Frobenius norm (for a vector the entry count's product and quotient agree).
#[test]
fn entrywise_magnitudes_carry_the_derivative_and_norm_takes_every_entry() {
    let (unit, s) = sampled(
        "symbol a : scalar in [-1, 1]\nsymbol b : scalar in [0.5, 3]\nsymbol M : mat3 in [-1, 1]",
        "magnitudes",
    );
    let (a, b) = (s["a"].re()[0], s["b"].re()[0]);
    let cases: [(&str, f64, f64, f64); 6] = [
        ("sqrt(b)", b, b.sqrt(), 0.5 / b.sqrt()),
        ("exp(a)", a, a.exp(), a.exp()),
        ("sin(a)", a, a.sin(), a.cos()),
        ("cos(a)", a, a.cos(), -a.sin()),
        ("tan(a)", a, a.tan(), 1.0 / a.cos().powi(2)),
        ("ln(b)", b, b.ln(), 1.0 / b),
    ];
    for (src, x, f, df) in cases {
        let v = value_at(&unit, &s, src);
        let want = f.abs() + df.abs() * x.abs();
        // a handful of roundings in each of the two computations
        assert!(
            (v.mag[0].re - want).abs() <= 8.0 * f64::EPSILON * want,
            "{src}: magnitude {} vs {want}",
            v.mag[0].re
        );
    }
    let m = s["M"].re();
    let frobenius = m.iter().map(|x| x * x).sum::<f64>().sqrt();
    let got = value_at(&unit, &s, "norm(M)").re()[0];
    // nine squares summed in another order: a few ε of the result
    assert!(
        (got - frobenius).abs() <= 8.0 * f64::EPSILON * frobenius,
        "norm(M) = {got}, Frobenius {frobenius}"
    );
}

/// The builtins that select or reduce entries compute what they say on a matrix that is not
/// a vector (where a wrong entry count or index can hide): `sumall`, `row`, `col` (and the
/// index bounds 1 … n on both sides), `min_eig` / `max_eig` of a symmetric matrix against
/// nalgebra's eigenvalues, `maxentry` / `minentry` against the largest and smallest entry.
#[test]
fn selecting_and_reducing_builtins_take_the_entries_they_name() {
    let (unit, s) = sampled("symbol M : mat3 in [-1, 1]", "selecting");
    let eval = |src: &str| value_at(&unit, &s, src).re();
    let m = s["M"].re(); // row-major
    let close = |got: f64, want: f64, what: &str| {
        // a sum of nine terms, or an eigenvalue of a 3 × 3 matrix of unit size: a few ε
        assert!(
            (got - want).abs() <= 16.0 * f64::EPSILON,
            "{what}: {got} vs {want}"
        );
    };
    close(eval("sumall(M)")[0], m.iter().sum(), "sumall");
    for k in 1..=3 {
        assert_eq!(
            eval(&format!("row(M, {k})")),
            m[3 * (k - 1)..3 * k].to_vec(),
            "row {k}"
        );
        let col: Vec<f64> = (0..3).map(|r| m[3 * r + k - 1]).collect();
        assert_eq!(eval(&format!("col(M, {k})")), col, "col {k}");
    }
    for bad in ["row(M, 0)", "row(M, 4)", "col(M, 0)", "col(M, 4)"] {
        let err = try_value_at(&unit, &s, bad).unwrap_err();
        let (name, k) = (&bad[..3], &bad[7..8]);
        assert!(
            err.contains(&format!("{name} {k} of a 3×3 matrix")),
            "{bad}: {err}"
        );
    }
    let a = nalgebra::Matrix3::from_row_slice(&m);
    let e = (a + a.transpose()).symmetric_eigenvalues();
    close(eval("min_eig(M + M')")[0], e.min(), "min_eig");
    close(eval("max_eig(M + M')")[0], e.max(), "max_eig");
    let (hi, lo) = (
        m.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
        m.iter().cloned().fold(f64::INFINITY, f64::min),
    );
    assert_eq!(eval("maxentry(M)")[0], hi);
    assert_eq!(eval("minentry(M)")[0], lo);
}

/// At a tie, `maxentry` and `minentry` take the first of the equal entries, derivatives
/// included (the value is the same either way; which entry's derivatives are taken is the
/// documented choice at a point where the extremum is not differentiable): `a` is fixed at 1
/// with rate 2, so `[a; 1]` ties at 1 with the rates 2 and 0.
#[test]
fn extreme_entries_take_the_first_of_equal_ones() {
    let (unit, s) = sampled("symbol a : scalar varying in [1, 1] rates [2, 2]", "ties");
    assert_eq!(s["a"].re(), vec![1.0]);
    for f in ["maxentry", "minentry"] {
        let first = value_at(&unit, &s, &format!("ddt({f}([a; 1]))")).re()[0];
        let last = value_at(&unit, &s, &format!("ddt({f}([1; a]))")).re()[0];
        assert_eq!((first, last), (2.0, 0.0), "{f}");
    }
}
