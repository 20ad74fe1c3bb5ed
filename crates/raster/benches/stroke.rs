//! Strokes: scanray against tiny-skia 0.11 in the same criterion group and run. A random
//! 10-vertex polyline inside 256×256, width 3, miter joins (limit 4), butt caps, painted
//! opaque into a 256×256 RGBA8 buffer, antialiased and aliased. scanray's time includes
//! building the outline (`Stroke::outline`), scan conversion and blending through a reused
//! `PolygonPainter` (exact-area runs, or aliased spans); tiny-skia's is
//! `Pixmap::stroke_path`.
//! tiny-skia's pixel (0,0) covers [0,1]², so it gets every coordinate plus ½. Run:
//! `cargo bench -p scanray-raster --bench stroke -- --warm-up-time 1 --measurement-time 3`

#![allow(missing_docs)]

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    Antialias, BlendSpace, Canvas, FillRule, LineCap, LineJoin, Path, PolygonPainter, Rgba8, Stroke,
};
use std::hint::black_box;

const W: u32 = 256;
const COLOR: Rgba8 = Rgba8::rgb(30, 120, 220);

fn paint_scanray(
    painter: &mut PolygonPainter,
    canvas: &mut Canvas,
    path: &Path,
    stroke: &Stroke,
    aa: bool,
) {
    let outline = stroke.outline(path, 0.1).unwrap();
    let mode = if aa {
        Antialias::Exact
    } else {
        Antialias::None
    };
    painter
        .fill(
            canvas,
            &outline,
            FillRule::NonZero,
            COLOR,
            mode,
            BlendSpace::Srgb,
        )
        .unwrap();
}

fn strokes(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(0x57_0e);
    let pts: Vec<[f64; 2]> = (0..10)
        .map(|_| [rng.gen_range(8.0..248.0), rng.gen_range(8.0..248.0)])
        .collect();
    let mut path = Path::new();
    path.move_to(pts[0][0], pts[0][1]);
    for p in &pts[1..] {
        path.line_to(p[0], p[1]);
    }
    let stroke = Stroke {
        width: 3.0,
        cap: LineCap::Butt,
        join: LineJoin::Miter(4.0),
        dash: None,
    };
    let mut pb = tiny_skia::PathBuilder::new();
    pb.move_to(pts[0][0] as f32 + 0.5, pts[0][1] as f32 + 0.5);
    for p in &pts[1..] {
        pb.line_to(p[0] as f32 + 0.5, p[1] as f32 + 0.5);
    }
    let sk_path = pb.finish().unwrap();
    let sk_stroke = tiny_skia::Stroke {
        width: 3.0,
        miter_limit: 4.0,
        line_cap: tiny_skia::LineCap::Butt,
        line_join: tiny_skia::LineJoin::Miter,
        dash: None,
    };
    let mut g = c.benchmark_group("stroke10_w3_256");
    g.sample_size(20);
    for aa in [true, false] {
        let label = if aa { "aa" } else { "aliased" };
        let mut canvas = Canvas::new(W, W).unwrap();
        let mut painter = PolygonPainter::new();
        g.bench_function(BenchmarkId::new("scanray", label), |b| {
            b.iter(|| paint_scanray(&mut painter, &mut canvas, black_box(&path), &stroke, aa))
        });
        let mut pixmap = tiny_skia::Pixmap::new(W, W).unwrap();
        let mut paint = tiny_skia::Paint::default();
        paint.set_color_rgba8(COLOR.r, COLOR.g, COLOR.b, COLOR.a);
        paint.anti_alias = aa;
        g.bench_function(BenchmarkId::new("tiny-skia", label), |b| {
            b.iter(|| {
                pixmap.stroke_path(
                    black_box(&sk_path),
                    &paint,
                    &sk_stroke,
                    tiny_skia::Transform::identity(),
                    None,
                )
            })
        });
    }
    g.finish();
}

criterion_group!(benches, strokes);
criterion_main!(benches);
