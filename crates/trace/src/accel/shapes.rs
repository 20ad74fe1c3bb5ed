//! A BVH over analytic shapes, by their [`Shape::bounds`](crate::Shape::bounds).
//!
//! Built with the same binned SAH builder as meshes (one primitive per leaf block, leaves
//! of up to 4), over f32 boxes rounded *outward* from the f64 bounds (so each f32 box
//! contains its f64 box). Traversal is the flattened binary tree, nearer child first by the
//! ray direction's sign on the split axis; the slab test runs in f64 with the exit widened
//! by `1 + 2·γ(3)` (Ize 2013), so it never culls a box the ray enters. Unbounded shapes
//! (planes) cannot be in a BVH: callers keep them in a separate list.
//!
//! The visitor decides hits and returns the current search limit, so the caller can keep
//! its own tie rule (the scene intersector: least `t`, then lowest object index).

use super::binary::{flatten, BinNode, LEAF_FLAG};
use super::build::{build, Box3, BuildParams, PrimRef, MEDIAN_DEPTH};
use crate::{Aabb, Ray};
use glam::Vec3A;

/// The BVH over bounded shapes; items are indices into the slice of bounds it was built on.
#[derive(Debug, Clone, Default)]
pub struct ShapeBvh {
    nodes: Vec<ShapeNode>,
    items: Vec<u32>,
}

/// `x` rounded down to an f32 that is `<= x`.
fn down(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) > x {
        next_f32(f, false)
    } else {
        f
    }
}

/// `x` rounded up to an f32 that is `>= x`.
fn up(x: f64) -> f32 {
    let f = x as f32;
    if f64::from(f) < x {
        next_f32(f, true)
    } else {
        f
    }
}

fn next_f32(f: f32, upward: bool) -> f32 {
    if !f.is_finite() {
        return f;
    }
    if f == 0.0 {
        return if upward {
            f32::from_bits(1)
        } else {
            -f32::from_bits(1)
        };
    }
    let b = f.to_bits();
    let grow = (f > 0.0) == upward;
    f32::from_bits(if grow { b + 1 } else { b - 1 })
}

/// γ(3) for f64 (pbrt-v4), rounded up.
/// A flattened node with its f32 box widened to f64 once, at build time.
#[derive(Debug, Clone, Copy)]
struct ShapeNode {
    /// `[min, max]`.
    planes: [[f64; 3]; 2],
    /// Inner: right child index. Leaf: first item.
    offset: u32,
    /// Inner: split axis. Leaf: `LEAF_FLAG | count`.
    meta: u32,
}

impl From<&BinNode> for ShapeNode {
    fn from(n: &BinNode) -> Self {
        Self {
            planes: [n.min.map(f64::from), n.max.map(f64::from)],
            offset: n.offset,
            meta: n.meta,
        }
    }
}

/// Traversal stack size. A binary traversal holds at most one entry per level of the path,
/// and the builder bounds the depth by `MEDIAN_DEPTH + log2(n)` with n < 2³².
const STACK: usize = MEDIAN_DEPTH + 33;

const GAMMA3_F64: f64 = 3.0 * (f64::EPSILON * 0.5) / (1.0 - 3.0 * (f64::EPSILON * 0.5)) * 1.0001;

impl ShapeBvh {
    /// Builds over `bounds`; boxes that are empty or not finite are left out (the caller
    /// handles those shapes separately).
    pub fn build(bounds: &[Aabb]) -> Self {
        let prims: Vec<PrimRef> = bounds
            .iter()
            .enumerate()
            .filter(|(_, b)| b.is_finite() && !b.is_empty())
            .map(|(i, b)| PrimRef {
                bounds: Box3 {
                    min: Vec3A::new(down(b.min.x), down(b.min.y), down(b.min.z)),
                    max: Vec3A::new(up(b.max.x), up(b.max.y), up(b.max.z)),
                },
                index: i as u32,
            })
            .collect();
        let params = BuildParams {
            max_leaf: 4,
            block: 1,
            traversal_cost: 1.0,
        };
        let tree = build(prims, params);
        let mut flat: Vec<BinNode> = Vec::new();
        if let Some(root) = &tree.root {
            flatten(root, &mut flat);
        }
        ShapeBvh {
            nodes: flat.iter().map(ShapeNode::from).collect(),
            items: tree.order.clone(),
        }
    }

    /// Number of items in the tree.
    pub fn len(&self) -> usize {
        self.items.len()
    }

    /// True when the tree holds nothing.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// True when the ray's segment `[t_min, t_max]` meets node `n`'s box. `near` holds, per
    /// axis, 0 when the direction's sign bit is clear (enter through `min`) and 1 otherwise.
    ///
    /// Branch-free Williams et al. (2005) slab test: with the planes chosen by the sign of
    /// the direction, the entry distance is never larger than the exit one. An origin on a
    /// slab plane with a parallel ray gives 0·∞ = NaN, which `max`/`min` ignore, so that
    /// axis constrains nothing (the origin lies in the closed slab).
    #[inline(always)]
    fn slab(
        n: &ShapeNode,
        o: [f64; 3],
        inv: [f64; 3],
        near: [usize; 3],
        t_min: f64,
        t_max: f64,
    ) -> bool {
        let (mut lo, mut hi) = (t_min, t_max);
        for k in 0..3 {
            let t_near = (n.planes[near[k]][k] - o[k]) * inv[k];
            let t_far = (n.planes[1 - near[k]][k] - o[k]) * inv[k];
            lo = lo.max(t_near);
            // widen the exit by the slab arithmetic's rounding (Ize 2013: 1 + 2γ3)
            hi = hi.min(t_far * (1.0 + 2.0 * GAMMA3_F64));
        }
        lo <= hi
    }

    /// Visits candidate items nearest-subtree first. `visit(item)` tests the item and
    /// returns the current limit on `t` (subtrees entered beyond it are skipped).
    #[inline(always)]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64, mut visit: impl FnMut(u32) -> f64) {
        if self.nodes.is_empty() {
            return;
        }
        let o = ray.origin.to_array();
        let d = ray.dir.to_array();
        let inv = d.map(|x| 1.0 / x);
        let near = inv.map(|x| usize::from(x.is_sign_negative()));
        let mut limit = t_max;
        let mut stack = [0u32; STACK];
        let mut sp = 0;
        let mut cur = 0usize;
        loop {
            let n = &self.nodes[cur];
            if Self::slab(n, o, inv, near, t_min, limit) {
                if n.meta & LEAF_FLAG != 0 {
                    let s = n.offset as usize;
                    for &item in &self.items[s..s + (n.meta & !LEAF_FLAG) as usize] {
                        limit = visit(item);
                    }
                } else {
                    let axis = n.meta as usize;
                    let (first, second) = if d[axis] >= 0.0 {
                        (cur + 1, n.offset as usize)
                    } else {
                        (n.offset as usize, cur + 1)
                    };
                    stack[sp] = second as u32;
                    sp += 1;
                    cur = first;
                    continue;
                }
            }
            if sp == 0 {
                return;
            }
            sp -= 1;
            cur = stack[sp] as usize;
        }
    }

    /// True when `test(item)` holds for some item whose box the ray enters in `[t_min, t_max]`.
    #[inline(always)]
    pub fn any(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut test: impl FnMut(u32) -> bool,
    ) -> bool {
        let mut found = false;
        self.closest(ray, t_min, t_max, |item| {
            if !found && test(item) {
                found = true;
            }
            if found {
                f64::NEG_INFINITY
            } else {
                t_max
            }
        });
        found
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outward_rounding_contains_the_f64_value() {
        for x in [
            0.1,
            -0.1,
            1e-40,
            -1e-40,
            0.0,
            3.0,
            1e30,
            -7.3e-5,
            f64::from(f32::MAX),
        ] {
            assert!(f64::from(down(x)) <= x && f64::from(up(x)) >= x, "{x}");
        }
    }
}
