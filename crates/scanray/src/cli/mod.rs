//! Subcommands. Only this layer prints, and only this layer writes files.

pub mod draw;
pub mod output;
pub mod raster_demo;
pub mod rays;
pub mod render;

pub use output::CliError;

/// What `scanray` with no arguments does: write the built-in demo to `scanray-demo.png`.
pub fn default_demo() -> Result<(), CliError> {
    raster_demo::run(raster_demo::RasterDemoArgs::default())
}
