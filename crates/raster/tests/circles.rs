//! Midpoint circles and disk spans against the closed form
//! `y(x) = ⌊(1 + isqrt(4r² − 4x²))/2⌋` on the octant `0 <= x <= y`, with an integer square
//! root written here independently (bisection).

// The oracle keeps the closed form literally, ⌊(1 + isqrt(…))/2⌋.
#![allow(clippy::manual_div_ceil)]

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    circle_points, circle_points_clipped, disk_spans, disk_spans_clipped, Point, Rect, Span,
};
use std::collections::{BTreeMap, BTreeSet};

/// `⌊√n⌋` by bisection: slow and obviously correct.
fn isqrt(n: u128) -> u128 {
    let (mut lo, mut hi) = (0u128, 1u128 << 64);
    // Invariant: lo² <= n < hi².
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

fn y_of(r: i64, x: i64) -> i64 {
    let n = 4 * (r as i128 * r as i128) - 4 * (x as i128 * x as i128);
    ((1 + isqrt(n as u128)) / 2) as i64
}

/// The oracle circle as offsets from the centre, sorted, without duplicates.
fn oracle_offsets(r: i64) -> Vec<(i64, i64)> {
    let mut v = Vec::new();
    let mut x = 0;
    while x <= y_of(r, x) {
        let y = y_of(r, x);
        for (p, q) in [(x, y), (y, x)] {
            for (sx, sy) in [(1, 1), (1, -1), (-1, 1), (-1, -1)] {
                v.push((sx * p, sy * q));
            }
        }
        x += 1;
    }
    v.sort();
    v.dedup();
    v
}

/// Membership of one offset in the oracle circle: `(min, max)` of `|p|, |q|` must be an
/// octant point `(s, y(s))`.
fn on_circle(r: i64, p: i64, q: i64) -> bool {
    let (s, l) = (p.abs().min(q.abs()), p.abs().max(q.abs()));
    s <= r && l == y_of(r, s)
}

#[test]
fn radii_0_to_2000_match_the_closed_form_exactly_once() {
    for r in 0..=2000u32 {
        let c = Point::new(17, -40);
        let mut got: Vec<(i64, i64)> = circle_points(c, r)
            .map(|p| (p.x as i64 - c.x as i64, p.y as i64 - c.y as i64))
            .collect();
        let n = got.len();
        got.sort();
        got.dedup();
        assert_eq!(got.len(), n, "r = {r}: a pixel was yielded twice");
        assert_eq!(got, oracle_offsets(r as i64), "r = {r}");
    }
}

#[test]
fn zero_radius_is_one_pixel() {
    assert_eq!(
        circle_points((3, 4), 0).collect::<Vec<_>>(),
        [Point::new(3, 4)]
    );
    let clip = Rect::new(0, 0, 10, 10);
    assert_eq!(
        circle_points_clipped((3, 4), 0, clip).collect::<Vec<_>>(),
        [Point::new(3, 4)]
    );
    assert_eq!(circle_points_clipped((30, 4), 0, clip).count(), 0);
    assert_eq!(
        disk_spans((3, 4), 0).collect::<Vec<_>>(),
        [Span { y: 4, x0: 3, x1: 4 }]
    );
}

#[test]
fn huge_radii_do_not_overflow() {
    let r = u32::MAX;
    // The first octant steps from the top, compared with the closed form.
    let c = Point::new(0, 0);
    let clip = Rect::new(-300, i32::MIN, 300, i32::MAX);
    let mut got: Vec<Point> = circle_points_clipped(c, r, clip).collect();
    got.sort();
    // Everything representable lies outside i32 rows here except nothing: r > i32::MAX.
    assert!(got.is_empty());
    // Centre far away so that part of the circle is representable.
    let c = Point::new(0, i32::MIN);
    // Its lowest row is i32::MIN + 4·10⁹ = 1_852_516_352.
    let clip = Rect::new(-500, 1_852_516_000, 500, 1_852_516_400);
    let got: BTreeSet<Point> = circle_points_clipped(c, 4_000_000_000, clip).collect();
    assert!(!got.is_empty());
    for p in &got {
        assert!(on_circle(
            4_000_000_000,
            p.x as i64,
            p.y as i64 - i32::MIN as i64
        ));
    }
    assert_eq!(got.len(), 1000);
    // The unclipped iterator skips unrepresentable pixels instead of wrapping.
    let first: Vec<Point> = circle_points((i32::MAX, i32::MAX), u32::MAX)
        .take(10)
        .collect();
    for p in &first {
        assert!(on_circle(
            u32::MAX as i64,
            p.x as i64 - i32::MAX as i64,
            p.y as i64 - i32::MAX as i64
        ));
    }
}

#[test]
fn clipped_moderate_radii_equal_the_filtered_circle() {
    let mut rng = Pcg64::seed_from_u64(42);
    for _ in 0..3000 {
        let r = rng.gen_range(0..300u32);
        let c = Point::new(rng.gen_range(-50..50), rng.gen_range(-50..50));
        let x0 = rng.gen_range(-400..400);
        let y0 = rng.gen_range(-400..400);
        let clip = Rect::new(
            x0,
            y0,
            x0 + rng.gen_range(-5..500),
            y0 + rng.gen_range(-5..500),
        );
        let got: Vec<Point> = circle_points_clipped(c, r, clip).collect();
        let mut sorted = got.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), got.len(), "duplicate in clipped circle");
        let mut want: Vec<Point> = circle_points(c, r).filter(|p| clip.contains(*p)).collect();
        want.sort();
        assert_eq!(sorted, want, "r={r} c={c:?} clip={clip:?}");
    }
}

#[test]
fn clipped_huge_coordinates_match_the_closed_form() {
    let mut rng = Pcg64::seed_from_u64(2024);
    let big = 1_000_000_000i64;
    let mut visible = 0;
    for case in 0..600 {
        let r = if case % 3 == 0 {
            rng.gen_range(0..2000u32)
        } else {
            rng.gen_range(0..=1_000_000_000u32)
        };
        let c = Point::new(
            rng.gen_range(-big..=big) as i32,
            rng.gen_range(-big..=big) as i32,
        );
        let (w, h) = (rng.gen_range(0..48i64), rng.gen_range(0..48i64));
        // Mostly rects placed on the circle, some anywhere.
        let (px, py) = if case % 5 != 0 {
            let t: f64 = rng.gen_range(0.0..std::f64::consts::TAU);
            (
                c.x as i64 + (r as f64 * t.cos()) as i64,
                c.y as i64 + (r as f64 * t.sin()) as i64,
            )
        } else {
            (rng.gen_range(-big..=big), rng.gen_range(-big..=big))
        };
        let x0 = (px - w / 2).clamp(i32::MIN as i64, i32::MAX as i64 - w);
        let y0 = (py - h / 2).clamp(i32::MIN as i64, i32::MAX as i64 - h);
        let clip = Rect::new(x0 as i32, y0 as i32, (x0 + w) as i32, (y0 + h) as i32);
        let got: Vec<Point> = circle_points_clipped(c, r, clip).collect();
        let mut sorted = got.clone();
        sorted.sort();
        sorted.dedup();
        assert_eq!(sorted.len(), got.len(), "duplicate");
        let mut want = Vec::new();
        for y in clip.y0..clip.y1 {
            for x in clip.x0..clip.x1 {
                if on_circle(r as i64, x as i64 - c.x as i64, y as i64 - c.y as i64) {
                    want.push(Point::new(x, y));
                }
            }
        }
        want.sort();
        assert_eq!(sorted, want, "r={r} c={c:?} clip={clip:?}");
        visible += got.len();
    }
    assert!(
        visible > 5000,
        "too few visible pixels exercised: {visible}"
    );
}

#[test]
fn a_huge_circle_through_a_small_window() {
    // r = 10⁹ seen through 500×500: the iterator walks only the visible arc.
    let r = 1_000_000_000u32;
    let c = Point::new(250, 250 + r as i32);
    let clip = Rect::new(0, 0, 500, 500);
    let got: Vec<Point> = circle_points_clipped(c, r, clip).collect();
    assert!(got.len() >= 500);
    for p in &got {
        assert!(on_circle(
            r as i64,
            p.x as i64 - 250,
            p.y as i64 - c.y as i64
        ));
    }
    let cols: BTreeSet<i32> = got.iter().map(|p| p.x).collect();
    assert_eq!(cols.len(), 500);
}

/// The oracle disk: per row, the leftmost and rightmost outline pixel.
fn oracle_spans(c: Point, r: i64) -> Vec<Span> {
    let mut rows: BTreeMap<i64, (i64, i64)> = BTreeMap::new();
    for (x, y) in oracle_offsets(r) {
        let e = rows.entry(y).or_insert((x, x));
        e.0 = e.0.min(x);
        e.1 = e.1.max(x);
    }
    rows.into_iter()
        .map(|(y, (l, h))| Span {
            y: (y + c.y as i64) as i32,
            x0: (l + c.x as i64) as i32,
            x1: (h + c.x as i64 + 1) as i32,
        })
        .collect()
}

#[test]
fn disk_spans_match_the_outline_for_radii_0_to_600() {
    for r in 0..=600u32 {
        let c = Point::new(-3, 11);
        let got: Vec<Span> = disk_spans(c, r).collect();
        assert_eq!(got, oracle_spans(c, r as i64), "r = {r}");
    }
}

#[test]
fn clipped_disk_spans_are_the_clipped_spans() {
    let mut rng = Pcg64::seed_from_u64(99);
    for _ in 0..3000 {
        let r = rng.gen_range(0..200u32);
        let c = Point::new(rng.gen_range(-100..100), rng.gen_range(-100..100));
        let x0 = rng.gen_range(-300..300);
        let y0 = rng.gen_range(-300..300);
        let clip = Rect::new(
            x0,
            y0,
            x0 + rng.gen_range(-5..400),
            y0 + rng.gen_range(-5..400),
        );
        let got: Vec<Span> = disk_spans_clipped(c, r, clip).collect();
        let want: Vec<Span> = disk_spans(c, r)
            .filter(|s| s.y >= clip.y0 && s.y < clip.y1)
            .map(|s| Span {
                y: s.y,
                x0: s.x0.max(clip.x0),
                x1: s.x1.min(clip.x1),
            })
            .filter(|s| s.x0 < s.x1)
            .collect();
        assert_eq!(got, want, "r={r} c={c:?} clip={clip:?}");
    }
    // Huge disk through a window: every row fully covered inside.
    let clip = Rect::new(0, 0, 64, 64);
    let spans: Vec<Span> = disk_spans_clipped((32, 32), u32::MAX, clip).collect();
    assert_eq!(spans.len(), 64);
    assert!(spans.iter().all(|s| s.x0 == 0 && s.x1 == 64));
}

proptest! {
    #[test]
    fn prop_eight_way_symmetric_and_closed(r in 1u32..3000) {
        let set: BTreeSet<(i32, i32)> = circle_points((0, 0), r).map(|p| (p.x, p.y)).collect();
        for &(x, y) in &set {
            for q in [(y, x), (-x, y), (x, -y), (-y, -x)] {
                prop_assert!(set.contains(&q));
            }
            // 8-connected closed curve: every pixel has at least two 8-neighbours.
            let mut nb = 0;
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if (dx, dy) != (0, 0) && set.contains(&(x + dx, y + dy)) {
                        nb += 1;
                    }
                }
            }
            prop_assert!(nb >= 2, "pixel {:?} has {} neighbours", (x, y), nb);
        }
    }

    #[test]
    fn prop_clipped_inside_and_subset(
        r in 0u32..5000, cx in -3000i32..3000, cy in -3000i32..3000,
        x0 in -4000i32..4000, y0 in -4000i32..4000, w in 0i32..600, h in 0i32..600,
    ) {
        let clip = Rect::new(x0, y0, x0 + w, y0 + h);
        for p in circle_points_clipped((cx, cy), r, clip) {
            prop_assert!(clip.contains(p));
            prop_assert!(on_circle(r as i64, (p.x - cx) as i64, (p.y - cy) as i64));
        }
    }
}

#[test]
fn internal_iteration_matches_external() {
    let mut rng = Pcg64::seed_from_u64(12);
    for _ in 0..2000 {
        let r = rng.gen_range(0..300u32);
        let c = Point::new(rng.gen_range(-300..300), rng.gen_range(-300..300));
        let clip = Rect::new(-100, -200, 150, 120);
        let mut it = circle_points_clipped(c, r, clip);
        let mut ext = Vec::new();
        for _ in 0..rng.gen_range(0..40) {
            ext.extend(it.next());
        }
        it.for_each(|p| ext.push(p));
        let mut want = Vec::new();
        // A `for` loop drives `next`.
        for p in circle_points_clipped(c, r, clip) {
            want.push(p);
        }
        assert_eq!(ext, want);
    }
}
