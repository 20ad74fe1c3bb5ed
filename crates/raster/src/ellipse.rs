//! The two-region midpoint ellipse (Pitteway 1967; Van Aken 1984; Shirley et al. §8.1's
//! implicit-curve drawing) for an axis-aligned ellipse with integer semi-axes `a` (along x)
//! and `b` (along y), every pixel exactly once. The pixel rule is stated on
//! [`ellipse_points`].
//!
//! # Incremental form
//! Both decision variables are `4F` at the midpoint, updated with second-order differences
//! (`ΔE = 4b²(2u + 3)` grows by `8b²`; the row step adds `−8a²(v − 1)`, and so on). Products
//! reach `4a²b²`, so semi-axes are limited to [`MAX_SEMI_AXIS`] = 2³¹ − 1 and the arithmetic
//! is `i128`.

use crate::{Point, RasterError};

/// The largest semi-axis [`ellipse_points`] accepts (2³¹ − 1): `4a²b²` then fits `i128`.
pub const MAX_SEMI_AXIS: u32 = i32::MAX as u32;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Stage {
    Region1,
    Region2,
    Tail,
    Done,
}

/// The pixels of a midpoint ellipse, each exactly once (see [`ellipse_points`]).
/// Pixels whose coordinates do not fit `i32` are skipped.
#[derive(Debug, Clone)]
pub struct EllipsePoints {
    cx: i64,
    cy: i64,
    a: i128,
    a2: i128,
    b2: i128,
    /// Current quadrant pixel.
    u: i128,
    v: i128,
    stage: Stage,
    /// Region 1: `4F(u + 1, v − ½)`; region 2: `4F(u + ½, v − 1)`.
    d: i128,
    /// Region-1 flatness test `a²(2v − 1) − 2b²(u + 1)`, kept incrementally.
    g: i128,
    /// Mirror images of the current quadrant pixel still to emit (bit k = image k).
    mask: u8,
}

impl EllipsePoints {
    /// Moves to the next quadrant pixel; false when the quadrant is finished.
    fn advance(&mut self) -> bool {
        let (a2, b2) = (self.a2, self.b2);
        loop {
            match self.stage {
                Stage::Region1 => {
                    if self.u < self.a && self.v > 0 && self.g > 0 {
                        // d = 4F(u+1, v−½) = 4b²(u+1)² + a²(2v−1)² − 4a²b².
                        if self.d <= 0 {
                            self.d += 4 * b2 * (2 * self.u + 3);
                        } else {
                            self.d += 4 * b2 * (2 * self.u + 3) - 8 * a2 * (self.v - 1);
                            self.v -= 1;
                            self.g -= 2 * a2;
                        }
                        self.g -= 2 * b2;
                        self.u += 1;
                        return true;
                    }
                    // Enter region 2 at row v − 1: d = 4F(u + ½, v − 1).
                    self.stage = Stage::Region2;
                    let (u, w) = (self.u, self.v - 1);
                    self.d = b2 * (2 * u + 1) * (2 * u + 1) + 4 * a2 * w * w - 4 * a2 * b2;
                }
                Stage::Region2 => {
                    if self.v > 0 {
                        let w = self.v - 1;
                        if self.d <= 0 {
                            // Midpoint inside: step right too.
                            self.d += 8 * b2 * (self.u + 1);
                            self.u += 1;
                        }
                        // Row w → w − 1: 4a²((w−1)² − w²).
                        self.d += 4 * a2 * (1 - 2 * w);
                        self.v = w;
                        return true;
                    }
                    self.stage = Stage::Tail;
                }
                Stage::Tail => {
                    if self.u < self.a {
                        self.u += 1;
                        return true;
                    }
                    self.stage = Stage::Done;
                }
                Stage::Done => return false,
            }
        }
    }
}

/// The four mirror images of a quadrant pixel that are distinct.
#[inline]
fn quadrant_mask(u: i128, v: i128) -> u8 {
    match (u == 0, v == 0) {
        (true, true) => 0b0001,
        (true, false) => 0b0101,
        (false, true) => 0b0011,
        (false, false) => 0b1111,
    }
}

impl Iterator for EllipsePoints {
    type Item = Point;

    fn next(&mut self) -> Option<Point> {
        loop {
            if self.mask == 0 {
                if !self.advance() {
                    return None;
                }
                self.mask = quadrant_mask(self.u, self.v);
            }
            let k = self.mask.trailing_zeros();
            self.mask &= self.mask - 1;
            let (u, v) = (self.u as i64, self.v as i64);
            let (dx, dy) = match k {
                0 => (u, v),
                1 => (-u, v),
                2 => (u, -v),
                _ => (-u, -v),
            };
            if let (Ok(x), Ok(y)) = (i32::try_from(self.cx + dx), i32::try_from(self.cy + dy)) {
                return Some(Point::new(x, y));
            }
        }
    }
}

/// The midpoint ellipse with semi-axes `semi_x` (along x) and `semi_y` (along y) around
/// `center`, every pixel once. Errors when a semi-axis exceeds [`MAX_SEMI_AXIS`].
///
/// # Pixel rule (exact, tested against an integer oracle)
/// Work in the quadrant `u, v >= 0` (offsets from the centre) with the implicit function
/// `F(u, v) = b²u² + a²v² − a²b²`; the other quadrants are mirror images, and pixels on an
/// axis (`u = 0` or `v = 0`) are emitted once. The quadrant is one 8-connected walk from
/// `(0, b)` to `(a, 0)`:
///
/// 1. **Region 1** (the flat part, one pixel per column): start at `(0, b)`. While
///    `u < a`, `v > 0` and the gradient at the next midpoint is still flat,
///    `2b²(u + 1) < a²(2v − 1)`, step to column `u + 1`, keeping `v` if the midpoint
///    `(u + 1, v − ½)` is inside (`F <= 0`), else `v − 1`. Equivalently, with the
///    column-nearest row `v*(u) = ⌊(1 + isqrt(⌊4b²(a² − u²)/a²⌋))/2⌋`, the new row is
///    `v*(u + 1)` clamped to `[v − 1, v]`.
/// 2. **Region 2** (the steep part, one pixel per row): from the last region-1 pixel
///    `(U, V)`, for rows `w = V − 1` down to 0, step to `u + 1` if the midpoint `(u + ½, w)`
///    is inside, else keep `u`. Equivalently, with the row-nearest column
///    `u*(w) = ⌊(1 + isqrt(⌊4a²(b² − w²)/b²⌋))/2⌋`, the new column is `u*(w)` clamped to
///    `[u, u + 1]`.
/// 3. **Tail**: if the walk reaches row 0 before column `a` (very flat ellipses, where region
///    1 stops at `v = 0`), the pixels `(u, 0)` up to `u = a` complete it.
///
/// The clamps never bind on ordinary ellipses; they make the walk 8-connected by
/// construction. Each step moves strictly forward, so no pixel repeats. Degenerate axes
/// follow from the same walk: `a = 0` is the vertical segment `|v| <= b`, `b = 0` the
/// horizontal one, and `a = b = 0` one pixel. For `a = b` this is the midpoint circle except
/// possibly at the octant junction (the region switch is a gradient test, the circle's an
/// `x <= y` test).
///
/// ```
/// use scanray_raster::{ellipse_points, Point};
/// let mut pts: Vec<Point> = ellipse_points((0, 0), 2, 1).unwrap().collect();
/// pts.sort();
/// let expected = [(-2, 0), (-1, -1), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 1), (2, 0)];
/// assert_eq!(pts, expected.map(Point::from));
/// ```
pub fn ellipse_points(
    center: impl Into<Point>,
    semi_x: u32,
    semi_y: u32,
) -> Result<EllipsePoints, RasterError> {
    if semi_x > MAX_SEMI_AXIS || semi_y > MAX_SEMI_AXIS {
        return Err(RasterError::OutOfRange(format!(
            "ellipse semi-axes {semi_x}, {semi_y} exceed {MAX_SEMI_AXIS}"
        )));
    }
    let c = center.into();
    let (a, b) = (semi_x as i128, semi_y as i128);
    let (a2, b2) = (a * a, b * b);
    Ok(EllipsePoints {
        cx: c.x as i64,
        cy: c.y as i64,
        a,
        a2,
        b2,
        u: 0,
        v: b,
        stage: Stage::Region1,
        d: 4 * b2 + a2 * (2 * b - 1) * (2 * b - 1) - 4 * a2 * b2,
        g: a2 * (2 * b - 1) - 2 * b2,
        mask: quadrant_mask(0, b),
    })
}
