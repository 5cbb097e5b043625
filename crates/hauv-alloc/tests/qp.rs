//! The allocation QP: KKT conditions of its answer, agreement with an independent exact
//! solver (enumeration of active sets), the closed-form interior solve against clarabel,
//! bounds never violated, and the fallback.

use hauv_alloc::{AllocInput, AllocSettings, AllocStatus, Allocator, NV, Problem};
use hauv_model::{Epsilon, PlantState, VehicleParams};
use nalgebra::{DMatrix, DVector, SVector, Vector3, Vector6};
use proptest::prelude::*;

fn input(p: &VehicleParams, tau: [f64; 6], att: [f64; 3], sx: f64, sb: f64) -> AllocInput {
    let (lo, hi) = p.eps_p_x_range();
    let mut x = PlantState::at_rest(p);
    x.eta = Vector6::new(0.0, 0.0, 10.0, att[0], att[1], att[2]);
    x.eps = Epsilon::new(
        Vector3::new(lo + sx * (hi - lo), p.eps_p_mid[1], p.eps_p_mid[2]),
        sb * p.eps_b_max,
    );
    AllocInput {
        tau_d: Vector6::from(tau),
        eta: x.eta,
        eps: x.eps,
    }
}

/// The exact minimiser of a box-constrained strictly convex QP by enumerating every active
/// set (each variable at its lower bound, free, or at its upper bound: 3⁵ = 243 cases), solving
/// the free variables' linear system and keeping the best feasible point. Shares no code with
/// clarabel or the fallback.
fn enumerate(pr: &Problem) -> SVector<f64, NV> {
    let mut best: Option<(f64, SVector<f64, NV>)> = None;
    for code in 0..3usize.pow(NV as u32) {
        let mut state = [0u8; NV];
        let mut c = code;
        for s in state.iter_mut() {
            *s = (c % 3) as u8;
            c /= 3;
        }
        let mut x = SVector::<f64, NV>::zeros();
        for i in 0..NV {
            x[i] = match state[i] {
                0 => pr.lo[i],
                2 => pr.hi[i],
                _ => 0.0,
            };
        }
        let free: Vec<usize> = (0..NV).filter(|i| state[*i] == 1).collect();
        if !free.is_empty() {
            let n = free.len();
            let m = DMatrix::from_fn(n, n, |r, c| pr.p[(free[r], free[c])]);
            let rhs = DVector::from_fn(n, |r, _| {
                -pr.q[free[r]]
                    - (0..NV)
                        .filter(|j| state[*j] != 1)
                        .map(|j| pr.p[(free[r], j)] * x[j])
                        .sum::<f64>()
            });
            let Some(sol) = m.lu().solve(&rhs) else {
                continue;
            };
            for (k, &i) in free.iter().enumerate() {
                x[i] = sol[k];
            }
        }
        let tol = 1e-12;
        if (0..NV).any(|i| x[i] < pr.lo[i] - tol || x[i] > pr.hi[i] + tol) {
            continue;
        }
        let f = pr.objective(&x);
        if best.as_ref().is_none_or(|(b, _)| f < *b) {
            best = Some((f, x));
        }
    }
    best.expect("the box is never empty").1
}

fn tau() -> impl Strategy<Value = [f64; 6]> {
    prop::array::uniform6(-30.0f64..30.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Stationarity, primal and dual feasibility and complementarity of clarabel's solution,
    /// to 1e-6 of the problem's scale (clarabel's default gap and feasibility tolerances are
    /// 1e-8 relative); clarabel's *raw* iterate within 1e-7 of the box before any clamp (ten
    /// times its feasibility tolerance on bounds of order 1 in scaled units), so the sample is
    /// not flagged `Clamped`; and the returned point never outside its bounds.
    #[test]
    fn kkt_conditions_hold_and_bounds_are_never_violated(
        t1 in tau(), t2 in tau(),
        att in prop::array::uniform3(-0.5f64..0.5),
        sx in 0.0f64..1.0, sb in 0.0f64..1.0,
    ) {
        let p = VehicleParams::folaga();
        let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
        // a first sample moves the thrust off zero, so the slew bounds of the second differ
        alloc.allocate(&input(&p, t1, att, sx, sb));
        let inp = input(&p, t2, att, sx, sb);
        let pr = alloc.problem(&inp);
        let sol = alloc.solve_raw(&pr);
        let (x, status) = (sol.x, sol.status);
        prop_assert!(matches!(status, AllocStatus::Solved | AllocStatus::Interior), "{status:?}");
        prop_assert!(sol.box_excess <= 1e-7, "raw iterate {} outside the box", sol.box_excess);
        let (z, s) = alloc.last_duals();
        let scale = 1.0 + pr.q.amax() + pr.p.amax();
        // stationarity: P x + q + [I; −I]ᵀ z = 0
        let mut grad = pr.p * x + pr.q;
        for i in 0..NV {
            grad[i] += z[i] - z[NV + i];
        }
        prop_assert!(grad.amax() <= 1e-6 * scale, "stationarity {}", grad.amax());
        // primal feasibility as an equation, [I; −I] x + s = [hi; −lo]: to clarabel's 1e-8
        // feasibility tolerance plus the clamp of its iterate (≤ 1e-7, asserted above)
        for i in 0..NV {
            prop_assert!((x[i] + s[i] - pr.hi[i]).abs() <= 1e-6, "upper slack {i}");
            prop_assert!((s[NV + i] - x[i] + pr.lo[i]).abs() <= 1e-6, "lower slack {i}");
        }
        for i in 0..2 * NV {
            prop_assert!(z[i] >= -1e-9 && s[i] >= -1e-9, "dual/primal feasibility");
            prop_assert!((z[i] * s[i]).abs() <= 1e-6 * scale, "complementarity {}", z[i] * s[i]);
        }
        for i in 0..NV {
            prop_assert!(x[i] >= pr.lo[i] && x[i] <= pr.hi[i], "x[{i}] outside its bounds");
        }
        // and the thrust respects range and slew in physical units
        let a = alloc.allocate(&inp);
        for (j, jet) in p.jets.iter().enumerate() {
            prop_assert!(a.thrust[j] >= jet.thrust_min && a.thrust[j] <= jet.thrust_max);
        }
        prop_assert!(a.eps_rate.b_rate.abs() <= p.eps_b_rate_max && a.eps_rate.p_rate.abs() <= p.eps_p_rate_max);
    }

    /// clarabel's minimiser equals the exact one found by enumerating active sets.
    #[test]
    fn qp_matches_an_independent_active_set_enumeration(
        t in tau(),
        att in prop::array::uniform3(-0.5f64..0.5),
        sx in 0.0f64..1.0, sb in 0.0f64..1.0,
        u0 in prop::array::uniform3(-1.0f64..1.0),
    ) {
        let p = VehicleParams::folaga();
        let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
        alloc.allocate(&input(&p, [u0[0] * 30.0, u0[1] * 10.0, 0.0, 0.0, 0.0, u0[2] * 6.0], att, sx, sb));
        let pr = alloc.problem(&input(&p, t, att, sx, sb));
        let (x, status, _) = alloc.solve(&pr);
        prop_assert!(status.is_solved());
        let exact = enumerate(&pr);
        let (fx, fe) = (pr.objective(&x), pr.objective(&exact));
        // interior-point accuracy: the objective to 1e-7 of its scale (clarabel's 1e-8 gap)
        prop_assert!((fx - fe).abs() <= 1e-7 * (1.0 + fe.abs()), "objective {fx} vs {fe}");
        // and the point as far as the objective determines it: at the constrained minimiser
        // e, f(x) − f(e) ≥ ½ (x − e)ᵀP(x − e) for any feasible x, so the P-weighted distance is
        // bounded by the objective's error (up to 1e-12 of rounding). An absolute bound on the
        // point would be wrong where P is flat: the battery's Hessian entry is ≈ 1/300 of the
        // jets' (its penalty scaled to its small authority), and there 1e-8 of objective
        // leaves 1.5e-3 of battery rate undetermined (seen: the regression file's last case).
        let d = x - exact;
        let pd = 0.5 * (d.transpose() * pr.p * d)[0];
        prop_assert!(pd <= (fx - fe) + 1e-12 * (1.0 + fe.abs()),
            "½ dᵀPd = {pd} > f(x) − f(e) = {}: {x} vs {exact}", fx - fe);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// The closed form is taken exactly when no bound is active, and then it is the minimiser
    /// clarabel finds. A small first sample, then demands that move by up to each DOF's reach
    /// in one sample, so that a bound is active in some cases and not in others (measured: a
    /// quarter of the cases are interior). When the sample is `Interior`, clarabel's point
    /// is no better (its objective ≥ the closed form's, up to 1e-12 of rounding) and lies
    /// within the P-norm its objective error allows; when it is not, the exact minimiser
    /// (enumeration) has a bound active, within 1e-9 (its linear solves' rounding on scaled
    /// variables of order 1).
    #[test]
    fn the_closed_form_is_used_exactly_when_no_bound_is_active(
        t0 in prop::array::uniform6(-0.3f64..0.3),
        dt in prop::array::uniform6(-1.0f64..1.0),
        att in prop::array::uniform3(-0.3f64..0.3),
        sx in 0.0f64..1.0, sb in 0.0f64..1.0,
    ) {
        let p = VehicleParams::folaga();
        let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
        alloc.allocate(&input(&p, t0, att, sx, sb));
        // the jets' DOF change by up to their slew per sample, heave and pitch by up to the
        // ε-rates' reach over the horizon (≈ 0.6 N, 0.4 N·m): both paths are common
        let reach = [1.5, 1.0, 0.6, 0.3, 0.4, 0.6];
        let t: [f64; 6] = std::array::from_fn(|i| t0[i] + dt[i] * reach[i]);
        let pr = alloc.problem(&input(&p, t, att, sx, sb));
        let closed = alloc.solve_raw(&pr);
        if closed.status == AllocStatus::Interior {
            // its KKT data: zero multipliers, and the slacks of [I; −I] x + s = [hi; −lo]
            // (exact up to one rounding of the subtraction: 1e-12 on bounds of order 1)
            let (z, s) = alloc.last_duals();
            prop_assert!(z.iter().all(|&v| v == 0.0), "{z:?}");
            for i in 0..NV {
                prop_assert!((closed.x[i] + s[i] - pr.hi[i]).abs() <= 1e-12, "upper slack {i}");
                prop_assert!((s[NV + i] - closed.x[i] + pr.lo[i]).abs() <= 1e-12, "lower slack {i}");
            }
        }
        let ipm = alloc.solve_clarabel(&pr);
        prop_assert!(ipm.status.is_solved(), "{:?}", ipm.status);
        // the duals are the last solve's: clarabel's now, whatever came before
        let (z, _) = alloc.last_duals();
        let mut grad = pr.p * ipm.x + pr.q;
        for i in 0..NV {
            grad[i] += z[i] - z[NV + i];
        }
        let scale = 1.0 + pr.q.amax() + pr.p.amax();
        prop_assert!(grad.amax() <= 1e-6 * scale, "stationarity {}", grad.amax());
        if closed.status == AllocStatus::Interior {
            prop_assert_eq!(closed.iterations, 0);
            let (fc, fi) = (pr.objective(&closed.x), pr.objective(&ipm.x));
            let round = 1e-12 * (1.0 + fc.abs());
            prop_assert!(fc <= fi + round, "closed form {fc} worse than clarabel {fi}");
            let d = ipm.x - closed.x;
            let pd = 0.5 * (d.transpose() * pr.p * d)[0];
            prop_assert!(pd <= (fi - fc) + round, "½ dᵀPd = {pd} > {}", fi - fc);
        } else {
            let e = enumerate(&pr);
            let active = (0..NV).any(|i| e[i] - pr.lo[i] <= 1e-9 || pr.hi[i] - e[i] <= 1e-9);
            prop_assert!(active, "clarabel called with no bound active: {e}");
        }
    }
}

/// Both paths occur on the draws above (so the proptest tests each): a 0.5-N change of the
/// surge demand is within the stern jet's 1-N slew per sample, a 5-N change is not.
#[test]
fn small_changes_are_interior_and_large_ones_are_not() {
    let p = VehicleParams::folaga();
    let status = |t: [f64; 6]| {
        let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
        alloc.allocate(&input(
            &p,
            [0.8, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0; 3],
            0.5,
            0.5,
        ));
        alloc.allocate(&input(&p, t, [0.0; 3], 0.5, 0.5)).status
    };
    assert_eq!(
        status([1.3, 0.0, 0.0, 0.0, 0.0, 0.0]),
        AllocStatus::Interior
    );
    assert_eq!(status([5.8, 0.0, 0.0, 0.0, 0.0, 0.0]), AllocStatus::Solved);
}

#[test]
fn absurd_or_non_finite_demands_stay_finite_and_inside_the_bounds() {
    let p = VehicleParams::folaga();
    let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
    for t in [
        [1e6, -1e6, 1e6, 1e6, -1e6, 1e6],
        [f64::NAN, 0.0, 0.0, 0.0, 0.0, 0.0],
        [f64::INFINITY, 1.0, 0.0, 0.0, 0.0, 0.0],
    ] {
        let a = alloc.allocate(&input(&p, t, [0.0; 3], 0.5, 0.5));
        assert!(a.thrust.iter().all(|u| u.is_finite()), "{a:?}");
        for (j, jet) in p.jets.iter().enumerate() {
            assert!(a.thrust[j] >= jet.thrust_min && a.thrust[j] <= jet.thrust_max);
        }
        assert!(a.eps_rate.b_rate.is_finite() && a.eps_rate.b_rate.abs() <= p.eps_b_rate_max);
        assert!(a.eps_rate.p_rate.is_finite() && a.eps_rate.p_rate.abs() <= p.eps_p_rate_max);
        if !t.iter().all(|x| x.is_finite()) {
            assert!(
                a.status.is_flagged(),
                "a non-finite demand is a flagged sample"
            );
        }
    }
    // 1e6 N is met as far as the actuators go: thrust at its slewed bound, the rest unmet
    alloc.reset();
    let a = alloc.allocate(&input(
        &p,
        [1e6, 0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0; 3],
        0.5,
        0.5,
    ));
    assert!(a.status.is_solved());
    assert!(
        (a.thrust[0] - 1.0).abs() < 1e-6,
        "stern jet slewed to 20 N/s × 50 ms = 1 N: {:?}",
        a.thrust
    );
    assert!((a.unmet[0] - (1e6 - 1.0)).abs() < 1e-3);
}

#[test]
fn clarabel_out_of_iterations_falls_back_with_a_flag() {
    let p = VehicleParams::folaga();
    let settings = AllocSettings {
        max_iter: 1,
        ..Default::default()
    };
    let mut alloc = Allocator::new(&p, settings, 0.05).unwrap();
    let a = alloc.allocate(&input(
        &p,
        [5.0, 2.0, 3.0, 0.0, 1.0, 1.0],
        [0.1, 0.0, 0.0],
        0.5,
        0.5,
    ));
    assert!(a.status.is_flagged(), "{:?}", a.status);
    assert!(a.thrust.iter().all(|u| u.is_finite()));
    for (j, jet) in p.jets.iter().enumerate() {
        assert!(a.thrust[j] >= jet.thrust_min && a.thrust[j] <= jet.thrust_max);
    }
}

/// Signs the physics fixes: a downward (τ₃ > 0) demand fills the tank, an upward one empties
/// it; a bow-up pitch demand (τ₅ > 0 in NED/FRD) moves the battery aft.
#[test]
fn the_slow_actuators_move_the_right_way() {
    let p = VehicleParams::folaga();
    for (tau, check) in [
        ([0.0, 0.0, 2.0, 0.0, 0.0, 0.0], "fill"),
        ([0.0, 0.0, -2.0, 0.0, 0.0, 0.0], "empty"),
        ([0.0, 0.0, 0.0, 0.0, 1.0, 0.0], "aft"),
    ] {
        let mut alloc = Allocator::new(&p, AllocSettings::default(), 0.05).unwrap();
        let a = alloc.allocate(&input(&p, tau, [0.0; 3], 0.5, 0.5));
        match check {
            "fill" => assert!(a.eps_rate.b_rate > 0.0, "{a:?}"),
            "empty" => assert!(a.eps_rate.b_rate < 0.0, "{a:?}"),
            _ => assert!(a.eps_rate.p_rate < 0.0, "{a:?}"),
        }
        assert_eq!(a.achieved[2], 0.0);
        assert_eq!(a.achieved[3], 0.0);
        assert_eq!(a.achieved[4], 0.0);
    }
}
