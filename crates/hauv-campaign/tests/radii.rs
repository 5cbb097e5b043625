//! The radii of the Lyapunov argument, each against a computation that does not share its
//! method: the trust-region solver against a dense parametrisation of the boundary (2-D),
//! against random points of the ellipsoid (12-D: none may beat it) and by its own maximiser
//! (which must lie on the boundary and attain the value); the block-wise closed form against
//! a grid over (‖z₁‖, ‖z₂‖); the region and level-set radii against random points of the
//! region itself, drawn by rejection.

use hauv_campaign::radii::{block_radius, level_radius, max_quadratic_on_ellipsoid, region_radius};
use nalgebra::{DMatrix, Matrix6};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The unrelaxed bound b(z) of Eq. 15, per DOF.
fn b(k1: &[f64; 6], k2: &[f64; 6], w: &[f64; 6], z: &[f64; 12]) -> f64 {
    (0..6)
        .map(|i| -k1[i] * z[i] * z[i] - k2[i] * z[i + 6] * z[i + 6] + w[i] * z[i + 6].abs())
        .sum()
}

/// 2-D: the maximum of (y + x₀)ᵀP(y + x₀) over the ellipse, from 10⁶ boundary points
/// x₀ + (√(c/d₁) cos θ, √(c/d₂) sin θ), agrees to 10⁻⁸ (the grid's spacing, 6·10⁻⁶ rad,
/// misses the maximum by O(θ²) ≈ 10⁻¹¹ relative), including the hard case (centre on the
/// axis orthogonal to the top eigenvector).
#[test]
fn the_trust_region_maximum_matches_a_dense_boundary_grid() {
    // (P row-major, d, x₀, c)
    type Case = ([f64; 4], [f64; 2], [f64; 2], f64);
    let cases: [Case; 5] = [
        ([1.0, 0.0, 0.0, 1.0], [1.0, 1.0], [2.0, 0.0], 1.0),
        ([1.0, 0.0, 0.0, 1.0], [0.1, 0.5], [0.0, 1.0], 0.5), // hard case: x₀ ⟂ top
        ([2.0, 0.7, 0.7, 1.0], [0.3, 2.0], [0.4, -0.8], 0.2),
        ([1.0, 0.0, 0.0, 30.0], [0.1, 30.0], [0.0, 0.05], 0.075),
        ([5.0, -1.0, -1.0, 0.5], [4.0, 0.2], [1.0, 1.0], 3.0),
    ];
    for (k, (pm, d, x0, c)) in cases.iter().enumerate() {
        let p = DMatrix::from_row_slice(2, 2, pm);
        let (v, y) = max_quadratic_on_ellipsoid(&p, d, x0, *c);
        let n = 1_000_000;
        let grid = (0..n)
            .map(|j| {
                let t = std::f64::consts::TAU * j as f64 / n as f64;
                let x = [
                    x0[0] + (c / d[0]).sqrt() * t.cos(),
                    x0[1] + (c / d[1]).sqrt() * t.sin(),
                ];
                p[(0, 0)] * x[0] * x[0] + 2.0 * p[(0, 1)] * x[0] * x[1] + p[(1, 1)] * x[1] * x[1]
            })
            .fold(f64::MIN, f64::max);
        assert!(
            (v - grid).abs() <= 1e-8 * grid.abs(),
            "case {k}: {v} vs {grid}"
        );
        // the maximiser is on the boundary
        let on = d[0] * y[0] * y[0] + d[1] * y[1] * y[1];
        assert!((on - c).abs() <= 1e-9 * c, "case {k}: {on} vs {c}");
    }
}

/// 12-D, random SPD P, diagonal d and centres: the maximiser lies on the ellipsoid and
/// attains the value (to rounding, 10⁻⁹ relative), and 20 000 random points of the boundary
/// never beat it.
#[test]
fn in_twelve_dimensions_no_random_boundary_point_beats_the_maximum() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for case in 0..20 {
        let g = DMatrix::from_fn(12, 12, |_, _| rng.random_range(-1.0..1.0));
        let p = &g * g.transpose() + DMatrix::identity(12, 12) * 0.1;
        let d: Vec<f64> = (0..12).map(|_| rng.random_range(0.05..30.0)).collect();
        // every other case centred at 0 in the first six coordinates (the campaign's z₁)
        let x0: Vec<f64> = (0..12)
            .map(|i| {
                if case % 2 == 0 && i < 6 {
                    0.0
                } else {
                    rng.random_range(-0.5..0.5)
                }
            })
            .collect();
        let c = rng.random_range(0.01..2.0);
        let (v, y) = max_quadratic_on_ellipsoid(&p, &d, &x0, c);
        let q = |y: &[f64]| {
            let x = DMatrix::from_fn(12, 1, |i, _| y[i] + x0[i]);
            (x.transpose() * &p * &x)[(0, 0)]
        };
        let on: f64 = (0..12).map(|i| d[i] * y[i] * y[i]).sum();
        assert!((on - c).abs() <= 1e-9 * c, "case {case}: on {on} vs {c}");
        assert!((q(y.as_slice()) - v).abs() <= 1e-9 * v, "case {case}");
        for _ in 0..20_000 {
            let u: Vec<f64> = (0..12).map(|_| rng.random_range(-1.0..1.0)).collect();
            let n = u.iter().map(|x| x * x).sum::<f64>().sqrt();
            let y: Vec<f64> = (0..12).map(|i| u[i] / n * (c / d[i]).sqrt()).collect();
            assert!(q(&y) <= v * (1.0 + 1e-12), "case {case}: {} > {v}", q(&y));
        }
    }
}

/// The block-wise closed form against a grid over b = ‖z₂‖ ∈ [0, w/ϱ₂] (a² = (wb − ϱ₂b²)/ϱ₁):
/// both branches (ϱ₂ ≥ 2ϱ₁ and below) and ϱ₂ < ϱ₁.
#[test]
fn the_block_radius_is_the_largest_norm_of_its_region() {
    for (w, r1, r2) in [
        (1.0, 0.1, 0.5),
        (2.0, 0.1, 0.2),
        (1.0, 0.1, 0.15),
        (0.3, 0.5, 0.2),
    ] {
        let n = 1_000_000;
        let best = (0..=n)
            .map(|k| {
                let b = w / r2 * k as f64 / n as f64;
                ((w * b - r2 * b * b) / r1 + b * b).sqrt()
            })
            .fold(0.0, f64::max);
        let r = block_radius(w, r1, r2);
        assert!(
            (r - best).abs() <= 1e-9 * best,
            "{w} {r1} {r2}: {r} vs {best}"
        );
    }
}

/// Random points of the region R = {b(z) ≥ 0} (rejection from its bounding box) never lie
/// beyond the region radius, and with M the built-in hull's inertia never beyond the level
/// radius either; the radii are ordered region ≤ level (M ≠ I) ≤ block-wise
/// ≤ Cauchy–Schwarz ≤ printed on the built-in gains (the block-wise bound relaxes the DOFs'
/// gains to their minimum, so it is above the region's).
#[test]
fn random_points_of_the_region_lie_inside_its_radii() {
    let k1 = [0.1, 0.1, 0.1, 0.5, 0.5, 0.2];
    let k2 = [20.0, 30.0, 30.0, 0.5, 10.0, 10.0];
    let w = [0.35, 0.05, 0.7, 0.003, 0.02, 0.01];
    let r = region_radius(&k1, &k2, &w);
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    // R ⊂ the box |z₁ᵢ| ≤ √(C/k₁ᵢ), 0 ≤ |z₂ᵢ| ≤ ωᵢ/k₂ᵢ
    let cc: f64 = (0..6).map(|i| w[i] * w[i] / (4.0 * k2[i])).sum();
    let mut inside = 0;
    let mut far: f64 = 0.0;
    while inside < 20_000 {
        let z: [f64; 12] = std::array::from_fn(|i| {
            let h = if i < 6 {
                (cc / k1[i]).sqrt()
            } else {
                w[i - 6] / k2[i - 6]
            };
            rng.random_range(-h..=h)
        });
        if b(&k1, &k2, &w, &z) >= 0.0 {
            inside += 1;
            far = far.max(z.iter().map(|x| x * x).sum::<f64>().sqrt());
        }
    }
    assert!(far <= r, "{far} > {r}");
    // the sample reaches most of the way out: the radius is not loose by much
    assert!(far >= 0.5 * r, "{far} vs {r}");
    let wl2 = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    let blk = block_radius(wl2, 0.1, 0.5);
    assert!(r < blk && blk < wl2 / 0.1 && wl2 / 0.1 < 6.0 * 0.7 / 0.1);
    let m = Matrix6::from_diagonal(&nalgebra::Vector6::new(
        31.4, 61.2, 61.2, 0.0745, 12.0, 12.0,
    ));
    let lv = level_radius(&k1, &k2, &w, &[m]);
    assert!(lv > r, "{lv} vs {r}");
    // every sampled point of R is in {V_z ≤ c*} and so within the level radius
    assert!(far <= lv);
    // a heavier corner of the ε range can only widen it
    let lv2 = level_radius(&k1, &k2, &w, &[m, m * 1.05]);
    assert!(lv2 >= lv);
    // no disturbance: every radius is 0
    assert_eq!(region_radius(&k1, &k2, &[0.0; 6]), 0.0);
    assert_eq!(level_radius(&k1, &k2, &[0.0; 6], &[m]), 0.0);
}
