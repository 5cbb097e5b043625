//! The HTML report of `hauv verify --html`: one self-contained page (no script, no network),
//! each claim's forms rendered as MathML from the parsed expressions, with the float and
//! exact verdicts, the evidence level, the minimised counterexample and the errata, in the
//! layout of [`crate::page`].

use super::mathml::{Names, relation_in, stands_for};
use super::text::sci;
use hauv_verify::ast::Claim;
use hauv_verify::check::Outcome;
use hauv_verify::exact::ExactVerdict;
use hauv_verify::program::{Program, Unit};
use hauv_verify::verdict::{Form, FormResult, RuleText};
use hauv_verify::{ClaimReport, Report};
use maud::{Markup, html};

/// The checker's page's own rules, after [`crate::page::BASE_STYLE`]: a claim per card, verdict
/// colours, equations set large.
const STYLE: &str = "
body { max-width: 72rem; margin: 2rem auto; }
h1 { font-size: 1.6rem; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2rem; margin-top: 2.5rem; }
section.claim { border: 1px solid #ddd; border-radius: 6px; padding: .6rem 1rem; margin: 1rem 0; }
section.claim h3 { margin: .2rem 0 .4rem; font-size: 1.1rem; } .eq { color: #555; font-weight: normal; }
.stands-for { color: #444; font-size: .9rem; margin-left: 1.5rem; }
.form h4 { margin: .4rem 0 0; font-size: .85rem; color: #555; text-transform: uppercase; letter-spacing: .04em; }
math[display=block] { margin: .3rem 0 .6rem 1rem; font-size: 1.15rem; overflow-x: auto; overflow-y: hidden; }
table { font-size: .9rem; } td, th { border-color: #ddd; padding: .2rem .5rem; }
.holds, .certified { color: #116611; font-weight: 600; } .fails, .refuted-exactly { color: #aa1111; font-weight: 600; }
.inconclusive, .undecided, .inexact-input, .not-certifiable { color: #996600; font-weight: 600; } .not-rational, .not-applicable { color: #666; }
dl { display: grid; grid-template-columns: max-content auto; gap: .15rem .8rem; font-size: .9rem; } dt { color: #555; }
ul.counts li { margin: .1rem 0; }
";

fn form_name(form: &Form) -> String {
    match form {
        Form::Printed => "as printed".into(),
        Form::Corrected => "corrected".into(),
        Form::Reading(name) => format!("reading “{name}”"),
    }
}

/// One claim's section: each form in the paper's symbols (the declared display forms of its
/// file), and under a form whose side is only a name, what that name stands for.
fn claim_section(c: &ClaimReport, ast: Option<(&Unit, &Claim)>) -> Markup {
    let forms = ast
        .map(|a| hauv_verify::check::variants(a.1))
        .unwrap_or_default();
    let names = ast.map(|a| Names::of(a.0)).unwrap_or_default();
    html! {
        section.claim id={ "claim-" (c.id) } data-verdict=(c.verdict()) data-exact=(c.printed.exact.verdict.name()) {
            h3 { code { (c.id) } " " span.eq { "— " (c.equation) } }
            @for v in &forms {
                div.form {
                    h4 { (form_name(&v.form)) }
                    (relation_in(&v.relation, &names))
                    @let defs = stands_for(&v.relation, &names);
                    @if !defs.is_empty() {
                        div.stands-for { @for d in defs { (d) } }
                    }
                }
            }
            table.verdicts {
                tr { th { "form" } th { "on float samples" } th { "residual" } th { "rejected" } th { "exact (random primes)" } th { "error bound" } th { "points" } }
                @for FormResult { form, float: f, exact: x } in c.forms() {
                    tr {
                        td { (form_name(form)) }
                        td { span class=(f.outcome.name()) { (f.outcome.name()) } }
                        td { (sci(f.residual)) }
                        td { (f.rejected) }
                        td { span class=(x.verdict.name()) { (x.verdict.name()) } }
                        td { (x.bound_text()) }
                        td { (x.points) }
                    }
                }
            }
            dl {
                dt { "verdict" } dd { span class=(c.printed.float.outcome.name()) { (c.verdict()) } }
                dt { "evidence" } dd {
                    (c.evidence_name())
                    @if let Some(r) = c.declared.as_ref().and_then(|d| d.1.as_ref()) { " — " (r) }
                }
                @if let Some(ce) = &c.printed.float.counterexample {
                    dt { "counterexample (printed form)" } dd { code { (ce) } }
                }
                @for f in c.forms() {
                    @if let Some(r) = &f.exact.reason {
                        dt { "exact, " (form_name(&f.form)) } dd { (r) }
                    }
                }
                @let note = c.full_note();
                @if !note.is_empty() { dt { "note" } dd { (note) } }
                @let disagree = c.disagreements();
                @if !disagree.is_empty() { dt { "float vs exact" } dd { (disagree.join("; ")) } }
                dt { "transcribed at" } dd { code { (c.location) } }
            }
        }
    }
}

/// The errata list: each claim that fails as printed, with its fix.
fn errata(report: &Report, prog: &Program) -> Markup {
    let ast = |id: &str| prog.claims().find(|(_, c)| c.id == id);
    html! {
        section #errata {
            h2 { "Errata" }
            p { "What fails as printed under every reading, and the form that holds." }
            ol {
                @for c in report.claims.iter().filter(|c| c.fails()) {
                    li.erratum {
                        a href={ "#claim-" (c.id) } { code { (c.id) } } " — " (c.equation) ": "
                        span.fails { "fails" }
                        " (residual " (sci(c.printed.float.residual)) ", exact: " (c.printed.exact.verdict.name()) ")"
                        @if let Some(b) = &c.because { ". Fix: " (b) }
                        @if let (Some(v), Some((unit, cl))) = (&c.corrected, ast(&c.id)) {
                            @if let Some(cv) = &cl.corrected {
                                " Corrected form (" span class=(v.float.outcome.name()) { (v.float.outcome.name()) }
                                ", exact: " (v.exact.verdict.name())
                                "):"
                                (relation_in(&cv.relation, &Names::of(unit)))
                            }
                        }
                    }
                }
            }
        }
    }
}

/// The page.
///
/// # Example
/// ```
/// const SRC: &str = "
/// symbol x : vec3 in [-2, 2]
/// symbol y : vec3 in [-2, 2]
/// let Sp(a) = [0, -a[1], a[2]; a[1], 0, -a[3]; -a[2], a[3], 0]
/// claim S.cross \"x∧y = S(x)y\": Sp(x) * y = x ^ y
///   evidence independent \"the printed matrix against the cross product\"
///   corrected: S(x) * y = x ^ y
///   because \"the printed matrix swaps x1 and x3\"
/// claim jacobi \"a triple product\": x ^ (y ^ x) = (x' * x) * y - (x' * y) * x
/// ";
/// let prog = hauv_verify::load_texts(&[("t.hauv", SRC)]).unwrap();
/// let report = hauv_verify::report::run(&prog, &hauv_verify::Settings { samples: 200, ..Default::default() }, &[]);
/// let page = hauv_report::verify::html(&report, &prog);
/// assert!(page.contains("<math") && page.contains("S.cross"));
/// assert!(!page.contains("<script")); // self-contained, no script
/// ```
pub fn html(report: &Report, prog: &Program) -> String {
    let t = report.tally();
    let certified = t.exact_count(ExactVerdict::Certified);
    let refuted = t.exact_count(ExactVerdict::RefutedExactly);
    let (fails, reading) = (t.fails, t.holds_under_reading);
    // the page counts the printed form's float outcome alone (the tally's `holds` also
    // excludes what rests on a failing step, its `inconclusive` what a certificate refutes)
    let outcome = |o: Outcome| {
        let printed = |c: &&ClaimReport| c.printed.float.outcome == o;
        report.claims.iter().filter(printed).count()
    };
    let (holds, inconclusive) = (outcome(Outcome::Holds), outcome(Outcome::Inconclusive));
    let ast = |id: &str| prog.claims().find(|(_, c)| c.id == id);
    let rule = RuleText::new();
    let body = html! {
                header {
                    h1 { "Verification report — Caiti & Calabrò, " em { "Control-oriented modelling of a hybrid AUV" } }
                    p { "Generated by " code { "hauv verify" } ": " (report.settings.samples) " float samples per claim, seed " (report.settings.seed) "." }
                }
                section #summary {
                    h2 { "Summary" }
                    ul.counts {
                        li #count-claims { (report.claims.len()) " claims" }
                        li #count-certified { span.certified { (certified) } " certified exactly (printed form)" }
                        li #count-refuted { span.refuted-exactly { (refuted) } " refuted exactly" }
                        li #count-holds { span.holds { (holds) } " hold on the float samples" }
                        li #count-reading { (reading) " hold under another reading of the printed text" }
                        li #count-fails { span.fails { (fails) } " fail as printed" }
                        li #count-inconclusive { span.inconclusive { (inconclusive) } " inconclusive" }
                    }
                    pre { (super::summary(report)) }
                    h3 { "How to read it" }
                    p {
                        "Each claim is evaluated at random points with exact time derivatives (Taylor jets). "
                        strong { "On float samples" } ": a sample fails beyond a relative residual of " (rule.fail) "; a claim "
                        em { "fails" } " if one does, is " em { "inconclusive" } " when too many samples were rejected, too few were valid, or a strict inequality tied within rounding, and "
                        em { "holds" } " otherwise. "
                        strong { "Exact" } ": the claim is evaluated in prime fields GF(p), a fresh random prime p of " (rule.primes) " at every point, derivatives included; an identity that holds at every field point tried is "
                        em { "certified" } " with a bound on the chance that a false one passes (Schwartz–Zippel, plus the chance that the prime divides the claim's integers); "
                        em { "refuted-exactly" } " when a point violates it; " em { "not-rational" } " when it uses an operation with no meaning in the field (named); "
                        em { "not-applicable" } " for inequalities; " em { "not-certifiable" } " when the claim's integers are too large for any bound. Names are set in the paper's symbols as each file declares them (" code { "display" } "); under a side that is only a name, ≔ shows what it stands for. Domains (balls, intervals, assumptions) do not apply in the field: a rational identity that holds on an open set holds everywhere."
                    }
                    p {
                        strong { "Evidence" } ": " em { "independent" } " — two different computations agree; "
                        em { "consistency" } " — a step against its own definition or a rule the jet arithmetic executes; "
                        em { "generic" } " — true for any model of that shape; "
                        em { "by-construction" } " — cannot fail (also forced when both sides are identical after expanding the definitions)."
                    }
                }
                (errata(report, prog))
                main #claims {
                    h2 { "Claims" }
                    @for c in &report.claims {
                        (claim_section(c, ast(&c.id)))
                    }
                }
    };
    crate::page::page("verification report", STYLE, body)
}
