//! Tiling: polygons that tile a region fill each of its pixels exactly once, and their
//! exact coverages sum to 1. Random jittered grids (quads and their triangulations) and
//! fans around random interior points, with vertices on ties of the 1/256 grid.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_coverage, polygon_spans, FillRule, Rect};

const N: usize = 6;

/// A (N+1)² grid of vertices over [−2, 30]², interior points jittered, borders straight.
fn jittered_grid(rng: &mut Pcg64) -> Vec<Vec<[f64; 2]>> {
    let step = 32.0 / N as f64;
    (0..=N)
        .map(|j| {
            (0..=N)
                .map(|i| {
                    let mut p = [-2.0 + i as f64 * step, -2.0 + j as f64 * step];
                    if i > 0 && i < N {
                        p[0] += jitter(rng, step);
                    }
                    if j > 0 && j < N {
                        p[1] += jitter(rng, step);
                    }
                    p
                })
                .collect()
        })
        .collect()
}

/// A jitter that often lands on pixel centres and half-way ties.
fn jitter(rng: &mut Pcg64, step: f64) -> f64 {
    match rng.gen_range(0..3) {
        0 => (rng.gen_range(-1.0..1.0) * step * 0.35).round(),
        1 => ((rng.gen_range(-1.0..1.0) * step * 0.35) * 2.0).round() / 2.0 + 0.5 / 256.0,
        _ => rng.gen_range(-1.0..1.0) * step * 0.35,
    }
}

fn tiles(rng: &mut Pcg64) -> Vec<Vec<[f64; 2]>> {
    let g = jittered_grid(rng);
    let mut out = Vec::new();
    for j in 0..N {
        for i in 0..N {
            let (a, b, c, d) = (g[j][i], g[j][i + 1], g[j + 1][i + 1], g[j + 1][i]);
            // A quad of the jittered grid is simple but may be concave: a diagonal is
            // usable only when the other two vertices lie on opposite sides of it.
            let side = |p: [f64; 2], q: [f64; 2], r: [f64; 2]| {
                (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
            };
            let ac_ok = side(a, c, b) * side(a, c, d) < 0.0;
            let bd_ok = side(b, d, a) * side(b, d, c) < 0.0;
            match rng.gen_range(0..3) {
                1 if ac_ok => {
                    out.push(vec![a, b, c]);
                    out.push(vec![a, c, d]);
                }
                2 if bd_ok => {
                    // Opposite orientation for one of the pair: winding sign is irrelevant.
                    out.push(vec![a, d, b]);
                    out.push(vec![b, d, c]);
                }
                _ => out.push(vec![a, b, c, d]),
            }
        }
    }
    out
}

fn check_exactly_once(tiles: &[Vec<[f64; 2]>], clip: Rect, rule: FillRule) {
    let w = clip.width() as usize;
    let mut count = vec![0u32; w * clip.height() as usize];
    for t in tiles {
        for s in polygon_spans(std::slice::from_ref(t), rule, clip).unwrap() {
            for x in s.x0..s.x1 {
                count[(s.y - clip.y0) as usize * w + (x - clip.x0) as usize] += 1;
            }
        }
    }
    for (i, &c) in count.iter().enumerate() {
        assert_eq!(c, 1, "pixel ({}, {}) filled {c} times", i % w, i / w);
    }
}

#[test]
fn grids_and_triangulations_fill_each_pixel_once() {
    let mut rng = Pcg64::seed_from_u64(41);
    // The tiles cover [−2, 30]²; pixel centres 0..29 lie strictly inside... and the
    // half-open rule makes centres on the outer border at −2 belong to it too.
    let clip = Rect::new(-2, -2, 30, 30);
    for _ in 0..60 {
        let t = tiles(&mut rng);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            check_exactly_once(&t, clip, rule);
        }
    }
}

#[test]
fn fans_fill_each_pixel_once() {
    let mut rng = Pcg64::seed_from_u64(42);
    let clip = Rect::new(0, 0, 24, 24);
    for _ in 0..100 {
        // Fan around an interior point of the square [0, 24]² (border vertices on it).
        let c = [
            rng.gen_range(4..20) as f64 + 0.5 * rng.gen_range(0..2) as f64,
            rng.gen_range(3.0..21.0),
        ];
        let mut border = vec![[0.0, 0.0]];
        for _ in 0..rng.gen_range(0..4) {
            border.push([rng.gen_range(1..24) as f64, 0.0]);
        }
        border.push([24.0, 0.0]);
        for _ in 0..rng.gen_range(0..4) {
            border.push([24.0, rng.gen_range(1.0..24.0)]);
        }
        border.push([24.0, 24.0]);
        border.push([0.0, 24.0]);
        border.sort_by(|a, b| {
            let ang = |p: &[f64; 2]| (p[1] - c[1]).atan2(p[0] - c[0]);
            ang(a).total_cmp(&ang(b))
        });
        border.dedup();
        let n = border.len();
        let fan: Vec<Vec<[f64; 2]>> = (0..n)
            .map(|i| vec![c, border[i], border[(i + 1) % n]])
            .collect();
        check_exactly_once(&fan, clip, FillRule::NonZero);
        // Their exact coverages sum to 1 over the whole square.
        let mut sum = vec![0.0f64; 24 * 24];
        for t in &fan {
            for (s, v) in sum
                .iter_mut()
                .zip(polygon_coverage(std::slice::from_ref(t), FillRule::NonZero, clip).unwrap())
            {
                *s += v as f64;
            }
        }
        // The square's border pixels are half covered (the square's edge is at the
        // centres 0 and 24), interior ones fully.
        for y in 0..24 {
            for x in 0..24 {
                let fx = if x == 0 { 0.5 } else { 1.0 };
                let fy = if y == 0 { 0.5 } else { 1.0 };
                let s = sum[y * 24 + x];
                assert!((s - fx * fy).abs() < 1e-5, "({x},{y}) sums to {s}");
            }
        }
    }
}
