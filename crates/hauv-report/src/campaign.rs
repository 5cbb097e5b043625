//! A campaign's outputs: campaign.json, tightness.svg, bound_vs_empirical.svg, omega.svg,
//! drift.svg and report.html, answering in words what the campaign measured.

use crate::figures::{Series, color, figure, panel, scatter_panel};
use hauv_campaign::summary::DOF;
use hauv_campaign::{CampaignSummary, Distribution, RunResult};

fn pts(
    runs: &[RunResult],
    f: impl Fn(&hauv_campaign::RunStats) -> Option<(f64, f64)>,
) -> Vec<(f64, f64)> {
    runs.iter()
        .filter_map(|r| r.stats.as_ref().and_then(&f))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// The four campaign figures, by file name.
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_one, summarise};
/// use std::sync::atomic::AtomicBool;
/// let (r, _) = run_one(&CampaignSpec::default(), 1, 0, &hauv_model::ValidParams::folaga(), &AtomicBool::new(false));
/// let s = summarise(&[r.clone()], vec![]);
/// let figs = hauv_report::campaign::campaign_figures(&[r], &s).unwrap();
/// assert_eq!(figs.len(), 4);
/// ```
pub fn campaign_figures(
    runs: &[RunResult],
    s: &CampaignSummary,
) -> Result<Vec<(&'static str, String)>, String> {
    // histogram of log10(tightness) for the three radii, as step curves over 30 bins
    let tight = figure((1000, 480), 1, 1, |a| {
        let series: Vec<Series> = [
            ("φ/ϱ as printed", 0usize),
            ("‖ω*‖₂/ϱ", 1),
            ("level-set bound", 2),
        ]
        .iter()
        .map(|(name, k)| {
            let xs: Vec<f64> = runs
                .iter()
                .filter_map(|r| r.stats.as_ref())
                .map(|st| match k {
                    0 => st.tightness_printed,
                    1 => st.tightness_l2,
                    _ => st.tightness_level,
                })
                .filter(|x| *x > 0.0)
                .map(f64::log10)
                .collect();
            Series {
                name: name.to_string(),
                points: histogram(&xs, -4.0, 1.0, 50),
                color: color(*k),
                dashed: false,
            }
        })
        .collect();
        panel(
            &a[0],
            "tightness = empirical sup‖z‖ / theoretical radius (runs per bin)",
            "log₁₀ tightness",
            "runs",
            &series,
            false,
        )
    })?;
    let bound = figure((1000, 600), 1, 1, |a| {
        let p = pts(runs, |st| {
            Some((st.radius_printed.log10(), st.empirical.log10()))
        });
        let l = pts(runs, |st| {
            Some((st.radius_l2.log10(), st.empirical.log10()))
        });
        let all: Vec<f64> = p.iter().chain(&l).flat_map(|(x, y)| [*x, *y]).collect();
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
                name: "‖ω*‖₂/ϱ".into(),
                points: l,
                color: color(1),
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
            "one point per run: theoretical radius vs empirical sup‖z‖ (below the line: bound respected)",
            "log₁₀ radius",
            "log₁₀ empirical sup‖z‖",
            &series,
        )
    })?;
    let omega = figure((1000, 600), 1, 1, |a| {
        let series: Vec<Series> = (0..6)
            .map(|i| Series {
                name: format!("ω*_{} ({})", i + 1, DOF[i]),
                points: pts(runs, |st| {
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

/// report.html: the answers in words, with the numbers, and the figures.
///
/// # Example
/// ```
/// use hauv_campaign::summarise;
/// let html = hauv_report::campaign::campaign_html(&summarise(&[], vec![]), &[], 1);
/// assert!(html.starts_with("<!DOCTYPE html>") || html.starts_with("<!doctype html>"), "{}", &html[..40]);
/// ```
pub fn campaign_html(s: &CampaignSummary, figures: &[(&str, String)], seed: u64) -> String {
    use maud::{DOCTYPE, PreEscaped, html};
    let measured = s.measured.max(1) as f64;
    let dominant = s
        .dominant_dof
        .iter()
        .max_by_key(|(_, c)| *c)
        .map(|(n, c)| format!("{n} ({c} of {} runs)", s.measured))
        .unwrap_or_default();
    let page = html! {
        (DOCTYPE)
        html {
            head {
                meta charset="utf-8";
                title { "hauv — ultimate-bound campaign" }
                style { (PreEscaped("body{font-family:sans-serif;max-width:1100px;margin:auto;padding:1em;line-height:1.45}h2{margin-top:1.6em}figure{margin:1em 0}figcaption{color:#555}code{background:#f4f4f4;padding:0 3px}")) }
            }
            body {
                h1 { "How tight is the ultimate bound φ/ϱ of Sec. IV?" }
                p { (s.runs) " runs (seed " (seed) "), " (s.measured) " with measurements, " (s.failed.len()) " stopped early; per mode: "
                    @for (m, n) in &s.per_mode { (m) " " (n) "; " } }
                @if !s.failed.is_empty() {
                    h2 { "Runs that diverged" }
                    p { (s.failed.len()) " of " (s.runs) " runs (" (f(100.0 * s.failed.len() as f64 / s.runs.max(1) as f64, 1)) " %) stopped early — the state left the plausible range (an angular rate beyond 20 rad/s, or a speed beyond 20 m/s) — so on them the claim of uniform ultimate boundedness fails outright, as simulated: " (list(&s.failed)) ". Each run's failure, with its time and last finite state, is in runs.jsonl; the statistics below are over the " (s.measured) " runs that completed." }
                }
                @if !s.unanalysable.is_empty() || !s.missing.is_empty() || s.unreadable_lines > 0 {
                    h2 { "Runs without measurements" }
                    p { "Every run of the spec is accounted for. Completed but unanalysable (no statistic could be computed: too few settled samples, a failed fit, a number that is not finite; `analysis_error` in runs.jsonl says why): " (s.unanalysable.len()) " — " (list(&s.unanalysable)) ". Missing (no result in runs.jsonl: an unfinished, interrupted or incompletely merged campaign): " (s.missing.len()) " — " (plain_list(&s.missing)) ". Unreadable lines of runs.jsonl: " (s.unreadable_lines) ". None of these enters the statistics below." }
                }
                h2 { "Is the paper's bound respected?" }
                p { "In " (s.measured - s.exceeds_printed.len()) " of " (s.measured) " runs (" (f(100.0 * (s.measured - s.exceeds_printed.len()) as f64 / measured, 1)) " %) the empirical sup‖z(t)‖₂ over the settled part of the phases stays inside φ/ϱ as printed, φ = 6 max ωᵢ* with ωᵢ* the best approximation error the rule base could achieve on that run. Runs where it does not: " (list(&s.exceeds_printed)) ". Runs never inside the printed ball after settling: " (list(&s.never_inside)) ". Runs beyond even the level-set bound: " (list(&s.exceeds_level)) "." }
                h2 { "How conservative is it?" }
                p { "Tightness = empirical / theoretical. Against φ/ϱ as printed: " (dist(&s.tightness.printed, 4)) ". Against the tightest constant the same argument allows, ‖ω*‖₂/ϱ (Cauchy–Schwarz; √6·max ωᵢ* is in between): " (dist(&s.tightness.l2, 4)) ". Against the bound the level-set argument really gives (× √(max(1, λmax M)/min(1, λmin M)), because V weights z₂ by M): " (dist(&s.tightness.level, 5)) ". A tightness far below 1 means the bound is valid but says little about the error one will see." }
                @for (m, t) in &s.tightness_per_mode { p { "Mode " (m) ", printed: " (dist(&t.printed, 4)) "." } }
                h2 { "Which DOF's ω dominates φ?" }
                p { "The largest ωᵢ* (which sets φ) is most often in " (dominant) ". Counts: " @for (n, c) in &s.dominant_dof { (n) " " (c) "; " } }
                @for (n, d) in &s.omega_star { p { "ω* " (n) ": " (dist(&Some(d.clone()), 4)) } }
                p { "Cross-check: runs where the LP's ω* exceeds the least-squares fit's max error (impossible for a correct minimax): " (list(&s.lp_above_ls)) "." }
                h2 { "Does Eq. 16 hold along the trajectories, and with which law?" }
                p { "Eq. 16 integrated between consecutive 2 Hz samples, V(t₂) − V(t₁) ≤ ∫‖z‖(φ − ϱ‖z‖)dt with V including ½Σ‖βᵢ − βᵢ*‖²: violating sample pairs " (f(100.0 * s.eq16_rate_paper_law, 3)) " % with the paper's law (runs: " (list(&s.eq16_violating_paper_law)) "), " (f(100.0 * s.eq16_rate_mdot_law, 3)) " % with the law the corrected proof needs, −½Ṁz₂ (runs: " (list(&s.eq16_violating_mdot_law)) ")." }
                @for (m, t) in &s.tightness_per_law { p { (m) ", tightness (printed): " (dist(&t.printed, 4)) "." } }
                h2 { "Does β drift?" }
                @for d in &s.drift {
                    p { (d.law) ": ‖β‖ from " (f(d.beta_norm.first().map(|x| x.1).unwrap_or(0.0), 3)) " to " (f(d.beta_norm.last().map(|x| x.1).unwrap_or(0.0), 3)) " over " (f(d.beta_norm.last().map(|x| x.0).unwrap_or(0.0) / 3600.0, 2)) " h, largest "
                        (f(d.beta_norm.iter().map(|x| x.1).fold(0.0, f64::max), 3)) "; position error over the last hour ≤ " (f(d.max_position_error, 4)) " m"
                        @if let Some(e) = &d.failure { "; stopped: " (e) } "." }
                }
                h2 { "Figures" }
                @for (n, svg) in figures { figure { figcaption { (n) } (PreEscaped(svg)) } }
            }
        }
    };
    page.into_string()
}
