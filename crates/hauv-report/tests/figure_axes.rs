//! Figures whose data span the whole f64 range, or none of it, still draw, at once.

use hauv_report::figures::{Series, color, figure, panel, scatter_panel};

fn series(points: Vec<(f64, f64)>) -> Series {
    Series {
        name: "x".into(),
        points,
        color: color(0),
        dashed: false,
    }
}

/// Each data set drawn as lines and as points, within a second each (a huge axis once made
/// plotters look for tick marks forever).
#[test]
fn degenerate_and_huge_axes_draw_at_once() {
    for pts in [
        vec![(0.0, 0.0), (1.0, 1.7e308)],
        vec![(-1.7e308, 0.0), (1.7e308, 1.0)],
        vec![(0.0, -f64::MAX), (1.0, f64::MAX)],
        vec![(3.0, 3.0), (3.0, 3.0)],
        vec![(1e300, 1e-300)],
        vec![],
    ] {
        let s = series(pts.clone());
        let t = std::time::Instant::now();
        let a = figure((400, 300), 1, 1, |a| {
            panel(&a[0], "t", "x", "y", std::slice::from_ref(&s), false)
        });
        let b = figure((400, 300), 1, 1, |a| {
            scatter_panel(&a[0], "t", "x", "y", std::slice::from_ref(&s))
        });
        // a second is 100× what a figure takes; the failure it guards against never ends
        assert!(
            t.elapsed().as_secs_f64() < 1.0,
            "{pts:?}: {:?}",
            t.elapsed()
        );
        assert!(a.is_ok() && b.is_ok(), "{pts:?}: {a:?} {b:?}");
    }
}
