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
//! - [`line`](mod@line): the midpoint line ([`line_points`], [`line_points_clipped`]): one pixel per
//!   major-axis step at the nearest minor coordinate, ties to the smaller coordinate, points in
//!   order from `p0` to `p1`, any `i32` endpoints, O(1) clipping.
//! - [`circle`]: the midpoint circle ([`circle_points`], [`circle_points_clipped`]), every
//!   pixel exactly once, clipping at a cost independent of the radius, and filled-disk
//!   [`Span`]s ([`disk_spans`]) consistent with the outline.
//! - [`ellipse`]: the two-region midpoint ellipse ([`ellipse_points`]), every pixel once.
//! - [`span`]: [`Span`], a half-open run `x0 <= x < x1` of row `y`.
//! - [`draw`]: `Canvas::draw_line`, `draw_circle`, `fill_disk`, `draw_ellipse`.
#![forbid(unsafe_code)]

pub mod aa;
pub mod canvas;
pub mod circle;
pub mod draw;
pub mod ellipse;
pub mod error;
pub mod geom;
pub mod line;
pub mod path;
pub mod polygon;
pub mod span;

pub use aa::{disk_coverage, ellipse_coverage, ring_coverage, wu_line};
pub use canvas::{render_downsampled, BlendSpace, DownsampleFilter, PolygonPainter};
pub use canvas::{Canvas, Rgba8};
pub use circle::{
    circle_points, circle_points_clipped, disk_spans, disk_spans_clipped, CirclePoints,
    CirclePointsClipped, DiskSpans,
};
pub use ellipse::{ellipse_points, EllipsePoints};
pub use error::RasterError;
pub use geom::{Point, Rect};
pub use line::{line_points, line_points_clipped, LinePoints};
pub use path::dash::Dash;
pub use path::stroke::{LineCap, LineJoin, Stroke};
pub use path::{Affine, Path, Polyline, Segment};
pub use polygon::{
    polygon_coverage, polygon_mask, polygon_spans, polygon_supersample, Antialias, CoverageRun,
    FillRule,
};
pub use span::Span;
