//! Acceleration structures: bounding volume hierarchies over triangles and shapes.
//!
//! - [`build`]: binned SAH construction of a binary tree (parallel, deterministic).
//! - [`binary`]: the flattened binary BVH, traversed nearer child first by direction sign.
//! - [`slab`]: the robust slab test's per-ray constants (Ize 2013), shared by both BVHs.
//! - [`bvh8`]: the eight-wide BVH the queries use, collapsed from the binary tree, with
//!   8-lane node and triangle-packet tests.
//! - [`simd`]: the 8-lane arithmetic those tests run on (AVX2 when available, a scalar
//!   fallback otherwise) and the instruction-set detection; it knows nothing of the BVH.
//! - [`triangle`]: watertight ray/triangle intersection (Woop, Benthin, Wald 2013).
//! - [`ray32`]: the single-precision ray and hit records.
//! - [`mesh`]: [`Accel`], the triangle-mesh query engine with the batch API.
//! - [`shapes`]: a BVH over analytic shapes (planes kept aside), for scenes.
//! - two-level instancing: [`crate::shape::MeshShape`] instances share one [`Accel`] and sit in
//!   the scene-level [`ShapeBvh`].
//!
//! Meshes use f32 like Embree; every f32 step is either exact (box min/max) or covered by
//! a stated rounding bound, so traversal never misses a triangle the ray truly hits.

pub(crate) mod binary;
pub(crate) mod build;
pub(crate) mod bvh8;
pub(crate) mod mesh;
pub(crate) mod ray32;
pub(crate) mod shapes;
pub(crate) mod simd;
pub(crate) mod slab;
pub(crate) mod triangle;

pub use build::{BuildParams, TreeStats};
pub use bvh8::{CollapseParams, TraversalWork};
pub use mesh::{Accel, AccelError, AccelStats, BuildOptions};
pub use ray32::{Hit32, Ray32};
pub(crate) use shapes::ShapeBvh;

#[cfg(test)]
mod tests;
