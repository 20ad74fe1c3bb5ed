//! Work counts of the closest-hit traversal, for profiling: the one-ray algorithm of
//! [`super::traverse`] (same order, same culling) with counters instead of results. The
//! scalar backend runs it, which gives the same masks as every other backend.

use super::node::{leaf_range, Bvh8, LEAF, WIDTH};
use crate::accel::ray32::Ray32;
use crate::accel::simd::Scalar8;
use crate::accel::slab::{TravRay, SLAB_SCALE};
use crate::accel::triangle::RayPre;

/// Traversal work summed over rays.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TraversalWork {
    /// Wide-node tests.
    pub nodes: u64,
    /// Triangle-packet tests.
    pub packets: u64,
    /// Children entered, summed over node tests.
    pub entered: u64,
    /// `entered_per_node[k]`: node tests that entered exactly `k` children.
    pub entered_per_node: [u64; WIDTH + 1],
}

impl Bvh8 {
    /// Adds the work of tracing `ray` (closest hit) to `w`.
    pub(crate) fn count_work(&self, ray: &Ray32, w: &mut TraversalWork) {
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return;
        };
        let pre = RayPre::new(ray.origin, ray.dir);
        let mut t_max = ray.t_max;
        let mut stack: Vec<(u32, f32)> = vec![(root, ray.t_min)];
        while let Some((cur, t)) = stack.pop() {
            if t > t_max * SLAB_SCALE {
                continue;
            }
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (mask, tn) = n.test::<Scalar8>(&tr, ray.t_min, t_max);
                w.nodes += 1;
                w.entered += u64::from(mask.count_ones());
                w.entered_per_node[mask.count_ones() as usize] += 1;
                let mut c: Vec<(u32, f32)> = (0..WIDTH)
                    .filter(|&i| mask >> i & 1 != 0)
                    .map(|i| (n.child[i], tn[i]))
                    .collect();
                c.sort_by(|a, b| b.1.total_cmp(&a.1));
                stack.extend(c);
            } else {
                for p in &self.tris[leaf_range(cur)] {
                    w.packets += 1;
                    let (mask, ts, ..) = p.intersect::<Scalar8>(&pre, ray.t_min, t_max);
                    for (i, &t) in ts.iter().enumerate() {
                        if mask >> i & 1 != 0 && t < t_max {
                            t_max = t;
                        }
                    }
                }
            }
        }
    }
}
