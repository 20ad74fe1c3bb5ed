//! A BVH over analytic shapes, by their [`Shape::bounds`](crate::Shape::bounds).
//!
//! Built with the same binned SAH builder as meshes (one primitive per leaf block, leaves
//! of up to 4), over f32 boxes rounded *outward* from the f64 bounds (so each f32 box
//! contains its f64 box). Traversal is the flattened binary tree, nearer child first by the
//! ray direction's sign on the split axis; the slab test is the crate's conservative f64 one
//! ([`crate::aabb::BoundsRay`], Ize 2013), so it never culls a box the ray enters. Unbounded shapes
//! (planes) cannot be in a BVH: callers keep them in a separate list. The traversal stack is
//! a fixed array sized to the tree's depth class (64 entries for every tree of fewer than
//! 2^24 shapes, the builder's full bound otherwise), so no query allocates.
//!
//! The visitor decides hits and returns the current search limit, so the caller can keep
//! its own tie rule (the scene intersector: least `t`, then lowest object index).

use super::binary::{flatten, BinNode, LEAF_FLAG};
use super::build::{build, tree_stats, Box3, BuildParams, PrimRef, MEDIAN_DEPTH};
use crate::aabb::{Aabb, BoundsRay};
use crate::ray::Ray;
use crate::robust::{f32_down, f32_up};
use glam::Vec3A;

/// The BVH over bounded shapes; items are indices into the slice of bounds it was built on.
#[derive(Debug, Clone, Default)]
pub struct ShapeBvh {
    nodes: Vec<ShapeNode>,
    items: Vec<u32>,
    /// The deepest leaf's depth (root = 0): a traversal holds at most this many stack
    /// entries (one per inner node on the path to the current node).
    depth: usize,
}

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

/// The stack of a tree no deeper than this, which is every tree of fewer than 2^24 shapes
/// (`MEDIAN_DEPTH + 24`). The stack is zeroed on every query, and at 256 bytes that is a
/// few inline stores rather than a `memset` call of [`STACK`] entries. Deeper trees take
/// [`ShapeBvh::walk_deep`].
const SHORT_STACK: usize = 64;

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
                    min: Vec3A::new(f32_down(b.min.x), f32_down(b.min.y), f32_down(b.min.z)),
                    max: Vec3A::new(f32_up(b.max.x), f32_up(b.max.y), f32_up(b.max.z)),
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
        let mut depth = 0;
        if let Some(root) = &tree.root {
            flatten(root, &mut flat);
            depth = tree_stats(root, &params).max_depth;
        }
        debug_assert!(depth <= STACK);
        ShapeBvh {
            nodes: flat.iter().map(ShapeNode::from).collect(),
            items: tree.order.clone(),
            depth,
        }
    }

    /// True when the tree holds nothing.
    pub fn is_empty(&self) -> bool {
        self.items.is_empty()
    }

    /// Visits candidate items nearest-subtree first. `visit(item)` tests the item and
    /// returns the current limit on `t` (subtrees entered beyond it are skipped).
    #[inline(always)]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64, visit: impl FnMut(u32) -> f64) {
        if self.nodes.is_empty() {
            return;
        }
        if self.depth <= SHORT_STACK {
            self.walk::<SHORT_STACK, _>(ray, t_min, t_max, visit);
        } else {
            self.walk_deep(ray, t_min, t_max, visit);
        }
    }

    /// [`ShapeBvh::closest`] on a tree deeper than [`SHORT_STACK`]: the full-depth stack,
    /// out of line and with the visitor called through a pointer, so that this rare case
    /// does not add a second inlined copy of the traversal (and its visitor) to every
    /// caller.
    #[inline(never)]
    fn walk_deep(&self, ray: &Ray, t_min: f64, t_max: f64, mut visit: impl FnMut(u32) -> f64) {
        self.walk::<STACK, &mut dyn FnMut(u32) -> f64>(ray, t_min, t_max, &mut visit);
    }

    /// [`ShapeBvh::closest`] with an `N`-entry stack (`N` at least the tree's depth).
    #[inline(always)]
    fn walk<const N: usize, F: FnMut(u32) -> f64>(
        &self,
        ray: &Ray,
        t_min: f64,
        t_max: f64,
        mut visit: F,
    ) {
        let br = BoundsRay::new(ray);
        let d = ray.dir.to_array();
        let mut limit = t_max;
        let mut stack = [0u32; N];
        let mut sp = 0;
        let mut cur = 0usize;
        loop {
            let n = &self.nodes[cur];
            if br.overlaps_planes(&n.planes, t_min, limit) {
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
    use glam::DVec3;
    use rand::{Rng, SeedableRng};

    /// The entry distance of `ray` into `b` over `(t_min, t_max)` by the plain slab test in
    /// f64, or `None` when it misses; the oracle for which boxes a traversal must reach.
    fn entry(b: &Aabb, ray: &Ray, t_min: f64, t_max: f64) -> Option<f64> {
        let (mut lo, mut hi) = (t_min, t_max);
        for k in 0..3 {
            let inv = 1.0 / ray.dir[k];
            let (a, c) = (
                (b.min[k] - ray.origin[k]) * inv,
                (b.max[k] - ray.origin[k]) * inv,
            );
            lo = lo.max(a.min(c));
            hi = hi.min(a.max(c));
        }
        (lo <= hi).then_some(lo)
    }

    /// `closest` (and the full-depth walker) find the nearest box entry that brute force
    /// finds, on a shallow tree of random boxes and on a chain of geometrically growing
    /// boxes, which SAH peels one per level down to the builder's median fallback (a path
    /// of more than 16 stack entries).
    #[test]
    fn closest_box_entry_equals_brute_force_on_shallow_and_deep_trees() {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(11);
        let shallow: Vec<Aabb> = (0..200)
            .map(|_| {
                let c = DVec3::new(
                    rng.gen_range(-10.0..10.0),
                    rng.gen_range(-10.0..10.0),
                    rng.gen_range(-10.0..10.0),
                );
                let h = DVec3::new(
                    rng.gen_range(0.01..1.0),
                    rng.gen_range(0.01..1.0),
                    rng.gen_range(0.01..1.0),
                );
                Aabb {
                    min: c - h,
                    max: c + h,
                }
            })
            .collect();
        let deep: Vec<Aabb> = (0..30)
            .map(|i| {
                // Each box's area dominates all smaller ones together, so SAH peels one
                // box per level: a chain of depth ~n.
                let c = DVec3::new(3f64.powi(i), 0.0, 0.0);
                let h = DVec3::splat(0.25 * 3f64.powi(i));
                Aabb {
                    min: c - h,
                    max: c + h,
                }
            })
            .collect();
        for (boxes, is_deep) in [(shallow, false), (deep, true)] {
            let bvh = ShapeBvh::build(&boxes);
            assert_eq!(bvh.depth > 16, is_deep, "tree depth {}", bvh.depth);
            assert!(bvh.depth <= SHORT_STACK);
            for _ in 0..3000 {
                let o = DVec3::new(
                    rng.gen_range(-20.0..20.0),
                    rng.gen_range(-3.0..3.0),
                    rng.gen_range(-20.0..20.0),
                );
                let target = boxes[rng.gen_range(0..boxes.len())].center();
                let ray = Ray {
                    origin: o,
                    dir: target - o,
                };
                let want = boxes
                    .iter()
                    .filter_map(|b| entry(b, &ray, 0.0, f64::INFINITY))
                    .fold(f64::INFINITY, f64::min);
                // Both walkers: `closest` takes the short stack for every tree a test can
                // build (the builder bounds the depth by MEDIAN_DEPTH + log2 n), so the
                // full-depth one is called directly.
                for deep_walk in [false, true] {
                    let mut got = f64::INFINITY;
                    let visit = |item: u32| {
                        if let Some(t) = entry(&boxes[item as usize], &ray, 0.0, got) {
                            got = got.min(t);
                        }
                        got
                    };
                    if deep_walk {
                        bvh.walk_deep(&ray, 0.0, f64::INFINITY, visit);
                    } else {
                        bvh.closest(&ray, 0.0, f64::INFINITY, visit);
                    }
                    assert_eq!(
                        got.to_bits(),
                        want.to_bits(),
                        "ray {ray:?} deep walk {deep_walk}"
                    );
                }
            }
        }
    }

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
            assert!(
                f64::from(f32_down(x)) <= x && f64::from(f32_up(x)) >= x,
                "{x}"
            );
        }
    }
}
