//! # scanray
//!
//! The core algorithms of a graduate computer-graphics course (Shirley et al.,
//! *Fundamentals of Computer Graphics*, ch. 3-4), implemented exactly and fast.
//!
//! - [`raster`]: 2D scan conversion. Integer coordinates are pixel centres; x grows right,
//!   y grows down, and pixel (0,0) is the top-left pixel.
//! - [`trace`]: the ray tracer.
//! - [`scene`]: TOML scene files.
//! - [`mesh`]: OBJ and PLY meshes.
//! - [`svg`]: SVG input.
//! - [`explain`]: step-by-step traces of the raster algorithms (`scanray explain`).
//! - [`npy`]: NumPy `.npy` float arrays (the ray batches of `scanray rays`).
#![forbid(unsafe_code)]

pub mod npy;

pub use scanray_explain as explain;
pub use scanray_mesh as mesh;
pub use scanray_raster as raster;
pub use scanray_scene as scene;
pub use scanray_svg as svg;
pub use scanray_trace as trace;
