//! The row path of the exact-area coverage (certified rows, local band sweeps on the
//! uncertain runs), forced on small inputs and chosen on large ones: exact within 1/1024 of
//! the independent slab integration under both rules, equal to the band sweep within
//! float rounding, the run form bit-identical to the dense rows, and deterministic.

mod fill_oracle;

use fill_oracle::slab_coverage;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{CoverageRasterizer, CoverageRun, FillRule, Rect};

const TOL: f64 = 1.0 / 1024.0;

/// The coverage through a rasterizer fixed to one path (`Some(true)` rows, `Some(false)`
/// bands, `None` chosen), by the run form; checks that the dense form gives the same bits.
fn coverage(path: Option<bool>, c: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) -> Vec<f32> {
    let mut r = CoverageRasterizer::new();
    r.force_path(path);
    let mut runs = Vec::new();
    r.coverage_into(c, rule, clip, &mut runs).unwrap();
    let w = clip.width() as usize;
    let mut dense = vec![0.0f32; runs.len()];
    r.for_each_row(c, rule, clip, |y, x, cov| {
        let o = (y - clip.y0) as usize * w + (x - clip.x0) as usize;
        dense[o..o + cov.len()].copy_from_slice(cov);
    })
    .unwrap();
    assert_eq!(runs, dense, "runs and rows differ: {c:?}");
    runs
}

fn assert_oracle(got: &[f32], c: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect, what: &str) {
    let want = slab_coverage(c, rule, clip);
    for (i, (&g, &w)) in got.iter().zip(&want).enumerate() {
        assert!(
            (g as f64 - w).abs() <= TOL,
            "{what} {rule:?} pixel {i}: {g} vs {w}: {c:?}"
        );
    }
}

/// Every quadrilateral (simple, bow-tie or degenerate) on a 3×3 lattice with points on
/// pixel corners, centres and off-grid, under both rules, against slab integration.
#[test]
fn exhaustive_lattice_quads_match_slab_integration() {
    let clip = Rect::new(-1, -1, 4, 4);
    let mut n = 0;
    for poly in fill_oracle::lattice_quads(&[-0.5, 1.0, 2.75]) {
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = coverage(Some(true), &poly, rule, clip);
            assert_oracle(&got, &poly, rule, clip, "lattice quad");
            n += 1;
        }
    }
    assert_eq!(n, 2 * 9usize.pow(4));
}

/// Two overlapping triangles from a small lattice, in every orientation pair: windings 2
/// and 0 meet inside pixels, so the certificate and the local sweeps both matter.
#[test]
fn exhaustive_triangle_pairs_match_slab_integration() {
    let mut rng = Pcg64::seed_from_u64(160);
    let clip = Rect::new(0, 0, 4, 4);
    let lattice = |r: &mut Pcg64| {
        [
            r.gen_range(0..9) as f64 * 0.5,
            r.gen_range(0..9) as f64 * 0.5,
        ]
    };
    for _ in 0..600 {
        let t1: Vec<[f64; 2]> = (0..3).map(|_| lattice(&mut rng)).collect();
        let t2: Vec<[f64; 2]> = (0..3).map(|_| lattice(&mut rng)).collect();
        for flip in [false, true] {
            let mut t2 = t2.clone();
            if flip {
                t2.reverse();
            }
            let poly = vec![t1.clone(), t2];
            for rule in [FillRule::NonZero, FillRule::EvenOdd] {
                let got = coverage(Some(true), &poly, rule, clip);
                assert_oracle(&got, &poly, rule, clip, "triangle pair");
            }
        }
    }
}

/// Seeded random scribbles with many crossings per pixel (windings far from and near
/// zero, vertices inside and outside the clip, some on pixel corners and centres), both
/// rules: the row path against slab integration and against the band sweep.
#[test]
fn heavy_scribbles_match_slab_integration_and_band_sweep() {
    let mut rng = Pcg64::seed_from_u64(161);
    for case in 0..60 {
        let n = rng.gen_range(20..=160);
        let clip = Rect::new(0, 0, rng.gen_range(6..20), rng.gen_range(6..20));
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                if rng.gen_range(0..5) == 0 {
                    [
                        rng.gen_range(-2..22) as f64 * 0.5,
                        rng.gen_range(-2..22) as f64 * 0.5,
                    ]
                } else {
                    [rng.gen_range(-3.0..23.0), rng.gen_range(-3.0..23.0)]
                }
            })
            .collect();
        let poly = vec![c];
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let rows = coverage(Some(true), &poly, rule, clip);
            assert_oracle(&rows, &poly, rule, clip, &format!("scribble {case}"));
            let bands = coverage(Some(false), &poly, rule, clip);
            for (i, (&a, &b)) in rows.iter().zip(&bands).enumerate() {
                assert!(
                    (a - b).abs() <= 1e-5,
                    "case {case} {rule:?} pixel {i}: {a} vs {b}"
                );
            }
        }
    }
}

/// Many overlapping contours of one orientation (winding far above the edge count in most
/// cells, so most cells are certified full) with holes of winding 0 between them and
/// contours of the other orientation cancelling some: exact against slab integration.
#[test]
fn high_winding_overlaps_match_slab_integration() {
    let mut rng = Pcg64::seed_from_u64(162);
    let clip = Rect::new(0, 0, 16, 16);
    for case in 0..40 {
        let mut poly = Vec::new();
        for _ in 0..rng.gen_range(5..60) {
            let (cx, cy) = (rng.gen_range(-2.0..18.0), rng.gen_range(-2.0..18.0));
            let s = rng.gen_range(0.3..9.0);
            let a: f64 = rng.gen_range(0.0..6.3);
            let mut q: Vec<[f64; 2]> = (0..4)
                .map(|k| {
                    let t = a + k as f64 * std::f64::consts::FRAC_PI_2;
                    [cx + s * t.cos(), cy + s * t.sin()]
                })
                .collect();
            if rng.gen_range(0..6) == 0 {
                q.reverse();
            }
            poly.push(q);
        }
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = coverage(Some(true), &poly, rule, clip);
            assert_oracle(&got, &poly, rule, clip, &format!("overlaps {case}"));
        }
    }
}

/// Large inputs take the row path by themselves (3000 overlapping squares) or try it and
/// fall back (a random scribble): the chosen result equals the band sweep within float
/// rounding, run and row forms agree (checked in `coverage`), and a second call gives the
/// same bits.
#[test]
fn chosen_path_on_large_inputs_equals_band_sweep_and_is_deterministic() {
    let mut rng = Pcg64::seed_from_u64(163);
    let clip = Rect::new(0, 0, 96, 96);
    let squares: Vec<Vec<[f64; 2]>> = (0..3000)
        .map(|_| {
            let (cx, cy) = (rng.gen_range(0.0..96.0), rng.gen_range(0.0..96.0));
            let s = rng.gen_range(4.0..24.0);
            let a: f64 = rng.gen_range(0.0..6.3);
            (0..4)
                .map(|k| {
                    let t = a + k as f64 * std::f64::consts::FRAC_PI_2;
                    [cx + s * t.cos(), cy + s * t.sin()]
                })
                .collect()
        })
        .collect();
    let scribble = vec![(0..1500)
        .map(|_| [rng.gen_range(0.0..96.0), rng.gen_range(0.0..96.0)])
        .collect::<Vec<_>>()];
    for poly in [squares, scribble] {
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let chosen = coverage(None, &poly, rule, clip);
            assert_eq!(chosen, coverage(None, &poly, rule, clip));
            let bands = coverage(Some(false), &poly, rule, clip);
            for (i, (&a, &b)) in chosen.iter().zip(&bands).enumerate() {
                assert!((a - b).abs() <= 1e-5, "{rule:?} pixel {i}: {a} vs {b}");
            }
            let rows = coverage(Some(true), &poly, rule, clip);
            for (i, (&a, &b)) in rows.iter().zip(&bands).enumerate() {
                assert!((a - b).abs() <= 1e-5, "{rule:?} pixel {i}: {a} vs {b}");
            }
        }
    }
}

/// The row path's runs: ordered, disjoint, inside the clip, spans of coverage in (0, 1].
#[test]
fn row_path_runs_are_well_formed() {
    let mut rng = Pcg64::seed_from_u64(164);
    let clip = Rect::new(-3, 2, 30, 27);
    for _ in 0..30 {
        let poly = vec![(0..rng.gen_range(10..80))
            .map(|_| [rng.gen_range(-6.0..34.0), rng.gen_range(-2.0..31.0)])
            .collect::<Vec<_>>()];
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let mut r = CoverageRasterizer::new();
            r.force_path(Some(true));
            let mut last = (i32::MIN, i32::MIN);
            r.for_each_run(&poly, rule, clip, |run| {
                let (y, x0, x1) = match run {
                    CoverageRun::Cells { y, x, cov } => {
                        assert!(!cov.is_empty() && cov.iter().all(|&v| (0.0..=1.0).contains(&v)));
                        (y, x, x + cov.len() as i32)
                    }
                    CoverageRun::Span { y, x0, x1, cov } => {
                        assert!(cov > 0.0 && cov <= 1.0 && x0 < x1);
                        (y, x0, x1)
                    }
                };
                assert!(y >= clip.y0 && y < clip.y1 && x0 >= clip.x0 && x1 <= clip.x1);
                assert!((y, x0) >= last, "runs out of order");
                last = (y, x1);
            })
            .unwrap();
        }
    }
}
