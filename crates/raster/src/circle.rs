//! The midpoint circle (Bresenham 1977; the lecture's version of Shirley et al. §8.1's
//! implicit-curve drawing), its clipped form at O(visible) cost, and filled disk spans. The
//! pixel rule is stated on [`circle_points`].
//!
//! # The incremental algorithm
//! Starting at `(0, r)`, the decision variable is `D = 4·F(x + 1, y − ½)` (scaled by 4 to stay
//! integral): `D₀ = 5 − 4r`. When `D <= 0` the midpoint is inside and y stays (step E,
//! `D += ΔE`); otherwise y decreases (step SE, `D += ΔSE`). The increments themselves are
//! updated incrementally (second-order differences): `ΔE = 8x + 12` grows by 8 per step,
//! `ΔSE = 8(x − y) + 20` grows by 8 on E and by 16 on SE. All in `i64`: radii up to
//! `u32::MAX` cannot overflow.
//!
//! # Clipping at a cost independent of the radius
//! [`circle_points_clipped`] treats the eight octant arcs separately. On one arc the fast
//! coordinate offset `a` runs over an interval and the slow one is `b = y(a)`, which never
//! increases. The clip bounds `a` directly, and bounds `b` to `[B₀, B₁]`, which by the
//! inverse closed form `y(a) >= B ⟺ a <= isqrt(⌊(4r² − (2B − 1)²)/4⌋)` is again an interval of
//! `a`. For the first visible `a`, `b` comes from the exact integer square root and `D`, `ΔE`,
//! `ΔSE` are evaluated there directly (`i128` products); the incremental loop then walks the
//! visible pixels only. A radius of 10⁹ seen through a 500×500 window costs a few square roots
//! plus the visible arc.
//!
//! # Disks
//! [`disk_spans`] yields one [`Span`] per row, from the leftmost to the rightmost outline
//! pixel of that row. With `A` the last octant column (`A <= y(A)`), the half-width on row
//! offset `t` is `y(t)` when `t <= A` (the row holds a side-octant pixel), and otherwise the
//! last top-octant column whose row is `t`, `min(A, isqrt(⌊(4r² − (2t − 1)²)/4⌋))`.

use crate::{Point, Rect, Span};

/// `⌊√n⌋`, exact for every `u128` (a float estimate corrected by integer comparisons).
pub fn isqrt_u128(n: u128) -> u128 {
    if n < 2 {
        return n;
    }
    let mut s = (n as f64).sqrt() as u128;
    // The estimate is within a few units of the truth for n < 2^128; fix it exactly.
    let square_above = |s: u128| match s.checked_mul(s) {
        Some(sq) => sq > n,
        None => true,
    };
    while square_above(s) {
        s -= 1;
    }
    while !square_above(s + 1) {
        s += 1;
    }
    s
}

/// `y(x) = ⌊(1 + isqrt(4r² − 4x²))/2⌋` for `0 <= x <= r`: the pixel row of column `x`.
fn arc_y(r: i64, x: i64) -> i64 {
    let n = 4 * (r as i128 * r as i128 - x as i128 * x as i128);
    // ⌊(1 + s)/2⌋ = ⌈s/2⌉.
    isqrt_u128(n as u128).div_ceil(2) as i64
}

/// The largest `a` in `0..=r` with `y(a) >= b_min`, or −1 when there is none.
fn last_a_with_y_at_least(r: i64, b_min: i64) -> i64 {
    if b_min <= 0 {
        return r;
    }
    if b_min > r {
        return -1;
    }
    let two_b = 2 * b_min as i128 - 1;
    let n = 4 * (r as i128) * (r as i128) - two_b * two_b;
    if n < 0 {
        return -1;
    }
    (isqrt_u128((n / 4) as u128) as i64).min(r)
}

/// The last column `A` of the top octant: the largest `a` with `a <= y(a)`.
pub(crate) fn octant_end(r: u32) -> i64 {
    let r = r as i64;
    let mut a = (r as f64 * std::f64::consts::FRAC_1_SQRT_2) as i64;
    a = a.clamp(0, r);
    while a < r && a < arc_y(r, a + 1) {
        a += 1;
    }
    while a > 0 && a > arc_y(r, a) {
        a -= 1;
    }
    a
}

/// The eight images of octant point `(a, b)`, going round the circle.
#[inline]
fn image(phase: u32, a: i64, b: i64) -> (i64, i64) {
    match phase {
        0 => (a, b),
        1 => (b, a),
        2 => (b, -a),
        3 => (a, -b),
        4 => (-a, -b),
        5 => (-b, -a),
        6 => (-b, a),
        _ => (-a, b),
    }
}

/// Which of the eight images of `(a, b)` are distinct (one per coinciding pair).
#[inline]
fn phase_mask(a: i64, b: i64) -> u8 {
    match (a == 0, a == b) {
        (true, true) => 0b0000_0001,
        (true, false) => 0b0010_1011,
        (false, true) => 0b0101_0101,
        (false, false) => 0b1111_1111,
    }
}

/// The pixels of the midpoint circle (see [`circle_points`]), each exactly once.
/// Pixels whose coordinates do not fit `i32` are skipped.
#[derive(Debug, Clone)]
pub struct CirclePoints {
    cx: i64,
    cy: i64,
    a: i64,
    b: i64,
    d: i64,
    de: i64,
    dse: i64,
    mask: u8,
    done: bool,
}

impl Iterator for CirclePoints {
    type Item = Point;

    #[inline]
    fn next(&mut self) -> Option<Point> {
        loop {
            if self.mask == 0 {
                if self.done {
                    return None;
                }
                // One midpoint step in the top octant.
                if self.d <= 0 {
                    self.d += self.de;
                    self.dse += 8;
                } else {
                    self.d += self.dse;
                    self.dse += 16;
                    self.b -= 1;
                }
                self.de += 8;
                self.a += 1;
                if self.a > self.b {
                    self.done = true;
                    return None;
                }
                self.mask = phase_mask(self.a, self.b);
            }
            let phase = self.mask.trailing_zeros();
            self.mask &= self.mask - 1;
            let (dx, dy) = image(phase, self.a, self.b);
            if let (Ok(x), Ok(y)) = (i32::try_from(self.cx + dx), i32::try_from(self.cy + dy)) {
                return Some(Point::new(x, y));
            }
        }
    }
}

/// The midpoint circle of `radius` around `center`: every pixel exactly once, in octant
/// steps (8 images per step). Pixels outside the `i32` plane are skipped.
///
/// # Pixel rule
/// For radius `r`, take the top octant `0 <= x <= y` (offsets from the centre; y points down,
/// so this octant is drawn below the centre; the other seven are its mirror images). In
/// column `x` the pixel row is decided at the midpoint `(x, y − ½)` of the implicit function
/// `F(x, y) = x² + y² − r²`: the largest `y` with `F(x, y − ½) <= 0`. In closed form
///
/// ```text
/// y(x) = ⌊(1 + isqrt(4r² − 4x²)) / 2⌋,   for x = 0, 1, … while x <= y(x),
/// ```
///
/// and the circle is the union of the eight images `(±x, ±y)`, `(±y, ±x)`. **Every pixel is
/// yielded exactly once**: where two octants meet (`x = 0`, or `x = y`) the shared image is
/// emitted by one of them only, and `r = 0` is the single pixel at the centre.
///
/// ```
/// use scanray_raster::{circle_points, Point};
/// let mut pts: Vec<Point> = circle_points((0, 0), 1).collect();
/// pts.sort();
/// assert_eq!(pts, [(-1, 0), (0, -1), (0, 1), (1, 0)].map(Point::from));
/// assert_eq!(circle_points((5, 5), 0).count(), 1);
/// ```
pub fn circle_points(center: impl Into<Point>, radius: u32) -> CirclePoints {
    let c = center.into();
    let r = radius as i64;
    CirclePoints {
        cx: c.x as i64,
        cy: c.y as i64,
        a: 0,
        b: r,
        d: 5 - 4 * r,
        de: 12,
        dse: 20 - 8 * r,
        mask: phase_mask(0, r),
        done: false,
    }
}

/// One octant arc of a clipped circle: the image of `(a, b = y(a))` is
/// `(cx + sa·a, cy + sb·b)`, or `(cx + sb·b, cy + sa·a)` when `swapped`.
#[derive(Debug, Clone, Copy)]
struct Arc {
    swapped: bool,
    sa: i64,
    sb: i64,
}

const ARCS: [Arc; 8] = [
    Arc {
        swapped: false,
        sa: 1,
        sb: 1,
    },
    Arc {
        swapped: false,
        sa: -1,
        sb: 1,
    },
    Arc {
        swapped: false,
        sa: 1,
        sb: -1,
    },
    Arc {
        swapped: false,
        sa: -1,
        sb: -1,
    },
    Arc {
        swapped: true,
        sa: 1,
        sb: 1,
    },
    Arc {
        swapped: true,
        sa: -1,
        sb: 1,
    },
    Arc {
        swapped: true,
        sa: 1,
        sb: -1,
    },
    Arc {
        swapped: true,
        sa: -1,
        sb: -1,
    },
];

/// The pixels of [`circle_points`] inside a clip rect, at a cost independent of the radius
/// (see [`circle_points_clipped`]). Order: arc by arc.
#[derive(Debug, Clone)]
pub struct CirclePointsClipped {
    cx: i64,
    cy: i64,
    r: i64,
    /// Inclusive clip bounds.
    xlo: i64,
    xhi: i64,
    ylo: i64,
    yhi: i64,
    next_arc: usize,
    arc: Arc,
    a: i64,
    b: i64,
    d: i64,
    de: i64,
    dse: i64,
    /// Last visible `a` on the current arc.
    last: i64,
    /// `a <= b − strict` keeps the walk inside the octant (`strict = 1` on swapped arcs,
    /// whose `a = b` pixel belongs to the unswapped arc).
    strict: i64,
}

/// Interval of the offset `t >= 0` with `c + s·t` in `[lo, hi]`.
#[inline]
fn offset_range(c: i64, s: i64, lo: i64, hi: i64) -> (i64, i64) {
    if s > 0 {
        (lo - c, hi - c)
    } else {
        (c - hi, c - lo)
    }
}

impl CirclePointsClipped {
    /// Sets up arc `arc` at its first visible pixel; leaves `a > last` when none is visible.
    fn start_arc(&mut self, arc: Arc) {
        self.arc = arc;
        self.strict = arc.swapped as i64;
        let r = self.r;
        // The axes that `a` and `b` run along.
        let (ca, alo, ahi, cb, blo, bhi) = if arc.swapped {
            (self.cy, self.ylo, self.yhi, self.cx, self.xlo, self.xhi)
        } else {
            (self.cx, self.xlo, self.xhi, self.cy, self.ylo, self.yhi)
        };
        let (a_lo, a_hi) = offset_range(ca, arc.sa, alo, ahi);
        let (b_lo, b_hi) = offset_range(cb, arc.sb, blo, bhi);
        // a = 0 on a negative-a arc duplicates the positive one.
        let a_min = if arc.sa < 0 { 1 } else { 0 };
        let first = a_lo
            .max(a_min)
            .max(last_a_with_y_at_least(r, b_hi.saturating_add(1)) + 1);
        let last = a_hi.min(r).min(last_a_with_y_at_least(r, b_lo));
        self.last = last;
        if first > last {
            self.a = 1;
            self.last = 0;
            return;
        }
        let a = first;
        let b = arc_y(r, a);
        let (ai, bi, ri) = (a as i128, b as i128, r as i128);
        let d = 4 * (ai + 1) * (ai + 1) + (2 * bi - 1) * (2 * bi - 1) - 4 * ri * ri;
        self.a = a;
        self.b = b;
        self.d = d as i64;
        self.de = 8 * a + 12;
        self.dse = 8 * (a - b) + 20;
    }
}

impl CirclePointsClipped {
    /// Runs the rest of the current arc through `f` in a tight loop.
    #[inline]
    fn drain_arc<Acc, F: FnMut(Acc, Point) -> Acc>(&mut self, mut acc: Acc, f: &mut F) -> Acc {
        let arc = self.arc;
        let (mut a, mut b, mut d, mut de, mut dse) = (self.a, self.b, self.d, self.de, self.dse);
        // Image of (a, b) = origin + a·ua + b·ub, with unit vectors per arc.
        let (ua, ub) = if arc.swapped {
            ((0, arc.sa), (arc.sb, 0))
        } else {
            ((arc.sa, 0), (0, arc.sb))
        };
        let end = self.last;
        while a <= end && a <= b - self.strict {
            let x = self.cx + ua.0 * a + ub.0 * b;
            let y = self.cy + ua.1 * a + ub.1 * b;
            acc = f(acc, Point::new(x as i32, y as i32));
            if d <= 0 {
                d += de;
                dse += 8;
            } else {
                d += dse;
                dse += 16;
                b -= 1;
            }
            de += 8;
            a += 1;
        }
        (self.a, self.b, self.d, self.de, self.dse) = (a, b, d, de, dse);
        acc
    }
}

impl Iterator for CirclePointsClipped {
    type Item = Point;

    /// Internal iteration: each arc in a tight loop (what `Canvas::draw_circle` runs).
    #[inline]
    fn fold<Acc, F: FnMut(Acc, Point) -> Acc>(mut self, init: Acc, mut f: F) -> Acc {
        let mut acc = self.drain_arc(init, &mut f);
        while self.next_arc < ARCS.len() {
            let arc = ARCS[self.next_arc];
            self.next_arc += 1;
            self.start_arc(arc);
            acc = self.drain_arc(acc, &mut f);
        }
        acc
    }

    #[inline]
    fn next(&mut self) -> Option<Point> {
        loop {
            if self.a <= self.last && self.a <= self.b - self.strict {
                let (a, b) = (self.a, self.b);
                let arc = self.arc;
                let (x, y) = if arc.swapped {
                    (self.cx + arc.sb * b, self.cy + arc.sa * a)
                } else {
                    (self.cx + arc.sa * a, self.cy + arc.sb * b)
                };
                if self.d <= 0 {
                    self.d += self.de;
                    self.dse += 8;
                } else {
                    self.d += self.dse;
                    self.dse += 16;
                    self.b -= 1;
                }
                self.de += 8;
                self.a += 1;
                // Inside the clip by construction, so inside i32.
                return Some(Point::new(x as i32, y as i32));
            }
            if self.next_arc >= ARCS.len() {
                return None;
            }
            let arc = ARCS[self.next_arc];
            self.next_arc += 1;
            self.start_arc(arc);
        }
    }
}

/// Exactly the pixels of [`circle_points`] that lie inside `clip`, each once, at a cost
/// that does not grow with the radius.
///
/// ```
/// use scanray_raster::{circle_points_clipped, Rect};
/// // A radius of 10⁹ through a 500×500 window: only the visible arc is walked.
/// let clip = Rect::new(0, 0, 500, 500);
/// let n = circle_points_clipped((250, 1_000_000_250), 1_000_000_000, clip).count();
/// assert!(n >= 500 && n < 520);
/// ```
pub fn circle_points_clipped(
    center: impl Into<Point>,
    radius: u32,
    clip: Rect,
) -> CirclePointsClipped {
    let c = center.into();
    let mut it = CirclePointsClipped {
        cx: c.x as i64,
        cy: c.y as i64,
        r: radius as i64,
        xlo: clip.x0 as i64,
        xhi: clip.x1 as i64 - 1,
        ylo: clip.y0 as i64,
        yhi: clip.y1 as i64 - 1,
        next_arc: ARCS.len(),
        arc: ARCS[0],
        a: 1,
        b: 0,
        d: 0,
        de: 0,
        dse: 0,
        last: 0,
        strict: 0,
    };
    if clip.is_empty() {
        return it;
    }
    if radius == 0 {
        // One pixel: only the first arc, whose a = 0, b = 0 image is the centre.
        it.next_arc = ARCS.len();
        it.start_arc(ARCS[0]);
    } else {
        it.next_arc = 0;
    }
    it
}

/// Filled-disk spans, one per row, each from the leftmost to the rightmost outline pixel of
/// [`circle_points`] in that row, clipped; rows top to bottom.
#[derive(Debug, Clone)]
pub struct DiskSpans {
    cx: i64,
    cy: i64,
    r: i64,
    octant_end: i64,
    y: i64,
    y_end: i64,
    xlo: i64,
    xhi: i64,
}

impl DiskSpans {
    /// Half-width of the disk on row offset `t` (`0 <= t <= r`).
    fn half_width(&self, t: i64) -> i64 {
        if t <= self.octant_end {
            arc_y(self.r, t)
        } else {
            last_a_with_y_at_least(self.r, t).min(self.octant_end)
        }
    }
}

impl Iterator for DiskSpans {
    type Item = Span;

    fn next(&mut self) -> Option<Span> {
        while self.y <= self.y_end {
            let y = self.y;
            self.y += 1;
            let w = self.half_width((y - self.cy).abs());
            let x0 = (self.cx - w).max(self.xlo);
            let x1 = (self.cx + w).min(self.xhi) + 1;
            // The row range was cut to rows that reach the clip (see `disk_spans_clipped`).
            debug_assert!(x0 < x1, "row {y} visited without a visible span");
            if x0 < x1 {
                // Clipped to a rect of i32 bounds, so every value fits.
                return Some(Span {
                    y: y as i32,
                    x0: x0 as i32,
                    x1: x1 as i32,
                });
            }
        }
        None
    }
}

/// Filled disk of `radius` around `center` as half-open spans, consistent with the outline
/// of [`circle_points`] (each row runs from its leftmost to its rightmost outline pixel).
/// Spans are limited to the representable rect `[i32::MIN, i32::MAX)²`.
///
/// ```
/// use scanray_raster::{disk_spans, Span};
/// let s: Vec<Span> = disk_spans((0, 0), 1).collect();
/// assert_eq!(s, [Span { y: -1, x0: 0, x1: 1 }, Span { y: 0, x0: -1, x1: 2 }, Span { y: 1, x0: 0, x1: 1 }]);
/// ```
pub fn disk_spans(center: impl Into<Point>, radius: u32) -> DiskSpans {
    disk_spans_clipped(
        center,
        radius,
        Rect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX),
    )
}

/// [`disk_spans`] clipped to `clip`; cost proportional to the visible rows.
pub fn disk_spans_clipped(center: impl Into<Point>, radius: u32, clip: Rect) -> DiskSpans {
    let c = center.into();
    let (cx, cy, r) = (c.x as i64, c.y as i64, radius as i64);
    let mut it = DiskSpans {
        cx,
        cy,
        r,
        octant_end: octant_end(radius),
        y: 0,
        y_end: -1,
        xlo: clip.x0 as i64,
        xhi: clip.x1 as i64 - 1,
    };
    if clip.is_empty() {
        return it;
    }
    // Only rows whose span reaches the clip's columns: a row at offset t reaches them iff its
    // half-width w(t) >= need. w never increases with t, and by the circle's x↔y symmetry the
    // last such row offset is w(need) itself, so no invisible row is ever visited.
    let need = (cx - it.xhi).max(it.xlo - cx);
    let t_max = if need <= 0 {
        r
    } else if need > r {
        return it;
    } else {
        it.half_width(need)
    };
    it.y = (cy - t_max).max(clip.y0 as i64);
    it.y_end = (cy + t_max).min(clip.y1 as i64 - 1);
    it
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isqrt_is_exact_near_squares() {
        for s in [
            0u128,
            1,
            2,
            3,
            1000,
            1 << 31,
            (1 << 32) - 1,
            1 << 40,
            (1 << 63) + 12345,
        ] {
            let sq = s * s;
            assert_eq!(isqrt_u128(sq), s);
            if s > 0 {
                assert_eq!(isqrt_u128(sq - 1), s - 1);
            }
            assert_eq!(isqrt_u128(sq + 2 * s), s);
        }
        assert_eq!(isqrt_u128(u128::MAX), u64::MAX as u128);
    }

    #[test]
    fn octant_end_is_last_column_on_or_above_the_diagonal() {
        for r in 0..3000u32 {
            let a = octant_end(r);
            assert!(a <= arc_y(r as i64, a));
            assert!(a == r as i64 || a + 1 > arc_y(r as i64, a + 1));
        }
    }
}
