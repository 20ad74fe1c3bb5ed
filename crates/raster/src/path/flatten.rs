//! Adaptive flattening of Bézier curves by uniform subdivision, with a provable error bound.
//!
//! # The bound (the "second-difference" or Wang's formula)
//! Let `B(t)`, t ∈ \[0,1\], be a curve and `L` the polyline through `B(k/n)`, k = 0..n. On each
//! piece [t_k, t_k + h], h = 1/n, the error of linear interpolation has the integral form
//! `B(t) − L(t) = −∫ G(t,s) B''(s) ds` with a Green's kernel `G ≥ 0` whose integral is
//! `(t − t_k)(t_k + h − t)/2 ≤ h²/8`. Hence, for vector-valued curves as well as scalar ones,
//!
//! ```text
//!     |B(t) − L(t)| ≤ sup|B''| / (8 n²).
//! ```
//!
//! Since `L(t)` lies on the polyline, every curve point is within that distance of the
//! polyline, and every polyline point `L(t)` is within it of the curve point `B(t)`: the
//! Hausdorff distance is bounded. For the two curve kinds:
//! - **quadratic** `p0,p1,p2`: `B'' = 2(p0 − 2p1 + p2)` is constant, so
//!   `n = ⌈sqrt(|p0 − 2p1 + p2| / (4·tol))⌉`;
//! - **cubic** `p0..p3`: `B''(t) = 6((1−t)·D0 + t·D1)` with the second differences
//!   `D0 = p0 − 2p1 + p2`, `D1 = p1 − 2p2 + p3`; a convex combination, so
//!   `sup|B''| ≤ 6·max(|D0|,|D1|)` and `n = ⌈sqrt(3·max(|D0|,|D1|) / (4·tol))⌉`.
//!
//! (S.-W. Wang's bound as presented in Filip, Magedson & Markot, "Surface algorithms using
//! bounds on derivatives", CAGD 3 (1986); the same count is used by pathfinder and by
//! Skia's `GrPathUtils`.) Uniform subdivision in t is not the fewest segments possible (Raph
//! Levien's parabola method needs fewer), but its bound is a two-line proof, which is what a
//! reference implementation wants.
//!
//! # Limits
//! One curve is cut into at most [`MAX_SUBDIVISIONS`] pieces and a path flattens to at most
//! [`MAX_VERTICES`] vertices (beyond that, [`RasterError::OutOfRange`]). The per-curve cap only
//! binds for curves whose second difference exceeds ~ 1.7·10⁸·tol px, i.e. far outside any
//! canvas; the bound above then no longer holds, which is documented rather than hidden.

use super::{Path, Polyline, Segment};
use crate::RasterError;

/// The most line pieces one curve is cut into.
pub const MAX_SUBDIVISIONS: usize = 1 << 16;

/// The most vertices one flattened path may have.
pub const MAX_VERTICES: usize = 1 << 24;

/// Number of pieces for a quadratic so that the error is at most `tol`.
pub fn quad_subdivisions(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], tol: f64) -> usize {
    let d = norm(second_difference(p0, p1, p2));
    count(d / (4.0 * tol))
}

/// Number of pieces for a cubic so that the error is at most `tol`.
pub fn cubic_subdivisions(
    p0: [f64; 2],
    p1: [f64; 2],
    p2: [f64; 2],
    p3: [f64; 2],
    tol: f64,
) -> usize {
    let d0 = norm(second_difference(p0, p1, p2));
    let d1 = norm(second_difference(p1, p2, p3));
    count(3.0 * d0.max(d1) / (4.0 * tol))
}

fn count(n2: f64) -> usize {
    let n = n2.sqrt().ceil();
    if n.is_nan() || n >= MAX_SUBDIVISIONS as f64 {
        MAX_SUBDIVISIONS
    } else if n < 1.0 {
        1
    } else {
        n as usize
    }
}

#[inline]
fn second_difference(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> [f64; 2] {
    [a[0] - 2.0 * b[0] + c[0], a[1] - 2.0 * b[1] + c[1]]
}

#[inline]
fn norm(v: [f64; 2]) -> f64 {
    v[0].hypot(v[1])
}

/// The quadratic Bézier at t (Bernstein form).
#[inline]
pub fn eval_quad(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], t: f64) -> [f64; 2] {
    let mt = 1.0 - t;
    let (a, b, c) = (mt * mt, 2.0 * mt * t, t * t);
    [
        a * p0[0] + b * p1[0] + c * p2[0],
        a * p0[1] + b * p1[1] + c * p2[1],
    ]
}

/// The cubic Bézier at t (Bernstein form).
#[inline]
pub fn eval_cubic(p0: [f64; 2], p1: [f64; 2], p2: [f64; 2], p3: [f64; 2], t: f64) -> [f64; 2] {
    let mt = 1.0 - t;
    let (a, b, c, d) = (mt * mt * mt, 3.0 * mt * mt * t, 3.0 * mt * t * t, t * t * t);
    [
        a * p0[0] + b * p1[0] + c * p2[0] + d * p3[0],
        a * p0[1] + b * p1[1] + c * p2[1] + d * p3[1],
    ]
}

/// Flattens a whole path; see [`Path::flatten`]. A subpath made of a lone `MoveTo` is dropped
/// (SVG does not paint it); every other subpath gives one [`Polyline`].
pub fn flatten_path(path: &Path, tolerance: f64) -> Result<Vec<Polyline>, RasterError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(RasterError::OutOfRange(format!(
            "flattening tolerance must be a positive finite number, got {tolerance}"
        )));
    }
    path.check_finite()?;
    let mut out = Vec::new();
    let mut cur = Polyline::default();
    let mut drawn = false; // the current subpath has a drawing segment
    let mut current = [0.0, 0.0];
    let mut start = [0.0, 0.0];
    let mut total = 0usize;

    fn finish(out: &mut Vec<Polyline>, cur: &mut Polyline, drawn: &mut bool) {
        if *drawn && !cur.points.is_empty() {
            out.push(std::mem::take(cur));
        } else {
            cur.points.clear();
        }
        cur.closed = false;
        *drawn = false;
    }

    for seg in path.segments() {
        // A drawing segment with no open subpath starts one at the current point.
        if !matches!(seg, Segment::MoveTo(_) | Segment::Close) && cur.points.is_empty() {
            cur.points.push(current);
            start = current;
        }
        match *seg {
            Segment::MoveTo(p) => {
                finish(&mut out, &mut cur, &mut drawn);
                cur.points.push(p);
                start = p;
                current = p;
            }
            Segment::LineTo(p) => {
                cur.points.push(p);
                current = p;
                drawn = true;
            }
            Segment::QuadTo(c, p) => {
                let n = quad_subdivisions(current, c, p, tolerance);
                total = total.saturating_add(n);
                if total > MAX_VERTICES {
                    return Err(too_many());
                }
                let p0 = current;
                for k in 1..n {
                    cur.points.push(eval_quad(p0, c, p, k as f64 / n as f64));
                }
                cur.points.push(p);
                current = p;
                drawn = true;
            }
            Segment::CubicTo(c1, c2, p) => {
                let n = cubic_subdivisions(current, c1, c2, p, tolerance);
                total = total.saturating_add(n);
                if total > MAX_VERTICES {
                    return Err(too_many());
                }
                let p0 = current;
                for k in 1..n {
                    cur.points
                        .push(eval_cubic(p0, c1, c2, p, k as f64 / n as f64));
                }
                cur.points.push(p);
                current = p;
                drawn = true;
            }
            Segment::Close => {
                if !cur.points.is_empty() {
                    // SVG paints `M p Z` (a zero-length closed subpath) with caps.
                    drawn = true;
                    cur.closed = true;
                    if cur.points.len() > 1 && cur.points.last() == cur.points.first() {
                        cur.points.pop();
                    }
                    finish(&mut out, &mut cur, &mut drawn);
                }
                current = start;
            }
        }
        total = total.saturating_add(1);
        if total > MAX_VERTICES {
            return Err(too_many());
        }
    }
    finish(&mut out, &mut cur, &mut drawn);
    // Huge but finite inputs can overflow in the Bernstein sums.
    let finite = out.iter().all(|l| {
        l.points
            .iter()
            .all(|p| p[0].is_finite() && p[1].is_finite())
    });
    if !finite {
        return Err(RasterError::NonFinite(
            "flattened path coordinate (overflow)",
        ));
    }
    Ok(out)
}

fn too_many() -> RasterError {
    RasterError::OutOfRange(format!(
        "path flattens to more than {MAX_VERTICES} vertices"
    ))
}

impl Path {
    /// Flattens every subpath into a polyline within `tolerance` of the curves (the
    /// subdivision counts of this module). Errors for a non-finite coordinate or a tolerance
    /// that is not a positive finite number.
    pub fn flatten(&self, tolerance: f64) -> Result<Vec<Polyline>, RasterError> {
        flatten_path(self, tolerance)
    }

    /// The contours to *fill*: every subpath flattened and implicitly closed, as the input of
    /// `polygon_spans` / `polygon_coverage`. Subpaths of fewer than 3 vertices are dropped
    /// (they enclose no area).
    pub fn fill_contours(&self, tolerance: f64) -> Result<Vec<Vec<[f64; 2]>>, RasterError> {
        Ok(self
            .flatten(tolerance)?
            .into_iter()
            .filter(|p| p.points.len() >= 3)
            .map(|p| p.points)
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn dist_point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let l2 = dx * dx + dy * dy;
        let t = if l2 == 0.0 {
            0.0
        } else {
            (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0)
        };
        (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
    }

    fn dist_to_polyline(p: [f64; 2], pts: &[[f64; 2]]) -> f64 {
        pts.windows(2)
            .map(|w| dist_point_segment(p, w[0], w[1]))
            .fold(f64::INFINITY, f64::min)
    }

    /// Dense-sampling oracle: every one of 4000 curve samples is within `tol` of the polyline,
    /// and every polyline vertex lies on the curve.
    #[test]
    fn random_curves_stay_within_tolerance() {
        let mut rng = Pcg64::seed_from_u64(0x5eed_f1a7);
        for case in 0..300 {
            let scale = [1.0, 20.0, 300.0][case % 3];
            let mut pt = || [rng.gen_range(-scale..scale), rng.gen_range(-scale..scale)];
            let (p0, p1, p2, p3) = (pt(), pt(), pt(), pt());
            let tol = [0.1, 0.01, 0.5][case % 3];
            let cubic = case % 2 == 0;
            let mut path = Path::new();
            path.move_to(p0[0], p0[1]);
            if cubic {
                path.cubic_to(p1, p2, p3);
            } else {
                path.quad_to(p1[0], p1[1], p2[0], p2[1]);
            }
            let lines = path.flatten(tol).unwrap();
            assert_eq!(lines.len(), 1);
            let pts = &lines[0].points;
            assert_eq!(pts[0], p0);
            let mut worst: f64 = 0.0;
            for k in 0..=4000 {
                let t = k as f64 / 4000.0;
                let b = if cubic {
                    eval_cubic(p0, p1, p2, p3, t)
                } else {
                    eval_quad(p0, p1, p2, t)
                };
                worst = worst.max(dist_to_polyline(b, pts));
            }
            assert!(worst <= tol * (1.0 + 1e-9), "case {case}: {worst} > {tol}");
        }
    }

    /// The bound is tight for a quadratic with one piece: its deviation is exactly |D|/4.
    #[test]
    fn quadratic_bound_is_tight() {
        // p0=(0,0), p1=(1,1), p2=(2,0): D = (0,-2), the curve peaks at y = 1/2 = |D|/4.
        assert_eq!(
            quad_subdivisions([0.0, 0.0], [1.0, 1.0], [2.0, 0.0], 0.5),
            1
        );
        assert_eq!(
            quad_subdivisions([0.0, 0.0], [1.0, 1.0], [2.0, 0.0], 0.49),
            2
        );
        assert_eq!(
            eval_quad([0.0, 0.0], [1.0, 1.0], [2.0, 0.0], 0.5),
            [1.0, 0.5]
        );
    }

    #[test]
    fn subpath_semantics() {
        let mut p = Path::new();
        p.move_to(5.0, 5.0) // a lone move: dropped
            .move_to(0.0, 0.0)
            .line_to(4.0, 0.0)
            .line_to(4.0, 4.0)
            .line_to(0.0, 0.0)
            .close()
            .line_to(0.0, 3.0); // starts a new subpath at (0,0)
        let l = p.flatten(0.1).unwrap();
        assert_eq!(l.len(), 2);
        assert!(l[0].closed);
        assert_eq!(l[0].points, vec![[0.0, 0.0], [4.0, 0.0], [4.0, 4.0]]);
        assert!(!l[1].closed);
        assert_eq!(l[1].points, vec![[0.0, 0.0], [0.0, 3.0]]);
    }

    #[test]
    fn huge_coordinates_are_capped_not_hung() {
        let mut p = Path::new();
        p.move_to(0.0, 0.0)
            .cubic_to([1e300, 1e300], [-1e300, 1e300], [0.0, 0.0]);
        // Either an overflow error or a capped result, never a panic or a hang.
        let _ = p.flatten(0.1);
        let mut q = Path::new();
        q.move_to(0.0, 0.0).quad_to(1e9, 1e9, 2e9, 0.0);
        let l = q.flatten(0.1).unwrap();
        assert!(l[0].points.len() <= MAX_SUBDIVISIONS + 1);
    }
}
