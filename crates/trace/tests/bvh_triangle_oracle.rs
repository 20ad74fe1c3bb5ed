//! The f32 watertight triangle test against an f64 Möller–Trumbore reference: same
//! verdict wherever the hit is not within 1e-4 (barycentric) of an edge, where f64 is
//! unambiguous; `t` within 1e-5 relative. (Packets of eight are checked against the scalar
//! kernel by the crate's unit tests.)

use scanray_testkit::bvh as support;

use scanray_trace::{intersect_triangle32, RayPre};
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
        let got = intersect_triangle32(&RayPre::new(o, d), a, b, c, 0.0, f32::INFINITY);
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
