//! Lines and circles on a 1024×1024 canvas: scanray against tiny-skia 0.11 (aliased hairline,
//! `anti_alias = false`, stroke width 0) and embedded-graphics 0.8 (`Line`, `Circle`, stroke
//! width 1) in the same criterion groups. Every contender writes real opaque pixels into its
//! own 1024² 32-bit-per-pixel buffer. Throughput is counted in pixels drawn (scanray's count,
//! which is the exact pixel set of the spec), so criterion reports elements/s = pixels/s.
//!
//! Run: `cargo bench -p scanray-raster --bench lines_circles -- --warm-up-time 1 --measurement-time 3`
#![allow(missing_docs)] // criterion_group! generates undocumented items.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use embedded_graphics::pixelcolor::Rgb888;
use embedded_graphics::prelude::{
    DrawTarget, OriginDimensions, Point as EgPoint, Primitive, RgbColor, Size,
};
use embedded_graphics::primitives::{Circle, Line, PrimitiveStyle};
use embedded_graphics::Drawable;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{circle_points_clipped, line_points_clipped, Canvas, Point, Rect, Rgba8};
use std::hint::black_box;

const SIZE: u32 = 1024;

/// An embedded-graphics framebuffer: 1024² packed RGBA words.
struct Framebuffer {
    px: Vec<u32>,
}

impl OriginDimensions for Framebuffer {
    fn size(&self) -> Size {
        Size::new(SIZE, SIZE)
    }
}

impl DrawTarget for Framebuffer {
    type Color = Rgb888;
    type Error = core::convert::Infallible;

    fn draw_iter<I>(&mut self, pixels: I) -> Result<(), Self::Error>
    where
        I: IntoIterator<Item = embedded_graphics::Pixel<Self::Color>>,
    {
        for embedded_graphics::Pixel(p, c) in pixels {
            if p.x >= 0 && p.y >= 0 && (p.x as u32) < SIZE && (p.y as u32) < SIZE {
                let v = 0xff00_0000 | (c.b() as u32) << 16 | (c.g() as u32) << 8 | c.r() as u32;
                self.px[p.y as usize * SIZE as usize + p.x as usize] = v;
            }
        }
        Ok(())
    }
}

/// tiny-skia's aliased hairline setup: an opaque paint of `rgb` and a zero-width stroke.
fn hairline(rgb: [u8; 3]) -> (tiny_skia::Paint<'static>, tiny_skia::Stroke) {
    let mut paint = tiny_skia::Paint::default();
    paint.set_color_rgba8(rgb[0], rgb[1], rgb[2], 255);
    paint.anti_alias = false;
    let stroke = tiny_skia::Stroke {
        width: 0.0,
        ..Default::default()
    };
    (paint, stroke)
}

/// One tiny-skia path per segment. Pixel centres are at +0.5 in tiny-skia's continuous
/// coordinates.
fn skia_segments(lines: &[(Point, Point)]) -> Vec<tiny_skia::Path> {
    lines
        .iter()
        .map(|&(p0, p1)| {
            let mut pb = tiny_skia::PathBuilder::new();
            pb.move_to(p0.x as f32 + 0.5, p0.y as f32 + 0.5);
            pb.line_to(p1.x as f32 + 0.5, p1.y as f32 + 0.5);
            pb.finish().unwrap()
        })
        .collect()
}

/// Strokes every path as a tiny-skia hairline into `pixmap`.
fn skia_strokes(
    pixmap: &mut tiny_skia::Pixmap,
    paths: &[tiny_skia::Path],
    paint: &tiny_skia::Paint,
    stroke: &tiny_skia::Stroke,
) {
    for path in paths {
        pixmap.stroke_path(path, paint, stroke, tiny_skia::Transform::identity(), None);
    }
    black_box(pixmap.data()[0]);
}

fn random_lines(n: usize, seed: u64) -> Vec<(Point, Point)> {
    let mut rng = Pcg64::seed_from_u64(seed);
    let mut out = Vec::with_capacity(n);
    while out.len() < n {
        let p0 = Point::new(rng.gen_range(0..SIZE as i32), rng.gen_range(0..SIZE as i32));
        let len = rng.gen_range(1.0..1000.0f64);
        let t = rng.gen_range(0.0..std::f64::consts::TAU);
        let p1 = Point::new(
            (p0.x as f64 + len * t.cos()).round() as i32,
            (p0.y as f64 + len * t.sin()).round() as i32,
        );
        if Rect::from_size(SIZE, SIZE).contains(p1) {
            out.push((p0, p1));
        }
    }
    out
}

fn bench_lines(c: &mut Criterion) {
    let lines = random_lines(2000, 1);
    let bounds = Rect::from_size(SIZE, SIZE);
    let pixels: u64 = lines
        .iter()
        .map(|&(a, b)| line_points_clipped(a, b, bounds).count() as u64)
        .sum();
    let color = Rgba8::rgb(200, 30, 40);
    let mut g = c.benchmark_group("lines");
    g.throughput(Throughput::Elements(pixels));
    g.sample_size(20);

    let mut canvas = Canvas::new(SIZE, SIZE).unwrap();
    g.bench_function("scanray", |b| {
        b.iter(|| {
            for &(p0, p1) in &lines {
                canvas.draw_line(p0, p1, color);
            }
            black_box(canvas.data()[0]);
        })
    });

    let mut pixmap = tiny_skia::Pixmap::new(SIZE, SIZE).unwrap();
    let (paint, stroke) = hairline([200, 30, 40]);
    let ts_paths = skia_segments(&lines);
    g.bench_function("tiny-skia hairline", |b| {
        b.iter(|| skia_strokes(&mut pixmap, &ts_paths, &paint, &stroke))
    });

    let mut fb = Framebuffer {
        px: vec![0; (SIZE * SIZE) as usize],
    };
    let style = PrimitiveStyle::with_stroke(Rgb888::new(200, 30, 40), 1);
    g.bench_function("embedded-graphics", |b| {
        b.iter(|| {
            for &(p0, p1) in &lines {
                Line::new(EgPoint::new(p0.x, p0.y), EgPoint::new(p1.x, p1.y))
                    .into_styled(style)
                    .draw(&mut fb)
                    .unwrap();
            }
            black_box(fb.px[0]);
        })
    });
    g.finish();
}

/// Lines through the canvas whose endpoints are at ±10⁹, against the same visible pieces
/// given with on-canvas endpoints.
fn bench_clipped(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(2);
    let bounds = Rect::from_size(SIZE, SIZE);
    let mut far = Vec::new();
    let mut near = Vec::new();
    while far.len() < 1000 {
        let q = (rng.gen_range(0..SIZE as i64), rng.gen_range(0..SIZE as i64));
        let t = rng.gen_range(0.0..std::f64::consts::PI);
        let (dx, dy) = (t.cos(), t.sin());
        let s = 1e9 / dx.abs().max(dy.abs());
        let p0 = Point::new((q.0 as f64 - s * dx) as i32, (q.1 as f64 - s * dy) as i32);
        let p1 = Point::new((q.0 as f64 + s * dx) as i32, (q.1 as f64 + s * dy) as i32);
        let vis: Vec<Point> = line_points_clipped(p0, p1, bounds).collect();
        if vis.len() > 1 {
            near.push((vis[0], *vis.last().unwrap()));
            far.push((p0, p1));
        }
    }
    let pixels: u64 = far
        .iter()
        .map(|&(a, b)| line_points_clipped(a, b, bounds).count() as u64)
        .sum();
    let color = Rgba8::rgb(10, 120, 40);
    let mut g = c.benchmark_group("clipped_lines");
    g.throughput(Throughput::Elements(pixels));
    g.sample_size(20);
    let mut canvas = Canvas::new(SIZE, SIZE).unwrap();
    for (name, set) in [
        ("scanray endpoints ±1e9", &far),
        ("scanray visible endpoints", &near),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                for &(p0, p1) in set.iter() {
                    canvas.draw_line(p0, p1, color);
                }
                black_box(canvas.data()[0]);
            })
        });
    }
    let mut pixmap = tiny_skia::Pixmap::new(SIZE, SIZE).unwrap();
    let (paint, stroke) = hairline([10, 120, 40]);
    let ts_far = skia_segments(&far);
    g.bench_function("tiny-skia hairline endpoints ±1e9", |b| {
        b.iter(|| skia_strokes(&mut pixmap, &ts_far, &paint, &stroke))
    });
    g.finish();
}

fn bench_circles(c: &mut Criterion) {
    let mut rng = Pcg64::seed_from_u64(3);
    let circles: Vec<(Point, u32)> = (0..500)
        .map(|_| {
            (
                Point::new(rng.gen_range(0..SIZE as i32), rng.gen_range(0..SIZE as i32)),
                rng.gen_range(1..400u32),
            )
        })
        .collect();
    let bounds = Rect::from_size(SIZE, SIZE);
    let pixels: u64 = circles
        .iter()
        .map(|&(c, r)| circle_points_clipped(c, r, bounds).count() as u64)
        .sum();
    let color = Rgba8::rgb(20, 40, 200);
    let mut g = c.benchmark_group("circles");
    g.throughput(Throughput::Elements(pixels));
    g.sample_size(20);

    let mut canvas = Canvas::new(SIZE, SIZE).unwrap();
    g.bench_function("scanray", |b| {
        b.iter(|| {
            for &(c, r) in &circles {
                canvas.draw_circle(c, r, color);
            }
            black_box(canvas.data()[0]);
        })
    });

    let mut pixmap = tiny_skia::Pixmap::new(SIZE, SIZE).unwrap();
    let (paint, stroke) = hairline([20, 40, 200]);
    let ts_paths: Vec<tiny_skia::Path> = circles
        .iter()
        .map(|&(c, r)| {
            tiny_skia::PathBuilder::from_circle(c.x as f32 + 0.5, c.y as f32 + 0.5, r as f32)
                .unwrap()
        })
        .collect();
    g.bench_function("tiny-skia hairline", |b| {
        b.iter(|| skia_strokes(&mut pixmap, &ts_paths, &paint, &stroke))
    });

    let mut fb = Framebuffer {
        px: vec![0; (SIZE * SIZE) as usize],
    };
    let style = PrimitiveStyle::with_stroke(Rgb888::new(20, 40, 200), 1);
    g.bench_function("embedded-graphics", |b| {
        b.iter(|| {
            for &(c, r) in &circles {
                Circle::with_center(EgPoint::new(c.x, c.y), 2 * r + 1)
                    .into_styled(style)
                    .draw(&mut fb)
                    .unwrap();
            }
            black_box(fb.px[0]);
        })
    });
    g.finish();
}

criterion_group!(benches, bench_lines, bench_clipped, bench_circles);
criterion_main!(benches);
