//! Rational quadratic Bézier curves by Zingl's incremental algorithm (A. Zingl, "A
//! Rasterizing Algorithm for Drawing Curves", Technikum-Wien 2012, §3 and §4.1-4.2).
//!
//! The curve with control points `P0, P1, P2` and middle weight `w >= 0` is
//! `B(t) = ((1−t)² P0 + 2t(1−t) w P1 + t² P2) / ((1−t)² + 2t(1−t) w + t²)`, t ∈ [0, 1].
//!
//! # Algorithm
//! 1. **Split at gradient sign changes.** Where `x(t)` (then `y(t)`) has an extremum inside
//!    the curve, the curve is cut there (the parameter from the closed form of §4.1), the cut
//!    point and the new middle control points (the intersections of the tangent at the cut with
//!    the legs of the control polygon) are rounded to pixel centres, and the weights of both
//!    halves follow from the subdivision formulas. Every piece is then monotone in x and y.
//! 2. **One monotone segment** is walked pixel by pixel from one end: the implicit equation of
//!    the conic is evaluated incrementally with first- and second-order differences (`dx`,
//!    `dy`, `xx`, `yy`, `xy` in the paper's names); each step moves one pixel in x, in y, or
//!    in both, whichever keeps the pixel nearest the curve. The walk starts from the end with
//!    the longer leg, where the curvature is smaller.
//! 3. **Fallbacks.** A nearly flat rational segment (squared weight below ½ with a gradient
//!    test that fails at the start) is cut in half first; when the differences show that the
//!    gradient has turned (the last pixels of a flat segment), the rest is the midpoint line
//!    ([`crate::line_points`]) to the end. A straight curve (weight 0, or collinear monotone
//!    control points) is that line from the start.
//!
//! # Invariants (tested in `tests/bezier.rs`)
//! - The pixels run from `P0` to `P2`, each exactly once (the walk's consecutive pixels are
//!   8-neighbours; where it passes a pixel again near a sharp turn, the repeat is dropped, so
//!   every pixel after the first is an 8-neighbour of an earlier one, and `P2` is last unless
//!   the curve passed over it before).
//! - Every pixel centre lies within [`BEZIER_DISTANCE_BOUND`] px (weights below ½:
//!   [`BEZIER_FLAT_DISTANCE_BOUND`]) of the true curve evaluated in f64 — bounds measured by
//!   the tests, not proven; scikit-image's implementation of the same paper gives the same
//!   pixels.
//! - Reversing the control points gives the same pixels when no cut is needed and the two
//!   legs differ in length (the walk always starts from the longer leg).
//! - Coordinates are limited to ±[`MAX_CURVE_COORD`] and weights to [0, [`MAX_WEIGHT`]], so
//!   every difference stays far inside f64's exact integer range; other input is a
//!   [`RasterError`], never a panic. Each walk is bounded by its segment's pixel extent, so no
//!   input loops.

use crate::{line_points, Point, RasterError};
use std::collections::HashSet;

/// The largest coordinate magnitude a curve accepts (2²⁰).
pub const MAX_CURVE_COORD: i32 = 1 << 20;

/// The largest weight [`quad_bezier_points`] accepts.
pub const MAX_WEIGHT: f64 = 1.0e6;

/// The distance (px) from any output pixel centre to the true curve for weights `w >= ½`,
/// as verified by the tests (exhaustively over a 4×4 box and on seeded random curves up to
/// 240 px; the largest seen is 1.71, on a short curve with weight 4.9): the nearest-pixel
/// walk plus the moves of the rounded cut points and middle control points. A measured
/// bound, not a proof; scikit-image's implementation of the paper gives the same pixels.
pub const BEZIER_DISTANCE_BOUND: f64 = 2.0;

/// The same for flat ellipse arcs, `w < ½` (the largest seen is 3.3, at `w ≈ 0.05`): there
/// the walk hands over to the straight finish early, as in the paper, and the needle leaves
/// the arc by a few pixels.
pub const BEZIER_FLAT_DISTANCE_BOUND: f64 = 4.0;

/// The pixels of the rational quadratic Bézier curve with control points `p0`, `p1`, `p2`
/// and middle weight `w` (1 is the ordinary quadratic Bézier, `w < 1` an ellipse arc,
/// `w > 1` a hyperbola arc, 0 the straight segment `p0 p2`), in order from `p0` to `p2`,
/// each once.
///
/// Errors: `w` NaN, infinite, negative or above [`MAX_WEIGHT`]; a coordinate beyond
/// ±[`MAX_CURVE_COORD`].
///
/// ```
/// use scanray_raster::{quad_bezier_points, Point};
/// let pts = quad_bezier_points((0, 0), (4, 0), (4, 4), 1.0).unwrap();
/// assert_eq!(pts.first(), Some(&Point::new(0, 0)));
/// assert_eq!(pts.last(), Some(&Point::new(4, 4)));
/// ```
pub fn quad_bezier_points(
    p0: impl Into<Point>,
    p1: impl Into<Point>,
    p2: impl Into<Point>,
    w: f64,
) -> Result<Vec<Point>, RasterError> {
    let (p0, p1, p2) = (p0.into(), p1.into(), p2.into());
    if !w.is_finite() {
        return Err(RasterError::NonFinite("Bézier weight"));
    }
    if !(0.0..=MAX_WEIGHT).contains(&w) {
        return Err(RasterError::OutOfRange(format!(
            "Bézier weight {w} is outside [0, {MAX_WEIGHT}]"
        )));
    }
    for p in [p0, p1, p2] {
        check_coord(p)?;
    }
    let mut out = Walk::default();
    if w == 0.0 {
        out.line(p0, p2);
    } else {
        curve(&mut out, p0, p1, p2, w);
    }
    Ok(out.finish())
}

pub(crate) fn check_coord(p: Point) -> Result<(), RasterError> {
    if p.x.abs() > MAX_CURVE_COORD || p.y.abs() > MAX_CURVE_COORD {
        return Err(RasterError::OutOfRange(format!(
            "curve control point ({}, {}) is beyond ±{MAX_CURVE_COORD}",
            p.x, p.y
        )));
    }
    Ok(())
}

/// The pixel walk of one or more pieces: consecutive repeats (the shared ends of adjacent
/// pieces) are dropped as they come, later repeats by [`Walk::finish`].
#[derive(Default)]
pub(crate) struct Walk {
    pub(crate) pts: Vec<Point>,
    /// The pieces appended; with more than one, non-consecutive repeats may exist.
    pieces: u32,
}

impl Walk {
    #[inline]
    fn push(&mut self, x: i64, y: i64) {
        let p = Point::new(x as i32, y as i32);
        if self.pts.last() != Some(&p) {
            self.pts.push(p);
        }
    }

    /// The midpoint line from `a` to `b`, both included.
    fn line(&mut self, a: Point, b: Point) {
        for p in line_points(a, b) {
            self.push(p.x as i64, p.y as i64);
        }
    }

    /// The straight finish of a segment, Zingl's line walk (§1.7) from the current pixel to
    /// `(x1, y1)`: its ties follow the walking direction, so point-reflected segments walked
    /// from reflected ends give reflected pixels.
    fn needle(&mut self, mut x0: i64, mut y0: i64, x1: i64, y1: i64) {
        let (dx, sx) = ((x1 - x0).abs(), if x0 < x1 { 1 } else { -1 });
        let (dy, sy) = (-(y1 - y0).abs(), if y0 < y1 { 1 } else { -1 });
        let mut err = dx + dy;
        loop {
            self.push(x0, y0);
            if x0 == x1 && y0 == y1 {
                return;
            }
            let e2 = 2 * err;
            if e2 >= dy {
                err += dy;
                x0 += sx;
            }
            if e2 <= dx {
                err += dx;
                y0 += sy;
            }
        }
    }

    /// Appends the pixels of a piece (reversed if it was walked from its far end).
    pub(crate) fn append(&mut self, piece: Walk, reverse: bool) {
        let mut pts = piece.pts;
        if reverse {
            pts.reverse();
        }
        self.pieces += piece.pieces.max(1);
        for p in pts {
            if self.pts.last() != Some(&p) {
                self.pts.push(p);
            }
        }
    }

    /// The pixels, each once, in the order of their first visit.
    pub(crate) fn finish(mut self) -> Vec<Point> {
        if self.pieces > 1 {
            let mut seen = HashSet::with_capacity(self.pts.len());
            self.pts.retain(|p| seen.insert(*p));
        }
        self.pts
    }
}

#[inline]
fn round(v: f64) -> i64 {
    (v + 0.5).floor() as i64
}

/// Zingl's full curve: cuts at the x extremum, then at the y extremum, then draws the
/// remaining monotone piece. `w` is the (unsquared) middle weight.
fn curve(out: &mut Walk, p0: Point, p1: Point, p2: Point, w: f64) {
    let (mut x0, mut y0) = (p0.x as i64, p0.y as i64);
    let (mut x1, mut y1) = (p1.x as i64, p1.y as i64);
    let (mut x2, mut y2) = (p2.x as i64, p2.y as i64);
    let mut w = w;
    // The pieces in walking order; reversed at the end if the walk started from P2.
    let mut piece = Walk::default();
    let mut reversed = false;
    let mut cut = false;
    let xx0 = (x0 - x1) as f64;
    let yy0 = (y0 - y1) as f64;
    if (x0 - x1) * (x2 - x1) > 0 {
        // x turns inside the curve (a horizontal cut).
        if (y0 - y1) * (y2 - y1) > 0 {
            // y turns too: cut first at the one nearer P0, walking from P2 if need be.
            let (x, y) = ((x0 - 2 * x1 + x2) as f64, (y0 - 2 * y1 + y2) as f64);
            if (xx0 * y).abs() > (yy0 * x).abs() {
                std::mem::swap(&mut x0, &mut x2);
                std::mem::swap(&mut y0, &mut y2);
                reversed = true;
            }
        }
        let t = cut_parameter(x0, x1, x2, w);
        let (px, py, ww, wn) = subdivide(x0, y0, x1, y1, x2, y2, w, t);
        let (x, y) = (round(px), round(py));
        // The tangent at the cut (row y) meets the legs P0P1 and P1P2.
        let ya = (px - x0 as f64) * (y1 - y0) as f64 / (x1 - x0) as f64 + y0 as f64;
        segment(&mut piece, x0, y0, x, round(ya), x, y, ww, true);
        cut = true;
        let yb = (px - x2 as f64) * (y1 - y2) as f64 / (x1 - x2) as f64 + y2 as f64;
        y1 = round(yb);
        x0 = x;
        x1 = x;
        y0 = y;
        w = wn;
    }
    if (y0 - y1) * (y2 - y1) > 0 {
        // y turns inside the (rest of the) curve (a vertical cut).
        let t = cut_parameter(y0, y1, y2, w);
        let (px, py, ww, wn) = subdivide(x0, y0, x1, y1, x2, y2, w, t);
        let (x, y) = (round(px), round(py));
        let xa = (x1 - x0) as f64 * (py - y0 as f64) / (y1 - y0) as f64 + x0 as f64;
        segment(&mut piece, x0, y0, round(xa), y, x, y, ww, true);
        cut = true;
        let xb = (x1 - x2) as f64 * (py - y2 as f64) / (y1 - y2) as f64 + x2 as f64;
        x1 = round(xb);
        x0 = x;
        y0 = y;
        y1 = y;
        w = wn;
    }
    segment(&mut piece, x0, y0, x1, y1, x2, y2, w * w, cut);
    out.append(piece, reversed);
}

/// The parameter where the coordinate `a(t)` (control values a0, a1, a2 with a1 outside
/// [a0, a2]) has its extremum.
fn cut_parameter(a0: i64, a1: i64, a2: i64, w: f64) -> f64 {
    if a0 == a2 || w == 1.0 {
        (a0 - a1) as f64 / (a0 - 2 * a1 + a2) as f64
    } else {
        let d = (a2 - a0) as f64;
        let mut q = (4.0 * w * w * (a0 - a1) as f64 * (a2 - a1) as f64 + d * d).sqrt();
        if a1 < a0 {
            q = -q;
        }
        (2.0 * w * (a0 - a1) as f64 - a0 as f64 + a2 as f64 + q) / (2.0 * (1.0 - w) * d)
    }
}

/// The curve point at `t`, the squared weight of the first half's middle point and the
/// weight of the second half's (the halves' end weights normalised to 1).
#[allow(clippy::too_many_arguments)]
fn subdivide(
    x0: i64,
    y0: i64,
    x1: i64,
    y1: i64,
    x2: i64,
    y2: i64,
    w: f64,
    t: f64,
) -> (f64, f64, f64, f64) {
    let (x0, y0, x1, y1, x2, y2) = (
        x0 as f64, y0 as f64, x1 as f64, y1 as f64, x2 as f64, y2 as f64,
    );
    let q = 1.0 / (2.0 * t * (1.0 - t) * (w - 1.0) + 1.0);
    let px = (t * t * (x0 - 2.0 * w * x1 + x2) + 2.0 * t * (w * x1 - x0) + x0) * q;
    let py = (t * t * (y0 - 2.0 * w * y1 + y2) + 2.0 * t * (w * y1 - y0) + y0) * q;
    let a = t * (w - 1.0) + 1.0;
    let ww = a * a * q;
    let wn = ((1.0 - t) * (w - 1.0) + 1.0) * q.sqrt();
    (px, py, ww, wn)
}

/// One monotone rational segment (Zingl's `plotQuadRationalBezierSeg`): `w` is the squared
/// middle weight, and `P1` lies between `P0` and `P2` in both coordinates. Appends the pixels
/// from `P0` to `P2`. `cut`: the segment is a piece of a curve that was cut, so a straight
/// piece is walked as Zingl walks it rather than drawn as the symmetric midpoint line.
#[allow(clippy::too_many_arguments)]
pub(crate) fn segment(
    out: &mut Walk,
    x0: i64,
    y0: i64,
    x1: i64,
    y1: i64,
    x2: i64,
    y2: i64,
    w: f64,
    cut: bool,
) {
    let mut piece = Walk::default();
    let reversed = walk_segment(&mut piece, x0, y0, x1, y1, x2, y2, w, cut);
    out.append(piece, reversed);
}

/// The walk of [`segment`]; true when it went from `P2` to `P0`.
#[allow(clippy::too_many_arguments)]
fn walk_segment(
    out: &mut Walk,
    mut x0: i64,
    mut y0: i64,
    x1: i64,
    y1: i64,
    mut x2: i64,
    mut y2: i64,
    mut w: f64,
    cut: bool,
) -> bool {
    let (sxi, syi) = (x2 - x1, y2 - y1);
    let mut dx = (x0 - x2) as f64;
    let mut dy = (y0 - y2) as f64;
    let mut xx = (x0 - x1) as f64;
    let mut yy = (y0 - y1) as f64;
    let mut xy = xx * syi as f64 + yy * sxi as f64;
    let mut cur = xx * syi as f64 - yy * sxi as f64;
    // P1 between P0 and P2 is the precondition; rounded cut points can break it by a
    // pixel, which the walk's budget and overshoot checks absorb.
    let mut reversed = false;
    if cur == 0.0 || w <= 0.0 {
        if cut {
            // A straight piece after a cut (P1 on the chord, often a rounded cut point on
            // P0): Zingl's line walk, as his algorithm and skimage draw it. The symmetric
            // midpoint line can break a tie towards a pixel an earlier piece already drew,
            // and dropping that repeat would leave a gap in the curve.
            out.needle(x0, y0, x2, y2);
        } else {
            // A straight segment: the midpoint line, the same from both ends.
            out.line(
                Point::new(x0 as i32, y0 as i32),
                Point::new(x2 as i32, y2 as i32),
            );
        }
        return false;
    }
    {
        if (sxi * sxi + syi * syi) as f64 > xx * xx + yy * yy {
            // Start from the end with the longer leg.
            std::mem::swap(&mut x0, &mut x2);
            std::mem::swap(&mut y0, &mut y2);
            cur = -cur;
            reversed = true;
        }
        xx = 2.0 * (4.0 * w * sxi as f64 * xx + dx * dx);
        yy = 2.0 * (4.0 * w * syi as f64 * yy + dy * dy);
        let sx: i64 = if x0 < x2 { 1 } else { -1 };
        let sy: i64 = if y0 < y2 { 1 } else { -1 };
        xy = -2.0 * (sx * sy) as f64 * (2.0 * w * xy + dx * dy);
        if cur * ((sx * sy) as f64) < 0.0 {
            xx = -xx;
            yy = -yy;
            xy = -xy;
            cur = -cur;
        }
        dx = 4.0 * w * (x1 - x0) as f64 * sy as f64 * cur + xx / 2.0 + xy;
        dy = 4.0 * w * (y0 - y1) as f64 * sx as f64 * cur + yy / 2.0 + xy;
        if w < 0.5 && (dy > xy || dx < xy) {
            // A flat ellipse arc: the walk would fail at the start; draw it as two halves
            // (each with squared weight (w + 1)/2 >= ½, so this does not recurse further).
            let half = (w + 1.0) / 2.0;
            w = w.sqrt();
            let k = 1.0 / (w + 1.0);
            let (fx0, fy0, fx1, fy1, fx2, fy2) = (
                x0 as f64, y0 as f64, x1 as f64, y1 as f64, x2 as f64, y2 as f64,
            );
            let mx = round((fx0 + 2.0 * w * fx1 + fx2) * k / 2.0);
            let my = round((fy0 + 2.0 * w * fy1 + fy2) * k / 2.0);
            let ax = round((w * fx1 + fx0) * k);
            let ay = round((w * fy1 + fy0) * k);
            segment(out, x0, y0, ax, ay, mx, my, half, cut);
            let bx = round((w * fx1 + fx2) * k);
            let by = round((w * fy1 + fy2) * k);
            segment(out, mx, my, bx, by, x2, y2, half, cut);
            return reversed;
        }
        let mut err = dx + dy - xy;
        // Each pass moves at least one pixel towards P2 in x or y.
        let mut budget = (x2 - x0).abs() + (y2 - y0).abs() + 1;
        loop {
            out.push(x0, y0);
            if x0 == x2 && y0 == y2 {
                return reversed;
            }
            let x_step = 2.0 * err > dy;
            let y_step = 2.0 * (err + yy) < -dy;
            let (px, py) = (x0, y0);
            if 2.0 * err < dx || y_step {
                y0 += sy;
                dy += xy;
                dx += xx;
                err += dx;
            }
            if 2.0 * err > dx || x_step {
                x0 += sx;
                dx += xy;
                dy += yy;
                err += dy;
            }
            budget -= 1;
            let overshot = (x2 - x0) * sx < 0 || (y2 - y0) * sy < 0;
            if (px, py) == (x0, y0) || overshot || budget <= 0 {
                // Not a walk any more (rounding at extreme inputs): finish straight.
                if overshot {
                    x0 = px;
                    y0 = py;
                }
                break;
            }
            if !(dy <= xy && dx >= xy) {
                // The gradient has turned: the rest is a needle.
                break;
            }
        }
    }
    out.needle(x0, y0, x2, y2);
    reversed
}
