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
