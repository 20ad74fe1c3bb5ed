//! Midpoint lines against an independent oracle: the exact rounding of the ideal line with the
//! tie rule, computed per column (or row) in `i128` rational arithmetic.

use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{line_points, line_points_clipped, Point, Rect};
use std::collections::BTreeSet;

/// `⌈n / d⌉` for `d > 0`.
fn ceil_div(n: i128, d: i128) -> i128 {
    assert!(d > 0);
    let q = n / d;
    if n % d != 0 && n > 0 {
        q + 1
    } else {
        q
    }
}

/// The oracle's minor coordinate at major coordinate `m`: the ideal line
/// `n(m) = n0 + (m − m0)·dn/dm` rounded to nearest with ties to the smaller value,
/// i.e. `⌈n(m) − ½⌉`, exactly.
fn oracle_minor(m0: i64, n0: i64, dm: i64, dn: i64, m: i64) -> i64 {
    if dm == 0 {
        return n0;
    }
    // n(m) = (n0·dm + (m − m0)·dn) / dm; make the denominator positive.
    let (mut num, mut den) = (
        n0 as i128 * dm as i128 + (m - m0) as i128 * dn as i128,
        dm as i128,
    );
    if den < 0 {
        num = -num;
        den = -den;
    }
    // ⌈num/den − ½⌉ = ⌈(2·num − den) / (2·den)⌉
    ceil_div(2 * num - den, 2 * den) as i64
}

/// Is the line x-major, and the oracle point at major coordinate `m`.
fn oracle_point(p0: Point, p1: Point, m: i64) -> Point {
    let (dx, dy) = (p1.x as i64 - p0.x as i64, p1.y as i64 - p0.y as i64);
    if dx.abs() >= dy.abs() {
        Point::new(
            m as i32,
            oracle_minor(p0.x as i64, p0.y as i64, dx, dy, m) as i32,
        )
    } else {
        Point::new(
            oracle_minor(p0.y as i64, p0.x as i64, dy, dx, m) as i32,
            m as i32,
        )
    }
}

/// The whole oracle line, in order from p0 to p1.
fn oracle_line(p0: Point, p1: Point) -> Vec<Point> {
    let (dx, dy) = (p1.x as i64 - p0.x as i64, p1.y as i64 - p0.y as i64);
    let (m0, m1) = if dx.abs() >= dy.abs() {
        (p0.x as i64, p1.x as i64)
    } else {
        (p0.y as i64, p1.y as i64)
    };
    let step = if m1 >= m0 { 1 } else { -1 };
    let mut out = Vec::new();
    let mut m = m0;
    loop {
        out.push(oracle_point(p0, p1, m));
        if m == m1 {
            break;
        }
        m += step;
    }
    out
}

fn is_8_connected(pts: &[Point]) -> bool {
    pts.windows(2)
        .all(|w| (w[0].x - w[1].x).abs() <= 1 && (w[0].y - w[1].y).abs() <= 1 && w[0] != w[1])
}

#[test]
fn every_pair_in_a_16x16_box_matches_the_oracle_exactly() {
    let mut n = 0;
    for a in 0..256 {
        for b in 0..256 {
            let p0 = Point::new(a % 16, a / 16);
            let p1 = Point::new(b % 16, b / 16);
            let got: Vec<Point> = line_points(p0, p1).collect();
            assert_eq!(got, oracle_line(p0, p1), "{p0:?} -> {p1:?}");
            // Order: starts at p0, ends at p1.
            assert_eq!(got.first(), Some(&p0));
            assert_eq!(got.last(), Some(&p1));
            // Symmetry: same set backwards.
            let mut back: Vec<Point> = line_points(p1, p0).collect();
            back.reverse();
            assert_eq!(got, back, "symmetry {p0:?} {p1:?}");
            let dx = (p1.x - p0.x).abs();
            let dy = (p1.y - p0.y).abs();
            assert_eq!(got.len() as i32, dx.max(dy) + 1);
            assert!(is_8_connected(&got));
            n += 1;
        }
    }
    assert_eq!(n, 65536);
}

#[test]
fn tie_rule_examples() {
    // x-major, ideal y = ½ at x = 1: ties go to the smaller y, in both walking directions.
    let down: Vec<Point> = line_points((0, 0), (2, 1)).collect();
    assert_eq!(down, [(0, 0), (1, 0), (2, 1)].map(Point::from));
    let up: Vec<Point> = line_points((2, 1), (0, 0)).collect();
    assert_eq!(up, [(2, 1), (1, 0), (0, 0)].map(Point::from));
    // Rising line (y decreasing as x grows): tie at x = 1 between y = 0 and y = 1 → 0.
    let rise: Vec<Point> = line_points((0, 1), (2, 0)).collect();
    assert_eq!(rise, [(0, 1), (1, 0), (2, 0)].map(Point::from));
    // y-major: ties to the smaller x.
    let ym: Vec<Point> = line_points((0, 0), (1, 2)).collect();
    assert_eq!(ym, [(0, 0), (0, 1), (1, 2)].map(Point::from));
    let ym2: Vec<Point> = line_points((1, 0), (0, 2)).collect();
    assert_eq!(ym2, [(1, 0), (0, 1), (0, 2)].map(Point::from));
    // Equal endpoints.
    assert_eq!(
        line_points((7, -3), (7, -3)).collect::<Vec<_>>(),
        [Point::new(7, -3)]
    );
}

fn random_i32(rng: &mut Pcg64) -> i32 {
    rng.gen()
}

#[test]
fn seeded_random_endpoints_across_the_i32_range() {
    let mut rng = Pcg64::seed_from_u64(0x5ca9_1a1e);
    for case in 0..3000 {
        let p0 = Point::new(random_i32(&mut rng), random_i32(&mut rng));
        // Mix: far endpoints anywhere, and short lines anywhere (including near the edges).
        let p1 = if case % 2 == 0 {
            Point::new(random_i32(&mut rng), random_i32(&mut rng))
        } else {
            let dx = rng.gen_range(-300..=300);
            let dy = rng.gen_range(-300..=300);
            Point::new(p0.x.saturating_add(dx), p0.y.saturating_add(dy))
        };
        let dx = (p1.x as i64 - p0.x as i64).abs();
        let dy = (p1.y as i64 - p0.y as i64).abs();
        let count = dx.max(dy) as u64 + 1;
        let it = line_points(p0, p1);
        assert_eq!(it.remaining(), count);
        // Exact first and last stretches (the whole line when short).
        let k = 700usize;
        let head: Vec<Point> = line_points(p0, p1).take(k).collect();
        let oracle_major = |j: i64, from: Point, to: Point| -> Point {
            let (dx, dy) = (to.x as i64 - from.x as i64, to.y as i64 - from.y as i64);
            let (m0, dm) = if dx.abs() >= dy.abs() {
                (from.x as i64, dx)
            } else {
                (from.y as i64, dy)
            };
            oracle_point(p0, p1, m0 + dm.signum() * j)
        };
        for (j, p) in head.iter().enumerate() {
            assert_eq!(*p, oracle_major(j as i64, p0, p1), "{p0:?} {p1:?} step {j}");
        }
        let tail: Vec<Point> = line_points(p1, p0).take(k).collect();
        for (j, p) in tail.iter().enumerate() {
            assert_eq!(
                *p,
                oracle_major(j as i64, p1, p0),
                "reverse {p0:?} {p1:?} step {j}"
            );
        }
        assert_eq!(head[0], p0);
        assert_eq!(tail[0], p1);
        if count <= k as u64 {
            let mut rev = tail.clone();
            rev.reverse();
            assert_eq!(head, rev);
            assert_eq!(head.len() as u64, count);
        }
    }
}

#[test]
fn extreme_endpoints() {
    let (lo, hi) = (i32::MIN, i32::MAX);
    for (p0, p1) in [
        ((lo, lo), (hi, hi)),
        ((lo, hi), (hi, lo)),
        ((hi, hi), (lo, lo)),
        ((lo, 0), (hi, 1)),
        ((0, lo), (1, hi)),
    ] {
        let (p0, p1) = (Point::from(p0), Point::from(p1));
        let it = line_points(p0, p1);
        assert_eq!(it.remaining(), 1u64 << 32);
        let clip = Rect::new(-5, -5, 5, 5);
        let got: Vec<Point> = line_points_clipped(p0, p1, clip).collect();
        for p in &got {
            assert!(clip.contains(*p));
        }
        // Ends: the walk started from p1 reaches p1 exactly.
        assert_eq!(line_points(p1, p0).next(), Some(p1));
    }
}

/// The oracle for a clipped line: walk the clip's major-axis range only.
fn oracle_clipped(p0: Point, p1: Point, clip: Rect) -> Vec<Point> {
    if clip.is_empty() {
        return vec![];
    }
    let (dx, dy) = (p1.x as i64 - p0.x as i64, p1.y as i64 - p0.y as i64);
    let x_major = dx.abs() >= dy.abs();
    let (m0, m1, lo, hi) = if x_major {
        (p0.x as i64, p1.x as i64, clip.x0 as i64, clip.x1 as i64 - 1)
    } else {
        (p0.y as i64, p1.y as i64, clip.y0 as i64, clip.y1 as i64 - 1)
    };
    let (smin, smax) = (m0.min(m1), m0.max(m1));
    let (a, b) = (lo.max(smin), hi.min(smax));
    let mut ms: Vec<i64> = if a <= b { (a..=b).collect() } else { vec![] };
    if m1 < m0 {
        ms.reverse();
    }
    ms.into_iter()
        .map(|m| oracle_point(p0, p1, m))
        .filter(|p| clip.contains(*p))
        .collect()
}

#[test]
fn clipped_small_coordinates_equal_the_filtered_line() {
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..20000 {
        let p0 = Point::new(rng.gen_range(-60..60), rng.gen_range(-60..60));
        let p1 = Point::new(rng.gen_range(-60..60), rng.gen_range(-60..60));
        let x0 = rng.gen_range(-70..70);
        let y0 = rng.gen_range(-70..70);
        let clip = Rect::new(
            x0,
            y0,
            x0 + rng.gen_range(-3..80),
            y0 + rng.gen_range(-3..80),
        );
        let got: Vec<Point> = line_points_clipped(p0, p1, clip).collect();
        let want: Vec<Point> = line_points(p0, p1).filter(|p| clip.contains(*p)).collect();
        assert_eq!(got, want, "{p0:?} {p1:?} {clip:?}");
    }
}

#[test]
fn clipped_huge_coordinates_match_the_closed_form() {
    let mut rng = Pcg64::seed_from_u64(1_000_000_007);
    let big = 1_000_000_000;
    let mut visible = 0usize;
    for case in 0..4000 {
        let p0 = Point::new(rng.gen_range(-big..=big), rng.gen_range(-big..=big));
        let p1 = Point::new(rng.gen_range(-big..=big), rng.gen_range(-big..=big));
        let (w, h) = (rng.gen_range(0..200), rng.gen_range(0..200));
        // Half the rects sit on the line (so that something is visible), half anywhere.
        let (cx, cy) = if case % 2 == 0 {
            let t: f64 = rng.gen();
            (
                (p0.x as f64 + t * (p1.x as f64 - p0.x as f64)) as i32,
                (p0.y as f64 + t * (p1.y as f64 - p0.y as f64)) as i32,
            )
        } else {
            (rng.gen_range(-big..=big), rng.gen_range(-big..=big))
        };
        let clip = Rect::new(cx - w / 2, cy - h / 2, cx - w / 2 + w, cy - h / 2 + h);
        let got: Vec<Point> = line_points_clipped(p0, p1, clip).collect();
        let want = oracle_clipped(p0, p1, clip);
        assert_eq!(got, want, "{p0:?} {p1:?} {clip:?}");
        visible += got.len();
    }
    assert!(
        visible > 50_000,
        "the test must exercise visible clipped pieces ({visible})"
    );
}

#[test]
fn clipped_cost_is_proportional_to_visible_points() {
    // Not a timing test: the iterator announces how many points it will walk.
    let clip = Rect::new(0, 0, 1024, 1024);
    let it = line_points_clipped(
        (-1_000_000_000, -999_999_000),
        (1_000_000_000, 1_000_001_000),
        clip,
    );
    assert!(it.remaining() <= 1024);
    let pts: Vec<Point> = it.collect();
    assert!(!pts.is_empty());
    assert_eq!(
        pts,
        oracle_clipped(
            Point::new(-1_000_000_000, -999_999_000),
            Point::new(1_000_000_000, 1_000_001_000),
            clip
        )
    );
}

#[test]
fn empty_and_degenerate_clips() {
    let p0 = Point::new(-10, -10);
    let p1 = Point::new(10, 10);
    assert_eq!(
        line_points_clipped(p0, p1, Rect::new(0, 0, 0, 10)).count(),
        0
    );
    assert_eq!(
        line_points_clipped(p0, p1, Rect::new(5, 5, 3, 3)).count(),
        0
    );
    assert_eq!(
        line_points_clipped(p0, p1, Rect::new(i32::MIN, i32::MIN, i32::MIN, i32::MAX)).count(),
        0
    );
    let full = Rect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX);
    assert_eq!(line_points_clipped(p0, p1, full).count(), 21);
    let one = Rect::new(3, 3, 4, 4);
    assert_eq!(
        line_points_clipped(p0, p1, one).collect::<Vec<_>>(),
        [Point::new(3, 3)]
    );
}

proptest! {
    #[test]
    fn prop_symmetric_connected_and_counted(
        x0 in -5000i32..5000, y0 in -5000i32..5000, x1 in -5000i32..5000, y1 in -5000i32..5000,
    ) {
        let fwd: Vec<Point> = line_points((x0, y0), (x1, y1)).collect();
        let back: BTreeSet<Point> = line_points((x1, y1), (x0, y0)).collect();
        let set: BTreeSet<Point> = fwd.iter().copied().collect();
        prop_assert_eq!(&set, &back);
        prop_assert_eq!(set.len(), fwd.len());
        prop_assert!(is_8_connected(&fwd));
        let n = (x1 - x0).abs().max((y1 - y0).abs()) as usize + 1;
        prop_assert_eq!(fwd.len(), n);
        prop_assert_eq!(fwd[0], Point::new(x0, y0));
        prop_assert_eq!(*fwd.last().unwrap(), Point::new(x1, y1));
    }

    #[test]
    fn prop_clipped_is_the_filtered_line(
        x0 in -3000i32..3000, y0 in -3000i32..3000, x1 in -3000i32..3000, y1 in -3000i32..3000,
        cx0 in -3000i32..3000, cy0 in -3000i32..3000, w in 0i32..3000, h in 0i32..3000,
    ) {
        let clip = Rect::new(cx0, cy0, cx0 + w, cy0 + h);
        let got: Vec<Point> = line_points_clipped((x0, y0), (x1, y1), clip).collect();
        let want: Vec<Point> = line_points((x0, y0), (x1, y1)).filter(|p| clip.contains(*p)).collect();
        prop_assert_eq!(got, want);
    }
}

#[test]
fn internal_iteration_matches_external() {
    // `fold`/`for_each` run their own loop (used by Canvas::draw_line); it must agree with
    // `next`.
    let mut rng = Pcg64::seed_from_u64(11);
    for _ in 0..5000 {
        let p0 = Point::new(rng.gen_range(-500..500), rng.gen_range(-500..500));
        let p1 = Point::new(rng.gen_range(-500..500), rng.gen_range(-500..500));
        let clip = Rect::new(-200, -300, 250, 100);
        let mut it = line_points_clipped(p0, p1, clip);
        let mut ext = Vec::new();
        // Take a few by `next`, then the rest by `for_each`.
        for _ in 0..3 {
            ext.extend(it.next());
        }
        it.for_each(|p| ext.push(p));
        let mut want = Vec::new();
        // A `for` loop drives `next`.
        for p in line_points_clipped(p0, p1, clip) {
            want.push(p);
        }
        assert_eq!(ext, want);
    }
}
