//! The plain-text table `hauv verify` prints, and the report's counts in words.

use hauv_verify::exact::ExactVerdict;
use hauv_verify::{Report, Tally};

/// A residual for the table: `-` when no sample was valid (residuals are finite otherwise:
/// a non-finite score rejects its sample).
pub(crate) fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1e}")
    } else {
        "-".into()
    }
}

/// `s` cut to `n` characters, the last an ellipsis.
fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(n - 1).collect::<String>())
    }
}

/// The table `hauv verify` prints: a line per claim, then [`summary`].
///
/// # Example
/// ```
/// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
/// let t = hauv_report::verify::table(&report);
/// assert!(t.contains("S.cross") && t.contains("jacobi"));
/// ```
pub fn table(report: &Report) -> String {
    let mut out = format!(
        "{:<20} {:<16} {:<34} {:>9} {:>5}  {:<15}  {:<16} {:>8}  {:<12}  {}\n",
        "claim",
        "equation",
        "as printed",
        "residual",
        "rej.",
        "evidence",
        "exact (printed)",
        "bound",
        "corrected",
        "counterexample (printed form)"
    );
    for c in &report.claims {
        out.push_str(&format!(
            "{:<20} {:<16} {:<34} {:>9} {:>5}  {:<15}  {:<16} {:>8}  {:<12}  {}\n",
            c.id,
            shorten(&c.equation, 16),
            shorten(&c.verdict().to_string(), 34),
            sci(c.printed.float.residual),
            c.printed.float.rejected,
            c.evidence_name(),
            c.printed.exact.verdict.name(),
            c.printed.exact.bound_text(),
            c.corrected_verdict().unwrap_or("-"),
            shorten(
                &match &c.certificate {
                    Some((w, Ok(_))) => format!("certificate: {w} (exact null vector or identity)"),
                    _ => c
                        .printed
                        .float
                        .counterexample
                        .clone()
                        .or(c.printed.float.reason.clone())
                        .unwrap_or_default(),
                },
                60
            )
        ));
    }
    out.push('\n');
    out.push_str(&summary(report));
    out
}

/// [`Report::tally`]'s counts in words: verdicts, evidence and exact mode.
///
/// # Example
/// ```
/// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
/// let s = hauv_report::verify::summary(&report);
/// assert!(s.starts_with("2 claims: 1 hold as printed"), "{s}");
/// assert!(s.contains("200 samples each, seed 1"));
/// ```
pub fn summary(report: &Report) -> String {
    let t = report.tally();
    let Tally {
        claims,
        holds,
        holds_under_reading,
        rests_on_failing,
        fails,
        fails_with_holding_correction,
        inconclusive,
        by_evidence,
        undeclared,
        independent_holds,
        independent_fails,
        linted,
        certified_forms,
        wrongly_certified_log2,
        disagree,
        ..
    } = &t;
    let by_level: Vec<String> = by_evidence
        .iter()
        .map(|(name, n)| format!("{n} {name}"))
        .chain(std::iter::once(format!("{undeclared} undeclared")))
        .collect();
    let overall = match wrongly_certified_log2 {
        None => "0".to_string(),
        Some(k) => format!("≤ 2^{k}"),
    };
    let exact = |v: ExactVerdict| t.exact_count(v);
    format!(
        "{claims} claims: {holds} hold as printed, {holds_under_reading} hold under another reading, {rests_on_failing} hold on the samples but rest on a failing step, {fails} fail as printed ({fails_with_holding_correction} of those have a corrected form that holds), {inconclusive} inconclusive; {} samples each, seed {}\n\
         evidence: {}; established by independent evidence: {independent_holds} that hold, {independent_fails} that fail; {linted} claim(s) flagged by the lint (sides identical after expanding lets)\n\
         exact (random primes of [2^60, 2^61), printed forms): {} certified, {} refuted exactly, {} not rational, {} not applicable, {} undecided, {} inexact input, {} not certifiable; all {certified_forms} certified forms together wrongly certified with probability {overall}; float and exact verdicts disagree on {disagree} claim(s)\n",
        report.settings.samples,
        report.settings.seed,
        by_level.join(", "),
        exact(ExactVerdict::Certified),
        exact(ExactVerdict::RefutedExactly),
        exact(ExactVerdict::NotRational),
        exact(ExactVerdict::NotApplicable),
        exact(ExactVerdict::Undecided),
        exact(ExactVerdict::InexactInput),
        exact(ExactVerdict::NotCertifiable),
    )
}
