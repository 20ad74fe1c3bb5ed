//! `polygon_spans` against the exact rational point-in-polygon oracle on snapped vertices.

mod fill_oracle;

use fill_oracle::assert_spans_match_oracle;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_spans, FillRule, RasterError, Rect};

const RULES: [FillRule; 2] = [FillRule::EvenOdd, FillRule::NonZero];

/// A coordinate with deliberate ties: pixel centres, pixel edges, 1/256 grid points and
/// values that round half-way on the 1/256 grid.
fn tie_coord(rng: &mut Pcg64, lo: i32, hi: i32) -> f64 {
    let base = rng.gen_range(lo..hi) as f64;
    match rng.gen_range(0..6) {
        0 => base,
        1 => base + 0.5,
        2 => base + rng.gen_range(0..256) as f64 / 256.0,
        3 => base + (rng.gen_range(0..256) as f64 + 0.5) / 256.0,
        4 => -(base + (rng.gen_range(0..256) as f64 + 0.5) / 256.0),
        _ => base + rng.gen::<f64>(),
    }
}

fn check(contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) {
    let spans = polygon_spans(contours, rule, clip).unwrap();
    assert_spans_match_oracle(&spans, contours, rule, clip);
}

#[test]
fn random_polygons_with_ties_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(3);
    let clip = Rect::new(-3, -2, 17, 15);
    for _ in 0..400 {
        let nc = rng.gen_range(1..=3);
        let contours: Vec<Vec<[f64; 2]>> = (0..nc)
            .map(|_| {
                let n = rng.gen_range(3..=9);
                (0..n)
                    .map(|_| [tie_coord(&mut rng, -5, 18), tie_coord(&mut rng, -4, 16)])
                    .collect()
            })
            .collect();
        for rule in RULES {
            check(&contours, rule, clip);
        }
    }
}

#[test]
fn vertices_on_centres_and_edges_through_centres() {
    let mut rng = Pcg64::seed_from_u64(4);
    let clip = Rect::new(0, 0, 12, 12);
    for _ in 0..300 {
        let n = rng.gen_range(3..=7);
        // Integer vertices: every vertex a pixel centre, many edges through centres,
        // many horizontal and vertical edges.
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.gen_range(-1..13) as f64, rng.gen_range(-1..13) as f64])
            .collect();
        for rule in RULES {
            check(std::slice::from_ref(&c), rule, clip);
        }
    }
}

#[test]
fn clip_offsets_and_small_clips() {
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..200 {
        let c: Vec<[f64; 2]> = (0..6)
            .map(|_| [tie_coord(&mut rng, -20, 20), tie_coord(&mut rng, -20, 20)])
            .collect();
        let x0 = rng.gen_range(-22..20);
        let y0 = rng.gen_range(-22..20);
        let clip = Rect::new(x0, y0, x0 + rng.gen_range(0..8), y0 + rng.gen_range(0..8));
        for rule in RULES {
            check(std::slice::from_ref(&c), rule, clip);
        }
    }
}

#[test]
fn huge_coordinates_match_oracle_on_small_clip() {
    let mut rng = Pcg64::seed_from_u64(6);
    for _ in 0..300 {
        let n = rng.gen_range(3..=6);
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                let big = |r: &mut Pcg64| match r.gen_range(0..3) {
                    0 => r.gen_range(-1e9..1e9),
                    1 => {
                        if r.gen() {
                            1e9
                        } else {
                            -1e9
                        }
                    }
                    _ => r.gen_range(-10.0..20.0),
                };
                [big(&mut rng), big(&mut rng)]
            })
            .collect();
        for rule in RULES {
            check(std::slice::from_ref(&c), rule, Rect::new(-4, -4, 12, 12));
        }
    }
    // A huge triangle covers the whole clip, cheaply.
    let tri = vec![vec![[-1e9, -1e9], [1e9, -1e9], [0.0, 1e9]]];
    let clip = Rect::new(0, 0, 64, 64);
    let spans = polygon_spans(&tri, FillRule::NonZero, clip).unwrap();
    assert_eq!(spans.len(), 64);
    assert!(spans.iter().all(|s| s.x0 == 0 && s.x1 == 64));
}

#[test]
fn bad_and_degenerate_input() {
    let clip = Rect::new(0, 0, 10, 10);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let c = vec![vec![[0.0, 0.0], [5.0, bad], [5.0, 5.0]]];
        assert!(matches!(
            polygon_spans(&c, FillRule::NonZero, clip),
            Err(RasterError::NonFinite(_))
        ));
    }
    assert!(matches!(
        polygon_spans(
            &[vec![[0.0, 0.0], [1e300, 0.0], [5.0, 5.0]]],
            FillRule::NonZero,
            clip
        ),
        Err(RasterError::OutOfRange(_))
    ));
    let none: Vec<Vec<[f64; 2]>> = vec![];
    assert!(polygon_spans(&none, FillRule::NonZero, clip)
        .unwrap()
        .is_empty());
    for c in [
        vec![],
        vec![[1.0, 1.0]],
        vec![[1.0, 1.0], [8.0, 8.0]],
        vec![[1.0, 1.0], [4.0, 4.0], [8.0, 8.0]],
        vec![[1.0, 3.0], [4.0, 3.0], [8.0, 3.0], [2.0, 3.0]],
        vec![[1.0, 1.0], [8.0, 8.0], [1.0, 1.0], [8.0, 8.0]],
    ] {
        for rule in RULES {
            assert!(
                polygon_spans(std::slice::from_ref(&c), rule, clip)
                    .unwrap()
                    .is_empty(),
                "{c:?}"
            );
        }
    }
    // Empty and inverted clips.
    let sq = vec![vec![[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 5.0]]];
    assert!(polygon_spans(&sq, FillRule::NonZero, Rect::new(3, 3, 3, 9))
        .unwrap()
        .is_empty());
    assert!(polygon_spans(&sq, FillRule::NonZero, Rect::new(9, 9, 0, 0))
        .unwrap()
        .is_empty());
    // The extreme clip does not overflow.
    let full = Rect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX);
    let spans = polygon_spans(&sq, FillRule::NonZero, full).unwrap();
    assert_eq!(spans.len(), 5);
}

#[test]
fn holes_and_windings() {
    // Outer square 0..10 and an inner square 3..7, same direction: NonZero fills the
    // inner part (winding 2), EvenOdd leaves a hole; reversed inner: both leave a hole.
    let outer = vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]];
    let inner = vec![[3.0, 3.0], [7.0, 3.0], [7.0, 7.0], [3.0, 7.0]];
    let inner_rev: Vec<[f64; 2]> = inner.iter().rev().copied().collect();
    let clip = Rect::new(0, 0, 10, 10);
    let count = |c: &[Vec<[f64; 2]>], r| -> i32 {
        polygon_spans(c, r, clip)
            .unwrap()
            .iter()
            .map(|s| s.x1 - s.x0)
            .sum()
    };
    assert_eq!(
        count(&[outer.clone(), inner.clone()], FillRule::NonZero),
        100
    );
    assert_eq!(
        count(&[outer.clone(), inner.clone()], FillRule::EvenOdd),
        84
    );
    assert_eq!(
        count(&[outer.clone(), inner_rev.clone()], FillRule::NonZero),
        84
    );
    assert_eq!(count(&[outer, inner_rev], FillRule::EvenOdd), 84);
}
