//! One run's mission, drawn from the spec with a generator seeded by (campaign seed, index):
//! the same run is the same mission whatever the thread count or the sharding.

use crate::spec::{CampaignSpec, Range};
use hauv_model::SeaCurrent;
use hauv_sim::{Actuation, Mission};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The generator of run `index`: ChaCha8 seeded with the campaign seed, on stream `index`.
///
/// # Example
/// ```
/// use rand::RngExt;
/// let (mut a, mut b) = (hauv_campaign::draw::run_rng(1, 5), hauv_campaign::draw::run_rng(1, 5));
/// assert_eq!(a.random_range(0.0..1.0), b.random_range(0.0..1.0)); // one stream per (seed, run)
/// ```
pub fn run_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index);
    rng
}

fn uniform(rng: &mut ChaCha8Rng, r: &Range) -> f64 {
    if r.min == r.max {
        r.min
    } else {
        rng.random_range(r.min..=r.max)
    }
}

/// Where each drawn value comes from: the run's generator, or a corner of the spec's box
/// (for [`check_corners`]).
enum Pick<'a> {
    Rng(&'a mut ChaCha8Rng),
    /// `field` (or, with `None`, every range) at its max (`high`) or min; the others at their
    /// nominal value (0 for an offset, 1 for a scale) clamped into their range.
    Corner {
        field: Option<&'a str>,
        high: bool,
    },
}

impl Pick<'_> {
    fn value(&mut self, name: &str, r: &Range) -> f64 {
        match self {
            Pick::Rng(rng) => uniform(rng, r),
            Pick::Corner { field, high } => {
                if field.is_none_or(|f| f == name) {
                    if *high { r.max } else { r.min }
                } else {
                    // the others at their nominal value (no offset, an exact model), or the
                    // nearest end of their range: a field is judged on its own
                    let nominal: f64 = if name.ends_with("_scale") { 1.0 } else { 0.0 };
                    nominal.clamp(r.min, r.max)
                }
            }
        }
    }

    fn coin(&mut self, p: f64) -> bool {
        match self {
            Pick::Rng(rng) => rng.random_range(0.0..1.0) < p,
            Pick::Corner { high, .. } => *high,
        }
    }

    /// One of `xs` (not empty), uniformly; at a corner of `name` (or of every range) the
    /// largest or least, else the first.
    fn choice(&mut self, name: &str, xs: &[f64]) -> f64 {
        match self {
            Pick::Rng(rng) => xs[rng.random_range(0..xs.len())],
            Pick::Corner { field, high } => {
                if field.is_none_or(|f| f == name) {
                    let f = if *high { f64::max } else { f64::min };
                    xs.iter().copied().fold(xs[0], f)
                } else {
                    xs[0]
                }
            }
        }
    }
}

/// The resolved mission of run `index`. It is valid (`hauv simulate --mission` replays it)
/// whenever the spec passed [`CampaignSpec::validated`], which checks the missions drawn at
/// every corner of the spec's ranges ([`check_corners`]).
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, draw::draw_mission};
/// let spec = CampaignSpec::default();
/// assert_eq!(draw_mission(&spec, 1, 9), draw_mission(&spec, 1, 9)); // reproducible
/// assert_ne!(draw_mission(&spec, 1, 9), draw_mission(&spec, 1, 10));
/// ```
pub fn draw_mission(spec: &CampaignSpec, seed: u64, index: u64) -> Mission {
    draw(spec, seed, index).0
}

/// [`draw_mission`] and every value drawn for it, by name, in drawing order: `allocation`
/// (1 for the real-actuator family), each range (`start_offset.x`, `cog_offset.z`, …),
/// `mdot_compensation` (1 or 0) and `controller_rate` \[Hz\].
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, draw::draw};
/// let (m, drawn) = draw(&CampaignSpec::default(), 1, 0);
/// let rate = drawn.iter().find(|(n, _)| n == "controller_rate").unwrap().1;
/// assert_eq!(m.controller.sample_time, 1.0 / rate);
/// assert_eq!(drawn[0].0, "allocation");
/// ```
pub fn draw(spec: &CampaignSpec, seed: u64, index: u64) -> (Mission, Vec<(String, f64)>) {
    let mut rng = run_rng(seed, index);
    let real = rng.random_range(0.0..1.0) < spec.allocation_fraction;
    let mut drawn = vec![("allocation".to_string(), if real { 1.0 } else { 0.0 })];
    let mut m = build(spec, real, &mut Pick::Rng(&mut rng), &mut drawn);
    m.name = format!("campaign run {index} (seed {seed})");
    (m, drawn)
}

/// The longest station hold a campaign run is given \[s\]: 2000 s, 1.7 × what the built-in
/// gains need (10 τ* + 240 s ≈ 1200 s). Runs log every controller sample, so at 50 Hz the
/// longest mission the built-in spec draws, with this hold, stays within the default 2·10⁵
/// log rows (≈ 1.8·10⁵).
pub const MAX_STATION_HOLD: f64 = 2000.0;

/// The mission run `index` flies: [`draw_mission`], logged at every controller sample (ω*
/// and Eq. 15–16 are checked at the controller rate), with the station hold (the phase with
/// the longest hold) lengthened by $10\tau^*$ ([`crate::analyse::ULTIMATE_AFTER`]), τ* the
/// slowest closed-loop time constant on this plant ([`crate::settling::slowest`]), so that
/// the hold's last part, as long as the mission's own hold, is in the ultimate regime. The
/// hold is capped at [`MAX_STATION_HOLD`]; where the cap (or a loop that does not settle)
/// leaves no such part, the run is unanalysable and says why.
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, draw::{draw_mission, resolved_mission}};
/// let p = hauv_model::VehicleParams::folaga();
/// let (short, m) = (draw_mission(&CampaignSpec::default(), 1, 0), resolved_mission(&CampaignSpec::default(), 1, 0, &p));
/// let (tau, _) = hauv_campaign::settling::slowest(&short, &p).unwrap();
/// assert_eq!(m.phases[1].hold, short.phases[1].hold + 10.0 * tau); // 240 s + 10 τ*
/// assert_eq!(m.sim.log_every, m.controller.sample_time);
/// ```
pub fn resolved_mission(
    spec: &CampaignSpec,
    seed: u64,
    index: u64,
    plant: &hauv_model::VehicleParams,
) -> Mission {
    let mut m = draw_mission(spec, seed, index);
    let extra = crate::settling::slowest(&m, plant)
        .map(|(tau, _)| crate::analyse::ULTIMATE_AFTER * tau)
        .unwrap_or(0.0);
    lengthen_station_hold(&mut m, extra);
    m
}

/// Adds `extra` seconds to the longest hold (capped at [`MAX_STATION_HOLD`]) and logs at
/// the controller rate.
fn lengthen_station_hold(m: &mut Mission, extra: f64) {
    m.sim.log_every = m.controller.sample_time;
    let k = (0..m.phases.len()).fold(0, |k, i| {
        if m.phases[i].hold > m.phases[k].hold {
            i
        } else {
            k
        }
    });
    if let Some(p) = m.phases.get_mut(k) {
        p.hold = (p.hold + extra).min(MAX_STATION_HOLD).max(p.hold);
    }
}

/// The plant step a run at sample time `ts` integrates with: the largest step no longer than
/// the mission's `dt` that divides `ts` (a zero-order hold holds the control over whole
/// steps), $ts / \lceil ts/dt \rceil$. At the built-in missions' 20 ms, a 50 Hz run takes one
/// step a sample and a 20 Hz run three of 16.7 ms.
///
/// # Example
/// ```
/// use hauv_campaign::draw::plant_step;
/// assert_eq!(plant_step(0.02, 0.02), 0.02); // one step a sample
/// assert_eq!(plant_step(0.02, 0.05), 0.05 / 3.0); // 2.5 steps would not divide it: 3
/// assert_eq!(plant_step(0.02, 0.01), 0.01); // a sample shorter than the step: one step
/// ```
pub fn plant_step(dt: f64, ts: f64) -> f64 {
    // the quotient of two decimal values can land a rounding above an integer (0.06 / 0.02 =
    // 3.0000000000000004): that is not a fourth step
    let n = (ts / dt * (1.0 - 1e-12)).ceil().max(1.0);
    ts / n
}

/// The names of the spec's ranges in the order a run draws them.
pub const RANGE_FIELDS: [&str; 15] = [
    "current_force",
    "current_direction",
    "start_offset",
    "station_offset",
    "depth_offset",
    "mass_scale",
    "inertia_scale",
    "added_mass_scale",
    "linear_damping_scale",
    "quadratic_damping_scale",
    "cog_offset",
    "k2_scale",
    "controller_rates",
    "gamma_scale",
    "sigma_mod",
];

/// Checks that every mission the spec can draw is valid and within the default resource
/// limits: the missions drawn with each range at its min and at its max, and with all ranges at their min or all at their max, for each mission family the
/// spec flies. Every rule of [`Mission::validated`] and [`hauv_sim::Limits::check`] is an
/// interval on a value that one range moves monotonically, so the corners decide it.
/// The error names the spec's field and what the drawn mission breaks.
///
/// # Example
/// ```
/// let mut spec = hauv_campaign::CampaignSpec::default();
/// assert!(hauv_campaign::draw::check_corners(&spec).is_ok());
/// spec.cog_offset.max = 0.1; // beyond the mission's 0.05 m
/// let (field, why) = hauv_campaign::draw::check_corners(&spec).unwrap_err();
/// assert_eq!(field, "cog_offset");
/// assert!(why.contains("cog_offset"), "{why}");
/// ```
pub fn check_corners(spec: &CampaignSpec) -> Result<(), (String, String)> {
    let families: Vec<bool> = [false, true]
        .into_iter()
        .filter(|real| {
            if *real {
                spec.allocation_fraction > 0.0
            } else {
                spec.allocation_fraction < 1.0
            }
        })
        .collect();
    // the rates first: every other field's corner flies the list's first rate, so a rate
    // that breaks a rule on its own would otherwise be blamed on the first range checked
    let fields = RANGE_FIELDS
        .iter()
        .filter(|f| **f == "controller_rates")
        .chain(RANGE_FIELDS.iter().filter(|f| **f != "controller_rates"))
        .map(|f| Some(*f))
        .chain([None]);
    for field in fields {
        for high in [false, true] {
            for &real in &families {
                // with the longest station hold a run can be given
                let mut m = build(
                    spec,
                    real,
                    &mut Pick::Corner { field, high },
                    &mut Vec::new(),
                );
                lengthen_station_hold(&mut m, MAX_STATION_HOLD);
                let end = if high { "max" } else { "min" };
                let at = match field {
                    Some(f) => format!("{f} at its {end}"),
                    None => format!("every range at its {end}"),
                };
                let name = field.unwrap_or("ranges").to_string();
                let m = m
                    .validated(&format!("the mission drawn with {at}"))
                    .map_err(|e| (name.clone(), e.to_string()))?;
                hauv_sim::Limits::default()
                    .check(&m, &format!("the mission drawn with {at}"))
                    .map_err(|e| (name.clone(), e.to_string()))?;
            }
        }
    }
    Ok(())
}

/// The mission of one family (`real`: `sampling-real` with allocation) with every drawn value
/// taken from `pick`, in the order of [`RANGE_FIELDS`] (the order pins every published run).
fn build(
    spec: &CampaignSpec,
    real: bool,
    pick: &mut Pick,
    drawn: &mut Vec<(String, f64)>,
) -> Mission {
    let mut m = if real {
        Mission::sampling_real()
    } else {
        Mission::sampling()
    };
    m.actuation = if real {
        Actuation::Allocation
    } else {
        Actuation::Paper
    };
    // every value is drawn through here, and recorded under its name (and axis)
    let mut v = |name: &str, axis: &str, r: &Range| {
        let x = pick.value(name, r);
        drawn.push((format!("{name}{axis}"), x));
        x
    };
    let f = v("current_force", "", &spec.current_force);
    let dir = v("current_direction", "", &spec.current_direction);
    m.current = SeaCurrent::Force {
        f_w: [f, 0.0, 0.0],
        angles_w: [0.0, 0.0, dir],
    };
    m.start[0] += v("start_offset", ".x", &spec.start_offset);
    m.start[1] += v("start_offset", ".y", &spec.start_offset);
    let dx = v("station_offset", ".x", &spec.station_offset);
    let dy = v("station_offset", ".y", &spec.station_offset);
    let dz = v("depth_offset", "", &spec.depth_offset);
    let n = m.phases.len();
    for (k, p) in m.phases.iter_mut().enumerate() {
        p.to[0] += dx;
        p.to[1] += dy;
        if k + 1 < n {
            p.to[2] = (p.to[2] + dz).max(1.0); // the last phase resurfaces
        }
    }
    let c = &mut m.controller_params;
    c.m_s = v("mass_scale", "", &spec.mass_scale);
    c.i_s = v("inertia_scale", "", &spec.inertia_scale);
    c.m_a = v("added_mass_scale", "", &spec.added_mass_scale);
    c.d_l = v("linear_damping_scale", "", &spec.linear_damping_scale);
    c.d_q = v("quadratic_damping_scale", "", &spec.quadratic_damping_scale);
    for (k, axis) in [".x", ".y", ".z"].iter().enumerate() {
        c.cog_offset[k] = v("cog_offset", axis, &spec.cog_offset);
    }
    c.why = Some("drawn by the campaign".into());
    if let Some(r) = &spec.k2_scale {
        let s = v("k2_scale", "", r);
        m.controller.k2 = m.controller.k2.map(|k| k * s);
    }
    // half the runs with the law the corrected proof needs (−½Ṁz₂), half with the paper's
    m.controller.mdot_compensation = pick.coin(0.5);
    let mdot = if m.controller.mdot_compensation {
        1.0
    } else {
        0.0
    };
    drawn.push(("mdot_compensation".into(), mdot));
    // drawn after everything the published runs drew, so that those draws are unchanged
    if !spec.controller_rates.is_empty() {
        let rate = pick.choice("controller_rates", &spec.controller_rates);
        m.controller.sample_time = 1.0 / rate;
        m.sim.dt = plant_step(m.sim.dt, m.controller.sample_time);
        drawn.push(("controller_rate".into(), rate));
    }
    if let Some(r) = &spec.gamma_scale {
        let s = pick.value("gamma_scale", r);
        drawn.push(("gamma_scale".into(), s));
        m.controller.fuzzy.gamma = m.controller.fuzzy.gamma.map(|g| g * s);
    }
    if let Some(r) = &spec.sigma_mod {
        let s = pick.value("sigma_mod", r);
        drawn.push(("sigma_mod".into(), s));
        m.controller.fuzzy.sigma_mod = s;
    }
    m
}
