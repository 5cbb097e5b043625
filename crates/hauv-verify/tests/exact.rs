//! Exact mode on small programs: what is certified, refuted, not rational or not applicable,
//! and that the field keeps the structure a domain imposes.

use hauv_verify::exact::{ExactVerdict, check_program};
use hauv_verify::{Program, Settings, load_text, run};

const HEADER: &str = "
symbol x  : vec3 varying in ball(2)
symbol y  : vec3 varying in ball(2)
symbol a  : scalar varying in [0.5, 2]
symbol th : vec3 varying in box([-1, -1, -1], [1, 1, 1])
symbol A  : mat3 in sym(1)
symbol B  : mat3 in ball(3)
symbol D  : mat3 in diag(1, 2)
symbol f  : vec3 in box([0, 0, 0], [1, 1, 0])
symbol eta : vec6 varying in box([-5, -5, -5, -0.5, -0.5, -3], [5, 5, 5, 0.5, 0.5, 3])
";

/// Every claim of `bodies` gets `verdict`; certified ones reach the 2^-100 bound on ≥ 2 points.
fn assert_all(bodies: &[&str], verdict: ExactVerdict) {
    for body in bodies {
        let (v, why, res) = exact(body);
        assert_eq!(v, verdict, "{body}: {why:?}");
        if v == ExactVerdict::Certified {
            assert!(res.log2_error.is_none_or(|l| l <= -100.0), "{body}");
            assert!(res.points >= 2, "{body}");
        }
    }
}

fn exact(
    body: &str,
) -> (
    ExactVerdict,
    Option<String>,
    hauv_verify::exact::ExactResult,
) {
    let text = format!("{HEADER}\nclaim t \"test\": {body}\n");
    let unit = load_text("t.hauv", &text).unwrap_or_else(|e| panic!("{body}: {e}"));
    let prog = Program { units: vec![unit] };
    let mut r = check_program(&prog, 1);
    let x = r.remove(0).1.remove(0);
    (x.verdict, x.reason.clone(), x)
}

#[test]
fn identities_are_certified_and_perturbations_refuted() {
    assert_all(
        &[
            "ddt(x ^ y) = ddt(x) ^ y + x ^ ddt(y)",
            "ddt(ddt(a * a * a)) = 6 * a * ddt(a) * ddt(a) + 3 * a * a * ddt(ddt(a))",
            "S(x) * S(x) = x * x' - (x' * x) * I(3)",
            "ddt(1 / a) = -ddt(a) / (a * a)",
            "inv(B) * B = I(3)",
            "x ^ (y ^ x) = (x' * x) * y - (x' * y) * x",
        ],
        ExactVerdict::Certified,
    );
    assert_all(
        &[
            "ddt(x ^ y) = ddt(x) ^ y",
            "S(x) * y = y ^ x",
            "ddt(ddt(a * a)) = 2 * ddt(a) * ddt(a)",
            // a perturbation far below the float path's failure threshold (1e-8)
            "(1 + 1e-12) * (x ^ y) = x ^ y",
        ],
        ExactVerdict::RefutedExactly,
    );
}

#[test]
fn angles_are_exact_points_of_the_circle() {
    assert_all(
        &[
            "sin(th[1]) * sin(th[1]) + cos(th[1]) * cos(th[1]) = 1",
            "ddt(sin(th[2])) = cos(th[2]) * ddt(th[2])",
            "ddt(ddt(cos(th[2]))) = -cos(th[2]) * ddt(th[2]) * ddt(th[2]) - sin(th[2]) * ddt(ddt(th[2]))",
            "sin(th[1] + th[2]) = sin(th[1]) * cos(th[2]) + cos(th[1]) * sin(th[2])",
            "sin(2 * th[3]) = 2 * sin(th[3]) * cos(th[3])",
            "Rzyx(th)' * Rzyx(th) = I(3)",
            // hauv-model's own J(η) and J⁻¹(η), their product and its time derivative
            "J(eta) * Jinv(eta) = I(6)",
            "ddt(J(eta)) * Jinv(eta) + J(eta) * ddt(Jinv(eta)) = zeros(6, 6)",
        ],
        ExactVerdict::Certified,
    );
    assert_all(&["sin(th[1]) = th[1]"], ExactVerdict::RefutedExactly);
}

#[test]
fn what_is_not_rational_is_named() {
    for (body, op) in [
        ("sqrt(a * a) = a", "sqrt"),
        ("exp(a) * exp(a) = exp(2 * a)", "exp"),
        ("abs(a) = a", "abs"),
        ("norm(x) * norm(x) = x' * x", "norm"),
        ("sin(a * a) = sin(a * a)", "not an angle"),
        ("Dmat(eta) * eta = Dmat(eta) * eta", "abs"),
        ("pow(a, 0.5) * pow(a, 0.5) = a", "non-integer exponent"),
        ("2 * pi * a = pi * a + pi * a", "π"),
        ("sin(a / 2) = sin(a / 2)", "not an angle"),
        // hauv-control's own fuzzy rules on field elements: they compare before the Gaussians
        ("fuzzy_Q(a) = fuzzy_Q(a)", "an order comparison"),
    ] {
        let (v, why, _) = exact(body);
        assert_eq!(v, ExactVerdict::NotRational, "{body}");
        assert!(
            why.as_deref().is_some_and(|w| w.contains(op)),
            "{body}: {why:?}"
        );
    }
    let (v, why, _) = exact("x' * x >= 0");
    assert_eq!(v, ExactVerdict::NotApplicable);
    assert!(why.unwrap().contains("inequality"));
}

#[test]
fn the_field_keeps_the_structure_of_a_domain() {
    // sym(·) samples symmetric matrices, diag(·) diagonal ones, a degenerate interval fixes an
    // entry; ball(·) imposes nothing
    for (body, verdict) in [
        ("A' = A", ExactVerdict::Certified),
        ("B' = B", ExactVerdict::RefutedExactly),
        ("D * B - B * D = zeros(3, 3)", ExactVerdict::RefutedExactly),
        ("D * D' = D' * D", ExactVerdict::Certified),
        ("f[3] = 0", ExactVerdict::Certified),
        ("f[2] = 0", ExactVerdict::RefutedExactly),
        ("sin(f[3]) = 0", ExactVerdict::Certified),
    ] {
        let (v, why, _) = exact(body);
        assert_eq!(v, verdict, "{body}: {why:?}");
    }
}

#[test]
fn the_float_path_cannot_see_what_exact_mode_refutes() {
    // a relative perturbation of 1e-12 passes every float sample (below the 1e-8 failure
    // threshold, as marginal) but is refuted in the field: the report names the disagreement
    let text = format!("{HEADER}\nclaim t \"test\": (1 + 1e-12) * (x ^ y) = x ^ y\n");
    let prog = Program {
        units: vec![load_text("t.hauv", &text).unwrap()],
    };
    let r = run(
        &prog,
        &Settings {
            samples: 100,
            ..Default::default()
        },
        &[],
    );
    let c = &r.claims[0];
    assert_eq!(c.verdict(), hauv_verify::Verdict::Holds);
    assert_eq!(c.printed.exact.verdict, ExactVerdict::RefutedExactly);
    assert_eq!(c.disagreements().len(), 1, "{:?}", c.disagreements());
    assert_eq!(r.tally().disagree, 1);
}

#[test]
fn same_seed_same_exact_results_for_any_thread_count() {
    let prog = hauv_verify::builtin().unwrap();
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| check_program(&prog, 3));
    let many = rayon::ThreadPoolBuilder::new()
        .num_threads(3)
        .build()
        .unwrap()
        .install(|| check_program(&prog, 3));
    assert_eq!(one, many);
}
