//! The force balance's term selection (what the block-by-block linearisation relies on):
//! every term alone, added up, is the whole balance, and M and J come only with their flags.

use super::*;
use crate::{SeaCurrent, ValidParams};
use nalgebra::{Vector3, Vector6};

fn only(k: usize) -> Terms {
    Terms {
        mass: k == 0,
        rigid: k == 1,
        hydro: k == 2,
        restoring: k == 3,
        internal: k == 4,
        kinematics: k == 5,
    }
}

/// The three kinds of sea current, each with a direction off every axis.
fn currents() -> [SeaCurrent; 3] {
    [
        SeaCurrent::None,
        SeaCurrent::Force {
            f_w: [2.0, -1.0, 0.5],
            angles_w: [0.0, 0.1, 0.7],
        },
        SeaCurrent::RelativeVelocity {
            v_n: [0.3, -0.2, 0.1],
        },
    ]
}

#[test]
fn each_term_alone_adds_up_to_the_whole_balance() {
    let p = ValidParams::folaga();
    let eta = Vector6::new(1.0, 2.0, 3.0, 0.1, -0.2, 0.3);
    let nu = Vector6::new(0.5, 0.1, -0.2, 0.05, -0.03, 0.02);
    let mid = p.eps_p_mid;
    let eps = Epsilon::new(
        Vector3::new(mid[0] + 0.01, mid[1], mid[2]),
        p.eps_b_neutral() + 0.05,
    );
    let eps_dot = Epsilon::new(Vector3::new(0.002, 0.0, 0.0), 0.01);
    let eps_ddot = Epsilon::new(Vector3::new(-0.001, 0.0, 0.0), 0.003);
    let currents = currents();
    for form in [ModelForm::Corrected, ModelForm::AsPrinted] {
        for cur in currents {
            for neglected in [false, true] {
                let plant = Plant::new(p.clone())
                    .with_form(form)
                    .with_current(cur)
                    .with_neglected_dynamics(neglected);
                let state = PlantState {
                    eta,
                    nu,
                    eps,
                    eps_dot,
                };
                let bal = |t: Terms| {
                    plant
                        .balance_terms(&plant.params, &state, &eps_ddot, t)
                        .unwrap()
                };
                let all = bal(Terms::ALL);
                let parts: Vec<Balance<f64>> = (0..6).map(|k| bal(only(k))).collect();
                let rhs: Vector6<f64> = parts.iter().map(|b| b.rhs).sum();
                let d: Vector6<f64> = parts.iter().map(|b| b.d).sum();
                // the same terms summed in another order: rounding of forces up to ~10² N
                let tol = 1e-12 * all.rhs.amax().max(1.0);
                let case = format!("{form:?} {cur:?} F_m {neglected}");
                assert!(
                    (rhs - all.rhs).amax() <= tol,
                    "{case}: {:e}",
                    (rhs - all.rhs).amax()
                );
                assert!((d - all.d).amax() <= tol, "{case}");
                // every term contributes somewhere (none is silently dropped by its flag)
                for (k, b) in parts.iter().enumerate().take(5) {
                    let silent =
                        (k == 4 && form == ModelForm::Corrected && eps_dot.b == 0.0) || k == 0;
                    assert!(
                        silent || b.rhs.amax() > 0.0,
                        "{case}: term {k} adds nothing"
                    );
                }
                assert_eq!(parts[0].m, all.m, "{case}");
                assert_eq!(parts[5].j, all.j, "{case}");
                assert!(
                    parts
                        .iter()
                        .enumerate()
                        .all(|(k, b)| (k == 0) == b.m.is_some())
                );
                assert!(
                    parts
                        .iter()
                        .enumerate()
                        .all(|(k, b)| (k == 5) == b.j.is_some())
                );
            }
        }
    }
}

/// A parameter set whose entries differ (so a field read in place of another, or a wrong
/// index, shows): the Fòlaga with each symmetric pair of `M_A` and `I_s` moved apart (the
/// validation requires both symmetric).
fn distinct_params() -> crate::VehicleParams {
    let mut p = crate::VehicleParams::folaga();
    for r in 0..6 {
        for c in 0..6 {
            p.m_a[r][c] += 0.01 * (7 * r.min(c) + r.max(c)) as f64;
        }
    }
    for r in 0..3 {
        for c in 0..3 {
            p.i_s[r][c] += 1e-3 * (4 * r.min(c) + r.max(c)) as f64;
        }
    }
    p.lambda = [0.011, -0.007, 0.62];
    p.r_b = [0.13, 0.002, -0.004];
    p.d_l = [1.1, 2.2, 3.3, 0.44, 0.55, 0.66];
    p.d_q = [7.0, 8.0, 9.0, 0.1, 0.2, 0.3];
    p
}

#[test]
fn cached_params_read_as_the_vehicle_params() {
    // the f64 path's cache against VehicleParams' own impl, accessor by accessor, bit for bit
    // (a consistency check: both read the same struct; what it guards is the layout)
    type Read<'a> = &'a dyn Fn(&dyn PhysicalParams<f64>) -> Vec<f64>;
    let v = distinct_params();
    let cached = CachedParams::from(&v);
    let bits = |x: f64| x.to_bits();
    let p64 = |f: Read<'_>| {
        (
            f(&v).iter().map(|x| bits(*x)).collect::<Vec<_>>(),
            f(&cached).iter().map(|x| bits(*x)).collect::<Vec<_>>(),
        )
    };
    let cases: [(&str, Read<'_>); 11] = [
        ("m_s", &|p| vec![p.m_s()]),
        ("m_p", &|p| vec![p.m_p()]),
        ("lambda", &|p| p.lambda().as_slice().to_vec()),
        ("i_s", &|p| p.i_s().as_slice().to_vec()),
        ("r_b", &|p| p.r_b().as_slice().to_vec()),
        ("g", &|p| vec![p.g()]),
        ("buoyancy", &|p| vec![p.buoyancy()]),
        ("m_a", &|p| p.m_a().as_slice().to_vec()),
        ("d_l", &|p| p.d_l().as_slice().to_vec()),
        ("d_q", &|p| p.d_q().as_slice().to_vec()),
        ("skew_r_b_squared", &|p| {
            p.skew_r_b_squared().as_slice().to_vec()
        }),
    ];
    for (name, f) in cases {
        let (a, b) = p64(f);
        assert_eq!(a, b, "{name}");
    }
    // and the values are the struct's, in nalgebra's (row, column) order
    assert_eq!(cached.m_a()[(1, 4)], v.m_a[1][4]);
    assert_eq!(cached.i_s()[(2, 0)], v.i_s[2][0]);
    assert_eq!(cached.buoyancy(), v.rho * v.g * v.volume);
}

#[test]
fn the_f64_path_is_the_generic_balance_bit_for_bit() {
    // Plant::derivative (cached parameters, inlined balance, unrolled LDLᵀ, block-diagonal J ν)
    // against the generic balance on the plant's own VehicleParams, solved by the same
    // spd_solve6, with J ν as the full 6×6 product: equal to the last bit (up to the sign of a
    // zero), over the three currents, both forms, with and without F_m, at a perturbed state
    let p = distinct_params().validated("test").unwrap();
    let mut x = crate::PlantState::at_rest(&p);
    x.eta = Vector6::new(3.0, -2.0, 7.0, 0.12, -0.31, 2.4);
    x.nu = Vector6::new(1.1, -0.2, 0.15, 0.03, -0.04, 0.05);
    x.eps.p.x += 0.01;
    x.eps.b += 0.04;
    x.eps_dot = Epsilon::new(Vector3::new(0.0006, 0.0, 0.0), 0.012);
    let u = crate::PlantInput {
        tau: Vector6::new(12.0, 0.4, -0.3, 0.02, 0.5, -0.1),
        eps_cmd: crate::EpsCommand {
            p_rate: -0.0007,
            b_rate: 0.015,
        },
    };
    for current in currents() {
        for (form, neglected) in [
            (crate::ModelForm::Corrected, true),
            (crate::ModelForm::Corrected, false),
            (crate::ModelForm::AsPrinted, true),
            (crate::ModelForm::AsPrinted, false),
        ] {
            let plant = Plant::new(p.clone())
                .with_current(current)
                .with_form(form)
                .with_neglected_dynamics(neglected);
            let fast = plant.derivative(&x, &u).unwrap();
            let eps_ddot = servo_acceleration(&p, &x.eps, &x.eps_dot, &u.eps_cmd);
            let b = plant.balance_terms(&*p, &x, &eps_ddot, Terms::ALL).unwrap();
            let nu_dot = spd_solve6(&b.m.unwrap(), &(u.tau + b.rhs)).unwrap();
            let eta_dot = b.j.unwrap() * x.nu;
            assert_eq!(fast.nu_dot, nu_dot, "{current:?} {form:?}");
            assert_eq!(fast.d, b.d, "{current:?} {form:?}");
            assert_eq!(fast.eta_dot, eta_dot, "{current:?} {form:?}");
            assert_eq!(fast.eps_ddot, eps_ddot);
        }
    }
}

#[test]
fn with_params_evaluates_the_new_parameters() {
    // the f64 path reads a cache of the parameters: a plant rebuilt with other parameters must
    // evaluate those (a stale cache would fly the old vehicle under the new one's name)
    let old = Plant::new(ValidParams::folaga());
    let new = distinct_params().validated("test").unwrap();
    let rebuilt = old.with_params(new.clone());
    let fresh = Plant::new(new.clone());
    let mut x = crate::PlantState::at_rest(&new);
    x.nu = Vector6::new(1.0, 0.1, -0.05, 0.02, 0.03, -0.04);
    let u = crate::PlantInput::default();
    let a = rebuilt.derivative(&x, &u).unwrap();
    let b = fresh.derivative(&x, &u).unwrap();
    assert_eq!(a.nu_dot, b.nu_dot);
    assert_ne!(old.derivative(&x, &u).unwrap().nu_dot, b.nu_dot);
}
