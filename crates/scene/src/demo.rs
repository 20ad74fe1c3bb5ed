//! The built-in demo scene, a version of the lecture's "Images with Planes and Polygons":
//! spheres, planes, a concave polygon, triangles, boxes, shadows and a mirror. The text is
//! `examples/scenes/demo.toml`, embedded so that the binary needs no files.

use crate::{parse_scene, SceneError};
use scanray_trace::Scene;
use std::path::Path;

/// The demo scene's TOML text.
pub const DEMO_TOML: &str = include_str!("../../../examples/scenes/demo.toml");

/// The parsed demo scene.
pub fn demo_scene() -> Result<Scene, SceneError> {
    parse_scene(DEMO_TOML, "demo.toml", Path::new("."))
}
