//! Is the slab test conservative for every triangle the watertight kernel hits? A BVH can
//! only miss what brute force over the same kernel finds if the kernel accepts a ray that
//! the slab test (with Ize's `1 + 2·γ(3)` widening) says misses the triangle's own box; the
//! box-entry raise (`RayPre::hit_t`) already covers the other way in (a hit before its box).
//! The kernel accepts rays that pass within rounding of the triangle, so this can only be
//! a matter of a few ulps: the cases most likely to show it are searched here. Flat,
//! axis-aligned triangles (zero-thickness boxes) whose edges lie on the box's faces, rays
//! aimed a few ulps inside and outside an edge or a vertex, from near and far, steep and
//! grazing, at coordinate scales from 1e-30 to 1e30; then general triangles aimed at their
//! vertices. Each kernel hit must be inside the slab test of its own box, and the BVH
//! (a second, far triangle so that the root is a node) must return brute force's `t`.

use super::{point, rng};
use crate::accel::bvh8::{Node8, WIDTH};
use crate::accel::mesh::Accel;
use crate::accel::ray32::Ray32;
use crate::accel::simd::Scalar8;
use crate::accel::slab::{outward, TravRay};
use crate::accel::triangle::{intersect_triangle, RayPre};
use crate::robust::next_f32_up;
use rand::Rng;
use rand_pcg::Pcg64;

/// `x` moved by `k` ulps (toward +∞ for `k > 0`), through the bit pattern.
fn ulps(x: f32, k: i32) -> f32 {
    let mut y = x;
    for _ in 0..k.unsigned_abs() {
        y = if k > 0 {
            next_f32_up(y)
        } else {
            -next_f32_up(-y)
        };
    }
    y
}

/// A node whose lane 0 is the bounding box of `a, b, c` as the BVH stores it (exact f32
/// min/max moved outward, `slab::outward`) and whose other lanes are empty.
fn box_node(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> Node8 {
    let mut n = Node8 {
        b: [[f32::INFINITY; WIDTH]; 6],
        child: [0; WIDTH],
    };
    for k in 3..6 {
        n.b[k] = [f32::NEG_INFINITY; WIDTH];
    }
    let min = [0, 1, 2].map(|ax| a[ax].min(b[ax]).min(c[ax]));
    let max = [0, 1, 2].map(|ax| a[ax].max(b[ax]).max(c[ax]));
    let (min, max) = outward(min, max);
    for ax in 0..3 {
        n.b[ax][0] = min[ax];
        n.b[ax + 3][0] = max[ax];
    }
    n
}

/// A random scale `10^e` with `e` in `-30..=30`, weighted toward the ends and 1.
fn scale(r: &mut Pcg64) -> f32 {
    let e = *[-30, -20, -10, -5, -2, 0, 0, 0, 1, 3, 5, 10, 20, 30]
        .get(r.gen_range(0..14))
        .unwrap();
    10f32.powi(e)
}

/// A random direction; `grazing` keeps its `axis` component tiny relative to the others.
fn direction(r: &mut Pcg64, axis: usize, grazing: bool) -> [f32; 3] {
    let mut d = point(r, -1.0, 1.0);
    if grazing {
        d[axis] *= 10f32.powi(-r.gen_range(1..7));
    }
    if d == [0.0; 3] {
        d = [0.0, 0.0, 1.0];
    }
    d
}

struct Case {
    tri: [[f32; 3]; 3],
    ray: Ray32,
}

/// An axis-aligned right triangle in the plane `axis = c`: legs along the two other axes,
/// so two edges lie on faces of its box; the ray aims a few ulps inside or outside an edge
/// or vertex.
fn flat_case(r: &mut Pcg64) -> Case {
    let s = scale(r);
    let off = point(r, -1.0, 1.0).map(|x| x * s * 10f32.powi(r.gen_range(0..4)));
    let axis = r.gen_range(0..3);
    let (u, v) = ((axis + 1) % 3, (axis + 2) % 3);
    let (lu, lv) = (r.gen_range(0.1..1.0) * s, r.gen_range(0.1..1.0) * s);
    let a = off;
    let mut b = off;
    let mut c = off;
    b[u] += lu;
    c[v] += lv;
    if r.gen_bool(0.5) {
        // The right angle at b instead: edges a-b and b-c on box faces.
        c[u] += lu;
    }
    let tri = [a, b, c];
    // The target: a point of an edge (or a vertex), each in-plane coordinate moved by a
    // few ulps.
    let (i, j) = (r.gen_range(0..3), r.gen_range(0..3));
    let w: f32 = if r.gen_bool(0.3) { 0.0 } else { r.gen() };
    let mut q = [0.0f32; 3];
    for k in 0..3 {
        q[k] = tri[i][k] + (tri[j][k] - tri[i][k]) * w;
    }
    for k in [u, v] {
        q[k] = ulps(q[k], r.gen_range(-4..=4));
    }
    if r.gen_bool(0.2) {
        q[axis] = ulps(q[axis], r.gen_range(-2..=2));
    }
    let grazing = r.gen_bool(0.4);
    let d = direction(r, axis, grazing);
    let dist = s * 10f32.powi(r.gen_range(-2..7));
    let o = [0, 1, 2].map(|k| q[k] - d[k] * dist);
    Case {
        tri,
        ray: Ray32::new(o, [0, 1, 2].map(|k| q[k] - o[k])),
    }
}

/// A general triangle at a random scale, the ray aimed at a vertex or an edge point moved by
/// a few ulps.
fn general_case(r: &mut Pcg64) -> Case {
    let s = scale(r);
    let off = point(r, -1.0, 1.0).map(|x| x * s * 4.0);
    let tri = [0; 3].map(|_| {
        let p = point(r, -1.0, 1.0);
        [0, 1, 2].map(|k| off[k] + p[k] * s)
    });
    let (i, j) = (r.gen_range(0..3), r.gen_range(0..3));
    let w: f32 = if r.gen_bool(0.5) { 0.0 } else { r.gen() };
    let q = [0, 1, 2].map(|k| ulps(tri[i][k] + (tri[j][k] - tri[i][k]) * w, r.gen_range(-3..=3)));
    let (axis, grazing) = (r.gen_range(0..3), r.gen_bool(0.3));
    let d = direction(r, axis, grazing);
    let dist = s * 10f32.powi(r.gen_range(-1..7));
    let o = [0, 1, 2].map(|k| q[k] - d[k] * dist);
    Case {
        tri,
        ray: Ray32::new(o, [0, 1, 2].map(|k| q[k] - o[k])),
    }
}

#[test]
fn every_kernel_hit_is_inside_the_slab_test_of_its_box() {
    let mut r = rng(77);
    let (mut hits, mut edge_hits, mut checked_bvh) = (0u32, 0u32, 0u32);
    for n in 0..400_000u32 {
        let Case {
            tri: [a, b, c],
            ray,
        } = if n % 4 == 3 {
            general_case(&mut r)
        } else {
            flat_case(&mut r)
        };
        if !ray.origin.iter().chain(&ray.dir).all(|x| x.is_finite()) {
            continue;
        }
        let Some(tr) = TravRay::new(&ray) else {
            continue;
        };
        let pre = RayPre::new(ray.origin, ray.dir);
        let Some(h) = intersect_triangle(&pre, a, b, c, ray.t_min, ray.t_max) else {
            continue;
        };
        hits += 1;
        edge_hits += u32::from(h.u == 0.0 || h.v == 0.0 || h.u + h.v == 1.0);
        let (mask, tn) = box_node(a, b, c).test::<Scalar8>(&tr, ray.t_min, ray.t_max);
        assert!(
            mask & 1 != 0,
            "kernel hit t = {} outside the slab test (entry {}) of its box: {a:?} {b:?} {c:?} {ray:?}",
            h.t,
            tn[0]
        );
        // The same through the BVH (every 16th case: builds cost more than the tests), with
        // a second triangle far off so the root is a node that tests the first one's box.
        if n % 16 == 0 {
            let far = [0, 1, 2].map(|k| a[k] + (b[k] - a[k]).abs().max(1e-30) * 1e3);
            let f2 = [far[0] + 1e-3 * far[0].abs().max(1.0), far[1], far[2]];
            let f3 = [far[0], far[1] + 1e-3 * far[1].abs().max(1.0), far[2]];
            let pos = [a, b, c, far, f2, f3];
            if pos.iter().flatten().all(|x| x.is_finite()) {
                let idx = [[0, 1, 2], [3, 4, 5]];
                let accel = Accel::build(&pos, &idx).unwrap();
                // Brute force over the two triangles: the least `t` (∞ on a miss).
                let mut want = f32::INFINITY;
                for t in idx {
                    let [p, q, s] = t.map(|k: u32| pos[k as usize]);
                    if let Some(h) =
                        intersect_triangle(&pre, p, q, s, ray.t_min, want.min(ray.t_max))
                    {
                        want = h.t;
                    }
                }
                assert_eq!(
                    accel.intersect1(&ray).t.to_bits(),
                    want.to_bits(),
                    "{ray:?}"
                );
                assert_eq!(accel.occluded1(&ray), want.is_finite(), "{ray:?}");
                checked_bvh += 1;
            }
        }
    }
    // The search must reach the rounding-level cases it is about.
    assert!(hits > 50_000, "too few hits ({hits})");
    assert!(
        edge_hits > 0 || hits > 100_000,
        "no hit on an edge ({edge_hits})"
    );
    assert!(checked_bvh > 2_000, "too few BVH checks ({checked_bvh})");
}
