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
    let currents = [
        SeaCurrent::None,
        SeaCurrent::Force {
            f_w: [2.0, -1.0, 0.5],
            angles_w: [0.0, 0.1, 0.7],
        },
        SeaCurrent::RelativeVelocity {
            v_n: [0.3, -0.2, 0.1],
        },
    ];
    for form in [ModelForm::Corrected, ModelForm::AsPrinted] {
        for cur in currents {
            for neglected in [false, true] {
                let plant = Plant::new(p.clone())
                    .with_form(form)
                    .with_current(cur)
                    .with_neglected_dynamics(neglected);
                let bal = |t: Terms| {
                    plant
                        .balance_terms(&plant.params, &eta, &nu, &eps, &eps_dot, &eps_ddot, t)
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
