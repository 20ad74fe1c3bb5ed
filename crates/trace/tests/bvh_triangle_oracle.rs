//! The f32 watertight triangle test against an f64 Möller–Trumbore reference: same
//! verdict wherever the hit is not within 1e-4 (barycentric) of an edge, where f64 is
//! unambiguous; `t` within 1e-5 relative. Packets of eight agree with the scalar kernel.

mod support;

use rand::Rng;
use scanray_trace::accel::simd::Scalar8;
use scanray_trace::accel::triangle::{intersect_triangle, RayPre, Tri8};
use support::*;

fn moller(
    o: [f64; 3],
    d: [f64; 3],
    a: [f64; 3],
    b: [f64; 3],
    c: [f64; 3],
) -> Option<(f64, f64, f64)> {
    let sub = |p: [f64; 3], q: [f64; 3]| [p[0] - q[0], p[1] - q[1], p[2] - q[2]];
    let cross = |p: [f64; 3], q: [f64; 3]| {
        [
            p[1] * q[2] - p[2] * q[1],
            p[2] * q[0] - p[0] * q[2],
            p[0] * q[1] - p[1] * q[0],
        ]
    };
    let dot = |p: [f64; 3], q: [f64; 3]| p[0] * q[0] + p[1] * q[1] + p[2] * q[2];
    let (e1, e2) = (sub(b, a), sub(c, a));
    let p = cross(d, e2);
    let det = dot(e1, p);
    if det == 0.0 {
        return None;
    }
    let s = sub(o, a);
    let u = dot(s, p) / det;
    let q = cross(s, e1);
    let v = dot(d, q) / det;
    Some((dot(e2, q) / det, u, v))
}

#[test]
fn agrees_with_f64_reference_away_from_edges() {
    let mut r = rng(21);
    let mut compared = 0;
    for _ in 0..200_000 {
        let [a, b, c] = [0; 3].map(|_| point(&mut r, -1.0, 1.0));
        let o = point(&mut r, -3.0, 3.0);
        let target = point(&mut r, -1.0, 1.0);
        let d = [target[0] - o[0], target[1] - o[1], target[2] - o[2]];
        let f = |p: [f32; 3]| p.map(f64::from);
        let want = moller(f(o), f(d), f(a), f(b), f(c));
        let got = intersect_triangle(&RayPre::new(o, d), a, b, c, 0.0, f32::INFINITY);
        let Some((t, u, v)) = want else { continue };
        let margin = u.min(v).min(1.0 - u - v).abs();
        if margin < 1e-4 || t.abs() < 1e-4 {
            continue;
        }
        compared += 1;
        let inside = u > 0.0 && v > 0.0 && u + v < 1.0 && t > 0.0;
        assert_eq!(got.is_some(), inside, "{a:?} {b:?} {c:?} o={o:?} d={d:?}");
        if let Some(h) = got {
            assert!(
                (f64::from(h.t) - t).abs() <= 1e-5 * t.abs().max(1.0),
                "t {} vs {t}",
                h.t
            );
            assert!((f64::from(h.u) - u).abs() < 1e-4 && (f64::from(h.v) - v).abs() < 1e-4);
        }
    }
    assert!(compared > 150_000);
}

#[test]
fn eight_wide_packets_equal_scalar_kernel() {
    // Lanes hit at vertices and edges (the f64 fallback), t ranges that cut hits, and
    // partly filled packets (unused lanes repeat lane 0: they report exactly lane 0's
    // result, which the traversal's strict `t < t_max` makes lose the tie to lane 0).
    // The AVX2 form of the same kernel is compared bit for bit with this scalar one by the
    // BVH tests (`intersect1` against `intersect1_scalar`).
    let mut r = rng(23);
    let mut hits = 0;
    for _ in 0..50_000 {
        let n = r.gen_range(1..=8);
        let tris: Vec<([[f32; 3]; 3], u32)> = (0..n)
            .map(|i| ([0; 3].map(|_| point(&mut r, -1.0, 1.0)), 10 + i as u32))
            .collect();
        let p = Tri8::pack(&tris);
        let o = point(&mut r, -2.0, 2.0);
        let mut d = point(&mut r, -1.0, 1.0);
        if r.gen_bool(0.2) {
            let t = tris[r.gen_range(0..n)].0;
            let (i, j) = (r.gen_range(0..3), r.gen_range(0..3));
            let v = [0, 1, 2].map(|a| (t[i][a] + t[j][a]) * 0.5);
            d = [v[0] - o[0], v[1] - o[1], v[2] - o[2]];
        }
        let pre = RayPre::new(o, d);
        let (t_min, t_max) = if r.gen_bool(0.5) {
            (0.0, f32::INFINITY)
        } else {
            (0.3, r.gen_range(0.3..3.0))
        };
        let (mask, ts, us, vs) = p.intersect::<Scalar8>(&pre, t_min, t_max);
        for lane in n..8 {
            assert_eq!(p.prim[lane], u32::MAX);
            assert_eq!(mask >> lane & 1, mask & 1, "unused lane {lane}");
            if mask & 1 != 0 {
                assert_eq!((ts[lane], us[lane], vs[lane]), (ts[0], us[0], vs[0]));
            }
        }
        for (lane, (tri, id)) in tris.iter().enumerate() {
            assert_eq!(p.prim[lane], *id);
            let want = intersect_triangle(&pre, tri[0], tri[1], tri[2], t_min, t_max);
            assert_eq!(mask & (1 << lane) != 0, want.is_some(), "lane {lane}");
            if let Some(h) = want {
                hits += 1;
                assert_eq!((ts[lane], us[lane], vs[lane]), (h.t, h.u, h.v));
            }
        }
    }
    assert!(hits > 5_000, "too few hits ({hits})");
}
