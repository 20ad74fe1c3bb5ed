//! Binned SAH BVH construction (Wald 2007, "On fast construction of SAH-based bounding
//! volume hierarchies"), parallel over subtrees with `rayon::join`.
//!
//! Each node bins its primitives' centroids into [`BINS`] equal slabs along every axis of
//! the centroid bounds, sweeps the bins once from each side, and takes the plane with the
//! lowest surface area heuristic cost
//! `C_trav + (A_L·cost(N_L) + A_R·cost(N_R)) / A`, where a leaf of `n` primitives costs
//! `ceil(n / block)` (primitives are tested `block` at a time, so a leaf of 3 costs as much
//! as a leaf of 4 when `block = 4`). A node becomes a leaf when that is cheaper and it
//! holds at most `max_leaf` primitives.
//!
//! Invariants: the build is deterministic (the same input gives the same tree on any
//! thread count: `rayon::join` only runs independent subtrees in parallel); every node's
//! box contains the boxes of all primitives below it; leaves are contiguous ranges of the
//! returned primitive order. Below depth [`MEDIAN_DEPTH`] the split falls back to an object
//! median, which bounds the depth by `MEDIAN_DEPTH + log2(n)`.

use glam::Vec3A;

/// Bins per axis.
pub const BINS: usize = 16;
/// Depth after which the builder uses object-median splits (bounds traversal stacks).
pub const MEDIAN_DEPTH: usize = 40;
/// Subtrees with more primitives than this are built in parallel.
const PAR_THRESHOLD: usize = 4096;

/// An f32 axis-aligned box (SIMD-friendly), conservative for what it bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Box3 {
    /// Lower corner.
    pub min: Vec3A,
    /// Upper corner.
    pub max: Vec3A,
}

impl Box3 {
    /// The empty box (identity of union).
    pub const EMPTY: Box3 = Box3 {
        min: Vec3A::splat(f32::INFINITY),
        max: Vec3A::splat(f32::NEG_INFINITY),
    };

    /// Union.
    #[inline]
    pub fn union(self, o: Box3) -> Box3 {
        Box3 {
            min: self.min.min(o.min),
            max: self.max.max(o.max),
        }
    }

    /// Grows to hold `p`.
    #[inline]
    pub fn grow(self, p: Vec3A) -> Box3 {
        Box3 {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// Half the surface area (0 for empty boxes); the SAH only needs ratios.
    #[inline]
    pub fn half_area(self) -> f32 {
        let d = (self.max - self.min).max(Vec3A::ZERO);
        d.x * d.y + d.y * d.z + d.z * d.x
    }

    /// Centre.
    #[inline]
    pub fn center(self) -> Vec3A {
        (self.min + self.max) * 0.5
    }
}

/// A primitive as the builder sees it: its box and its index in the input.
#[derive(Debug, Clone, Copy)]
pub struct PrimRef {
    /// Bounds.
    pub bounds: Box3,
    /// Input index.
    pub index: u32,
}

impl PrimRef {
    /// Triangle `index` with corners `tri`, bounded by their exact f32 min and max.
    #[inline]
    pub fn triangle(index: u32, tri: [[f32; 3]; 3]) -> Self {
        let [a, b, c] = tri.map(Vec3A::from);
        PrimRef {
            bounds: Box3 {
                min: a.min(b).min(c),
                max: a.max(b).max(c),
            },
            index,
        }
    }
}

/// A node of the binary build tree.
#[derive(Debug)]
pub enum BuildNode {
    /// Primitives `order[start..start + count]`.
    Leaf {
        /// Bounds.
        bounds: Box3,
        /// First primitive in the output order.
        start: u32,
        /// Number of primitives.
        count: u32,
    },
    /// Two children split along `axis`.
    Inner {
        /// Bounds.
        bounds: Box3,
        /// Split axis (0, 1, 2), for sign-ordered traversal.
        axis: u8,
        /// Left (lower along `axis`) and right children.
        children: Box<[BuildNode; 2]>,
    },
}

impl BuildNode {
    /// The node's bounds.
    pub fn bounds(&self) -> Box3 {
        match self {
            BuildNode::Leaf { bounds, .. } | BuildNode::Inner { bounds, .. } => *bounds,
        }
    }
}

/// Builder parameters.
#[derive(Debug, Clone, Copy)]
pub struct BuildParams {
    /// Largest leaf.
    pub max_leaf: usize,
    /// Primitives tested together (leaf cost granularity).
    pub block: usize,
    /// Cost of one binary traversal step relative to one block test. The default, 0.5,
    /// reflects that the eight-wide collapse turns about three binary levels into one node
    /// test, so a binary level costs well under one packet test.
    pub traversal_cost: f32,
}

impl Default for BuildParams {
    fn default() -> Self {
        Self {
            max_leaf: 8,
            block: 4,
            traversal_cost: 0.5,
        }
    }
}

/// The build result: the tree and the primitive order its leaves index.
#[derive(Debug)]
pub struct BuildTree {
    /// The root (`None` when there are no primitives).
    pub root: Option<BuildNode>,
    /// `order[k]` is the input index of the k-th primitive in leaf order.
    pub order: Vec<u32>,
}

/// Builds a binary SAH BVH over `prims`. Primitives with empty or non-finite boxes must be
/// filtered out by the caller.
pub fn build(mut prims: Vec<PrimRef>, params: BuildParams) -> BuildTree {
    if prims.is_empty() {
        return BuildTree {
            root: None,
            order: Vec::new(),
        };
    }
    let root = build_rec(&mut prims, 0, 0, &params);
    BuildTree {
        root: Some(root),
        order: prims.iter().map(|p| p.index).collect(),
    }
}

#[inline]
fn leaf_cost(n: usize, block: usize) -> f32 {
    n.div_ceil(block) as f32
}

fn bounds_of(prims: &[PrimRef]) -> (Box3, Box3) {
    let fold = |(b, c): (Box3, Box3), p: &PrimRef| (b.union(p.bounds), c.grow(p.bounds.center()));
    if prims.len() > 64 * 1024 {
        use rayon::prelude::*;
        prims
            .par_chunks(16 * 1024)
            .map(|ch| ch.iter().fold((Box3::EMPTY, Box3::EMPTY), fold))
            .reduce(
                || (Box3::EMPTY, Box3::EMPTY),
                |a, b| (a.0.union(b.0), a.1.union(b.1)),
            )
    } else {
        prims.iter().fold((Box3::EMPTY, Box3::EMPTY), fold)
    }
}

fn build_rec(prims: &mut [PrimRef], start: usize, depth: usize, p: &BuildParams) -> BuildNode {
    let n = prims.len();
    let (bounds, cbounds) = bounds_of(prims);
    let make_leaf = || BuildNode::Leaf {
        bounds,
        start: start as u32,
        count: n as u32,
    };
    if n == 1 {
        return make_leaf();
    }
    let leaf = leaf_cost(n, p.block);
    let mut split: Option<(usize, usize)> = None; // (axis, bin boundary)
    let mut best = f32::INFINITY;
    let ext = cbounds.max - cbounds.min;
    if depth < MEDIAN_DEPTH {
        let mut bin_box = [[Box3::EMPTY; BINS]; 3];
        let mut bin_n = [[0u32; BINS]; 3];
        let scale = Vec3A::select(
            ext.cmpgt(Vec3A::ZERO),
            Vec3A::splat(BINS as f32) / ext,
            Vec3A::ZERO,
        );
        for pr in prims.iter() {
            let b = ((pr.bounds.center() - cbounds.min) * scale).to_array();
            for axis in 0..3 {
                let k = (b[axis] as usize).min(BINS - 1);
                bin_box[axis][k] = bin_box[axis][k].union(pr.bounds);
                bin_n[axis][k] += 1;
            }
        }
        let inv_area = 1.0 / bounds.half_area().max(f32::MIN_POSITIVE);
        for axis in 0..3 {
            if ext[axis] <= 0.0 {
                continue;
            }
            // Sweep from the right: cost of the right side of each boundary.
            let mut right_cost = [0f32; BINS];
            let (mut b, mut c) = (Box3::EMPTY, 0usize);
            for k in (1..BINS).rev() {
                b = b.union(bin_box[axis][k]);
                c += bin_n[axis][k] as usize;
                right_cost[k] = b.half_area() * leaf_cost(c, p.block);
            }
            let (mut b, mut c) = (Box3::EMPTY, 0usize);
            for k in 0..BINS - 1 {
                b = b.union(bin_box[axis][k]);
                c += bin_n[axis][k] as usize;
                if c == 0 || c == n {
                    continue;
                }
                let cost = p.traversal_cost
                    + (b.half_area() * leaf_cost(c, p.block) + right_cost[k + 1]) * inv_area;
                if cost < best {
                    best = cost;
                    split = Some((axis, k + 1));
                }
            }
        }
        if n <= p.max_leaf && leaf <= best {
            return make_leaf();
        }
    } else if n <= p.max_leaf {
        return make_leaf();
    }
    let (axis, mid) = match split {
        Some((axis, boundary)) => {
            let scale = BINS as f32 / ext[axis];
            let lo = cbounds.min[axis];
            let is_left = |pr: &PrimRef| {
                let k = (((pr.bounds.center()[axis] - lo) * scale) as usize).min(BINS - 1);
                k < boundary
            };
            let mid = partition(prims, is_left);
            if mid == 0 || mid == n {
                return median_split(prims, start, depth, p, bounds, ext);
            }
            (axis, mid)
        }
        None => return median_split(prims, start, depth, p, bounds, ext),
    };
    children(prims, start, depth, p, bounds, axis, mid)
}

/// Object median along the widest centroid axis (all centroids equal, or too deep).
fn median_split(
    prims: &mut [PrimRef],
    start: usize,
    depth: usize,
    p: &BuildParams,
    bounds: Box3,
    ext: Vec3A,
) -> BuildNode {
    let axis = if ext.x >= ext.y && ext.x >= ext.z {
        0
    } else if ext.y >= ext.z {
        1
    } else {
        2
    };
    let mid = prims.len() / 2;
    prims.select_nth_unstable_by(mid, |a, b| {
        a.bounds.center()[axis]
            .total_cmp(&b.bounds.center()[axis])
            .then(a.index.cmp(&b.index))
    });
    children(prims, start, depth, p, bounds, axis, mid)
}

fn children(
    prims: &mut [PrimRef],
    start: usize,
    depth: usize,
    p: &BuildParams,
    bounds: Box3,
    axis: usize,
    mid: usize,
) -> BuildNode {
    let n = prims.len();
    let (left, right) = prims.split_at_mut(mid);
    let (l, r) = if n > PAR_THRESHOLD {
        rayon::join(
            || build_rec(left, start, depth + 1, p),
            || build_rec(right, start + mid, depth + 1, p),
        )
    } else {
        (
            build_rec(left, start, depth + 1, p),
            build_rec(right, start + mid, depth + 1, p),
        )
    };
    BuildNode::Inner {
        bounds,
        axis: axis as u8,
        children: Box::new([l, r]),
    }
}

/// Stable-enough in-place partition: returns the count of elements satisfying `pred`, which
/// end up first. (Deterministic: it depends only on the input order.)
fn partition(v: &mut [PrimRef], pred: impl Fn(&PrimRef) -> bool) -> usize {
    let mut i = 0;
    let mut j = v.len();
    loop {
        while i < j && pred(&v[i]) {
            i += 1;
        }
        while i < j && !pred(&v[j - 1]) {
            j -= 1;
        }
        if i >= j {
            return i;
        }
        v.swap(i, j - 1);
        i += 1;
        j -= 1;
    }
}

/// Tree statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TreeStats {
    /// Inner nodes.
    pub inner: usize,
    /// Leaves.
    pub leaves: usize,
    /// Deepest leaf (root = 0).
    pub max_depth: usize,
    /// Largest leaf.
    pub max_leaf: usize,
    /// SAH cost with unit traversal and block-test costs, relative to the root's area.
    pub sah_cost: f64,
}

/// Statistics of a binary build tree.
pub fn tree_stats(root: &BuildNode, params: &BuildParams) -> TreeStats {
    let mut s = TreeStats::default();
    let root_area = f64::from(root.bounds().half_area()).max(f64::MIN_POSITIVE);
    let mut stack = vec![(root, 0usize)];
    while let Some((node, d)) = stack.pop() {
        let a = f64::from(node.bounds().half_area()) / root_area;
        match node {
            BuildNode::Leaf { count, .. } => {
                s.leaves += 1;
                s.max_depth = s.max_depth.max(d);
                s.max_leaf = s.max_leaf.max(*count as usize);
                s.sah_cost += a * f64::from(leaf_cost(*count as usize, params.block));
            }
            BuildNode::Inner { children, .. } => {
                s.inner += 1;
                s.sah_cost += a * f64::from(params.traversal_cost);
                stack.push((&children[0], d + 1));
                stack.push((&children[1], d + 1));
            }
        }
    }
    s
}
