//! Independent oracles for the polygon fill tests: exact rational point-in-polygon on the
//! snapped vertices (i128 cross products), and per-pixel exact areas by polygon clipping
//! and by slab integration. Shared by `polygon_*.rs` and `coverage_*.rs`.
#![allow(dead_code)]

use rand::Rng;
use rand_pcg::Pcg64;
use scanray_raster::{FillRule, Rect};

/// A coordinate on a coarse grid (many equal crossings and shared rows), on a 1/256 tie, or
/// anywhere in `[lo, hi)`.
pub fn tie_coord(rng: &mut Pcg64, lo: f64, hi: f64) -> f64 {
    match rng.gen_range(0..4) {
        0 => (rng.gen_range(lo..hi) * 2.0).round() / 2.0,
        1 => (rng.gen_range(lo..hi) * 256.0).round() / 256.0 + 0.5 / 256.0,
        _ => rng.gen_range(lo..hi),
    }
}

/// One to three random contours of `edges` vertices each, in [−20, 100) × [−10, 90), with
/// ties ([`tie_coord`]).
pub fn random_contours(
    rng: &mut Pcg64,
    edges: std::ops::RangeInclusive<usize>,
) -> Vec<Vec<[f64; 2]>> {
    let nc = rng.gen_range(1..=3);
    (0..nc)
        .map(|_| {
            let n = rng.gen_range(edges.clone());
            (0..n)
                .map(|_| [tie_coord(rng, -20.0, 100.0), tie_coord(rng, -10.0, 90.0)])
                .collect()
        })
        .collect()
}

/// Clips for [`random_contours`]: the whole polygon, and clips that cut it on every side.
pub fn cutting_clips(rng: &mut Pcg64) -> [Rect; 3] {
    [
        Rect::new(-24, -12, 104, 92),
        Rect::new(10, 5, 60, 70),
        Rect::new(
            rng.gen_range(-5..40),
            rng.gen_range(-5..40),
            rng.gen_range(41..90),
            rng.gen_range(41..90),
        ),
    ]
}

/// round(v·256), ties away from zero.
pub fn snap(v: f64) -> i64 {
    (v * 256.0).round() as i64
}

pub fn snapped(contours: &[Vec<[f64; 2]>]) -> Vec<Vec<(i64, i64)>> {
    contours
        .iter()
        .map(|c| c.iter().map(|p| (snap(p[0]), snap(p[1]))).collect())
        .collect()
}

/// Winding number of pixel centre (x, y) by the sampling rule of docs/raster-fill.md, on snapped vertices, exactly.
pub fn winding_at(sc: &[Vec<(i64, i64)>], x: i64, y: i64) -> i64 {
    let (px, py) = (x as i128 * 256, y as i128 * 256);
    let mut w = 0i64;
    for c in sc {
        if c.len() < 3 {
            continue;
        }
        for i in 0..c.len() {
            let a = c[i];
            let b = c[(i + 1) % c.len()];
            let (ax, ay, bx, by) = (a.0 as i128, a.1 as i128, b.0 as i128, b.1 as i128);
            if ay == by {
                continue;
            }
            if !(ay.min(by) <= py && py < ay.max(by)) {
                continue;
            }
            // x_e <= px  <=>  (ax − px)(by − ay) + (py − ay)(bx − ax) <= 0 for by > ay.
            let mut s = (ax - px) * (by - ay) + (py - ay) * (bx - ax);
            if by < ay {
                s = -s;
            }
            if s <= 0 {
                w += if by > ay { 1 } else { -1 };
            }
        }
    }
    w
}

pub fn inside(sc: &[Vec<(i64, i64)>], rule: FillRule, x: i64, y: i64) -> bool {
    let w = winding_at(sc, x, y);
    match rule {
        FillRule::EvenOdd => w.rem_euclid(2) == 1,
        FillRule::NonZero => w != 0,
    }
}

/// Every quadrilateral (simple, bow-tie or degenerate) with its corners on the lattice
/// `coords × coords`, in every order: `coords.len()^8` polygons.
pub fn lattice_quads(coords: &[f64]) -> Vec<Vec<Vec<[f64; 2]>>> {
    let pts: Vec<[f64; 2]> = coords
        .iter()
        .flat_map(|&x| coords.iter().map(move |&y| [x, y]))
        .collect();
    let mut out = Vec::with_capacity(pts.len().pow(4));
    for a in &pts {
        for b in &pts {
            for c in &pts {
                for d in &pts {
                    out.push(vec![vec![*a, *b, *c, *d]]);
                }
            }
        }
    }
    out
}

/// Supersampling's oracle: the fraction of pixel (x, y)'s n×n samples inside the polygon,
/// for every pixel of `clip`, row-major. Sample (i, j) is the polygon mapped by
/// p ↦ n·p + (n−1)/2 tested at the integer point (n·x + i, n·y + j).
#[allow(dead_code)]
pub fn supersampled(c: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect, n: i64) -> Vec<f32> {
    let k = n as f64;
    let scaled: Vec<Vec<[f64; 2]>> = c
        .iter()
        .map(|v| {
            v.iter()
                .map(|p| [p[0] * k + (k - 1.0) / 2.0, p[1] * k + (k - 1.0) / 2.0])
                .collect()
        })
        .collect();
    let sc = snapped(&scaled);
    let mut out = Vec::new();
    for y in clip.y0 as i64..clip.y1 as i64 {
        for x in clip.x0 as i64..clip.x1 as i64 {
            let mut cnt = 0u32;
            for j in 0..n {
                for i in 0..n {
                    cnt += inside(&sc, rule, n * x + i, n * y + j) as u32;
                }
            }
            out.push(cnt as f32 / (n * n) as f32);
        }
    }
    out
}

/// The oracle's inside mask over `clip`, row-major.
pub fn oracle_mask(contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) -> Vec<bool> {
    let sc = snapped(contours);
    let mut m = Vec::new();
    for y in clip.y0..clip.y1 {
        for x in clip.x0..clip.x1 {
            m.push(inside(&sc, rule, x as i64, y as i64));
        }
    }
    m
}

/// The spans rasterised into a mask over `clip`, checking that spans are sorted, in the
/// clip, non-empty, non-overlapping and maximal.
pub fn spans_mask(spans: &[scanray_raster::Span], clip: Rect) -> Vec<bool> {
    let w = clip.width() as usize;
    let mut m = vec![false; w * clip.height() as usize];
    for (i, s) in spans.iter().enumerate() {
        assert!(s.x0 < s.x1, "empty span {s:?}");
        assert!(
            s.y >= clip.y0 && s.y < clip.y1 && s.x0 >= clip.x0 && s.x1 <= clip.x1,
            "{s:?} outside {clip:?}"
        );
        if i > 0 {
            let p = spans[i - 1];
            assert!(
                (p.y, p.x1) < (s.y, s.x0),
                "spans {p:?} and {s:?} overlap, touch or are unsorted"
            );
        }
        for x in s.x0..s.x1 {
            m[(s.y - clip.y0) as usize * w + (x - clip.x0) as usize] = true;
        }
    }
    m
}

/// Panics, naming the first differing pixel, unless `spans` (checked by [`spans_mask`]) fill
/// exactly the oracle's inside pixels of `contours` under `rule` over `clip`.
#[track_caller]
pub fn assert_spans_match_oracle(
    spans: &[scanray_raster::Span],
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) {
    assert_mask_matches_oracle(&spans_mask(spans, clip), contours, rule, clip);
}

/// Panics, naming the first differing pixel, unless the mask `got` over `clip` is exactly the
/// oracle's inside pixels of `contours` under `rule`.
#[track_caller]
pub fn assert_mask_matches_oracle(
    got: &[bool],
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) {
    let want = oracle_mask(contours, rule, clip);
    if got != want {
        let w = clip.width() as usize;
        let i = got.iter().zip(&want).position(|(a, b)| a != b).unwrap();
        panic!(
            "{rule:?} mismatch at pixel ({}, {}): got {} want {}; contours {contours:?}",
            clip.x0 + (i % w) as i32,
            clip.y0 + (i / w) as i32,
            got[i],
            want[i]
        );
    }
}

/// Sutherland–Hodgman: clip a polygon (f64) against the axis box, returning its signed
/// area inside the box.
pub fn clipped_signed_area(poly: &[(f64, f64)], x0: f64, y0: f64, x1: f64, y1: f64) -> f64 {
    let mut p: Vec<(f64, f64)> = poly.to_vec();
    // Each half-plane as (inside test value): v(pt) >= 0 inside.
    let planes: [(f64, f64, f64); 4] = [
        (1.0, 0.0, -x0),
        (-1.0, 0.0, x1),
        (0.0, 1.0, -y0),
        (0.0, -1.0, y1),
    ];
    for (a, b, c) in planes {
        if p.is_empty() {
            break;
        }
        let mut q = Vec::new();
        let v = |pt: (f64, f64)| a * pt.0 + b * pt.1 + c;
        for i in 0..p.len() {
            let cur = p[i];
            let nxt = p[(i + 1) % p.len()];
            let (vc, vn) = (v(cur), v(nxt));
            if vc >= 0.0 {
                q.push(cur);
            }
            if (vc >= 0.0) != (vn >= 0.0) {
                let t = vc / (vc - vn);
                q.push((cur.0 + (nxt.0 - cur.0) * t, cur.1 + (nxt.1 - cur.1) * t));
            }
        }
        p = q;
    }
    let mut a = 0.0;
    for i in 0..p.len() {
        let (u, w) = (p[i], p[(i + 1) % p.len()]);
        a += u.0 * w.1 - w.0 * u.1;
    }
    a / 2.0
}

/// Per-pixel signed-area sum over contours (∫ winding over the pixel), by Sutherland–Hodgman.
/// Equals the inside area for polygons whose winding is everywhere 0 or +1 (or 0 or −1).
pub fn sh_coverage(contours: &[Vec<[f64; 2]>], clip: Rect) -> Vec<f64> {
    let sc = snapped(contours);
    let polys: Vec<Vec<(f64, f64)>> = sc
        .iter()
        .map(|c| {
            c.iter()
                .map(|&(x, y)| (x as f64 / 256.0, y as f64 / 256.0))
                .collect()
        })
        .collect();
    let mut out = Vec::new();
    for y in clip.y0..clip.y1 {
        for x in clip.x0..clip.x1 {
            let (fx, fy) = (x as f64, y as f64);
            let mut a = 0.0;
            for p in &polys {
                if p.len() >= 3 {
                    // y grows down: a positive (clockwise on screen) winding is +signed area here.
                    a += clipped_signed_area(p, fx - 0.5, fy - 0.5, fx + 0.5, fy + 0.5);
                }
            }
            out.push(a.abs());
        }
    }
    out
}

/// Exact inside area of each pixel under `rule` by slab integration: the pixel is cut in y
/// at every vertex y and every pairwise edge crossing y; inside a slab the inside length
/// of a horizontal line is linear in y, so the midpoint rule is exact. The inside length
/// at a y is found directly from the sorted crossings and the fill rule.
pub fn slab_coverage(contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) -> Vec<f64> {
    let sc = snapped(contours);
    let mut edges = Vec::new();
    for c in &sc {
        if c.len() < 3 {
            continue;
        }
        for i in 0..c.len() {
            let a = c[i];
            let b = c[(i + 1) % c.len()];
            if a.1 != b.1 {
                edges.push((
                    a.0 as f64 / 256.0,
                    a.1 as f64 / 256.0,
                    b.0 as f64 / 256.0,
                    b.1 as f64 / 256.0,
                ));
            }
        }
    }
    // Global event ys: vertices and pairwise crossings.
    let mut ys: Vec<f64> = Vec::new();
    for e in &edges {
        ys.push(e.1);
        ys.push(e.3);
    }
    for i in 0..edges.len() {
        for j in i + 1..edges.len() {
            if let Some(y) = cross_y(edges[i], edges[j]) {
                ys.push(y);
            }
        }
    }
    let mut out = Vec::new();
    for y in clip.y0..clip.y1 {
        let (t, b) = (y as f64 - 0.5, y as f64 + 0.5);
        let mut cuts: Vec<f64> = ys.iter().copied().filter(|&v| v > t && v < b).collect();
        cuts.push(t);
        cuts.push(b);
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        for x in clip.x0..clip.x1 {
            let (l, r) = (x as f64 - 0.5, x as f64 + 0.5);
            // The inside length within [l, r] also kinks where an edge crosses x = l or r.
            let mut cuts = cuts.clone();
            for &(ax, ay, bx, by) in &edges {
                for xv in [l, r] {
                    if (ax - xv) * (bx - xv) < 0.0 {
                        let yv = ay + (xv - ax) * (by - ay) / (bx - ax);
                        if yv > t && yv < b {
                            cuts.push(yv);
                        }
                    }
                }
            }
            cuts.sort_by(f64::total_cmp);
            let mut a = 0.0;
            for k in 0..cuts.len() - 1 {
                let ym = 0.5 * (cuts[k] + cuts[k + 1]);
                a += (cuts[k + 1] - cuts[k]) * inside_length(&edges, rule, ym, l, r);
            }
            out.push(a);
        }
    }
    out
}

fn cross_y(p: (f64, f64, f64, f64), q: (f64, f64, f64, f64)) -> Option<f64> {
    let (d1x, d1y) = (p.2 - p.0, p.3 - p.1);
    let (d2x, d2y) = (q.2 - q.0, q.3 - q.1);
    let den = d1x * d2y - d1y * d2x;
    if den == 0.0 {
        return None;
    }
    let t = ((q.0 - p.0) * d2y - (q.1 - p.1) * d2x) / den;
    let u = ((q.0 - p.0) * d1y - (q.1 - p.1) * d1x) / den;
    if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
        Some(p.1 + t * d1y)
    } else {
        None
    }
}

fn inside_length(edges: &[(f64, f64, f64, f64)], rule: FillRule, y: f64, l: f64, r: f64) -> f64 {
    let mut xs: Vec<(f64, i64)> = Vec::new();
    for &(ax, ay, bx, by) in edges {
        if y > ay.min(by) && y < ay.max(by) {
            let x = ax + (y - ay) * (bx - ax) / (by - ay);
            xs.push((x, if by > ay { 1 } else { -1 }));
        }
    }
    xs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut w = 0;
    let mut len = 0.0;
    for i in 0..xs.len() {
        w += xs[i].1;
        let ins = match rule {
            FillRule::EvenOdd => w.rem_euclid(2) == 1,
            FillRule::NonZero => w != 0,
        };
        if ins && i + 1 < xs.len() {
            let a = xs[i].0.max(l);
            let b = xs[i + 1].0.min(r);
            if b > a {
                len += b - a;
            }
        }
    }
    len
}
