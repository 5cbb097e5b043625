//! The campaign over all its runs: is the bound respected, how conservative is it, which DOF
//! dominates φ, which runs violate what. Computed from the runs sorted by index, so it is the
//! same for any thread count or sharding.

use crate::analyse::RunResult;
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

/// Tightness (empirical / theoretical radius) for one group of runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Tightness {
    /// Against φ/ϱ as printed (6 max ω*).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub printed: Option<Distribution>,
    /// Against ‖ω*‖₂/ϱ.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub l2: Option<Distribution>,
    /// Against the level-set bound.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub level: Option<Distribution>,
}

impl Tightness {
    fn of<'a>(runs: impl Iterator<Item = &'a RunResult> + Clone) -> Self {
        let f = |g: fn(&crate::analyse::RunStats) -> f64| {
            Distribution::of(
                runs.clone()
                    .filter_map(|r| r.stats.as_ref().map(g))
                    .collect(),
            )
        };
        Tightness {
            printed: f(|s| s.tightness_printed),
            l2: f(|s| s.tightness_l2),
            level: f(|s| s.tightness_level),
        }
    }
}

/// The campaign summary (`campaign.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSummary {
    /// Runs recorded.
    pub runs: usize,
    /// Runs that stopped early (diverged: no ultimate bound; their indices).
    pub failed: Vec<u64>,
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
    /// Tightness over all measured runs.
    pub tightness: Tightness,
    /// Tightness per actuation mode.
    pub tightness_per_mode: Vec<(String, Tightness)>,
    /// Tightness with the paper's law and with −½Ṁz₂.
    pub tightness_per_law: Vec<(String, Tightness)>,
    /// Runs whose empirical bound exceeds φ/ϱ as printed (the paper's claim fails there).
    pub exceeds_printed: Vec<u64>,
    /// Runs whose empirical bound exceeds the level-set bound.
    pub exceeds_level: Vec<u64>,
    /// Runs never inside the printed ball after settling.
    pub never_inside: Vec<u64>,
    /// Runs (failed ones included, up to where they stopped) with at least one integrated
    /// Eq. 16 violation, with the paper's law.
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
    /// The radius φ/ϱ as printed over the runs \[the units of z\].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub radius_printed: Option<Distribution>,
    /// The empirical bound over the runs.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub empirical: Option<Distribution>,
    /// Parameter drift over long station keeping, per adaptation law.
    pub drift: Vec<DriftSeries>,
}

/// DOF names in the order of ν.
pub const DOF: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];

/// Summarises runs (any order: they are sorted by index first).
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_one, summarise};
/// use std::sync::atomic::AtomicBool;
/// let (r, _) = run_one(&CampaignSpec::default(), 1, 0, &hauv_model::ValidParams::folaga(), &AtomicBool::new(true));
/// let s = summarise(&[r], vec![]);
/// assert_eq!((s.runs, s.failed.clone(), s.measured), (1, vec![0], 0));
/// ```
pub fn summarise(runs: &[RunResult], drift: Vec<DriftSeries>) -> CampaignSummary {
    let mut runs: Vec<&RunResult> = runs.iter().collect();
    runs.sort_by_key(|r| r.index);
    // the bound's statistics use the runs that completed: a run that diverged has no ultimate
    // bound at all (it is listed in `failed`); Eq. 16 is checked on every measured run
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
    let law = |mdot: bool| {
        let group: Vec<&&RunResult> = with_stats
            .iter()
            .filter(|r| r.mdot_compensation == mdot)
            .collect();
        let v: Vec<u64> = group
            .iter()
            .filter(|r| st(r).eq16_violations > 0)
            .map(|r| r.index)
            .collect();
        let (bad, all) = group.iter().fold((0usize, 0usize), |(b, a), r| {
            let s = st(r);
            (b + s.eq16_violations, a + s.eq16_pairs)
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
    let (vp, rp) = law(false);
    let (vm, rm) = law(true);
    let mut dominant = [0usize; 6];
    for r in &measured {
        let w = st(r).omega_star;
        let i = (0..6).fold(0, |k, i| if w[i] > w[k] { i } else { k });
        dominant[i] += 1;
    }
    CampaignSummary {
        runs: runs.len(),
        failed: runs
            .iter()
            .filter(|r| r.failure.is_some())
            .map(|r| r.index)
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
        tightness: Tightness::of(measured.iter().copied()),
        tightness_per_mode,
        tightness_per_law,
        exceeds_printed: ids(&|s| s.empirical > s.radius_printed),
        exceeds_level: ids(&|s| s.empirical > s.radius_level),
        never_inside: ids(&|s| s.outside_fraction >= 1.0),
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
        radius_printed: Distribution::of(measured.iter().map(|r| st(r).radius_printed).collect()),
        empirical: Distribution::of(measured.iter().map(|r| st(r).empirical).collect()),
        drift,
    }
}
