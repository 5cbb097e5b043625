//! MathML from the parsed expressions, for the HTML report: browsers render MathML Core
//! natively, so the page needs no script and no network.
//!
//! Names follow the transcriptions' conventions: `eta` → η, `eps_p` → ε with subscript p,
//! `m1` → m with subscript 1, `ddt(x)` → ẋ (and ẍ, x⃛), `x'` → xᵀ, `a ^ b` → a ∧ b,
//! `inv(A)` → A⁻¹, `a / b` as a fraction. Products are juxtaposed, as in the paper.
//!
//! A name whose rendering would be a word (`Tactprinted`, `rhs12c`) gets the form its
//! declaration gives (`let Tactprinted display "T_act^printed" = …`, a [`DisplayForm`]),
//! rendered inside `<mrow data-display="NAME">`; the model builtins have theirs here
//! ([`BUILTIN_FORMS`]); other builtins are function names, marked `data-fn`. So a word in an
//! `<mi>` is always one someone chose ([`undeclared_words`] finds the others).

use hauv_verify::ast::{Expr, Let, Op, Rel, Relation};
use hauv_verify::display::DisplayForm;
use hauv_verify::program::Unit;
use maud::{Markup, html};
use std::collections::HashMap;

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

/// A declared form as MathML, inside `<mrow data-display="name">`.
///
/// # Example
/// ```
/// use hauv_report::verify::mathml::display_form;
/// use hauv_verify::display::DisplayForm;
/// let m = display_form(&DisplayForm::parse("M_RB").unwrap(), "MRB").into_string();
/// assert!(m.starts_with("<mrow data-display=\"MRB\"><msub><mi>M</mi>"), "{m}");
/// assert!(m.contains("<mi mathvariant=\"normal\">RB</mi>"));
/// ```
pub fn display_form(form: &DisplayForm, name: &str) -> Markup {
    let part = |t: &str| {
        let variant = (letters(t) > 1).then_some("normal");
        html! { mi mathvariant=[variant] { (t) } }
    };
    let base = part(&form.base);
    let inner = match (&form.sub, &form.sup) {
        (None, None) => base,
        (Some(b), None) => html! { msub { (base) (part(b)) } },
        (None, Some(p)) => html! { msup { (base) (part(p)) } },
        (Some(b), Some(p)) => html! { msubsup { (base) (part(b)) (part(p)) } },
    };
    html! { mrow data-display=(name) { (inner) } }
}

/// Letters in a text (combining marks and digits are not letters).
fn letters(t: &str) -> usize {
    t.chars().filter(|c| c.is_alphabetic()).count()
}

/// The model builtins as the paper writes them (`_printed` adds a superscript "printed").
pub const BUILTIN_FORMS: &[(&str, &str)] = &[
    ("MRB", "M_RB"),
    ("CRB", "C_RB"),
    ("Tact", "T"),
    ("MA", "M_A"),
    ("CA", "C_A"),
    ("Dmat", "D"),
    ("grest", "g"),
    ("Fm", "F_m"),
    ("Rzyx", "R_b^n"),
    ("Tinv", "T_Θ^−1"),
    ("Jinv", "J^−1"),
    ("min_eig", "λ_min"),
    ("max_eig", "λ_max"),
    ("tau_law", "τ"),
    ("fuzzy_Q", "Q"),
    ("nudot_plant", "ν̇_plant"),
];

/// The display forms of a unit's names, for rendering.
#[derive(Debug, Clone, Default)]
pub struct Names<'a> {
    forms: HashMap<&'a str, &'a str>,
    lets: HashMap<&'a str, &'a Let>,
}

impl<'a> Names<'a> {
    /// The declared forms of `unit`'s symbols and `let`s.
    pub fn of(unit: &'a Unit) -> Names<'a> {
        let mut forms = HashMap::new();
        for s in &unit.symbols {
            if let Some(d) = &s.display {
                forms.insert(s.name.as_str(), d.as_str());
            }
        }
        for (n, l) in &unit.lets {
            if let Some(d) = &l.display {
                forms.insert(n.as_str(), d.as_str());
            }
        }
        Names {
            forms,
            lets: unit.lets.iter().map(|(k, v)| (k.as_str(), v)).collect(),
        }
    }
    /// A name: its declared form, else the conventions of [`ident`].
    pub fn ident(&self, name: &str) -> Markup {
        match self
            .forms
            .get(name)
            .and_then(|f| DisplayForm::parse(f).ok())
        {
            Some(f) => display_form(&f, name),
            None => ident(name),
        }
    }
    /// The definition `name` stands for, if it is a `let`.
    pub fn definition(&self, name: &str) -> Option<&'a Let> {
        self.lets.get(name).copied()
    }
    /// A called function's name: a `let` function as a name, a model builtin in its form
    /// (with a "printed" superscript for `_printed`), any other builtin as a function name.
    fn function(&self, f: &str) -> Markup {
        if self.lets.contains_key(f) {
            return self.ident(f);
        }
        let (stem, printed) = match f.strip_suffix("_printed") {
            Some(s) => (s, true),
            None => (f, false),
        };
        match BUILTIN_FORMS.iter().find(|(k, _)| *k == stem) {
            Some((_, form)) => {
                let mut d = DisplayForm::parse(form).expect("builtin forms parse");
                if printed {
                    d.sup = Some("printed".into());
                }
                display_form(&d, f)
            }
            None => html! { mi data-fn=(f) { (f) } },
        }
    }
}

/// The words in `<mi>` elements of rendered MathML that no declaration chose: elements of more
/// than one letter outside a `data-display` form and without `data-fn` (a function name).
///
/// # Example
/// ```
/// use hauv_report::verify::mathml::undeclared_words;
/// assert_eq!(undeclared_words("<mi>x</mi><mi mathvariant=\"normal\">Fstar</mi>"), vec!["Fstar"]);
/// assert!(undeclared_words("<mrow data-display=\"F\"><mi>F</mi></mrow><mi data-fn=\"trace\">trace</mi>").is_empty());
/// ```
pub fn undeclared_words(markup: &str) -> Vec<String> {
    let mut out = Vec::new();
    // depth inside data-display mrows (they nest only as whole forms)
    let mut rest = markup;
    let mut display_depth = 0usize;
    while let Some(i) = rest.find('<') {
        rest = &rest[i..];
        let end = rest.find('>').map_or(rest.len(), |e| e + 1);
        let tag = &rest[..end];
        if tag.starts_with("<mrow") {
            if display_depth > 0 || tag.contains("data-display") {
                display_depth += 1;
            }
        } else if tag.starts_with("</mrow") {
            display_depth = display_depth.saturating_sub(1);
        } else if tag.starts_with("<mi") && !tag.contains("data-fn") && display_depth == 0 {
            let body = &rest[end..];
            let text = &body[..body.find("</mi>").unwrap_or(body.len())];
            if letters(text) > 1 {
                out.push(text.to_string());
            }
        }
        rest = &rest[end..];
    }
    out
}

/// An identifier: `base_sub`, or `base` followed by digits.
///
/// # Example
/// ```
/// let m = hauv_report::verify::mathml::ident("eps_b").into_string();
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
fn at(e: &Expr, min: u8, n: &Names) -> Markup {
    let m = expr_in(e, n);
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
/// let m = hauv_report::verify::mathml::expr(&unit.claims[0].printed.relation.terms[0]).into_string();
/// assert!(m.contains("∧"), "{m}"); // x ^ y is the cross product
/// ```
pub fn expr(e: &Expr) -> Markup {
    expr_in(e, &Names::default())
}

/// An expression with the display forms of `names`.
pub fn expr_in(e: &Expr, n: &Names) -> Markup {
    match e {
        Expr::Num(x, _, _) => html! { mn { (number(*x)) } },
        Expr::Var(v, _) => n.ident(v),
        Expr::Neg(a, _) => html! { mrow { mo { "−" } (at(a, 3, n)) } },
        Expr::Transpose(a, _) => html! { msup { (at(a, 4, n)) mi mathvariant="normal" { "T" } } },
        Expr::Bin(op, a, b, _) => match op {
            Op::Add => html! { mrow { (at(a, 1, n)) mo { "+" } (at(b, 1, n)) } },
            Op::Sub => html! { mrow { (at(a, 1, n)) mo { "−" } (at(b, 2, n)) } },
            Op::Mul => html! { mrow { (at(a, 2, n)) mo { "\u{2062}" } (at(b, 3, n)) } },
            Op::Cross => html! { mrow { (at(a, 3, n)) mo { "∧" } (at(b, 3, n)) } },
            Op::Div => html! { mfrac { (expr_in(a, n)) (expr_in(b, n)) } },
        },
        Expr::Index(a, idx, _) => html! {
            msub {
                (at(a, 4, n))
                mrow {
                    @for (k, i) in idx.iter().enumerate() {
                        @if k > 0 { mo { "," } }
                        (expr_in(i, n))
                    }
                }
            }
        },
        Expr::Matrix(rows, _) => html! {
            mrow {
                mo { "[" }
                mtable {
                    @for r in rows {
                        mtr { @for x in r { mtd { (expr_in(x, n)) } } }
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
                    mrow { (n.ident(var)) mo { "=" } (expr_in(from, n)) }
                    (expr_in(to, n))
                }
                (at(body, 2, n))
            }
        },
        Expr::Call(f, args, _) => call(f, args, e, n),
    }
}

fn call(f: &str, args: &[Expr], whole: &Expr, n: &Names) -> Markup {
    let one = args.len() == 1;
    match f {
        "ddt" if one => match dotted(whole) {
            Some((k, v)) => {
                let accent = ["", "˙", "¨", "⃛"][k];
                html! { mover accent="true" { (n.ident(v)) mo { (accent) } } }
            }
            None => html! {
                mrow { mfrac { mi { "d" } mrow { mi { "d" } mi { "t" } } } (paren(expr_in(&args[0], n))) }
            },
        },
        "inv" if one => html! { msup { (at(&args[0], 4, n)) mrow { mo { "−" } mn { "1" } } } },
        "sqrt" if one => html! { msqrt { (expr_in(&args[0], n)) } },
        "abs" if one => html! { mrow { mo { "|" } (expr_in(&args[0], n)) mo { "|" } } },
        "norm" if one => html! { mrow { mo { "‖" } (expr_in(&args[0], n)) mo { "‖" } } },
        "pow" if args.len() == 2 => html! { msup { (at(&args[0], 4, n)) (expr(&args[1])) } },
        "I" if one => html! { msub { mi { "I" } (expr_in(&args[0], n)) } },
        "par" if one => expr_in(&args[0], n),
        "cross" if args.len() == 2 => {
            html! { mrow { (at(&args[0], 3, n)) mo { "∧" } (at(&args[1], 3, n)) } }
        }
        _ => html! {
            mrow {
                (n.function(f))
                mo { "(" }
                @for (k, a) in args.iter().enumerate() {
                    @if k > 0 { mo { "," } }
                    (expr_in(a, n))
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
/// let m = hauv_report::verify::mathml::relation(&unit.claims[0].printed.relation).into_string();
/// assert!(m.starts_with("<math") && m.contains("<mo>=</mo>"));
/// ```
pub fn relation(r: &Relation) -> Markup {
    relation_in(r, &Names::default())
}

/// A relation as a block `<math>` element, with the display forms of `names`.
pub fn relation_in(r: &Relation, n: &Names) -> Markup {
    html! {
        math display="block" {
            mrow {
                (expr_in(&r.terms[0], n))
                @for (k, t) in r.terms[1..].iter().enumerate() {
                    mo { (rel(r.rels[k])) }
                    (expr_in(t, n))
                }
            }
        }
    }
}

/// What the terms of a relation that are only a name stand for, one level down: for each
/// side that is a `let` (or a call of a `let` function), `NAME ≔ definition` as a block
/// `<math>`.
pub fn stands_for(r: &Relation, n: &Names) -> Vec<Markup> {
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for t in &r.terms {
        let (name, lhs) = match t {
            Expr::Var(v, _) => (v.as_str(), None),
            Expr::Call(f, _, _) => (f.as_str(), Some(f.as_str())),
            _ => continue,
        };
        let Some(def) = n.definition(name) else {
            continue;
        };
        if seen.contains(&name) {
            continue;
        }
        seen.push(name);
        let head = match lhs {
            None => n.ident(name),
            Some(f) => html! {
                mrow {
                    (n.ident(f)) mo { "(" }
                    @for (k, p) in def.params.iter().enumerate() {
                        @if k > 0 { mo { "," } }
                        (n.ident(p))
                    }
                    mo { ")" }
                }
            },
        };
        out.push(html! {
            math display="block" { mrow { (head) mo { "≔" } (expr_in(&def.body, n)) } }
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn render(src: &str) -> String {
        expr(&hauv_verify::parse_expr("t.hauv", src).unwrap()).into_string()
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

    #[test]
    fn display_forms_parse_and_render_each_shape() {
        // the length limit is 64 characters, inclusive
        assert!(DisplayForm::parse(&"x".repeat(64)).is_ok());
        assert!(DisplayForm::parse(&"x".repeat(65)).is_err());
        for bad in [" a", "a ", "a_ b", "a^b ", "a^b^c", "a__b", "^a"] {
            assert!(DisplayForm::parse(bad).is_err(), "{bad:?}");
        }
        let r = |f: &str| display_form(&DisplayForm::parse(f).unwrap(), "n").into_string();
        assert_eq!(r("x"), "<mrow data-display=\"n\"><mi>x</mi></mrow>");
        assert_eq!(
            r("Ab"),
            "<mrow data-display=\"n\"><mi mathvariant=\"normal\">Ab</mi></mrow>"
        );
        assert_eq!(
            r("T_act^printed"),
            "<mrow data-display=\"n\"><msubsup><mi>T</mi><mi mathvariant=\"normal\">act</mi><mi mathvariant=\"normal\">printed</mi></msubsup></mrow>"
        );
        // a combining dot is no letter: ε̇ is one letter, set italic like any symbol
        assert_eq!(r("ε̇"), "<mrow data-display=\"n\"><mi>ε̇</mi></mrow>");
        assert_eq!(letters("ε̇12"), 1);
    }

    #[test]
    fn undeclared_words_look_inside_and_after_declared_forms() {
        // a word inside a declared form (even in a nested mrow) is declared; after the form
        // closes, the next word is not
        let m = "<mrow data-display=\"a\"><mrow><mi>ab</mi></mrow><mi>cd</mi></mrow><mi>ef</mi>\
                 <mrow><mi>gh</mi></mrow><mi data-fn=\"tr\">tr</mi><mi>x</mi><mi>x1</mi>";
        assert_eq!(undeclared_words(m), vec!["ef", "gh"]);
        // an unclosed tag at the end is not a panic
        assert_eq!(undeclared_words("<mi>ab"), vec!["ab"]);
        assert!(undeclared_words("<mi").is_empty());
    }

    #[test]
    fn names_use_declared_forms_and_builtins_theirs() {
        let unit = hauv_verify::load_text(
            "n.hauv",
            "symbol q display \"q_0\" : vec3 in [-1, 1]\nlet Ab display \"A^b\" = q + q\nlet two(u) = u + u\nclaim c \"c\": Ab = Ab = two(q)\n",
        )
        .unwrap();
        let n = Names::of(&unit);
        assert!(n.ident("q").into_string().contains("data-display=\"q\""));
        assert!(n.ident("Ab").into_string().contains("<msup>"));
        assert_eq!(n.ident("eps_b").into_string(), ident("eps_b").into_string());
        assert!(n.definition("Ab").is_some() && n.definition("q").is_none());
        let f = |name: &str| n.function(name).into_string();
        assert!(f("MRB_printed").contains("<mi mathvariant=\"normal\">printed</mi>"));
        assert!(f("MRB").contains("data-display=\"MRB\"") && !f("MRB").contains("printed"));
        assert_eq!(f("trace"), "<mi data-fn=\"trace\">trace</mi>");
        assert!(f("two").contains("<mi mathvariant=\"normal\">two</mi>"));
        // a chain names a definition once, with its parameters
        let r = &unit.claims[0].printed.relation;
        let defs: Vec<String> = stands_for(r, &n)
            .into_iter()
            .map(|m| m.into_string())
            .collect();
        assert_eq!(defs.len(), 2, "{defs:?}");
        assert!(
            defs[1].contains("<mo>(</mo><mi>u</mi><mo>)</mo></mrow><mo>≔</mo>"),
            "{}",
            defs[1]
        );
    }

    #[test]
    fn builtins_with_a_notation_render_it_only_at_their_arity() {
        for (src, has) in [
            (
                "inv(M)",
                "<msup><mi>M</mi><mrow><mo>−</mo><mn>1</mn></mrow></msup>",
            ),
            ("sqrt(a)", "<msqrt><mi>a</mi></msqrt>"),
            ("abs(a)", "<mo>|</mo><mi>a</mi><mo>|</mo>"),
            ("norm(a)", "<mo>‖</mo><mi>a</mi><mo>‖</mo>"),
            ("pow(a, 3)", "<msup><mi>a</mi><mn>3</mn></msup>"),
            ("I(3)", "<msub><mi>I</mi><mn>3</mn></msub>"),
            ("cross(a, b)", "<mi>a</mi><mo>∧</mo><mi>b</mi>"),
        ] {
            assert!(render(src).contains(has), "{src}: {}", render(src));
        }
        assert_eq!(render("par(m_s)"), render("m_s"));
        // at another arity they are plain function names
        for src in [
            "inv(M, N)",
            "sqrt(a, b)",
            "abs(a, b)",
            "norm(a, b)",
            "pow(a)",
            "I(3, 4)",
            "par(a, b)",
            "cross(a)",
            "ddt(a, b)",
        ] {
            let r = render(src);
            assert!(
                r.contains("data-fn=") && r.contains("<mo>(</mo>"),
                "{src}: {r}"
            );
        }
    }
}
