//! The exact-area sweep on inputs with many crossings: exactness against slab integration,
//! and its cost in work units (`CoverageRasterizer::work_units`: per band one per active
//! edge and one per crossing), which must stay within bands × active edges + crossings —
//! never crossings × edges — and the up-front limit on the edge-band steps.

mod fill_oracle;

use fill_oracle::slab_coverage;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::CoverageRasterizer;
use scanray_raster::MAX_SWEEP_WORK;
use scanray_raster::{polygon_coverage, FillRule, RasterError, Rect};

const TOL: f64 = 1.0 / 1024.0;

/// Pairs of edges of the closed contour `c` (vertices on the 1/256 grid) that cross at one
/// interior point of both, by exact integer orientation tests.
fn proper_crossings(c: &[[f64; 2]]) -> u64 {
    let p: Vec<(i128, i128)> = c
        .iter()
        .map(|v| ((v[0] * 256.0) as i128, (v[1] * 256.0) as i128))
        .collect();
    let n = p.len();
    let orient = |a: (i128, i128), b: (i128, i128), q: (i128, i128)| {
        ((b.0 - a.0) * (q.1 - a.1) - (b.1 - a.1) * (q.0 - a.0)).signum()
    };
    let mut k = 0;
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in i + 1..n {
            let (c0, d) = (p[j], p[(j + 1) % n]);
            let s1 = orient(a, b, c0) * orient(a, b, d);
            let s2 = orient(c0, d, a) * orient(c0, d, b);
            if s1 < 0 && s2 < 0 {
                k += 1;
            }
        }
    }
    k
}

/// A coordinate on the 1/256 grid (so that snapping keeps it), uniform in `[lo, hi)`.
fn grid(rng: &mut Pcg64, lo: f64, hi: f64) -> f64 {
    (rng.gen_range(lo..hi) * 256.0).floor() / 256.0
}

/// Random closed scribbles with a few crossings per pixel, some vertices on pixel corners,
/// centres and edges (ties of every kind), under both rules: exact within 1/1024 of slab
/// integration, through a reused rasterizer and through `polygon_coverage`.
#[test]
fn many_crossings_match_slab_integration() {
    let mut rng = Pcg64::seed_from_u64(91);
    let clip = Rect::new(-1, -1, 9, 9);
    let mut r = CoverageRasterizer::new();
    let mut got = Vec::new();
    for case in 0..40 {
        let n = rng.gen_range(12..=36);
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                if rng.gen_range(0..4) == 0 {
                    let q =
                        |r: &mut Pcg64| r.gen_range(-2..10) as f64 + 0.5 * r.gen_range(0..2) as f64;
                    [q(&mut rng), q(&mut rng)]
                } else {
                    [grid(&mut rng, -2.0, 10.0), grid(&mut rng, -2.0, 10.0)]
                }
            })
            .collect();
        let contours = vec![c];
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let want = slab_coverage(&contours, rule, clip);
            r.coverage_into(&contours, rule, clip, &mut got).unwrap();
            assert_eq!(got, polygon_coverage(&contours, rule, clip).unwrap());
            for (i, (&g, &w)) in got.iter().zip(&want).enumerate() {
                assert!(
                    (g as f64 - w).abs() <= TOL,
                    "case {case} {rule:?} pixel {i}: {g} vs {w}: {contours:?}"
                );
            }
        }
    }
}

/// The sweep's work on `c` over `clip` (a fresh rasterizer, so the count is this call's).
fn work(c: &[[f64; 2]], rule: FillRule, clip: Rect) -> u64 {
    let mut r = CoverageRasterizer::new();
    r.for_each_run(&[c.to_vec()], rule, clip, |_| {}).unwrap();
    r.work_units()
}

/// A zigzag of `m` edges, each spanning every row of a 64-row clip (vertices alternately
/// above and below it): the bands are the rows, and the crossings grow as m², so a cost of
/// crossings × active edges would grow as m³. The work is at most m × (rows + 1) + the
/// crossings, and at least the m × rows edge-band steps.
#[test]
fn zigzag_work_is_rows_times_edges_plus_crossings() {
    let mut rng = Pcg64::seed_from_u64(92);
    let clip = Rect::new(0, 0, 64, 64);
    let rows = 64u64;
    let mut last = 0;
    for m in [16usize, 32, 64, 128, 256] {
        let c: Vec<[f64; 2]> = (0..m)
            .map(|i| {
                let y = if i % 2 == 0 { -1.0 } else { 64.5 };
                [grid(&mut rng, -0.5, 63.5), y]
            })
            .collect();
        let k = proper_crossings(&c);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let w = work(&c, rule, clip);
            let m = m as u64;
            assert!(w <= m * (rows + 1) + k, "m {m}: work {w}, crossings {k}");
            assert!(w >= m * rows, "m {m}: work {w}");
            // Far below the per-crossing re-sort's k × m once crossings abound.
            if m >= 64 {
                assert!(w * 8 < k * m, "m {m}: work {w}, k·m {}", k * m);
            }
            last = w;
        }
    }
    assert!(last > 0);
}

/// Random scribbles of n points in a 64² clip: every edge spans at most one band more than
/// the 2n event ys plus the rows inside it, so the work is at most n·(2n + rows + 1) + k,
/// with k the crossings (about n²/9 here).
#[test]
fn scribble_work_is_bounded_by_bands_and_crossings() {
    let mut rng = Pcg64::seed_from_u64(93);
    let clip = Rect::new(0, 0, 64, 64);
    for n in [25usize, 50, 100, 200, 400] {
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| [grid(&mut rng, -0.5, 63.5), grid(&mut rng, -0.5, 63.5)])
            .collect();
        let k = proper_crossings(&c);
        let nn = n as u64;
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let w = work(&c, rule, clip);
            assert!(
                w <= nn * (2 * nn + 65) + k,
                "n {n}: work {w}, crossings {k}"
            );
        }
    }
}

/// Many long edges with their ends at many distinct heights (the shape of a wide stroke
/// with tiny dashes) exceed the edge-band limit: the call fails at once with a one-line
/// error, before any output and before the sweep starts.
#[test]
fn edge_band_limit_fails_before_output() {
    let clip = Rect::new(0, 0, 512, 512);
    let m = 12_000usize;
    // Every vertex at its own 1/256 height near the top or bottom of the clip.
    let c: Vec<[f64; 2]> = (0..m)
        .map(|i| {
            let dy = (i / 2) as f64 / 256.0;
            let y = if i % 2 == 0 { dy - 0.25 } else { 511.0 - dy };
            [(i % 509) as f64 + 0.25, y]
        })
        .collect();
    let mut r = CoverageRasterizer::new();
    let mut calls = 0;
    let e = r
        .for_each_run(std::slice::from_ref(&c), FillRule::NonZero, clip, |_| {
            calls += 1
        })
        .unwrap_err();
    assert_eq!(calls, 0);
    assert_eq!(r.work_units(), 0);
    let RasterError::WorkLimit(msg) = &e else {
        panic!("{e:?}")
    };
    assert!(
        msg.contains("edge-band steps") && !msg.contains('\n'),
        "{msg}"
    );
    assert!(msg.contains(&MAX_SWEEP_WORK.to_string()), "{msg}");
    // The same edges over a quarter of the rows (a clip that cuts most of their length
    // and heights) are within the limit and sweep.
    let small = Rect::new(0, 0, 512, 16);
    let mut r = CoverageRasterizer::new();
    r.for_each_run(&[c], FillRule::NonZero, small, |_| {})
        .unwrap();
    assert!(r.work_units() > 0 && r.work_units() <= MAX_SWEEP_WORK * 2);
}
