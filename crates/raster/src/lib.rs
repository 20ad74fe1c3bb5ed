//! `scanray-raster`: 2D scan conversion, exact to a written spec.
//!
//! # Conventions
//! - Integer coordinates are **pixel centres**. x grows to the right, y grows downward, and
//!   pixel (0,0) is the top-left pixel of a canvas. Pixel (x,y) covers the square
//!   [x−½, x+½] × [y−½, y+½] in continuous coordinates.
//! - Rectangles ([`Rect`]) are half-open: `x0 <= x < x1`, `y0 <= y < y1`; [`Span`]s likewise.
//! - Algorithms never touch pixel memory: they emit points, spans or coverage; only
//!   [`Canvas`] blends (tiny-skia's blitter split).
//! - Bad input never panics: NaN, ∞ and out-of-range values give a [`RasterError`].
//!
//! # Outlines
//! - The midpoint line ([`line_points`], [`line_points_clipped`]): one pixel per major-axis
//!   step at the nearest minor coordinate, ties to the smaller coordinate, points in order
//!   from `p0` to `p1`, any `i32` endpoints, O(1) clipping.
//! - The midpoint circle ([`circle_points`], [`circle_points_clipped`]): every pixel exactly
//!   once, clipping at a cost independent of the radius, and filled-disk spans
//!   ([`disk_spans`], [`disk_spans_clipped`]) consistent with the outline.
//! - The two-region midpoint ellipse ([`ellipse_points`]), every pixel once, semi-axes up to
//!   [`MAX_SEMI_AXIS`].
//! - Curves by Zingl's incremental algorithm: the rational quadratic Bézier
//!   ([`quad_bezier_points`]) and the rotated ellipse as four such arcs
//!   ([`rotated_ellipse_points`]), each pixel once, 8-connected.
//! - On a canvas: `Canvas::draw_line`, `draw_circle`, `fill_disk`, `draw_ellipse`.
//!
//! # Polygons
//! A polygon is one or more closed contours of `f64` vertices, filled under a [`FillRule`].
//! - The scan-line fill ([`polygon_spans`], reusable as [`ScanlineFiller`]) samples pixel
//!   centres by an exact rule: every vertex is snapped to the 1/256-pixel grid (ties away from
//!   zero); an edge covers scanline y when `min(a.y, b.y) <= y < max(a.y, b.y)` and there
//!   crosses at an exact `x_e`; pixel (x, y) is inside when the fill rule holds for the
//!   covering edges with `x_e <= x` (the top-left rule, so polygons that tile a region fill
//!   each of its pixels exactly once). Spans are maximal and sorted by y then x.
//! - Exact-area coverage ([`polygon_coverage`], reusable as [`CoverageRasterizer`]): the
//!   fraction of each pixel square inside the snapped polygon.
//! - Supersampling ([`polygon_supersample`]): n×n samples of the same exact sampler per pixel,
//!   box-filtered; [`polygon_mask`] picks one of the three by [`Antialias`].
//! - [`PolygonPainter`] paints any of them onto a canvas, reusing its buffers, clipped to a
//!   box such as [`fill_bounds`].
//!
//! # Paths
//! [`Path`]: move/line/quadratic/cubic/close segments in the pixel-centre convention,
//! transformed by an [`Affine`], flattened within a tolerance ([`DEFAULT_TOLERANCE`] px) into
//! [`Polyline`]s and fill contours; [`Stroke`] (with [`LineCap`], [`LineJoin`] and an
//! optional [`Dash`]) turns them into outline polygons filled with the non-zero rule.
//!
//! # Antialiased primitives
//! Wu lines ([`wu_line`], `Canvas::draw_line_wu`) and exact-area disks, ellipses and rings
//! ([`disk_coverage`], [`ellipse_coverage`], [`ring_coverage`]).
//!
//! # Pixels and colour
//! - [`Canvas`]: RGBA8 stored premultiplied, source-over blending with every product rounded
//!   to nearest, coverage blended on the sRGB bytes or in linear light ([`BlendSpace`]), PNG
//!   and PPM output, at most [`MAX_PIXELS`] pixels.
//! - [`Rgba8`]: a straight 8-bit sRGB colour. The IEC 61966-2-1 curves ([`srgb_to_linear`],
//!   [`linear_to_srgb`]) and their 8-bit tables: [`decode_srgb8`], and [`encode_srgb8`], exact
//!   to the f64 curve on every `f32`.
//! - "Render at k× and downsample" ([`render_downsampled`], `Canvas::downsample`) with a box
//!   or tent [`DownsampleFilter`]; a layer drawn with a group opacity goes back with
//!   `Canvas::composite`.
#![forbid(unsafe_code)]

mod aa;
mod bezier;
mod canvas;
mod circle;
mod color;
mod downsample;
mod draw;
mod ellipse;
mod error;
mod geom;
mod line;
mod paint;
mod painter;
mod path;
mod polygon;
mod rotated_ellipse;
mod span;

pub use aa::{disk_coverage, ellipse_coverage, ring_coverage, wu_line};
pub use bezier::{
    quad_bezier_points, BEZIER_DISTANCE_BOUND, BEZIER_FLAT_DISTANCE_BOUND, MAX_CURVE_COORD,
    MAX_WEIGHT,
};
pub use canvas::{BlendSpace, Canvas};
pub use circle::{
    circle_points, circle_points_clipped, disk_spans, disk_spans_clipped, CirclePoints,
    CirclePointsClipped, DiskSpans,
};
pub use color::{decode_srgb8, encode_srgb8, linear_to_srgb, srgb_to_linear, Rgba8};
pub use downsample::{render_downsampled, DownsampleFilter};
pub use ellipse::{ellipse_points, EllipsePoints, MAX_SEMI_AXIS};
pub use error::RasterError;
pub use geom::{Point, Rect, MAX_PIXELS};
pub use line::{line_points, line_points_clipped, LinePoints};
pub use paint::{Filter, Gradient, ImageShader, Paint, Spread, Stop, Tiling};
pub use painter::{fill_bounds, PolygonPainter};
pub use path::dash::Dash;
pub use path::stroke::{LineCap, LineJoin, Stroke};
pub use path::{Affine, Path, Polyline, Segment, DEFAULT_TOLERANCE};
pub use polygon::{
    polygon_coverage, polygon_coverage_into, polygon_mask, polygon_spans, polygon_spans_into,
    polygon_supersample, polygon_supersample_path, Antialias, CoverageRasterizer, CoverageRun,
    FillRule, RunSink, ScanlineFiller, MAX_SWEEP_WORK,
};
pub use rotated_ellipse::{rotated_ellipse_points, ROTATED_ELLIPSE_DISTANCE_BOUND};
pub use span::Span;
