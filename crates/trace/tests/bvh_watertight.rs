//! Watertightness: rays aimed exactly at the vertices and edge midpoints of closed meshes,
//! from inside, must hit (a closed surface surrounds the origin): 0 leaks out of > 100k.
//! From outside, rays aimed at a vertex must hit at or before it.

use scanray_testkit::bvh as support;

use rand::Rng;
use scanray_trace::{Accel, Ray32};
use support::*;

fn targets(pos: &[[f32; 3]], idx: &[[u32; 3]]) -> Vec<[f32; 3]> {
    let mut t: Vec<[f32; 3]> = pos.to_vec();
    for tri in idx {
        for e in 0..3 {
            let (a, b) = (pos[tri[e] as usize], pos[tri[(e + 1) % 3] as usize]);
            t.push([
                (a[0] + b[0]) * 0.5,
                (a[1] + b[1]) * 0.5,
                (a[2] + b[2]) * 0.5,
            ]);
        }
    }
    t
}

/// Fires rays from each of `origins` at every target; returns (rays, leaks).
fn leaks(accel: &Accel, origins: &[[f32; 3]], targets: &[[f32; 3]]) -> (usize, usize) {
    let rays: Vec<Ray32> = origins
        .iter()
        .flat_map(|o| {
            targets
                .iter()
                .map(move |p| Ray32::new(*o, [p[0] - o[0], p[1] - o[1], p[2] - o[2]]))
        })
        .collect();
    let hits = accel.intersect(&rays);
    let occluded = accel.occluded(&rays);
    let leaks = hits
        .iter()
        .zip(&occluded)
        .filter(|(h, o)| !h.is_hit() || !**o)
        .count();
    (rays.len(), leaks)
}

#[test]
fn icosphere_has_no_leaks() {
    let (pos, idx) = icosphere(3); // 1280 triangles, 642 vertices, 3840 edge-midpoint rays per origin
    let accel = Accel::build(&pos, &idx).unwrap();
    let t = targets(&pos, &idx);
    let mut r = rng(11);
    let mut origins = vec![[0.0, 0.0, 0.0], [1e-3, -2e-3, 5e-4]];
    while origins.len() < 24 {
        origins.push(point(&mut r, -0.6, 0.6));
    }
    let (n, l) = leaks(&accel, &origins, &t);
    assert!(n >= 100_000, "{n}");
    assert_eq!(l, 0, "{l} of {n} rays leaked");
    // From outside, aimed at vertices within 30° of the vertex normal (so the ray truly
    // enters the convex polyhedron there, rather than grazing it): each hits at or before
    // the vertex (t <= 1).
    for k in 0..20_000 {
        let p = pos[r.gen_range(0..pos.len())];
        let j = point(&mut r, -0.25, 0.25);
        let o = [3.0 * p[0] + j[0], 3.0 * p[1] + j[1], 3.0 * p[2] + j[2]];
        let h = accel.intersect1(&Ray32::new(o, [p[0] - o[0], p[1] - o[1], p[2] - o[2]]));
        assert!(h.is_hit() && h.t <= 1.0 + 1e-5, "ray {k}: {h:?}");
    }
}

#[test]
fn cube_file_has_no_leaks() {
    // tinyobjloader's cube.obj (closed, 12 triangles, [0,2]³), copied into the repo.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../mesh/tests/data/cube.obj");
    let m = scanray_mesh::load_obj(path).unwrap();
    let accel = Accel::build(&m.positions, &m.indices).unwrap();
    let mut t = targets(&m.positions, &m.indices);
    // Also the face centres and points on the diagonals (shared by two triangles).
    let mut r = rng(12);
    for tri in &m.indices {
        let [a, _, c] = tri.map(|k| m.positions[k as usize]);
        for _ in 0..20 {
            let s: f32 = r.gen_range(0.0..1.0);
            t.push([
                a[0] + s * (c[0] - a[0]),
                a[1] + s * (c[1] - a[1]),
                a[2] + s * (c[2] - a[2]),
            ]);
        }
    }
    let origins: Vec<[f32; 3]> = (0..400).map(|_| point(&mut r, 0.05, 1.95)).collect();
    let (n, l) = leaks(&accel, &origins, &t);
    assert!(n >= 100_000, "{n}");
    assert_eq!(l, 0, "{l} of {n} rays leaked");
}
