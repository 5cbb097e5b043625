//! Every rule of `Mission::validated` at its bound: accepted exactly at it, refused just
//! beyond, with the field named as spelled in a mission file. Also the warnings and the
//! built-in missions by name.

use super::*;

/// The field the built-in mission, edited by `f`, is refused for; `None` if accepted.
fn refused(f: impl Fn(&mut Mission)) -> Option<String> {
    let mut m = Mission::sampling();
    f(&mut m);
    m.validated("mine.json")
        .err()
        .map(|e| e.field().expect("a field").to_string())
}

#[track_caller]
fn ok(f: impl Fn(&mut Mission)) {
    let r = refused(f);
    assert_eq!(r, None, "{r:?}");
}

#[track_caller]
fn named(field: &str, f: impl Fn(&mut Mission)) {
    assert_eq!(refused(f).as_deref(), Some(field));
}

/// One part in 10¹² beyond a bound, away from zero: beyond any rounding of the check.
fn beyond(x: f64) -> f64 {
    x * (1.0 + 1e-12)
}

#[test]
fn the_start_is_in_the_water_on_a_flat_earth_and_not_pitched_past_60_degrees() {
    for i in [0, 1] {
        for s in [1.0, -1.0] {
            ok(|m| m.start[i] = s * MAX_HORIZONTAL);
            named(&format!("start[{i}]"), |m| {
                m.start[i] = s * beyond(MAX_HORIZONTAL)
            });
        }
    }
    ok(|m| m.start[2] = 0.0);
    ok(|m| m.start[2] = MAX_DEPTH);
    named("start[2]", |m| m.start[2] = -1e-12);
    named("start[2]", |m| m.start[2] = beyond(MAX_DEPTH));
    named("start[1]", |m| m.start[1] = f64::NAN);
    for i in [3, 5] {
        ok(|m| m.start[i] = -MAX_ANGLE);
        named(&format!("start[{i}]"), |m| m.start[i] = beyond(MAX_ANGLE));
    }
    named("start[4]", |m| m.start[4] = f64::INFINITY);
    // cos θ ≥ 1/2, |θ| ≤ 60° (60° itself is left out: its cosine rounds to either side of ½
    // depending on the libm)
    ok(|m| m.start[4] = -59.999f64.to_radians());
    named("start", |m| m.start[4] = 60.001f64.to_radians());
}

#[test]
fn each_phase_has_a_target_in_the_water_and_positive_bounded_rates() {
    named("phases", |m| m.phases.clear());
    ok(|m| m.phases[1].to[2] = MAX_DEPTH);
    named("phases[1].to[2]", |m| m.phases[1].to[2] = -0.5);
    named("phases[2].to[0]", |m| {
        m.phases[2].to[0] = beyond(MAX_HORIZONTAL)
    });
    ok(|m| m.phases[0].to[3] = MAX_ANGLE);
    named("phases[0].to[3]", |m| m.phases[0].to[3] = beyond(MAX_ANGLE));
    named("phases[0].to[3]", |m| m.phases[0].to[3] = f64::NAN);
    for (field, bound) in [("v_max", MAX_SPEED), ("w_max", MAX_ANGULAR_RATE)] {
        let set = move |m: &mut Mission, v: f64| match field {
            "v_max" => m.phases[1].v_max = v,
            _ => m.phases[1].w_max = v,
        };
        ok(|m| set(m, bound));
        ok(|m| set(m, 1e-300));
        for bad in [0.0, -1.0, beyond(bound), f64::NAN] {
            named(&format!("phases[1].{field}"), |m| set(m, bad));
        }
    }
    ok(|m| m.phases[0].hold = 0.0);
    // a pitched path: up to ±45°, nose up or down, and the reference carries it
    ok(|m| m.phases[2].pitch = MAX_PITCH_TARGET);
    ok(|m| m.phases[2].pitch = -MAX_PITCH_TARGET);
    for bad in [
        beyond(MAX_PITCH_TARGET),
        -beyond(MAX_PITCH_TARGET),
        f64::NAN,
    ] {
        named("phases[2].pitch", |m| m.phases[2].pitch = bad);
    }
    let mut m = Mission::sampling();
    m.phases[1].pitch = 0.3;
    let (r, w) = m.reference();
    assert!((r.at(w[1].arrive + 1.0).eta[4] - 0.3).abs() < 1e-3);
    assert!(r.at(0.0).eta[4].abs() < 1e-100); // the sigmoid's far tail
    named("phases[2].hold", |m| m.phases[2].hold = -1e-12);
    named("phases[2].hold", |m| m.phases[2].hold = f64::INFINITY);
}

#[test]
fn the_current_is_bounded_by_magnitude_and_its_frame_by_angle() {
    // (3, 4, 0)·1000 N has magnitude 5000 N exactly; (3, 4, 0) m/s, 5 m/s
    let force = |f_w: [f64; 3], angles_w: [f64; 3]| SeaCurrent::Force { f_w, angles_w };
    ok(|m| m.current = force([3000.0, 4000.0, 0.0], [0.0, 0.0, MAX_ANGLE]));
    assert_eq!(MAX_CURRENT_FORCE, 5000.0);
    named("current.f_w", |m| {
        m.current = force([3000.0, 4000.0, 1e-3], [0.0; 3])
    });
    named("current.f_w", |m| {
        m.current = force([f64::NAN, 0.0, 0.0], [0.0; 3])
    });
    for i in 0..3 {
        let mut a = [0.0; 3];
        a[i] = beyond(MAX_ANGLE);
        named(&format!("current.angles_w[{i}]"), |m| {
            m.current = force([1.0, 0.0, 0.0], a)
        });
    }
    named("current.angles_w[1]", |m| {
        m.current = force([1.0, 0.0, 0.0], [0.0, f64::NAN, 0.0])
    });
    let flow = |v_n: [f64; 3]| SeaCurrent::RelativeVelocity { v_n };
    assert_eq!(MAX_CURRENT_SPEED, 5.0);
    ok(|m| m.current = flow([3.0, 0.0, 4.0]));
    named("current.v_n", |m| m.current = flow([3.0, 1e-6, 4.0]));
    ok(|m| m.current = SeaCurrent::None);
}

#[test]
fn the_allocation_and_controller_settings_are_named_under_their_section() {
    named("allocation.max_iter", |m| m.allocation.max_iter = 0);
    named("controller.sample_time", |m| m.controller.sample_time = 0.0);
    named("controller.k2[3]", |m| m.controller.k2[3] = -1.0);
}

#[test]
fn the_plant_step_divides_the_sample_time_and_the_tolerances_are_meetable() {
    let ts = Mission::sampling().controller.sample_time;
    ok(|m| m.sim.dt = ts);
    ok(|m| m.sim.dt = ts / 5.0);
    for bad in [0.0, -0.01, beyond(ts), f64::NAN, ts / 3.5] {
        named("sim.dt", |m| m.sim.dt = bad);
    }
    // a hand-typed divisor may be off by rounding: 1e-9 relative of the step count is allowed
    ok(|m| m.sim.dt = ts / 1000.0 * (1.0 + 5e-12));
    named("sim.dt", |m| m.sim.dt = ts / 1000.0 * (1.0 + 5e-9));
    ok(|m| m.sim.rtol = 1e-14);
    named("sim.rtol", |m| m.sim.rtol = 0.99e-14);
    named("sim.rtol", |m| m.sim.rtol = f64::NAN);
    named("sim.rtol", |m| m.sim.rtol = f64::INFINITY);
    named("sim.atol", |m| m.sim.atol = 0.0);
    named("sim.log_every", |m| m.sim.log_every = -0.5);
    ok(|m| m.sim.tail = 0.0);
    named("sim.tail", |m| m.sim.tail = -1e-12);
    named("sim.tail", |m| m.sim.tail = f64::NAN);
}

#[test]
fn the_controllers_parameter_errors_are_positive_scales_and_a_small_cog_offset() {
    let set = |m: &mut Mission, k: usize, v: f64| {
        let c = &mut m.controller_params;
        *[&mut c.m_s, &mut c.i_s, &mut c.m_a, &mut c.d_l, &mut c.d_q][k] = v;
    };
    for (k, name) in ["m_s", "I_s", "M_A", "D_l", "D_q"].iter().enumerate() {
        ok(|m| set(m, k, crate::MIN_MODEL_SCALE));
        ok(|m| set(m, k, crate::MAX_MODEL_SCALE));
        for bad in [
            0.0,
            -1.0,
            f64::INFINITY,
            1e-300,
            crate::MIN_MODEL_SCALE * (1.0 - 1e-12),
            crate::MAX_MODEL_SCALE * (1.0 + 1e-12),
        ] {
            named(&format!("controller_params.{name}"), |m| set(m, k, bad));
        }
    }
    for i in 0..3 {
        ok(|m| m.controller_params.cog_offset[i] = -0.05);
        named(&format!("controller_params.cog_offset[{i}]"), |m| {
            m.controller_params.cog_offset[i] = beyond(0.05)
        });
    }
}

#[test]
fn a_phase_faster_than_the_published_top_speed_is_a_warning_naming_it() {
    let mut m = Mission::sampling();
    assert!(m.warnings().is_empty());
    m.phases[0].v_max = PUBLISHED_TOP_SPEED;
    assert!(m.warnings().is_empty(), "at the top speed: no warning");
    m.phases[2].v_max = beyond(PUBLISHED_TOP_SPEED);
    m.phases[1].v_max = 5.0;
    let w = m.warnings();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].starts_with("phases[1].v_max = 5 m/s"), "{}", w[0]);
    assert!(w[1].starts_with("phases[2].v_max"), "{}", w[1]);
}

#[test]
fn the_built_in_missions_are_found_by_name() {
    assert_eq!(Mission::builtin("sampling"), Some(Mission::sampling()));
    assert_eq!(
        Mission::builtin("sampling-real"),
        Some(Mission::sampling_real())
    );
    assert_eq!(
        Mission::builtin("sampling-pitched"),
        Some(Mission::sampling_pitched())
    );
    assert_ne!(Mission::sampling(), Mission::sampling_real());
    assert_eq!(Mission::builtin("Sampling"), None);
    for m in [
        Mission::sampling(),
        Mission::sampling_real(),
        Mission::sampling_pitched(),
    ] {
        m.validated("built-in")
            .expect("a built-in mission is valid");
    }
}

/// The controller's model is the plant's with the mission's errors applied as documented:
/// each scale multiplies its parameter, a heavier mass estimate displaces more (so the
/// estimate is still trimmed at the same ballast), and the COG offset δ moves Λ by m δ.
#[test]
fn the_controllers_estimates_are_the_plants_with_the_documented_errors() {
    let plant = VehicleParams::folaga();
    let mut m = Mission::sampling();
    m.controller_params = ParamScale {
        m_s: 1.1,
        i_s: 1.2,
        m_a: 0.8,
        d_l: 0.7,
        d_q: 1.25,
        cog_offset: [0.01, -0.02, 0.005],
        why: None,
    };
    let e = m.controller_estimates(&plant);
    assert_eq!(e.m_s, plant.m_s * 1.1);
    // the same neutral ballast (to rounding of ρ∇ ≈ 31 kg)
    assert!((e.eps_b_neutral() - plant.eps_b_neutral()).abs() < 1e-13);
    for r in 0..3 {
        for c in 0..3 {
            assert_eq!(e.i_s[r][c], plant.i_s[r][c] * 1.2);
        }
    }
    for r in 0..6 {
        for c in 0..6 {
            assert_eq!(e.m_a[r][c], plant.m_a[r][c] * 0.8);
        }
        assert_eq!(e.d_l[r], plant.d_l[r] * 0.7);
        assert_eq!(e.d_q[r], plant.d_q[r] * 1.25);
    }
    let mass = e.m_s + e.eps_b_neutral();
    for i in 0..3 {
        let expected = plant.lambda[i] + mass * m.controller_params.cog_offset[i];
        assert!((e.lambda[i] - expected).abs() < 1e-15, "Λ[{i}]");
    }
    // and with no errors, the plant itself
    m.controller_params = ParamScale {
        m_s: 1.0,
        i_s: 1.0,
        m_a: 1.0,
        d_l: 1.0,
        d_q: 1.0,
        cog_offset: [0.0; 3],
        why: None,
    };
    assert_eq!(m.controller_estimates(&plant), plant);
}

/// The refusal's reason for the mission `f` makes of the built-in one.
fn reason(f: impl Fn(&mut Mission)) -> String {
    let mut m = Mission::sampling();
    f(&mut m);
    match m.validated("t.json") {
        Err(MissionError::Invalid { reason, .. }) => reason,
        other => panic!("not refused for a field: {other:?}"),
    }
}

#[test]
fn each_rule_words_its_own_refusal() {
    // a zero step breaks the step's own rule, not only the divisor one after it
    assert_eq!(
        reason(|m| m.sim.dt = 0.0),
        "expected 0 < dt ≤ controller.sample_time = 0.02, found 0"
    );
    // a zero model scale is not positive, before it is out of range
    assert_eq!(
        reason(|m| m.controller_params.d_l = 0.0),
        "expected a positive scale, found 0"
    );
    assert_eq!(
        reason(|m| m.controller_params.d_l = 1e3),
        "expected a scale within [0.01, 100] (a model a hundred times off is no estimate), found 1000"
    );
    assert_eq!(
        reason(|m| m.phases[1].hold = -2.0),
        "expected ≥ 0, found -2"
    );
}
