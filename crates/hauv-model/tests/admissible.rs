//! The admissible plant states (`check_state`, applied to every state a user gives): each
//! documented bound accepts the state exactly at it and refuses one just beyond it, naming
//! the field as spelled in a state file.

use hauv_model::{
    MAX_ANGLE, MAX_ANGULAR_RATE, MAX_DEPTH, MAX_HORIZONTAL, MAX_SPEED, PlantState, VehicleParams,
    check_state, min_z,
};

/// Just beyond a bound, away from zero: one part in 10¹² (a few hundred ulps), so that a
/// `>` turned into `>=` or `==` is seen, and no rounding of the check can hide it.
fn beyond(x: f64) -> f64 {
    x * (1.0 + 1e-12)
}

/// The field `check_state` names for the state edited by `f`, or `None` if it is accepted.
fn refused(p: &VehicleParams, f: impl Fn(&mut PlantState)) -> Option<String> {
    let mut x = PlantState::at_rest(p);
    f(&mut x);
    check_state(p, &x, "state.json")
        .err()
        .map(|e| e.field().expect("a field").to_string())
}

#[test]
fn the_hull_may_rise_a_radius_above_the_surface_and_sink_to_the_deepest_trench() {
    let mut p = VehicleParams::folaga();
    for d in [p.diameter, 0.3] {
        p.diameter = d;
        assert_eq!(min_z(&p), -d / 2.0, "D = {d}");
        assert_eq!(refused(&p, |x| x.eta[2] = -d / 2.0), None);
        assert_eq!(
            refused(&p, |x| x.eta[2] = beyond(-d / 2.0)).as_deref(),
            Some("eta[2]")
        );
    }
    let p = VehicleParams::folaga();
    assert_eq!(refused(&p, |x| x.eta[2] = MAX_DEPTH), None);
    assert_eq!(
        refused(&p, |x| x.eta[2] = beyond(MAX_DEPTH)).as_deref(),
        Some("eta[2]")
    );
}

#[test]
fn position_and_angles_are_bounded_each_in_its_own_field() {
    let p = VehicleParams::folaga();
    // "a thousand turns"
    assert_eq!(MAX_ANGLE, 1000.0 * std::f64::consts::TAU);
    for (i, bound) in [
        (0, MAX_HORIZONTAL),
        (1, MAX_HORIZONTAL),
        (3, MAX_ANGLE),
        (5, MAX_ANGLE),
    ] {
        for sign in [1.0, -1.0] {
            assert_eq!(refused(&p, |x| x.eta[i] = sign * bound), None, "eta[{i}]");
            assert_eq!(
                refused(&p, |x| x.eta[i] = sign * beyond(bound)),
                Some(format!("eta[{i}]"))
            );
        }
    }
    // the pitch has no bound of its own here: its singularity is the model's error
    assert_eq!(refused(&p, |x| x.eta[4] = 100.0), None);
}

#[test]
fn speed_and_angular_rate_are_bounded_as_vectors() {
    let p = VehicleParams::folaga();
    // (12, 16, 0) has norm 20 exactly; (12, 16, 1e-5) is beyond, though each entry is small
    for (offset, bound) in [(0, MAX_SPEED), (3, MAX_ANGULAR_RATE)] {
        assert_eq!(bound, 20.0);
        let set = |z: f64| {
            move |x: &mut PlantState| {
                x.nu[offset] = 12.0;
                x.nu[offset + 1] = 16.0;
                x.nu[offset + 2] = z;
            }
        };
        assert_eq!(refused(&p, set(0.0)), None, "at ν[{offset}..]");
        assert_eq!(refused(&p, set(1e-5)).as_deref(), Some("nu"));
    }
}

#[test]
fn the_battery_stays_on_its_rail_within_its_travel_and_speed() {
    let p = VehicleParams::folaga();
    let (lo, hi) = p.eps_p_x_range();
    assert!(
        lo < 0.0 && hi > 0.0,
        "the travel straddles x = 0: beyond() moves outward"
    );
    for end in [lo, hi] {
        assert_eq!(refused(&p, |x| x.eps.p.x = end), None);
        assert_eq!(
            refused(&p, |x| x.eps.p.x = beyond(end)).as_deref(),
            Some("eps_p[0]")
        );
    }
    // off the rail: 1e-9 D is allowed for hand-typed copies, exactly so on the centre line
    let tol = 1e-9 * p.diameter;
    assert_eq!(p.eps_p_mid[1], 0.0);
    assert_eq!(refused(&p, |x| x.eps.p.y = tol), None);
    assert_eq!(refused(&p, |x| x.eps.p.y = -tol), None);
    assert_eq!(
        refused(&p, |x| x.eps.p.y = 2.0 * tol).as_deref(),
        Some("eps_p[1]")
    );
    assert_eq!(refused(&p, |x| x.eps.p.z += 0.5 * tol), None);
    assert_eq!(
        refused(&p, |x| x.eps.p.z += 2.0 * tol).as_deref(),
        Some("eps_p[2]")
    );
    // it moves along x only, at most at its drive's rate
    for i in [1, 2] {
        assert_eq!(
            refused(&p, |x| x.eps_dot.p[i] = 1e-300),
            Some(format!("eps_p_dot[{i}]"))
        );
    }
    for r in [p.eps_p_rate_max, -p.eps_p_rate_max] {
        assert_eq!(refused(&p, |x| x.eps_dot.p.x = r), None);
        assert_eq!(
            refused(&p, |x| x.eps_dot.p.x = beyond(r)).as_deref(),
            Some("eps_p_dot[0]")
        );
    }
}

#[test]
fn the_ballast_stays_in_its_tank_and_under_its_pump_rate() {
    let p = VehicleParams::folaga();
    for b in [0.0, p.eps_b_max] {
        assert_eq!(refused(&p, |x| x.eps.b = b), None);
    }
    assert_eq!(refused(&p, |x| x.eps.b = -1e-12).as_deref(), Some("eps_b"));
    assert_eq!(
        refused(&p, |x| x.eps.b = beyond(p.eps_b_max)).as_deref(),
        Some("eps_b")
    );
    for r in [p.eps_b_rate_max, -p.eps_b_rate_max] {
        assert_eq!(refused(&p, |x| x.eps_dot.b = r), None);
        assert_eq!(
            refused(&p, |x| x.eps_dot.b = beyond(r)).as_deref(),
            Some("eps_b_dot")
        );
    }
}

#[test]
fn a_non_finite_number_is_named_by_its_group_and_index() {
    let p = VehicleParams::folaga();
    type Edit = fn(&mut PlantState);
    let cases: [(&str, Edit); 6] = [
        ("eta[4]", |x| x.eta[4] = f64::NAN),
        ("nu[5]", |x| x.nu[5] = f64::INFINITY),
        ("eps_p[2]", |x| x.eps.p.z = f64::NAN),
        ("eps_b", |x| x.eps.b = f64::NAN),
        ("eps_p_dot[0]", |x| x.eps_dot.p.x = f64::NEG_INFINITY),
        ("eps_b_dot", |x| x.eps_dot.b = f64::NAN),
    ];
    for (field, f) in cases {
        let mut x = PlantState::at_rest(&p);
        f(&mut x);
        let e = check_state(&p, &x, "state.json").unwrap_err();
        assert_eq!(e.field(), Some(field));
        assert!(e.to_string().contains("state.json"), "{e}");
    }
}
