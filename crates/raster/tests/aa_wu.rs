//! Wu lines: the tent rule's invariants, checked against the closed form per column.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{wu_line, Point, RasterError, Rect};
use std::collections::HashMap;

fn collect(p0: [f64; 2], p1: [f64; 2], clip: Rect) -> HashMap<Point, f64> {
    let mut m = HashMap::new();
    wu_line(p0, p1, clip, |p, c| {
        assert!(clip.contains(p), "{p:?} outside {clip:?}");
        assert!(c > 0.0 && c <= 1.0 + 1e-6, "coverage {c}");
        assert!(m.insert(p, c as f64).is_none(), "pixel {p:?} twice");
    })
    .unwrap();
    m
}

/// Overlap of [u − ½, u + ½] with [a, b].
fn overlap(u: f64, a: f64, b: f64) -> f64 {
    ((u + 0.5).min(b) - (u - 0.5).max(a)).max(0.0)
}

#[test]
fn column_sums_and_centroids_follow_the_line() {
    let mut rng = Pcg64::seed_from_u64(21);
    let clip = Rect::new(-50, -50, 50, 50);
    for _ in 0..500 {
        let p0 = [rng.gen_range(-40.0..40.0), rng.gen_range(-40.0..40.0)];
        let p1 = [rng.gen_range(-40.0..40.0), rng.gen_range(-40.0..40.0)];
        let m = collect(p0, p1, clip);
        let x_major = (p1[0] - p0[0]).abs() >= (p1[1] - p0[1]).abs();
        let uv = |p: [f64; 2]| if x_major { (p[0], p[1]) } else { (p[1], p[0]) };
        let ((ua, va), (ub, vb)) = if uv(p0).0 <= uv(p1).0 {
            (uv(p0), uv(p1))
        } else {
            (uv(p1), uv(p0))
        };
        let mut cols: HashMap<i32, (f64, f64)> = HashMap::new();
        for (p, c) in &m {
            let (pu, pv) = if x_major { (p.x, p.y) } else { (p.y, p.x) };
            let e = cols.entry(pu).or_default();
            e.0 += c;
            e.1 += c * pv as f64;
        }
        for col in -50..50 {
            let w = overlap(col as f64, ua, ub);
            let (sum, mom) = cols.get(&col).copied().unwrap_or_default();
            assert!(
                (sum - w).abs() < 1e-5,
                "column {col}: sum {sum} vs overlap {w}"
            );
            if w > 1e-3 {
                let want = va + (col as f64 - ua) * (vb - va) / (ub - ua);
                assert!((mom / sum - want).abs() < 1e-4, "column {col} centroid");
            }
        }
        // Endpoint order does not matter.
        assert_eq!(m, collect(p1, p0, clip));
    }
}

#[test]
fn axis_lines_through_centres_are_crisp() {
    let m = collect([0.0, 3.0], [10.0, 3.0], Rect::new(-5, -5, 20, 20));
    for x in 1..10 {
        assert_eq!(m.get(&Point::new(x, 3)), Some(&1.0));
    }
    assert_eq!(m.get(&Point::new(0, 3)), Some(&0.5));
    assert_eq!(m.len(), 11);
    let half = collect([0.0, 3.5], [10.0, 3.5], Rect::new(-5, -5, 20, 20));
    assert_eq!(half.get(&Point::new(5, 3)), Some(&0.5));
    assert_eq!(half.get(&Point::new(5, 4)), Some(&0.5));
    assert!(collect([2.0, 2.0], [2.0, 2.0], Rect::new(0, 0, 5, 5)).is_empty());
}

#[test]
fn huge_endpoints_cost_the_clip_and_errors() {
    let clip = Rect::new(0, 0, 30, 30);
    let m = collect([-1e9, -1e9], [1e9, 1e9], clip);
    for i in 0..30 {
        assert!((m[&Point::new(i, i)] - 1.0).abs() < 1e-6);
    }
    assert!(matches!(
        wu_line([f64::NAN, 0.0], [1.0, 1.0], clip, |_, _| {}),
        Err(RasterError::NonFinite(_))
    ));
    assert!(wu_line([1e300, 0.0], [1.0, 1.0], clip, |_, _| {}).is_err());
}
