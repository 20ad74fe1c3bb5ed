//! Shape builders: elliptical arcs, ellipses, circles, rectangles and rounded rectangles, as
//! [`Path`]s of lines and cubic Béziers.
//!
//! # Arc approximation
//! An arc of angle θ on the unit circle is replaced by the cubic with control points at
//! distance `k = 4/3·tan(θ/4)` along the end tangents (the standard construction, e.g.
//! Riškus, "Approximation of a cubic Bézier curve by circular arcs and vice versa", 2006).
//! Its endpoints and end tangents are exact and its midpoint lies on the circle; the radial
//! error grows like θ⁶ (Goldapp, CAGD 8 (1991)): 2.7·10⁻⁴ for a quarter circle,
//! 4.2·10⁻⁶ for θ = π/4. We cut arcs into pieces of at most π/4 ([`MAX_ARC_PIECE`]), so the
//! error is below 5·10⁻⁶·r (0.005 px at r = 1000 px), well inside the flattening
//! tolerance. For ellipses the same parametric construction is applied to the circle and
//! then scaled by (rx, ry), an affine map, so the error is at most `5·10⁻⁶ · max(rx, ry)`.
//!
//! Angles are in radians and increase from +x towards +y (clockwise on screen, since y
//! points down).

use super::{Path, Segment};

/// The largest angle one cubic piece of an arc spans.
pub const MAX_ARC_PIECE: f64 = std::f64::consts::FRAC_PI_4;

impl Path {
    /// Appends an elliptical arc about `center` with radii `radii`, from angle `start` through
    /// `sweep` (negative sweeps go the other way). When the path has a current subpath, a line
    /// joins its current point to the arc start; otherwise the arc starts a new subpath.
    pub fn arc(&mut self, center: [f64; 2], radii: [f64; 2], start: f64, sweep: f64) -> &mut Self {
        let at = |a: f64| {
            [
                center[0] + radii[0] * a.cos(),
                center[1] + radii[1] * a.sin(),
            ]
        };
        let p0 = at(start);
        match self.segments().last() {
            None | Some(Segment::Close) => self.move_to(p0[0], p0[1]),
            _ => self.line_to(p0[0], p0[1]),
        };
        if !(sweep.is_finite() && start.is_finite()) || sweep == 0.0 {
            return self;
        }
        let n = (sweep.abs() / MAX_ARC_PIECE).ceil().clamp(1.0, 1024.0) as usize;
        let theta = sweep / n as f64;
        let k = 4.0 / 3.0 * (theta / 4.0).tan();
        let tangent = |a: f64| [-radii[0] * a.sin(), radii[1] * a.cos()];
        for i in 0..n {
            let a0 = start + theta * i as f64;
            let a1 = start + theta * (i + 1) as f64;
            let (q0, q3) = (at(a0), at(a1));
            let (t0, t1) = (tangent(a0), tangent(a1));
            let c1 = [q0[0] + k * t0[0], q0[1] + k * t0[1]];
            let c2 = [q3[0] - k * t1[0], q3[1] - k * t1[1]];
            self.cubic_to(c1, c2, q3);
        }
        self
    }

    /// A closed ellipse.
    pub fn ellipse(cx: f64, cy: f64, rx: f64, ry: f64) -> Path {
        let mut p = Path::new();
        p.arc([cx, cy], [rx, ry], 0.0, std::f64::consts::TAU)
            .close();
        p
    }

    /// A closed circle.
    pub fn circle(cx: f64, cy: f64, r: f64) -> Path {
        Path::ellipse(cx, cy, r, r)
    }

    /// A closed axis-aligned rectangle with corner (x, y) and size (w, h).
    pub fn rect(x: f64, y: f64, w: f64, h: f64) -> Path {
        let mut p = Path::new();
        p.move_to(x, y)
            .line_to(x + w, y)
            .line_to(x + w, y + h)
            .line_to(x, y + h)
            .close();
        p
    }

    /// A closed rounded rectangle. The corner radii are clamped to half the width and height
    /// (SVG's rule); a zero radius gives a plain rectangle.
    pub fn rounded_rect(x: f64, y: f64, w: f64, h: f64, rx: f64, ry: f64) -> Path {
        let rx = rx.max(0.0).min(w.abs() / 2.0);
        let ry = ry.max(0.0).min(h.abs() / 2.0);
        if rx == 0.0 || ry == 0.0 || rx.is_nan() || ry.is_nan() {
            return Path::rect(x, y, w, h);
        }
        use std::f64::consts::{FRAC_PI_2, PI};
        let mut p = Path::new();
        p.move_to(x + rx, y)
            .line_to(x + w - rx, y)
            .arc([x + w - rx, y + ry], [rx, ry], -FRAC_PI_2, FRAC_PI_2)
            .line_to(x + w, y + h - ry)
            .arc([x + w - rx, y + h - ry], [rx, ry], 0.0, FRAC_PI_2)
            .line_to(x + rx, y + h)
            .arc([x + rx, y + h - ry], [rx, ry], FRAC_PI_2, FRAC_PI_2)
            .line_to(x, y + ry)
            .arc([x + rx, y + ry], [rx, ry], PI, FRAC_PI_2)
            .close();
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::flatten::eval_cubic;

    /// The module's bound on the radial error of the cubic arc pieces, relative to the
    /// radius (the maximum for θ = π/4 is 4.2·10⁻⁶).
    const ARC_RELATIVE_ERROR: f64 = 5e-6;

    /// Dense sampling of every cubic piece of a circle: the radius never deviates by more
    /// than the documented relative error.
    #[test]
    fn circle_radial_error_is_bounded() {
        let r = 1000.0;
        let p = Path::circle(3.0, -2.0, r);
        let mut cur = [0.0; 2];
        let mut worst: f64 = 0.0;
        let mut pieces = 0;
        for s in p.segments() {
            match *s {
                Segment::MoveTo(q) => cur = q,
                Segment::CubicTo(c1, c2, q) => {
                    pieces += 1;
                    for k in 0..=1000 {
                        let b = eval_cubic(cur, c1, c2, q, k as f64 / 1000.0);
                        let d = ((b[0] - 3.0).hypot(b[1] + 2.0) - r).abs();
                        worst = worst.max(d);
                    }
                    cur = q;
                }
                Segment::Close => {}
                _ => panic!("unexpected segment"),
            }
        }
        assert_eq!(pieces, 8);
        assert!(worst <= ARC_RELATIVE_ERROR * r, "{worst}");
        assert!(
            worst >= 3e-6 * r,
            "the construction is not exact; {worst} is suspicious"
        );
    }

    #[test]
    fn rounded_rect_clamps_and_closes() {
        let p = Path::rounded_rect(0.0, 0.0, 10.0, 4.0, 100.0, 1.0);
        let l = p.flatten(0.01).unwrap();
        assert_eq!(l.len(), 1);
        assert!(l[0].closed);
        let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
        for q in &l[0].points {
            x0 = x0.min(q[0]);
            x1 = x1.max(q[0]);
            y0 = y0.min(q[1]);
            y1 = y1.max(q[1]);
        }
        assert!(x0.abs() < 1e-9 && (x1 - 10.0).abs() < 1e-9);
        assert!(y0.abs() < 1e-9 && (y1 - 4.0).abs() < 1e-9);
        // rx clamped to 5: the top edge is a single point at x = 5 (no straight run).
        let top: Vec<_> = l[0].points.iter().filter(|q| q[1].abs() < 1e-12).collect();
        assert!(top.iter().all(|q| (q[0] - 5.0).abs() < 1e-9), "{top:?}");
    }
}
