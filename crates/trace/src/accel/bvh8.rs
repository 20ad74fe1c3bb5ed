//! An eight-wide BVH collapsed from the binary SAH tree, with 8-lane node tests
//! (AVX2 when the CPU has it, a scalar fallback otherwise) and 8-wide triangle leaves.
//!
//! Collapse: by default SAH-optimal ([`Bvh8::collapse`], dynamic programming, Ylitie et al.
//! 2017), or greedy ([`Bvh8::collapse_greedy`]; Wald et al. 2008, "Getting rid of packets";
//! Embree's BVH8): starting from a binary node's two children, the inner child of largest
//! surface area is repeatedly replaced by its two children until there are eight or only
//! leaves remain. A node holds its eight child boxes in SoA layout (`b[plane][lane]`: min x, y, z, max x, y, z), so one
//! [`Lanes8`] operation tests eight boxes; nodes are 256 bytes, 64-byte aligned (four cache
//! lines, boxes first). Leaves are runs of [`Tri8`] packets in traversal order, tested with
//! the same [`Lanes8`] backend (one AVX2 test for a leaf of up to eight triangles: on the
//! bunny's incoherent rays 5-8% faster than two four-wide SSE tests, with the DP below
//! merging leaves into 5.8 triangles per packet instead of 3.8).
//!
//! Closest hit: the children a ray enters are visited nearest entry distance first (the
//! distances come out of the slab test itself, so the order is by distance, not by direction
//! sign); the far ones wait on a stack with their entry distance and are dropped when a
//! closer hit is known. Any hit: the same test, no ordering, first triangle found wins.
//!
//! Robustness is [`super::slab`]'s: `(plane − o)·(1/d)` in f32 with the exit distance and
//! the current closest hit widened by `1 + 2·γ(3)` (Ize 2013), inverse directions clamped
//! to ±f32::MAX so no NaN arises. Both lane backends do the same IEEE operations in the same
//! order (no fused multiply-add), so they return bit-identical results.
//!
//! Child references ([`leaf_ref`], [`leaf_range`]): an inner node's index, or, with the
//! [`LEAF`] bit, a run of at most 15 packets (4 bits of count, 27 bits of start).

use super::build::{Box3, BuildNode};
use super::simd::{prefetch_lines, Lanes8};
use super::slab::{outward, TravRay, SLAB_SCALE};
use super::triangle::{RayPre, Tri8};
use super::{Hit32, Ray32};

/// Children per node.
pub const WIDTH: usize = 8;

/// High bit of a child reference: a leaf.
pub const LEAF: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const START_MASK: u32 = (1 << COUNT_SHIFT) - 1;

/// A leaf reference: `count` packets starting at `start`.
#[inline]
pub fn leaf_ref(start: usize, count: usize) -> u32 {
    debug_assert!(count > 0 && count < 16 && start <= START_MASK as usize);
    LEAF | ((count as u32) << COUNT_SHIFT) | start as u32
}

/// The packet range of a leaf reference.
#[inline(always)]
pub fn leaf_range(r: u32) -> std::ops::Range<usize> {
    let start = (r & START_MASK) as usize;
    let count = ((r & !LEAF) >> COUNT_SHIFT) as usize;
    start..start + count
}

/// An eight-wide node: child boxes (SoA) and child references.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Node8 {
    /// `b[plane][lane]`: min x, min y, min z, max x, max y, max z.
    pub b: [[f32; WIDTH]; 6],
    /// Inner node index, or [`LEAF`]-tagged packet range; unused lanes have empty boxes.
    pub child: [u32; WIDTH],
}

impl Node8 {
    /// Sets lane `lane` to child reference `child` with bounds `bounds`, stored moved
    /// outward ([`outward`]: so that rays lying in a face plane are never culled).
    fn set(&mut self, lane: usize, child: u32, bounds: &Box3) {
        self.child[lane] = child;
        let (min, max) = outward(bounds.min.to_array(), bounds.max.to_array());
        for axis in 0..3 {
            self.b[axis][lane] = min[axis];
            self.b[axis + 3][lane] = max[axis];
        }
    }

    /// A node with every lane empty (an inverted box no ray enters).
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

/// Triangles per leaf packet.
pub const PACKET: u32 = 8;
/// Cache lines of a [`Tri8`] packet (and one more than a [`Node8`]'s four).
const PREFETCH_LINES: usize = std::mem::size_of::<Tri8>() / 64;
const _: () =
    assert!(std::mem::size_of::<Tri8>().is_multiple_of(64) && std::mem::align_of::<Tri8>() == 64);

/// The cost model of the SAH-optimal collapse ([`Bvh8::collapse_with`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollapseParams {
    /// SAH cost of a wide node test relative to one packet test.
    pub node_cost: f32,
    /// Largest leaf the collapse may form by merging binary subtrees, in triangles (binary
    /// leaves larger than this stay as they are).
    pub max_leaf: u32,
}

impl Default for CollapseParams {
    fn default() -> Self {
        Self {
            node_cost: 1.0,
            max_leaf: 8,
        }
    }
}

/// What a binary subtree becomes when it may use `i` slots of a wide node.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Choice {
    /// One slot: a leaf holding all its triangles.
    Leaf,
    /// One slot: a wide node whose slots hold the left child's subtree in `k` slots and
    /// the right's in `8 − k`.
    Node(u8),
    /// `i` slots: the left child's subtree in `k`, the right's in `i − k`.
    Split(u8),
    /// `i` slots: as with `i − 1`.
    Fewer,
}

/// The SAH-optimal collapse of a binary tree into an eight-wide one (Ylitie, Karras,
/// Laine 2017, "Efficient incoherent ray traversal on GPUs through compressed wide BVHs",
/// §3.1), by dynamic programming over the binary nodes: `cost[i − 1]` is the least SAH cost
/// (half-areas × test costs: a wide node [`CollapseParams::node_cost`], a packet of
/// [`PACKET`] triangles 1) of representing a subtree in at most `i` slots of its parent.
/// One slot holds a leaf (a subtree of at most [`CollapseParams::max_leaf`] triangles,
/// which may merge binary leaves) or a
/// new wide node, whose eight slots are shared between the two children; `i > 1` slots are
/// shared between the children directly. Unlike the greedy collapse (open the largest child
/// until eight), it fills nodes where that pays and merges small leaves.
#[derive(Debug)]
struct Plan {
    cost: [f32; WIDTH],
    choice: [Choice; WIDTH],
    bounds: Box3,
    /// The subtree's triangles: `start..start + count` of the leaf order.
    start: u32,
    count: u32,
    kids: Option<Box<[Plan; 2]>>,
}

impl Plan {
    fn new(node: &BuildNode, p: &CollapseParams) -> Plan {
        match node {
            BuildNode::Leaf {
                bounds,
                start,
                count,
            } => {
                let c = bounds.half_area() * count.div_ceil(PACKET) as f32;
                Plan {
                    cost: [c; WIDTH],
                    choice: [Choice::Leaf; WIDTH],
                    bounds: *bounds,
                    start: *start,
                    count: *count,
                    kids: None,
                }
            }
            BuildNode::Inner {
                bounds, children, ..
            } => {
                let (l, r) = (Plan::new(&children[0], p), Plan::new(&children[1], p));
                let (start, count) = (l.start.min(r.start), l.count + r.count);
                let area = bounds.half_area();
                let mut cost = [f32::INFINITY; WIDTH];
                let mut choice = [Choice::Fewer; WIDTH];
                // Both children in `i` slots: the best split of them.
                let best_split = |i: usize| {
                    (1..i)
                        .map(|k| (l.cost[k - 1] + r.cost[i - k - 1], k))
                        .fold((f32::INFINITY, 1), |a, b| if b.0 < a.0 { b } else { a })
                };
                let (c_int, k_int) = best_split(WIDTH);
                let c_node = area * p.node_cost + c_int;
                let c_leaf = if count <= p.max_leaf {
                    area * count.div_ceil(PACKET) as f32
                } else {
                    f32::INFINITY
                };
                if c_leaf <= c_node {
                    (cost[0], choice[0]) = (c_leaf, Choice::Leaf);
                } else {
                    (cost[0], choice[0]) = (c_node, Choice::Node(k_int as u8));
                }
                for i in 2..=WIDTH {
                    let (c, k) = best_split(i);
                    if c < cost[i - 2] {
                        (cost[i - 1], choice[i - 1]) = (c, Choice::Split(k as u8));
                    } else {
                        (cost[i - 1], choice[i - 1]) = (cost[i - 2], Choice::Fewer);
                    }
                }
                Plan {
                    cost,
                    choice,
                    bounds: *bounds,
                    start,
                    count,
                    kids: Some(Box::new([l, r])),
                }
            }
        }
    }

    /// Appends the slot contents of this subtree given `i` slots: `(subtree, as a leaf)`.
    fn slots<'a>(&'a self, i: usize, out: &mut Vec<(&'a Plan, bool)>) {
        match self.choice[i - 1] {
            Choice::Fewer => self.slots(i - 1, out),
            Choice::Split(k) => {
                let kids = self.kids.as_ref().expect("a split plan has children");
                kids[0].slots(k as usize, out);
                kids[1].slots(i - k as usize, out);
            }
            Choice::Leaf => out.push((self, true)),
            Choice::Node(_) => out.push((self, false)),
        }
    }
}

/// The eight-wide BVH over triangle packets.
#[derive(Debug, Clone, Default)]
pub struct Bvh8 {
    /// Nodes, depth first.
    pub nodes: Vec<Node8>,
    /// Triangle packets in traversal order.
    pub tris: Vec<Tri8>,
    /// Root reference (inner index or leaf), `None` for an empty mesh.
    pub root: Option<u32>,
}

impl Bvh8 {
    /// Collapses `root` by the SAH-optimal cut (dynamic programming over the binary
    /// tree); `tri(k)` gives the k-th triangle of the leaf order and its id.
    pub fn collapse(root: &BuildNode, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> Self {
        Self::collapse_with(root, &CollapseParams::default(), tri)
    }

    /// [`Bvh8::collapse`] with the cost model `params`.
    pub fn collapse_with(
        root: &BuildNode,
        params: &CollapseParams,
        tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    ) -> Self {
        let plan = Plan::new(root, params);
        let mut b = Bvh8::default();
        let r = match plan.choice[0] {
            Choice::Leaf => b.leaf(plan.start, plan.count, tri),
            _ => b.emit_node(&plan, tri),
        };
        b.root = Some(r);
        b
    }

    /// The packets of triangles `start..start + count` of the leaf order, as a leaf
    /// reference.
    fn leaf(&mut self, start: u32, count: u32, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> u32 {
        let first = self.tris.len();
        let items: Vec<_> = (start as usize..(start + count) as usize)
            .map(tri)
            .collect();
        for chunk in items.chunks(PACKET as usize) {
            self.tris.push(Tri8::pack(chunk));
        }
        leaf_ref(first, self.tris.len() - first)
    }

    /// A wide node for `plan` (an inner binary node whose choice for one slot is a node).
    fn emit_node(&mut self, plan: &Plan, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> u32 {
        let Choice::Node(k) = plan.choice[0] else {
            unreachable!("emit_node on a plan whose one-slot choice is not a node")
        };
        let kids = plan.kids.as_ref().expect("an inner plan has children");
        let mut slots = Vec::with_capacity(WIDTH);
        kids[0].slots(k as usize, &mut slots);
        kids[1].slots(WIDTH - k as usize, &mut slots);
        let idx = self.nodes.len();
        self.nodes.push(Node8::EMPTY);
        for (lane, &(sub, as_leaf)) in slots.iter().enumerate() {
            let r = if as_leaf {
                self.leaf(sub.start, sub.count, tri)
            } else {
                self.emit_node(sub, tri)
            };
            self.nodes[idx].set(lane, r, &sub.bounds);
        }
        idx as u32
    }

    /// Collapses `root` greedily (the first sessions' method; Wald et al. 2008, Embree):
    /// starting from a binary node's two children, the inner child of largest surface area
    /// is repeatedly replaced by its two children until there are eight or only leaves
    /// remain, and every binary leaf becomes a leaf of packets. `tri(k)` gives the k-th
    /// triangle of the leaf order and its id.
    pub fn collapse_greedy(root: &BuildNode, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> Self {
        let mut b = Bvh8::default();
        let r = b.emit_greedy(root, tri);
        b.root = Some(r);
        b
    }

    /// The greedy collapse of `node`, appended depth first; returns its reference.
    fn emit_greedy(
        &mut self,
        node: &BuildNode,
        tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    ) -> u32 {
        match node {
            BuildNode::Leaf { start, count, .. } => self.leaf(*start, *count, tri),
            BuildNode::Inner { children, .. } => {
                let mut kids: Vec<&BuildNode> = vec![&children[0], &children[1]];
                while kids.len() < WIDTH {
                    let pick = kids
                        .iter()
                        .enumerate()
                        .filter(|(_, k)| matches!(k, BuildNode::Inner { .. }))
                        .max_by(|a, b| {
                            a.1.bounds()
                                .half_area()
                                .total_cmp(&b.1.bounds().half_area())
                        })
                        .map(|(i, _)| i);
                    let Some(i) = pick else { break };
                    let BuildNode::Inner { children: gc, .. } = kids[i] else {
                        break;
                    };
                    kids[i] = &gc[0];
                    kids.insert(i + 1, &gc[1]);
                }
                let idx = self.nodes.len();
                self.nodes.push(Node8::EMPTY);
                for (lane, k) in kids.iter().enumerate() {
                    let r = self.emit_greedy(k, tri);
                    self.nodes[idx].set(lane, r, &k.bounds());
                }
                idx as u32
            }
        }
    }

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

/// Traversal stack entries: a node adds at most [`WIDTH`] entries and the build bounds
/// the depth by 40 + 27 levels (see [`super::build`]), so 8 · 67 = 536 always suffice.
pub const STACK8: usize = 640;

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

#[cfg(test)]
mod tests {
    //! The AVX2 backend (when the CPU has it) and the interleaved traversals against the
    //! scalar one-ray reference `intersect_with::<Scalar8>`, bit for bit.
    use super::*;
    use crate::accel::build::{build, BuildParams, PrimRef};
    use crate::accel::simd::{
        intersect8_isa, intersect8_stream_isa, occluded8_isa, occluded8_stream_isa, Isa, Scalar8,
    };
    use glam::Vec3A;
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

    /// The BVH of `tris` by the SAH-optimal collapse, or the greedy one.
    fn bvh_with(tris: &[[[f32; 3]; 3]], params: BuildParams, greedy: bool) -> Bvh8 {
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
        let tree = build(prims, params);
        let tri = |k: usize| (tris[tree.order[k] as usize], tree.order[k]);
        let root = tree.root.as_ref().unwrap();
        if greedy {
            Bvh8::collapse_greedy(root, &tri)
        } else {
            Bvh8::collapse(root, &tri)
        }
    }

    /// The collapse's cost model evaluated on a finished tree, in f64: every wide node
    /// costs `node_cost` × its box's half-area, every leaf its packet count × its box's.
    fn model_cost(b: &Bvh8, node_cost: f32) -> f64 {
        let half = |n: &Node8, l: usize| {
            let d: [f64; 3] =
                std::array::from_fn(|a| f64::from(n.b[a + 3][l]) - f64::from(n.b[a][l]));
            d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
        };
        let root = b.root.unwrap();
        if root & LEAF != 0 {
            return 0.0; // a single leaf: nothing to choose
        }
        // The root node's own box: the union of its children's.
        let r = &b.nodes[root as usize];
        let lanes = r.child.iter().take_while(|&&c| c != 0).count();
        let ext = |a: usize, f: fn(f32, f32) -> f32, init: f32| {
            (0..lanes).map(|l| r.b[a][l]).fold(init, f)
        };
        let d: [f64; 3] = std::array::from_fn(|a| {
            f64::from(ext(a + 3, f32::max, f32::NEG_INFINITY))
                - f64::from(ext(a, f32::min, f32::INFINITY))
        });
        let mut cost = f64::from(node_cost) * (d[0] * d[1] + d[1] * d[2] + d[2] * d[0]);
        for n in &b.nodes {
            for l in 0..WIDTH {
                let c = n.child[l];
                if c == 0 {
                    break;
                }
                cost += half(n, l)
                    * if c & LEAF != 0 {
                        leaf_range(c).len() as f64
                    } else {
                        f64::from(node_cost)
                    };
            }
        }
        cost
    }

    #[test]
    fn sah_optimal_collapse_keeps_every_triangle_and_never_costs_more_than_greedy() {
        let mut r = Pcg64::seed_from_u64(5);
        for (n, tc) in [
            (1usize, 1.0f32),
            (9, 1.0),
            (200, 1.0),
            (200, 0.5),
            (5000, 0.5),
            (5000, 0.25),
        ] {
            let tris = soup(&mut r, n);
            let params = BuildParams {
                traversal_cost: tc,
                ..BuildParams::default()
            };
            let (dp, greedy) = (
                bvh_with(&tris, params, false),
                bvh_with(&tris, params, true),
            );
            for b in [&dp, &greedy] {
                // Every triangle exactly once, each leaf at most `max_leaf` (8, the binary
                // build's too) triangles in one packet, and
                // lanes filled from 0.
                let mut ids: Vec<u32> = b
                    .tris
                    .iter()
                    .flat_map(|p| p.prim.iter().copied().filter(|&i| i != u32::MAX))
                    .collect();
                ids.sort_unstable();
                assert_eq!(ids, (0..n as u32).collect::<Vec<_>>(), "n = {n}");
                for node in &b.nodes {
                    let used = node.child.iter().take_while(|&&c| c != 0).count();
                    assert!(
                        used >= 2 || b.nodes.len() == 1,
                        "n = {n}: node with {used} children"
                    );
                    assert!(node.child[used..].iter().all(|&c| c == 0));
                    for &c in &node.child[..used] {
                        if c & LEAF != 0 {
                            assert_eq!(leaf_range(c).len(), 1);
                        }
                    }
                }
            }
            let (cd, cg) = (model_cost(&dp, 1.0), model_cost(&greedy, 1.0));
            assert!(
                cd <= cg * (1.0 + 1e-5),
                "n = {n}, tc = {tc}: SAH-optimal {cd} > greedy {cg}"
            );
        }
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
            for greedy in [false, true] {
                let b = bvh_with(&tris, BuildParams::default(), greedy);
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
                    .map(|x| b.intersect_with::<Scalar8>(x, &mut st))
                    .collect();
                let want_occ: Vec<bool> = rays
                    .iter()
                    .map(|x| b.occluded_with::<Scalar8>(x, &mut st2))
                    .collect();
                assert!(n < 70 || want.iter().any(|h| h.is_hit()));
                let mut out = vec![Hit32::MISS; rays.len()];
                let mut occ = vec![false; rays.len()];
                b.intersect_stream::<Scalar8>(&rays, &mut out);
                assert_eq!(out, want, "scalar-node stream, n = {n}");
                b.occluded_stream::<Scalar8>(&rays, &mut occ);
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
}
