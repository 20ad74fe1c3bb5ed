//! Subcommands. Only this layer prints, and only this layer writes files.

pub mod draw;
pub mod explain;
pub mod image_io;
pub mod output;
pub mod raster_demo;
pub mod rays;
pub mod render;

pub use output::CliError;

/// What `scanray` with no arguments does: ray-trace the built-in demo scene (spheres,
/// planes, a concave polygon, triangles, boxes, shadows, a mirror) to `scanray-demo.png`.
/// The raster demo stays available as `scanray raster-demo`.
pub fn default_demo() -> Result<(), CliError> {
    render::run(render::RenderArgs::default())
}
