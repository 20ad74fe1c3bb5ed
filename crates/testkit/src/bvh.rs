//! Shared helpers of the BVH tests: seeded meshes and rays, and the brute-force oracle.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_trace::{intersect_triangle32, RayPre};
use scanray_trace::{Hit32, Ray32};
use std::collections::HashMap;

/// A seeded generator.
pub fn rng(seed: u64) -> Pcg64 {
    Pcg64::seed_from_u64(seed)
}

/// A random point in `[lo, hi]³`.
pub fn point(r: &mut Pcg64, lo: f32, hi: f32) -> [f32; 3] {
    [
        r.gen_range(lo..hi),
        r.gen_range(lo..hi),
        r.gen_range(lo..hi),
    ]
}

/// A triangle soup of `n` triangles of mixed sizes inside `[-1, 1]³`.
pub fn soup(seed: u64, n: usize) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let mut r = rng(seed);
    let mut pos = Vec::new();
    let mut idx = Vec::new();
    for i in 0..n {
        let c = point(&mut r, -1.0, 1.0);
        let s: f32 = if i % 17 == 0 {
            0.8
        } else {
            r.gen_range(0.01..0.2)
        };
        for _ in 0..3 {
            let d = point(&mut r, -s, s);
            pos.push([c[0] + d[0], c[1] + d[1], c[2] + d[2]]);
        }
        idx.push([3 * i as u32, 3 * i as u32 + 1, 3 * i as u32 + 2]);
    }
    (pos, idx)
}

/// A closed icosphere of radius 1 with `level` subdivisions (20·4^level triangles), welded.
pub fn icosphere(level: u32) -> (Vec<[f32; 3]>, Vec<[u32; 3]>) {
    let t = (1.0 + 5f64.sqrt()) / 2.0;
    let mut v: Vec<[f64; 3]> = [
        [-1., t, 0.],
        [1., t, 0.],
        [-1., -t, 0.],
        [1., -t, 0.],
        [0., -1., t],
        [0., 1., t],
        [0., -1., -t],
        [0., 1., -t],
        [t, 0., -1.],
        [t, 0., 1.],
        [-t, 0., -1.],
        [-t, 0., 1.],
    ]
    .to_vec();
    let mut f: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..level {
        let mut mid: HashMap<(u32, u32), u32> = HashMap::new();
        let mut nf = Vec::new();
        for [a, b, c] in f {
            let mut m = |x: u32, y: u32| {
                *mid.entry((x.min(y), x.max(y))).or_insert_with(|| {
                    let (p, q) = (v[x as usize], v[y as usize]);
                    v.push([(p[0] + q[0]) / 2., (p[1] + q[1]) / 2., (p[2] + q[2]) / 2.]);
                    (v.len() - 1) as u32
                })
            };
            let (ab, bc, ca) = (m(a, b), m(b, c), m(c, a));
            nf.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
        }
        f = nf;
    }
    let pos = v
        .iter()
        .map(|p| {
            let l = (p[0] * p[0] + p[1] * p[1] + p[2] * p[2]).sqrt();
            [(p[0] / l) as f32, (p[1] / l) as f32, (p[2] / l) as f32]
        })
        .collect();
    (pos, f)
}

/// Seeded rays: origins in `[-2, 2]³`, directions uniform-ish, a fraction aimed at the
/// mesh's vertices, some with finite `(t_min, t_max)` intervals.
pub fn rays(seed: u64, n: usize, pos: &[[f32; 3]]) -> Vec<Ray32> {
    let mut r = rng(seed);
    (0..n)
        .map(|i| {
            let o = point(&mut r, -2.0, 2.0);
            let d = if i % 3 == 0 && !pos.is_empty() {
                let p = pos[r.gen_range(0..pos.len())];
                [p[0] - o[0], p[1] - o[1], p[2] - o[2]]
            } else {
                point(&mut r, -1.0, 1.0)
            };
            if i % 5 == 0 {
                let a: f32 = r.gen_range(0.0..1.0);
                Ray32::with_range(o, d, a, a + r.gen_range(0.0..3.0))
            } else {
                Ray32::new(o, d)
            }
        })
        .collect()
}

/// The oracle: every triangle in index order with the scalar watertight test, keeping the
/// first of the least `t`.
pub fn brute(pos: &[[f32; 3]], idx: &[[u32; 3]], ray: &Ray32) -> Hit32 {
    let mut best = Hit32::MISS;
    if !ray.dir.iter().any(|&c| c != 0.0) {
        return best;
    }
    let pre = RayPre::new(ray.origin, ray.dir);
    let mut t_max = ray.t_max;
    for (i, t) in idx.iter().enumerate() {
        let [a, b, c] = t.map(|k| pos[k as usize]);
        if let Some(h) = intersect_triangle32(&pre, a, b, c, ray.t_min, t_max) {
            t_max = h.t;
            best = Hit32 {
                t: h.t,
                prim: i as u32,
                u: h.u,
                v: h.v,
            };
        }
    }
    best
}

/// The `t` at which triangle `prim` alone is hit (None if it is not).
pub fn t_of(pos: &[[f32; 3]], idx: &[[u32; 3]], ray: &Ray32, prim: u32) -> Option<f32> {
    let pre = RayPre::new(ray.origin, ray.dir);
    let [a, b, c] = idx[prim as usize].map(|k| pos[k as usize]);
    intersect_triangle32(&pre, a, b, c, ray.t_min, ray.t_max).map(|h| h.t)
}
