//! The drawn missions against the spec they come from: every drawn number inside its range
//! (and exactly the value of a degenerate range), one station offset shared by every phase,
//! the depth offset on every phase but the resurfacing one and never shallower than 1 m, the
//! actuation family by `allocation_fraction`, K₂ scaled only when asked, and both laws drawn.

use hauv_campaign::draw::draw_mission;
use hauv_campaign::{CampaignSpec, Range};
use hauv_model::SeaCurrent;
use hauv_sim::{Actuation, Mission};

fn inside(x: f64, r: &Range) -> bool {
    r.min <= x && x <= r.max
}

fn point(v: f64) -> Range {
    Range {
        min: v,
        max: v,
        why: String::new(),
    }
}

#[test]
fn every_drawn_number_is_inside_its_range() {
    let spec = CampaignSpec::default();
    let (mut real, mut mdot) = (0, 0);
    for i in 0..300 {
        let m = draw_mission(&spec, 4, i);
        let base = match m.actuation {
            Actuation::Allocation => {
                real += 1;
                Mission::sampling_real()
            }
            _ => Mission::sampling(),
        };
        let SeaCurrent::Force { f_w, angles_w } = m.current else {
            panic!("a force current")
        };
        assert!(inside(f_w[0], &spec.current_force) && f_w[1] == 0.0 && f_w[2] == 0.0);
        assert!(inside(angles_w[2], &spec.current_direction) && angles_w[..2] == [0.0, 0.0]);
        for k in 0..2 {
            assert!(inside(m.start[k] - base.start[k], &spec.start_offset));
        }
        assert_eq!(m.start[2..], base.start[2..]);
        let n = m.phases.len();
        let (dx, dy) = (
            m.phases[0].to[0] - base.phases[0].to[0],
            m.phases[0].to[1] - base.phases[0].to[1],
        );
        assert!(inside(dx, &spec.station_offset) && inside(dy, &spec.station_offset));
        for (k, (p, b)) in m.phases.iter().zip(&base.phases).enumerate() {
            // one offset for the whole station (rounding of x + dx − x: 1 ulp of the position)
            assert!(
                ((p.to[0] - b.to[0]) - dx).abs() < 1e-12
                    && ((p.to[1] - b.to[1]) - dy).abs() < 1e-12
            );
            if k + 1 < n {
                assert!(p.to[2] >= 1.0);
                let dz = p.to[2] - b.to[2];
                assert!(p.to[2] == 1.0 || inside(dz, &spec.depth_offset), "{dz}");
            } else {
                assert_eq!(p.to[2], b.to[2], "the last phase resurfaces");
            }
            assert_eq!(p.to[3], b.to[3]);
        }
        let c = &m.controller_params;
        assert!(inside(c.m_s, &spec.mass_scale) && inside(c.i_s, &spec.inertia_scale));
        assert!(inside(c.m_a, &spec.added_mass_scale));
        assert!(inside(c.d_l, &spec.linear_damping_scale));
        assert!(inside(c.d_q, &spec.quadratic_damping_scale));
        assert!(c.cog_offset.iter().all(|x| inside(*x, &spec.cog_offset)));
        assert_eq!(
            m.controller.k2, base.controller.k2,
            "K₂ is not varied by default"
        );
        mdot += usize::from(m.controller.mdot_compensation);
        assert!(m.name.contains(&format!("run {i} ")));
    }
    // 20 % real actuation, half the runs with −½Ṁz₂: binomial, 300 draws, ±5σ
    assert!((35..=85).contains(&real), "{real}");
    assert!((107..=193).contains(&mdot), "{mdot}");
}

#[test]
fn degenerate_ranges_and_fractions_are_exact() {
    let mut spec = CampaignSpec {
        current_force: point(2.5),
        current_direction: point(0.25),
        start_offset: point(1.0),
        station_offset: point(-3.0),
        depth_offset: point(-100.0), // pushes every station above 1 m: clamped there
        mass_scale: point(1.02),
        inertia_scale: point(0.9),
        added_mass_scale: point(1.1),
        linear_damping_scale: point(0.8),
        quadratic_damping_scale: point(1.2),
        cog_offset: point(0.001),
        k2_scale: Some(point(2.0)),
        ..Default::default()
    };
    for (fraction, family) in [(0.0, Actuation::Paper), (1.0, Actuation::Allocation)] {
        spec.allocation_fraction = fraction;
        for i in 0..20 {
            let m = draw_mission(&spec, 9, i);
            assert_eq!(m.actuation, family);
            let base = if family == Actuation::Paper {
                Mission::sampling()
            } else {
                Mission::sampling_real()
            };
            assert_eq!(
                m.current,
                SeaCurrent::Force {
                    f_w: [2.5, 0.0, 0.0],
                    angles_w: [0.0, 0.0, 0.25]
                }
            );
            assert_eq!(m.start[0], base.start[0] + 1.0);
            assert_eq!(m.start[1], base.start[1] + 1.0);
            let n = m.phases.len();
            for (k, (p, b)) in m.phases.iter().zip(&base.phases).enumerate() {
                assert_eq!(p.to[0], b.to[0] - 3.0);
                assert_eq!(p.to[1], b.to[1] - 3.0);
                assert_eq!(p.to[2], if k + 1 < n { 1.0 } else { b.to[2] });
            }
            let c = &m.controller_params;
            assert_eq!(
                (c.m_s, c.i_s, c.m_a, c.d_l, c.d_q),
                (1.02, 0.9, 1.1, 0.8, 1.2)
            );
            assert_eq!(c.cog_offset, [0.001; 3]);
            let k2: Vec<f64> = base.controller.k2.iter().map(|k| k * 2.0).collect();
            assert_eq!(m.controller.k2.to_vec(), k2);
        }
    }
}

/// A range with room in it is sampled across that room: over 400 runs the current's force
/// (uniform on its range) lands in each quarter of the range. P(a quarter empty) =
/// 4·(3/4)^400 ≈ 10⁻⁴⁹, and the seed is fixed, so this is a test of the drawing, not of luck.
#[test]
fn a_range_is_drawn_across_it() {
    let spec = CampaignSpec::default();
    let r = &spec.current_force;
    assert!(r.max > r.min, "the default current force is a range");
    let mut quarters = [0usize; 4];
    for i in 0..400 {
        let SeaCurrent::Force { f_w, .. } = draw_mission(&spec, 11, i).current else {
            panic!("a force current")
        };
        let k = (((f_w[0] - r.min) / (r.max - r.min)) * 4.0).floor() as usize;
        quarters[k.min(3)] += 1;
    }
    assert!(quarters.iter().all(|n| *n > 0), "{quarters:?}");
}

/// A seed names the same missions in every version: a published campaign's (seed, run) is
/// replayable later. The first 16 runs of seed 1 under the default spec, which law each flies
/// (1: −½Ṁz₂ compensated) and with which actuation (R: allocation onto the jets, I: ideal τ),
/// as drawn when this test was written. A change here must be deliberate (and said in the
/// docs/campaign.md): it re-deals every published campaign.
#[test]
fn a_seed_draws_the_same_missions_in_every_version() {
    let spec = CampaignSpec::default();
    let (mut law, mut act) = (String::new(), String::new());
    for i in 0..16 {
        let m = draw_mission(&spec, 1, i);
        law.push(if m.controller.mdot_compensation {
            '1'
        } else {
            '0'
        });
        act.push(match m.actuation {
            Actuation::Allocation => 'R',
            _ => 'I',
        });
    }
    assert_eq!(law, "0110011011100100");
    assert_eq!(act, "IIIIIIIIRIIIIIIR");
}

/// The corner check judges only the mission families the spec flies: a station 800 m further
/// out on both axes, with the longest station hold (2000 s) and a log row per 20 Hz
/// controller sample, fits the default 2·10⁵ log rows for `sampling` (≈ 6 900 s) but not
/// for `sampling-real` (its 0.4 m/s transit: ≈ 11 500 s), so it is accepted with no
/// allocation runs and refused, naming the field, as soon as there are any.
#[test]
fn the_corner_check_covers_the_families_the_spec_flies() {
    use hauv_campaign::draw::check_corners;
    let far = |fraction: f64| CampaignSpec {
        allocation_fraction: fraction,
        station_offset: Range {
            min: 0.0,
            max: 800.0,
            why: "far".into(),
        },
        controller_rates: vec![20.0],
        ..CampaignSpec::default()
    };
    assert_eq!(check_corners(&far(0.0)), Ok(()));
    for f in [0.2, 1.0] {
        let (field, why) = check_corners(&far(f)).unwrap_err();
        assert_eq!(field, "station_offset", "{why}");
    }
}

/// A drawn controller rate keeps the plant step a divisor of its sample time (a zero-order
/// hold holds the control over whole steps): the largest step no longer than the mission's
/// 20 ms — one step a 50 Hz sample, three of 1/60 s a 20 Hz one — so that any rate is flown,
/// 30 Hz (whose 33.3 ms sample 20 ms does not divide) included, with a valid mission.
#[test]
fn the_plant_step_divides_every_drawn_sample_time() {
    let dt = Mission::sampling().sim.dt;
    for (rate, steps) in [(50.0, 1), (20.0, 3), (30.0, 2), (1.0, 50), (1000.0, 1)] {
        let spec = CampaignSpec {
            controller_rates: vec![rate],
            ..CampaignSpec::default()
        };
        for i in 0..8 {
            let m = draw_mission(&spec, 1, i);
            let ts = m.controller.sample_time;
            assert_eq!(ts, 1.0 / rate);
            assert!(m.sim.dt <= dt, "{rate} Hz: {}", m.sim.dt);
            // a whole number of steps, to the rounding of one division
            let n = ts / m.sim.dt;
            assert!((n - steps as f64).abs() < 1e-12, "{rate} Hz: {n}");
            assert!(m.validated("drawn").is_ok(), "{rate} Hz");
        }
    }
}

/// A rate that breaks a limit on its own is blamed on `controller_rates`, whatever the other
/// ranges: the corner of every other field flies the list's first rate, so checked first a
/// bad first rate was blamed on the first range, `current_force` (found at 1000 Hz, whose
/// log has more rows than the default limit allows).
#[test]
fn a_rate_that_breaks_a_limit_is_blamed_on_the_rates() {
    for rates in [vec![1000.0], vec![1000.0, 50.0], vec![50.0, 1000.0]] {
        let spec = hauv_campaign::CampaignSpec {
            controller_rates: rates.clone(),
            ..Default::default()
        };
        let (field, why) = hauv_campaign::draw::check_corners(&spec).unwrap_err();
        assert_eq!(field, "controller_rates", "{rates:?}: {why}");
        assert!(why.contains("controller_rates at its"), "{rates:?}: {why}");
    }
}
