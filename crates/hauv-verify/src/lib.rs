//! # hauv-verify — the derivation checker
//!
//! The paper's displayed equations, transcribed step by step in a small text format
//! (`derivations/*.hauv` for Sections II–III, `proofs/*.hauv` for Section IV), evaluated at
//! random points with **exact time derivatives**, with a verdict per claim *as printed* and,
//! where that fails, for a corrected form.
//!
//! ## The language
//!
//! ```text
//! symbol r   : vec3 varying in ball(0.5)      # a time-varying 3-vector, |r| ≤ 0.5
//! symbol m   : scalar varying in [20, 40] rates [-0.02, 0.02]
//! symbol K   : mat6 in diag(0.1, 5)           # also spd(a, b), sym(r), box([..], [..])
//! let v_g = v + w ^ r                          # ^ (or ∧) is the cross product
//! let Sp(x) display "S^printed" = [0, -x[1], x[2]; x[1], 0, -x[3]; -x[2], x[3], 0]   # 1-based
//! symbol epsd display "ε̇" : vec4              # how the report writes a name
//! claim S.cross "Sec. II": Sp(x) * y = x ^ y
//!   reading "name" with r const: …             # an alternative reading of the printed text
//!   corrected: S(x) * y = x ^ y
//!   because "the printed matrix swaps x1 and x3"
//! ```
//!
//! Operators: `+ - * /` (matrix product, or by a scalar), `^`/`∧` (cross; `a ^ b ^ c` is
//! rejected as ambiguous), postfix `'` (transpose), `x[i]`, `M[i, j]`, block matrices
//! `[A, B; C, D]`, `sum(i = 1..6, …)`, `ddt(e)` (exact time derivative, nested up to three
//! times), and the builtins listed in [`builtins::BUILTINS`], which include the vehicle model of
//! `hauv-model`. Relations: `=`, `<=`, `>=`, `<`, `>`; a chain `a = b = c` checks each link.
//! Claim clauses: `with x const` (x does not vary), `with ddt(x) = e` (impose a rate),
//! `assume rel`, `reading "…": rel`, `corrected: rel`, `because "…"`, `note "…"`,
//! `uses id, …` (the steps the argument rests on), `evidence LEVEL "why"` (what the verdict
//! rests on: `independent`, `consistency`, `generic`, `by-construction`; see [`evidence`]),
//! `refuted_by id` (a certified witness that contradicts the claim: [`witness`]).
//! Verdicts are `holds`, `fails` and `inconclusive` ([`check`] has the one rule).
//! `display "FORM"` after a symbol's or a `let`'s name is how the HTML report writes it:
//! `BASE`, `BASE_SUB`, `BASE^SUP` or `BASE_SUB^SUP` in plain Unicode ([`display::DisplayForm`];
//! `T_act^printed`, `F^*`, `ε̇`); without one a name is rendered by the conventions of
//! `hauv_report::verify::mathml::ident` (`eps_b` → ε_b), and a test there checks that no
//! name of the transcription comes out as a word.
//!
//! **Exact mode** ([`exact`]): every claim is also evaluated in prime fields
//! $\mathrm{GF}(p)$, a random prime $p \in [2^{60}, 2^{61})$ at every point — derivatives as
//! exact Taylor series, angles as exact points of the unit circle, the model's own generic
//! code on field elements — and a rational identity is `certified` with an error bound
//! (Schwartz–Zippel, plus the chance that the prime divides the claim's integers), or
//! `refuted-exactly`.
//!
//! **Reports**: [`Report`] is data — the verdicts, [`Report::tally`]'s counts and
//! [`Report::json`] (`--json`). Its text table, Markdown, and HTML page with the equations in
//! MathML are rendered by `hauv_report::verify`, with the layout of the project's other pages.
//!
//! Sampling: each time-varying symbol gets a value in its domain and random first to third
//! derivatives, i.e. a random smooth trajectory through that value; `ddt` is evaluated by
//! propagating these Taylor jets (`num_dual::Dual3_64`). The tolerance is described in
//! [`check`].
//!
//! # Example
//! ```
//! let unit = hauv_verify::load_text("t.hauv", "
//!     symbol a : vec3 varying
//!     symbol b : vec3 varying
//!     claim leibniz \"product rule\": ddt(a ^ b) = ddt(a) ^ b + a ^ ddt(b)
//!     claim wrong \"perturbed\": ddt(a ^ b) = ddt(a) ^ b
//! ").unwrap();
//! let prog = hauv_verify::Program { units: vec![unit] };
//! let report = hauv_verify::run(&prog, &hauv_verify::Settings { samples: 200, ..Default::default() }, &[]);
//! use hauv_verify::Verdict;
//! assert_eq!(report.claims[0].verdict(), Verdict::Holds);
//! assert_eq!(report.claims[1].verdict(), Verdict::Fails);
//! ```
#![warn(missing_docs)]

pub mod ast;
pub mod builtins;
pub mod check;
mod ddt_order;
pub mod display;
#[doc(hidden)]
pub mod doc_fixture;
mod error;
pub mod eval;
pub mod evidence;
pub mod exact;
pub mod gap;
mod lexer;
pub mod limits;
pub mod matrix;
mod parser;
pub mod program;
pub mod report;
pub mod sample;
mod search;
pub mod tally;
pub mod value;
pub mod verdict;
pub mod witness;

pub use check::{FAIL, FloatResult, MAX_REJECTED, MIN_VALID, Outcome, Settings, TOL};
pub use error::{Pos, VerifyError};
pub use lexer::{decimal_is_exact, decimal_parts};
pub use parser::{parse_expr, parse_file};
pub use program::{BUILTIN_FILES, Program, Unit, builtin, load_dirs, load_text, load_texts};
pub use report::{ClaimReport, Report, run};
pub use tally::Tally;
pub use verdict::{Form, FormResult, Verdict};
