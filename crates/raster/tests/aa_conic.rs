//! Exact-area disks, ellipses and rings against numerical integration and against the
//! exact polygon coverage of a fine inscribed polygon.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    disk_coverage, ellipse_coverage, polygon_coverage, ring_coverage, FillRule, RasterError, Rect,
};

/// ∫ over the pixel's x-range of the ellipse chord length within the pixel's y-range,
/// by the composite midpoint rule with `n` steps.
fn integrate(c: [f64; 2], rx: f64, ry: f64, x: i32, y: i32, n: usize) -> f64 {
    let (l, t, b) = (x as f64 - 0.5, y as f64 - 0.5, y as f64 + 0.5);
    let h = 1.0 / n as f64;
    let mut a = 0.0;
    for i in 0..n {
        let s = l + (i as f64 + 0.5) * h;
        let u = (s - c[0]) / rx;
        if u.abs() >= 1.0 {
            continue;
        }
        let half = ry * (1.0 - u * u).sqrt();
        let lo = (c[1] - half).max(t);
        let hi = (c[1] + half).min(b);
        if hi > lo {
            a += (hi - lo) * h;
        }
    }
    a
}

#[test]
fn ellipse_matches_numerical_integration() {
    let mut rng = Pcg64::seed_from_u64(31);
    let clip = Rect::new(-1, -1, 13, 13);
    for _ in 0..40 {
        let c = [rng.gen_range(3.0..9.0), rng.gen_range(3.0..9.0)];
        let (rx, ry) = (rng.gen_range(0.2..6.0), rng.gen_range(0.2..6.0));
        let cov = ellipse_coverage(c, rx, ry, clip).unwrap();
        for y in clip.y0..clip.y1 {
            for x in clip.x0..clip.x1 {
                let got = cov[((y - clip.y0) * 14 + (x - clip.x0)) as usize] as f64;
                let want = integrate(c, rx, ry, x, y, 4000);
                assert!(
                    (got - want).abs() < 2e-4,
                    "({x},{y}) {got} vs {want}, c {c:?} r {rx} {ry}"
                );
            }
        }
    }
}

#[test]
fn disk_matches_fine_polygon_and_total_area() {
    let clip = Rect::new(0, 0, 24, 24);
    let (c, r) = ([11.3, 12.7], 9.1);
    let cov = disk_coverage(c, r, clip).unwrap();
    // A 4096-gon with the same area as the disk (radius scaled), exactly rasterised.
    let n = 4096;
    let k = (2.0 * std::f64::consts::PI
        / (n as f64 * (2.0 * std::f64::consts::PI / n as f64).sin()))
    .sqrt();
    let poly: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 * std::f64::consts::TAU / n as f64;
            [c[0] + r * k * a.cos(), c[1] + r * k * a.sin()]
        })
        .collect();
    let pc = polygon_coverage(&[poly], FillRule::NonZero, clip).unwrap();
    let worst = cov
        .iter()
        .zip(&pc)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0f32, f32::max);
    assert!(worst < 1.0 / 1024.0, "worst {worst}");
    let total: f64 = cov.iter().map(|&v| v as f64).sum();
    assert!(
        (total - std::f64::consts::PI * r * r).abs() < 1e-3,
        "{total}"
    );
}

#[test]
fn ring_is_the_difference_of_disks() {
    let clip = Rect::new(0, 0, 20, 20);
    let ring = ring_coverage([10.0, 10.0], 6.0, 1.5, clip).unwrap();
    let a = disk_coverage([10.0, 10.0], 6.75, clip).unwrap();
    let b = disk_coverage([10.0, 10.0], 5.25, clip).unwrap();
    for i in 0..ring.len() {
        assert!((ring[i] - (a[i] - b[i])).abs() < 1e-6);
    }
    let total: f64 = ring.iter().map(|&v| v as f64).sum();
    let want = std::f64::consts::PI * (6.75f64.powi(2) - 5.25f64.powi(2));
    assert!((total - want).abs() < 1e-3);
}

#[test]
fn bad_input() {
    let clip = Rect::new(0, 0, 4, 4);
    assert!(matches!(
        disk_coverage([f64::NAN, 0.0], 1.0, clip),
        Err(RasterError::NonFinite(_))
    ));
    assert!(matches!(
        disk_coverage([0.0, 0.0], -1.0, clip),
        Err(RasterError::OutOfRange(_))
    ));
    assert!(disk_coverage([0.0, 0.0], 1e9, clip).is_err());
    assert!(disk_coverage([0.0, 0.0], 0.0, clip)
        .unwrap()
        .iter()
        .all(|&v| v == 0.0));
}
