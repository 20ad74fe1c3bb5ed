//! A four-wide BVH collapsed from the binary SAH tree, with SIMD node tests.
//!
//! Collapse (Wald et al. 2008, "Getting rid of packets"; Embree's BVH4): starting from a
//! binary node's two children, the inner child of largest surface area is repeatedly
//! replaced by its two children until there are four or only leaves remain. Nodes are
//! stored depth first in one array; a node holds its four child boxes in SoA layout
//! (`b[plane][lane]`, planes min x,y,z then max x,y,z) so one [`Lanes`] operation tests four
//! boxes. Leaves hold runs of [`Tri4`] packets, triangles in traversal order.
//!
//! Traversal visits hit children nearest first (sorted by entry distance), keeps the far
//! ones on a stack with their entry distance and drops them when a closer hit is known.
//!
//! Robustness (Ize 2013, "Robust BVH ray traversal"): the slab test computes
//! `(plane − o)·(1/d)` in f32 and multiplies the exit distance by `1 + 2·γ(3)`, with
//! `γ(n) = n·u/(1 − n·u)`, `u = 2⁻²⁴`, which bounds the rounding of those two operations;
//! the same factor widens the comparison against the current closest hit. Boxes are exact
//! f32 min/max of f32 vertices, so traversal never culls a box the ray truly enters.
//! Inverse directions are clamped to ±f32::MAX so no NaN can arise (0·∞).

use super::build::{Box3, BuildNode};
use super::simd::Lanes;
use super::triangle::{RayPre, Tri4, TriPacket};
use super::{Hit32, Ray32};

/// `1 + 2·γ(3)` for f32 (Ize 2013; pbrt-v4 `Bounds3::IntersectP`).
pub const SLAB_SCALE: f32 = 1.0 + 2.0 * GAMMA3;
/// `γ(3) = 3u / (1 − 3u)` with the f32 unit roundoff `u = 2⁻²⁴`, rounded up.
const GAMMA3: f32 = 3.0 * (f32::EPSILON * 0.5) / (1.0 - 3.0 * (f32::EPSILON * 0.5)) * 1.0001;

/// High bit of a child reference: a leaf.
pub const LEAF: u32 = 1 << 31;
const COUNT_SHIFT: u32 = 27;
const START_MASK: u32 = (1 << COUNT_SHIFT) - 1;
/// Traversal stack depth: at most 4 entries per level (any-hit), build depth ≤ 40 + 27.
pub const STACK: usize = 320;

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

/// A four-wide node: child boxes (SoA) and child references.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct Node4 {
    /// `b[plane][lane]`: min x, min y, min z, max x, max y, max z.
    pub b: [[f32; 4]; 6],
    /// Inner node index, or [`LEAF`]-tagged packet range; unused lanes have empty boxes.
    pub child: [u32; 4],
}

/// Per-ray traversal constants.
#[derive(Debug, Clone, Copy)]
pub struct TravRay {
    /// Origin.
    pub org: [f32; 3],
    /// Clamped inverse direction.
    pub idir: [f32; 3],
    /// Plane index of the near slab per axis (`axis` or `axis + 3`).
    pub near: [usize; 3],
    /// Plane index of the far slab per axis.
    pub far: [usize; 3],
}

impl TravRay {
    /// Precomputes; `None` for rays with non-finite or zero direction or non-finite origin.
    #[inline(always)]
    pub fn new(ray: &Ray32) -> Option<Self> {
        // Component by component (no iterator chains or array maps): keeps the per-ray
        // setup in registers.
        let [ox, oy, oz] = ray.origin;
        let [dx, dy, dz] = ray.dir;
        let finite = ox.is_finite()
            & oy.is_finite()
            & oz.is_finite()
            & dx.is_finite()
            & dy.is_finite()
            & dz.is_finite();
        if !finite || (dx == 0.0 && dy == 0.0 && dz == 0.0) {
            return None;
        }
        // One packed division for the three components; clamping to ±f32::MAX is exactly
        // `inv_clamped` (1/d is ±∞ only where it overflows, with the sign of d; never NaN
        // for finite d).
        let idir = (glam::Vec3A::ONE / glam::Vec3A::new(dx, dy, dz))
            .max(glam::Vec3A::splat(-f32::MAX))
            .min(glam::Vec3A::splat(f32::MAX))
            .to_array();
        let near = [
            if idir[0] < 0.0 { 3 } else { 0 },
            if idir[1] < 0.0 { 4 } else { 1 },
            if idir[2] < 0.0 { 5 } else { 2 },
        ];
        Some(Self {
            org: ray.origin,
            idir,
            near,
            far: [(near[0] + 3) % 6, (near[1] + 3) % 6, (near[2] + 3) % 6],
        })
    }
}

/// `1/d`, clamped to ±`f32::MAX` (sign of `d`) where it overflows, so `0·(1/d)` is never NaN:
/// the scalar definition [`TravRay::new`]'s packed form is tested against.
#[cfg(test)]
fn inv_clamped(d: f32) -> f32 {
    let r = 1.0 / d;
    if r.is_finite() {
        r
    } else {
        f32::MAX.copysign(d)
    }
}

impl Node4 {
    /// Mask of children the ray enters within `(t_min, t_max·SLAB_SCALE)`, and entry distances.
    #[inline(always)]
    pub fn test<L: Lanes>(&self, r: &TravRay, t_min: f32, t_max: f32) -> (u32, [f32; 4]) {
        let slab = |axis: usize| {
            let o = L::splat(r.org[axis]);
            let id = L::splat(r.idir[axis]);
            let n = L::load(&self.b[r.near[axis]]).sub(o).mul(id);
            let f = L::load(&self.b[r.far[axis]]).sub(o).mul(id);
            (n, f)
        };
        let (nx, fx) = slab(0);
        let (ny, fy) = slab(1);
        let (nz, fz) = slab(2);
        let tn = nx.max(ny).max(nz.max(L::splat(t_min)));
        let tf = fx
            .min(fy)
            .min(fz.min(L::splat(t_max)))
            .mul(L::splat(SLAB_SCALE));
        (tn.le(tf), tn.store())
    }
}

/// A wide node of [`WideNode::WIDTH`] child boxes, as the shared collapse builds it.
pub trait WideNode {
    /// Children per node.
    const WIDTH: usize;
    /// A node with every lane empty (an inverted box no ray enters).
    fn empty() -> Self;
    /// Sets lane `lane` to child reference `child` with bounds `bounds`.
    fn set(&mut self, lane: usize, child: u32, bounds: &Box3);
}

impl WideNode for Node4 {
    const WIDTH: usize = 4;
    fn empty() -> Self {
        Node4 {
            b: [
                [f32::INFINITY; 4],
                [f32::INFINITY; 4],
                [f32::INFINITY; 4],
                [f32::NEG_INFINITY; 4],
                [f32::NEG_INFINITY; 4],
                [f32::NEG_INFINITY; 4],
            ],
            child: [0; 4],
        }
    }
    fn set(&mut self, lane: usize, child: u32, bounds: &Box3) {
        self.child[lane] = child;
        for axis in 0..3 {
            self.b[axis][lane] = bounds.min[axis];
            self.b[axis + 3][lane] = bounds.max[axis];
        }
    }
}

/// The greedy collapse of a binary tree into a `Nd::WIDTH`-wide one, shared by the four-
/// and eight-wide BVHs (Wald et al. 2008; Embree): starting from a binary node's two
/// children, the inner child of largest surface area is repeatedly replaced by its two
/// children until there are `WIDTH` or only leaves remain; nodes go to `nodes` depth first,
/// leaves become runs of packets `P` in `tris` (`tri(k)` gives the k-th triangle of the
/// leaf order and its id). Returns the root reference.
pub fn collapse_greedy<Nd: WideNode, P: TriPacket>(
    node: &BuildNode,
    tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32),
    nodes: &mut Vec<Nd>,
    tris: &mut Vec<P>,
) -> u32 {
    match node {
        BuildNode::Leaf { start, count, .. } => {
            let first = tris.len();
            let items: Vec<_> = (*start as usize..(*start + *count) as usize)
                .map(tri)
                .collect();
            for chunk in items.chunks(P::LANES) {
                tris.push(P::pack(chunk));
            }
            leaf_ref(first, tris.len() - first)
        }
        BuildNode::Inner { children, .. } => {
            let mut kids: Vec<&BuildNode> = vec![&children[0], &children[1]];
            while kids.len() < Nd::WIDTH {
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
            let idx = nodes.len();
            nodes.push(Nd::empty());
            for (lane, k) in kids.iter().enumerate() {
                let r = collapse_greedy(k, tri, nodes, tris);
                nodes[idx].set(lane, r, &k.bounds());
            }
            idx as u32
        }
    }
}

/// The wide BVH over triangle packets.
#[derive(Debug, Clone, Default)]
pub struct Bvh4 {
    /// Nodes, depth first.
    pub nodes: Vec<Node4>,
    /// Triangle packets in traversal order.
    pub tris: Vec<Tri4>,
    /// Root reference (inner index or leaf), `None` for an empty mesh.
    pub root: Option<u32>,
}

impl Bvh4 {
    /// Collapses `root` ([`collapse_greedy`]); `tri(k)` gives the k-th triangle of the leaf
    /// order and its id.
    pub fn collapse(root: &BuildNode, tri: &dyn Fn(usize) -> ([[f32; 3]; 3], u32)) -> Self {
        let mut b = Bvh4::default();
        let r = collapse_greedy(root, tri, &mut b.nodes, &mut b.tris);
        b.root = Some(r);
        b
    }

    /// Closest hit, with the lane backend `L`.
    #[inline]
    pub fn intersect<L: Lanes>(&self, ray: &Ray32) -> Hit32 {
        self.intersect_with::<L>(ray, &mut Vec::with_capacity(STACK))
    }

    /// Closest hit, reusing `stack` (cleared here) as the traversal stack.
    #[inline]
    pub fn intersect_with<L: Lanes>(&self, ray: &Ray32, stack: &mut Vec<(u32, f32)>) -> Hit32 {
        stack.clear();
        let mut best = Hit32::MISS;
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return best;
        };
        let pre = RayPre::new(ray.origin, ray.dir);
        let t_min = ray.t_min;
        let mut t_max = ray.t_max;
        let mut cur = root;
        'traverse: loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (mask, tn) = n.test::<L>(&tr, t_min, t_max);
                if mask != 0 {
                    if mask & (mask - 1) == 0 {
                        cur = n.child[mask.trailing_zeros() as usize];
                        continue 'traverse;
                    }
                    let mut c = [(0u32, 0f32); 4];
                    let mut k = 0;
                    let mut m = mask;
                    while m != 0 {
                        let i = m.trailing_zeros() as usize;
                        c[k] = (n.child[i], tn[i]);
                        k += 1;
                        m &= m - 1;
                    }
                    // Insertion sort by entry distance, nearest first.
                    for i in 1..k {
                        let x = c[i];
                        let mut j = i;
                        while j > 0 && c[j - 1].1 > x.1 {
                            c[j] = c[j - 1];
                            j -= 1;
                        }
                        c[j] = x;
                    }
                    for &e in c[1..k].iter().rev() {
                        stack.push(e);
                    }
                    cur = c[0].0;
                    continue 'traverse;
                }
            } else {
                for p in &self.tris[leaf_range(cur)] {
                    let (mask, ts, us, vs) = p.intersect::<L>(&pre, t_min, t_max);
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

    /// Any hit in `(t_min, t_max)`: stops at the first triangle found.
    #[inline]
    pub fn occluded<L: Lanes>(&self, ray: &Ray32) -> bool {
        self.occluded_with::<L>(ray, &mut Vec::with_capacity(STACK))
    }

    /// Any hit, reusing `stack` (cleared here).
    #[inline]
    pub fn occluded_with<L: Lanes>(&self, ray: &Ray32, stack: &mut Vec<u32>) -> bool {
        stack.clear();
        let (Some(root), Some(tr)) = (self.root, TravRay::new(ray)) else {
            return false;
        };
        let pre = RayPre::new(ray.origin, ray.dir);
        let mut cur = root;
        loop {
            if cur & LEAF == 0 {
                let n = &self.nodes[cur as usize];
                let (mask, _) = n.test::<L>(&tr, ray.t_min, ray.t_max);
                let mut m = mask;
                while m != 0 {
                    let i = m.trailing_zeros() as usize;
                    m &= m - 1;
                    stack.push(n.child[i]);
                }
            } else {
                for p in &self.tris[leaf_range(cur)] {
                    if p.intersect::<L>(&pre, ray.t_min, ray.t_max).0 != 0 {
                        return true;
                    }
                }
            }
            match stack.pop() {
                Some(c) => cur = c,
                None => return false,
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn packed_inverse_direction_equals_the_scalar_clamp() {
        let special = [
            0.0f32,
            -0.0,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-45,
            -1e-45,
            1e-39,
            2.9e-39,
            -2.9e-39,
            1.0,
            -3.5,
            f32::MAX,
            -f32::MAX,
        ];
        let mut r = Pcg64::seed_from_u64(11);
        let mut values: Vec<f32> = special.to_vec();
        values.extend(
            (0..3000)
                .map(|_| f32::from_bits(r.gen::<u32>()))
                .filter(|x| x.is_finite()),
        );
        for w in values.windows(3) {
            let ray = Ray32::new([0.0; 3], [w[0], w[1], w[2]]);
            match TravRay::new(&ray) {
                None => assert!(w.iter().all(|&x| x == 0.0)),
                Some(t) => {
                    // The triangle setup's own inverse direction is the same clamp.
                    let pre = RayPre::new([0.0; 3], [w[0], w[1], w[2]]);
                    assert_eq!(pre.idir.map(f32::to_bits), t.idir.map(f32::to_bits));
                    for a in 0..3 {
                        assert_eq!(t.idir[a].to_bits(), inv_clamped(w[a]).to_bits(), "{w:?}");
                        let near = if t.idir[a] < 0.0 { a + 3 } else { a };
                        assert_eq!((t.near[a], t.far[a]), (near, (near + 3) % 6));
                    }
                }
            }
        }
    }
}
