//! The rotated ellipse outline as four rational quadratic Bézier segments (A. Zingl, "A
//! Rasterizing Algorithm for Drawing Curves", Technikum-Wien 2012, §4.3-4.4).
//!
//! # Algorithm
//! The ellipse with semi-axes `a` (along x) and `b` (along y), turned by `angle`, has the
//! bounding box half-sizes `xd = √(a² − z sin θ)`, `yd = √(b² + z sin θ)` with
//! `z = (a² − b²) sin θ`. The box is rounded to integer half-sizes `A, B` around the centre,
//! and the ellipse inscribed in that integer box with the same shear is drawn: its four
//! quadrant arcs are rational quadratic Béziers whose middle control points are the box
//! corners, whose end points are where the ellipse touches the box sides (snapped to pixel
//! centres), and whose squared weights are `w` and `1 − w` with
//! `w = (4AB − z') / (8AB)`, `z' = 4 z AB cos θ / (xd yd)` truncated to an integer (the
//! paper's integer rotation parameter). Each arc is one monotone segment of
//! [`crate::quad_bezier_points`]'s walk. When `z'` is 0 (no rotation, a circle, or a
//! degenerate axis) the outline is the axis-aligned midpoint ellipse [`crate::ellipse_points`]
//! in the same box, the paper's choice too.
//!
//! # Invariants (tested in `tests/rotated_ellipse.rs`)
//! - A closed 8-connected walk: consecutive pixels (and the last and first) are
//!   8-neighbours; every pixel appears once.
//! - Point symmetry: the pixel set is symmetric about the centre (the four arcs are two pairs
//!   of point reflections, walked from reflected ends).
//! - Every pixel centre lies within [`ROTATED_ELLIPSE_DISTANCE_BOUND`] px of the true rotated
//!   ellipse evaluated in f64 (the box rounding moves the curve by up to ½ px).
//! - `angle` and `angle + π` give the same pixels.
//! - Semi-axes up to [`crate::MAX_CURVE_COORD`], centre within ±[`crate::MAX_CURVE_COORD`];
//!   other input is a [`RasterError`].

use crate::bezier::{check_coord, segment, Walk};
use crate::{ellipse_points, Point, RasterError, MAX_CURVE_COORD};

/// The distance (px) from any output pixel centre to the true rotated ellipse that the tests
/// verify.
pub const ROTATED_ELLIPSE_DISTANCE_BOUND: f64 = 1.25;

/// The outline of the ellipse centred on `center` with semi-axis `a` along x and `b` along
/// y, rotated by `angle` radians (from +x towards +y, i.e. clockwise on a y-down image), as
/// a closed walk with each pixel once.
///
/// Errors: `angle` NaN or infinite; a semi-axis above [`MAX_CURVE_COORD`] or a centre
/// beyond ±[`MAX_CURVE_COORD`].
///
/// ```
/// use scanray_raster::{rotated_ellipse_points, Point};
/// let pts = rotated_ellipse_points((0, 0), 6, 2, 0.5).unwrap();
/// for p in &pts {
///     assert!(pts.contains(&Point::new(-p.x, -p.y))); // point-symmetric
/// }
/// ```
pub fn rotated_ellipse_points(
    center: impl Into<Point>,
    a: u32,
    b: u32,
    angle: f64,
) -> Result<Vec<Point>, RasterError> {
    let center = center.into();
    if !angle.is_finite() {
        return Err(RasterError::NonFinite("ellipse angle"));
    }
    check_coord(center)?;
    if a > MAX_CURVE_COORD as u32 || b > MAX_CURVE_COORD as u32 {
        return Err(RasterError::OutOfRange(format!(
            "ellipse semi-axes {a}, {b}: at most {MAX_CURVE_COORD}"
        )));
    }
    let (s, c) = angle.sin_cos();
    let (a2, b2) = ((a as f64) * (a as f64), (b as f64) * (b as f64));
    let z = (a2 - b2) * s;
    let xd = (a2 - z * s).max(0.0).sqrt();
    let yd = (b2 + z * s).max(0.0).sqrt();
    let (ai, bi) = ((xd + 0.5) as i64, (yd + 0.5) as i64);
    let zi = if xd * yd > 0.0 {
        (4.0 * (z * (ai * bi) as f64 / (xd * yd)) * c) as i64
    } else {
        0
    };
    let (cx, cy) = (center.x as i64, center.y as i64);
    if zi == 0 {
        let pts = ellipse_points(center, ai as u32, bi as u32)?;
        return Ok(pts.collect());
    }
    Ok(ellipse_rect(cx - ai, cy - bi, cx + ai, cy + bi, zi))
}

/// The ellipse inscribed in the pixel box `[x0, x1] × [y0, y1]` with the integer shear
/// parameter `zd` (`|zd| <= (x1 − x0)(y1 − y0)`), as a closed walk (Zingl's
/// `plotRotatedEllipseRect`).
fn ellipse_rect(x0: i64, y0: i64, x1: i64, y1: i64, zd: i64) -> Vec<Point> {
    let (xd, yd) = (x1 - x0, y1 - y0);
    let area = (xd * yd) as f64;
    let w = if area != 0.0 {
        ((area - zd as f64) / (area + area)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    // Where the ellipse touches the box sides, snapped to pixel centres.
    let xe = ((xd as f64) * w + 0.5).floor() as i64;
    let ye = ((yd as f64) * w + 0.5).floor() as i64;
    let mut out = Walk::default();
    let piece = |f: &dyn Fn(&mut Walk)| {
        let mut p = Walk::default();
        f(&mut p);
        p
    };
    // From the left side's touch point round the box: bottom-left, bottom-right (walked
    // backwards), top-right, top-left (backwards).
    out.append(
        piece(&|p| segment(p, x0, y0 + ye, x0, y1, x1 - xe, y1, w, false)),
        false,
    );
    out.append(
        piece(&|p| segment(p, x1, y1 - ye, x1, y1, x1 - xe, y1, 1.0 - w, false)),
        true,
    );
    out.append(
        piece(&|p| segment(p, x1, y1 - ye, x1, y0, x0 + xe, y0, w, false)),
        false,
    );
    out.append(
        piece(&|p| segment(p, x0, y0 + ye, x0, y0, x0 + xe, y0, 1.0 - w, false)),
        true,
    );
    let mut pts = out.finish();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    pts
}
