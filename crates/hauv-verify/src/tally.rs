//! The counts a report states about its claims: how many hold, fail or are inconclusive, on
//! what evidence, and what exact mode made of their printed forms. Data, so that a test can
//! compare a count and a renderer (`hauv_report::verify`) can word it.

use crate::check::Outcome;
use crate::evidence::Evidence;
use crate::exact::ExactVerdict;
use crate::report::{ClaimReport, Report};
use crate::verdict::Verdict;

/// Counts over a [`Report`]'s claims ([`Report::tally`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tally {
    /// Claims checked.
    pub claims: usize,
    /// Verdict [`Verdict::Holds`]: the printed form holds and rests on nothing that fails.
    pub holds: usize,
    /// The printed form fails and another reading of it holds.
    pub holds_under_reading: usize,
    /// The printed form holds on the samples but its argument uses a claim that fails.
    pub rests_on_failing: usize,
    /// The printed form fails under every reading ([`ClaimReport::fails`]).
    pub fails: usize,
    /// Of those, the ones with a corrected form that holds.
    pub fails_with_holding_correction: usize,
    /// Inconclusive on the float samples, and not refuted by a certificate.
    pub inconclusive: usize,
    /// Claims per effective evidence level, in the order of [`Evidence::NAMES`].
    pub by_evidence: Vec<(&'static str, usize)>,
    /// Claims with no evidence level.
    pub undeclared: usize,
    /// Claims that hold, on independent evidence.
    pub independent_holds: usize,
    /// Claims that fail, on independent evidence.
    pub independent_fails: usize,
    /// Claims the lint flagged (sides identical after expanding the `let`s).
    pub linted: usize,
    /// Printed forms per exact verdict, in the order of [`ExactVerdict::ALL`].
    pub exact: Vec<(ExactVerdict, usize)>,
    /// Forms of any kind (printed, readings, corrected) that exact mode certified.
    pub certified_forms: usize,
    /// $\lceil \log_2 \rceil$ of the union bound on the probability that any certified form is
    /// wrongly certified: the worst form's bound times their number. `None` when no form is
    /// certified with a bound (the probability is then 0: nothing is claimed).
    pub wrongly_certified_log2: Option<i64>,
    /// Claims whose float and exact verdicts disagree on some form.
    pub disagree: usize,
}

impl Tally {
    /// The count of printed forms with exact verdict `v`.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// use hauv_verify::exact::ExactVerdict;
    /// let t = report.tally();
    /// // the printed S(x)y is refuted exactly, the triple product certified
    /// assert_eq!(t.exact_count(ExactVerdict::RefutedExactly), 1);
    /// assert_eq!(t.exact_count(ExactVerdict::Certified), 1);
    /// ```
    pub fn exact_count(&self, v: ExactVerdict) -> usize {
        self.exact
            .iter()
            .find(|(w, _)| *w == v)
            .map_or(0, |(_, n)| *n)
    }
}

impl Report {
    /// The counts of [`Tally`].
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let t = report.tally();
    /// assert_eq!((t.claims, t.holds, t.fails, t.fails_with_holding_correction), (2, 1, 1, 1));
    /// assert_eq!(t.rests_on_failing, 0); // jacobi uses no other claim
    /// // S.cross declares independent evidence and fails; jacobi, which holds, declares none
    /// assert_eq!((t.independent_fails, t.independent_holds, t.undeclared), (1, 0, 1));
    /// // certified: S.cross's corrected form and jacobi's printed one
    /// assert_eq!(t.certified_forms, 2);
    /// // the union bound: the worst form's bound doubled (two forms), its exponent rounded up
    /// use hauv_verify::exact::ExactVerdict;
    /// let worst = report.claims.iter().flat_map(|c| c.forms())
    ///     .filter(|f| f.exact.verdict == ExactVerdict::Certified)
    ///     .filter_map(|f| f.exact.log2_error)
    ///     .fold(f64::NEG_INFINITY, f64::max);
    /// assert!(worst <= -100.0);
    /// assert_eq!(t.wrongly_certified_log2, Some((worst + 1.0).ceil() as i64));
    /// assert_eq!(t.by_evidence[0], ("independent", 1));
    /// // nothing certified (a square root has no meaning in GF(p)): nothing is claimed
    /// let unit = hauv_verify::load_text("r.hauv", "symbol a : scalar in [1, 2]\nclaim r \"a root\": sqrt(a * a) = a").unwrap();
    /// let prog = hauv_verify::Program { units: vec![unit] };
    /// let t = hauv_verify::run(&prog, &hauv_verify::Settings { samples: 60, ..Default::default() }, &[]).tally();
    /// assert_eq!((t.holds, t.certified_forms, t.wrongly_certified_log2), (1, 0, None));
    /// ```
    pub fn tally(&self) -> Tally {
        let count = |f: &dyn Fn(&ClaimReport) -> bool| self.claims.iter().filter(|c| f(c)).count();
        let independent = |f: &dyn Fn(&ClaimReport) -> bool| {
            count(&|c| f(c) && c.evidence() == Some(Evidence::Independent))
        };
        let certified = || {
            self.claims
                .iter()
                .flat_map(|c| c.forms().map(|f| &f.exact))
                .filter(|x| x.verdict == ExactVerdict::Certified)
        };
        let worst = certified()
            .filter_map(|x| x.log2_error)
            .fold(f64::NEG_INFINITY, f64::max);
        let certified_forms = certified().count();
        Tally {
            claims: self.claims.len(),
            holds: count(&|c| c.verdict() == Verdict::Holds),
            holds_under_reading: count(&|c| c.holding_reading().is_some()),
            rests_on_failing: count(&|c| c.printed.holds() && !c.rests_on_failing.is_empty()),
            fails: count(&|c| c.fails()),
            fails_with_holding_correction: count(&|c| {
                c.fails() && c.corrected.as_ref().is_some_and(|v| v.holds())
            }),
            inconclusive: count(&|c| {
                c.printed.float.outcome == Outcome::Inconclusive && !c.refuted_by_certificate()
            }),
            by_evidence: Evidence::NAMES
                .iter()
                .map(|name| {
                    let n = count(&|c| c.evidence().map(Evidence::name) == Some(*name));
                    (*name, n)
                })
                .collect(),
            undeclared: count(&|c| c.evidence().is_none()),
            independent_holds: independent(&|c| c.verdict() == Verdict::Holds),
            independent_fails: independent(&|c| c.fails()),
            linted: count(&|c| !c.lint.is_empty()),
            exact: ExactVerdict::ALL
                .iter()
                .map(|v| (*v, count(&|c| c.printed.exact.verdict == *v)))
                .collect(),
            certified_forms,
            // the union bound over the certified forms
            // (no certified form with a bound leaves `worst` at −∞)
            wrongly_certified_log2: (worst > f64::NEG_INFINITY)
                .then(|| (worst + (certified_forms as f64).log2()).ceil() as i64),
            disagree: count(&|c| !c.disagreements().is_empty()),
        }
    }
}
