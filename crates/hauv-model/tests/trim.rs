//! Trim of the complete plant: hover, level flight, a turn, the glide, and what the limits say.
//! Every trim is re-checked independently: the f64 plant (its own LDLᵀ solve) at the trim
//! state and inputs has ν̇ = 0, and the kinematics give the asked velocity.

use hauv_model::{
    Actuation, EpsCommand, Plant, PlantInput, Trim, TrimError, TrimSpec, configuration_matrix,
    damping_force, trim,
};
use nalgebra::{Vector3, Vector6};

fn plant() -> Plant {
    Plant::new(hauv_model::ValidParams::folaga())
}

/// ν̇ and η̇ of the f64 plant at the trim.
fn check_equilibrium(plant: &Plant, t: &Trim) -> (Vector6<f64>, Vector6<f64>) {
    let tau = match t.actuation {
        Actuation::Real => {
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
    let t = trim(&p, &TrimSpec::level(0.0), Actuation::Real).unwrap();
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
        let t = trim(&p, &TrimSpec::level(speed), Actuation::Real).unwrap();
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
        // more unknowns than equations: not unique (the nearest to the guess is reported)
        assert!(t.rank < t.unknowns);
    }
}

#[test]
fn a_steady_turn_has_the_asked_rate() {
    let p = plant();
    let t = trim(
        &p,
        &TrimSpec::level(1.0).with_turn_rate(0.05),
        Actuation::Real,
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
    let t = trim(&p, &TrimSpec::glide(-45f64.to_radians()), Actuation::Real).unwrap();
    let (_, eta_dot) = check_equilibrium(&p, &t);
    assert!(t.input.iter().all(|u| *u == 0.0));
    let gamma = (-eta_dot[2]).atan2(eta_dot[0]).to_degrees();
    assert!((gamma + 45.0).abs() < 1e-6, "γ = {gamma}°");
    assert!(t.speed > 0.1 && t.state.eps.b > p.params().eps_b_neutral());
    assert!(t.state.eta[4] < 0.0, "nose down");
    assert!(t.reachable(), "{:?}", t.binding());
    match trim(&p, &TrimSpec::glide(-30f64.to_radians()), Actuation::Real) {
        Err(TrimError::NoGlide { .. }) | Err(TrimError::NoTrim { .. }) => {}
        other => panic!("a 30° glide: {other:?}"),
    }
    let steep = trim(&p, &TrimSpec::glide(-60f64.to_radians()), Actuation::Real).unwrap();
    check_equilibrium(&p, &steep);
    let b = steep.binding();
    assert_eq!(b.len(), 1);
    assert_eq!(b[0].name, "eps_p_x");
    assert!(b[0].excess > 0.01, "{b:?}");
}

#[test]
fn ideal_actuation_and_bad_specifications() {
    let p = plant();
    let t = trim(&p, &TrimSpec::level(1.0), Actuation::Ideal).unwrap();
    check_equilibrium(&p, &t);
    assert_eq!(t.input.len(), 8);
    let mut bad = TrimSpec::level(1.0);
    bad.flight_path = f64::NAN;
    assert!(matches!(
        trim(&p, &bad, Actuation::Real),
        Err(TrimError::Spec(_))
    ));
    bad.flight_path = 2.0;
    assert!(matches!(
        trim(&p, &bad, Actuation::Real),
        Err(TrimError::Spec(_))
    ));
    assert!(matches!(
        trim(
            &p,
            &TrimSpec::level(1.0).with_turn_rate(1e306),
            Actuation::Real
        ),
        Err(TrimError::Spec(_))
    ));
    // exactly at the admissible rate the specification is accepted (Newton may still fail)
    let at_bound = TrimSpec::level(1.0).with_turn_rate(hauv_model::MAX_ANGULAR_RATE);
    assert!(!matches!(
        trim(&p, &at_bound, Actuation::Real),
        Err(TrimError::Spec(_))
    ));
    assert!(matches!(
        trim(&p, &TrimSpec::level(-1.0), Actuation::Real),
        Err(TrimError::Spec(_))
    ));
}
