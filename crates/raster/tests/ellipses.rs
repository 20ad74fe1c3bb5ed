//! The midpoint ellipse against the exact-integer statement of its pixel rule (see
//! `scanray_raster::ellipse`): column-nearest rows in region 1, row-nearest columns in region
//! 2, both from an independent bisection square root, walked with the documented clamps.

// The oracle keeps the closed form literally, ⌊(1 + isqrt(…))/2⌋.
#![allow(clippy::manual_div_ceil)]

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{circle_points, ellipse_points, Point};
use std::collections::BTreeSet;

fn isqrt(n: u128) -> u128 {
    let (mut lo, mut hi) = (0u128, 1u128 << 64);
    while hi - lo > 1 {
        let mid = lo + (hi - lo) / 2;
        if mid.checked_mul(mid).is_some_and(|m| m <= n) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// The quadrant walk of the pixel rule, from the closed forms.
fn oracle_quadrant(a: i128, b: i128) -> Vec<(i128, i128)> {
    if a == 0 || b == 0 {
        // Degenerate: the segment along the non-zero axis.
        return if a == 0 {
            (0..=b).rev().map(|v| (0, v)).collect()
        } else {
            (0..=a).map(|u| (u, 0)).collect()
        };
    }
    let col_nearest =
        |u: i128| (1 + isqrt((4 * b * b * (a * a - u * u) / (a * a)) as u128) as i128) / 2;
    let row_nearest =
        |w: i128| (1 + isqrt((4 * a * a * (b * b - w * w) / (b * b)) as u128) as i128) / 2;
    let mut out = vec![(0, b)];
    let (mut u, mut v) = (0, b);
    while u < a && v > 0 && 2 * b * b * (u + 1) < a * a * (2 * v - 1) {
        u += 1;
        v = col_nearest(u).clamp(v - 1, v);
        out.push((u, v));
    }
    for w in (0..v).rev() {
        u = row_nearest(w).clamp(u, u + 1);
        out.push((u, w));
    }
    while u < a {
        u += 1;
        out.push((u, 0));
    }
    out
}

fn oracle(a: u32, b: u32) -> Vec<Point> {
    let mut v = Vec::new();
    for (u, w) in oracle_quadrant(a as i128, b as i128) {
        for (su, sw) in [(1, 1), (-1, 1), (1, -1), (-1, -1)] {
            v.push(Point::new((su * u) as i32, (sw * w) as i32));
        }
    }
    v.sort();
    v.dedup();
    v
}

fn connected(set: &BTreeSet<Point>) -> bool {
    let Some(&start) = set.iter().next() else {
        return true;
    };
    let mut seen = BTreeSet::from([start]);
    let mut stack = vec![start];
    while let Some(p) = stack.pop() {
        for dx in -1..=1 {
            for dy in -1..=1 {
                let q = Point::new(p.x + dx, p.y + dy);
                if set.contains(&q) && seen.insert(q) {
                    stack.push(q);
                }
            }
        }
    }
    seen.len() == set.len()
}

fn check(a: u32, b: u32) -> BTreeSet<Point> {
    let got: Vec<Point> = ellipse_points((0, 0), a, b).unwrap().collect();
    let set: BTreeSet<Point> = got.iter().copied().collect();
    assert_eq!(
        set.len(),
        got.len(),
        "a={a} b={b}: a pixel was yielded twice"
    );
    let sorted: Vec<Point> = set.iter().copied().collect();
    assert_eq!(sorted, oracle(a, b), "a={a} b={b}");
    set
}

#[test]
fn all_semi_axes_up_to_80_match_the_rule_once_each_and_connected() {
    for a in 0..=80 {
        for b in 0..=80 {
            let set = check(a, b);
            assert!(connected(&set), "a={a} b={b} not 8-connected");
            for p in &set {
                assert!(
                    set.contains(&Point::new(-p.x, p.y)) && set.contains(&Point::new(p.x, -p.y))
                );
            }
            assert!(
                set.contains(&Point::new(a as i32, 0)) && set.contains(&Point::new(0, b as i32))
            );
        }
    }
}

#[test]
fn seeded_random_large_and_thin_ellipses() {
    let mut rng = Pcg64::seed_from_u64(31337);
    for case in 0..60 {
        let (a, b) = match case % 3 {
            0 => (rng.gen_range(0..3_000), rng.gen_range(0..3_000)),
            1 => (rng.gen_range(0..4), rng.gen_range(0..6_000)),
            _ => (rng.gen_range(0..6_000), rng.gen_range(0..4)),
        };
        let set = check(a, b);
        assert!(connected(&set), "a={a} b={b}");
    }
}

#[test]
fn equal_axes_are_close_to_the_circle() {
    // Same pixels as the midpoint circle except at most near the octant junctions.
    for r in 0..400u32 {
        let e: BTreeSet<Point> = ellipse_points((0, 0), r, r).unwrap().collect();
        let c: BTreeSet<Point> = circle_points((0, 0), r).collect();
        let diff = e.symmetric_difference(&c).count();
        assert!(diff <= 16, "r={r}: {diff} differing pixels");
        for p in e.symmetric_difference(&c) {
            let (x, y) = (p.x.abs(), p.y.abs());
            assert!(
                (x - y).abs() <= 2,
                "r={r}: {p:?} differs away from the diagonal"
            );
        }
    }
}

#[test]
fn out_of_range_semi_axes_are_errors_and_the_largest_valid_do_not_overflow() {
    assert!(ellipse_points((0, 0), u32::MAX, 3).is_err());
    assert!(ellipse_points((0, 0), 3, 1 << 31).is_err());
    let m = scanray_raster::MAX_SEMI_AXIS;
    let pts: Vec<Point> = ellipse_points((0, 0), m, m).unwrap().take(5000).collect();
    assert_eq!(pts[0], Point::new(0, m as i32));
    // Offsets beyond i32 are skipped, never wrapped.
    let far: Vec<Point> = ellipse_points((i32::MAX, 0), 10, 5).unwrap().collect();
    assert!(far.iter().all(|p| p.x >= i32::MAX - 10));
}
