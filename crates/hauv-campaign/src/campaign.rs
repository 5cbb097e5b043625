//! Running a campaign: the runs of a shard in parallel (rayon), each drawn, simulated,
//! measured and dropped; and the long station-keeping runs that show parameter drift.

use crate::analyse::{RunResult, analyse};
use crate::draw::resolved_mission;
use crate::spec::CampaignSpec;
use hauv_model::ValidParams;
use hauv_sim::{Limits, Mission, Record, simulate_into, simulate_with};
use serde::{Deserialize, Serialize};
use std::sync::atomic::AtomicBool;

/// Which runs a process does: `index % count == k`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// This shard, 0-based.
    pub k: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Shard = Shard { k: 0, count: 1 };

    /// Parses `K/N` (0 ≤ K < N).
    ///
    /// # Example
    /// ```
    /// use hauv_campaign::Shard;
    /// assert_eq!(Shard::parse("2/8"), Ok(Shard { k: 2, count: 8 }));
    /// assert!(Shard::parse("8/8").is_err() && Shard::parse("x").is_err());
    /// ```
    pub fn parse(s: &str) -> Result<Self, String> {
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| format!("expected K/N, found `{s}`"))?;
        let k: u64 = k
            .trim()
            .parse()
            .map_err(|_| format!("K in `{s}` is not a number"))?;
        let n: u64 = n
            .trim()
            .parse()
            .map_err(|_| format!("N in `{s}` is not a number"))?;
        if n == 0 || k >= n {
            return Err(format!("expected 0 ≤ K < N, found {k}/{n}"));
        }
        Ok(Shard { k, count: n })
    }

    /// Whether run `index` belongs to this shard.
    ///
    /// # Example
    /// ```
    /// let s = hauv_campaign::Shard { k: 1, count: 4 };
    /// assert!(s.owns(5) && !s.owns(6)); // index % count == k
    /// ```
    pub fn owns(&self, index: u64) -> bool {
        index % self.count == self.k
    }
}

/// Draws, simulates and measures run `index`; returns the result and the resolved mission.
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_one};
/// use std::sync::atomic::AtomicBool;
/// // with the stop flag already raised the run ends at once, marked interrupted
/// let (r, m) = run_one(&CampaignSpec::default(), 1, 3, &hauv_model::ValidParams::folaga(), &AtomicBool::new(true));
/// assert!(r.failure.unwrap().contains("interrupted"));
/// let p = hauv_model::ValidParams::folaga();
/// assert_eq!(m, hauv_campaign::draw::resolved_mission(&CampaignSpec::default(), 1, 3, &p)); // the mission it flew
/// ```
pub fn run_one(
    spec: &CampaignSpec,
    seed: u64,
    index: u64,
    params: &ValidParams,
    stop: &AtomicBool,
) -> (RunResult, Mission) {
    run_one_reusing(spec, seed, index, params, stop, &mut Vec::new())
}

/// [`run_one`] logging into `buffer` ([`hauv_sim::simulate_into`]), which comes back holding
/// no record and the capacity of the largest log it has held: a worker that passes the same
/// buffer to each of its runs maps a run's log from the kernel once, not once a run.
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_one, run_one_reusing};
/// use std::sync::atomic::AtomicBool;
/// let (spec, p, stop) = (CampaignSpec::default(), hauv_model::ValidParams::folaga(), AtomicBool::new(true));
/// let mut buffer = Vec::with_capacity(8);
/// let (r, _) = run_one_reusing(&spec, 1, 3, &p, &stop, &mut buffer);
/// assert!(buffer.is_empty() && buffer.capacity() >= 8);
/// assert_eq!(r, run_one(&spec, 1, 3, &p, &stop).0);
/// ```
pub fn run_one_reusing(
    spec: &CampaignSpec,
    seed: u64,
    index: u64,
    params: &ValidParams,
    stop: &AtomicBool,
    buffer: &mut Vec<Record>,
) -> (RunResult, Mission) {
    let mission = resolved_mission(spec, seed, index, params);
    let limits = Limits::default();
    let run = simulate_into(
        &mission,
        params,
        &limits,
        stop,
        &mut |_| {},
        std::mem::take(buffer),
    );
    let mut r = analyse(index, &run, &mission, params);
    r.drawn = crate::draw::draw(spec, seed, index).1;
    *buffer = run.log.records;
    buffer.clear();
    (r, mission)
}

/// Runs the given indices on `threads` threads, calling `done` (from one thread at a time) for
/// every finished run in completion order; a run's time series lives only inside its task.
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, run_indices};
/// use std::sync::atomic::AtomicBool;
/// use std::sync::Mutex;
/// let seen = Mutex::new(Vec::new());
/// // stopped before it starts: no run is recorded (a resume would do them all)
/// run_indices(&CampaignSpec::default(), 1, &[0, 1, 2], &hauv_model::ValidParams::folaga(), 2,
///             &AtomicBool::new(true), &|r, _| seen.lock().unwrap().push(r.index)).unwrap();
/// assert!(seen.lock().unwrap().is_empty());
/// ```
pub fn run_indices(
    spec: &CampaignSpec,
    seed: u64,
    indices: &[u64],
    params: &ValidParams,
    threads: usize,
    stop: &AtomicBool,
    done: &(dyn Fn(RunResult, Mission) + Sync),
) -> Result<(), String> {
    use rayon::prelude::*;
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(|e| e.to_string())?;
    pool.install(|| {
        // each worker's runs share one log buffer (`for_each_init` makes one per rayon job)
        indices.par_iter().for_each_init(Vec::new, |buffer, &i| {
            if stop.load(std::sync::atomic::Ordering::Relaxed) {
                return;
            }
            let (r, m) = run_one_reusing(spec, seed, i, params, stop, buffer);
            // an interrupted run is not finished: it is not recorded (resume redoes it)
            if !matches!(&r.failure, Some(f) if f.contains("interrupted")) {
                done(r, m);
            }
        })
    });
    Ok(())
}

/// ‖β‖ over a long station keeping, for one adaptation law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DriftSeries {
    /// The law: `paper` (Eq. 14), `sigma-modification`, `projection`.
    pub law: String,
    /// (t \[s\], ‖β‖) every 30 s.
    pub beta_norm: Vec<(f64, f64)>,
    /// Largest position error over the last hour \[m\].
    pub max_position_error: f64,
    /// Why it stopped early, if it did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub failure: Option<String>,
}

/// Station keeping at the start point against the built-in 3 N current for
/// `spec.drift_duration` seconds with the paper's
/// law, with σ-modification (σ = 0.01: a β of 10 decays at 0.1/s without excitation) and with
/// projection onto |β_ij| ≤ 5 (the default mission reaches |β_ij| = 3.36, so the box acts
/// only on drift beyond normal flight).
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, drift_runs};
/// use std::sync::atomic::AtomicBool;
/// let d = drift_runs(&CampaignSpec::default(), &hauv_model::ValidParams::folaga(), &AtomicBool::new(true));
/// let laws: Vec<&str> = d.iter().map(|s| s.law.as_str()).collect();
/// assert_eq!(laws, ["paper", "sigma-modification", "projection"]);
/// assert!(d.iter().all(|s| s.failure.is_some())); // interrupted at once
/// ```
pub fn drift_runs(
    spec: &CampaignSpec,
    params: &ValidParams,
    stop: &AtomicBool,
) -> Vec<DriftSeries> {
    let laws: [(&str, f64, Option<f64>); 3] = [
        ("paper", 0.0, None),
        ("sigma-modification", 0.01, None),
        ("projection", 0.0, Some(5.0)),
    ];
    let base = {
        let mut m = Mission::sampling();
        m.name = "parameter drift: station keeping".into();
        // hold the start point (0.5 m deep): no move, only the current to fight
        let to = [m.start[0], m.start[1], m.start[2], m.start[5]];
        m.phases.truncate(1);
        m.phases[0].name = "station".into();
        m.phases[0].to = to;
        m.phases[0].hold = spec.drift_duration;
        m.phases[0].why = Some("hold the start point against the current".into());
        m.sim.log_every = 5.0;
        m
    };
    std::thread::scope(|s| {
        let handles: Vec<_> = laws
            .iter()
            .map(|(name, sigma, bx)| {
                let mut m = base.clone();
                m.controller.fuzzy.sigma_mod = *sigma;
                m.controller.fuzzy.beta_box = *bx;
                s.spawn(move || {
                    let run = simulate_with(&m, params, &Limits::default(), stop, &mut |_| {});
                    let recs = &run.log.records;
                    DriftSeries {
                        law: name.to_string(),
                        beta_norm: recs
                            .iter()
                            .step_by(6)
                            .map(|r| (r.t, r.beta.iter().map(|b| b * b).sum::<f64>().sqrt()))
                            .collect(),
                        max_position_error: max_over_last_hour(
                            recs.iter()
                                .map(|r| (r.t, r.eta_tilde.fixed_rows::<3>(0).norm())),
                        ),
                        failure: run.failure.as_ref().map(|e| e.to_string()),
                    }
                })
            })
            .collect();
        handles.into_iter().filter_map(|h| h.join().ok()).collect()
    })
}

/// The largest value of a time series over its last hour, $t \ge t_{end} - 3600$ s (all of
/// it when shorter); 0 for an empty series.
fn max_over_last_hour(series: impl Iterator<Item = (f64, f64)>) -> f64 {
    let series: Vec<(f64, f64)> = series.collect();
    let t_end = series.last().map_or(0.0, |s| s.0);
    series
        .iter()
        .filter(|s| s.0 >= t_end - 3600.0)
        .map(|s| s.1)
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::max_over_last_hour;

    /// Two hours logged every 5 s: an error early on is outside the last hour, one at its
    /// first instant (t = 3600 s of 7200) is inside; a run shorter than an hour counts whole.
    #[test]
    fn the_drift_error_is_taken_over_the_last_hour() {
        // one spike of 9 m at t_s on a floor of 0.1 m
        let series = |t_s: f64| {
            (0..=1440).map(move |k| {
                let t = 5.0 * k as f64;
                (t, if t == t_s { 9.0 } else { 0.1 })
            })
        };
        assert_eq!(max_over_last_hour(series(100.0)), 0.1);
        assert_eq!(max_over_last_hour(series(3595.0)), 0.1);
        assert_eq!(max_over_last_hour(series(3600.0)), 9.0);
        assert_eq!(max_over_last_hour(series(7200.0)), 9.0);
        let short = [(0.0, 3.0), (5.0, 0.2), (600.0, 0.1)];
        assert_eq!(max_over_last_hour(short.into_iter()), 3.0);
        assert_eq!(max_over_last_hour(std::iter::empty()), 0.0);
    }
}
