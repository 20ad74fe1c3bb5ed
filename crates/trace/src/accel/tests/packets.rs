//! Packets of eight triangles ([`Tri8::intersect`]) against the scalar watertight kernel,
//! lane by lane and bit for bit.

use super::{point, rng};
use crate::accel::simd::Scalar8;
use crate::accel::triangle::{intersect_triangle, RayPre, Tri8};
use rand::Rng;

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
