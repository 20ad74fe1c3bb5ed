//! Acceleration structures: bounding volume hierarchies over triangles and shapes.
//!
//! - [`build`]: binned SAH construction of a binary tree (parallel, deterministic).
//! - [`binary`]: the flattened binary BVH, traversed nearer child first by direction sign.
//! - [`slab`]: the robust slab test's per-ray constants (Ize 2013), shared by both BVHs.
//! - [`bvh8`]: the eight-wide BVH the queries use, collapsed from the binary tree, with
//!   8-lane node and triangle-packet tests: AVX2 when available, a scalar fallback
//!   otherwise ([`simd`]).
//! - [`triangle`]: watertight ray/triangle intersection (Woop, Benthin, Wald 2013).
//! - [`mesh`]: [`Accel`], the triangle-mesh query engine with the batch API.
//! - [`shapes`]: a BVH over analytic [`crate::Shape`]s (planes kept aside), for scenes.
//! - two-level instancing: [`crate::shape::MeshShape`] instances share one [`Accel`] and sit in
//!   the scene-level [`ShapeBvh`].
//!
//! Meshes use f32 like Embree; every f32 step is either exact (box min/max) or covered by
//! a stated rounding bound, so traversal never misses a triangle the ray truly hits.

pub mod binary;
pub mod build;
pub mod bvh8;
pub mod mesh;
pub mod shapes;
pub mod simd;
pub mod slab;
pub mod triangle;

pub use build::{BuildParams, TreeStats};
pub use mesh::{Accel, AccelError, AccelStats, BuildOptions};
pub use shapes::ShapeBvh;

/// A single-precision ray `origin + t·dir` with `t_min < t < t_max`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray32 {
    /// Origin.
    pub origin: [f32; 3],
    /// Direction (any non-zero length).
    pub dir: [f32; 3],
    /// Lower bound on t (exclusive).
    pub t_min: f32,
    /// Upper bound on t (exclusive).
    pub t_max: f32,
}

impl Ray32 {
    /// A ray over `(0, ∞)`.
    pub const fn new(origin: [f32; 3], dir: [f32; 3]) -> Self {
        Self {
            origin,
            dir,
            t_min: 0.0,
            t_max: f32::INFINITY,
        }
    }

    /// A ray over `(t_min, t_max)`.
    pub const fn with_range(origin: [f32; 3], dir: [f32; 3], t_min: f32, t_max: f32) -> Self {
        Self {
            origin,
            dir,
            t_min,
            t_max,
        }
    }
}

/// A closest hit: `t = ∞` and `prim = u32::MAX` on a miss; `u, v` are the barycentric
/// weights of the triangle's second and third vertices.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit32 {
    /// Ray parameter (∞ on a miss).
    pub t: f32,
    /// Triangle index in the mesh (`u32::MAX` on a miss).
    pub prim: u32,
    /// Weight of the second vertex.
    pub u: f32,
    /// Weight of the third vertex.
    pub v: f32,
}

impl Hit32 {
    /// The miss record.
    pub const MISS: Hit32 = Hit32 {
        t: f32::INFINITY,
        prim: u32::MAX,
        u: 0.0,
        v: 0.0,
    };

    /// True for a hit.
    pub fn is_hit(&self) -> bool {
        self.prim != u32::MAX
    }
}
