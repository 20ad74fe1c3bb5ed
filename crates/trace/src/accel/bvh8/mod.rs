//! The eight-wide BVH the mesh queries traverse: collapsed from the binary SAH tree, with
//! 8-lane node tests and leaves of eight-triangle packets ([`Tri8`]), both run through one
//! [`Lanes8`](crate::accel::simd::Lanes8) backend (AVX2 when the CPU has it, a scalar
//! fallback otherwise), so a leaf of up to eight triangles costs one packet test.
//!
//! - [`node`]: the node layout, the leaf encoding of child references, and [`Bvh8`].
//! - [`collapse`]: binary tree → eight-wide tree (SAH-optimal or greedy).
//! - [`traverse`]: one-ray closest-hit and any-hit traversal.
//! - [`all_hits`]: every hit of a ray, each crossing once (a tie rule on shared edges).
//! - [`stream`]: the same traversals with several rays interleaved.
//! - [`dispatch`]: the batch entry points, run with the best lane backend the CPU has.
//! - [`work`]: work counts of the closest-hit traversal, for profiling.
//!
//! Robustness is [`crate::accel::slab`]'s: `(plane − o)·(1/d)` in f32 with the exit
//! distance and the current closest hit widened by `1 + 2·γ(3)` (Ize 2013), inverse
//! directions clamped to ±f32::MAX so no NaN arises. Every lane backend does the same IEEE
//! operations in the same order (no fused multiply-add), so all of them, and the one-ray
//! and interleaved traversals, return bit-identical results.

mod all_hits;
mod collapse;
mod dispatch;
mod node;
mod stream;
mod traverse;
mod work;

pub use collapse::CollapseParams;
pub(crate) use dispatch::{intersect8, intersect8_stream, occluded8, occluded8_stream};
#[cfg(test)]
pub(crate) use node::Node8;
pub(crate) use node::{leaf_range, Bvh8, LEAF, WIDTH};
pub(crate) use traverse::STACK8;
pub use work::TraversalWork;

#[cfg(test)]
mod tests;
