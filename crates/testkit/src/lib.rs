//! `scanray-testkit`: test fixtures shared by the trace crate's tests, benches and examples
//! and by the `accel_brute_force` fuzz target (dev-only, never published).
//!
//! - [`bvh`]: seeded triangle soups, icospheres and rays, and the brute-force oracle (every
//!   triangle in index order with the same watertight test the BVH uses).
//! - [`scenes`]: the demo-like scene with a scale factor, and 8-bit sRGB encoding.
//! - [`grid_mesh`]: the fuzz target's input format (grid meshes and rays from bytes), so
//!   the fuzz target and the test that replays its inputs cannot drift apart.

pub mod bvh;
pub mod grid_mesh;
pub mod scenes;
