//! Exact-area antialiased disks, axis-aligned ellipses and circle outlines.
//!
//! # Method
//! The coverage of pixel (x, y) is the exact area of the pixel square inside the shape, in
//! closed form. For the unit disk, let `Q(x, y) = ∫₀ˣ∫₀ʸ 1[s² + t² ≤ 1] dt ds` (a signed
//! quarter-disk area, odd in each argument). For `x, y ≥ 0` (clamped to 1):
//! `Q = x·y` when `x² + y² ≤ 1`, else `Q = y·x* + F(x) − F(x*)` with `x* = √(1 − y²)` and
//! `F(t) = ½(t√(1 − t²) + asin t)`, the antiderivative of `√(1 − t²)`. The area of the disk
//! inside any axis box `[a, b] × [c, d]` is then `Q(b,d) − Q(a,d) − Q(b,c) + Q(a,c)`
//! (inclusion–exclusion of a 2D cumulative integral). An ellipse with radii (rx, ry) is the
//! unit disk scaled, so its area in a box is `rx·ry` times the unit disk's in the scaled box.
//! A circle outline of width w is the ring `disk(r + w/2) − disk(r − w/2)`.
//!
//! # Guarantee
//! Exact up to `f64` rounding; the cancellation in the inclusion–exclusion costs about
//! `1e−16·rx·ry` per pixel, so radii are limited to 1e6 px ([`RasterError::OutOfRange`]
//! beyond), where the error is still below 1e−4. Tested against numerical integration.

use crate::{geom::MAX_PIXELS, BlendSpace, Canvas, RasterError, Rect, Rgba8};

const MAX_RADIUS: f64 = 1e6;

fn f_anti(t: f64) -> f64 {
    0.5 * (t * (1.0 - t * t).max(0.0).sqrt() + t.asin())
}

/// Signed area of the unit disk in `[0, x] × [0, y]`.
fn q(x: f64, y: f64) -> f64 {
    let s = x.signum() * y.signum();
    let (x, y) = (x.abs().min(1.0), y.abs().min(1.0));
    if x == 0.0 || y == 0.0 {
        return 0.0;
    }
    let a = if x * x + y * y <= 1.0 {
        x * y
    } else {
        let xs = (1.0 - y * y).max(0.0).sqrt();
        y * xs + f_anti(x) - f_anti(xs)
    };
    s * a
}

/// Area of the unit disk inside `[a, b] × [c, d]`.
fn unit_disk_box(a: f64, b: f64, c: f64, d: f64) -> f64 {
    q(b, d) - q(a, d) - q(b, c) + q(a, c)
}

fn check(center: [f64; 2], radii: &[f64]) -> Result<(), RasterError> {
    if !center[0].is_finite() || !center[1].is_finite() || radii.iter().any(|r| !r.is_finite()) {
        return Err(RasterError::NonFinite("ellipse centre or radius"));
    }
    if radii.iter().any(|&r| !(0.0..=MAX_RADIUS).contains(&r)) {
        return Err(RasterError::OutOfRange(format!(
            "radii {radii:?} must lie in [0, 1e6]"
        )));
    }
    if center[0].abs() > 1e12 || center[1].abs() > 1e12 {
        return Err(RasterError::OutOfRange(
            "ellipse centre beyond ±1e12".into(),
        ));
    }
    Ok(())
}

fn alloc(clip: Rect) -> Result<Vec<f32>, RasterError> {
    let n = clip.width() as u64 * clip.height() as u64;
    if n > MAX_PIXELS {
        return Err(RasterError::OutOfRange(format!(
            "coverage clip of {n} pixels exceeds {MAX_PIXELS}"
        )));
    }
    Ok(vec![0.0; n as usize])
}

/// Adds `sign ×` the ellipse's exact per-pixel area into `out` (row-major over `clip`),
/// visiting only the pixels of its bounding box.
fn accumulate(out: &mut [f32], clip: Rect, c: [f64; 2], rx: f64, ry: f64, sign: f64) {
    if rx <= 0.0 || ry <= 0.0 || clip.is_empty() {
        return;
    }
    let w = clip.width() as usize;
    let x0 = ((c[0] - rx - 0.5).floor() as i64).max(clip.x0 as i64);
    let x1 = ((c[0] + rx + 0.5).ceil() as i64 + 1).min(clip.x1 as i64);
    let y0 = ((c[1] - ry - 0.5).floor() as i64).max(clip.y0 as i64);
    let y1 = ((c[1] + ry + 0.5).ceil() as i64 + 1).min(clip.y1 as i64);
    for y in y0..y1 {
        let cc = (y as f64 - 0.5 - c[1]) / ry;
        let dd = (y as f64 + 0.5 - c[1]) / ry;
        let row = (y - clip.y0 as i64) as usize * w;
        for x in x0..x1 {
            let a = (x as f64 - 0.5 - c[0]) / rx;
            let b = (x as f64 + 0.5 - c[0]) / rx;
            let area = rx * ry * unit_disk_box(a, b, cc, dd);
            let o = &mut out[row + (x - clip.x0 as i64) as usize];
            *o = (*o as f64 + sign * area).clamp(0.0, 1.0) as f32;
        }
    }
}

/// Exact area coverage of the axis-aligned ellipse with centre `center` and radii
/// `rx`, `ry`, row-major over `clip`.
pub fn ellipse_coverage(
    center: [f64; 2],
    rx: f64,
    ry: f64,
    clip: Rect,
) -> Result<Vec<f32>, RasterError> {
    check(center, &[rx, ry])?;
    let mut out = alloc(clip)?;
    accumulate(&mut out, clip, center, rx, ry, 1.0);
    Ok(out)
}

/// Exact area coverage of the disk of radius `r`, row-major over `clip`.
pub fn disk_coverage(center: [f64; 2], r: f64, clip: Rect) -> Result<Vec<f32>, RasterError> {
    ellipse_coverage(center, r, r, clip)
}

/// Exact area coverage of the circle outline of radius `r` and stroke width `width`: the
/// ring between radii `r − width/2` (at least 0) and `r + width/2`.
pub fn ring_coverage(
    center: [f64; 2],
    r: f64,
    width: f64,
    clip: Rect,
) -> Result<Vec<f32>, RasterError> {
    check(center, &[r, width])?;
    let outer = r + width / 2.0;
    let inner = (r - width / 2.0).max(0.0);
    check(center, &[outer])?;
    let mut out = alloc(clip)?;
    accumulate(&mut out, clip, center, outer, outer, 1.0);
    accumulate(&mut out, clip, center, inner, inner, -1.0);
    Ok(out)
}

impl Canvas {
    /// Fills an axis-aligned ellipse with exact-area antialiasing.
    pub fn fill_ellipse_aa(
        &mut self,
        center: [f64; 2],
        rx: f64,
        ry: f64,
        color: Rgba8,
        space: BlendSpace,
    ) -> Result<(), RasterError> {
        let clip = bbox_clip(self.bounds(), center, rx + 1.0, ry + 1.0);
        let cov = ellipse_coverage(center, rx, ry, clip)?;
        self.fill_coverage(clip, &cov, color, space)
    }

    /// Strokes a circle of radius `r` with a line of width `width`, exact-area antialiased.
    pub fn stroke_circle_aa(
        &mut self,
        center: [f64; 2],
        r: f64,
        width: f64,
        color: Rgba8,
        space: BlendSpace,
    ) -> Result<(), RasterError> {
        let e = r + width.abs() / 2.0 + 1.0;
        let clip = bbox_clip(self.bounds(), center, e, e);
        let cov = ring_coverage(center, r, width, clip)?;
        self.fill_coverage(clip, &cov, color, space)
    }
}

/// The canvas bounds cut to a shape's bounding box (when the inputs are finite).
fn bbox_clip(bounds: Rect, c: [f64; 2], ex: f64, ey: f64) -> Rect {
    if !(c[0].is_finite() && c[1].is_finite() && ex.is_finite() && ey.is_finite()) {
        return Rect::new(0, 0, 0, 0);
    }
    let cl = |v: f64| v.clamp(i32::MIN as f64, i32::MAX as f64) as i32;
    bounds.intersect(&Rect::new(
        cl((c[0] - ex).floor()),
        cl((c[1] - ey).floor()),
        cl((c[0] + ex).ceil() + 1.0),
        cl((c[1] + ey).ceil() + 1.0),
    ))
}
