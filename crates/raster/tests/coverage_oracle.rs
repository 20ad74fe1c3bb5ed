//! `polygon_coverage` against exact per-pixel areas: Sutherland–Hodgman clipping for
//! simple polygons and slab integration under the fill rule for self-intersecting and
//! overlapping ones.

mod fill_oracle;

use fill_oracle::{sh_coverage, slab_coverage};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_coverage, FillRule, RasterError, Rect};

const TOL: f64 = 1.0 / 1024.0;

fn max_err(a: &[f32], b: &[f64]) -> (f64, usize) {
    assert_eq!(a.len(), b.len());
    let mut m = (0.0, 0);
    for (i, (&x, &y)) in a.iter().zip(b).enumerate() {
        let e = (x as f64 - y).abs();
        if e > m.0 {
            m = (e, i);
        }
    }
    m
}

/// A random star-shaped (hence simple) polygon around (cx, cy).
fn star(rng: &mut Pcg64, cx: f64, cy: f64, rmax: f64, n: usize) -> Vec<[f64; 2]> {
    // Jittered evenly spaced angles: every gap is below π, so the polygon is simple.
    let step = std::f64::consts::TAU / n as f64;
    let angles: Vec<f64> = (0..n)
        .map(|i| (i as f64 + rng.gen_range(0.0..0.45)) * step)
        .collect();
    angles
        .iter()
        .map(|&a| {
            let r = rng.gen_range(0.1 * rmax..rmax);
            [cx + r * a.cos(), cy + r * a.sin()]
        })
        .collect()
}

#[test]
fn simple_polygons_match_sutherland_hodgman() {
    let mut rng = Pcg64::seed_from_u64(11);
    let clip = Rect::new(-2, -1, 14, 13);
    for _ in 0..300 {
        let n = rng.gen_range(3..=12);
        let mut c = star(&mut rng, 6.0, 6.0, 8.0, n);
        if rng.gen() {
            c.reverse();
        }
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = polygon_coverage(std::slice::from_ref(&c), rule, clip).unwrap();
            let want = sh_coverage(std::slice::from_ref(&c), clip);
            let (e, i) = max_err(&got, &want);
            assert!(e <= TOL, "{rule:?} err {e} at {i}: {c:?}");
        }
    }
}

#[test]
fn self_intersecting_and_overlapping_match_slab_integration() {
    let mut rng = Pcg64::seed_from_u64(12);
    let clip = Rect::new(-1, -1, 11, 11);
    for _ in 0..150 {
        let nc = rng.gen_range(1..=3);
        let contours: Vec<Vec<[f64; 2]>> = (0..nc)
            .map(|_| {
                let n = rng.gen_range(3..=8);
                (0..n)
                    .map(|_| {
                        let q = |r: &mut Pcg64| {
                            if r.gen_range(0..3) == 0 {
                                r.gen_range(-2..12) as f64 + 0.5 * r.gen_range(0..2) as f64
                            } else {
                                r.gen_range(-2.0..12.0)
                            }
                        };
                        [q(&mut rng), q(&mut rng)]
                    })
                    .collect()
            })
            .collect();
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = polygon_coverage(&contours, rule, clip).unwrap();
            let want = slab_coverage(&contours, rule, clip);
            let (e, i) = max_err(&got, &want);
            assert!(e <= TOL, "{rule:?} err {e} at {i}: {contours:?}");
        }
    }
}

#[test]
fn overlap_winding_two_is_counted_once() {
    // Two identical squares: winding 2 inside. Accumulate-then-clamp would also get this
    // (min(2a,1)) wrong on partially covered pixels; exact area is a.
    let sq = vec![[0.25, 0.25], [4.5, 0.25], [4.5, 3.75], [0.25, 3.75]];
    let clip = Rect::new(0, 0, 6, 5);
    let one = polygon_coverage(std::slice::from_ref(&sq), FillRule::NonZero, clip).unwrap();
    let two = polygon_coverage(&[sq.clone(), sq.clone()], FillRule::NonZero, clip).unwrap();
    assert_eq!(one, two);
    assert!((one[0] - 0.0625).abs() < 1e-6, "{}", one[0]);
    let eo = polygon_coverage(&[sq.clone(), sq], FillRule::EvenOdd, clip).unwrap();
    assert!(eo.iter().all(|&v| v.abs() < 1e-6));
}

#[test]
fn shared_edges_sum_to_one() {
    let mut rng = Pcg64::seed_from_u64(13);
    let clip = Rect::new(0, 0, 12, 12);
    for _ in 0..200 {
        // A square split by a random polyline into two polygons sharing it.
        let k = rng.gen_range(1..5);
        let mut cut: Vec<[f64; 2]> = vec![[rng.gen_range(0.0..12.0), -1.0]];
        for i in 0..k {
            let y = -1.0 + 14.0 * (i + 1) as f64 / (k + 1) as f64;
            cut.push([rng.gen_range(0.0..12.0), y]);
        }
        cut.push([rng.gen_range(0.0..12.0), 13.0]);
        let mut left = vec![[-1.0, -1.0]];
        left.extend(cut.iter().copied());
        left.push([-1.0, 13.0]);
        let mut right = vec![[13.0, -1.0], [13.0, 13.0]];
        right.extend(cut.iter().rev().copied());
        let a = polygon_coverage(&[left], FillRule::NonZero, clip).unwrap();
        let b = polygon_coverage(&[right], FillRule::NonZero, clip).unwrap();
        for (x, y) in a.iter().zip(&b) {
            assert!(((x + y) as f64 - 1.0).abs() <= 1e-5, "{x} + {y}: {cut:?}");
        }
    }
}

#[test]
fn huge_coordinates_and_clip_offsets() {
    let mut rng = Pcg64::seed_from_u64(14);
    for _ in 0..100 {
        let c: Vec<[f64; 2]> = (0..rng.gen_range(3..6))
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
                    _ => r.gen_range(-3.0..9.0),
                };
                [big(&mut rng), big(&mut rng)]
            })
            .collect();
        let clip = Rect::new(-3, -2, 7, 6);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = polygon_coverage(std::slice::from_ref(&c), rule, clip).unwrap();
            let want = slab_coverage(std::slice::from_ref(&c), rule, clip);
            let (e, _) = max_err(&got, &want);
            // f64 crossing positions at 1e9 carry ~1e-7 px error.
            assert!(e <= TOL, "{rule:?} err {e}: {c:?}");
        }
    }
}

#[test]
fn bad_input_and_degenerates() {
    let clip = Rect::new(0, 0, 4, 4);
    assert!(matches!(
        polygon_coverage(
            &[vec![[0.0, f64::NAN], [1.0, 1.0], [2.0, 0.0]]],
            FillRule::NonZero,
            clip
        ),
        Err(RasterError::NonFinite(_))
    ));
    for c in [
        vec![],
        vec![[1.0, 1.0], [2.0, 2.0]],
        vec![[0.0, 0.0], [1.0, 1.0], [3.0, 3.0]],
    ] {
        let v = polygon_coverage(&[c], FillRule::NonZero, clip).unwrap();
        assert_eq!(v.len(), 16);
        assert!(v.iter().all(|&x| x == 0.0));
    }
    assert!(
        polygon_coverage(&[], FillRule::NonZero, Rect::new(0, 0, 0, 0))
            .unwrap()
            .is_empty()
    );
    assert!(polygon_coverage(&[], FillRule::NonZero, Rect::new(0, 0, 1 << 20, 1 << 20)).is_err());
}
