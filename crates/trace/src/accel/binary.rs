//! The flattened binary BVH: 32-byte nodes in depth-first order (the left child follows
//! its parent; the node stores the right child's index), traversed nearer child first by
//! the sign of the ray direction along the node's split axis (pbrt-v4 `BVHAggregate`).
//!
//! Scalar slab test with Ize's `1 + 2·γ(3)` bound (see [`super::slab`]) and the scalar
//! watertight triangle test. It is the reference the wide BVH is checked against, and
//! the structure `--stats` reports SAH costs for.

use super::build::{Box3, BuildNode};
use super::ray32::{Hit32, Ray32};
use super::slab::{TravRay, SLAB_SCALE};
use super::triangle::{intersect_triangle, RayPre};

/// Traversal stack entries: one far child per level, and the build bounds the depth by
/// 40 + 27 levels (see [`super::build`]), so 320 is ample.
const STACK: usize = 320;

/// Marks a leaf in [`BinNode::meta`]; the low bits hold its primitive count.
pub(crate) const LEAF_FLAG: u32 = 1 << 31;

/// A flattened binary node (32 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct BinNode {
    /// Box minimum.
    pub min: [f32; 3],
    /// Box maximum.
    pub max: [f32; 3],
    /// Inner: right child index. Leaf: first triangle.
    pub offset: u32,
    /// Inner: split axis. Leaf: `LEAF_FLAG | count`.
    pub meta: u32,
}

/// Appends `node`'s subtree to `nodes` in depth-first order, left child right after its
/// parent, and returns the index of `node`. Shared by the triangle and the shape BVHs.
pub(crate) fn flatten(node: &BuildNode, nodes: &mut Vec<BinNode>) -> usize {
    let bb: Box3 = node.bounds();
    let idx = nodes.len();
    nodes.push(BinNode {
        min: bb.min.to_array(),
        max: bb.max.to_array(),
        offset: 0,
        meta: 0,
    });
    match node {
        BuildNode::Leaf { start, count, .. } => {
            nodes[idx].offset = *start;
            nodes[idx].meta = LEAF_FLAG | *count;
        }
        BuildNode::Inner { axis, children, .. } => {
            flatten(&children[0], nodes);
            let right = flatten(&children[1], nodes);
            nodes[idx].offset = right as u32;
            nodes[idx].meta = u32::from(*axis);
        }
    }
    idx
}

/// The binary BVH over triangles stored in leaf order.
#[derive(Debug, Clone, Default)]
pub struct BinaryBvh {
    /// Nodes; the root is node 0.
    pub nodes: Vec<BinNode>,
    /// Triangles in leaf order.
    pub tris: Vec<[[f32; 3]; 3]>,
    /// Primitive id of each triangle in `tris`.
    pub prims: Vec<u32>,
}

impl BinaryBvh {
    /// Flattens a build tree; `tri(k)` gives the k-th triangle of the leaf order and its id.
    pub fn flatten(
        root: &BuildNode,
        n: usize,
        tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    ) -> Self {
        let mut b = BinaryBvh::default();
        for k in 0..n {
            let (t, p) = tri(k);
            b.tris.push(t);
            b.prims.push(p);
        }
        flatten(root, &mut b.nodes);
        b
    }

    #[inline(always)]
    fn slab(n: &BinNode, r: &TravRay, t_min: f32, t_max: f32) -> bool {
        let mut t0 = t_min;
        let mut t1 = t_max;
        for a in 0..3 {
            let (lo, hi) = if r.near[a] == a {
                (n.min[a], n.max[a])
            } else {
                (n.max[a], n.min[a])
            };
            let tn = (lo - r.org[a]) * r.idir[a];
            let tf = (hi - r.org[a]) * r.idir[a] * SLAB_SCALE;
            t0 = if tn > t0 { tn } else { t0 };
            t1 = if tf < t1 { tf } else { t1 };
        }
        t0 <= t1
    }

    /// Closest hit (or any hit when `any`, returned as a hit with that t).
    pub fn traverse(&self, ray: &Ray32, any: bool) -> Hit32 {
        let mut best = Hit32::MISS;
        let Some(tr) = TravRay::new(ray) else {
            return best;
        };
        if self.nodes.is_empty() {
            return best;
        }
        let pre = RayPre::new(ray.origin, ray.dir);
        let mut t_max = ray.t_max;
        let mut stack = [0usize; STACK];
        let mut sp = 0;
        let mut cur = 0usize;
        loop {
            let n = &self.nodes[cur];
            if Self::slab(n, &tr, ray.t_min, t_max * SLAB_SCALE) {
                if n.meta & LEAF_FLAG != 0 {
                    let start = n.offset as usize;
                    for k in start..start + (n.meta & !LEAF_FLAG) as usize {
                        let [a, b, c] = self.tris[k];
                        if let Some(h) = intersect_triangle(&pre, a, b, c, ray.t_min, t_max) {
                            t_max = h.t;
                            best = Hit32 {
                                t: h.t,
                                prim: self.prims[k],
                                u: h.u,
                                v: h.v,
                            };
                            if any {
                                return best;
                            }
                        }
                    }
                } else {
                    let axis = n.meta as usize;
                    let (first, second) = if tr.near[axis] == axis {
                        (cur + 1, n.offset as usize)
                    } else {
                        (n.offset as usize, cur + 1)
                    };
                    stack[sp] = second;
                    sp += 1;
                    cur = first;
                    continue;
                }
            }
            if sp == 0 {
                return best;
            }
            sp -= 1;
            cur = stack[sp];
        }
    }
}
