//! The Markdown report of `hauv verify --report`: the rule the verdicts follow, the table,
//! the errata (what fails as printed, with its counterexample and fix) and the quasi-static
//! gap.

use super::text::{sci, table};
use hauv_verify::Report;
use hauv_verify::check::Outcome;
use hauv_verify::exact::ExactVerdict;
use hauv_verify::verdict::RuleText;

/// The errata section: every claim that fails as printed, with its counterexample and fix.
///
/// # Example
/// ```
/// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
/// let e = hauv_report::verify::errata(&report);
/// assert!(e.contains("S.cross") && !e.contains("jacobi")); // only what fails as printed
/// ```
pub fn errata(report: &Report) -> String {
    let mut out = String::from(
        "## Errata\n\nWhat fails as printed, found by the checker (`hauv verify`), and the form that holds.\n\n",
    );
    for c in report
        .claims
        .iter()
        .filter(|c| !c.printed.holds() || !c.rests_on_failing.is_empty())
    {
        out.push_str(&format!(
            "### `{}` — {}\n\n",
            md_text(&c.id),
            md_text(&c.equation)
        ));
        out.push_str(&format!(
            "- Evidence: **{}**{}.\n",
            c.evidence_name(),
            c.declared
                .as_ref()
                .and_then(|d| d.1.as_ref())
                .map(|r| format!(" — {r}"))
                .unwrap_or_default()
        ));
        if let Some((w, Ok(why))) = &c.certificate {
            out.push_str(&format!(
                "- As printed: **fails (refuted by certificate)** — by `{}`: {}. (On the float samples: {}{}.)\n",
                md_text(w),
                md_text(why),
                c.printed.float.outcome.name(),
                c.printed
                    .float
                    .reason
                    .as_deref()
                    .map(|r| format!(", {r}"))
                    .unwrap_or_default()
            ));
        } else if c.printed.float.outcome == Outcome::Inconclusive {
            out.push_str(&format!(
                "- As printed: **inconclusive** — {}.\n",
                c.printed.float.reason.as_deref().unwrap_or("?")
            ));
        } else if c.printed.holds() {
            out.push_str(&format!(
                "- As printed: no sample violates it, but its argument uses {}, which fails as printed: not established.\n",
                c.rests_on_failing.join(", ")
            ));
        } else {
            out.push_str(&format!(
                "- As printed: **fails** (relative residual {}{}), e.g. at {}.\n",
                sci(c.printed.float.residual),
                c.printed
                    .float
                    .link
                    .map(|k| format!(", step {} of the chain", k + 1))
                    .unwrap_or_default(),
                c.printed.float.counterexample.as_deref().unwrap_or("?")
            ));
        }
        let x = &c.printed.exact;
        if x.verdict.qualifies() {
            out.push_str(&format!(
                "- Exact (random primes): **{}**{}.\n",
                x.verdict.name(),
                x.reason
                    .as_ref()
                    .map(|r| format!(" — {r}"))
                    .unwrap_or_default()
            ));
        }
        if let Some(r) = c.holding_reading() {
            out.push_str(&format!(
                "- Holds under the reading *{}*.\n",
                md_text(&r.form.to_string())
            ));
        }
        match (&c.corrected, &c.because) {
            (Some(v), b) => out.push_str(&format!(
                "- Corrected form: **{}**{}{}.\n",
                v.float.outcome.name(),
                Some(&v.exact)
                    .filter(|x| x.verdict == ExactVerdict::Certified)
                    .map(|x| format!(", certified exactly (error bound {})", x.bound_text()))
                    .unwrap_or_default(),
                b.as_ref()
                    .map(|b| format!(" — {}", md_text(b)))
                    .unwrap_or_default()
            )),
            (None, _) if c.holding_reading().is_none() => {
                out.push_str("- No corrected form recorded.\n")
            }
            _ => {}
        }
        out.push_str(&format!("- Transcribed at `{}`.\n\n", c.location));
    }
    out
}

/// A complete Markdown report: table, errata and the quasi-static gap.
///
/// # Example
/// ```
/// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
/// let md = hauv_report::verify::markdown(&report);
/// assert!(md.starts_with('#') && md.contains("## Errata"));
/// assert!(!md.contains("quasi-static gap")); // only with Report::with_quasi_static_gap
/// ```
pub fn markdown(report: &Report) -> String {
    let mut out = String::from(
        "# Verification report — Caiti & Calabrò, *Control-oriented modelling of a hybrid AUV*\n\n",
    );
    let RuleText {
        fail,
        tol,
        max_rejected,
        min_valid,
        primes,
    } = RuleText::new();
    out.push_str(&format!("Generated by `hauv verify`. Each claim is evaluated at random points with exact time derivatives (Taylor jets); `residual` is the largest relative residual |lhs − rhs| / (magnitude of the terms), or for an inequality the largest (lhs − rhs) / magnitude. A sample fails only beyond {fail}; at most {tol} it passes, in between it is marginal and counts as passing; a strict inequality within [−{tol}, {fail}] is a tie. A claim **fails** if a sample fails; it is **inconclusive** if no sample fails but more than {max_rejected} of the samples were rejected (evaluation error, NaN, overflow), fewer than {min_valid} were valid, or a strict inequality tied; otherwise it **holds**. `rej.` counts rejected samples (those outside an `assume` are excluded, not rejected). `evidence` says what a verdict rests on: *independent* (two different computations agree), *consistency* (a step against its own definition or a rule the jet arithmetic executes), *generic* (true for any model of that shape), *by-construction* (cannot fail; also forced when the lint finds both sides identical after expanding the lets). `exact` is the verdict of exact mode: the claim evaluated in prime fields GF(p), a fresh random prime p of {primes} at every point, with exact Taylor series for the derivatives and exact points of the unit circle for the angles; *certified* when it holds at every field point tried, with a bound on the probability that a false identity passes them all (`bound`: the Schwartz–Zippel bound from a degree bound the checker computes, plus the chance that the prime divides the difference's integers, from a bound on their size), *refuted-exactly* when a point violates it, *not-rational* when the evaluation uses an operation with no meaning in the field (a square root, exp, abs, a comparison, the sine of a value that is not a sampled angle, …), *not-applicable* for inequalities, equality assumptions and assumptions that no sample satisfies strictly (no interior), *inexact-input* when a violation rests on an entry fixed to a number the field cannot hold (√2, π), which refutes nothing, *not-certifiable* when the integers behind the difference are too large for a random prime to prove anything. Decimal literals are the numbers written (0.1 is 1/10, not its double); the points depend on the claim's text; a bound's exponent is rounded up, towards the weaker statement. Domains do not apply in the field: a rational identity that holds on an open set holds everywhere; symmetric, diagonal and fixed entries are kept.\n\n```\n"));
    // the table verbatim, in a fence longer than any run of backticks a title holds
    let table = table(report);
    let longest = table.split(|ch| ch != '`').map(str::len).max().unwrap_or(0);
    let fence = "`".repeat(longest.max(2) + 1);
    out.truncate(out.len() - "```\n".len());
    out.push_str(&format!("{fence}\n{table}{fence}\n\n"));
    out.push_str(&errata(report));
    let Some(gap) = &report.gap else {
        return out;
    };
    out.push_str("## The quasi-static gap\n\nEq. 2–5 keep only the quasi-static ε̇ terms. Against the exact rigid body of hull + battery + ballast water (`hauv-model`'s corrected form, proven against the momentum rate), the ε̇-dependent force differs by the amounts below, at random states (|v| ≤ 2 m/s, |ω| ≤ 0.5 rad/s) and actuator rates as a fraction of Fòlaga's limits (0.0007 m/s, 0.020 kg/s):\n\n| rate / limit | max \\|ṙ_g\\| [m/s] | max \\|(T_printed − T_exact) ε̇\\| force [N] | moment [N·m] | max \\|T_exact ε̇\\| [N] |\n|---:|---:|---:|---:|---:|\n");
    for r in gap {
        out.push_str(&format!(
            "| {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |\n",
            r.fraction, r.rg_dot, r.gap_force, r.gap_moment, r.exact_force
        ));
    }
    out
}

/// User text (a claim's title, reading, reason) for Markdown outside code: `&`, `<` and `>`
/// as entities, so that a title cannot inject HTML into a rendered report.
fn md_text(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}
