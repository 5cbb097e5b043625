//! A campaign's outputs: campaign.json, tightness.svg, bound_vs_empirical.svg, omega.svg,
//! drift.svg and report.html, answering in words what the campaign measured.

use crate::figures::{Series, color, figure, panel, scatter_panel};
use hauv_campaign::analyse::RunTightness;
use hauv_campaign::summary::DOF;
use hauv_campaign::{CampaignSummary, Distribution, RunResult};
use plotters::style::RGBColor;

/// The radii by their field name and what they are called in the figures and the report,
/// loosest first.
const RADII: [(&str, &str); 5] = [
    ("printed", "φ/ϱ as printed (Eq. 17)"),
    ("cauchy_schwarz", "‖ω*‖₂/ϱ (Cauchy–Schwarz)"),
    ("block", "block-wise (ϱ₁ on z₁, ϱ₂ on z₂)"),
    ("region", "region where the Eq. 15 bound is ≥ 0"),
    ("level", "level set of V containing it (ultimate bound)"),
];

fn tightness_of(t: &RunTightness, k: usize) -> Option<f64> {
    [t.printed, t.cauchy_schwarz, t.block, t.region, t.level][k]
}

fn pts(
    runs: &[RunResult],
    f: impl Fn(&hauv_campaign::RunStats) -> Option<(f64, f64)>,
) -> Vec<(f64, f64)> {
    // every run given, its statistics mapped (the caller chooses the population)
    runs.iter()
        .filter_map(|r| r.stats.as_ref().and_then(&f))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// The four campaign figures, by file name.
///
/// # Example
/// ```
/// # let (m, p, run) = hauv_sim::doc_fixture::short_run(); // the sampling mission, 76 s
/// use hauv_campaign::{analyse, summarise};
/// let r = analyse(0, &run, &m, &p); // too short to settle: counted, with its reason
/// assert!(r.analysis_error.is_some());
/// let s = summarise(&[r.clone()], vec![]);
/// let figs = hauv_report::campaign::campaign_figures(&[r], &s).unwrap();
/// assert_eq!(figs.len(), 4);
/// ```
pub fn campaign_figures(
    runs: &[RunResult],
    s: &CampaignSummary,
) -> Result<Vec<(&'static str, String)>, String> {
    // the population of the text: completed runs with measurements; failed runs drawn apart
    let measured: Vec<RunResult> = runs
        .iter()
        .filter(|r| r.failure.is_none())
        .cloned()
        .collect();
    let failed: Vec<RunResult> = runs
        .iter()
        .filter(|r| r.failure.is_some())
        .cloned()
        .collect();
    // histogram of log10(tightness) of the ultimate bound for the five radii, as step curves
    let tight = figure((1000, 480), 1, 1, |a| {
        let mut series: Vec<Series> = RADII
            .iter()
            .enumerate()
            .map(|(k, (_, label))| {
                let xs: Vec<f64> = measured
                    .iter()
                    .filter_map(|r| r.stats.as_ref())
                    .filter_map(|st| tightness_of(&st.tightness, k))
                    .filter(|x| *x > 0.0)
                    .map(f64::log10)
                    .collect();
                Series {
                    name: label.to_string(),
                    points: histogram(&xs, -5.0, 1.0, 60),
                    color: color(k),
                    dashed: false,
                }
            })
            .collect();
        let top = series
            .iter()
            .flat_map(|x| x.points.iter().map(|p| p.1))
            .fold(1.0, f64::max);
        series.push(Series {
            name: "tightness 1 (bound met exactly)".into(),
            points: vec![(0.0, 0.0), (0.0, top)],
            color: RGBColor(0, 0, 0),
            dashed: true,
        });
        panel(
            &a[0],
            &format!(
                "tightness = ultimate sup‖z‖ / radius, {} completed runs (runs per bin)",
                s.measured
            ),
            "log₁₀ tightness",
            "runs",
            &series,
            false,
        )
    })?;
    let bound = figure((1000, 600), 1, 1, |a| {
        let logs = |rs: &[RunResult], k: usize| {
            pts(rs, |st| {
                let r = st.radii.named()[k].1;
                (r > 0.0 && st.empirical > 0.0).then(|| (r.log10(), st.empirical.log10()))
            })
        };
        let p = logs(&measured, 0);
        let l = logs(&measured, 4);
        // a failed run has no ultimate regime: its sup‖z‖ up to where it stopped
        let fp = pts(&failed, |st| {
            let (r, e) = (st.radii.printed, st.empirical_settled);
            (r > 0.0 && e > 0.0).then(|| (r.log10(), e.log10()))
        });
        let all: Vec<f64> = p
            .iter()
            .chain(&l)
            .chain(&fp)
            .flat_map(|(x, y)| [*x, *y])
            .collect();
        let (lo, hi) = all
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(*v), b.max(*v))
            });
        let (lo, hi) = if lo.is_finite() {
            (lo, hi)
        } else {
            (-2.0, 2.0)
        };
        let series = vec![
            Series {
                name: "φ/ϱ as printed".into(),
                points: p,
                color: color(0),
                dashed: false,
            },
            Series {
                name: "level-set radius".into(),
                points: l,
                color: color(4),
                dashed: false,
            },
            Series {
                name: "failed runs: printed radius vs sup‖z‖ until they stopped (not in the statistics)".into(),
                points: fp,
                color: color(3),
                dashed: false,
            },
            Series {
                name: "y = x (bound met exactly)".into(),
                points: vec![(lo, lo), (hi, hi)],
                color: color(2),
                dashed: true,
            },
        ];
        scatter_panel(
            &a[0],
            "one point per run: radius vs ultimate sup‖z‖ (below the line: consistent with the bound)",
            "log₁₀ radius [units of z: m, rad, m/s, rad/s mixed]",
            "log₁₀ ultimate sup‖z‖ [same units]",
            &series,
        )
    })?;
    let omega = figure((1000, 600), 1, 1, |a| {
        let series: Vec<Series> = (0..6)
            .map(|i| Series {
                name: format!("ω*_{} ({})", i + 1, DOF[i]),
                points: pts(&measured, |st| {
                    (st.omega_star[i] > 0.0).then(|| (0.0, st.omega_star[i].log10()))
                })
                .into_iter()
                .enumerate()
                .map(|(k, (_, y))| {
                    (
                        i as f64 + 0.8 * (k as f64 * 0.618_033_988_7).fract() - 0.4,
                        y,
                    )
                })
                .collect(),
                color: color(i),
                dashed: false,
            })
            .collect();
        scatter_panel(
            &a[0],
            "best fuzzy approximation error ω*ᵢ per DOF, one point per run",
            "DOF (surge … yaw)",
            "log₁₀ ω* [N, N·m]",
            &series,
        )
    })?;
    let drift = figure((1000, 480), 1, 1, |a| {
        let series: Vec<Series> = s
            .drift
            .iter()
            .enumerate()
            .map(|(k, d)| Series {
                name: d.law.clone(),
                points: d.beta_norm.iter().map(|(t, b)| (t / 3600.0, *b)).collect(),
                color: color(k),
                dashed: false,
            })
            .collect();
        panel(
            &a[0],
            "parameter drift: ‖β‖ over a long station keeping",
            "t [h]",
            "‖β‖",
            &series,
            false,
        )
    })?;
    Ok(vec![
        ("tightness.svg", tight),
        ("bound_vs_empirical.svg", bound),
        ("omega.svg", omega),
        ("drift.svg", drift),
    ])
}

/// A step curve of a histogram of `xs` over `[lo, hi]` in `bins` bins (values outside are
/// counted in the end bins).
fn histogram(xs: &[f64], lo: f64, hi: f64, bins: usize) -> Vec<(f64, f64)> {
    let w = (hi - lo) / bins as f64;
    let mut c = vec![0usize; bins];
    for x in xs {
        let k = (((x - lo) / w).floor().max(0.0) as usize).min(bins - 1);
        c[k] += 1;
    }
    let mut out = Vec::with_capacity(2 * bins + 2);
    out.push((lo, 0.0));
    for (k, n) in c.iter().enumerate() {
        out.push((lo + k as f64 * w, *n as f64));
        out.push((lo + (k + 1) as f64 * w, *n as f64));
    }
    out.push((hi, 0.0));
    out
}

fn f(x: f64, d: usize) -> String {
    format!("{:.*}", d, x + 0.0)
}

fn dist(d: &Option<Distribution>, digits: usize) -> String {
    match d {
        Some(d) => format!(
            "median {}, 90 % {}, worst (largest) {}, least {} (n = {})",
            f(d.median, digits),
            f(d.p90, digits),
            f(d.max, digits),
            f(d.min, digits),
            d.n
        ),
        None => "no measured run".into(),
    }
}

/// Run indices without replays (runs that were never flown).
fn plain_list(ids: &[u64]) -> String {
    if ids.is_empty() {
        return "none".into();
    }
    let shown: Vec<String> = ids.iter().take(20).map(|i| format!("run {i}")).collect();
    let more = if ids.len() > 20 {
        format!(" and {} more", ids.len() - 20)
    } else {
        String::new()
    };
    format!("{}{more}", shown.join(", "))
}

fn list(ids: &[u64]) -> String {
    if ids.is_empty() {
        return "none".into();
    }
    let shown: Vec<String> = ids
        .iter()
        .take(20)
        .map(|i| format!("run {i} (replays/run-{i}.json)"))
        .collect();
    let more = if ids.len() > 20 {
        format!(" and {} more", ids.len() - 20)
    } else {
        String::new()
    };
    format!("{}{more}", shown.join(", "))
}

/// The campaign page's own rules, after [`crate::page::BASE_STYLE`].
const STYLE: &str = "body{max-width:1100px}code{background:#f4f4f4;padding:0 3px}";

/// report.html: the answers in words, with the numbers, and the figures.
///
/// # Example
/// ```
/// use hauv_campaign::summarise;
/// let html = hauv_report::campaign::campaign_html(&summarise(&[], vec![]), &[], 1);
/// assert!(html.starts_with("<!DOCTYPE html>") || html.starts_with("<!doctype html>"), "{}", &html[..40]);
/// ```
pub fn campaign_html(s: &CampaignSummary, figures: &[(&str, String)], seed: u64) -> String {
    use maud::{PreEscaped, html};
    let measured = s.measured.max(1) as f64;
    let dominant = s
        .dominant_dof
        .iter()
        .max_by_key(|(_, c)| *c)
        .map(|(n, c)| format!("{n} ({c} of {} runs)", s.measured))
        .unwrap_or_default();
    let divergences = s.diverged.len();
    let radius = |name: &str| {
        s.radii
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, d)| d.clone())
    };
    let tight = |k: usize| {
        [
            &s.tightness.printed,
            &s.tightness.cauchy_schwarz,
            &s.tightness.block,
            &s.tightness.region,
            &s.tightness.level,
        ][k]
            .clone()
    };
    let infinite = |name: &str| {
        s.tightness
            .infinite
            .iter()
            .find(|(n, _)| n == name)
            .map_or(0, |x| x.1)
    };
    let body = html! {
                h1 { "How tight is the ultimate bound φ/ϱ of Sec. IV?" }
                p id="headline" { strong { (s.headline()) } " (seed " (seed) "; per mode: "
                    (s.per_mode.iter().map(|(m, n)| format!("{m} {n}")).collect::<Vec<_>>().join(", ")) ")" }
                h2 { "What is measured" }
                p { "Each run's settling time is derived from its closed loop: τ* is the slowest time constant of the linearised z₁–z₂–β̃ loop per DOF (gains, rule base, Γ, σ-modification and the plant's inertia; crate docs of " code { "hauv_campaign::settling" } "), over the runs " (dist(&s.tau_star, 1)) " s. A phase is settled from T_s = 3 τ* after its reference starts to move; ω*, the fits and Eq. 15–16 use every controller sample of the settled parts (the tail after the last phase included). The station hold of each run is lengthened by 10 τ*, so that its last part is in the ultimate regime: the " strong { "ultimate bound" } " is sup‖z(t)‖₂ over the holds from 10 τ* after the references arrive (a transient of the slowest pole is then below 5·10⁻⁵ of its start). ‖z‖ mixes units (m and rad in z₁, m/s and rad/s in z₂), as the paper's does." }
                @if !s.failed.is_empty() {
                    h2 { "Runs that failed, by cause" }
                    p { (s.failed.len()) " of " (s.runs) " runs (" (f(100.0 * s.failed.len() as f64 / s.runs.max(1) as f64, 1)) " %) stopped early. Only a divergence (the state leaving the plausible range: a speed beyond 20 m/s or an angular rate beyond 20 rad/s) is evidence against ultimate boundedness — and then for this simulation of a sampled implementation of the law (the controller's zero-order hold at its sample rate), not for the continuous-time law; the other causes say the run could not be carried out. " (divergences) " diverged." }
                    ul { @for (c, ids) in &s.failure_classes { li { (c) ": " (ids.len()) " — " (list(ids)) } } }
                    p { "A " em { "sampled-data instability" } " is a divergence that sample-to-sample chatter of the named DOF's velocity error preceded (flagged when z₂ᵢ had alternated in sign at every one of 20 consecutive samples): the sign of a sampled loop whose pole has crossed −1. A " em { "heading loss" } " is one that a yaw error beyond 0.5 rad preceded. Each run's failure, with its time and last finite state, is in runs.jsonl; the statistics below are over the " (s.measured) " runs that completed." }
                }
                @if !s.chatter.is_empty() {
                    h2 { "Chatter and the sampled loop's limit" }
                    p { "Held over a sample h, a DOF's velocity loop ν⁺ ≈ (1 − h k_eff/m) ν, k_eff = k₂ + m̂(k₁ + κ) + g_F, is unstable once k_eff > 2m/h; g_F = −Q′(0)ᵀβᵢ is the gain the adapted fuzzy term adds (the paper's law, without σ-modification or projection, lets it grow). The limit g_lim = 2m̂/h − k₂ − m̂(k₁ + κ) is on the controller's inertia estimate m̂; on the plant's it is lower where m̂ overestimates. In continuous time there is no such limit: these runs show the ultimate-boundedness claim failing for a sampled implementation of the law, not for the law." }
                    table {
                        tr { th { "run" } th { "DOF" } th { "rate [Hz]" } th { "chatter from [s]" } th { "g_F there" } th { "g_lim (m̂)" } th { "g_lim (plant)" } th { "then" } }
                        @for c in &s.chatter {
                            tr { td { (c.run) } td { (c.dof) } td { (f(c.rate, 0)) } td { (f(c.onset, 2)) } td { (f(c.gain, 3)) } td { (f(c.limit, 3)) } td { (f(c.limit_plant, 3)) } td { @if c.diverged { "diverged" } @else { "completed (its statistics are in)" } } }
                        }
                    }
                }
                @if !s.per_rate.is_empty() {
                    h2 { "By controller rate" }
                    table {
                        tr { th { "rate [Hz]" } th { "runs" } th { "diverged" } th { "completed but chattering" } th { "tightness vs printed" } }
                        @for r in &s.per_rate {
                            tr { td { (f(r.rate, 0)) } td { (r.runs) } td { (r.diverged.len()) } td { (r.chattering.len()) } td { (dist(&r.tightness_printed, 5)) } }
                        }
                    }
                }
                @if !s.unanalysable.is_empty() || !s.missing.is_empty() || s.unreadable_lines > 0 {
                    h2 { "Runs without measurements" }
                    p { "Every run of the spec is accounted for. Completed but unanalysable (no statistic could be computed: too few settled samples, no hold reaching the ultimate window, a failed fit, a number that is not finite; `analysis_error` in runs.jsonl says why): " (s.unanalysable.len()) " — " (list(&s.unanalysable)) ". Missing (no result in runs.jsonl: an unfinished, interrupted or incompletely merged campaign): " (s.missing.len()) " — " (plain_list(&s.missing)) ". Unreadable lines of runs.jsonl: " (s.unreadable_lines) ". None of these enters the statistics below." }
                }
                h2 { "Is the ultimate bound consistent with φ/ϱ?" }
                p { "In " (s.measured - s.exceeds_printed.len()) " of " (s.measured) " completed runs (" (f(100.0 * (s.measured - s.exceeds_printed.len()) as f64 / measured, 1)) " %) the ultimate sup‖z‖ is inside φ/ϱ as printed, φ = 6 max ωᵢ* with ωᵢ* the best approximation error the rule base could achieve on that run: consistent with the bound (a simulation cannot show a bound valid). Runs outside it: " (list(&s.exceeds_printed)) " — a run outside φ/ϱ shows Eq. 17 mis-stated there, not that ultimate boundedness fails. Runs never inside the printed ball after settling: " (list(&s.never_inside)) ". Runs beyond the level-set radius: " (list(&s.exceeds_level)) "." }
                h2 { "The radii side by side" }
                p { "Each radius is what a step of the Lyapunov argument gives, from the printed one to the argument's own level set (" code { "hauv_campaign::radii" } "). Tightness = ultimate sup‖z‖ / radius; a zero radius with ‖z‖ > 0 has tightness ∞ (counted apart, and it exceeds the radius)." }
                table {
                    tr { th { "radius" } th { "over the runs" } th { "tightness" } th { "tightness ∞" } }
                    @for (k, (name, label)) in RADII.iter().enumerate() {
                        tr { td { (label) } td { (dist(&radius(name), 4)) } td { (dist(&tight(k), 5)) } td { (infinite(name)) } }
                    }
                    tr { td { "scaled: each component of z against its own bound on the level set (no units mixed)" } td { "—" } td { (dist(&s.tightness.scaled, 5)) } td { (infinite("scaled")) } }
                }
                p { strong { "The β̃ caveat." } " With the paper's adaptation law (Γ = 1, no σ-modification, no projection) the argument bounds V = V_z + ½ β̃ᵀΓ⁻¹β̃, not z alone: every radius above holds for z only with β̃'s share of V frozen, which the law does not guarantee. They are what the argument would give if it closed." }
                h2 { "How much the window matters" }
                p { "The sup over the holds from a multiple of τ* after arrival, and over every settled sample (moving references included), over the completed runs:" }
                table {
                    tr { th { "window" } th { "sup‖z‖" } th { "tightness vs printed" } th { "outside printed" } th { "outside level set" } }
                    @for w in &s.windows {
                        tr { td { "holds, from " (f(w.after, 0)) " τ*" @if w.after == hauv_campaign::analyse::ULTIMATE_AFTER { " (the ultimate bound)" } }
                             td { (dist(&w.sup, 4)) } td { (dist(&w.tightness_printed, 5)) } td { (w.exceeds_printed) } td { (w.exceeds_level) } }
                    }
                    tr { td { "every settled sample (3 τ* after each phase starts)" } td { (dist(&s.empirical_settled, 4)) } td { "—" } td { "—" } td { "—" } }
                }
                @for (m, t) in &s.tightness_per_mode { p { "Mode " (m) ", tightness vs printed: " (dist(&t.printed, 4)) "; vs level set: " (dist(&t.level, 4)) "." } }
                h2 { "Which DOF's ω dominates φ?" }
                p { "The largest ωᵢ* (which sets φ) is most often in " (dominant) ". Counts: " @for (n, c) in &s.dominant_dof { (n) " " (c) "; " } }
                @for (n, d) in &s.omega_star { p { "ω* " (n) ": " (dist(&Some(d.clone()), 4)) } }
                p { "Cross-check: runs where the LP's ω* exceeds the least-squares fit's max error (impossible for a correct minimax): " (list(&s.lp_above_ls)) "." }
                h2 { "Do Eq. 15 and Eq. 16 hold along the trajectories, and with which law?" }
                p { "Integrated between consecutive controller samples of the settled parts, V(t₂) − V(t₁) ≤ ∫ bound dt with V = V₁ + V₂ + ½ β̃ᵀΓ⁻¹β̃ (β* the LP's minimiser). Eq. 15 unrelaxed (−z₁ᵀK₁z₁ − z₂ᵀK₂z₂ + Σ|z₂ᵢ|ωᵢ*): violating pairs " (f(100.0 * s.eq15_rate_paper_law, 3)) " % with the paper's law (runs: " (list(&s.eq15_violating_paper_law)) "), " (f(100.0 * s.eq15_rate_mdot_law, 3)) " % with −½Ṁz₂ (runs: " (list(&s.eq15_violating_mdot_law)) "). Eq. 16 (‖z‖(φ − ϱ‖z‖), printed φ): " (f(100.0 * s.eq16_rate_paper_law, 3)) " % with the paper's law (runs: " (list(&s.eq16_violating_paper_law)) "), " (f(100.0 * s.eq16_rate_mdot_law, 3)) " % with −½Ṁz₂ (runs: " (list(&s.eq16_violating_mdot_law)) ")." }
                @for (m, t) in &s.tightness_per_law { p { (m) ", tightness (printed): " (dist(&t.printed, 4)) "." } }
                h2 { "Does β drift?" }
                @for d in &s.drift {
                    p { (d.law) ": ‖β‖ from " (f(d.beta_norm.first().map(|x| x.1).unwrap_or(0.0), 3)) " to " (f(d.beta_norm.last().map(|x| x.1).unwrap_or(0.0), 3)) " over " (f(d.beta_norm.last().map(|x| x.0).unwrap_or(0.0) / 3600.0, 2)) " h, largest "
                        (f(d.beta_norm.iter().map(|x| x.1).fold(0.0, f64::max), 3)) "; position error over the last hour ≤ " (f(d.max_position_error, 4)) " m"
                        @if let Some(e) = &d.failure { "; stopped: " (e) } "." }
                }
                h2 { "Figures" }
                @for (n, svg) in figures { figure { figcaption { (n) } (PreEscaped(svg)) } }
    };
    crate::page::page("ultimate-bound campaign", STYLE, body)
}
