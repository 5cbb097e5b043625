//! Trim of the complete plant: hover, level flight, a turn, the glide, and what the limits say.
//! Every trim is re-checked independently: the f64 plant (its own LDLᵀ solve) at the trim
//! state and inputs has ν̇ = 0, and the kinematics give the asked velocity.

use hauv_model::{
    EpsCommand, InputSet, Plant, PlantInput, Trim, TrimError, TrimSpec, configuration_matrix,
    damping_force, trim,
};
use nalgebra::{Vector3, Vector6};

fn plant() -> Plant {
    Plant::new(hauv_model::ValidParams::folaga())
}

/// ν̇ and η̇ of the f64 plant at the trim.
fn check_equilibrium(plant: &Plant, t: &Trim) -> (Vector6<f64>, Vector6<f64>) {
    let tau = match t.actuation {
        InputSet::Jets => {
            configuration_matrix(&plant.params().jets)
                * Vector3::new(t.input[0], t.input[1], t.input[2])
        }
        _ => Vector6::from_fn(|i, _| t.input[i]),
    };
    let d = plant
        .derivative(
            &t.state,
            &PlantInput {
                tau,
                eps_cmd: EpsCommand::default(),
            },
        )
        .unwrap();
    // the tolerance: Newton stops at 1e-10; the two solves differ by rounding only
    assert!(d.nu_dot.amax() < 1e-9, "ν̇ = {:?}", d.nu_dot);
    (d.nu_dot, d.eta_dot)
}

#[test]
fn neutral_hover_is_the_state_at_rest() {
    let p = plant();
    let t = trim(&p, &TrimSpec::level(0.0), InputSet::Jets).unwrap();
    check_equilibrium(&p, &t);
    assert!(t.reachable());
    assert!(t.input.iter().all(|u| u.abs() < 1e-12), "{:?}", t.input);
    assert!((t.state.eps.b - p.params().eps_b_neutral()).abs() < 1e-12);
    assert!(t.state.nu.amax() < 1e-12);
}

#[test]
fn level_flight_thrust_balances_the_drag() {
    let p = plant();
    for speed in [0.5, 1.0, 1.5] {
        let t = trim(&p, &TrimSpec::level(speed), InputSet::Jets).unwrap();
        let (_, eta_dot) = check_equilibrium(&p, &t);
        assert!((eta_dot[0] - speed).abs() < 1e-9 && eta_dot[2].abs() < 1e-9);
        assert!(t.reachable(), "{speed}: {:?}", t.binding());
        // the stern jet (along x) carries the surge drag at that speed: D_l U + D_q U²
        let drag = damping_force(p.params(), &Vector6::new(speed, 0.0, 0.0, 0.0, 0.0, 0.0))[0];
        assert!(
            (t.input[0] - drag).abs() < 1e-3 * drag,
            "{speed}: {} vs {drag}",
            t.input[0]
        );
        // the vertical plane needs neither thrust nor a trim change: level, neutral, centred
        assert!(t.state.eta[4].abs() < 1e-3 && t.state.eta[3].abs() < 1e-9);
        // more unknowns than equations: not unique (the member Newton reaches is reported)
        assert!(t.rank < t.unknowns);
    }
}

#[test]
fn a_steady_turn_has_the_asked_rate() {
    let p = plant();
    let t = trim(
        &p,
        &TrimSpec::level(1.0).with_turn_rate(0.05),
        InputSet::Jets,
    )
    .unwrap();
    let (_, eta_dot) = check_equilibrium(&p, &t);
    assert!((eta_dot[5] - 0.05).abs() < 1e-9, "ψ̇ = {}", eta_dot[5]);
    // the lateral jets supply the centripetal force
    assert!(t.input[1].abs() + t.input[2].abs() > 0.1, "{:?}", t.input);
}

#[test]
fn the_hull_glides_steeply_on_ballast_and_battery_alone() {
    // no wings: the glide comes from the drag anisotropy (heave drag ≈ 8× surge drag). A 45°
    // descent is an equilibrium with the thrusters off; 30° is shallower than the hull can
    // glide (only the trivial zero-speed solution), and 60° needs the battery beyond its travel
    let p = plant();
    let t = trim(&p, &TrimSpec::glide(-45f64.to_radians()), InputSet::Jets).unwrap();
    let (_, eta_dot) = check_equilibrium(&p, &t);
    assert!(t.input.iter().all(|u| *u == 0.0));
    let gamma = (-eta_dot[2]).atan2(eta_dot[0]).to_degrees();
    assert!((gamma + 45.0).abs() < 1e-6, "γ = {gamma}°");
    assert!(t.speed > 0.1 && t.state.eps.b > p.params().eps_b_neutral());
    assert!(t.state.eta[4] < 0.0, "nose down");
    assert!(t.reachable(), "{:?}", t.binding());
    match trim(&p, &TrimSpec::glide(-30f64.to_radians()), InputSet::Jets) {
        Err(TrimError::NoGlide { .. }) | Err(TrimError::NoTrim { .. }) => {}
        other => panic!("a 30° glide: {other:?}"),
    }
    let steep = trim(&p, &TrimSpec::glide(-60f64.to_radians()), InputSet::Jets).unwrap();
    check_equilibrium(&p, &steep);
    assert!(!steep.reachable());
    let b = steep.binding();
    assert_eq!(b.len(), 1);
    assert_eq!(b[0].name, "eps_p_x");
    assert!(b[0].excess > 0.01, "{b:?}");
}

#[test]
fn ideal_actuation_and_bad_specifications() {
    let p = plant();
    let t = trim(&p, &TrimSpec::level(1.0), InputSet::Tau).unwrap();
    check_equilibrium(&p, &t);
    assert_eq!(t.input.len(), 8);
    let mut bad = TrimSpec::level(1.0);
    bad.flight_path = f64::NAN;
    assert!(matches!(
        trim(&p, &bad, InputSet::Jets),
        Err(TrimError::Spec(_))
    ));
    bad.flight_path = 2.0;
    assert!(matches!(
        trim(&p, &bad, InputSet::Jets),
        Err(TrimError::Spec(_))
    ));
    assert!(matches!(
        trim(
            &p,
            &TrimSpec::level(1.0).with_turn_rate(1e306),
            InputSet::Jets
        ),
        Err(TrimError::Spec(_))
    ));
    // exactly at the admissible rate the specification is accepted (Newton may still fail)
    let at_bound = TrimSpec::level(1.0).with_turn_rate(hauv_model::MAX_ANGULAR_RATE);
    assert!(!matches!(
        trim(&p, &at_bound, InputSet::Jets),
        Err(TrimError::Spec(_))
    ));
    assert!(matches!(
        trim(&p, &TrimSpec::level(-1.0), InputSet::Jets),
        Err(TrimError::Spec(_))
    ));
}

/// Every layout of unknowns — speed given or free, thrusters on or off, real or ideal
/// actuation (7, 8, 10, 11, 13 and 14 unknowns) — is solved, and each trim re-checked.
#[test]
fn every_layout_of_unknowns_trims() {
    let p = plant();
    let glide = TrimSpec::glide(-45f64.to_radians());
    let mut hover_off = TrimSpec::level(0.0);
    hover_off.thrusters = false;
    let mut glide_on = glide;
    glide_on.thrusters = true;
    let cases = [
        (hover_off, InputSet::Jets, 7, 0),
        (glide, InputSet::Jets, 8, 0),
        (TrimSpec::level(1.0), InputSet::Jets, 10, 3),
        (glide_on, InputSet::Jets, 11, 3),
        (TrimSpec::level(1.0), InputSet::Tau, 13, 6),
        (glide_on, InputSet::Tau, 14, 6),
    ];
    // (the spec, the actuation, unknowns, thrust inputs solved for)
    for (spec, act, unknowns, thrusts) in cases {
        let t = trim(&p, &spec, act).unwrap_or_else(|e| panic!("{unknowns}: {e}"));
        // the input vector is the actuation's whole (ε commands last, 0 at a trim)
        assert_eq!((t.unknowns, t.input.len()), (unknowns, act.inputs()));
        assert!(
            t.input[thrusts..].iter().all(|u| *u == 0.0),
            "{:?}",
            t.input
        );
        check_equilibrium(&p, &t);
        assert!(t.rank <= unknowns.min(8) && t.rank > 0);
        // ε_b, ε_p,x and one range per thrust input: the jets are reversible (stern −8…20 N,
        // lateral ±4 N) and the ideal τ is limited to ±τ_max
        assert_eq!(t.limits.len(), 2 + thrusts);
        for (k, l) in t.limits[2..].iter().enumerate() {
            match act {
                InputSet::Jets => assert!(l.lo < 0.0 && l.hi > 0.0, "{l:?}"),
                _ => assert!(l.hi == p.params().tau_max[k] && l.lo == -l.hi, "{l:?}"),
            }
        }
        if act == InputSet::Jets {
            assert!(t.reachable(), "{unknowns}: {:?}", t.binding());
        }
    }
    // level flight with the thrusters off: nothing balances the drag. The line search only
    // accepts a step that lowers the residual, so what Newton reports is below the residual
    // of the initial guess (level, neutral, centred, at 1 m/s: the drag's deceleration, from
    // the f64 plant), not wherever full steps would have thrown it
    let mut off = TrimSpec::level(1.0);
    off.thrusters = false;
    let Err(TrimError::NoTrim { residual, .. }) = trim(&p, &off, InputSet::Jets) else {
        panic!("level flight with the thrusters off is no trim")
    };
    let mut guess = hauv_model::PlantState::at_rest(p.params());
    guess.eta[2] = off.depth;
    guess.nu[0] = 1.0;
    let d = p.derivative(&guess, &PlantInput::default()).unwrap();
    assert!(
        residual <= d.nu_dot.amax(),
        "{residual} vs {}",
        d.nu_dot.amax()
    );
}

/// The specification's bounds, each at its edge: ±90° and the top speed.
#[test]
fn specification_bounds_at_their_edges() {
    let p = plant();
    let spec_err = |s: &TrimSpec| matches!(trim(&p, s, InputSet::Jets), Err(TrimError::Spec(_)));
    let mut s = TrimSpec::level(1.0);
    s.flight_path = std::f64::consts::FRAC_PI_2;
    assert!(spec_err(&s), "90° is not a flight path");
    s.flight_path = -std::f64::consts::FRAC_PI_2;
    assert!(spec_err(&s));
    s.flight_path = 0.0;
    s.speed = Some(hauv_model::MAX_SPEED);
    assert!(
        !spec_err(&s),
        "the top speed is a valid request (Newton may still fail)"
    );
    s.speed = Some(hauv_model::MAX_SPEED * (1.0 + 1e-12));
    assert!(spec_err(&s));
    s.speed = Some(0.0);
    assert!(!spec_err(&s));
    for bad in [f64::NAN, f64::INFINITY] {
        assert!(spec_err(&TrimSpec::level(1.0).with_depth(bad)));
        let mut h = TrimSpec::level(1.0);
        h.heading = bad;
        assert!(spec_err(&h));
        assert!(spec_err(&TrimSpec::level(1.0).with_turn_rate(bad)));
    }
    assert!(spec_err(
        &TrimSpec::level(1.0).with_turn_rate(-hauv_model::MAX_ANGULAR_RATE * 1.001)
    ));
}

/// Any heading: the velocity equations hold along ψ, not along north.
#[test]
fn a_trim_flies_along_its_heading() {
    let p = plant();
    for psi in [60f64.to_radians(), -135f64.to_radians()] {
        let mut s = TrimSpec::level(1.0);
        s.heading = psi;
        let t = trim(&p, &s, InputSet::Jets).unwrap();
        let (_, eta_dot) = check_equilibrium(&p, &t);
        // Newton's 1e-10 on the velocity residual
        assert!((eta_dot[0] - psi.cos()).abs() < 1e-9, "{psi}: {eta_dot:?}");
        assert!((eta_dot[1] - psi.sin()).abs() < 1e-9, "{psi}: {eta_dot:?}");
        assert!(eta_dot[2].abs() < 1e-9 && (t.state.eta[5] - psi).abs() < 1e-15);
        let mut g = TrimSpec::glide(-45f64.to_radians());
        g.heading = psi;
        let t = trim(&p, &g, InputSet::Jets).unwrap();
        let (_, eta_dot) = check_equilibrium(&p, &t);
        let horizontal = eta_dot[0] * psi.cos() + eta_dot[1] * psi.sin();
        let across = -eta_dot[0] * psi.sin() + eta_dot[1] * psi.cos();
        assert!((horizontal - t.speed * 45f64.to_radians().cos()).abs() < 1e-9);
        assert!((eta_dot[2] - t.speed * 45f64.to_radians().sin()).abs() < 1e-9);
        // sideslip is free, but a straight glide of a symmetric hull has none
        assert!(across.abs() < 1e-6, "{across}");
    }
}

/// The Fòlaga is symmetric about its x–z plane, and so is the initial guess (level, no
/// thrust): a trim in the vertical plane (no turn) has no roll, no sway and no lateral force,
/// in every layout of unknowns — the lateral jets, or τ's sway, roll and yaw components, are
/// zero and the stern jet (or surge force) alone balances the drag.
#[test]
fn a_trim_in_the_vertical_plane_is_port_starboard_symmetric() {
    let p = plant();
    let mut glide_on = TrimSpec::glide(-45f64.to_radians());
    glide_on.thrusters = true;
    let mut climb = TrimSpec::level(0.8);
    climb.flight_path = 10f64.to_radians();
    for spec in [
        TrimSpec::level(1.0),
        climb,
        TrimSpec::glide(-45f64.to_radians()),
        glide_on,
    ] {
        for act in [InputSet::Jets, InputSet::Tau] {
            let t = trim(&p, &spec, act).unwrap_or_else(|e| panic!("{spec:?} {act:?}: {e}"));
            check_equilibrium(&p, &t);
            let lateral: &[usize] = match act {
                InputSet::Jets => &[1, 2],
                _ => &[1, 3, 5],
            };
            // Newton's stopping level 1e-10; the symmetric part of each step is exact, so
            // anything lateral is rounding
            let tol = 1e-9;
            assert!(t.state.eta[3].abs() < tol, "roll {:?}", t.state.eta);
            assert!(t.state.nu[1].abs() < tol, "sway {:?}", t.state.nu);
            for &k in lateral {
                assert!(t.input[k].abs() < tol, "{act:?} input {k}: {:?}", t.input);
            }
            if spec.speed.is_some_and(|u| u > 0.0) {
                // powered flight at a given speed: the surge input carries the drag (≥ 1.75 N
                // at 0.5 m/s; 1e-3 only tells "pushes" from "does not")
                assert!(t.input[0].abs() > 1e-3, "{:?}", t.input);
            }
        }
    }
}

/// The scaled unknowns of a thrust-free trim: φ, θ, u, v, w, ε_b, ε_p,x, U over their scales.
fn scaled_unknowns(p: &Plant, t: &Trim) -> [f64; 8] {
    let (s, q) = (&t.state, p.params());
    [
        s.eta[3],
        s.eta[4],
        s.nu[0],
        s.nu[1],
        s.nu[2],
        s.eps.b / q.eps_b_max,
        s.eps.p.x / q.eps_p_travel,
        t.speed,
    ]
}

/// The 45° glide is a one-parameter family (rank 7 of 8 unknowns), parameterised here by its
/// speed: a glide trim with the speed given is isolated (7 unknowns), solved on its own and
/// re-checked by the f64 plant. The member reported from the documented guess (at the path
/// angle, 0.3 m/s, neutral + 10 % of the tank) is docs/model.md's — and it is not the family's
/// nearest member to that guess: a glide 0.01 m/s faster is closer in the scaled norm
/// (a counterexample to a "nearest" claim the docs used to make).
#[test]
fn the_glide_reported_is_the_readmes_member_of_its_family() {
    let p = plant();
    let q = p.params();
    let g = -45f64.to_radians();
    let t = trim(&p, &TrimSpec::glide(g), InputSet::Jets).unwrap();
    check_equilibrium(&p, &t);
    // docs/model.md's figures, to the digits printed there
    assert_eq!((t.rank, t.unknowns), (7, 8));
    assert!((t.speed - 0.227).abs() < 5e-4, "U = {}", t.speed);
    assert!((t.state.eta[4].to_degrees() + 35.008).abs() < 5e-4);
    assert!((t.state.eps.b - 0.5965).abs() < 5e-5 && (t.state.eps.p.x - 0.0454).abs() < 5e-5);
    let guess = [
        0.0,
        g,
        0.3,
        0.0,
        0.0,
        (q.eps_b_neutral() + 0.1 * q.eps_b_max) / q.eps_b_max,
        q.eps_p_mid[0] / q.eps_p_travel,
        0.3,
    ];
    let dist = |t: &Trim| -> f64 {
        let z = scaled_unknowns(&p, t);
        (0..8).map(|k| (z[k] - guess[k]).powi(2)).sum()
    };
    let member = |u: f64| {
        let mut s = TrimSpec::glide(g);
        s.speed = Some(u);
        let m = trim(&p, &s, InputSet::Jets).unwrap();
        check_equilibrium(&p, &m);
        assert_eq!(m.rank, 7, "an isolated member");
        m
    };
    // the member at the reported speed is the reported trim (a second, independent solve)
    let same = member(t.speed);
    // two Newton solves each to a 1e-10 residual, on a well-conditioned isolated trim
    assert!((same.state.eps.b - t.state.eps.b).abs() < 1e-9);
    // distances measured: 0.8685 at U*, 0.8641 at U* + 0.01 — a difference far above
    // Newton's 1e-10 in each member
    let (here, faster) = (dist(&t), dist(&member(t.speed + 0.01)));
    assert!(faster < here - 1e-3, "{faster} vs {here}");
}

/// Newton's iteration counts from the documented initial guess. Hover is the guess itself;
/// level flight starts at the right surge speed (two steps settle the pitch and ballast);
/// the glide needs 7 (docs/model.md's count). These pin the solver's path: a change in the
/// guess, the step or the line search shows here.
#[test]
fn newton_iterations_from_the_documented_guess() {
    let p = plant();
    let cases = [
        (TrimSpec::level(0.0), 0),
        (TrimSpec::level(0.5), 2),
        (TrimSpec::level(1.0), 2),
        (TrimSpec::level(1.0).with_turn_rate(0.05), 3),
        (TrimSpec::glide(-45f64.to_radians()), 7),
        (TrimSpec::glide(-60f64.to_radians()), 7),
    ];
    for (spec, iterations) in cases {
        for act in [InputSet::Jets, InputSet::Tau] {
            let t = trim(&p, &spec, act).unwrap();
            assert_eq!(t.iterations, iterations, "{spec:?} {act:?}");
            // converged means Newton's tolerance, 1e-10
            assert!(t.residual <= 1e-10);
        }
    }
}

/// `Trim::to_json` (what `hauv trim --json` writes and Python's `hauv.trim()` returns) says
/// what the trim holds: each field against the struct, the angles in degrees, `unique` from the
/// rank and the unknowns.
#[test]
fn the_json_of_a_trim_is_the_trim() {
    let plant = plant();
    for (spec, unique) in [
        (
            TrimSpec::level(1.2).with_turn_rate(0.03).with_depth(12.0),
            false,
        ),
        (TrimSpec::glide(-0.8), false), // no Fòlaga trim is unique: the ε family (docs/model.md)
    ] {
        let t = trim(&plant, &spec, InputSet::Jets).unwrap();
        assert_eq!(
            t.rank == t.unknowns,
            unique,
            "{spec:?}: rank {} of {}",
            t.rank,
            t.unknowns
        );
        let j = t.to_json();
        assert_eq!(j["actuation"], "real");
        assert_eq!(j["speed"], t.speed);
        assert_eq!(j["flight_path_deg"], spec.flight_path.to_degrees());
        assert_eq!(j["turn_rate_deg"], spec.turn_rate.to_degrees());
        assert_eq!(j["depth"], spec.depth);
        assert_eq!(j["thrusters"], spec.thrusters);
        let nums = |k: &str| -> Vec<f64> {
            j[k].as_array()
                .unwrap()
                .iter()
                .map(|v| v.as_f64().unwrap())
                .collect()
        };
        assert_eq!(nums("eta"), t.state.eta.as_slice());
        assert_eq!(nums("nu"), t.state.nu.as_slice());
        assert_eq!(nums("eps_p"), t.state.eps.p.as_slice());
        assert_eq!(j["eps_b"], t.state.eps.b);
        let inputs = j["inputs"].as_array().unwrap();
        assert_eq!(inputs.len(), 5);
        for ((v, name), value) in inputs
            .iter()
            .zip(InputSet::Jets.input_names())
            .zip(&t.input)
        {
            assert_eq!(v["name"], name);
            assert_eq!(v["value"], *value);
        }
        let limits = j["limits"].as_array().unwrap();
        assert_eq!(limits.len(), t.limits.len());
        for (v, l) in limits.iter().zip(&t.limits) {
            assert_eq!(
                (&v["name"], &v["value"], &v["lo"]),
                (
                    &serde_json::json!(l.name),
                    &serde_json::json!(l.value),
                    &serde_json::json!(l.lo)
                )
            );
            assert_eq!(
                (&v["hi"], &v["excess"]),
                (&serde_json::json!(l.hi), &serde_json::json!(l.excess))
            );
        }
        assert_eq!(j["reachable"], t.reachable());
        assert_eq!(j["residual"], t.residual);
        assert_eq!(j["iterations"], t.iterations);
        assert_eq!(j["unknowns"], t.unknowns);
        assert_eq!(j["rank"], t.rank);
        assert_eq!(j["unique"], unique);
    }
}
