//! Every-hit traversal of the eight-wide BVH: every triangle a ray crosses, each once.
//!
//! The traversal culls nothing the ray enters (no closest-hit limit), and each leaf packet
//! is tested by the watertight kernel ([`Tri8::intersect`](crate::accel::triangle::Tri8)).
//! The kernel's edges are inclusive, so a ray through a shared edge or vertex would be
//! reported by every triangle that touches it. For counting crossings that is wrong, so a
//! **tie rule** decides such rays: a ray exactly on an edge counts as if moved by an
//! infinitesimal `(ε, ε²)` in the kernel's sheared frame (a top-left rule). Then
//! - a crossing through an edge shared by two triangles hits exactly one of them;
//! - a crossing through a vertex hits exactly one triangle of its fan;
//! - a ray grazing a silhouette edge meets both triangles or neither,
//!
//! so inside/outside parity along a ray is exact, non-manifold edges included. The rule is
//! evaluated exactly: the products of two f32 values are exact in f64, and so is the sign
//! of their difference. Closest-hit and any-hit queries keep the kernel's inclusive edges.

use super::node::{leaf_range, Bvh8, LEAF};
use crate::accel::ray32::{Hit32, Ray32};
use crate::accel::simd::Scalar8;
use crate::accel::slab::TravRay;
use crate::accel::triangle::RayPre;

/// A vertex in the sheared frame of `pre`: exactly the watertight kernel's operations
/// (`(p − o) − s·z`, no fused multiply-add), so the coordinates are bit-identical to the
/// ones its edge functions used.
#[inline]
fn project(pre: &RayPre, p: [f32; 3]) -> [f32; 2] {
    let [kx, ky, kz] = pre.k;
    let z = p[kz] - pre.ok[2];
    [
        (p[kx] - pre.ok[0]) - pre.s[0] * z,
        (p[ky] - pre.ok[1]) - pre.s[1] * z,
    ]
}

/// The sign of the edge function `x.x·y.y − x.y·y.x` at the ray moved by `(ε, ε²)`: exact;
/// when the edge passes exactly through the ray, the sign of its derivative
/// `δx·(x.y − y.y) + δy·(y.x − x.x)`, first in x, then in y. 0 only for a zero-length
/// projected edge.
#[inline]
fn perturbed_sign(x: [f32; 2], y: [f32; 2]) -> i32 {
    let e = f64::from(x[0]) * f64::from(y[1]) - f64::from(x[1]) * f64::from(y[0]);
    let s = |v: f64| (v > 0.0) as i32 - (v < 0.0) as i32;
    if e != 0.0 {
        return s(e);
    }
    let dx = x[1] - y[1];
    if dx != 0.0 {
        return s(f64::from(dx));
    }
    s(f64::from(y[0] - x[0]))
}

/// True when the tie rule keeps a hit the kernel reported on triangle `a, b, c`: the
/// perturbed ray lies strictly inside it (all three perturbed edge signs equal).
#[inline]
fn keeps(pre: &RayPre, a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> bool {
    let (pa, pb, pc) = (project(pre, a), project(pre, b), project(pre, c));
    // The kernel's f32 edge functions (U for edge b–c, V for c–a, W for a–b): when none is
    // 0, their signs are exact and, the kernel having accepted the hit, equal.
    let u = pc[0] * pb[1] - pc[1] * pb[0];
    let v = pa[0] * pc[1] - pa[1] * pc[0];
    let w = pb[0] * pa[1] - pb[1] * pa[0];
    if u != 0.0 && v != 0.0 && w != 0.0 {
        return true;
    }
    let s = [
        perturbed_sign(pc, pb),
        perturbed_sign(pa, pc),
        perturbed_sign(pb, pa),
    ];
    s == [1, 1, 1] || s == [-1, -1, -1]
}

impl Bvh8 {
    /// Visits every triangle hit of `ray` in `(t_min, t_max)` (tie rule applied), in
    /// traversal order, reusing `stack`.
    pub(crate) fn for_each_hit(&self, ray: &Ray32, stack: &mut Vec<u32>, mut f: impl FnMut(Hit32)) {
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return;
        };
        let pre = RayPre::new(tr.org, ray.dir);
        stack.clear();
        stack.push(root);
        while let Some(r) = stack.pop() {
            if r & LEAF == 0 {
                let n = &self.nodes[r as usize];
                let (mut m, _) = n.test::<Scalar8>(&tr, ray.t_min, ray.t_max);
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    stack.push(n.child[i]);
                }
            } else {
                for p in &self.tris[leaf_range(r)] {
                    let (mut m, ts, us, vs) = p.intersect::<Scalar8>(&pre, ray.t_min, ray.t_max);
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        m &= m - 1;
                        // Unused lanes repeat lane 0 with no id.
                        if p.prim[i] == u32::MAX
                            || !keeps(&pre, p.vertex(i, 0), p.vertex(i, 1), p.vertex(i, 2))
                        {
                            continue;
                        }
                        f(Hit32 {
                            t: ts[i],
                            prim: p.prim[i],
                            u: us[i],
                            v: vs[i],
                        });
                    }
                }
            }
        }
    }
}
