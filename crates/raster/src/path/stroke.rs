//! Strokes: a path of width w becomes outline polygons that are filled with the **non-zero**
//! rule.
//!
//! # Method: a winding-consistent outline (the union of pieces, as a chain)
//! The stroke of a polyline is the union of
//! - one rectangle ("quad") per segment, `[a+n, b+n, b−n, a−n]`, where `n` is the left
//!   normal scaled to w/2;
//! - one *join wedge* per interior vertex on its outer side (miter point, bevel edge or round
//!   arc between `b+n₀` and `b+n₁`, closed through `b`);
//! - one *cap* at each end of an open polyline (butt: nothing; square: a w/2 × w rectangle;
//!   round: a half disc).
//!
//! Every piece is built with the same orientation, so each has winding +1 inside and 0
//! outside, and the non-zero rule fills exactly their union, overlaps included. Rather than
//! emitting the pieces separately we emit their **boundary chain** with the shared edges
//! cancelled: we split each quad's end edge `b+n → b−n` at the centre point `b`, then the
//! quads of consecutive segments meet through the "pivot" `b`, and where a join wedge is
//! added its sides `b+n₁ → b → b+n₀` cancel the pivot on the outer side. What is left is the
//! classic offset outline: the left side forward, the end cap, the right side backward, the
//! start cap, where on the *inner* side of every turn the outline goes through the vertex
//! (`b+n₀ → b → b+n₁`). Winding numbers add over chains, so the outline's winding number is
//! the sum of the pieces' winding numbers: ≥ 1 exactly on the union. No boolean polygon
//! union is needed, and no case analysis for short segments, 180° turns or overlaps: every
//! case is the same sum. (Skia's and tiny-skia's `Stroker` build the same outline; the
//! chain argument is our justification for the inner pivot.)
//!
//! A closed subpath gives two loops, the left offset forward and the right offset backward
//! (again the chain of its quads and wedges); their windings are +1 on the stroke and cancel
//! inside the shape.
//!
//! # Details (SVG semantics)
//! - Miter joins fall back to bevel when the miter ratio `1/sin(θ/2)` (θ the angle between
//!   the segments) exceeds the limit; a 180° turn always bevels under a miter join. A round
//!   join at a 180° turn is a half disc.
//! - A zero-length subpath (`M p Z`, or all points coincident) paints a disc under round caps,
//!   an axis-aligned square under square caps, nothing under butt caps.
//! - Coincident consecutive points (closer than [`COINCIDENT`]) are merged first, so every
//!   segment has a well-defined direction.
//! - Round joins and caps are flattened into chords whose sagitta `r(1 − cos(Δ/2))` is at most
//!   the tolerance; the chords lie inside the true disc, so the polygon is inside the exact
//!   stroke and within `tolerance` of it.

use super::{dash::Dash, Path, Polyline};
use crate::RasterError;

/// Two consecutive points closer than this (in pixels) are merged.
pub const COINCIDENT: f64 = 1e-9;

/// The shape at the open ends of a stroke.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineCap {
    /// Ends flush with the endpoint.
    Butt,
    /// A half square of side w beyond the endpoint.
    Square,
    /// A half disc of diameter w beyond the endpoint.
    Round,
}

/// The shape where two segments meet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LineJoin {
    /// The offset lines extended to their intersection, unless the miter ratio exceeds the
    /// limit (SVG's `stroke-miterlimit`, ≥ 1; default 4), then a bevel.
    Miter(f64),
    /// The outer offset endpoints joined by a line.
    Bevel,
    /// An arc of radius w/2 about the vertex.
    Round,
}

/// A stroke style.
#[derive(Debug, Clone, PartialEq)]
pub struct Stroke {
    /// Full width (w). Zero strokes paint nothing.
    pub width: f64,
    /// End caps.
    pub cap: LineCap,
    /// Joins.
    pub join: LineJoin,
    /// Optional dash pattern, applied before stroking.
    pub dash: Option<Dash>,
}

impl Stroke {
    /// A stroke of the given width with SVG's defaults: butt caps, miter joins with limit 4,
    /// no dashes.
    pub fn new(width: f64) -> Self {
        Self {
            width,
            cap: LineCap::Butt,
            join: LineJoin::Miter(4.0),
            dash: None,
        }
    }

    /// The outline contours of `path` stroked with this style, to be filled NonZero.
    /// `tolerance` bounds both curve flattening and the round-join/cap chords.
    pub fn outline(&self, path: &Path, tolerance: f64) -> Result<Vec<Vec<[f64; 2]>>, RasterError> {
        let lines = path.flatten(tolerance)?;
        self.outline_polylines(&lines, tolerance)
    }

    /// The outline of already flattened polylines (dashing them first if a pattern is set).
    pub fn outline_polylines(
        &self,
        lines: &[Polyline],
        tolerance: f64,
    ) -> Result<Vec<Vec<[f64; 2]>>, RasterError> {
        if !self.width.is_finite() {
            return Err(RasterError::NonFinite("stroke width"));
        }
        if self.width < 0.0 {
            return Err(RasterError::OutOfRange(format!(
                "stroke width must not be negative, got {}",
                self.width
            )));
        }
        if !(tolerance.is_finite() && tolerance > 0.0) {
            return Err(RasterError::OutOfRange(format!(
                "stroke tolerance must be a positive finite number, got {tolerance}"
            )));
        }
        let join = match self.join {
            LineJoin::Miter(l) if !l.is_finite() => {
                return Err(RasterError::NonFinite("miter limit"));
            }
            LineJoin::Miter(l) => LineJoin::Miter(l.max(1.0)),
            j => j,
        };
        for l in lines {
            if !l
                .points
                .iter()
                .all(|p| p[0].is_finite() && p[1].is_finite())
            {
                return Err(RasterError::NonFinite("stroke polyline coordinate"));
            }
        }
        if self.width == 0.0 {
            return Ok(Vec::new());
        }
        let dashed;
        let lines = match &self.dash {
            Some(d) => {
                dashed = d.apply(lines)?;
                &dashed[..]
            }
            None => lines,
        };
        let mut b = Builder {
            h: self.width / 2.0,
            cap: self.cap,
            join,
            step: arc_step(self.width / 2.0, tolerance),
            out: Vec::new(),
        };
        let mut contours = Vec::new();
        for l in lines {
            let pts = dedup(&l.points, l.closed);
            if pts.len() == 1 {
                if let Some(c) = b.dot(pts[0]) {
                    contours.push(c);
                }
            } else if l.closed {
                // A miter or bevel join gives at most three points per vertex and side
                // (the offset point, then a pivot and the next offset, or a miter point and
                // the next offset); round joins give more and grow the buffer.
                b.out.reserve(3 * pts.len() + 4);
                b.loop_side(&pts);
                contours.push(b.take());
                let rev: Vec<_> = pts.iter().rev().copied().collect();
                b.loop_side(&rev);
                contours.push(b.take());
            } else {
                // Both sides and both caps (see above).
                b.out.reserve(6 * pts.len() + 8);
                b.side(&pts);
                let rev: Vec<_> = pts.iter().rev().copied().collect();
                b.side(&rev);
                contours.push(b.take());
            }
        }
        contours.retain(|c| c.len() >= 3);
        // Finite but huge input (|p| near f64::MAX) can overflow in the offsets.
        if !contours
            .iter()
            .flatten()
            .all(|p| p[0].is_finite() && p[1].is_finite())
        {
            return Err(RasterError::NonFinite("stroke outline (overflow)"));
        }
        Ok(contours)
    }
}

/// The largest angle of one chord on a circle of radius `h` whose sagitta is ≤ `tol`:
/// `2·acos(1 − tol/h)`, at most π/2.
fn arc_step(h: f64, tol: f64) -> f64 {
    let ratio = 1.0 - tol / h;
    let s = if ratio <= 0.0 {
        std::f64::consts::FRAC_PI_2
    } else {
        2.0 * ratio.acos()
    };
    // Guard tiny tol/h (acos(1 − ε) rounding to 0): at most 4096 chords per full turn.
    s.clamp(std::f64::consts::TAU / 4096.0, std::f64::consts::FRAC_PI_2)
}

fn dedup(points: &[[f64; 2]], closed: bool) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::with_capacity(points.len());
    for &p in points {
        match out.last() {
            Some(q) if (p[0] - q[0]).hypot(p[1] - q[1]) <= COINCIDENT => {}
            _ => out.push(p),
        }
    }
    if closed && out.len() > 1 {
        let (f, l) = (out[0], out[out.len() - 1]);
        if (f[0] - l[0]).hypot(f[1] - l[1]) <= COINCIDENT {
            out.pop();
        }
    }
    out
}

#[inline]
fn rot(v: [f64; 2], a: f64) -> [f64; 2] {
    let (s, c) = a.sin_cos();
    [v[0] * c - v[1] * s, v[0] * s + v[1] * c]
}

#[inline]
fn add(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] + b[0], a[1] + b[1]]
}

#[inline]
fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

#[inline]
fn scale(a: [f64; 2], s: f64) -> [f64; 2] {
    [a[0] * s, a[1] * s]
}

/// Unit direction from a to b (the points are at least [`COINCIDENT`] apart).
#[inline]
fn dir(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = sub(b, a);
    let l = d[0].hypot(d[1]);
    [d[0] / l, d[1] / l]
}

struct Builder {
    h: f64,
    cap: LineCap,
    join: LineJoin,
    step: f64,
    out: Vec<[f64; 2]>,
}

impl Builder {
    fn take(&mut self) -> Vec<[f64; 2]> {
        std::mem::take(&mut self.out)
    }

    #[inline]
    fn push(&mut self, p: [f64; 2]) {
        if self.out.last() != Some(&p) {
            self.out.push(p);
        }
    }

    /// The left normal of a unit direction, scaled to w/2.
    #[inline]
    fn normal(&self, d: [f64; 2]) -> [f64; 2] {
        [d[1] * self.h, -d[0] * self.h]
    }

    /// Pushes `c + rot(v, k·sweep/m)` for k = 1..m (the arc after its start point).
    fn arc(&mut self, c: [f64; 2], v: [f64; 2], sweep: f64) {
        let m = (sweep.abs() / self.step).ceil().max(1.0) as usize;
        for k in 1..m {
            self.push(add(c, rot(v, sweep * k as f64 / m as f64)));
        }
        self.push(add(c, rot(v, sweep)));
    }

    /// The join at `b` on the left side, from `b+n0` (already pushed) to `b+n1`.
    fn join(&mut self, b: [f64; 2], d0: [f64; 2], d1: [f64; 2]) {
        let cross = d0[0] * d1[1] - d0[1] * d1[0];
        let dot = d0[0] * d1[0] + d0[1] * d1[1];
        let (n0, n1) = (self.normal(d0), self.normal(d1));
        let outer = cross > 0.0 || (cross == 0.0 && dot < 0.0);
        if !outer {
            // Inner side (or straight on): the pivot through the vertex.
            self.push(b);
            self.push(add(b, n1));
            return;
        }
        match self.join {
            LineJoin::Bevel => {}
            LineJoin::Miter(limit) => {
                // ratio² = 1/cos²(φ/2) = 2/(1 + cos φ), φ the turn angle.
                if 1.0 + dot > 0.0 && 2.0 <= limit * limit * (1.0 + dot) {
                    self.push(add(b, scale(add(n0, n1), 1.0 / (1.0 + dot))));
                }
            }
            LineJoin::Round => {
                let sweep = if cross == 0.0 {
                    std::f64::consts::PI
                } else {
                    cross.atan2(dot)
                };
                self.arc(b, n0, sweep);
            }
        }
        self.push(add(b, n1));
    }

    /// The cap at `b`, the end of travel in direction `d`: from `b+n` (pushed) to `b−n`.
    fn cap(&mut self, b: [f64; 2], d: [f64; 2]) {
        let n = self.normal(d);
        match self.cap {
            LineCap::Butt => {}
            LineCap::Square => {
                let e = scale(d, self.h);
                self.push(add(add(b, n), e));
                self.push(add(sub(b, n), e));
            }
            LineCap::Round => self.arc(b, n, std::f64::consts::PI),
        }
        self.push(sub(b, n));
    }

    /// Left side of an open polyline (≥ 2 distinct points), then the cap at its end.
    fn side(&mut self, pts: &[[f64; 2]]) {
        let mut d = dir(pts[0], pts[1]);
        self.push(add(pts[0], self.normal(d)));
        for i in 0..pts.len() - 1 {
            let b = pts[i + 1];
            self.push(add(b, self.normal(d)));
            if i + 2 < pts.len() {
                let d1 = dir(b, pts[i + 2]);
                self.join(b, d, d1);
                d = d1;
            }
        }
        self.cap(pts[pts.len() - 1], d);
    }

    /// Left offset loop of a closed polyline (≥ 2 distinct points, closing edge implied).
    fn loop_side(&mut self, pts: &[[f64; 2]]) {
        let m = pts.len();
        let dirs: Vec<_> = (0..m).map(|i| dir(pts[i], pts[(i + 1) % m])).collect();
        for i in 0..m {
            let b = pts[(i + 1) % m];
            self.push(add(pts[i], self.normal(dirs[i])));
            self.push(add(b, self.normal(dirs[i])));
            self.join(b, dirs[i], dirs[(i + 1) % m]);
        }
        if self.out.len() > 1 && self.out.first() == self.out.last() {
            self.out.pop();
        }
    }

    /// A zero-length subpath at `p`.
    fn dot(&mut self, p: [f64; 2]) -> Option<Vec<[f64; 2]>> {
        let h = self.h;
        match self.cap {
            LineCap::Butt => None,
            LineCap::Square => Some(vec![
                [p[0] - h, p[1] - h],
                [p[0] + h, p[1] - h],
                [p[0] + h, p[1] + h],
                [p[0] - h, p[1] + h],
            ]),
            LineCap::Round => {
                self.push(add(p, [h, 0.0]));
                self.arc(p, [h, 0.0], std::f64::consts::TAU);
                self.out.pop(); // the arc ends on its start point
                Some(self.take())
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;
    use std::f64::consts::PI;

    /// Shoelace area (signed).
    fn area(c: &[[f64; 2]]) -> f64 {
        let mut s = 0.0;
        for i in 0..c.len() {
            let (a, b) = (c[i], c[(i + 1) % c.len()]);
            s += a[0] * b[1] - b[0] * a[1];
        }
        s / 2.0
    }

    /// Winding number of point p (crossing rule, half-open in y), an oracle independent of
    /// the scan converter.
    fn winding(contours: &[Vec<[f64; 2]>], p: [f64; 2]) -> i32 {
        let mut w = 0;
        for c in contours {
            for i in 0..c.len() {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                let side = (b[0] - a[0]) * (p[1] - a[1]) - (p[0] - a[0]) * (b[1] - a[1]);
                if a[1] <= p[1] && p[1] < b[1] && side > 0.0 {
                    w += 1;
                } else if b[1] <= p[1] && p[1] < a[1] && side < 0.0 {
                    w -= 1;
                }
            }
        }
        w
    }

    fn dist_seg(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
        let d = sub(b, a);
        let l2 = d[0] * d[0] + d[1] * d[1];
        let t = if l2 == 0.0 {
            0.0
        } else {
            (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
        };
        (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
    }

    fn line(pts: &[[f64; 2]], closed: bool) -> Polyline {
        Polyline {
            points: pts.to_vec(),
            closed,
        }
    }

    fn stroke(w: f64, cap: LineCap, join: LineJoin) -> Stroke {
        Stroke {
            width: w,
            cap,
            join,
            dash: None,
        }
    }

    #[test]
    fn straight_segment_areas_match_closed_forms() {
        let (w, len) = (3.0, 17.0);
        let seg = line(&[[1.0, 2.0], [1.0 + len * 0.6, 2.0 + len * 0.8]], false);
        let tol = 0.01;
        let a = |cap| {
            let c = stroke(w, cap, LineJoin::Miter(4.0))
                .outline_polylines(std::slice::from_ref(&seg), tol)
                .unwrap();
            assert_eq!(c.len(), 1);
            area(&c[0])
        };
        assert!((a(LineCap::Butt) - w * len).abs() < 1e-9);
        assert!((a(LineCap::Square) - (w * len + w * w)).abs() < 1e-9);
        // Round caps: the chords are inside the disc; each chord of angle Δ loses at most
        // sagitta × chord length, so the deficit is at most tol × (arc length πw/2 per cap).
        let round = a(LineCap::Round);
        let exact = w * len + PI * w * w / 4.0;
        assert!(
            round <= exact + 1e-9 && round >= exact - tol * PI * w,
            "{round} vs {exact}"
        );
    }

    /// A round-joined, round-capped polyline is the Minkowski sum of the polyline and a disc:
    /// a point is inside iff its distance to the polyline is ≤ w/2. Checked on a grid against
    /// a crossing-rule winding number, on random polylines with short segments, sharp and
    /// 180° turns and repeated points.
    #[test]
    fn round_stroke_is_the_minkowski_sum() {
        let mut rng = Pcg64::seed_from_u64(0x5712_0ce5);
        let tol = 0.05;
        for case in 0..60 {
            let w = rng.gen_range(0.5..8.0);
            let n = rng.gen_range(2..8);
            let mut pts: Vec<[f64; 2]> = (0..n)
                .map(|_| [rng.gen_range(0.0..30.0), rng.gen_range(0.0..30.0)])
                .collect();
            if case % 5 == 0 {
                let p = pts[0];
                pts.insert(1, p); // coincident points
            }
            if case % 7 == 0 {
                let (a, b) = (pts[0], pts[1]);
                pts.insert(2, a); // a 180° turn
                pts.insert(3, b);
            }
            let closed = case % 3 == 0;
            let pl = line(&pts, closed);
            let c = stroke(w, LineCap::Round, LineJoin::Round)
                .outline_polylines(&[pl], tol)
                .unwrap();
            let mut segs: Vec<_> = pts.windows(2).map(|s| (s[0], s[1])).collect();
            if closed {
                segs.push((pts[pts.len() - 1], pts[0]));
            }
            for gy in -10..=40 {
                for gx in -10..=40 {
                    let p = [gx as f64 + 0.37, gy as f64 + 0.61];
                    let d = segs
                        .iter()
                        .map(|&(a, b)| dist_seg(p, a, b))
                        .fold(f64::INFINITY, f64::min);
                    let inside = winding(&c, p) != 0;
                    if d < w / 2.0 - tol - 1e-9 {
                        assert!(
                            inside,
                            "case {case}: {p:?} at distance {d} < {} missed",
                            w / 2.0
                        );
                    } else if d > w / 2.0 + 1e-9 {
                        assert!(
                            !inside,
                            "case {case}: {p:?} at distance {d} > {} filled",
                            w / 2.0
                        );
                    }
                }
            }
        }
    }

    /// A closed square stroked with miter joins is the frame between two squares; its
    /// non-zero region, counted on a grid aligned with every boundary, has area exactly
    /// (L+w)² − (L−w)² = 4Lw (the overlapping quads are not counted twice).
    #[test]
    fn closed_square_miter_frame_area() {
        let (l, w) = (10.0, 2.0);
        let sq = line(&[[0.0, 0.0], [l, 0.0], [l, l], [0.0, l]], true);
        let c = stroke(w, LineCap::Butt, LineJoin::Miter(4.0))
            .outline_polylines(&[sq], 0.1)
            .unwrap();
        assert_eq!(c.len(), 2);
        let k = 8.0; // samples per unit, at cell centres
        let mut count = 0;
        for gy in (-3 * 8)..(13 * 8) {
            for gx in (-3 * 8)..(13 * 8) {
                let p = [(gx as f64 + 0.5) / k, (gy as f64 + 0.5) / k];
                if winding(&c, p) != 0 {
                    count += 1;
                }
            }
        }
        assert_eq!(count as f64 / (k * k), 4.0 * l * w);
    }

    #[test]
    fn miter_limit_switches_to_bevel() {
        // A right angle: miter ratio √2 ≈ 1.4142.
        let corner = line(&[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]], false);
        let probe = [10.9, -0.9];
        let with = |limit| {
            let c = stroke(2.0, LineCap::Butt, LineJoin::Miter(limit))
                .outline_polylines(std::slice::from_ref(&corner), 0.1)
                .unwrap();
            winding(&c, probe) != 0
        };
        assert!(with(1.42));
        assert!(!with(1.41));
        let bevel = stroke(2.0, LineCap::Butt, LineJoin::Bevel)
            .outline_polylines(std::slice::from_ref(&corner), 0.1)
            .unwrap();
        assert_eq!(winding(&bevel, probe), 0);
        assert!(winding(&bevel, [10.45, -0.45]) != 0); // inside the bevel triangle
    }

    #[test]
    fn degenerate_inputs_do_not_panic() {
        let s = stroke(2.0, LineCap::Round, LineJoin::Round);
        let dot = line(&[[5.0, 5.0], [5.0, 5.0]], false);
        let c = s
            .outline_polylines(std::slice::from_ref(&dot), 0.01)
            .unwrap();
        assert_eq!(c.len(), 1);
        assert!((area(&c[0]) - PI).abs() < 0.01 * 2.0 * PI);
        let sq = stroke(2.0, LineCap::Square, LineJoin::Round)
            .outline_polylines(std::slice::from_ref(&dot), 0.01)
            .unwrap();
        assert!((area(&sq[0]) - 4.0).abs() < 1e-12);
        let butt = stroke(2.0, LineCap::Butt, LineJoin::Round)
            .outline_polylines(&[dot], 0.01)
            .unwrap();
        assert!(butt.is_empty());
        // Closed two-point loop and a straight 180° reversal under every join.
        for join in [LineJoin::Miter(4.0), LineJoin::Bevel, LineJoin::Round] {
            for cap in [LineCap::Butt, LineCap::Square, LineCap::Round] {
                let st = stroke(1.0, cap, join);
                st.outline_polylines(&[line(&[[0.0, 0.0], [3.0, 0.0]], true)], 0.1)
                    .unwrap();
                st.outline_polylines(&[line(&[[0.0, 0.0], [3.0, 0.0], [1.0, 0.0]], false)], 0.1)
                    .unwrap();
            }
        }
        assert!(stroke(f64::NAN, LineCap::Butt, LineJoin::Bevel)
            .outline_polylines(&[], 0.1)
            .is_err());
        assert!(stroke(1.0, LineCap::Butt, LineJoin::Miter(f64::NAN))
            .outline_polylines(&[], 0.1)
            .is_err());
        assert!(stroke(0.0, LineCap::Round, LineJoin::Round)
            .outline_polylines(&[line(&[[0.0, 0.0], [3.0, 0.0]], false)], 0.1)
            .unwrap()
            .is_empty());
    }
}
