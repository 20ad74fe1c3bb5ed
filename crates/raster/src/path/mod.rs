//! Vector paths: move/line/quadratic/cubic/close segments, affine transforms, adaptive
//! flattening ([`flatten`]), strokes ([`stroke`]), dashes ([`dash`]) and shape builders
//! ([`shapes`]: arcs, ellipses, rounded rects).
//!
//! # Coordinates
//! Path coordinates are `f64` in scanray's pixel-centre convention: the integer point (x,y) is
//! the *centre* of pixel (x,y), which covers [x−½, x+½] × [y−½, y+½]. (SVG puts pixel (0,0) on
//! \[0,1\]²; `scanray-svg` subtracts ½ at its boundary.)
//!
//! # Pipeline
//! A path is turned into pixels in three steps, each a pure function of its input:
//! 1. **Flatten** every curve into a polyline whose distance from the true curve is at most a
//!    tolerance (0.1 px by default, [`DEFAULT_TOLERANCE`]); see [`flatten`] for the proof.
//! 2. For a **fill**, every subpath becomes a closed contour ([`Path::fill_contours`]); for a
//!    **stroke**, the polylines are optionally dashed ([`dash`]) and turned into outline
//!    polygons that are filled with the non-zero rule ([`stroke`]).
//! 3. The contours go to the polygon scan converter (`polygon_spans` / `polygon_coverage`).
//!
//! # Semantics (SVG's, which are PostScript's)
//! - A `LineTo`/curve with no current subpath starts one at the current point ((0,0) at the
//!   start of a path), as SVG does after a `Close`: the new subpath starts where the closed one
//!   started.
//! - `Close` draws the closing line and marks the subpath closed (strokes then join the last
//!   segment to the first instead of capping).
//!
//! # Invariants
//! - Flattening is exact on line segments and keeps every segment endpoint as a vertex.
//! - Nothing here panics on NaN/inf: [`Path::flatten`] and the strokers return
//!   [`RasterError::NonFinite`].

pub(crate) mod dash;
mod flatten;
mod shapes;
pub(crate) mod stroke;

use crate::RasterError;

/// The default flattening tolerance, in pixels: the largest distance between a curve and its
/// polyline.
pub const DEFAULT_TOLERANCE: f64 = 0.1;

/// One path segment. Control and end points are absolute.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Segment {
    /// Starts a new subpath at the point.
    MoveTo([f64; 2]),
    /// A straight line to the point.
    LineTo([f64; 2]),
    /// A quadratic Bézier: control point, end point.
    QuadTo([f64; 2], [f64; 2]),
    /// A cubic Bézier: two control points, end point.
    CubicTo([f64; 2], [f64; 2], [f64; 2]),
    /// Closes the current subpath with a line back to its start.
    Close,
}

/// A 2D affine map in SVG's `matrix(a b c d e f)` order:
/// `x' = a·x + c·y + e`, `y' = b·x + d·y + f`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine(pub [f64; 6]);

impl Affine {
    /// The identity map.
    pub const IDENTITY: Affine = Affine([1.0, 0.0, 0.0, 1.0, 0.0, 0.0]);

    /// A translation.
    pub const fn translate(tx: f64, ty: f64) -> Self {
        Affine([1.0, 0.0, 0.0, 1.0, tx, ty])
    }

    /// A scale about the origin.
    pub const fn scale(sx: f64, sy: f64) -> Self {
        Affine([sx, 0.0, 0.0, sy, 0.0, 0.0])
    }

    /// `self ∘ other`: apply `other` first, then `self`.
    pub fn then_after(&self, other: &Affine) -> Affine {
        let [a, b, c, d, e, f] = self.0;
        let [a2, b2, c2, d2, e2, f2] = other.0;
        Affine([
            a * a2 + c * b2,
            b * a2 + d * b2,
            a * c2 + c * d2,
            b * c2 + d * d2,
            a * e2 + c * f2 + e,
            b * e2 + d * f2 + f,
        ])
    }

    /// Applies the map to a point.
    #[inline]
    pub fn apply(&self, p: [f64; 2]) -> [f64; 2] {
        let [a, b, c, d, e, f] = self.0;
        [a * p[0] + c * p[1] + e, b * p[0] + d * p[1] + f]
    }

    /// The largest factor by which the map stretches any length: the largest singular value of
    /// its linear part, `sqrt((S + sqrt(S² − 4·det²)) / 2)` with `S = a²+b²+c²+d²`.
    pub fn max_scale(&self) -> f64 {
        let [a, b, c, d, _, _] = self.0;
        let s = a * a + b * b + c * c + d * d;
        let det = a * d - b * c;
        let disc = (s * s - 4.0 * det * det).max(0.0);
        ((s + disc.sqrt()) / 2.0).sqrt()
    }

    /// True when all six entries are finite.
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
}

/// A polyline: the flattened form of one subpath.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Polyline {
    /// The vertices in order. For a closed polyline the closing edge from the last vertex back
    /// to the first is implied (the first vertex is not repeated, unless the subpath itself
    /// ended on it before its `Close`).
    pub points: Vec<[f64; 2]>,
    /// True when the subpath ended with `Close`.
    pub closed: bool,
}

/// A path: a list of segments forming one or more subpaths.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Path {
    segments: Vec<Segment>,
}

impl Path {
    /// An empty path.
    pub const fn new() -> Self {
        Self {
            segments: Vec::new(),
        }
    }

    /// A path from its segments.
    pub fn from_segments(segments: Vec<Segment>) -> Self {
        Self { segments }
    }

    /// The segments.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// True when the path has no segments.
    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    /// Starts a subpath.
    pub fn move_to(&mut self, x: f64, y: f64) -> &mut Self {
        self.segments.push(Segment::MoveTo([x, y]));
        self
    }

    /// Adds a line.
    pub fn line_to(&mut self, x: f64, y: f64) -> &mut Self {
        self.segments.push(Segment::LineTo([x, y]));
        self
    }

    /// Adds a quadratic Bézier.
    pub fn quad_to(&mut self, cx: f64, cy: f64, x: f64, y: f64) -> &mut Self {
        self.segments.push(Segment::QuadTo([cx, cy], [x, y]));
        self
    }

    /// Adds a cubic Bézier.
    pub fn cubic_to(&mut self, c1: [f64; 2], c2: [f64; 2], p: [f64; 2]) -> &mut Self {
        self.segments.push(Segment::CubicTo(c1, c2, p));
        self
    }

    /// Closes the current subpath.
    pub fn close(&mut self) -> &mut Self {
        self.segments.push(Segment::Close);
        self
    }

    /// Appends all segments of `other`.
    pub fn extend(&mut self, other: &Path) -> &mut Self {
        self.segments.extend_from_slice(&other.segments);
        self
    }

    /// The path with every point mapped by `t`. Affine maps send Bézier curves to the Bézier
    /// curves of the mapped control points, so this is exact.
    pub fn transform(&self, t: &Affine) -> Path {
        let m = |p: [f64; 2]| t.apply(p);
        Path {
            segments: self
                .segments
                .iter()
                .map(|s| match *s {
                    Segment::MoveTo(p) => Segment::MoveTo(m(p)),
                    Segment::LineTo(p) => Segment::LineTo(m(p)),
                    Segment::QuadTo(c, p) => Segment::QuadTo(m(c), m(p)),
                    Segment::CubicTo(c1, c2, p) => Segment::CubicTo(m(c1), m(c2), m(p)),
                    Segment::Close => Segment::Close,
                })
                .collect(),
        }
    }

    /// Errors with [`RasterError::NonFinite`] if any coordinate is NaN or infinite.
    pub fn check_finite(&self) -> Result<(), RasterError> {
        let ok = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        let all = self.segments.iter().all(|s| match s {
            Segment::MoveTo(p) | Segment::LineTo(p) => ok(p),
            Segment::QuadTo(c, p) => ok(c) && ok(p),
            Segment::CubicTo(c1, c2, p) => ok(c1) && ok(c2) && ok(p),
            Segment::Close => true,
        });
        if all {
            Ok(())
        } else {
            Err(RasterError::NonFinite("path coordinate"))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn affine_composition_and_scale() {
        let t = Affine::translate(3.0, 4.0).then_after(&Affine::scale(2.0, 0.5));
        assert_eq!(t.apply([1.0, 2.0]), [5.0, 5.0]);
        assert!((t.max_scale() - 2.0).abs() < 1e-12);
        // skewX(45°): singular values of [[1,1],[0,1]] are the golden ratio and its inverse.
        let skew = Affine([1.0, 0.0, 1.0, 1.0, 0.0, 0.0]);
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        assert!((skew.max_scale() - phi).abs() < 1e-12);
    }

    #[test]
    fn non_finite_is_an_error() {
        let mut p = Path::new();
        p.move_to(0.0, 0.0).line_to(f64::NAN, 1.0);
        assert!(matches!(p.flatten(0.1), Err(RasterError::NonFinite(_))));
        let mut q = Path::new();
        q.move_to(0.0, 0.0).line_to(1.0, 1.0);
        assert!(q.flatten(0.0).is_err());
        assert!(q.flatten(f64::INFINITY).is_err());
    }
}
