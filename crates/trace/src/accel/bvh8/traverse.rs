//! One-ray traversal of the eight-wide BVH, generic over the [`Lanes8`] backend.
//!
//! Closest hit: the children a ray enters are visited nearest entry distance first (the
//! distances come out of the slab test itself, so the order is by distance, not by
//! direction sign); the far ones wait on a stack with their entry distance and are dropped
//! when a closer hit is known. Any hit: the same test, no ordering, first triangle found
//! wins.

use super::node::{leaf_range, Bvh8, LEAF, WIDTH};
use crate::accel::ray32::{Hit32, Ray32};
use crate::accel::simd::Lanes8;
use crate::accel::slab::{TravRay, SLAB_SCALE};
use crate::accel::triangle::RayPre;

/// Traversal stack entries: a node adds at most [`WIDTH`] entries and the build bounds
/// the depth by 40 + 27 levels (see [`crate::accel::build`]), so 8 · 67 = 536 always suffice.
pub const STACK8: usize = 640;

/// `stack` as a fixed array of [`STACK8`] entries (grown once, then reused), so that
/// traversals keep their stack depth in a register instead of a `Vec`'s length in memory.
#[inline(always)]
fn fixed<T: Copy + Default>(stack: &mut Vec<T>) -> &mut [T] {
    if stack.len() < STACK8 {
        stack.resize(STACK8, T::default());
    }
    &mut stack[..]
}

impl Bvh8 {
    /// Closest hit with lane backend `N` (node and packet tests), reusing `stack`.
    #[inline(always)]
    pub fn intersect_with<N: Lanes8>(&self, ray: &Ray32, stack: &mut Vec<(u32, f32)>) -> Hit32 {
        stack.clear();
        let mut best = Hit32::MISS;
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return best;
        };
        // The triangle test's shear is set up at the first leaf: rays that miss every leaf
        // box (most primary rays around a mesh) never pay for it.
        let mut pre: Option<RayPre> = None;
        let t_min = ray.t_min;
        let mut t_max = ray.t_max;
        let mut cur = root;
        'traverse: loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (mask, tn) = n.test::<N>(&tr, t_min, t_max);
                if mask != 0 {
                    if mask & (mask - 1) == 0 {
                        cur = n.child[mask.trailing_zeros() as usize];
                        continue 'traverse;
                    }
                    // Insertion sort by entry distance: its branches predict well on the
                    // coherent rays this path serves (the interleaved batch traversal uses
                    // the branch-free `place_children`, which gives the same order).
                    let mut c = [(0u32, 0f32); WIDTH];
                    let mut k = 0;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        let e = (n.child[i], tn[i]);
                        // Insertion into c[..k], kept sorted by entry distance.
                        let mut j = k;
                        while j > 0 && c[j - 1].1 > e.1 {
                            c[j] = c[j - 1];
                            j -= 1;
                        }
                        c[j] = e;
                        k += 1;
                        m &= m - 1;
                    }
                    for &e in c[1..k].iter().rev() {
                        stack.push(e);
                    }
                    cur = c[0].0;
                    continue 'traverse;
                }
            } else {
                let pre = pre.get_or_insert_with(|| RayPre::new(ray.origin, ray.dir));
                for p in &self.tris[leaf_range(cur)] {
                    let (mask, ts, us, vs) = p.intersect::<N>(pre, t_min, t_max);
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        m &= m - 1;
                        if ts[i] < t_max {
                            t_max = ts[i];
                            best = Hit32 {
                                t: ts[i],
                                prim: p.prim[i],
                                u: us[i],
                                v: vs[i],
                            };
                        }
                    }
                }
            }
            // Pop the next subtree that may still hold a closer hit.
            while let Some((c, t)) = stack.pop() {
                if t <= t_max * SLAB_SCALE {
                    cur = c;
                    continue 'traverse;
                }
            }
            return best;
        }
    }

    /// Closest hits of `rays` into `out` (same length), one ray at a time
    /// ([`Bvh8::intersect_with`]).
    #[inline(always)]
    pub fn intersect_each<N: Lanes8>(
        &self,
        rays: &[Ray32],
        out: &mut [Hit32],
        stack: &mut Vec<(u32, f32)>,
    ) {
        for (r, o) in rays.iter().zip(out.iter_mut()) {
            *o = self.intersect_with::<N>(r, stack);
        }
    }

    /// Any-hit queries of `rays` into `out` (same length), one ray at a time
    /// ([`Bvh8::occluded_with`]).
    #[inline(always)]
    pub fn occluded_each<N: Lanes8>(&self, rays: &[Ray32], out: &mut [bool], stack: &mut Vec<u32>) {
        for (r, o) in rays.iter().zip(out.iter_mut()) {
            *o = self.occluded_with::<N>(r, stack);
        }
    }

    /// Any hit in `(t_min, t_max)` with lane backend `N`, reusing `stack`.
    #[inline(always)]
    pub fn occluded_with<N: Lanes8>(&self, ray: &Ray32, stack: &mut Vec<u32>) -> bool {
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return false;
        };
        let st = fixed(stack);
        let mut sp = 0;
        let mut pre: Option<RayPre> = None;
        let mut cur = root;
        loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (mask, _) = n.test::<N>(&tr, ray.t_min, ray.t_max);
                let mut m = mask;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    st[sp] = n.child[i];
                    sp += 1;
                }
            } else {
                let pre = pre.get_or_insert_with(|| RayPre::new(ray.origin, ray.dir));
                for p in &self.tris[leaf_range(cur)] {
                    if p.intersect::<N>(pre, ray.t_min, ray.t_max).0 != 0 {
                        return true;
                    }
                }
            }
            if sp == 0 {
                return false;
            }
            sp -= 1;
            cur = st[sp];
        }
    }
}
