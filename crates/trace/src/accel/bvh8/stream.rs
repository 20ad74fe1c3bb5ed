//! Interleaved batch traversal: [`IN_FLIGHT`] rays advance one node or leaf per round
//! and prefetch what they read next, so the memory latency of one ray overlaps with the
//! work of the others (group prefetching). Each ray runs exactly the one-ray algorithm of
//! [`super::traverse`], so results are identical to tracing the rays one by one.

use super::node::{leaf_range, Bvh8, LEAF, WIDTH};
use super::traverse::STACK8;
use crate::accel::ray32::{Hit32, Ray32};
use crate::accel::simd::{prefetch_lines, Lanes8};
use crate::accel::slab::{TravRay, SLAB_SCALE};
use crate::accel::triangle::{RayPre, Tri8};

/// Cache lines of a [`Tri8`] packet (and one more than a [`Node8`](super::node::Node8)'s four).
const PREFETCH_LINES: usize = std::mem::size_of::<Tri8>() / 64;
const _: () =
    assert!(std::mem::size_of::<Tri8>().is_multiple_of(64) && std::mem::align_of::<Tri8>() == 64);

/// Rays in flight in the interleaved batch traversals, a tuning constant: enough rays that
/// one ray's cache misses overlap with the others' work; each further ray adds per-ray
/// state that competes with the nodes for the cache.
pub const IN_FLIGHT: usize = 12;

/// One ray of an interleaved traversal.
struct Flight {
    tr: TravRay,
    /// Valid once `pre_ready` (set up at the first leaf, as in the one-ray traversal).
    pre: RayPre,
    pre_ready: bool,
    dir: [f32; 3],
    t_min: f32,
    t_max: f32,
    best: Hit32,
    cur: u32,
    /// Index of the ray in the batch.
    ray: usize,
    /// The traversal stack ([`STACK8`] entries) and its depth.
    stack: Vec<(u32, f32)>,
    sp: usize,
}

impl Bvh8 {
    /// Starts prefetching what visiting `r` will read: a node's four cache lines or a leaf's
    /// first packet (five lines). The address is selected without a branch (a node or a leaf
    /// comes next unpredictably on incoherent rays) and five lines are fetched either way.
    #[inline(always)]
    fn prefetch_ref(&self, r: u32) {
        let node = self.nodes.as_ptr().wrapping_add(r as usize).cast::<u8>();
        let leaf = self
            .tris
            .as_ptr()
            .wrapping_add(leaf_range(r).start)
            .cast::<u8>();
        prefetch_lines(if r & LEAF == 0 { node } else { leaf }, PREFETCH_LINES);
    }

    /// One traversal step of `f` (a node or a leaf, then the next stack entry). Returns
    /// false when `f`'s traversal is finished. Exactly [`Bvh8::intersect_with`]'s algorithm.
    #[inline(always)]
    fn step<N: Lanes8>(&self, f: &mut Flight) -> bool {
        let cur = f.cur;
        if cur & LEAF == 0 {
            let n = &self.nodes[cur as usize];
            let (mask, tn) = n.test_lanes::<N>(&f.tr, f.t_min, f.t_max);
            if mask != 0 {
                if mask & (mask - 1) == 0 {
                    f.cur = n.child[mask.trailing_zeros() as usize];
                    self.prefetch_ref(f.cur);
                    return true;
                }
                // The nearest child lands on top of the stack and is taken at once.
                let k = place_children(mask, tn, &n.child, &mut f.stack, f.sp);
                f.sp += k - 1;
                f.cur = f.stack[f.sp].0;
                self.prefetch_ref(f.cur);
                return true;
            }
        } else {
            f.ensure_pre();
            for p in &self.tris[leaf_range(cur)] {
                let (mask, ts, us, vs) = p.intersect::<N>(&f.pre, f.t_min, f.t_max);
                let mut m = mask;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    if ts[i] < f.t_max {
                        f.t_max = ts[i];
                        f.best = Hit32 {
                            t: ts[i],
                            prim: p.prim[i],
                            u: us[i],
                            v: vs[i],
                        };
                    }
                }
            }
        }
        let limit = f.t_max * SLAB_SCALE;
        let mut sp = f.sp;
        while sp > 0 {
            sp -= 1;
            let (c, t) = f.stack[sp];
            if t <= limit {
                f.sp = sp;
                f.cur = c;
                self.prefetch_ref(c);
                return true;
            }
        }
        f.sp = 0;
        false
    }

    /// Loads the next traceable ray of `rays[*next..]` into `f` (rays that cannot be traced
    /// get `miss` in `out` right away: [`Hit32::MISS`] or not occluded). Returns false when
    /// none is left.
    #[inline(always)]
    fn launch<T: Copy>(
        &self,
        rays: &[Ray32],
        next: &mut usize,
        out: &mut [T],
        miss: T,
        f: &mut Flight,
    ) -> bool {
        let Some(root) = self.root else {
            return false;
        };
        while *next < rays.len() {
            let i = *next;
            *next += 1;
            let ray = &rays[i];
            if let Some(tr) = TravRay::new(ray) {
                f.tr = tr;
                f.pre_ready = false;
                f.dir = ray.dir;
                f.t_min = ray.t_min;
                f.t_max = ray.t_max;
                f.best = Hit32::MISS;
                f.cur = root;
                f.ray = i;
                f.sp = 0;
                return true;
            }
            out[i] = miss;
        }
        false
    }

    /// Closest hits of a batch into `out` (same length), [`IN_FLIGHT`] rays interleaved:
    /// each ray advances one node or leaf per round and prefetches what it reads next, so
    /// the memory latency of one ray overlaps with the work of the others (group
    /// prefetching). Each ray runs exactly [`Bvh8::intersect_with`], so the results are
    /// identical to tracing the rays one by one.
    #[inline(always)]
    pub fn intersect_stream<N: Lanes8>(&self, rays: &[Ray32], out: &mut [Hit32]) {
        assert_eq!(rays.len(), out.len(), "one output per ray");
        if self.root.is_none() {
            out.fill(Hit32::MISS);
            return;
        }
        let mut fl: [Flight; IN_FLIGHT] = std::array::from_fn(|_| Flight::blank());
        let mut live = 0;
        let mut next = 0;
        while live < IN_FLIGHT && self.launch(rays, &mut next, out, Hit32::MISS, &mut fl[live]) {
            live += 1;
        }
        while live > 0 {
            let mut s = 0;
            while s < live {
                if self.step::<N>(&mut fl[s]) {
                    s += 1;
                    continue;
                }
                out[fl[s].ray] = fl[s].best;
                if !self.launch(rays, &mut next, out, Hit32::MISS, &mut fl[s]) {
                    // Retire slot s: move the last live flight into it.
                    live -= 1;
                    fl.swap(s, live);
                }
            }
        }
    }

    /// One any-hit step of `f` (stack entries carry no distance). Returns `Some(occluded)`
    /// when `f`'s traversal is finished.
    #[inline(always)]
    fn step_any<N: Lanes8>(&self, f: &mut Flight) -> Option<bool> {
        let cur = f.cur;
        if cur & LEAF == 0 {
            let n = &self.nodes[cur as usize];
            let (mask, _) = n.test::<N>(&f.tr, f.t_min, f.t_max);
            let mut m = mask;
            let mut sp = f.sp;
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                f.stack[sp] = (n.child[i], 0.0);
                sp += 1;
            }
            f.sp = sp;
        } else {
            f.ensure_pre();
            for p in &self.tris[leaf_range(cur)] {
                if p.intersect::<N>(&f.pre, f.t_min, f.t_max).0 != 0 {
                    return Some(true);
                }
            }
        }
        if f.sp == 0 {
            return Some(false);
        }
        f.sp -= 1;
        let c = f.stack[f.sp].0;
        f.cur = c;
        self.prefetch_ref(c);
        None
    }

    /// Occlusion of a batch into `out`, [`IN_FLIGHT`] rays interleaved (see
    /// [`Bvh8::intersect_stream`]); identical to [`Bvh8::occluded_with`] ray by ray.
    #[inline(always)]
    pub fn occluded_stream<N: Lanes8>(&self, rays: &[Ray32], out: &mut [bool]) {
        assert_eq!(rays.len(), out.len(), "one output per ray");
        if self.root.is_none() {
            out.fill(false);
            return;
        }
        let mut fl: [Flight; IN_FLIGHT] = std::array::from_fn(|_| Flight::blank());
        let mut next = 0;
        let mut live = 0;
        while live < IN_FLIGHT && self.launch(rays, &mut next, out, false, &mut fl[live]) {
            live += 1;
        }
        while live > 0 {
            let mut s = 0;
            while s < live {
                let Some(occ) = self.step_any::<N>(&mut fl[s]) else {
                    s += 1;
                    continue;
                };
                out[fl[s].ray] = occ;
                if !self.launch(rays, &mut next, out, false, &mut fl[s]) {
                    live -= 1;
                    fl.swap(s, live);
                }
            }
        }
    }
}

impl Flight {
    #[inline(always)]
    fn ensure_pre(&mut self) {
        if !self.pre_ready {
            self.pre = RayPre::new(self.tr.org, self.dir);
            self.pre_ready = true;
        }
    }

    fn blank() -> Self {
        Flight {
            tr: TravRay {
                org: [0.0; 3],
                idir: [1.0; 3],
                near: [0, 1, 2],
                far: [3, 4, 5],
            },
            pre: RayPre::new([0.0; 3], [0.0, 0.0, 1.0]),
            pre_ready: false,
            dir: [0.0, 0.0, 1.0],
            t_min: 0.0,
            t_max: 0.0,
            best: Hit32::MISS,
            cur: 0,
            ray: 0,
            stack: vec![(0, 0.0); STACK8],
            sp: 0,
        }
    }
}

/// Places the children of `mask` on a traversal stack, sorted by entry distance `tn`,
/// ties in lane order: the child of rank `r` (the `r`-th nearest) goes to
/// `st[top + k − 1 − r]` (`k` = the number of children), so the nearest is on top, to be
/// taken at once, and the farthest lowest. That is exactly a stable insertion sort's order,
/// computed without data-dependent branches (each child's rank is the number of children
/// before it, from two 8-lane compares), which costs less than an insertion sort's
/// mispredicted branches on incoherent rays, and written straight into the stack. Returns
/// `k`.
#[inline(always)]
pub(super) fn place_children<N: Lanes8>(
    mask: u32,
    tn: N,
    child: &[u32; WIDTH],
    st: &mut [(u32, f32)],
    top: usize,
) -> usize {
    let d = tn.store();
    let k = mask.count_ones() as usize;
    let mut m = mask;
    while m != 0 {
        let i = m.trailing_zeros();
        m &= m - 1;
        let di = N::splat(d[i as usize]);
        let below = (1u32 << i) - 1;
        // Children before i: strictly nearer, or as near and in an earlier lane.
        let before = (tn.lt(di) | (tn.le(di) & below)) & mask;
        st[top + k - 1 - before.count_ones() as usize] = (child[i as usize], d[i as usize]);
    }
    k
}
