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

/// The resolved mission of run `index` (validated; `hauv simulate --mission` replays it).
///
/// # Example
/// ```
/// use hauv_campaign::{CampaignSpec, draw::draw_mission};
/// let spec = CampaignSpec::default();
/// assert_eq!(draw_mission(&spec, 1, 9), draw_mission(&spec, 1, 9)); // reproducible
/// assert_ne!(draw_mission(&spec, 1, 9), draw_mission(&spec, 1, 10));
/// ```
pub fn draw_mission(spec: &CampaignSpec, seed: u64, index: u64) -> Mission {
    let mut rng = run_rng(seed, index);
    let real = rng.random_range(0.0..1.0) < spec.allocation_fraction;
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
    m.name = format!("campaign run {index} (seed {seed})");
    let f = uniform(&mut rng, &spec.current_force);
    let dir = uniform(&mut rng, &spec.current_direction);
    m.current = SeaCurrent::Force {
        f_w: [f, 0.0, 0.0],
        angles_w: [0.0, 0.0, dir],
    };
    m.start[0] += uniform(&mut rng, &spec.start_offset);
    m.start[1] += uniform(&mut rng, &spec.start_offset);
    let dx = uniform(&mut rng, &spec.station_offset);
    let dy = uniform(&mut rng, &spec.station_offset);
    let dz = uniform(&mut rng, &spec.depth_offset);
    let n = m.phases.len();
    for (k, p) in m.phases.iter_mut().enumerate() {
        p.to[0] += dx;
        p.to[1] += dy;
        if k + 1 < n {
            p.to[2] = (p.to[2] + dz).max(1.0); // the last phase resurfaces
        }
    }
    let c = &mut m.controller_params;
    c.m_s = uniform(&mut rng, &spec.mass_scale);
    c.i_s = uniform(&mut rng, &spec.inertia_scale);
    c.m_a = uniform(&mut rng, &spec.added_mass_scale);
    c.d_l = uniform(&mut rng, &spec.linear_damping_scale);
    c.d_q = uniform(&mut rng, &spec.quadratic_damping_scale);
    for k in 0..3 {
        c.cog_offset[k] = uniform(&mut rng, &spec.cog_offset);
    }
    c.why = Some("drawn by the campaign".into());
    if let Some(r) = &spec.k2_scale {
        let s = uniform(&mut rng, r);
        m.controller.k2 = m.controller.k2.map(|k| k * s);
    }
    // half the runs with the law the corrected proof needs (−½Ṁz₂), half with the paper's
    m.controller.mdot_compensation = rng.random_range(0.0..1.0) < 0.5;
    m
}
