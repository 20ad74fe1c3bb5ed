//! The exact-area sweep (`polygon_coverage`, events at edge ends and crossings, pieces
//! accumulated per row) against the independent slab-integration oracle within 1/1024, on
//! the inputs its bookkeeping is most likely to get wrong: small self-intersecting polygons
//! (many crossings and vertex events per row, as in the `poly10_nz_8` bench), contours
//! separated by empty rows, polygons cut by every side of the clip, and the bench's own
//! polygon at two clips (the result must not depend on the clip beyond cropping).

mod fill_oracle;

use fill_oracle::slab_coverage;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_coverage, FillRule, Rect};

const TOL: f64 = 1.0 / 1024.0;

fn check(contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) {
    let got = polygon_coverage(contours, rule, clip).unwrap();
    let want = slab_coverage(contours, rule, clip);
    assert_eq!(got.len(), want.len());
    for (i, (&g, &e)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g as f64 - e).abs() <= TOL,
            "{rule:?} {clip:?} pixel {i}: {g} vs exact {e}: {contours:?}"
        );
    }
}

/// A coordinate in `[lo, lo + size)`: a float, a 1/256 grid point, or a pixel centre or
/// edge (ties for the snapping and for the row and column boundaries).
fn coord(rng: &mut Pcg64, lo: f64, size: f64) -> f64 {
    match rng.gen_range(0..4) {
        0 => lo + (rng.gen_range(0.0..size) * 2.0).floor() * 0.5,
        1 => lo + (rng.gen_range(0.0..size) * 256.0).floor() / 256.0,
        _ => lo + rng.gen_range(0.0..size),
    }
}

fn random_poly(rng: &mut Pcg64, n: usize, x0: f64, y0: f64, size: f64) -> Vec<[f64; 2]> {
    (0..n)
        .map(|_| [coord(rng, x0, size), coord(rng, y0, size)])
        .collect()
}

#[test]
fn small_self_intersecting_polygons_match_the_oracle() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_0008);
    let clip = Rect::new(-1, -1, 11, 11);
    for _ in 0..400 {
        let n = rng.gen_range(3..=14);
        let size = rng.gen_range(1.0..9.0);
        let (x0, y0) = (rng.gen_range(-0.5..1.5), rng.gen_range(-0.5..1.5));
        let c = vec![random_poly(&mut rng, n, x0, y0, size)];
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check(&c, rule, clip);
        }
    }
}

#[test]
fn separated_contours_and_all_clip_sides() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_0009);
    for it in 0..150 {
        // Two or three small polygons, some far apart (empty rows and columns between them),
        // some overlapping; clips that cut them on the left, right, top and bottom.
        let nc = rng.gen_range(2..=3);
        let contours: Vec<Vec<[f64; 2]>> = (0..nc)
            .map(|_| {
                let n = rng.gen_range(3..=8);
                let (x0, y0) = (rng.gen_range(-3.0..12.0), rng.gen_range(-3.0..12.0));
                let size = rng.gen_range(0.5..5.0);
                random_poly(&mut rng, n, x0, y0, size)
            })
            .collect();
        let clip = match it % 4 {
            0 => Rect::new(-4, -4, 18, 18),
            1 => Rect::new(2, 3, 9, 8),
            2 => Rect::new(-1, 5, 14, 6),
            _ => Rect::new(6, -2, 7, 15),
        };
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check(&contours, rule, clip);
        }
    }
}

/// The `poly10_nz_8` bench polygon (seed 7: a 10-gon in 256² and then the 10-gon in 8² of
/// `benches/fill.rs`), over its bounding pixels and over the whole 512² canvas.
#[test]
fn bench_polygon_is_exact_and_clip_independent() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut poly = |n: usize, size: f64| -> Vec<[f64; 2]> {
        let o = (512.0 - size) / 2.0;
        (0..n)
            .map(|_| [o + rng.gen_range(0.0..size), o + rng.gen_range(0.0..size)])
            .collect()
    };
    let _ = poly(10, 256.0);
    let c = vec![poly(10, 8.0)];
    let small = Rect::new(250, 250, 262, 262);
    let full = Rect::new(0, 0, 512, 512);
    for rule in [FillRule::NonZero, FillRule::EvenOdd] {
        check(&c, rule, small);
        let a = polygon_coverage(&c, rule, small).unwrap();
        let b = polygon_coverage(&c, rule, full).unwrap();
        for y in 0..512 {
            for x in 0..512 {
                let v = b[y * 512 + x];
                let inside = (250..262).contains(&x) && (250..262).contains(&y);
                let w = if inside {
                    a[(y - 250) * 12 + (x - 250)]
                } else {
                    0.0
                };
                assert!((v - w).abs() <= 1e-6, "{rule:?} ({x}, {y}): {v} vs {w}");
            }
        }
    }
}

/// Bad vertices give the same error as `polygon_spans` (the first bad vertex in order
/// decides), wherever they sit in the contour and whatever the clip.
#[test]
fn errors_match_polygon_spans() {
    use scanray_raster::polygon_spans;
    let (nan, inf, big) = (f64::NAN, f64::INFINITY, 1e300);
    let cases: Vec<Vec<Vec<[f64; 2]>>> = vec![
        vec![vec![[nan, 0.0], [1.0, 1.0], [big, 0.0]]],
        vec![vec![[big, 0.0], [1.0, 1.0], [0.0, nan]]],
        vec![vec![[0.0, 0.0], [1.0, inf], [2.0, 0.0]]],
        vec![
            vec![[0.0, 0.0], [1.0, 1.0]],
            vec![[nan, 0.0], [1.0, 1.0], [2.0, 0.0]],
        ],
        vec![vec![[0.0, big]], vec![[0.0, 0.0], [1.0, 1.0], [2.0, nan]]],
    ];
    for c in &cases {
        for clip in [Rect::new(0, 0, 4, 4), Rect::new(3, 3, 3, 3)] {
            let a = polygon_coverage(c, FillRule::NonZero, clip).map(|_| ());
            let b = polygon_spans(c, FillRule::NonZero, clip).map(|_| ());
            assert_eq!(
                std::mem::discriminant(&a.unwrap_err()),
                std::mem::discriminant(&b.unwrap_err()),
                "{c:?} {clip:?}"
            );
        }
    }
}
