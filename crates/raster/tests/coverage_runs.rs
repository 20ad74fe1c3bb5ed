//! The run-based coverage path (`CoverageRasterizer::for_each_run`, AGG / font-rs style:
//! cells only where boundaries are, constant runs between them) against the dense
//! per-pixel prefix sum (`for_each_row`) bit for bit, and against the independent slab
//! oracle within 1/1024; and the canvas's run blending against per-pixel blending, byte for
//! byte. Random multi-contour polygons (self-intersecting, overlapping, holes), both rules,
//! offset and partial clips, and ±1e9 coordinates.

mod fill_oracle;

use fill_oracle::slab_coverage;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    Antialias, BlendSpace, Canvas, CoverageRasterizer, CoverageRun, FillRule, PolygonPainter, Rect,
    Rgba8,
};

const TOL: f64 = 1.0 / 1024.0;

/// The dense (per-pixel) mask of `for_each_row`.
fn dense_mask(
    r: &mut CoverageRasterizer,
    c: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) -> Vec<f32> {
    let w = clip.width() as usize;
    let mut out = vec![0f32; w * clip.height() as usize];
    r.for_each_row(c, rule, clip, |y, x, cov| {
        let o = (y - clip.y0) as usize * w + (x - clip.x0) as usize;
        out[o..o + cov.len()].copy_from_slice(cov);
    })
    .unwrap();
    out
}

/// The mask of `for_each_run`, checking the structure of the runs on the way: rows in
/// increasing y, pieces left to right without overlap, inside the clip, span coverages in
/// (0, 1], cell coverages in [0, 1]. Returns the mask and the number of solid (coverage 1)
/// span pixels.
fn run_mask(
    r: &mut CoverageRasterizer,
    c: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) -> (Vec<f32>, usize) {
    let w = clip.width() as usize;
    let mut out = vec![0f32; w * clip.height() as usize];
    let mut last = (i32::MIN, i32::MIN); // (y, x end of the previous piece)
    let mut solid = 0;
    r.for_each_run(c, rule, clip, |run| {
        let (y, a, b) = match run {
            CoverageRun::Cells { y, x, cov } => {
                assert!(!cov.is_empty());
                assert!(cov.iter().all(|v| (0.0..=1.0).contains(v)), "{cov:?}");
                (y, x, x + cov.len() as i32)
            }
            CoverageRun::Span { y, x0, x1, cov } => {
                assert!(cov > 0.0 && cov <= 1.0, "span coverage {cov}");
                if cov == 1.0 {
                    solid += (x1 - x0) as usize;
                }
                (y, x0, x1)
            }
        };
        assert!(clip.y0 <= y && y < clip.y1, "row {y} outside {clip:?}");
        assert!(
            clip.x0 <= a && a < b && b <= clip.x1,
            "{a}..{b} outside {clip:?}"
        );
        if y == last.0 {
            assert!(a >= last.1, "pieces overlap or go backwards in row {y}");
        } else {
            assert!(y > last.0, "rows out of order");
        }
        last = (y, b);
        let o = (y - clip.y0) as usize * w;
        let dst = &mut out[o + (a - clip.x0) as usize..o + (b - clip.x0) as usize];
        match run {
            CoverageRun::Cells { cov, .. } => dst.copy_from_slice(cov),
            CoverageRun::Span { cov, .. } => dst.fill(cov),
        }
    })
    .unwrap();
    (out, solid)
}

fn random_contours(rng: &mut Pcg64, lo: f64, hi: f64, huge: bool) -> Vec<Vec<[f64; 2]>> {
    let nc = rng.gen_range(1..=3);
    (0..nc)
        .map(|_| {
            let n = rng.gen_range(3..=9);
            (0..n)
                .map(|_| {
                    let q = |r: &mut Pcg64| match r.gen_range(0..6) {
                        0 if huge => {
                            if r.gen() {
                                1e9
                            } else {
                                -1e9
                            }
                        }
                        1 if huge => r.gen_range(-1e9..1e9),
                        // Ties on the 1/256 grid and pixel edges.
                        2 => r.gen_range((lo * 2.0) as i32..(hi * 2.0) as i32) as f64 * 0.5,
                        3 => r.gen_range((lo * 256.0) as i32..(hi * 256.0) as i32) as f64 / 256.0,
                        _ => r.gen_range(lo..hi),
                    };
                    [q(rng), q(rng)]
                })
                .collect()
        })
        .collect()
}

#[test]
fn runs_equal_the_dense_rows_bit_for_bit_and_the_oracle() {
    let mut rng = Pcg64::seed_from_u64(0xc0de);
    let mut r = CoverageRasterizer::new();
    for it in 0..300 {
        let huge = it % 5 == 4;
        let contours = random_contours(&mut rng, -3.0, 15.0, huge);
        // Full, offset and partial clips: edges cross the left and right sides.
        let clip = match it % 3 {
            0 => Rect::new(-2, -2, 14, 14),
            1 => Rect::new(3, 1, 9, 12),
            _ => Rect::new(-1, 4, 6, 7),
        };
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let dense = dense_mask(&mut r, &contours, rule, clip);
            let (runs, _) = run_mask(&mut r, &contours, rule, clip);
            assert_eq!(
                runs.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                dense.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
                "{rule:?} {clip:?}: {contours:?}"
            );
            let want = slab_coverage(&contours, rule, clip);
            for (i, (&g, &e)) in runs.iter().zip(&want).enumerate() {
                assert!(
                    (g as f64 - e).abs() <= TOL,
                    "{rule:?} pixel {i}: {g} vs exact {e}: {contours:?}"
                );
            }
        }
    }
}

#[test]
fn interiors_and_holes_are_single_runs() {
    // A 40×30 square with a 10×10 hole, fractional edges: in every row through the hole the
    // interior is two solid spans, elsewhere one; the hole and the outside emit nothing.
    let outer = vec![[0.3, 0.3], [40.3, 0.3], [40.3, 30.3], [0.3, 30.3]];
    let hole = vec![[10.7, 10.7], [10.7, 20.7], [20.7, 20.7], [20.7, 10.7]];
    let clip = Rect::new(-5, -5, 50, 40);
    for rule in [FillRule::NonZero, FillRule::EvenOdd] {
        let contours = vec![outer.clone(), hole.clone()];
        let mut r = CoverageRasterizer::new();
        let mut per_row = std::collections::BTreeMap::<i32, Vec<(i32, i32, f32)>>::new();
        r.for_each_run(&contours, rule, clip, |run| {
            if let CoverageRun::Span { y, x0, x1, cov } = run {
                per_row.entry(y).or_default().push((x0, x1, cov));
            }
        })
        .unwrap();
        for (y, spans) in &per_row {
            let solid: Vec<_> = spans.iter().filter(|s| s.2 == 1.0).collect();
            // Rows 0 and 30 are cut by the outer square's top and bottom: one constant
            // partial span each. Rows 11 and 21 are cut by the hole's top and bottom: the
            // hole's columns get one constant partial span.
            let want_solid = match y {
                0 | 30 => 0,
                11..=21 => 2,
                _ => 1,
            };
            assert_eq!(solid.len(), want_solid, "row {y}: {spans:?}");
            if matches!(y, 0 | 30) {
                assert_eq!(spans.len(), 1, "row {y}: {spans:?}");
            }
            // Rows 12..=20 lie wholly inside the hole's rows: nothing covers its columns.
            if (12..=20).contains(y) {
                assert!(
                    spans.iter().all(|s| s.1 <= 11 || s.0 >= 21),
                    "row {y}: {spans:?}"
                );
            }
        }
        let (mask, solid) = run_mask(&mut r, &contours, rule, clip);
        assert_eq!(mask, dense_mask(&mut r, &contours, rule, clip));
        // Solid spans hold the interior pixels not next to a boundary cell: rows 1..=29,
        // columns 2..=38, less the hole's rows 11..=21 × columns 10..=22.
        assert!(solid >= 29 * 37 - 11 * 13, "{solid}");
    }
}

fn random_canvas(rng: &mut Pcg64, w: u32, h: u32) -> Canvas {
    let mut c = Canvas::new(w, h).unwrap();
    for px in c.data_mut().chunks_exact_mut(4) {
        let a: u8 = rng.gen();
        for v in &mut px[..3] {
            *v = rng.gen_range(0..=a);
        }
        px[3] = a;
    }
    c
}

#[test]
fn painter_runs_blend_like_per_pixel_coverage() {
    // PolygonPainter (Exact) blends runs with `fill_coverage_span`; the reference blends the
    // dense mask pixel by pixel with `fill_coverage_row`. Same bytes, for opaque and
    // translucent colours, both spaces, on a random premultiplied background.
    let mut rng = Pcg64::seed_from_u64(0xb1e4d);
    let mut painter = PolygonPainter::new();
    let mut r = CoverageRasterizer::new();
    for it in 0..120 {
        let contours = random_contours(&mut rng, -4.0, 36.0, it % 6 == 5);
        let rule = if rng.gen() {
            FillRule::NonZero
        } else {
            FillRule::EvenOdd
        };
        let alpha = if rng.gen() { 255 } else { rng.gen() };
        let color = Rgba8::new(rng.gen(), rng.gen(), rng.gen(), alpha);
        let space = if rng.gen() {
            BlendSpace::Srgb
        } else {
            BlendSpace::Linear
        };
        let bg = random_canvas(&mut rng, 32, 32);
        let mut got = bg.clone();
        painter
            .fill(&mut got, &contours, rule, color, Antialias::Exact, space)
            .unwrap();
        let mut want = bg.clone();
        let clip = want.bounds();
        let mut rows = Vec::new();
        r.for_each_row(&contours, rule, clip, |y, x, cov| {
            rows.push((y, x, cov.to_vec()))
        })
        .unwrap();
        for (y, x, cov) in rows {
            want.fill_coverage_row(y, x, &cov, color, space);
        }
        assert!(got == want, "{rule:?} {color:?} {space:?}: {contours:?}");
    }
}

#[test]
fn coverage_span_matches_repeated_row_values() {
    // Canvas::fill_coverage_span with one value equals fill_coverage_row with that value
    // repeated, for coverages around the quantization thresholds, and is clipped.
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..400 {
        let cov: f32 = match rng.gen_range(0..4) {
            0 => 1.0,
            1 => rng.gen_range(0.99..1.0),
            2 => rng.gen_range(0.0..0.004),
            _ => rng.gen(),
        };
        let color = Rgba8::new(
            rng.gen(),
            rng.gen(),
            rng.gen(),
            if rng.gen() { 255 } else { rng.gen() },
        );
        let space = if rng.gen() {
            BlendSpace::Srgb
        } else {
            BlendSpace::Linear
        };
        let bg = random_canvas(&mut rng, 16, 4);
        let (y, x0, x1) = (
            rng.gen_range(-1..5),
            rng.gen_range(-4..10),
            rng.gen_range(-2..20),
        );
        let mut a = bg.clone();
        a.fill_coverage_span(y, x0, x1, cov, color, space);
        let mut b = bg.clone();
        if x1 > x0 {
            b.fill_coverage_row(y, x0, &vec![cov; (x1 - x0) as usize], color, space);
        }
        assert!(a == b, "cov {cov} {color:?} {space:?} {y} {x0}..{x1}");
    }
}
