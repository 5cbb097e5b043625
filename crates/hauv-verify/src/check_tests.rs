//! Unit tests of the per-chunk bookkeeping that the public API reaches only through the
//! (randomised) local search.

use super::*;

fn scored(obj: f64) -> Eval {
    Eval::Scored(vec![(obj, Status::Pass)])
}

/// The local search starts from the four samples that came closest to violating an
/// inequality, best first, whatever order the samples arrive in.
#[test]
fn the_four_best_inequality_samples_are_kept_best_first() {
    let objs = [0.1, 0.5, 0.2, 0.9, 0.3, 0.7, 0.05, 0.6];
    let mut acc = Acc::new();
    for &o in &objs {
        acc.record(scored(o), &Sample::new(), true);
    }
    let kept: Vec<f64> = acc.best.iter().map(|b| b.0).collect();
    assert_eq!(kept, vec![0.9, 0.7, 0.6, 0.5]);
    assert_eq!(acc.res.evaluated, objs.len());
    assert_eq!(acc.res.residual, 0.9);
    // an equality is never searched, so nothing is kept for it
    let mut eq = Acc::new();
    for &o in &objs {
        eq.record(scored(o), &Sample::new(), false);
    }
    assert!(eq.best.is_empty());
    // merging two chunks keeps the four best of both
    let mut other = Acc::new();
    for o in [0.95, 0.65, 0.0] {
        other.record(scored(o), &Sample::new(), true);
    }
    let merged: Vec<f64> = acc.merge(other).best.iter().map(|b| b.0).collect();
    assert_eq!(merged, vec![0.95, 0.9, 0.7, 0.65]);
}
