//! [`Accel`]: the triangle-mesh ray query engine.
//!
//! Build: primitive boxes (in parallel) → binned SAH binary tree ([`super::build`]) →
//! collapse to the eight-wide BVH ([`super::bvh8`]), triangles copied into traversal-order
//! [`super::triangle::Tri8`] packets. Queries use AVX2 node and packet tests when the CPU
//! has them (runtime-detected, [`super::simd::Isa`]) and the scalar fallback
//! otherwise. Queries: closest hit ([`Accel::intersect1`]) and
//! any hit ([`Accel::occluded1`]), and their batch forms over slices of rays, serial or on
//! rayon's pool. Each ray is traced independently, so batch results are identical for
//! every thread count.

use super::binary::BinaryBvh;
use super::build::{build, tree_stats, Box3, BuildParams, PrimRef, TreeStats};
use super::bvh8::{
    intersect8, intersect8_stream, leaf_range, occluded8, occluded8_stream, Bvh8, CollapseParams,
    TraversalWork, LEAF, STACK8 as STACK, WIDTH,
};
use super::ray32::{Hit32, Ray32};
use super::simd::{self, Scalar8};
use crate::pool::{thread_pool, PoolError};
use glam::Vec3A;
use rayon::prelude::*;
use std::fmt;

/// Rays per parallel work item.
const CHUNK: usize = 512;
/// Rays per coherence decision (see [`Accel::intersect_chunk`]).
const GROUP: usize = 64;

thread_local! {
    /// Traversal stacks of the one-ray queries (reused: the renderer calls them per ray).
    static ONE_RAY_STACK: std::cell::RefCell<Vec<(u32, f32)>> =
        std::cell::RefCell::new(Vec::with_capacity(STACK));
    static ONE_RAY_ANY_STACK: std::cell::RefCell<Vec<u32>> =
        std::cell::RefCell::new(Vec::with_capacity(STACK));
    /// Stack of the every-hit query (it culls nothing, so it may grow past `STACK`).
    static ALL_HITS_STACK: std::cell::RefCell<Vec<u32>> =
        std::cell::RefCell::new(Vec::with_capacity(STACK));
}

/// Why a mesh cannot be built.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum AccelError {
    /// A vertex has a NaN or infinite coordinate.
    NonFiniteVertex(usize),
    /// A triangle names a vertex that does not exist.
    IndexOutOfRange {
        /// Triangle index.
        triangle: usize,
        /// The bad vertex index.
        index: u32,
    },
    /// More triangles than the node encoding allows (2²⁷ packets).
    TooLarge,
    /// The thread pool could not be created.
    ThreadPool(PoolError),
}

impl fmt::Display for AccelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AccelError::NonFiniteVertex(i) => write!(f, "vertex {i} is not finite"),
            AccelError::IndexOutOfRange { triangle, index } => {
                write!(
                    f,
                    "triangle {triangle} uses vertex {index}, which does not exist"
                )
            }
            AccelError::TooLarge => write!(f, "mesh too large for the BVH node encoding"),
            AccelError::ThreadPool(e) => write!(f, "thread pool: {e}"),
        }
    }
}

impl std::error::Error for AccelError {}

/// Build options.
#[derive(Debug, Clone, Copy, Default)]
pub struct BuildOptions {
    /// SAH parameters.
    pub params: BuildParams,
    /// Also keep the flattened binary BVH ([`Accel::intersect1_binary`]).
    pub keep_binary: bool,
    /// Compute [`AccelStats`].
    pub stats: bool,
    /// Collapse the binary tree greedily (open the largest child until eight) instead of
    /// by the SAH-optimal cut; for comparisons.
    pub greedy_collapse: bool,
    /// The SAH-optimal collapse's cost model.
    pub collapse: CollapseParams,
}

/// Build statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AccelStats {
    /// Triangles.
    pub triangles: usize,
    /// The binary SAH tree.
    pub binary: TreeStats,
    /// Eight-wide nodes.
    pub wide_nodes: usize,
    /// Eight-wide leaves.
    pub wide_leaves: usize,
    /// Triangle packets.
    pub packets: usize,
    /// Mean filled lanes per packet.
    pub packet_fill: f64,
    /// SAH cost of the wide tree (unit node and packet costs, relative to the root area).
    pub wide_sah_cost: f64,
}

impl fmt::Display for AccelStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let b = &self.binary;
        writeln!(f, "triangles: {}", self.triangles)?;
        writeln!(
            f,
            "binary SAH tree: {} inner, {} leaves, depth {}, max leaf {}, SAH cost {:.3}",
            b.inner, b.leaves, b.max_depth, b.max_leaf, b.sah_cost
        )?;
        write!(
            f,
            "BVH8: {} nodes, {} leaves, {} packets ({:.2} triangles each), SAH cost {:.3}",
            self.wide_nodes, self.wide_leaves, self.packets, self.packet_fill, self.wide_sah_cost
        )
    }
}

/// A triangle mesh with its BVH, ready for ray queries.
#[derive(Debug, Clone, Default)]
pub struct Accel {
    wide: Bvh8,
    binary: Option<BinaryBvh>,
    bounds: Option<Box3>,
    stats: Option<AccelStats>,
}

impl Accel {
    /// Builds with default options.
    pub fn build(positions: &[[f32; 3]], indices: &[[u32; 3]]) -> Result<Self, AccelError> {
        Self::build_with(positions, indices, BuildOptions::default())
    }

    /// Builds the BVH over triangles `indices` of `positions` (triangle i has id i).
    pub fn build_with(
        positions: &[[f32; 3]],
        indices: &[[u32; 3]],
        opts: BuildOptions,
    ) -> Result<Self, AccelError> {
        if let Some(i) = positions
            .iter()
            .position(|p| !p.iter().all(|c| c.is_finite()))
        {
            return Err(AccelError::NonFiniteVertex(i));
        }
        let nv = positions.len();
        for (t, tri) in indices.iter().enumerate() {
            if let Some(&index) = tri.iter().find(|&&k| k as usize >= nv) {
                return Err(AccelError::IndexOutOfRange { triangle: t, index });
            }
        }
        if indices.len() >= (1usize << 27) {
            return Err(AccelError::TooLarge);
        }
        let corners = |i: usize| {
            let [a, b, c] = indices[i];
            [
                positions[a as usize],
                positions[b as usize],
                positions[c as usize],
            ]
        };
        let prims: Vec<PrimRef> = (0..indices.len())
            .into_par_iter()
            .with_min_len(4096)
            .map(|i| PrimRef::triangle(i as u32, corners(i)))
            .collect();
        let tree = build(prims, opts.params);
        let Some(root) = tree.root.as_ref() else {
            return Ok(Accel::default());
        };
        let tri = |k: usize| {
            let id = tree.order[k];
            (corners(id as usize), id)
        };
        let wide = if opts.greedy_collapse {
            Bvh8::collapse_greedy(root, &tri)
        } else {
            Bvh8::collapse_with(root, &opts.collapse, &tri)
        };
        let binary = opts
            .keep_binary
            .then(|| BinaryBvh::flatten(root, tree.order.len(), &tri));
        let bounds = Some(root.bounds());
        let stats = opts.stats.then(|| {
            let mut s = AccelStats {
                triangles: indices.len(),
                binary: tree_stats(root, &opts.params),
                wide_nodes: wide.nodes.len(),
                packets: wide.tris.len(),
                ..Default::default()
            };
            let filled: usize = wide
                .tris
                .iter()
                .map(|p| p.prim.iter().filter(|&&id| id != u32::MAX).count())
                .sum();
            s.packet_fill = filled as f64 / s.packets.max(1) as f64;
            let area = |min: [f32; 3], max: [f32; 3]| {
                let d = [0, 1, 2].map(|a| f64::from(max[a] - min[a]).max(0.0));
                d[0] * d[1] + d[1] * d[2] + d[2] * d[0]
            };
            let rb = root.bounds();
            let root_area = area(rb.min.to_array(), rb.max.to_array()).max(f64::MIN_POSITIVE);
            let mut cost = if wide.nodes.is_empty() { 0.0 } else { 1.0 };
            for n in &wide.nodes {
                for lane in 0..WIDTH {
                    let r = n.child[lane];
                    if n.b[0][lane] > n.b[3][lane] {
                        continue;
                    }
                    let a = area(
                        [n.b[0][lane], n.b[1][lane], n.b[2][lane]],
                        [n.b[3][lane], n.b[4][lane], n.b[5][lane]],
                    ) / root_area;
                    if r & LEAF != 0 {
                        s.wide_leaves += 1;
                        cost += a * leaf_range(r).len() as f64;
                    } else {
                        cost += a;
                    }
                }
            }
            if wide.nodes.is_empty() {
                s.wide_leaves = 1;
                cost = wide.tris.len() as f64;
            }
            s.wide_sah_cost = cost;
            s
        });
        Ok(Accel {
            wide,
            binary,
            bounds,
            stats,
        })
    }

    /// The work of tracing `rays` (closest hit) through the eight-wide BVH, summed: node
    /// and packet tests and the children entered (for profiling).
    pub fn traversal_work(&self, rays: &[Ray32]) -> TraversalWork {
        let mut w = TraversalWork::default();
        for r in rays {
            self.wide.count_work(r, &mut w);
        }
        w
    }

    /// Statistics, when built with [`BuildOptions::stats`].
    pub fn stats(&self) -> Option<&AccelStats> {
        self.stats.as_ref()
    }

    /// Bounds of all triangles (`None` for an empty mesh).
    pub fn bounds(&self) -> Option<([f32; 3], [f32; 3])> {
        self.bounds.map(|b| (b.min.to_array(), b.max.to_array()))
    }

    /// Every hit of `ray` in its open interval `(t_min, t_max)`, each surface crossing
    /// once: a ray through an edge or vertex shared by several triangles counts for exactly
    /// one of them (see the tie rule in `accel/bvh8/all_hits.rs`). Hits are appended to
    /// `out` sorted by `(t, prim)`, at most `max_hits` of them (the nearest).
    pub fn all_hits(&self, ray: &Ray32, max_hits: usize, out: &mut Vec<Hit32>) {
        let start = out.len();
        ALL_HITS_STACK.with_borrow_mut(|st| self.wide.for_each_hit(ray, st, |h| out.push(h)));
        out[start..].sort_unstable_by(|a, b| a.t.total_cmp(&b.t).then(a.prim.cmp(&b.prim)));
        out.truncate(start + max_hits.min(out.len() - start));
    }

    /// The number of surface crossings of `ray` in `(t_min, t_max)`, under the same tie
    /// rule as [`Accel::all_hits`], so its parity is exact for closed meshes.
    pub fn count_hits(&self, ray: &Ray32) -> usize {
        let mut n = 0;
        ALL_HITS_STACK.with_borrow_mut(|st| self.wide.for_each_hit(ray, st, |_| n += 1));
        n
    }

    /// Closest hit of one ray (SIMD node and triangle tests).
    #[inline]
    pub fn intersect1(&self, ray: &Ray32) -> Hit32 {
        let mut out = [Hit32::MISS];
        ONE_RAY_STACK
            .with_borrow_mut(|st| intersect8(&self.wide, std::slice::from_ref(ray), &mut out, st));
        out[0]
    }

    /// Closest hit of one ray through the scalar fallback of the same wide traversal.
    pub fn intersect1_scalar(&self, ray: &Ray32) -> Hit32 {
        self.wide
            .intersect_with::<Scalar8>(ray, &mut Vec::with_capacity(STACK))
    }

    /// True when queries use the AVX2 node tests on this CPU (else the scalar fallback).
    pub fn uses_avx2() -> bool {
        simd::has_avx2()
    }

    /// Closest hit through the binary BVH (`None` unless built with `keep_binary`).
    pub fn intersect1_binary(&self, ray: &Ray32) -> Option<Hit32> {
        self.binary.as_ref().map(|b| b.traverse(ray, false))
    }

    /// Any-hit through the binary BVH (`None` unless built with `keep_binary`).
    pub fn occluded1_binary(&self, ray: &Ray32) -> Option<bool> {
        self.binary.as_ref().map(|b| b.traverse(ray, true).is_hit())
    }

    /// True when the ray hits any triangle in `(t_min, t_max)`.
    #[inline]
    pub fn occluded1(&self, ray: &Ray32) -> bool {
        let mut out = [false];
        ONE_RAY_ANY_STACK
            .with_borrow_mut(|st| occluded8(&self.wide, std::slice::from_ref(ray), &mut out, st));
        out[0]
    }

    /// [`Accel::occluded1`] through the scalar fallback.
    pub fn occluded1_scalar(&self, ray: &Ray32) -> bool {
        self.wide
            .occluded_with::<Scalar8>(ray, &mut Vec::with_capacity(STACK))
    }

    /// True when the rays of a group are coherent: every sampled direction (every 8th ray
    /// and the last) within about 8° of the first one (`d·d₀ ≥ 0.99·|d|·|d₀|`). Such groups (camera rays, shadow rays of
    /// neighbouring pixels toward one light) mostly revisit cached nodes and are traced one
    /// ray at a time; the others are traced several rays interleaved, so
    /// their cache misses overlap (Embree leaves this choice to the caller through its
    /// coherent/incoherent query flags; here it is made from the rays). Both ways give
    /// identical results; only the speed differs.
    fn coherent(rays: &[Ray32]) -> bool {
        let Some(first) = rays.first() else {
            return true;
        };
        let d0 = Vec3A::from(first.dir).normalize_or_zero();
        // Every 8th ray and the last (the decision only changes the speed, never a
        // result), and the cosine test squared (`d·d₀ ≥ 0`, `(d·d₀)² ≥ 0.99²·|d|²`): no
        // square root per ray.
        let ok = |r: &Ray32| {
            let d = Vec3A::from(r.dir);
            let c = d.dot(d0);
            c >= 0.0 && c * c >= 0.9801 * d.length_squared()
        };
        rays.iter().step_by(8).all(ok) && rays.last().is_some_and(ok)
    }

    /// Splits `0..n` into maximal runs of groups of [`GROUP`] rays with the same
    /// [`Accel::coherent`] verdict: `(start, end, coherent)`.
    fn runs(&self, rays: &[Ray32]) -> Vec<(usize, usize, bool)> {
        let mut runs: Vec<(usize, usize, bool)> = Vec::new();
        for (g, r) in rays.chunks(GROUP).enumerate() {
            let (start, end, c) = (g * GROUP, g * GROUP + r.len(), Self::coherent(r));
            match runs.last_mut() {
                Some(last) if last.2 == c => last.1 = end,
                _ => runs.push((start, end, c)),
            }
        }
        runs
    }

    /// Closest hits of `rays` into `out`: coherent runs one ray at a time, the others
    /// interleaved ([`Accel::coherent`]).
    fn intersect_chunk(&self, rays: &[Ray32], out: &mut [Hit32], st: &mut Vec<(u32, f32)>) {
        for (a, b, coherent) in self.runs(rays) {
            if coherent {
                intersect8(&self.wide, &rays[a..b], &mut out[a..b], st);
            } else {
                intersect8_stream(&self.wide, &rays[a..b], &mut out[a..b]);
            }
        }
    }

    /// Occlusion of `rays` into `out` (see [`Accel::intersect_chunk`]).
    fn occluded_chunk(&self, rays: &[Ray32], out: &mut [bool], st: &mut Vec<u32>) {
        for (a, b, coherent) in self.runs(rays) {
            if coherent {
                occluded8(&self.wide, &rays[a..b], &mut out[a..b], st);
            } else {
                occluded8_stream(&self.wide, &rays[a..b], &mut out[a..b]);
            }
        }
    }

    /// Closest hits of a batch, on the current rayon pool (all its threads).
    pub fn intersect(&self, rays: &[Ray32]) -> Vec<Hit32> {
        let mut out = vec![Hit32::MISS; rays.len()];
        out.par_chunks_mut(CHUNK)
            .zip(rays.par_chunks(CHUNK))
            .for_each_init(
                || Vec::with_capacity(STACK),
                |st, (o, r)| self.intersect_chunk(r, o, st),
            );
        out
    }

    /// Occlusion of a batch, on the current rayon pool.
    pub fn occluded(&self, rays: &[Ray32]) -> Vec<bool> {
        let mut out = vec![false; rays.len()];
        out.par_chunks_mut(CHUNK)
            .zip(rays.par_chunks(CHUNK))
            .for_each_init(
                || Vec::with_capacity(STACK),
                |st, (o, r)| self.occluded_chunk(r, o, st),
            );
        out
    }

    /// Closest hits of a batch on the calling thread.
    pub fn intersect_serial(&self, rays: &[Ray32]) -> Vec<Hit32> {
        let mut out = vec![Hit32::MISS; rays.len()];
        self.intersect_chunk(rays, &mut out, &mut Vec::with_capacity(STACK));
        out
    }

    /// Occlusion of a batch on the calling thread.
    pub fn occluded_serial(&self, rays: &[Ray32]) -> Vec<bool> {
        let mut out = vec![false; rays.len()];
        self.occluded_chunk(rays, &mut out, &mut Vec::with_capacity(STACK));
        out
    }

    /// Closest hits on a pool of `threads` threads (1 = the calling thread).
    pub fn intersect_threads(
        &self,
        rays: &[Ray32],
        threads: usize,
    ) -> Result<Vec<Hit32>, AccelError> {
        if threads <= 1 {
            return Ok(self.intersect_serial(rays));
        }
        Ok(pool(threads)?.install(|| self.intersect(rays)))
    }

    /// Occlusion on a pool of `threads` threads (1 = the calling thread).
    pub fn occluded_threads(
        &self,
        rays: &[Ray32],
        threads: usize,
    ) -> Result<Vec<bool>, AccelError> {
        if threads <= 1 {
            return Ok(self.occluded_serial(rays));
        }
        Ok(pool(threads)?.install(|| self.occluded(rays)))
    }
}

/// [`thread_pool`] with its error as an [`AccelError`].
fn pool(threads: usize) -> Result<rayon::ThreadPool, AccelError> {
    thread_pool(threads).map_err(AccelError::ThreadPool)
}
