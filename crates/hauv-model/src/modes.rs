//! Modes of a linearisation: eigenvalues and eigenvectors of $A$ (faer's non-symmetric
//! eigensolver), each with its natural frequency and damping ratio (a complex pair) or time
//! constant (a real eigenvalue), its dominant state component, and whether the inputs reach it
//! (the Popov–Belevitch–Hautus test, rank $[\lambda I - A,\ B] = n$).

use crate::linearize::{Linearization, STATE_NAMES};
use crate::plant::STATE_DIM;
use faer::c64;

/// One mode: a distinct eigenvalue (for a complex pair, the one with positive imaginary
/// part) with its multiplicity.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Mode {
    /// Real part of $\lambda$ \[1/s\].
    pub re: f64,
    /// Imaginary part (≥ 0) \[rad/s\].
    pub im: f64,
    /// How many eigenvalues coincide here (within the tolerance).
    pub multiplicity: usize,
    /// Natural frequency $|\lambda|$ \[rad/s\] (complex pairs).
    pub natural_frequency: Option<f64>,
    /// Damping ratio $-\mathrm{Re}\,\lambda / |\lambda|$ (complex pairs).
    pub damping_ratio: Option<f64>,
    /// Time constant $-1/\lambda$ \[s\] (real, negative eigenvalues).
    pub time_constant: Option<f64>,
    /// The state components with the largest share of each eigenvector (for a repeated
    /// eigenvalue the eigenvectors are one basis of the eigenspace among many).
    pub dominant: Vec<&'static str>,
    /// How many of the `multiplicity` modes no input reaches: $n - \mathrm{rank}[\lambda I - A,\ B]$
    /// (Popov–Belevitch–Hautus).
    pub uncontrollable: usize,
}

/// All modes and the controllability of $(A, B)$.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct Modes {
    /// Distinct modes, slowest first (by $|\lambda|$).
    pub modes: Vec<Mode>,
    /// Dimension of the controllable subspace: $n - \sum_\lambda (n - \mathrm{rank}[\lambda I - A,\ B])$.
    pub controllable_rank: usize,
}

/// Why no modes could be computed.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum ModesError {
    /// faer's eigensolver did not converge.
    #[error("the eigensolver did not converge on A")]
    NoConvergence,
}

/// Relative tolerance for "zero" and "equal" eigenvalues and singular values: 1e-9 of the
/// matrix scale, far above the ~1e-15 rounding of the eigensolver on these 20 × 20 matrices
/// (whose repeated eigenvalues — integrators, servo lags — are not defective) and below the
/// closest distinct physical pair (sway and heave decay at rest, 8e-6 apart).
const REL_TOL: f64 = 1e-9;

fn faer_mat(a: &nalgebra::DMatrix<f64>) -> faer::Mat<f64> {
    faer::Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)])
}

/// Eigenvalues, modes and controllability of a linearisation.
///
/// # Example
/// ```
/// use hauv_model::{InputSet, Plant, PlantState, VehicleParams, linearize, modes};
/// let p = hauv_model::ValidParams::folaga();
/// let lin = linearize(&Plant::new(p.clone()), &PlantState::at_rest(&p), &[0.0; 5], InputSet::Jets).unwrap();
/// let m = modes(&lin).unwrap();
/// // the pitch pendulum: a damped oscillation in θ
/// assert!(m.modes.iter().any(|x| x.natural_frequency.is_some() && x.dominant.contains(&"theta")));
/// ```
pub fn modes(lin: &Linearization) -> Result<Modes, ModesError> {
    let a = nalgebra::DMatrix::from_fn(STATE_DIM, STATE_DIM, |i, j| lin.a[(i, j)]);
    let scale = a.abs().max().max(1.0);
    let tol = REL_TOL * scale;
    let evd = faer_mat(&a)
        .eigen()
        .map_err(|_| ModesError::NoConvergence)?;
    let (s, u) = (evd.S(), evd.U());
    let mut modes: Vec<Mode> = Vec::new();
    let mut deficiency = 0;
    for k in 0..STATE_DIM {
        let l: c64 = s[k];
        if l.im < -tol {
            continue; // the conjugate of a pair, listed with its partner
        }
        let col: Vec<f64> = (0..STATE_DIM)
            .map(|i| {
                let z = u[(i, k)];
                (z.re * z.re + z.im * z.im).sqrt()
            })
            .collect();
        let dom = (0..STATE_DIM)
            .max_by(|&i, &j| col[i].total_cmp(&col[j]))
            .unwrap_or(0);
        if let Some(m) = modes
            .iter_mut()
            .find(|m| (m.re - l.re).abs() <= tol && (m.im - l.im.max(0.0)).abs() <= tol)
        {
            m.multiplicity += 1;
            if !m.dominant.contains(&STATE_NAMES[dom]) {
                m.dominant.push(STATE_NAMES[dom]);
            }
            continue;
        }
        // PBH once per distinct eigenvalue
        let pbh = faer::Mat::<c64>::from_fn(STATE_DIM, STATE_DIM + lin.b.ncols(), |i, j| {
            if j < STATE_DIM {
                let aij = c64::new(-a[(i, j)], 0.0);
                if i == j { aij + l } else { aij }
            } else {
                c64::new(lin.b[(i, j - STATE_DIM)], 0.0)
            }
        });
        let sv = pbh.singular_values().unwrap_or_default();
        let top = sv.first().copied().unwrap_or(0.0).max(scale);
        let rank = sv.iter().filter(|x| **x > REL_TOL * top).count();
        let d = STATE_DIM - rank;
        // a complex pair's deficiency counts for both members
        deficiency += if l.im > tol { 2 * d } else { d };
        let complex = l.im > tol;
        let mag = (l.re * l.re + l.im * l.im).sqrt();
        modes.push(Mode {
            re: l.re,
            im: l.im.max(0.0),
            multiplicity: 1,
            natural_frequency: complex.then_some(mag),
            damping_ratio: complex.then(|| -l.re / mag),
            time_constant: (!complex && l.re < -tol).then(|| -1.0 / l.re),
            dominant: vec![STATE_NAMES[dom]],
            uncontrollable: d,
        });
    }
    modes.sort_by(|x, y| (x.re * x.re + x.im * x.im).total_cmp(&(y.re * y.re + y.im * y.im)));
    Ok(Modes {
        modes,
        controllable_rank: STATE_DIM.saturating_sub(deficiency),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::linearize::InputSet;

    /// A diagonal A with one entry of magnitude 100 (the scale) and a pair `gap` apart.
    fn diagonal(gap: f64) -> Linearization {
        let mut a = nalgebra::SMatrix::<f64, STATE_DIM, STATE_DIM>::zeros();
        for i in 0..STATE_DIM {
            a[(i, i)] = -1.0 - i as f64;
        }
        a[(0, 0)] = -100.0;
        a[(1, 1)] = -2.0;
        a[(2, 2)] = -2.0 - gap;
        Linearization {
            f0: nalgebra::SVector::zeros(),
            a,
            b: nalgebra::DMatrix::from_fn(STATE_DIM, 1, |i, _| if i == 1 { 1.0 } else { 0.0 }),
            actuation: InputSet::Jets,
        }
    }

    /// A block-diagonal A whose modes are known exactly: damped oscillators
    /// ẍ + 2ζωẋ + ω²x = 0 on (position, rate) pairs, an unstable real mode, stable real ones.
    fn blocks(
        osc: &[(usize, usize, f64, f64)],
        unstable: usize,
        actuated: &[usize],
    ) -> Linearization {
        let mut a = nalgebra::SMatrix::<f64, STATE_DIM, STATE_DIM>::zeros();
        for i in 0..STATE_DIM {
            a[(i, i)] = -3.0;
        }
        for &(x, v, w, z) in osc {
            a[(x, x)] = 0.0;
            a[(x, v)] = 1.0;
            a[(v, x)] = -w * w;
            a[(v, v)] = -2.0 * z * w;
        }
        a[(unstable, unstable)] = 0.5;
        a[(2, 2)] = 0.0; // depth: a zero eigenvalue, neither decaying nor growing
        Linearization {
            f0: nalgebra::SVector::zeros(),
            a,
            b: nalgebra::DMatrix::from_fn(STATE_DIM, actuated.len(), |i, j| {
                if i == actuated[j] { 1.0 } else { 0.0 }
            }),
            actuation: InputSet::Jets,
        }
    }

    #[test]
    fn oscillators_unstable_modes_and_their_order_are_reported_exactly() {
        // θ–q at ω = 0.5 (θ dominant: |v_θ| = 1 > |v_q| = ω), p–φ reversed at ω = 3 (p rate
        // dominant: |v_p| = ω|v_φ|), and the same 3 rad/s oscillator again on v–u (a repeated
        // pair), all at ζ = 0.2; ψ unstable at +0.5; only u is actuated
        let osc = [(4, 10, 0.5, 0.2), (3, 9, 3.0, 0.2), (7, 6, 3.0, 0.2)];
        let m = modes(&blocks(&osc, 5, &[6])).unwrap();
        let complex: Vec<&Mode> = m
            .modes
            .iter()
            .filter(|x| x.natural_frequency.is_some())
            .collect();
        assert_eq!(complex.len(), 2, "{:?}", m.modes); // each pair once, the repeated pair merged
        let slow = complex
            .iter()
            .find(|x| x.natural_frequency.unwrap() < 1.0)
            .unwrap();
        let fast = complex
            .iter()
            .find(|x| x.natural_frequency.unwrap() > 1.0)
            .unwrap();
        for (x, w) in [(slow, 0.5), (fast, 3.0)] {
            assert!((x.natural_frequency.unwrap() - w).abs() < 1e-9);
            assert!((x.damping_ratio.unwrap() - 0.2).abs() < 1e-9);
            assert!((x.im - w * (1.0f64 - 0.04).sqrt()).abs() < 1e-9 && x.im > 0.0);
            assert_eq!(x.time_constant, None); // an oscillation has no time constant
        }
        assert_eq!((slow.multiplicity, fast.multiplicity), (1, 2));
        assert_eq!(slow.dominant, vec!["theta"]);
        assert_eq!(fast.dominant, vec!["p", "u"]);
        // the unstable real mode: no time constant, no frequency
        let up = m.modes.iter().find(|x| (x.re - 0.5).abs() < 1e-9).unwrap();
        assert_eq!(
            (up.time_constant, up.natural_frequency, up.dominant.clone()),
            (None, None, vec!["psi"])
        );
        let zero = m
            .modes
            .iter()
            .find(|x| x.re.abs() < 1e-12 && x.im == 0.0)
            .unwrap();
        assert_eq!(
            (zero.time_constant, zero.dominant.clone()),
            (None, vec!["z"])
        );
        // controllability: u is actuated, so of the repeated pair one copy is reachable; the
        // θ–q pair (2), the p–φ copy (2) and every real mode but none are not
        assert_eq!(slow.uncontrollable, 1);
        assert_eq!(m.controllable_rank, 2);
        // slowest first by |λ|: 0 (z), 0.5 (θ–q and ψ tie), then 3 (the −3 reals and the pair)
        let mags: Vec<f64> = m.modes.iter().map(|x| x.re.hypot(x.im)).collect();
        assert!(mags.windows(2).all(|w| w[0] <= w[1] + 1e-12), "{mags:?}");
        assert!(mags[0] < 1e-12 && (mags[1] - 0.5).abs() < 1e-9);
        assert!((mags[mags.len() - 1] - 3.0).abs() < 1e-9);
    }

    #[test]
    fn the_order_is_by_modulus_not_by_frequency() {
        // a pair at ω = 3 (λ = −0.6 ± 2.94i, |λ| = 3) among distinct real modes at −2.5 …
        // −2.9 on both sides of it along the diagonal: the reals come first although the
        // pair's imaginary part (2.94) alone is larger than their modulus' square root
        let mut lin = blocks(&[(4, 10, 3.0, 0.2)], 5, &[6]);
        for i in 0..STATE_DIM {
            if lin.a[(i, i)] == -3.0 {
                lin.a[(i, i)] = -2.5 - 0.02 * i as f64;
            }
        }
        let m = modes(&lin).unwrap();
        let mags: Vec<f64> = m.modes.iter().map(|x| x.re.hypot(x.im)).collect();
        assert!(mags.windows(2).all(|w| w[0] <= w[1] + 1e-12), "{mags:?}");
        let last = m.modes.last().unwrap();
        assert!(
            (last.natural_frequency.unwrap() - 3.0).abs() < 1e-9,
            "{last:?}"
        );
        assert_eq!(m.modes.len(), 19); // 0, 0.5, 16 distinct reals, the pair
    }

    #[test]
    fn the_dominant_state_is_the_largest_in_modulus_whatever_its_sign() {
        // upper-triangular couplings give real modes with eigenvectors ∝ (−2, 1) on (u, v)
        // (λ = −2.25) and ∝ (2, 1) on (p, q) (λ = −5.5): u and p dominate, whichever overall
        // sign the eigensolver returns
        let mut lin = diagonal(1.0);
        let a = &mut lin.a;
        for i in 0..STATE_DIM {
            for j in 0..STATE_DIM {
                if i != j {
                    a[(i, j)] = 0.0;
                }
            }
        }
        (a[(6, 6)], a[(7, 7)], a[(6, 7)]) = (-1.25, -2.25, 2.0);
        (a[(9, 9)], a[(10, 10)], a[(9, 10)]) = (-4.5, -5.5, -2.0);
        let m = modes(&lin).unwrap();
        let at = |re: f64| m.modes.iter().find(|x| (x.re - re).abs() < 1e-9).unwrap();
        assert_eq!(at(-2.25).dominant, vec!["u"], "{:?}", at(-2.25));
        assert_eq!(at(-5.5).dominant, vec!["p"], "{:?}", at(-5.5));
    }

    #[test]
    fn a_slow_oscillation_is_dominated_by_its_position_at_any_damping() {
        // eigenvector (1, λ) of ẍ + 2ζωẋ + ω²x: |λ| = ω < 1, so the position dominates for
        // every ζ < 1, whatever complex phase the eigensolver gives the vector
        for (w, z) in [(0.5, 0.05), (0.8, 0.5), (0.9, 0.9), (0.3, 0.7), (0.95, 0.3)] {
            let m = modes(&blocks(&[(4, 10, w, z)], 5, &[6])).unwrap();
            let osc = m
                .modes
                .iter()
                .find(|x| x.natural_frequency.is_some())
                .unwrap();
            assert_eq!(osc.dominant, vec!["theta"], "ω = {w}, ζ = {z}: {osc:?}");
        }
    }

    #[test]
    fn eigenvalues_merge_within_the_tolerance_of_the_scale_only() {
        // tolerance 1e-9 × 100 = 1e-7: a gap of 5e-8 is one eigenvalue of multiplicity 2, a gap
        // of 5e-7 two; the tolerance scales with ‖A‖ (not its inverse, not an offset)
        let m = modes(&diagonal(5e-8)).unwrap();
        assert_eq!(m.modes.len(), STATE_DIM - 1);
        let pair = m.modes.iter().find(|x| (x.re + 2.0).abs() < 1e-6).unwrap();
        assert_eq!(pair.multiplicity, 2);
        assert_eq!(modes(&diagonal(5e-7)).unwrap().modes.len(), STATE_DIM);
        // slowest first: |λ| never decreases along the list (−2, −4 … −20, then −100)
        let mags: Vec<f64> = m.modes.iter().map(|x| x.re.hypot(x.im)).collect();
        assert!(mags.windows(2).all(|w| w[0] <= w[1]), "{mags:?}");
        assert_eq!(mags.first(), Some(&2.0));
        assert_eq!(mags.last(), Some(&100.0));
        // one input reaches state 1 only: of the merged pair at −2, one mode is unreachable,
        // and every other eigenvalue too
        assert_eq!(pair.uncontrollable, 1);
        assert_eq!(m.controllable_rank, 1);
        let t = m.modes.iter().find(|x| (x.re + 4.0).abs() < 1e-9).unwrap();
        assert_eq!(t.time_constant, Some(0.25));
        assert_eq!(t.natural_frequency, None);
    }
}
