//! An eight-wide BVH collapsed from the binary SAH tree, with 8-lane node tests
//! (AVX2 when the CPU has it, a scalar fallback otherwise) and 4-wide triangle leaves.
//!
//! Collapse ([`collapse_greedy`], shared with [`super::bvh4`]; Wald et al. 2008, "Getting
//! rid of packets"; Embree's BVH8): starting from a binary node's two children, the inner
//! child of largest surface area is repeatedly replaced by its two children until there are
//! eight or only leaves remain. A node holds
//! its eight child boxes in SoA layout (`b[plane][lane]`: min x, y, z, max x, y, z), so one
//! [`Lanes8`] operation tests eight boxes; nodes are 256 bytes, 64-byte aligned (four cache
//! lines, boxes first). Leaves are runs of [`Tri4`] packets in traversal order.
//!
//! Closest hit: the children a ray enters are visited nearest entry distance first (the
//! distances come out of the slab test itself, so the order is by distance, not by direction
//! sign); the far ones wait on a stack with their entry distance and are dropped when a
//! closer hit is known. Any hit: the same test, no ordering, first triangle found wins.
//!
//! Robustness is exactly [`super::bvh4`]'s: `(plane − o)·(1/d)` in f32 with the exit distance
//! and the current closest hit widened by `1 + 2·γ(3)` (Ize 2013), inverse directions clamped
//! to ±f32::MAX so no NaN arises. Both lane backends do the same IEEE operations in the same
//! order (no fused multiply-add), so they return bit-identical results.

use super::build::{Box3, BuildNode};
use super::bvh4::{collapse_greedy, leaf_range, TravRay, WideNode, SLAB_SCALE, STACK};
use super::simd::{prefetch, Lanes, Lanes8};
use super::triangle::{RayPre, Tri4};
use super::{Hit32, Ray32};

/// Children per node.
pub const WIDTH: usize = 8;
/// High bit of a child reference: a leaf (see [`leaf_ref`]).
pub use super::bvh4::LEAF;

/// An eight-wide node: child boxes (SoA) and child references.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Node8 {
    /// `b[plane][lane]`: min x, min y, min z, max x, max y, max z.
    pub b: [[f32; WIDTH]; 6],
    /// Inner node index, or [`LEAF`]-tagged packet range; unused lanes have empty boxes.
    pub child: [u32; WIDTH],
}

impl WideNode for Node8 {
    const WIDTH: usize = WIDTH;
    fn empty() -> Self {
        Node8::EMPTY
    }
    fn set(&mut self, lane: usize, child: u32, bounds: &Box3) {
        self.child[lane] = child;
        for axis in 0..3 {
            self.b[axis][lane] = bounds.min[axis];
            self.b[axis + 3][lane] = bounds.max[axis];
        }
    }
}

impl Node8 {
    const EMPTY: Node8 = Node8 {
        b: [
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
            [f32::NEG_INFINITY; WIDTH],
        ],
        child: [0; WIDTH],
    };

    /// Near and far slab distances of the eight boxes along `axis`.
    #[inline(always)]
    fn slab<N: Lanes8>(&self, r: &TravRay, axis: usize) -> (N, N) {
        let o = N::splat(r.org[axis]);
        let id = N::splat(r.idir[axis]);
        let n = N::load(&self.b[r.near[axis]]).sub(o).mul(id);
        let f = N::load(&self.b[r.far[axis]]).sub(o).mul(id);
        (n, f)
    }

    /// Mask of children the ray enters within `(t_min, t_max·SLAB_SCALE)`, and the entry
    /// distances.
    #[inline(always)]
    pub fn test<N: Lanes8>(&self, r: &TravRay, t_min: f32, t_max: f32) -> (u32, [f32; WIDTH]) {
        let (mask, tn) = self.test_lanes::<N>(r, t_min, t_max);
        (mask, tn.store())
    }

    /// [`Node8::test`] with the entry distances left in lanes.
    #[inline(always)]
    pub fn test_lanes<N: Lanes8>(&self, r: &TravRay, t_min: f32, t_max: f32) -> (u32, N) {
        // (No closures here: they would not inherit `#[inline(always)]`, and the AVX2
        // backend must be inlined into its `#[target_feature]` caller.)
        let (nx, fx) = self.slab::<N>(r, 0);
        let (ny, fy) = self.slab::<N>(r, 1);
        let (nz, fz) = self.slab::<N>(r, 2);
        let tn = nx.max(ny).max(nz.max(N::splat(t_min)));
        let tf = fx
            .min(fy)
            .min(fz.min(N::splat(t_max)))
            .mul(N::splat(SLAB_SCALE));
        (tn.le(tf), tn)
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
fn place_children<N: Lanes8>(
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

/// `stack` as a fixed array of [`STACK8`] entries (grown once, then reused), so that
/// traversals keep their stack depth in a register instead of a `Vec`'s length in memory.
#[inline(always)]
fn fixed<T: Copy + Default>(stack: &mut Vec<T>) -> &mut [T] {
    if stack.len() < STACK8 {
        stack.resize(STACK8, T::default());
    }
    &mut stack[..]
}

/// The eight-wide BVH over triangle packets.
#[derive(Debug, Clone, Default)]
pub struct Bvh8 {
    /// Nodes, depth first.
    pub nodes: Vec<Node8>,
    /// Triangle packets in traversal order.
    pub tris: Vec<Tri4>,
    /// Root reference (inner index or leaf), `None` for an empty mesh.
    pub root: Option<u32>,
}

impl Bvh8 {
    /// Collapses `root` ([`collapse_greedy`]); `tri(k)` gives the k-th triangle of the leaf
    /// order and its id.
    pub fn collapse(root: &BuildNode, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> Self {
        let mut b = Bvh8::default();
        let r = collapse_greedy(root, tri, &mut b.nodes, &mut b.tris);
        b.root = Some(r);
        b
    }

    /// Closest hit with node backend `N` and triangle backend `L`, reusing `stack`.
    #[inline(always)]
    pub fn intersect_with<N: Lanes8, L: Lanes>(
        &self,
        ray: &Ray32,
        stack: &mut Vec<(u32, f32)>,
    ) -> Hit32 {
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
                    // the branch-free `sort_children`, which gives the same order).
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
                    let (mask, ts, us, vs) = p.intersect::<L>(pre, t_min, t_max);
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

    /// Any hit in `(t_min, t_max)` with backends `N`, `L`, reusing `stack`.
    #[inline(always)]
    pub fn occluded_with<N: Lanes8, L: Lanes>(&self, ray: &Ray32, stack: &mut Vec<u32>) -> bool {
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
                    if p.intersect::<L>(pre, ray.t_min, ray.t_max).0 != 0 {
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

/// Traversal stack entries: a node adds at most [`WIDTH`] entries and the build bounds
/// the depth by 40 + 27 levels (see [`super::build`]), so 8 · 67 = 536 always suffice.
pub const STACK8: usize = STACK * 2;

/// Rays in flight in the interleaved batch traversals (12 measured 2-10% faster than 8 on
/// the bunny's incoherent rays once the child ordering became branch-free, and level on
/// the armadillo; 6 was slower on the bunny).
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
    /// packets.
    #[inline(always)]
    fn prefetch_ref(&self, r: u32) {
        if r & LEAF == 0 {
            prefetch(&self.nodes[r as usize], std::mem::size_of::<Node8>());
        } else {
            let range = leaf_range(r);
            prefetch(
                &self.tris[range.start],
                range.len() * std::mem::size_of::<Tri4>(),
            );
        }
    }

    /// One traversal step of `f` (a node or a leaf, then the next stack entry). Returns
    /// false when `f`'s traversal is finished. Exactly [`Bvh8::intersect_with`]'s algorithm.
    #[inline(always)]
    fn step<N: Lanes8, L: Lanes>(&self, f: &mut Flight) -> bool {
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
                let (mask, ts, us, vs) = p.intersect::<L>(&f.pre, f.t_min, f.t_max);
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
    /// get [`Hit32::MISS`] in `out` right away). Returns false when none is left.
    #[inline(always)]
    fn launch(&self, rays: &[Ray32], next: &mut usize, out: &mut [Hit32], f: &mut Flight) -> bool {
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
            out[i] = Hit32::MISS;
        }
        false
    }

    /// Closest hits of a batch into `out` (same length), [`IN_FLIGHT`] rays interleaved:
    /// each ray advances one node or leaf per round and prefetches what it reads next, so
    /// the memory latency of one ray overlaps with the work of the others (group
    /// prefetching). Each ray runs exactly [`Bvh8::intersect_with`], so the results are
    /// identical to tracing the rays one by one.
    #[inline(always)]
    pub fn intersect_stream<N: Lanes8, L: Lanes>(&self, rays: &[Ray32], out: &mut [Hit32]) {
        assert_eq!(rays.len(), out.len(), "one output per ray");
        if self.root.is_none() {
            out.fill(Hit32::MISS);
            return;
        }
        let mut fl: [Flight; IN_FLIGHT] = std::array::from_fn(|_| Flight::blank());
        let mut live = 0;
        let mut next = 0;
        while live < IN_FLIGHT && self.launch(rays, &mut next, out, &mut fl[live]) {
            live += 1;
        }
        while live > 0 {
            let mut s = 0;
            while s < live {
                if self.step::<N, L>(&mut fl[s]) {
                    s += 1;
                    continue;
                }
                out[fl[s].ray] = fl[s].best;
                if !self.launch(rays, &mut next, out, &mut fl[s]) {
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
    fn step_any<N: Lanes8, L: Lanes>(&self, f: &mut Flight) -> Option<bool> {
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
                if p.intersect::<L>(&f.pre, f.t_min, f.t_max).0 != 0 {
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
    pub fn occluded_stream<N: Lanes8, L: Lanes>(&self, rays: &[Ray32], out: &mut [bool]) {
        assert_eq!(rays.len(), out.len(), "one output per ray");
        let Some(root) = self.root else {
            out.fill(false);
            return;
        };
        let mut fl: [Flight; IN_FLIGHT] = std::array::from_fn(|_| Flight::blank());
        let mut next = 0;
        let launch = |next: &mut usize, out: &mut [bool], f: &mut Flight| {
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
                    f.cur = root;
                    f.ray = i;
                    f.sp = 0;
                    return true;
                }
                out[i] = false;
            }
            false
        };
        let mut live = 0;
        while live < IN_FLIGHT && launch(&mut next, out, &mut fl[live]) {
            live += 1;
        }
        while live > 0 {
            let mut s = 0;
            while s < live {
                let Some(occ) = self.step_any::<N, L>(&mut fl[s]) else {
                    s += 1;
                    continue;
                };
                out[fl[s].ray] = occ;
                if !launch(&mut next, out, &mut fl[s]) {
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

#[cfg(test)]
mod tests {
    //! The AVX2 backend (when the CPU has it) and the interleaved traversals against the
    //! scalar one-ray reference `intersect_with::<Scalar8, Scalar4>`, bit for bit.
    use super::*;
    use crate::accel::build::{build, BuildParams, PrimRef};
    use crate::accel::simd::{
        intersect8_isa, intersect8_stream_isa, occluded8_isa, occluded8_stream_isa, Isa, Scalar4,
        Scalar8,
    };
    use glam::{Vec3A, Vec4};
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn soup(r: &mut Pcg64, n: usize) -> Vec<[[f32; 3]; 3]> {
        (0..n)
            .map(|_| {
                let c: [f32; 3] = std::array::from_fn(|_| r.gen_range(-1.0..1.0));
                let s = if r.gen_bool(0.1) { 0.5 } else { 0.05 };
                std::array::from_fn(|_| std::array::from_fn(|a| c[a] + r.gen_range(-s..s)))
            })
            .collect()
    }

    fn bvh(tris: &[[[f32; 3]; 3]]) -> Bvh8 {
        let prims = tris
            .iter()
            .enumerate()
            .map(|(i, t)| {
                let [a, b, c] = t.map(Vec3A::from);
                PrimRef {
                    bounds: Box3 {
                        min: a.min(b).min(c),
                        max: a.max(b).max(c),
                    },
                    index: i as u32,
                }
            })
            .collect();
        let tree = build(prims, BuildParams::default());
        let tri = |k: usize| (tris[tree.order[k] as usize], tree.order[k]);
        Bvh8::collapse(tree.root.as_ref().unwrap(), &tri)
    }

    #[test]
    fn branch_free_child_order_equals_a_stable_sort() {
        // Every mask, distances drawn from a few values so ties are common.
        let mut r = Pcg64::seed_from_u64(3);
        let child: [u32; WIDTH] = std::array::from_fn(|i| 100 + i as u32);
        for mask in 1u32..256 {
            for _ in 0..20 {
                let d: [f32; WIDTH] = std::array::from_fn(|_| r.gen_range(0..4) as f32 * 0.5);
                let mut want: Vec<(u32, f32)> = (0..WIDTH)
                    .filter(|&i| mask >> i & 1 != 0)
                    .map(|i| (child[i], d[i]))
                    .collect();
                want.sort_by(|a, b| a.1.total_cmp(&b.1)); // stable: ties keep lane order
                let mut st = [(0u32, 0f32); WIDTH + 3];
                let k = place_children(mask, Scalar8(d), &child, &mut st, 3);
                let mut got = st[3..3 + k].to_vec();
                got.reverse(); // nearest on top
                assert_eq!(got, want, "mask {mask:08b}, d {d:?}");
            }
        }
    }

    #[test]
    fn backends_and_streams_equal_the_scalar_reference() {
        let mut r = Pcg64::seed_from_u64(88);
        for n in [1usize, 6, 70, 3000] {
            let tris = soup(&mut r, n);
            let b = bvh(&tris);
            let rays: Vec<Ray32> = (0..2000)
                .map(|_| {
                    let o: [f32; 3] = std::array::from_fn(|_| r.gen_range(-2.0..2.0));
                    let t: [f32; 3] = std::array::from_fn(|_| r.gen_range(-0.8..0.8));
                    Ray32::new(o, std::array::from_fn(|a| t[a] - o[a]))
                })
                .collect();
            let mut st = Vec::new();
            let mut st2 = Vec::new();
            let want: Vec<Hit32> = rays
                .iter()
                .map(|x| b.intersect_with::<Scalar8, Scalar4>(x, &mut st))
                .collect();
            let want_occ: Vec<bool> = rays
                .iter()
                .map(|x| b.occluded_with::<Scalar8, Scalar4>(x, &mut st2))
                .collect();
            assert!(n < 70 || want.iter().any(|h| h.is_hit()));
            let mut out = vec![Hit32::MISS; rays.len()];
            let mut occ = vec![false; rays.len()];
            b.intersect_stream::<Scalar8, Vec4>(&rays, &mut out);
            assert_eq!(out, want, "scalar-node stream, n = {n}");
            b.occluded_stream::<Scalar8, Scalar4>(&rays, &mut occ);
            assert_eq!(occ, want_occ, "scalar any-hit stream, n = {n}");
            // Every backend this CPU has (the others fall back, and are tested where run).
            for isa in Isa::ALL.into_iter().filter(|i| i.available()) {
                intersect8_isa(isa, &b, &rays, &mut out, &mut st);
                assert_eq!(out, want, "{isa:?} one-ray traversal, n = {n}");
                intersect8_stream_isa(isa, &b, &rays, &mut out);
                assert_eq!(out, want, "{isa:?} stream, n = {n}");
                occluded8_isa(isa, &b, &rays, &mut occ, &mut st2);
                assert_eq!(occ, want_occ, "{isa:?} any-hit, n = {n}");
                occluded8_stream_isa(isa, &b, &rays, &mut occ);
                assert_eq!(occ, want_occ, "{isa:?} any-hit stream, n = {n}");
                // Batches around the number of rays in flight: launch, retire and refill.
                for len in [
                    1,
                    IN_FLIGHT - 1,
                    IN_FLIGHT,
                    IN_FLIGHT + 1,
                    2 * IN_FLIGHT + 3,
                ] {
                    intersect8_stream_isa(isa, &b, &rays[..len], &mut out[..len]);
                    assert_eq!(out[..len], want[..len], "{isa:?} stream of {len}, n = {n}");
                    occluded8_stream_isa(isa, &b, &rays[..len], &mut occ[..len]);
                    assert_eq!(
                        occ[..len],
                        want_occ[..len],
                        "{isa:?} any-hit stream of {len}, n = {n}"
                    );
                }
            }
        }
    }
}
