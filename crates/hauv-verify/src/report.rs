//! The verification report: per-claim verdicts and their JSON (`--json`). The counts are
//! [`crate::tally`]'s; the text, Markdown and HTML renderings are `hauv_report::verify`'s.

use crate::check::{FloatResult, Outcome, Settings, check_unit};
use crate::evidence::{Evidence, effective, lint};
use crate::exact::{ExactResult, ExactVerdict};
use crate::gap::{GapRow, quasi_static_gap};
use crate::program::Program;
use crate::verdict::{Form, FormResult, RuleText, Verdict};
use rayon::prelude::*;
use serde_json::{Value as Json, json};

/// The checked claim.
#[derive(Debug, Clone, PartialEq)]
pub struct ClaimReport {
    /// Stable ID.
    pub id: String,
    /// The paper's label.
    pub equation: String,
    /// Where it is transcribed (file:line).
    pub location: String,
    /// As printed.
    pub printed: FormResult,
    /// Alternative readings.
    pub readings: Vec<FormResult>,
    /// Corrected form.
    pub corrected: Option<FormResult>,
    /// Reason for the correction.
    pub because: Option<String>,
    /// Transcription note.
    pub note: Option<String>,
    /// Claims this one rests on that fail as printed (computed after all claims are checked).
    pub rests_on_failing: Vec<String>,
    /// The evidence level the transcription declares, with its reason.
    pub declared: Option<(Evidence, Option<String>)>,
    /// The lint's findings (forms whose sides are identical after expanding `let`s).
    pub lint: Vec<String>,
    /// The witness the claim names (`refuted_by`) and what the tool made of it: `Ok` with
    /// the evidence when the certificate refutes the claim, `Err` with the reason when it
    /// does not ([`crate::witness::refutes`]).
    pub certificate: Option<(String, Result<String, String>)>,
}

impl ClaimReport {
    /// The first alternative reading that holds, if the printed form fails.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert!(bad.holding_reading().is_none()); // no alternative reading saves it
    /// ```
    pub fn holding_reading(&self) -> Option<&FormResult> {
        if self.printed.float.outcome == Outcome::Fails {
            self.readings.iter().find(|r| r.holds())
        } else {
            None
        }
    }
    /// Does the printed form fail under every reading (an erratum)?
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert!(bad.fails() && !good.fails());
    /// ```
    pub fn fails(&self) -> bool {
        self.verdict().fails()
    }
    /// Is the printed form refuted by a certified witness ([`crate::witness`])? Then the
    /// claim fails whatever the float samples say (a tie cannot decide a strict inequality
    /// that an exact null vector contradicts).
    ///
    /// # Example
    /// ```
    /// const SRC: &str = "
    /// symbol a : scalar in [1, 2]
    /// symbol w : vec2 in ball(1)
    /// let A = [a, a; a, a]
    /// claim pd \"A ≻ 0\": min_eig(A) > 0
    ///   refuted_by pd.null
    /// claim pd.null \"a null vector\": A * [w[1]; -w[1]] = zeros(2, 1)
    /// ";
    /// let prog = hauv_verify::load_texts(&[("w.hauv", SRC)]).unwrap();
    /// let report = hauv_verify::report::run(&prog, &hauv_verify::Settings { samples: 200, ..Default::default() }, &[]);
    /// assert!(report.claims[0].refuted_by_certificate() && report.claims[0].fails());
    /// assert_eq!(report.claims[0].verdict().to_string(), "fails (refuted by certificate)");
    /// ```
    pub fn refuted_by_certificate(&self) -> bool {
        matches!(&self.certificate, Some((_, Ok(_))))
    }
    /// What the printed form's checks establish ([`Verdict`]): a certified witness refutes
    /// it whatever the samples say; a failure that a reading repairs holds under that
    /// reading; a pass whose argument uses a failing step rests on it.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// use hauv_verify::Verdict;
    /// assert_eq!((bad.verdict(), good.verdict()), (Verdict::Fails, Verdict::Holds));
    /// ```
    pub fn verdict(&self) -> Verdict {
        if self.refuted_by_certificate() {
            return Verdict::RefutedByCertificate;
        }
        match self.printed.float.outcome {
            Outcome::Holds if !self.rests_on_failing.is_empty() => {
                Verdict::RestsOnFailing(self.rests_on_failing.clone())
            }
            Outcome::Holds => Verdict::Holds,
            Outcome::Inconclusive => Verdict::Inconclusive,
            Outcome::Fails => match self.holding_reading() {
                Some(r) => Verdict::HoldsUnderReading(r.form.to_string()),
                None => Verdict::Fails,
            },
        }
    }
    /// The corrected form's verdict, if there is one.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert_eq!(bad.corrected_verdict(), Some("holds")); // the fix holds
    /// assert_eq!(good.corrected_verdict(), None);
    /// ```
    pub fn corrected_verdict(&self) -> Option<&'static str> {
        self.corrected.as_ref().map(|c| c.float.outcome.name())
    }
    /// The forms with their float and exact results (printed, readings, corrected).
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert_eq!(bad.forms().count(), 2); // printed and corrected
    /// use hauv_verify::{Form, exact::ExactVerdict};
    /// let corrected = bad.forms().last().unwrap();
    /// assert_eq!(corrected.form, Form::Corrected);
    /// assert_eq!(corrected.exact.verdict, ExactVerdict::Certified);
    /// assert_eq!(bad.printed.exact.verdict, ExactVerdict::RefutedExactly);
    /// ```
    pub fn forms(&self) -> impl Iterator<Item = &FormResult> {
        std::iter::once(&self.printed)
            .chain(&self.readings)
            .chain(&self.corrected)
    }
    /// Where the float and exact verdicts disagree: a `certified` form that does not hold on
    /// the float samples, a form that holds on them but is `refuted-exactly`, or one that fails
    /// on them but is not `refuted-exactly` although it qualifies. Empty when they agree.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert!(bad.disagreements().is_empty() && good.disagreements().is_empty());
    /// ```
    pub fn disagreements(&self) -> Vec<String> {
        self.forms()
            .filter_map(
                |FormResult {
                     form: name,
                     float: f,
                     exact: x,
                 }| {
                    match (f.outcome, x.verdict) {
                        (o, ExactVerdict::Certified) if o != Outcome::Holds => Some(format!(
                            "{name}: certified exactly but {} on the float samples",
                            o.name()
                        )),
                        (Outcome::Holds, ExactVerdict::RefutedExactly) => Some(format!(
                            "{name}: holds on the float samples but is refuted exactly ({})",
                            below_float(f.residual)
                        )),
                        (Outcome::Fails, v)
                            if v.qualifies() && v != ExactVerdict::RefutedExactly =>
                        {
                            Some(format!(
                                "{name}: fails on the float samples but is {} exactly",
                                v.name()
                            ))
                        }
                        _ => None,
                    }
                },
            )
            .collect()
    }
    /// The evidence level the verdict rests on: the declared one, or `by-construction` when
    /// the lint finds identical sides (see [`crate::evidence`]).
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// use hauv_verify::evidence::Evidence;
    /// assert_eq!(bad.evidence(), Some(Evidence::Independent));
    /// assert_eq!(good.evidence(), None); // undeclared
    /// ```
    pub fn evidence(&self) -> Option<Evidence> {
        effective(self.declared.as_ref().map(|d| d.0), &self.lint)
    }
    /// The evidence level's name, `undeclared` if there is none.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert_eq!((bad.evidence_name(), good.evidence_name()), ("independent", "undeclared"));
    /// ```
    pub fn evidence_name(&self) -> &'static str {
        self.evidence().map_or("undeclared", Evidence::name)
    }
    /// Note for the report: readings checked, the reason for the correction, marginal samples.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// assert!(bad.full_note().contains("swaps x1 and x3"));
    /// ```
    pub fn full_note(&self) -> String {
        let mut parts = Vec::new();
        if let Some(n) = &self.note {
            parts.push(n.clone());
        }
        for r in &self.readings {
            parts.push(format!("reading '{}': {}", r.form, r.float.outcome.name()));
        }
        for v in self.forms() {
            if let Some(why) = &v.float.reason {
                parts.push(format!("{} form inconclusive: {why}", v.form));
            }
        }
        for l in &self.lint {
            parts.push(format!("lint: {l} (by construction)"));
        }
        match &self.certificate {
            Some((w, Ok(why))) => parts.push(format!("refuted by certificate {w}: {why}")),
            Some((w, Err(why))) => parts.push(format!("refuted_by {w} is not a refutation: {why}")),
            None => {}
        }
        if let Some(b) = &self.because {
            parts.push(format!("correction: {b}"));
        }
        if !self.rests_on_failing.is_empty() {
            parts.push(format!(
                "no sample violates it, but the printed argument for it uses {}, which fails as printed: it is not established",
                self.rests_on_failing.join(", ")
            ));
        }
        for v in std::iter::once(&self.printed).chain(&self.corrected) {
            if v.float.marginal > 0 {
                parts.push(format!(
                    "{} sample(s) of the {} form above the rounding estimate but below {}",
                    v.float.marginal,
                    v.form,
                    RuleText::new().fail
                ));
            }
        }
        parts.join("; ")
    }
}

/// The whole report.
#[derive(Debug, Clone, PartialEq)]
pub struct Report {
    /// Settings used.
    pub settings: Settings,
    /// Claims in load order.
    pub claims: Vec<ClaimReport>,
    /// The quasi-static gap of Eq. 2–5 against the exact model, by actuator rate: a finding
    /// about the Fòlaga's model, not about the claims checked, so [`run`] leaves it out and
    /// [`Report::with_quasi_static_gap`] adds it (the CLI does for the built-in transcriptions).
    pub gap: Option<Vec<GapRow>>,
    /// The run stopped before every sample was checked ([`crate::limits::RunContext::should_stop`]:
    /// its stop flag, or its work budget, [`Settings::max_run_work`]): its verdicts are not a
    /// report of the claims.
    pub cut_short: bool,
}

/// Checks every claim (or those whose ID is in `only`, or starts with an entry followed by a
/// dot), in parallel; the result does not depend on the thread count. The run has the
/// settings' budgets; to stop it from outside (a signal), run it
/// [`within`](crate::limits::within) a [`RunContext`](crate::limits::RunContext) with a stop
/// flag.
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
/// let (bad, good) = (&report.claims[0], &report.claims[1]);
/// assert_eq!(report.claims.len(), 2);
/// // one claim (or a group, by its prefix) alone
/// let only = hauv_verify::report::run(&prog, &report.settings, &["jacobi".to_string()]);
/// assert_eq!(only.claims.len(), 1);
/// ```
pub fn run(prog: &Program, settings: &Settings, only: &[String]) -> Report {
    crate::limits::within_settings(settings, || run_here(prog, settings, only))
}

/// The body of [`run`], on the evaluation threads.
fn run_here(prog: &Program, settings: &Settings, only: &[String]) -> Report {
    let wanted = |id: &str| {
        only.is_empty()
            || only
                .iter()
                .any(|o| id == o || id.starts_with(&format!("{o}.")))
    };
    let per_unit: Vec<Vec<ClaimReport>> = prog
        .units
        .par_iter()
        .map(|unit| {
            let claims: Vec<_> = unit.claims.iter().filter(|c| wanted(&c.id)).collect();
            let results = check_unit(unit, &claims, settings);
            claims
                .iter()
                .zip(results)
                .map(|(c, floats)| {
                    // check_unit's results come in the order of `variants`: each float result
                    // is paired with its form here, once, and with exact mode's result
                    let mut forms =
                        crate::check::variants(c)
                            .into_iter()
                            .zip(floats)
                            .map(|(v, float)| FormResult {
                                form: v.form.clone(),
                                float,
                                exact: crate::exact::check_claim(unit, c, v, settings.seed),
                            });
                    let printed = forms.next().expect("every claim has a printed form");
                    let mut readings: Vec<FormResult> = forms.collect();
                    let corrected = readings.pop_if(|f| f.form == Form::Corrected);
                    ClaimReport {
                        id: c.id.clone(),
                        equation: c.equation.clone(),
                        location: format!("{}:{}", c.pos.file, c.pos.line),
                        printed,
                        readings,
                        corrected,
                        because: c.because.clone(),
                        note: c.note.clone(),
                        rests_on_failing: c.uses.clone(),
                        declared: c.evidence.clone(),
                        lint: lint(unit, c),
                        certificate: c.refuted_by.as_ref().map(|(w, _)| {
                            let witness = unit
                                .claims
                                .iter()
                                .find(|o| &o.id == w)
                                .expect("the witness is checked at load");
                            let cert = crate::exact::check_claim(
                                unit,
                                witness,
                                &witness.printed,
                                settings.seed,
                            );
                            (
                                w.clone(),
                                crate::witness::refutes(unit, c, witness, &cert, settings.seed),
                            )
                        }),
                    }
                })
                .collect()
        })
        .collect();
    let mut claims: Vec<ClaimReport> = per_unit.into_iter().flatten().collect();
    // keep, of the claims each one uses, those that fail as printed under every reading
    let failing: Vec<String> = claims
        .iter()
        .filter(|c| c.fails())
        .map(|c| c.id.clone())
        .collect();
    for c in &mut claims {
        c.rests_on_failing.retain(|u| failing.contains(u));
    }
    Report {
        settings: *settings,
        claims,
        gap: None,
        cut_short: crate::limits::should_stop(),
    }
}

impl Report {
    /// The report with the quasi-static gap of Eq. 2–5 ([`crate::gap`]) at 400 random states
    /// drawn from the report's seed: the last section of the Markdown report
    /// (`hauv_report::verify::markdown`).
    ///
    /// # Example
    /// ```
    /// let prog = hauv_verify::load_text("t.hauv", "symbol x : scalar\nclaim c \"x\": x = x").unwrap();
    /// let p = hauv_verify::Program { units: vec![prog] };
    /// let r = hauv_verify::run(&p, &hauv_verify::Settings { samples: 60, ..Default::default() }, &[]);
    /// assert!(r.gap.is_none());
    /// let r = r.with_quasi_static_gap();
    /// assert_eq!(r.gap, Some(hauv_verify::gap::quasi_static_gap(1, 400)));
    /// ```
    pub fn with_quasi_static_gap(mut self) -> Self {
        self.gap = Some(quasi_static_gap(self.settings.seed, 400));
        self
    }
}

/// A residual for JSON: the number, or `None` when there is none (no valid sample).
/// Why the float path passed what exact mode refutes, from the largest residual it saw.
fn below_float(residual: f64) -> String {
    use crate::check::{FAIL, TOL};
    if residual.is_finite() && residual <= TOL {
        format!(
            "a difference below the float path's resolution: every residual within {}",
            RuleText::new().tol
        )
    } else if residual.is_finite() {
        format!(
            "a difference the float path saw as marginal: residual {residual:.1e}, below its failure threshold {FAIL:e}"
        )
    } else {
        "no valid float sample measured the difference".into()
    }
}

fn residual_json(v: &FloatResult) -> Json {
    if v.residual.is_finite() {
        json!(v.residual)
    } else {
        Json::Null
    }
}

/// An exact result for JSON (absent values are absent keys).
fn exact_json(x: &ExactResult) -> Json {
    let mut o = json!({
        "verdict": x.verdict.name(),
        "reason": x.reason,
        "points": x.points,
        "redrawn": x.redrawn,
        "degree_bound": x.degree,
        // absent when no bound is known (saturated): the reason says so
        "log2_height_bound": x.height_bits.is_finite().then(|| (x.height_bits * 100.0).ceil() / 100.0),
        "log2_error_bound": x.log2_error,
        "error_bound": x.bound_text(),
        "ignored_assumptions": x.ignored_assumptions,
    });
    if let Json::Object(m) = &mut o {
        m.retain(|_, v| !v.is_null());
    }
    o
}

impl Report {
    /// The JSON array of `--json`.
    ///
    /// # Example
    /// ```
    /// # let (prog, report) = hauv_verify::doc_fixture::cross_and_jacobi();
    /// let (bad, good) = (&report.claims[0], &report.claims[1]);
    /// let j = report.json();
    /// assert_eq!(j.as_array().unwrap().len(), 2);
    /// ```
    pub fn json(&self) -> Json {
        Json::Array(
            self.claims
                .iter()
                .map(|c| {
                    let mut o = json!({
                        "id": c.id,
                        "equation": c.equation,
                        "printed": c.printed.float.outcome.name(),
                        "verdict": c.verdict().to_string(),
                        "evidence": c.evidence_name(),
                        "declared_evidence": c.declared.as_ref().map(|d| d.0.name()),
                        "evidence_reason": c.declared.as_ref().and_then(|d| d.1.clone()),
                        "lint": c.lint,
                        "residual": residual_json(&c.printed.float),
                        "counterexample": c.printed.float.counterexample,
                        "failing_link": c.printed.float.link,
                        "inconclusive_reason": c.printed.float.reason,
                        "corrected": c.corrected_verdict(),
                        "corrected_residual": c.corrected.as_ref().map(|v| residual_json(&v.float)),
                        "corrected_reason": c.corrected.as_ref().and_then(|v| v.float.reason.clone()),
                        "reading": c.holding_reading().map(|r| r.form.to_string()).or_else(|| c.note.clone()),
                        "note": c.full_note(),
                        "location": c.location,
                        "samples": c.printed.float.evaluated,
                        "rejected": c.printed.float.rejected,
                        "rejection": c.printed.float.rejection,
                        "excluded": c.printed.float.excluded,
                        "ties": c.printed.float.ties,
                        "exact": exact_json(&c.printed.exact),
                        "exact_corrected": c.corrected.as_ref().map(|v| exact_json(&v.exact)),
                        "refuted_by": c.certificate.as_ref().map(|(w, _)| w),
                        "certificate": c.certificate.as_ref().map(|(_, r)| match r {
                            Ok(why) => json!({"refutes": true, "evidence": why}),
                            Err(why) => json!({"refutes": false, "reason": why}),
                        }),
                    });
                    // no `null`s: an absent value is an absent key
                    if let Json::Object(m) = &mut o {
                        m.retain(|_, v| !v.is_null());
                    }
                    o
                })
                .collect(),
        )
    }
}
