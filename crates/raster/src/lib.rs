//! `scanray-raster`: 2D scan conversion, exact to a written spec.
//!
//! # Conventions
//! - Integer coordinates are **pixel centres**. x grows to the right, y grows downward, and
//!   pixel (0,0) is the top-left pixel of a canvas. Pixel (x,y) covers the square
//!   [x−½, x+½] × [y−½, y+½] in continuous coordinates.
//! - Rectangles ([`Rect`]) are half-open: `x0 <= x < x1`, `y0 <= y < y1`.
//! - Algorithms never touch pixel memory: they emit points, spans or coverage; only
//!   [`Canvas`] blends (tiny-skia's blitter split).
//!
//! # Modules
//! - [`geom`]: [`Point`] and [`Rect`].
//! - [`canvas`]: the RGBA8 premultiplied canvas, source-over blending, PNG and PPM output.
//! - [`error`]: [`RasterError`], returned for non-finite or out-of-range input.
#![forbid(unsafe_code)]

pub mod canvas;
pub mod error;
pub mod geom;
pub mod path;
pub mod span;
pub mod polygon;

pub use canvas::{Canvas, Rgba8};
pub use error::RasterError;
pub use geom::{Point, Rect};
pub use span::Span;
pub use polygon::{
    polygon_coverage, polygon_mask, polygon_spans, polygon_supersample, Antialias, FillRule,
};
pub use path::dash::Dash;
pub use path::stroke::{LineCap, LineJoin, Stroke};
pub use path::{Affine, Path, Polyline, Segment};
