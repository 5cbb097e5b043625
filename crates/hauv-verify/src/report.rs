//! The verification report: per-claim verdicts, as a table, JSON and an errata section.

use crate::check::{Settings, VariantResult, check_unit};
use crate::gap::{GapRow, quasi_static_gap};
use crate::program::Program;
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
    pub printed: VariantResult,
    /// Alternative readings.
    pub readings: Vec<VariantResult>,
    /// Corrected form.
    pub corrected: Option<VariantResult>,
    /// Reason for the correction.
    pub because: Option<String>,
    /// Transcription note.
    pub note: Option<String>,
    /// Claims this one rests on that fail as printed (computed after all claims are checked).
    pub rests_on_failing: Vec<String>,
}

impl ClaimReport {
    /// The first alternative reading that holds, if the printed form fails.
    pub fn holding_reading(&self) -> Option<&VariantResult> {
        if self.printed.holds {
            None
        } else {
            self.readings.iter().find(|r| r.holds)
        }
    }
    /// `holds`, `fails`, or `holds-under-reading-<name>`; a claim that holds on every sample
    /// but rests on a step that fails reads `holds-on-samples-but-rests-on-<ids>`.
    pub fn verdict(&self) -> String {
        if self.printed.holds && !self.rests_on_failing.is_empty() {
            format!(
                "holds-on-samples-but-rests-on-{}",
                self.rests_on_failing.join(",")
            )
        } else if self.printed.holds {
            "holds".into()
        } else if let Some(r) = self.holding_reading() {
            format!("holds-under-reading-{}", r.name)
        } else {
            "fails".into()
        }
    }
    /// The corrected form's verdict, if there is one.
    pub fn corrected_verdict(&self) -> Option<&'static str> {
        self.corrected
            .as_ref()
            .map(|c| if c.holds { "holds" } else { "fails" })
    }
    /// Note for the report: readings checked, the reason for the correction, marginal samples.
    pub fn full_note(&self) -> String {
        let mut parts = Vec::new();
        if let Some(n) = &self.note {
            parts.push(n.clone());
        }
        for r in &self.readings {
            parts.push(format!(
                "reading '{}': {}",
                r.name,
                if r.holds { "holds" } else { "fails" }
            ));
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
            if v.marginal > 0 {
                parts.push(format!(
                    "{} sample(s) of the {} form above the rounding estimate but below 1e-8",
                    v.marginal,
                    if v.name.is_empty() {
                        "printed"
                    } else {
                        &v.name
                    }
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
    /// The quasi-static gap of Eq. 2–5 against the exact model, by actuator rate.
    pub gap: Vec<GapRow>,
}

/// Checks every claim (or those whose ID is in `only`, or starts with an entry followed by a
/// dot), in parallel; the result does not depend on the thread count.
pub fn run(prog: &Program, settings: &Settings, only: &[String]) -> Report {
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
                .map(|(c, mut r)| {
                    let corrected = if c.corrected.is_some() { r.pop() } else { None };
                    let printed = r.remove(0);
                    ClaimReport {
                        id: c.id.clone(),
                        equation: c.equation.clone(),
                        location: format!("{}:{}", c.pos.file, c.pos.line),
                        printed,
                        readings: r,
                        corrected,
                        because: c.because.clone(),
                        note: c.note.clone(),
                        rests_on_failing: c.uses.clone(),
                    }
                })
                .collect()
        })
        .collect();
    let mut claims: Vec<ClaimReport> = per_unit.into_iter().flatten().collect();
    // keep, of the claims each one uses, those that fail as printed under every reading
    let failing: Vec<String> = claims
        .iter()
        .filter(|c| !c.printed.holds && c.holding_reading().is_none())
        .map(|c| c.id.clone())
        .collect();
    for c in &mut claims {
        c.rests_on_failing.retain(|u| failing.contains(u));
    }
    Report {
        settings: *settings,
        claims,
        gap: quasi_static_gap(settings.seed, 400),
    }
}

fn sci(x: f64) -> String {
    if x == f64::NEG_INFINITY {
        "-".into()
    } else {
        format!("{x:.1e}")
    }
}

fn shorten(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_string()
    } else {
        format!("{}…", s.chars().take(n - 1).collect::<String>())
    }
}

impl Report {
    /// The table `hauv verify` prints.
    pub fn table(&self) -> String {
        let mut out = format!(
            "{:<20} {:<16} {:<34} {:>9}  {:<9}  {}\n",
            "claim",
            "equation",
            "as printed",
            "residual",
            "corrected",
            "counterexample (printed form)"
        );
        for c in &self.claims {
            out.push_str(&format!(
                "{:<20} {:<16} {:<34} {:>9}  {:<9}  {}\n",
                c.id,
                shorten(&c.equation, 16),
                shorten(&c.verdict(), 34),
                sci(c.printed.residual),
                c.corrected_verdict().unwrap_or("-"),
                shorten(c.printed.counterexample.as_deref().unwrap_or(""), 60)
            ));
        }
        let n = self.claims.len();
        let holds = self
            .claims
            .iter()
            .filter(|c| c.printed.holds && c.rests_on_failing.is_empty())
            .count();
        let rests = self
            .claims
            .iter()
            .filter(|c| c.printed.holds && !c.rests_on_failing.is_empty())
            .count();
        let reading = self
            .claims
            .iter()
            .filter(|c| c.holding_reading().is_some())
            .count();
        let fixed = self
            .claims
            .iter()
            .filter(|c| {
                !c.printed.holds
                    && c.holding_reading().is_none()
                    && c.corrected.as_ref().is_some_and(|v| v.holds)
            })
            .count();
        out.push_str(&format!(
            "\n{n} claims: {holds} hold as printed, {reading} hold under another reading, {rests} hold on the samples but rest on a failing step, {} fail as printed ({fixed} of those have a corrected form that holds); {} samples each, seed {}\n",
            n - holds - reading - rests,
            self.settings.samples,
            self.settings.seed
        ));
        out
    }

    /// The JSON array of `--json`.
    pub fn json(&self) -> Json {
        Json::Array(
            self.claims
                .iter()
                .map(|c| {
                    json!({
                        "id": c.id,
                        "equation": c.equation,
                        "printed": if c.printed.holds { "holds" } else { "fails" },
                        "verdict": c.verdict(),
                        "residual": if c.printed.residual.is_finite() { json!(c.printed.residual) } else { Json::Null },
                        "counterexample": c.printed.counterexample,
                        "failing_link": c.printed.link,
                        "corrected": c.corrected_verdict(),
                        "corrected_residual": c.corrected.as_ref().map(|v| v.residual).filter(|r| r.is_finite()),
                        "reading": c.holding_reading().map(|r| r.name.clone()).or_else(|| c.note.clone()),
                        "note": c.full_note(),
                        "location": c.location,
                        "samples": c.printed.evaluated,
                        "rejected": c.printed.rejected,
                    })
                })
                .collect(),
        )
    }

    /// The errata section: every claim that fails as printed, with its counterexample and fix.
    pub fn errata(&self) -> String {
        let mut out = String::from(
            "## Errata\n\nWhat fails as printed, found by the checker (`hauv verify`), and the form that holds.\n\n",
        );
        for c in self
            .claims
            .iter()
            .filter(|c| !c.printed.holds || !c.rests_on_failing.is_empty())
        {
            out.push_str(&format!("### `{}` — {}\n\n", c.id, c.equation));
            if c.printed.holds {
                out.push_str(&format!(
                    "- As printed: no sample violates it, but its argument uses {}, which fails as printed: not established.\n",
                    c.rests_on_failing.join(", ")
                ));
            } else {
                out.push_str(&format!(
                    "- As printed: **fails** (relative residual {}{}), e.g. at {}.\n",
                    sci(c.printed.residual),
                    c.printed
                        .link
                        .map(|k| format!(", step {} of the chain", k + 1))
                        .unwrap_or_default(),
                    c.printed.counterexample.as_deref().unwrap_or("?")
                ));
            }
            if let Some(r) = c.holding_reading() {
                out.push_str(&format!("- Holds under the reading *{}*.\n", r.name));
            }
            match (&c.corrected, &c.because) {
                (Some(v), b) => out.push_str(&format!(
                    "- Corrected form: **{}**{}.\n",
                    if v.holds { "holds" } else { "fails" },
                    b.as_ref().map(|b| format!(" — {b}")).unwrap_or_default()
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
    pub fn markdown(&self) -> String {
        let mut out = String::from(
            "# Verification report — Caiti & Calabrò, *Control-oriented modelling of a hybrid AUV*\n\n",
        );
        out.push_str("Generated by `hauv verify`. Each claim is evaluated at random points with exact time derivatives (Taylor jets); `residual` is the largest relative residual |lhs − rhs| / (magnitude of the terms), or for an inequality the largest (lhs − rhs) / magnitude. A claim holds when every sample is within 1024 ε of rounding.\n\n```\n");
        out.push_str(&self.table());
        out.push_str("```\n\n");
        out.push_str(&self.errata());
        out.push_str("## The quasi-static gap\n\nEq. 2–5 keep only the quasi-static ε̇ terms. Against the exact rigid body of hull + battery + ballast water (`hauv-model`'s corrected form, proven against the momentum rate), the ε̇-dependent force differs by the amounts below, at random states (|v| ≤ 2 m/s, |ω| ≤ 0.5 rad/s) and actuator rates as a fraction of Fòlaga's limits (0.0007 m/s, 0.020 kg/s):\n\n| rate / limit | max \\|ṙ_g\\| [m/s] | max \\|(T_printed − T_exact) ε̇\\| force [N] | moment [N·m] | max \\|T_exact ε̇\\| [N] |\n|---:|---:|---:|---:|---:|\n");
        for r in &self.gap {
            out.push_str(&format!(
                "| {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |\n",
                r.fraction, r.rg_dot, r.gap_force, r.gap_moment, r.exact_force
            ));
        }
        out
    }
}
