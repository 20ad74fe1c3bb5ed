//! Subcommands. Only this layer prints, and only this layer writes files. Every line it
//! prints goes through [`one_line`], so user text quoted in a message (keys, ids, paths,
//! material names) cannot break the line or reach the terminal as a control sequence.

pub mod draw;
pub mod explain;
pub mod files;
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

/// `s` with every control character escaped as `{:?}` would (`\n`, `\u{1b}`).
pub fn one_line(s: &str) -> String {
    scanray_scene::escape_controls(s)
}

/// Prints `scanray: warning: MESSAGE` on stderr, on one line.
pub fn warn(message: &str) {
    eprintln!("scanray: warning: {}", one_line(message));
}
