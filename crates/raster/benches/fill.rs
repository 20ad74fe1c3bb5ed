//! Polygon fill: scanray against tiny-skia 0.11 and vello_cpu 0.5, peers in the same
//! criterion group, on the shapes of Blend2D's bl_bench (FillRectU/A, FillPolyNZi10,
//! FillPolyEOi40, StrokePoly).
//!
//! Every contender fills an opaque colour into a real 512×512 RGBA8 buffer; geometry is
//! identical (tiny-skia's and vello_cpu's pixel (0,0) covers [0,1]², ours is centred on
//! (0,0), so they get every coordinate plus ½). vello_cpu records commands and rasterizes
//! them at `render`, so one of its fills is reset, fill, flush and render (single-threaded,
//! its u8 pipeline, composited over the existing pixels: `TargetInit::SrcOver`); its aliased
//! mode is its coverage threshold (`set_aliasing_threshold(Some(128))`), which its docs say
//! costs the same as AA. Run:
//! `cargo bench -p scanray-raster --bench fill -- --warm-up-time 1 --measurement-time 3`
//!
//! The `scribble` group fills self-crossing random polygons over the whole 512² canvas
//! (1 000 and 10 000 points, both rules, and 3 000 overlapping rotated squares) with
//! `Exact`, `Supersample(4)` and `None` side by side: the cost of exact area against
//! supersampling on the inputs where crossings abound.
//!
//! The `convenience_*` groups put the public free functions beside the painter on the same
//! polygon and buffer: `painter` (a `PolygonPainter` fill), `*_into` (the buffer-reusing
//! form, then the caller's store or blend of its spans or mask into the same RGBA8
//! buffer) and the allocating form with the same store or blend.

#![allow(missing_docs)] // criterion_group! generates undocumented items.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    fill_bounds, polygon_coverage, polygon_coverage_into, polygon_spans, polygon_spans_into,
    Antialias, BlendSpace, Canvas, FillRule, Path, PolygonPainter, Rgba8, Span, Stroke,
};
use std::hint::black_box;

const W: u32 = 512;
const COLOR: Rgba8 = Rgba8::rgb(30, 120, 220);

fn random_poly(rng: &mut Pcg64, n: usize, size: f64) -> Vec<[f64; 2]> {
    let o = (W as f64 - size) / 2.0;
    (0..n)
        .map(|_| [o + rng.gen_range(0.0..size), o + rng.gen_range(0.0..size)])
        .collect()
}

fn rect(size: f64) -> Vec<[f64; 2]> {
    let (x, y) = (100.25, 80.5);
    vec![[x, y], [x + size, y], [x + size, y + size], [x, y + size]]
}

fn skia_path(c: &[[f64; 2]]) -> tiny_skia::Path {
    let mut pb = tiny_skia::PathBuilder::new();
    pb.move_to(c[0][0] as f32 + 0.5, c[0][1] as f32 + 0.5);
    for p in &c[1..] {
        pb.line_to(p[0] as f32 + 0.5, p[1] as f32 + 0.5);
    }
    pb.close();
    pb.finish().unwrap()
}

fn skia_polyline(c: &[[f64; 2]]) -> tiny_skia::Path {
    let mut pb = tiny_skia::PathBuilder::new();
    pb.move_to(c[0][0] as f32 + 0.5, c[0][1] as f32 + 0.5);
    for p in &c[1..] {
        pb.line_to(p[0] as f32 + 0.5, p[1] as f32 + 0.5);
    }
    pb.finish().unwrap()
}

fn vello_path(c: &[[f64; 2]], close: bool) -> vello_cpu::kurbo::BezPath {
    let mut p = vello_cpu::kurbo::BezPath::new();
    p.move_to((c[0][0] + 0.5, c[0][1] + 0.5));
    for q in &c[1..] {
        p.line_to((q[0] + 0.5, q[1] + 0.5));
    }
    if close {
        p.close_path();
    }
    p
}

/// One vello_cpu draw (fill or stroke) from a fresh recording to pixels, as a user of its
/// immediate-looking API pays for it.
struct Vello {
    ctx: vello_cpu::RenderContext,
    pixmap: vello_cpu::Pixmap,
    resources: vello_cpu::Resources,
}

impl Vello {
    fn new() -> Vello {
        Vello {
            ctx: vello_cpu::RenderContext::new(W as u16, W as u16),
            pixmap: vello_cpu::Pixmap::new(W as u16, W as u16),
            resources: vello_cpu::Resources::new(),
        }
    }

    fn draw(&mut self, path: &vello_cpu::kurbo::BezPath, aa: bool, rule: FillRule, stroke: bool) {
        let ctx = &mut self.ctx;
        ctx.reset();
        ctx.set_paint(
            vello_cpu::color::AlphaColor::<vello_cpu::color::Srgb>::from_rgb8(
                COLOR.r, COLOR.g, COLOR.b,
            ),
        );
        ctx.set_aliasing_threshold(if aa { None } else { Some(128) });
        ctx.set_fill_rule(match rule {
            FillRule::NonZero => vello_cpu::peniko::Fill::NonZero,
            FillRule::EvenOdd => vello_cpu::peniko::Fill::EvenOdd,
        });
        if stroke {
            ctx.set_stroke(
                vello_cpu::kurbo::Stroke::new(5.0)
                    .with_join(vello_cpu::kurbo::Join::Miter)
                    .with_miter_limit(4.0)
                    .with_caps(vello_cpu::kurbo::Cap::Butt),
            );
            ctx.stroke_path(path);
        } else {
            ctx.fill_path(path);
        }
        ctx.flush();
        ctx.render_with(
            &mut self.pixmap,
            &mut self.resources,
            vello_cpu::RasterizerSettings {
                target_init: vello_cpu::TargetInit::SrcOver,
                ..Default::default()
            },
        );
    }
}

/// A peer that draws something else is no peer: before timing, the total alpha vello_cpu
/// leaves on a clear pixmap must match scanray's exact coverage within 1% (plus a few
/// pixels of rounding).
fn same_area_as_vello(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    path: &vello_cpu::kurbo::BezPath,
    name: &str,
) {
    let mut vello = Vello::new();
    vello.draw(path, true, rule, false);
    let theirs: f64 = vello.pixmap.data().iter().map(|p| p.a as f64).sum();
    let mut canvas = Canvas::new(W, W).unwrap();
    PolygonPainter::new()
        .fill(
            &mut canvas,
            contours,
            rule,
            COLOR,
            Antialias::Exact,
            BlendSpace::Srgb,
        )
        .unwrap();
    let ours: f64 = canvas.data().chunks_exact(4).map(|p| p[3] as f64).sum();
    assert!(
        (theirs - ours).abs() <= 0.01 * ours + 4.0 * 255.0,
        "{name}: vello_cpu's alpha sum {theirs} differs from scanray's {ours}"
    );
}

fn paint(aa: bool) -> tiny_skia::Paint<'static> {
    let mut p = tiny_skia::Paint::default();
    p.set_color_rgba8(COLOR.r, COLOR.g, COLOR.b, COLOR.a);
    p.anti_alias = aa;
    p
}

fn fills(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(7);
    let cases: Vec<(&str, Vec<[f64; 2]>, FillRule)> = vec![
        ("rect256", rect(256.0), FillRule::NonZero),
        (
            "poly10_nz_256",
            random_poly(&mut rng, 10, 256.0),
            FillRule::NonZero,
        ),
        (
            "poly10_nz_8",
            random_poly(&mut rng, 10, 8.0),
            FillRule::NonZero,
        ),
        (
            "poly40_eo_256",
            random_poly(&mut rng, 40, 256.0),
            FillRule::EvenOdd,
        ),
    ];
    for aa in [false, true] {
        let mut g = c.benchmark_group(if aa { "fill_aa" } else { "fill_aliased" });
        g.sample_size(20);
        for (name, poly, rule) in &cases {
            let contours = vec![poly.clone()];
            let mut canvas = Canvas::new(W, W).unwrap();
            let mut painter = PolygonPainter::new();
            let mode = if aa {
                Antialias::Exact
            } else {
                Antialias::None
            };
            g.bench_function(BenchmarkId::new("scanray", name), |b| {
                b.iter(|| {
                    painter
                        .fill(
                            &mut canvas,
                            black_box(&contours),
                            *rule,
                            COLOR,
                            mode,
                            BlendSpace::Srgb,
                        )
                        .unwrap()
                })
            });
            let mut pixmap = tiny_skia::Pixmap::new(W, W).unwrap();
            let path = skia_path(poly);
            let p = paint(aa);
            let sr = match rule {
                FillRule::NonZero => tiny_skia::FillRule::Winding,
                FillRule::EvenOdd => tiny_skia::FillRule::EvenOdd,
            };
            g.bench_function(BenchmarkId::new("tiny-skia", name), |b| {
                b.iter(|| {
                    pixmap.fill_path(
                        black_box(&path),
                        &p,
                        sr,
                        tiny_skia::Transform::identity(),
                        None,
                    )
                })
            });
            let mut vello = Vello::new();
            let vp = vello_path(poly, true);
            if aa {
                same_area_as_vello(&contours, *rule, &vp, name);
            }
            g.bench_function(BenchmarkId::new("vello_cpu", name), |b| {
                b.iter(|| vello.draw(black_box(&vp), aa, *rule, false))
            });
        }
        // tiny-skia's dedicated rect call (Blend2D's FillRectU/A use their rect calls), next
        // to its path fill above: the same 256² rect, pixel (0,0) covering [0,1]².
        let mut pixmap = tiny_skia::Pixmap::new(W, W).unwrap();
        let r = tiny_skia::Rect::from_xywh(100.75, 81.0, 256.0, 256.0).unwrap();
        let p = paint(aa);
        g.bench_function(BenchmarkId::new("tiny-skia fill_rect", "rect256"), |b| {
            b.iter(|| pixmap.fill_rect(black_box(r), &p, tiny_skia::Transform::identity(), None))
        });
        if !aa {
            // Diagnostics, not contenders: the bare pixel stores of the aliased rect (its
            // 256 rows of 256 pixels, the same columns and rows, into the same 512² canvas),
            // with no rasterization: the floor that any rasterizer writing them pays.
            // `store-floor` stores pixel by pixel; `memcpy-floor` copies each row from a
            // pre-filled row of the colour (glibc's vector memcpy), the fastest store found.
            let mut canvas = Canvas::new(W, W).unwrap();
            let src = [30u8, 120, 220, 255];
            g.bench_function(BenchmarkId::new("store-floor", "rect256"), |b| {
                b.iter(|| {
                    let data = canvas.data_mut();
                    let (x0, x1) = (black_box(101usize), black_box(357usize));
                    for y in 81..337usize {
                        let row = y * W as usize * 4;
                        for px in data[row + x0 * 4..row + x1 * 4].chunks_exact_mut(4) {
                            px.copy_from_slice(&src);
                        }
                    }
                    black_box(&canvas);
                })
            });
            let pattern: Vec<u8> = (0..W as usize * 4).map(|i| src[i % 4]).collect();
            g.bench_function(BenchmarkId::new("memcpy-floor", "rect256"), |b| {
                b.iter(|| {
                    let data = canvas.data_mut();
                    let (x0, x1) = (black_box(101usize), black_box(357usize));
                    let n = (x1 - x0) * 4;
                    for y in 81..337usize {
                        let row = y * W as usize * 4 + x0 * 4;
                        data[row..row + n].copy_from_slice(&pattern[..n]);
                    }
                    black_box(&canvas);
                })
            });
        }
        // A stroked 10-vertex polyline, width 5, miter joins, butt caps (both sides).
        let line = random_poly(&mut rng, 10, 256.0);
        let mut path = Path::default();
        path.move_to(line[0][0], line[0][1]);
        for p in &line[1..] {
            path.line_to(p[0], p[1]);
        }
        let stroke = Stroke::new(5.0);
        let mut canvas = Canvas::new(W, W).unwrap();
        let mut painter = PolygonPainter::new();
        let mode = if aa {
            Antialias::Exact
        } else {
            Antialias::None
        };
        g.bench_function(BenchmarkId::new("scanray", "stroke10_w5"), |b| {
            b.iter(|| {
                let outline = stroke.outline(black_box(&path), 0.1).unwrap();
                painter
                    .fill(
                        &mut canvas,
                        &outline,
                        FillRule::NonZero,
                        COLOR,
                        mode,
                        BlendSpace::Srgb,
                    )
                    .unwrap()
            })
        });
        let mut pixmap = tiny_skia::Pixmap::new(W, W).unwrap();
        let sp = skia_polyline(&line);
        let p = paint(aa);
        let st = tiny_skia::Stroke {
            width: 5.0,
            miter_limit: 4.0,
            ..Default::default()
        };
        g.bench_function(BenchmarkId::new("tiny-skia", "stroke10_w5"), |b| {
            b.iter(|| {
                pixmap.stroke_path(
                    black_box(&sp),
                    &p,
                    &st,
                    tiny_skia::Transform::identity(),
                    None,
                )
            })
        });
        let mut vello = Vello::new();
        let vp = vello_path(&line, false);
        g.bench_function(BenchmarkId::new("vello_cpu", "stroke10_w5"), |b| {
            b.iter(|| vello.draw(black_box(&vp), aa, FillRule::NonZero, true))
        });
        g.finish();
    }
}

/// The caller's side of the span path: an opaque store of each span into an RGBA8 buffer,
/// copied from a row of the colour (`color_row`, at least a canvas row long), as the
/// painter stores long spans.
fn store_spans(data: &mut [u8], spans: &[Span], color_row: &[u8]) {
    let stride = W as usize * 4;
    for s in spans {
        let row = s.y as usize * stride;
        let n = (s.x1 - s.x0) as usize * 4;
        data[row + s.x0 as usize * 4..][..n].copy_from_slice(&color_row[..n]);
    }
}

/// The caller's side of the coverage path: source-over of an opaque colour with the
/// coverage of each pixel of `clip` (row-major `cov`), in 8-bit arithmetic.
fn blend_mask(data: &mut [u8], cov: &[f32], clip: scanray_raster::Rect, px: [u8; 4]) {
    let stride = W as usize * 4;
    let w = clip.width() as usize;
    for (r, row_cov) in cov.chunks_exact(w.max(1)).enumerate() {
        let row = (clip.y0 as usize + r) * stride + clip.x0 as usize * 4;
        for (p, &c) in data[row..row + w * 4].chunks_exact_mut(4).zip(row_cov) {
            if c > 0.0 {
                let a = (c * 255.0 + 0.5) as u32;
                for k in 0..4 {
                    let s = u32::from(px[k]);
                    let d = u32::from(p[k]);
                    p[k] = ((s * a + d * (255 - a) + 127) / 255) as u8;
                }
            }
        }
    }
}

fn convenience(c: &mut Criterion) {
    // The fill groups' polygons (same seed, same order).
    let mut rng = Pcg64::seed_from_u64(7);
    let cases = [
        ("poly10_nz_256", random_poly(&mut rng, 10, 256.0)),
        ("poly10_nz_8", random_poly(&mut rng, 10, 8.0)),
    ];
    let px = [COLOR.r, COLOR.g, COLOR.b, 255];
    let color_row: Vec<u8> = (0..W).flat_map(|_| px).collect();
    for aa in [false, true] {
        let mut g = c.benchmark_group(if aa {
            "convenience_aa"
        } else {
            "convenience_aliased"
        });
        g.sample_size(20);
        for (name, poly) in &cases {
            let contours = vec![poly.clone()];
            let mut canvas = Canvas::new(W, W).unwrap();
            let clip = canvas.bounds();
            let mut painter = PolygonPainter::new();
            let mode = if aa {
                Antialias::Exact
            } else {
                Antialias::None
            };
            g.bench_function(BenchmarkId::new("painter", name), |b| {
                b.iter(|| {
                    painter
                        .fill(
                            &mut canvas,
                            black_box(&contours),
                            FillRule::NonZero,
                            COLOR,
                            mode,
                            BlendSpace::Srgb,
                        )
                        .unwrap()
                })
            });
            let mut data = vec![0u8; (W * W * 4) as usize];
            if aa {
                let mut cov = Vec::new();
                g.bench_function(BenchmarkId::new("coverage_into", name), |b| {
                    b.iter(|| {
                        let c = black_box(&contours);
                        let r = fill_bounds(c).unwrap().intersect(&clip);
                        polygon_coverage_into(c, FillRule::NonZero, r, &mut cov).unwrap();
                        blend_mask(&mut data, &cov, r, px);
                    })
                });
                g.bench_function(BenchmarkId::new("coverage", name), |b| {
                    b.iter(|| {
                        let c = black_box(&contours);
                        let r = fill_bounds(c).unwrap().intersect(&clip);
                        let cov = polygon_coverage(c, FillRule::NonZero, r).unwrap();
                        blend_mask(&mut data, &cov, r, px);
                    })
                });
            } else {
                let mut spans = Vec::new();
                g.bench_function(BenchmarkId::new("spans_into", name), |b| {
                    b.iter(|| {
                        let c = black_box(&contours);
                        polygon_spans_into(c, FillRule::NonZero, clip, &mut spans).unwrap();
                        store_spans(&mut data, &spans, &color_row);
                    })
                });
                g.bench_function(BenchmarkId::new("spans", name), |b| {
                    b.iter(|| {
                        let c = black_box(&contours);
                        let spans = polygon_spans(c, FillRule::NonZero, clip).unwrap();
                        store_spans(&mut data, &spans, &color_row);
                    })
                });
            }
        }
        g.finish();
    }
}

/// A named multi-contour case of the `scribble` group.
type Scribble = (&'static str, Vec<Vec<[f64; 2]>>, FillRule);

fn scribbles(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(16);
    let squares: Vec<Vec<[f64; 2]>> = (0..3000)
        .map(|_| {
            let (cx, cy) = (rng.gen_range(0.0..512.0), rng.gen_range(0.0..512.0));
            let s = rng.gen_range(20.0..120.0);
            let a: f64 = rng.gen_range(0.0..6.3);
            (0..4)
                .map(|k| {
                    let t = a + k as f64 * std::f64::consts::FRAC_PI_2;
                    [cx + s * t.cos(), cy + s * t.sin()]
                })
                .collect()
        })
        .collect();
    let cases: Vec<Scribble> = vec![
        (
            "scribble1000_nz",
            vec![random_poly(&mut rng, 1000, 512.0)],
            FillRule::NonZero,
        ),
        (
            "scribble10000_nz",
            vec![random_poly(&mut rng, 10_000, 512.0)],
            FillRule::NonZero,
        ),
        (
            "scribble10000_eo",
            vec![random_poly(&mut rng, 10_000, 512.0)],
            FillRule::EvenOdd,
        ),
        ("squares3000_nz", squares, FillRule::NonZero),
    ];
    let mut g = c.benchmark_group("scribble");
    g.sample_size(10);
    for (name, contours, rule) in &cases {
        let mut canvas = Canvas::new(W, W).unwrap();
        let mut painter = PolygonPainter::new();
        for (mode, label) in [
            (Antialias::Exact, "exact"),
            (Antialias::Supersample(4), "ssaa4"),
            (Antialias::None, "none"),
        ] {
            g.bench_function(BenchmarkId::new(label, name), |b| {
                b.iter(|| {
                    painter
                        .fill(
                            &mut canvas,
                            black_box(contours),
                            *rule,
                            COLOR,
                            mode,
                            BlendSpace::Srgb,
                        )
                        .unwrap()
                })
            });
        }
    }
    g.finish();
}

criterion_group!(benches, fills, convenience, scribbles);
criterion_main!(benches);
