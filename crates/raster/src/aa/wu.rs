//! Xiaolin Wu's antialiased line (Wu, "An efficient antialiasing technique", SIGGRAPH
//! 1991; Foley et al. §3.17 for the intensity-by-distance view). The coverage rule and its
//! invariants are stated on [`wu_line`].
//!
//! `v(u)` is evaluated directly per column (no accumulated 1/m), and only the columns of
//! the clip are visited, so a line with ±1e9 endpoints costs the clip's width.

use crate::{BlendSpace, Canvas, Point, RasterError, Rect, Rgba8};

const LIMIT: f64 = (1u64 << 40) as f64;

fn check(p: [f64; 2]) -> Result<(), RasterError> {
    if !p[0].is_finite() || !p[1].is_finite() {
        return Err(RasterError::NonFinite("line endpoint"));
    }
    if p[0].abs() > LIMIT || p[1].abs() > LIMIT {
        return Err(RasterError::OutOfRange(format!(
            "line endpoint {p:?} exceeds ±2^40 pixels"
        )));
    }
    Ok(())
}

/// Calls `f(pixel, coverage)` for every pixel of `clip` that the Wu line from `p0` to `p1`
/// covers with non-zero coverage, column by column along the major axis.
///
/// # The rule, exactly
/// Let u be the major axis (x when |Δx| ≥ |Δy|, else y) and v the minor; order the endpoints
/// so that u0 ≤ u1 and let m = Δv/Δu. For every integer column u whose square
/// [u−½, u+½] overlaps [u0, u1], with overlap length `w_u` (1 inside the line, Wu's
/// "x-gap" at the ends), the line's minor coordinate at the column centre is
/// `v(u) = v0 + (u − u0)·m`, and the two pixels bracketing it get
///
/// `coverage(u, j) = w_u · max(0, 1 − |v(u) − j|)`, for `j = ⌊v(u)⌋` and `⌊v(u)⌋ + 1`,
///
/// a tent filter of the minor-axis distance. Invariants (tested): each column's coverages
/// sum to `w_u`; their centroid is exactly `v(u)`; swapping the endpoints changes nothing;
/// a zero-length line draws nothing.
///
pub fn wu_line(
    p0: [f64; 2],
    p1: [f64; 2],
    clip: Rect,
    mut f: impl FnMut(Point, f32),
) -> Result<(), RasterError> {
    check(p0)?;
    check(p1)?;
    if clip.is_empty() {
        return Ok(());
    }
    let (dx, dy) = (p1[0] - p0[0], p1[1] - p0[1]);
    let x_major = dx.abs() >= dy.abs();
    // (u, v) coordinates and the clip in them.
    let (mut a, mut b, cu0, cu1, cv0, cv1) = if x_major {
        (p0, p1, clip.x0, clip.x1, clip.y0, clip.y1)
    } else {
        (
            [p0[1], p0[0]],
            [p1[1], p1[0]],
            clip.y0,
            clip.y1,
            clip.x0,
            clip.x1,
        )
    };
    if a[0] > b[0] {
        std::mem::swap(&mut a, &mut b);
    }
    let du = b[0] - a[0];
    if du <= 0.0 {
        return Ok(());
    }
    let m = (b[1] - a[1]) / du;
    let first = ((a[0] - 0.5).ceil() as i64).max(cu0 as i64);
    let last = ((b[0] + 0.5).floor() as i64).min(cu1 as i64 - 1);
    for u in first..=last {
        let uf = u as f64;
        let w = (uf + 0.5).min(b[0]) - (uf - 0.5).max(a[0]);
        if w <= 0.0 {
            continue;
        }
        let v = a[1] + (uf - a[0]) * m;
        let j = v.floor();
        let fr = v - j;
        for (jj, c) in [(j, w * (1.0 - fr)), (j + 1.0, w * fr)] {
            if c > 0.0 && jj >= cv0 as f64 && jj < cv1 as f64 {
                let p = if x_major {
                    Point::new(u as i32, jj as i32)
                } else {
                    Point::new(jj as i32, u as i32)
                };
                f(p, c as f32);
            }
        }
    }
    Ok(())
}

impl Canvas {
    /// Draws a Wu antialiased line (see [`wu_line`]) in `color`, blended in `space`.
    pub fn draw_line_wu(
        &mut self,
        p0: [f64; 2],
        p1: [f64; 2],
        color: Rgba8,
        space: BlendSpace,
    ) -> Result<(), RasterError> {
        let clip = self.bounds();
        let mut pts = Vec::new();
        wu_line(p0, p1, clip, |p, c| pts.push((p, c)))?;
        for (p, c) in pts {
            self.blend_coverage(p, color, c, space);
        }
        Ok(())
    }
}
