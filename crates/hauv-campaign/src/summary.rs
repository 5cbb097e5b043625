//! The campaign over all its runs: is the bound respected, how conservative is it, which DOF
//! dominates φ, which runs violate what. Computed from the runs sorted by index, so it is the
//! same for any thread count or sharding.

use crate::analyse::{FailureClass, RunResult, RunTightness, tightness};
use crate::campaign::DriftSeries;
use serde::{Deserialize, Serialize};

/// Quantiles of a sample.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Distribution {
    /// Sample size.
    pub n: usize,
    /// Least value.
    pub min: f64,
    /// Median.
    pub median: f64,
    /// 90th percentile.
    pub p90: f64,
    /// Largest value.
    pub max: f64,
}

impl Distribution {
    /// Quantiles by the nearest-rank rule; `None` for an empty sample.
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::Distribution;
    /// let d = Distribution::of(vec![3.0, 1.0, 2.0, f64::NAN]).unwrap(); // non-finite values dropped
    /// assert_eq!((d.n, d.min, d.median, d.max), (3, 1.0, 2.0, 3.0));
    /// assert!(Distribution::of(vec![]).is_none());
    /// ```
    pub fn of(mut xs: Vec<f64>) -> Option<Self> {
        xs.retain(|x| x.is_finite());
        if xs.is_empty() {
            return None;
        }
        xs.sort_by(|a, b| a.total_cmp(b));
        let q = |p: f64| xs[((p * xs.len() as f64).ceil() as usize).clamp(1, xs.len()) - 1];
        Some(Distribution {
            n: xs.len(),
            min: xs[0],
            median: q(0.5),
            p90: q(0.9),
            max: xs[xs.len() - 1],
        })
    }
}

/// Tightness (empirical ultimate bound / radius) for one group of runs, per radius.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tightness {
    /// Against φ/ϱ as printed (6 max ω*).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub printed: Option<Distribution>,
    /// Against ‖ω*‖₂/ϱ (Cauchy–Schwarz).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cauchy_schwarz: Option<Distribution>,
    /// Against the block-wise radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub block: Option<Distribution>,
    /// Against the region's radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub region: Option<Distribution>,
    /// Against the level-set radius (the ultimate bound the argument gives).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level: Option<Distribution>,
    /// The scaled variant: each component of z against its own level-set bound.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scaled: Option<Distribution>,
    /// Runs with an infinite tightness (a zero radius and ‖z‖ > 0), per radius; they are
    /// not in the distributions, and they exceed the radius.
    pub infinite: Vec<(String, usize)>,
}

type Pick = fn(&RunTightness) -> Option<f64>;
const PICKS: [(&str, Pick); 6] = [
    ("printed", |t| t.printed),
    ("cauchy_schwarz", |t| t.cauchy_schwarz),
    ("block", |t| t.block),
    ("region", |t| t.region),
    ("level", |t| t.level),
    ("scaled", |t| t.scaled),
];

impl Tightness {
    fn of<'a>(runs: impl Iterator<Item = &'a RunResult> + Clone) -> Self {
        let stats = runs.filter_map(|r| r.stats.as_ref());
        let d = |k: usize| {
            Distribution::of(
                stats
                    .clone()
                    .filter_map(|s| PICKS[k].1(&s.tightness))
                    .collect(),
            )
        };
        Tightness {
            printed: d(0),
            cauchy_schwarz: d(1),
            block: d(2),
            region: d(3),
            level: d(4),
            scaled: d(5),
            infinite: PICKS
                .iter()
                .map(|(n, f)| {
                    (
                        n.to_string(),
                        stats.clone().filter(|s| f(&s.tightness).is_none()).count(),
                    )
                })
                .collect(),
        }
    }
}

/// One window of the sensitivity row: the sup‖z‖ over the holds from `after` · τ* after
/// arrival, over the measured runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindowSummary {
    /// Start of the window after arrival, in multiples of τ*.
    pub after: f64,
    /// The sup over the runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub sup: Option<Distribution>,
    /// Its tightness against the printed radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tightness_printed: Option<Distribution>,
    /// Runs whose sup exceeds the printed radius.
    pub exceeds_printed: usize,
    /// Runs whose sup exceeds the level-set radius.
    pub exceeds_level: usize,
}

/// A run whose chattering DOF's adapted fuzzy gain passed what its sampled loop tolerates
/// ([`crate::failure`]), with the numbers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Chatter {
    /// Run index.
    pub run: u64,
    /// The DOF that chattered.
    pub dof: String,
    /// The controller rate \[Hz\].
    pub rate: f64,
    /// When the chatter was flagged \[s\].
    pub onset: f64,
    /// The fuzzy gain $g_F = -Q'(0)^T\beta$ there.
    pub gain: f64,
    /// The largest the sampled loop tolerates, on the controller's inertia estimate.
    pub limit: f64,
    /// The same on the plant's inertia.
    pub limit_plant: f64,
    /// Whether the run then diverged.
    pub diverged: bool,
}

/// The runs of one controller rate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RateSummary {
    /// The rate \[Hz\].
    pub rate: f64,
    /// Runs flown at it.
    pub runs: usize,
    /// Those that failed by divergence (any cause).
    pub diverged: Vec<u64>,
    /// Completed runs among them that chattered.
    pub chattering: Vec<u64>,
    /// Tightness of the ultimate bound against the printed radius.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tightness_printed: Option<Distribution>,
}

/// The campaign summary (`campaign.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSummary {
    /// Runs recorded.
    pub runs: usize,
    /// Runs that stopped early (their indices).
    pub failed: Vec<u64>,
    /// Those that diverged (any cause): the only failures that are evidence against UUB.
    #[serde(default)]
    pub diverged: Vec<u64>,
    /// The failed runs by cause (`sampled-data instability (roll)`, `heading loss, then
    /// divergence`, `divergence (pitch)`, `model error`, `resource limit`, `integrator step
    /// too small`): only a divergence is evidence against UUB, and a sampled-data
    /// instability only against the sampled implementation.
    #[serde(default)]
    pub failure_classes: Vec<(String, Vec<u64>)>,
    /// Completed runs in which chatter was flagged (a sampled loop at its stability limit
    /// that did not diverge in the time flown: their statistics are in, but say so).
    #[serde(default)]
    pub chattering: Vec<u64>,
    /// Completed runs that lost their heading (|ψ̃| > 0.5 rad) at some point.
    #[serde(default)]
    pub heading_lost: Vec<u64>,
    /// Runs per controller rate \[Hz\] (from what each run drew), with their failures.
    #[serde(default)]
    pub per_rate: Vec<RateSummary>,
    /// Every run in which chatter was flagged, with its fuzzy gain and the sampled limit.
    #[serde(default)]
    pub chatter: Vec<Chatter>,
    /// Completed runs with measurements: the population of every bound statistic below.
    pub measured: usize,
    /// Completed runs whose measurements could not be computed (`analysis_error` in
    /// runs.jsonl says why): in neither `failed` nor `measured`, and never dropped.
    #[serde(default)]
    pub unanalysable: Vec<u64>,
    /// Run indices of the campaign (of its shard) with no line in runs.jsonl: an unfinished,
    /// interrupted or partially merged campaign. Filled by the reader that knows the spec.
    #[serde(default)]
    pub missing: Vec<u64>,
    /// Lines of runs.jsonl that could not be read (their runs are in `missing` unless a good
    /// line for the same run exists).
    #[serde(default)]
    pub unreadable_lines: usize,
    /// Runs per actuation mode.
    pub per_mode: Vec<(String, usize)>,
    /// The slowest closed-loop time constant τ* over the runs \[s\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tau_star: Option<Distribution>,
    /// Tightness of the ultimate bound over all measured runs.
    pub tightness: Tightness,
    /// Tightness per actuation mode.
    pub tightness_per_mode: Vec<(String, Tightness)>,
    /// Tightness with the paper's law and with −½Ṁz₂.
    pub tightness_per_law: Vec<(String, Tightness)>,
    /// The sensitivity row: the sup over windows from 1×, 3×, 10× τ* after arrival.
    pub windows: Vec<WindowSummary>,
    /// Runs whose ultimate bound exceeds φ/ϱ as printed (Eq. 17 mis-stated there; not a
    /// failure of UUB).
    pub exceeds_printed: Vec<u64>,
    /// Runs whose ultimate bound exceeds the level-set radius.
    pub exceeds_level: Vec<u64>,
    /// Runs never inside the printed ball after settling.
    pub never_inside: Vec<u64>,
    /// Runs (failed ones included, up to where they stopped) with at least one integrated
    /// Eq. 15 violation (unrelaxed, ω*), with the paper's law.
    #[serde(default)]
    pub eq15_violating_paper_law: Vec<u64>,
    /// The same with −½Ṁz₂.
    #[serde(default)]
    pub eq15_violating_mdot_law: Vec<u64>,
    /// Violating pairs / checked pairs of Eq. 15, paper's law.
    #[serde(default)]
    pub eq15_rate_paper_law: f64,
    /// The same with −½Ṁz₂.
    #[serde(default)]
    pub eq15_rate_mdot_law: f64,
    /// Runs with at least one integrated Eq. 16 violation, with the paper's law.
    pub eq16_violating_paper_law: Vec<u64>,
    /// The same with −½Ṁz₂.
    pub eq16_violating_mdot_law: Vec<u64>,
    /// Violating pairs / checked pairs, paper's law.
    pub eq16_rate_paper_law: f64,
    /// Violating pairs / checked pairs, −½Ṁz₂.
    pub eq16_rate_mdot_law: f64,
    /// How often each DOF's ω* is the largest (it sets φ).
    pub dominant_dof: Vec<(String, usize)>,
    /// ω* per DOF over the runs.
    pub omega_star: Vec<(String, Distribution)>,
    /// Runs where the LP's ω* exceeds the least-squares error (must be none: a cross-check).
    pub lp_above_ls: Vec<u64>,
    /// Each radius over the runs \[the units of z\], loosest first.
    pub radii: Vec<(String, Distribution)>,
    /// The empirical ultimate bound over the runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub empirical: Option<Distribution>,
    /// sup‖z‖ over every settled sample, moving references included.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub empirical_settled: Option<Distribution>,
    /// Parameter drift over long station keeping, per adaptation law.
    pub drift: Vec<DriftSeries>,
}

/// DOF names in the order of ν.
pub const DOF: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

impl CampaignSummary {
    /// The headline, counting every run: "K of N runs inside φ/ϱ as printed (F failed:
    /// classes …; A unanalysable; M missing)".
    ///
    /// # Example
    /// ```
    /// let s = hauv_campaign::summarise(&[], vec![]);
    /// assert_eq!(s.headline(), "0 of 0 runs: ultimate sup‖z‖ inside φ/ϱ as printed");
    /// ```
    pub fn headline(&self) -> String {
        let inside = self.measured - self.exceeds_printed.len();
        let mut h = format!(
            "{inside} of {} runs: ultimate sup‖z‖ inside φ/ϱ as printed",
            self.runs
        );
        let mut extra = Vec::new();
        if !self.failed.is_empty() {
            let classes: Vec<String> = self
                .failure_classes
                .iter()
                .map(|(c, ids)| format!("{} {c}", ids.len()))
                .collect();
            extra.push(format!(
                "{} failed: {}",
                self.failed.len(),
                classes.join(", ")
            ));
        }
        if !self.exceeds_printed.is_empty() {
            extra.push(format!("{} outside", self.exceeds_printed.len()));
        }
        if !self.unanalysable.is_empty() {
            extra.push(format!("{} unanalysable", self.unanalysable.len()));
        }
        if !self.missing.is_empty() {
            extra.push(format!("{} missing", self.missing.len()));
        }
        if !extra.is_empty() {
            h += &format!(" ({})", extra.join("; "));
        }
        if let Some(t) = &self.tightness.printed {
            h += &format!("; tightness median {:.4}, worst {:.4}", t.median, t.max);
        }
        h
    }
}

/// Summarises runs (any order: they are sorted by index first).
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_one, summarise};
/// use std::sync::atomic::AtomicBool;
/// let (r, _) = run_one(&CampaignSpec::default(), 1, 0, &hauv_model::ValidParams::folaga(), &AtomicBool::new(true));
/// let s = summarise(&[r], vec![]);
/// assert_eq!((s.runs, s.failed.clone(), s.measured), (1, vec![0], 0));
/// assert_eq!(s.failure_classes, vec![("interrupted".to_string(), vec![0])]);
/// ```
pub fn summarise(runs: &[RunResult], drift: Vec<DriftSeries>) -> CampaignSummary {
    let mut runs: Vec<&RunResult> = runs.iter().collect();
    runs.sort_by_key(|r| r.index);
    // the bound's statistics use the runs that completed: a run that diverged has no ultimate
    // bound at all (it is listed in `failed`); Eq. 15–16 are checked on every run with stats
    let measured: Vec<&RunResult> = runs
        .iter()
        .copied()
        .filter(|r| r.stats.is_some() && r.failure.is_none())
        .collect();
    let with_stats: Vec<&RunResult> = runs.iter().copied().filter(|r| r.stats.is_some()).collect();
    let st = |r: &&RunResult| r.stats.clone().expect("measured");
    let modes = ["paper", "allocation"];
    let per_mode = modes
        .iter()
        .map(|m| {
            (
                m.to_string(),
                runs.iter().filter(|r| r.actuation.name() == *m).count(),
            )
        })
        .collect();
    let tightness_per_mode = modes
        .iter()
        .map(|m| {
            (
                m.to_string(),
                Tightness::of(
                    measured
                        .iter()
                        .copied()
                        .filter(move |r| r.actuation.name() == *m),
                ),
            )
        })
        .collect();
    let tightness_per_law = [("paper law", false), ("−½Ṁz₂ law", true)]
        .iter()
        .map(|(n, b)| {
            (
                n.to_string(),
                Tightness::of(
                    measured
                        .iter()
                        .copied()
                        .filter(move |r| r.mdot_compensation == *b),
                ),
            )
        })
        .collect();
    let ids = |f: &dyn Fn(&crate::analyse::RunStats) -> bool| -> Vec<u64> {
        measured
            .iter()
            .filter(|r| f(&st(r)))
            .map(|r| r.index)
            .collect()
    };
    let law = |mdot: bool, pick: fn(&crate::analyse::RunStats) -> usize| {
        let group: Vec<&&RunResult> = with_stats
            .iter()
            .filter(|r| r.mdot_compensation == mdot)
            .collect();
        let v: Vec<u64> = group
            .iter()
            .filter(|r| pick(&st(r)) > 0)
            .map(|r| r.index)
            .collect();
        let (bad, all) = group.iter().fold((0usize, 0usize), |(b, a), r| {
            let s = st(r);
            (b + pick(&s), a + s.eq16_pairs)
        });
        (
            v,
            if all > 0 {
                bad as f64 / all as f64
            } else {
                0.0
            },
        )
    };
    let (v15p, r15p) = law(false, |s| s.eq15_violations);
    let (v15m, r15m) = law(true, |s| s.eq15_violations);
    let (vp, rp) = law(false, |s| s.eq16_violations);
    let (vm, rm) = law(true, |s| s.eq16_violations);
    let mut dominant = [0usize; 6];
    for r in &measured {
        let w = st(r).omega_star;
        let i = (0..6).fold(0, |k, i| if w[i] > w[k] { i } else { k });
        dominant[i] += 1;
    }
    let failed: Vec<&RunResult> = runs
        .iter()
        .copied()
        .filter(|r| r.failure.is_some())
        .collect();
    let mut failure_classes: Vec<(String, Vec<u64>)> = Vec::new();
    for r in &failed {
        let name = match (&r.cause, r.failure_class) {
            (Some(c), _) => c.clone(),
            (None, Some(c)) => c.name().to_string(),
            (None, None) => "unclassified".to_string(),
        };
        match failure_classes.iter_mut().find(|(n, _)| *n == name) {
            Some((_, v)) => v.push(r.index),
            None => failure_classes.push((name, vec![r.index])),
        }
    }
    failure_classes.sort();
    let windows = crate::analyse::WINDOWS
        .iter()
        .enumerate()
        .map(|(k, &after)| {
            let sup = |r: &&RunResult| st(r).windows.get(k).map(|w| w.sup);
            WindowSummary {
                after,
                sup: Distribution::of(measured.iter().filter_map(sup).collect()),
                tightness_printed: Distribution::of(
                    measured
                        .iter()
                        .filter_map(|r| sup(r).and_then(|e| tightness(e, st(r).radii.printed)))
                        .collect(),
                ),
                exceeds_printed: measured
                    .iter()
                    .filter(|r| sup(r).is_some_and(|e| e > st(r).radii.printed))
                    .count(),
                exceeds_level: measured
                    .iter()
                    .filter(|r| sup(r).is_some_and(|e| e > st(r).radii.level))
                    .count(),
            }
        })
        .collect();
    let radius_names = ["printed", "cauchy_schwarz", "block", "region", "level"];
    let flagged = |f: fn(&hauv_sim::watch::Flag) -> bool| -> Vec<u64> {
        measured
            .iter()
            .filter(|r| r.flags.iter().any(f))
            .map(|r| r.index)
            .collect()
    };
    let chattering = flagged(|f| matches!(f, hauv_sim::watch::Flag::Chatter { .. }));
    let heading_lost = flagged(|f| matches!(f, hauv_sim::watch::Flag::HeadingLoss { .. }));
    let rate_of = |r: &RunResult| r.drawn_value("controller_rate");
    let mut rates: Vec<f64> = runs.iter().filter_map(|r| rate_of(r)).collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    let per_rate = rates
        .iter()
        .map(|&rate| {
            let at: Vec<&RunResult> = runs
                .iter()
                .copied()
                .filter(|r| rate_of(r) == Some(rate))
                .collect();
            RateSummary {
                rate,
                runs: at.len(),
                diverged: at
                    .iter()
                    .filter(|r| r.failure_class == Some(FailureClass::Divergence))
                    .map(|r| r.index)
                    .collect(),
                chattering: at
                    .iter()
                    .filter(|r| chattering.contains(&r.index))
                    .map(|r| r.index)
                    .collect(),
                tightness_printed: Tightness::of(
                    at.iter().copied().filter(|r| r.failure.is_none()),
                )
                .printed,
            }
        })
        .collect();
    CampaignSummary {
        runs: runs.len(),
        failed: failed.iter().map(|r| r.index).collect(),
        diverged: failed
            .iter()
            .filter(|r| r.failure_class == Some(FailureClass::Divergence))
            .map(|r| r.index)
            .collect(),
        failure_classes,
        chattering,
        heading_lost,
        per_rate,
        chatter: runs
            .iter()
            .filter_map(|r| {
                let (t, dof) = r.flags.iter().find_map(|f| match f {
                    hauv_sim::watch::Flag::Chatter { t, dof } => Some((*t, *dof)),
                    _ => None,
                })?;
                let l = r.sampled_loop.as_ref()?;
                Some(Chatter {
                    run: r.index,
                    dof: DOF[dof].to_string(),
                    rate: 1.0 / l.sample_time,
                    onset: t,
                    gain: l.slope_at_chatter?,
                    limit: l.slope_limit[dof],
                    limit_plant: l.slope_limit_plant[dof],
                    diverged: r.failure_class == Some(FailureClass::Divergence),
                })
            })
            .collect(),
        measured: measured.len(),
        unanalysable: runs
            .iter()
            .filter(|r| r.failure.is_none() && r.stats.is_none())
            .map(|r| r.index)
            .collect(),
        missing: Vec::new(),
        unreadable_lines: 0,
        per_mode,
        tau_star: Distribution::of(measured.iter().map(|r| st(r).tau_star).collect()),
        tightness: Tightness::of(measured.iter().copied()),
        tightness_per_mode,
        tightness_per_law,
        windows,
        exceeds_printed: ids(&|s| s.empirical > s.radii.printed),
        exceeds_level: ids(&|s| s.empirical > s.radii.level),
        never_inside: ids(&|s| s.outside_fraction >= 1.0),
        eq15_violating_paper_law: v15p,
        eq15_violating_mdot_law: v15m,
        eq15_rate_paper_law: r15p,
        eq15_rate_mdot_law: r15m,
        eq16_violating_paper_law: vp,
        eq16_violating_mdot_law: vm,
        eq16_rate_paper_law: rp,
        eq16_rate_mdot_law: rm,
        dominant_dof: DOF
            .iter()
            .zip(dominant)
            .map(|(n, c)| (n.to_string(), c))
            .collect(),
        omega_star: (0..6)
            .filter_map(|i| {
                Distribution::of(measured.iter().map(|r| st(r).omega_star[i]).collect())
                    .map(|d| (DOF[i].to_string(), d))
            })
            .collect(),
        // LP minimax ≤ LS max error, up to the LP's tolerance (1e-6 relative)
        lp_above_ls: ids(&|s| {
            (0..6).any(|i| s.omega_star[i] > s.omega_ls[i] * (1.0 + 1e-6) + 1e-9)
        }),
        radii: radius_names
            .iter()
            .enumerate()
            .filter_map(|(k, n)| {
                Distribution::of(measured.iter().map(|r| st(r).radii.named()[k].1).collect())
                    .map(|d| (n.to_string(), d))
            })
            .collect(),
        empirical: Distribution::of(measured.iter().map(|r| st(r).empirical).collect()),
        empirical_settled: Distribution::of(
            measured.iter().map(|r| st(r).empirical_settled).collect(),
        ),
        drift,
    }
}
