//! Behaviour of the allocation that the KKT and enumeration tests cannot see (they check the
//! QP against itself): the demand actually met, the slew and ε bounds in physical units, the
//! low-pass filter, the planned force against an independent recomputation, the fallback,
//! the settings' validation. Written from cargo-mutants' survivors.

use hauv_alloc::fallback::clipped_wls;
use hauv_alloc::{AllocInput, AllocSettings, AllocStatus, Allocator, NV};
use hauv_model::{Epsilon, PlantState, VehicleParams, configuration_matrix};
use nalgebra::{SVector, Vector3, Vector6};

const TS: f64 = 0.05;

fn input(p: &VehicleParams, tau: [f64; 6], eps_b: f64, x_p: f64) -> AllocInput {
    let x = PlantState::at_rest(p);
    AllocInput {
        tau_d: Vector6::from(tau),
        eta: Vector6::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0),
        eps: Epsilon::new(Vector3::new(x_p, x.eps.p.y, x.eps.p.z), eps_b),
    }
}

fn alloc(p: &VehicleParams) -> Allocator {
    Allocator::new(p, AllocSettings::default(), TS).unwrap()
}

/// A demand the jets can meet within one slew step is met: surge 0.5 N gives 0.5 N from the
/// stern jet (the effort penalty 1e-3 on (u/20)² against the weight 1/400 on the error moves
/// it by 0.4 %), sway and yaw from the lateral pair.
#[test]
fn a_reachable_demand_is_met() {
    let p = VehicleParams::folaga();
    let mut a = alloc(&p);
    let b = configuration_matrix(&p.jets);
    assert_eq!(a.config_matrix(), &b);
    let r = a.allocate(&input(&p, [0.5, 0.3, 0.0, 0.0, 0.0, 0.1], 0.5, 0.0));
    assert!(r.status.is_solved() && !r.status.is_flagged());
    assert!((r.thrust[0] - 0.5).abs() < 0.005, "{:?}", r.thrust);
    assert!(
        (r.achieved[1] - 0.3).abs() < 0.003 && (r.achieved[5] - 0.1).abs() < 0.003,
        "{:?}",
        r.achieved
    );
    assert_eq!(a.last_thrust(), r.thrust);
    // the planned force is B u − G H r of the returned commands, recomputed here
    let g = a.restoring_gradient(
        &input(&p, [0.0; 6], 0.5, 0.0).eta,
        &input(&p, [0.0; 6], 0.5, 0.0).eps,
    );
    let planned = b * Vector3::from(r.thrust)
        - g * nalgebra::Vector2::new(r.eps_rate.p_rate, r.eps_rate.b_rate)
            * AllocSettings::default().horizon;
    assert!(
        (planned - r.planned).amax() < 1e-9,
        "{planned} vs {}",
        r.planned
    );
}

/// The thrust moves by at most its slew rate × sample time from the last sample, up and down,
/// and stops at its range.
#[test]
fn thrust_slews_at_its_rate_and_stops_at_its_range() {
    let p = VehicleParams::folaga();
    let mut a = alloc(&p);
    let stern = &p.jets[0];
    let step = stern.slew_rate * TS;
    let mut last = 0.0;
    for k in 0..30 {
        let r = a.allocate(&input(&p, [1e3, 0.0, 0.0, 0.0, 0.0, 0.0], 0.5, 0.0));
        let expect = (last + step).min(stern.thrust_max);
        assert!(
            (r.thrust[0] - expect).abs() < 1e-6,
            "sample {k}: {} vs {expect}",
            r.thrust[0]
        );
        last = r.thrust[0];
    }
    for k in 0..40 {
        let r = a.allocate(&input(&p, [-1e3, 0.0, 0.0, 0.0, 0.0, 0.0], 0.5, 0.0));
        let expect = (last - step).max(stern.thrust_min);
        assert!(
            (r.thrust[0] - expect).abs() < 1e-6,
            "down {k}: {} vs {expect}",
            r.thrust[0]
        );
        last = r.thrust[0];
    }
    assert!((last - stern.thrust_min).abs() < 1e-6);
}

/// The ε-rates reach their limits for a large slow demand, and slow down near the tank's and
/// the travel's ends so as to reach them at the horizon, not beyond.
#[test]
fn eps_rates_respect_rate_tank_and_travel() {
    let p = VehicleParams::folaga();
    let h = AllocSettings::default().horizon;
    // a large downward demand at mid tank: the pump at its limit
    let r = alloc(&p).allocate(&input(&p, [0.0, 0.0, 50.0, 0.0, 0.0, 0.0], 0.5, 0.0));
    assert!(
        (r.eps_rate.b_rate - p.eps_b_rate_max).abs() < 1e-8,
        "{:?}",
        r.eps_rate
    );
    // the same demand 5 g below full: at most (cap − ε_b)/H
    let room = 0.005;
    let r = alloc(&p).allocate(&input(
        &p,
        [0.0, 0.0, 50.0, 0.0, 0.0, 0.0],
        p.eps_b_max - room,
        0.0,
    ));
    assert!(
        (r.eps_rate.b_rate - room / h).abs() < 1e-8,
        "{:?}",
        r.eps_rate
    );
    // an upward demand 5 g above empty
    let r = alloc(&p).allocate(&input(&p, [0.0, 0.0, -50.0, 0.0, 0.0, 0.0], room, 0.0));
    assert!(
        (r.eps_rate.b_rate + room / h).abs() < 1e-8,
        "{:?}",
        r.eps_rate
    );
    // a large bow-up demand: the battery aft at its limit, or slower 1 mm from the end
    let (lo, _) = p.eps_p_x_range();
    let r = alloc(&p).allocate(&input(&p, [0.0, 0.0, 0.0, 0.0, 50.0, 0.0], 0.5, 0.0));
    assert!(
        (r.eps_rate.p_rate + p.eps_p_rate_max).abs() < 1e-9,
        "{:?}",
        r.eps_rate
    );
    let r = alloc(&p).allocate(&input(&p, [0.0, 0.0, 0.0, 0.0, 50.0, 0.0], 0.5, lo + 0.001));
    assert!(
        (r.eps_rate.p_rate + 0.001 / h).abs() < 1e-9,
        "{:?}",
        r.eps_rate
    );
}

/// The slow DOF follow a first-order filter of the demand (time constant filter_time), the
/// fast ones the demand itself.
#[test]
fn slow_dofs_follow_the_filtered_demand() {
    let p = VehicleParams::folaga();
    let s = AllocSettings::default();
    let mut a = alloc(&p);
    a.allocate(&input(&p, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0], 0.5, 0.0));
    let r = a.allocate(&input(&p, [2.0, 0.0, 3.0, 0.0, 1.0, 0.0], 0.5, 0.0));
    let alpha = TS / s.filter_time;
    assert!((r.reference[0] - 2.0).abs() < 1e-12, "surge is fast");
    assert!(
        (r.reference[2] - 3.0 * alpha).abs() < 1e-12,
        "heave: {}",
        r.reference[2]
    );
    assert!(
        (r.reference[4] - 1.0 * alpha).abs() < 1e-12,
        "pitch: {}",
        r.reference[4]
    );
    let r = a.allocate(&input(&p, [2.0, 0.0, 3.0, 0.0, 1.0, 0.0], 0.5, 0.0));
    let second = 3.0 * alpha + (3.0 - 3.0 * alpha) * alpha;
    assert!((r.reference[2] - second).abs() < 1e-12);
    a.reset();
    assert_eq!(a.last_thrust(), [0.0; 3]);
}

/// The fallback is the unconstrained minimiser −P⁻¹q (solved here by LU, not Cholesky),
/// clipped to the bounds.
#[test]
fn fallback_is_the_clipped_unconstrained_minimiser() {
    let p = VehicleParams::folaga();
    let mut a = alloc(&p);
    for tau in [
        [0.4, 0.2, 0.5, 0.0, 0.1, 0.05],
        [30.0, -9.0, 4.0, 0.0, -2.0, 3.0],
    ] {
        let pr = a.problem(&input(&p, tau, 0.5, 0.0));
        let free: SVector<f64, NV> = pr.p.lu().solve(&(-pr.q)).unwrap();
        let expect = free.zip_zip_map(&pr.lo, &pr.hi, |v, l, h| v.clamp(l, h));
        let got = clipped_wls(&pr);
        assert!((got - expect).amax() < 1e-9, "{got} vs {expect}");
        assert!(got.amax() > 0.0);
    }
}

#[test]
fn status_predicates() {
    assert!(AllocStatus::Solved.is_solved() && !AllocStatus::Solved.is_flagged());
    assert!(AllocStatus::AlmostSolved.is_solved() && !AllocStatus::AlmostSolved.is_flagged());
    let f = AllocStatus::Fallback(clarabel::solver::SolverStatus::MaxIterations);
    assert!(!f.is_solved() && f.is_flagged());
}

#[test]
fn settings_are_validated_naming_the_field() {
    let bad = |f: &dyn Fn(&mut AllocSettings), field: &str| {
        let mut s = AllocSettings::default();
        f(&mut s);
        let e = s.validate().unwrap_err();
        assert_eq!(e.field, field, "{e}");
        assert!(Allocator::new(&VehicleParams::folaga(), s, TS).is_err());
    };
    bad(&|s| s.weights[2] = -1.0, "weights[2]");
    bad(&|s| s.weights[0] = f64::NAN, "weights[0]");
    bad(&|s| s.weights[5] = f64::INFINITY, "weights[5]");
    bad(&|s| s.horizon = 0.0, "horizon");
    bad(&|s| s.filter_time = f64::INFINITY, "filter_time");
    bad(&|s| s.thrust_penalty = -1e-3, "thrust_penalty");
    bad(&|s| s.max_iter = 0, "max_iter");
    bad(&|s| s.max_iter = 1001, "max_iter");
    // each message says what was expected and what was found, the number as fmt_num writes it
    let reason = |f: &dyn Fn(&mut AllocSettings)| {
        let mut s = AllocSettings::default();
        f(&mut s);
        s.validate().unwrap_err().reason
    };
    assert_eq!(
        reason(&|s| s.weights[2] = -1.0),
        "expected a finite weight ≥ 0, found -1"
    );
    assert_eq!(
        reason(&|s| s.horizon = 1e9),
        "expected at most 3600 s (an hour: the slowest ε-actuator crosses its range in minutes), found 1e9"
    );
    assert_eq!(
        reason(&|s| s.eps_penalty = 0.0),
        "expected a positive number, found 0"
    );
    let mut ok = AllocSettings {
        max_iter: 1000,
        ..Default::default()
    };
    ok.weights[3] = 0.0; // a zero weight is allowed: roll, which nothing actuates
    assert!(ok.validate().is_ok());
    // the physical bounds, accepted at them and refused just beyond (1e-12 relative)
    use hauv_alloc::{MAX_TIME, MAX_WEIGHT, MIN_PENALTY};
    let good = |f: &dyn Fn(&mut AllocSettings)| {
        let mut s = AllocSettings::default();
        f(&mut s);
        assert_eq!(s.validate(), Ok(()));
    };
    let (up, down) = (1.0 + 1e-12, 1.0 - 1e-12);
    for i in 0..6 {
        good(&|s| s.weights[i] = MAX_WEIGHT);
        bad(
            &|s| s.weights[i] = MAX_WEIGHT * up,
            &format!("weights[{i}]"),
        );
    }
    good(&|s| s.thrust_penalty = MIN_PENALTY);
    good(&|s| s.thrust_penalty = MAX_WEIGHT);
    bad(&|s| s.thrust_penalty = MIN_PENALTY * down, "thrust_penalty");
    bad(&|s| s.thrust_penalty = MAX_WEIGHT * up, "thrust_penalty");
    good(&|s| s.eps_penalty = MIN_PENALTY);
    good(&|s| s.eps_penalty = MAX_WEIGHT);
    bad(&|s| s.eps_penalty = MIN_PENALTY * down, "eps_penalty");
    bad(&|s| s.eps_penalty = MAX_WEIGHT * up, "eps_penalty");
    good(&|s| s.horizon = MAX_TIME);
    good(&|s| s.filter_time = MAX_TIME);
    bad(&|s| s.horizon = MAX_TIME * up, "horizon");
    bad(&|s| s.filter_time = MAX_TIME * up, "filter_time");
    assert!(Allocator::new(&VehicleParams::folaga(), AllocSettings::default(), 0.0).is_err());
}

/// The QP's data are the documented objective: P = 2(AᵀWA + diag(λ_u, λ_u, λ_u, λ_r,p, λ_r,b)),
/// q = −2AᵀWτ_ref, with the thrust penalty on the three jets and each ε-rate's penalty scaled
/// to its authority, here worked out from the physics by hand: level and neutral, the battery
/// pitches with its weight m_p·g per metre, the ballast heaves with g per kg (and pitches with
/// g·x_b, which weighs less: w₅(g x_b)² = 0.1·(0.6 g)² < w₃ g²).
#[test]
fn qp_data_are_the_documented_objective() {
    let p = VehicleParams::folaga();
    let s = AllocSettings::default();
    let mut a = alloc(&p);
    let pr = a.problem(&input(&p, [1.0, 0.5, 0.8, 0.1, -0.4, 0.2], 0.6, 0.01));
    let w = nalgebra::SMatrix::<f64, 6, 6>::from_diagonal(&Vector6::from(s.weights));
    let h = s.horizon;
    let battery = s.eps_penalty * s.weights[4] * (p.m_p * p.g * p.eps_p_rate_max * h).powi(2);
    let ballast = s.eps_penalty * s.weights[2] * (p.g * p.eps_b_rate_max * h).powi(2);
    assert!(s.weights[4] * (p.r_b[0] * p.g).powi(2) < s.weights[2] * p.g.powi(2));
    let [lp, lb] = a.eps_penalties();
    assert!((lp - battery).abs() <= 1e-12 * battery, "{lp} vs {battery}");
    assert!((lb - ballast).abs() <= 1e-12 * ballast, "{lb} vs {ballast}");
    let lam = SVector::<f64, NV>::from([
        s.thrust_penalty,
        s.thrust_penalty,
        s.thrust_penalty,
        battery,
        ballast,
    ]);
    let p_expect =
        (pr.a.transpose() * w * pr.a + nalgebra::SMatrix::<f64, NV, NV>::from_diagonal(&lam)) * 2.0;
    let q_expect = -(pr.a.transpose() * w * pr.reference) * 2.0;
    assert!(
        (pr.p - p_expect).amax() <= 1e-12 * p_expect.amax(),
        "{} vs {p_expect}",
        pr.p
    );
    assert!((pr.q - q_expect).amax() <= 1e-12 * q_expect.amax().max(1.0));
}

/// The shortfall the controller's anti-windup reads. Fast DOF: the unmet part counts only
/// beyond 1 % of the jets' reach there (surge: 0.2 N of 20 N): from rest the stern jet slews
/// 1 N in a 50-ms sample, so 1.15 N leaves 0.15 N unmet (not short) and 1.25 N leaves 0.25 N
/// (short, by exactly the unmet part). Passive roll: all of its demand.
#[test]
fn a_fast_dof_is_short_only_beyond_one_percent_of_its_reach() {
    let p = VehicleParams::folaga();
    for (demand, short) in [(1.15, false), (1.25, true)] {
        let mut a = alloc(&p);
        let al = a.allocate(&input(
            &p,
            [demand, 0.0, 0.0, 0.3, 0.0, 0.0],
            p.eps_b_neutral(),
            0.0,
        ));
        assert!(
            (al.unmet[0] - (demand - 1.0)).abs() < 1e-3,
            "{:?}",
            al.unmet
        );
        if short {
            assert_eq!(al.shortfall[0], al.unmet[0]);
        } else {
            assert_eq!(al.shortfall[0], 0.0, "{:?}", al.shortfall);
        }
        assert_eq!(
            al.shortfall[3], 0.3,
            "roll is passive: all of its demand is short"
        );
        assert_eq!(al.shortfall[1], 0.0);
    }
}

/// Slow DOF: short only when no ε-rate with a say in it can still move the way the gap needs.
/// Mid-tank, a small downward demand is the servo's lag, not a shortfall; with the tank full
/// the same demand (fill more) is short by the gap τ_ref − planned, and an upward one (empty)
/// is not.
#[test]
fn a_slow_dof_is_short_only_when_its_rates_are_pinned() {
    let p = VehicleParams::folaga();
    let demand = |t3: f64, eps_b: f64| {
        let mut a = alloc(&p);
        a.allocate(&input(&p, [0.0, 0.0, t3, 0.0, 0.0, 0.0], eps_b, 0.0))
    };
    let mid = demand(0.5, p.eps_b_neutral());
    assert!(mid.eps_rate.b_rate > 0.0);
    assert_eq!(mid.shortfall[2], 0.0, "{:?}", mid.shortfall);
    let full = demand(0.5, p.eps_b_max);
    assert_eq!(full.eps_rate.b_rate, 0.0, "nothing left to fill");
    let gap = full.reference[2] - full.planned[2];
    assert!(gap > 0.4, "{gap}");
    assert_eq!(full.shortfall[2], gap);
    let up = demand(-0.5, p.eps_b_max);
    assert!(up.eps_rate.b_rate < 0.0);
    assert_eq!(up.shortfall[2], 0.0, "{:?}", up.shortfall);
}

/// A demand far beyond what the pump can plan over the horizon pins its rate at the rate
/// limit (mid-tank, so neither tank bound is near): the DOF is short by the gap between the
/// reference and the planned force, which the ballast does move (planned ≠ 0), either way.
#[test]
fn a_slow_dof_at_its_rate_limit_is_short_by_the_gap() {
    let p = VehicleParams::folaga();
    for t3 in [50.0, -50.0] {
        let mut a = alloc(&p);
        let al = a.allocate(&input(
            &p,
            [0.0, 0.0, t3, 0.0, 0.0, 0.0],
            p.eps_b_neutral(),
            0.0,
        ));
        // the rate limit, up to clarabel's interior-point rounding (10⁻⁸ relative)
        let r = al.eps_rate.b_rate.abs();
        assert!(
            (r - p.eps_b_rate_max).abs() <= 1e-6 * p.eps_b_rate_max,
            "{r} vs {}",
            p.eps_b_rate_max
        );
        assert!(al.planned[2].abs() > 0.1, "{:?}", al.planned);
        assert_eq!(al.planned[2].signum(), t3.signum());
        let gap = al.reference[2] - al.planned[2];
        assert_eq!(al.shortfall[2], gap);
        assert!(gap.abs() > 40.0 && gap.signum() == t3.signum(), "{gap}");
    }
}
