//! Zingl's rational quadratic Bézier ([`quad_bezier_points`]) against independent oracles:
//! the true curve as an f64 polyline (every pixel centre within the stated distance), the
//! walk's structure (ends, each pixel once, 8-connected), reversal symmetry where the walk is
//! the same from both ends, the straight cases against the midpoint line, and the exact
//! pictures of scikit-image's draw tests (test_draw.py, 0.25.2), whose Bézier code follows
//! the same paper. Exhaustive over a small box, then seeded random.

mod curve_oracle;

use curve_oracle::{adjacent, bezier, distance, picture, polyline, Near};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    line_points, quad_bezier_points, Point, RasterError, BEZIER_DISTANCE_BOUND,
    BEZIER_FLAT_DISTANCE_BOUND, MAX_CURVE_COORD,
};
use std::collections::{BTreeSet, HashSet};

/// (x, y) = (column, row) of skimage's (row, column) arguments.
fn rc(r: i32, c: i32) -> Point {
    Point::new(c, r)
}

fn set(pts: &[Point]) -> BTreeSet<Point> {
    pts.iter().copied().collect()
}

/// Every structural invariant and the distance bound; returns the largest distance.
fn check(p: [Point; 3], w: f64) -> f64 {
    let pts = quad_bezier_points(p[0], p[1], p[2], w).unwrap();
    let ctx = format!("{p:?} w={w}");
    assert_eq!(pts.first(), Some(&p[0]), "{ctx}: starts at P0");
    // P2 is last unless the curve passed over it before (each pixel is listed once).
    let first_p2 = pts.iter().position(|q| *q == p[2]);
    assert!(first_p2.is_some(), "{ctx}: P2 drawn");
    if first_p2 != Some(pts.len() - 1) {
        assert!(
            p[0] == p[2] || crosses_p2_early(p, w),
            "{ctx}: P2 listed before the end"
        );
    }
    let mut seen = HashSet::new();
    for (i, q) in pts.iter().enumerate() {
        assert!(seen.insert(*q), "{ctx}: pixel {q:?} twice");
        if i > 0 {
            assert!(
                pts[..i].iter().any(|e| adjacent(*e, *q)),
                "{ctx}: {q:?} is not an 8-neighbour of an earlier pixel"
            );
        }
    }
    let f = bezier(p, w);
    let near = Near::new(polyline(&f, 0.0, 1.0));
    let bound = if w >= 0.5 {
        BEZIER_DISTANCE_BOUND
    } else {
        BEZIER_FLAT_DISTANCE_BOUND
    };
    let mut worst = 0.0f64;
    for q in &pts {
        let d = near.distance(*q);
        assert!(d <= bound, "{ctx}: pixel {q:?} is {d} px from the curve");
        worst = worst.max(d);
    }
    worst
}

/// True when the true curve comes within ½ px of P2 well before its end (t <= 0.9), so
/// that the walk may pass over P2's pixel before finishing there.
fn crosses_p2_early(p: [Point; 3], w: f64) -> bool {
    let f = bezier(p, w);
    (0..=900).any(|k| {
        let q = f(k as f64 / 1000.0);
        (q[0] - p[2].x as f64).abs() <= 1.0 && (q[1] - p[2].y as f64).abs() <= 1.0
    })
}

const WEIGHTS: [f64; 6] = [0.05, 0.45, 0.5, 1.0, 1.5, 10.0];

#[test]
fn exhaustive_small_box() {
    let mut worst = 0.0f64;
    let r = 0..=3;
    let pts: Vec<Point> = r
        .clone()
        .flat_map(|y| r.clone().map(move |x| Point::new(x, y)))
        .collect();
    for &a in &pts {
        for &b in &pts {
            for &c in &pts {
                for w in WEIGHTS {
                    worst = worst.max(check([a, b, c], w));
                }
            }
        }
    }
    assert!(worst > 0.4, "the oracle measures something ({worst})");
}

#[test]
fn seeded_random_curves() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_b321);
    for i in 0..2500 {
        let span = if i % 3 == 0 { 8 } else { 120 };
        let mut q = || Point::new(rng.gen_range(-span..=span), rng.gen_range(-span..=span));
        let p = [q(), q(), q()];
        let w = match i % 4 {
            0 => 1.0,
            1 => rng.gen_range(0.0..0.5),
            2 => rng.gen_range(0.5..2.0),
            _ => rng.gen_range(2.0..20.0),
        };
        check(p, w);
    }
}

#[test]
fn reversed_control_points_give_the_same_monotone_curve() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut tested = 0;
    while tested < 2000 {
        let mut q = || Point::new(rng.gen_range(-60..=60), rng.gen_range(-60..=60));
        let (a, b, c) = (q(), q(), q());
        // Monotone (P1 between P0 and P2 in x and y) with legs of different lengths.
        let mono = (a.x - b.x) * (c.x - b.x) <= 0 && (a.y - b.y) * (c.y - b.y) <= 0;
        let l0 = (a.x - b.x).pow(2) + (a.y - b.y).pow(2);
        let l2 = (c.x - b.x).pow(2) + (c.y - b.y).pow(2);
        if !mono || l0 == l2 {
            continue;
        }
        let w = rng.gen_range(0.1..4.0);
        let fwd = quad_bezier_points(a, b, c, w).unwrap();
        let mut back = quad_bezier_points(c, b, a, w).unwrap();
        back.reverse();
        assert_eq!(fwd, back, "{a:?} {b:?} {c:?} w={w}");
        tested += 1;
    }
}

#[test]
fn straight_curves_are_midpoint_lines() {
    let mut rng = Pcg64::seed_from_u64(11);
    for _ in 0..500 {
        let mut q = || Point::new(rng.gen_range(-90..=90), rng.gen_range(-90..=90));
        let (a, b, c) = (q(), q(), q());
        let line: Vec<Point> = line_points(a, c).collect();
        assert_eq!(quad_bezier_points(a, b, c, 0.0).unwrap(), line);
        // Collinear control points with P1 between the ends: the same straight segment.
        let mid = Point::new((a.x + c.x) / 2, (a.y + c.y) / 2);
        if (mid.x - a.x) * (c.y - a.y) == (mid.y - a.y) * (c.x - a.x) {
            assert_eq!(
                set(&quad_bezier_points(a, mid, c, 1.0).unwrap()),
                set(&line)
            );
        }
    }
    // skimage's test_bezier_segment_straight / test_bezier_curve_straight.
    let (a, b, c) = (rc(50, 50), rc(150, 50), rc(150, 150));
    let line: Vec<Point> = line_points(a, c).collect();
    assert_eq!(quad_bezier_points(a, b, c, 0.0).unwrap(), line);
}

#[test]
fn skimage_segment_curved() {
    let want = picture(&[
        ".........................",
        ".........................",
        "..#......................",
        "..#......................",
        "..#......................",
        "..#......................",
        "..#......................",
        "..#......................",
        "...#.....................",
        "...#.....................",
        "...#.....................",
        "....#....................",
        "....#....................",
        ".....#...................",
        ".....#...................",
        "......#..................",
        ".......#.................",
        "........##...............",
        "..........##.............",
        "............###..........",
        "...............######....",
    ]);
    let got = quad_bezier_points(rc(20, 20), rc(20, 2), rc(2, 2), 1.0).unwrap();
    assert_eq!(set(&got), want);
}

#[test]
fn skimage_curved_weight_eq_1() {
    let want = picture(&[
        "........", ".#......", "..#.....", "...#....", "....#...", "....#...", ".....#..",
        ".....#..", "......#.", "......#.", "......#.", "......#.", "......#.", "......#.",
        "......#.", ".....#..", ".....#..", "....#...", "....#...", "...#....", "..#.....",
        ".#......",
    ]);
    let got = quad_bezier_points(rc(1, 1), rc(11, 11), rc(21, 1), 1.0).unwrap();
    assert_eq!(set(&got), want);
}

#[test]
fn skimage_curved_weight_neq_1() {
    let want = picture(&[
        "..........",
        ".#........",
        "..#.......",
        "...#......",
        "....#.....",
        ".....#....",
        "......#...",
        "......#...",
        ".......#..",
        "........#.",
        "........#.",
        "........#.",
        "........#.",
        "........#.",
        ".......#..",
        "......#...",
        "......#...",
        ".....#....",
        "....#.....",
        "...#......",
        "..#.......",
        ".#........",
    ]);
    let got = quad_bezier_points(rc(1, 1), rc(11, 11), rc(21, 1), 2.0).unwrap();
    assert_eq!(set(&got), want);
}

#[test]
fn bad_input_is_an_error() {
    let o = Point::new(0, 0);
    assert!(matches!(
        quad_bezier_points(o, o, o, f64::NAN),
        Err(RasterError::NonFinite(_))
    ));
    assert!(matches!(
        quad_bezier_points(o, o, o, -1.0),
        Err(RasterError::OutOfRange(_))
    ));
    assert!(matches!(
        quad_bezier_points(o, o, o, 1e7),
        Err(RasterError::OutOfRange(_))
    ));
    let far = Point::new(MAX_CURVE_COORD + 1, 0);
    assert!(matches!(
        quad_bezier_points(o, far, o, 1.0),
        Err(RasterError::OutOfRange(_))
    ));
    // Extreme but valid input finishes.
    let big = Point::new(MAX_CURVE_COORD, -MAX_CURVE_COORD);
    let pts = quad_bezier_points(Point::new(-MAX_CURVE_COORD, 0), big, o, 1e6).unwrap();
    assert_eq!(pts.last(), Some(&o));
}

#[test]
fn the_bucketed_distance_is_the_brute_force_one() {
    let mut rng = Pcg64::seed_from_u64(5);
    let p = [Point::new(-30, 4), Point::new(50, 70), Point::new(20, -40)];
    let poly = polyline(&bezier(p, 1.7), 0.0, 1.0);
    let near = Near::new(poly.clone());
    for _ in 0..2000 {
        let q = Point::new(rng.gen_range(-40..60), rng.gen_range(-50..80));
        let brute = distance(&poly, q);
        let fast = near.distance(q);
        if brute <= curve_oracle::NEAR {
            assert!((brute - fast).abs() < 1e-12, "{q:?}: {brute} vs {fast}");
        } else {
            assert!(fast > curve_oracle::NEAR, "{q:?}");
        }
    }
}

/// A straight piece after a cut is walked as Zingl walks a line: the symmetric midpoint line
/// broke this piece's tie towards a pixel the previous piece had drawn, and dropping that
/// repeat left the curve with a gap between (33, 34) and (34, 32).
#[test]
fn a_straight_piece_after_a_cut_leaves_no_gap() {
    let pts = quad_bezier_points(
        Point::new(32, 18),
        Point::new(31, 39),
        Point::new(34, 32),
        1.0,
    )
    .unwrap();
    for w in pts.windows(2) {
        assert!(
            (w[0].x - w[1].x).abs() <= 1 && (w[0].y - w[1].y).abs() <= 1,
            "{pts:?}"
        );
    }
    assert_eq!(pts.last(), Some(&Point::new(34, 32)));
}
