//! MathML from the parsed expressions, for the HTML report: browsers render MathML Core
//! natively, so the page needs no script and no network.
//!
//! Names follow the transcriptions' conventions: `eta` → η, `eps_p` → ε with subscript p,
//! `m1` → m with subscript 1, `ddt(x)` → ẋ (and ẍ, x⃛), `x'` → xᵀ, `a ^ b` → a ∧ b,
//! `inv(A)` → A⁻¹, `a / b` as a fraction. Products are juxtaposed, as in the paper.

use crate::ast::{Expr, Op, Rel, Relation};
use maud::{Markup, html};

/// Greek letters by their transcription names.
const GREEK: &[(&str, &str)] = &[
    ("alpha", "α"),
    ("beta", "β"),
    ("Beta", "Β"),
    ("gamma", "γ"),
    ("Gamma", "Γ"),
    ("delta", "δ"),
    ("Delta", "Δ"),
    ("eps", "ε"),
    ("epsilon", "ε"),
    ("zeta", "ζ"),
    ("eta", "η"),
    ("theta", "θ"),
    ("Theta", "Θ"),
    ("Th", "Θ"),
    ("kappa", "κ"),
    ("lambda", "λ"),
    ("Lambda", "Λ"),
    ("mu", "μ"),
    ("nu", "ν"),
    ("xi", "ξ"),
    ("pi", "π"),
    ("rho", "ρ"),
    ("sigma", "σ"),
    ("sig", "σ"),
    ("Sigma", "Σ"),
    ("tau", "τ"),
    ("Upsilon", "Υ"),
    ("phi", "φ"),
    ("Phi", "Φ"),
    ("psi", "ψ"),
    ("omega", "ω"),
    ("Omega", "Ω"),
    ("varrho", "ϱ"),
];

fn greek(s: &str) -> &str {
    GREEK
        .iter()
        .find(|(k, _)| *k == s)
        .map(|(_, v)| *v)
        .unwrap_or(s)
}

/// An identifier: `base_sub`, or `base` followed by digits.
///
/// # Example
/// ```
/// let m = hauv_verify::mathml::ident("eps_b").into_string();
/// assert!(m.contains("<msub>") && m.contains("ε"), "{m}");
/// ```
pub fn ident(name: &str) -> Markup {
    let (base, sub) = match name.split_once('_') {
        Some((b, s)) if !b.is_empty() && !s.is_empty() => (b, Some(s.replace('_', ","))),
        _ => {
            let cut = name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            if cut > 0 && cut < name.len() {
                (&name[..cut], Some(name[cut..].to_string()))
            } else {
                (name, None)
            }
        }
    };
    let b = greek(base);
    let variant = if b.chars().count() > 1 {
        Some("normal")
    } else {
        None
    };
    let base = html! { mi mathvariant=[variant] { (b) } };
    match sub {
        Some(s) => html! { msub { (base) mi { (greek(&s)) } } },
        None => base,
    }
}

/// Binding strength, to decide parentheses: sums 1, products 2, unary 3, postfix 4.
fn prec(e: &Expr) -> u8 {
    match e {
        Expr::Bin(Op::Add | Op::Sub, ..) => 1,
        Expr::Bin(Op::Mul | Op::Cross, ..) => 2,
        Expr::Neg(..) => 3,
        _ => 4,
    }
}

fn paren(m: Markup) -> Markup {
    html! { mrow { mo { "(" } (m) mo { ")" } } }
}

/// `e`, parenthesised if it binds more loosely than `min`.
fn at(e: &Expr, min: u8) -> Markup {
    let m = expr(e);
    if prec(e) < min { paren(m) } else { m }
}

fn number(x: f64) -> String {
    if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{}", x as i64)
    } else {
        format!("{x}")
    }
}

/// How many `ddt`s wrap a plain name (for dot accents), and the name.
fn dotted(e: &Expr) -> Option<(usize, &str)> {
    match e {
        Expr::Var(n, _) => Some((0, n)),
        Expr::Call(f, a, _) if f == "ddt" && a.len() == 1 => {
            dotted(&a[0]).and_then(|(k, n)| (k < 3).then_some((k + 1, n)))
        }
        _ => None,
    }
}

/// An expression as MathML (without the `<math>` wrapper).
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// claim same \"identical sides\": x + y = x + y
///   evidence independent \"(declared, but the sides are the same expression)\"
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// let m = hauv_verify::mathml::expr(&unit.claims[0].printed.relation.terms[0]).into_string();
/// assert!(m.contains("∧"), "{m}"); // x ^ y is the cross product
/// ```
pub fn expr(e: &Expr) -> Markup {
    match e {
        Expr::Num(x, _, _) => html! { mn { (number(*x)) } },
        Expr::Var(n, _) => ident(n),
        Expr::Neg(a, _) => html! { mrow { mo { "−" } (at(a, 3)) } },
        Expr::Transpose(a, _) => html! { msup { (at(a, 4)) mi mathvariant="normal" { "T" } } },
        Expr::Bin(op, a, b, _) => match op {
            Op::Add => html! { mrow { (at(a, 1)) mo { "+" } (at(b, 1)) } },
            Op::Sub => html! { mrow { (at(a, 1)) mo { "−" } (at(b, 2)) } },
            Op::Mul => html! { mrow { (at(a, 2)) mo { "\u{2062}" } (at(b, 3)) } },
            Op::Cross => html! { mrow { (at(a, 3)) mo { "∧" } (at(b, 3)) } },
            Op::Div => html! { mfrac { (expr(a)) (expr(b)) } },
        },
        Expr::Index(a, idx, _) => html! {
            msub {
                (at(a, 4))
                mrow {
                    @for (k, i) in idx.iter().enumerate() {
                        @if k > 0 { mo { "," } }
                        (expr(i))
                    }
                }
            }
        },
        Expr::Matrix(rows, _) => html! {
            mrow {
                mo { "[" }
                mtable {
                    @for r in rows {
                        mtr { @for x in r { mtd { (expr(x)) } } }
                    }
                }
                mo { "]" }
            }
        },
        Expr::Sum {
            var,
            from,
            to,
            body,
            ..
        } => html! {
            mrow {
                munderover {
                    mo { "∑" }
                    mrow { (ident(var)) mo { "=" } (expr(from)) }
                    (expr(to))
                }
                (at(body, 2))
            }
        },
        Expr::Call(f, args, _) => call(f, args, e),
    }
}

fn call(f: &str, args: &[Expr], whole: &Expr) -> Markup {
    let one = args.len() == 1;
    match f {
        "ddt" if one => match dotted(whole) {
            Some((k, n)) => {
                let accent = ["", "˙", "¨", "⃛"][k];
                html! { mover accent="true" { (ident(n)) mo { (accent) } } }
            }
            None => html! {
                mrow { mfrac { mi { "d" } mrow { mi { "d" } mi { "t" } } } (paren(expr(&args[0]))) }
            },
        },
        "inv" if one => html! { msup { (at(&args[0], 4)) mrow { mo { "−" } mn { "1" } } } },
        "sqrt" if one => html! { msqrt { (expr(&args[0])) } },
        "abs" if one => html! { mrow { mo { "|" } (expr(&args[0])) mo { "|" } } },
        "norm" if one => html! { mrow { mo { "‖" } (expr(&args[0])) mo { "‖" } } },
        "pow" if args.len() == 2 => html! { msup { (at(&args[0], 4)) (expr(&args[1])) } },
        "I" if one => html! { msub { mi { "I" } (expr(&args[0])) } },
        "par" if one => expr(&args[0]),
        "cross" if args.len() == 2 => {
            html! { mrow { (at(&args[0], 3)) mo { "∧" } (at(&args[1], 3)) } }
        }
        _ => html! {
            mrow {
                (ident(f))
                mo { "(" }
                @for (k, a) in args.iter().enumerate() {
                    @if k > 0 { mo { "," } }
                    (expr(a))
                }
                mo { ")" }
            }
        },
    }
}

fn rel(r: Rel) -> &'static str {
    match r {
        Rel::Eq => "=",
        Rel::Le => "≤",
        Rel::Ge => "≥",
        Rel::Lt => "<",
        Rel::Gt => ">",
    }
}

/// A relation as a block `<math>` element.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 varying in ball(2)
/// symbol y : vec3 in [-2, 2]
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// claim same \"identical sides\": x + y = x + y
///   evidence independent \"(declared, but the sides are the same expression)\"
/// ";
/// let unit = hauv_verify::load_text("t.hauv", SRC).unwrap();
/// let m = hauv_verify::mathml::relation(&unit.claims[0].printed.relation).into_string();
/// assert!(m.starts_with("<math") && m.contains("<mo>=</mo>"));
/// ```
pub fn relation(r: &Relation) -> Markup {
    html! {
        math display="block" {
            mrow {
                (expr(&r.terms[0]))
                @for (k, t) in r.terms[1..].iter().enumerate() {
                    mo { (rel(r.rels[k])) }
                    (expr(t))
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn render(src: &str) -> String {
        expr(&crate::parse_expr("t.hauv", src).unwrap()).into_string()
    }

    #[test]
    fn names_dots_and_operators() {
        assert_eq!(render("eps_p"), "<msub><mi>ε</mi><mi>p</mi></msub>");
        assert_eq!(render("m1"), "<msub><mi>m</mi><mi>1</mi></msub>");
        assert!(render("ddt(ddt(nu))").contains("<mo>¨</mo>"));
        assert!(render("ddt(a * b)").contains("<mfrac>"));
        assert!(render("(a + b) * c").starts_with("<mrow><mrow><mo>(</mo>"));
        assert!(render("a - (b - c)").contains("<mo>(</mo>"));
        assert!(render("x ^ y").contains("<mo>∧</mo>"));
        assert!(render("x'").contains("<mi mathvariant=\"normal\">T</mi>"));
        assert!(render("inv(M) * 0.5").contains("<mn>0.5</mn>"));
    }
}
