//! The midpoint line (Bresenham 1965; Shirley et al., *Fundamentals of Computer Graphics*
//! §3.5 / §8.1.1, "line drawing using implicit line equations"), exact to a written spec, for
//! every pair of `i32` endpoints, with O(1) clipping. The pixel rule and its invariants are
//! stated on [`line_points`].
//!
//! # The decision variable, and how it encodes the tie rule
//! Walk the major axis one step at a time, `i = 0..=A` with `A = |Δmajor|`, `B = |Δminor|`.
//! At step `i` the ideal minor offset is `t = i·B/A`, and we hold an integer `k` (the minor
//! offset of the current pixel). Moving from `k` to `k + 1` is right when the ideal line has
//! passed the midpoint `k + ½`: `t > k + ½`, i.e. in integers
//!
//! ```text
//! D(i, k) = 2·i·B − (2k + 1)·A > 0.
//! ```
//!
//! Each major step adds `2B` to `D`; each minor step subtracts `2A` (first-order differences:
//! no multiply or divide in the loop). Exactly at a tie (`D = 0`) the rule depends on the
//! direction we walk the minor axis: walking towards **+y**, staying at `k` keeps the smaller
//! y, so we step only when `D > 0`; walking towards **−y**, stepping to `k + 1` *is* the
//! smaller y, so we step when `D >= 0`. For integers `D > 0 ⟺ D − 1 >= 0`, so the loop always
//! tests `D >= 0` and the direction-dependent threshold lives in the start value: `D₀ = −A − 1`
//! when the minor axis goes in the positive direction, `D₀ = −A` when it goes negative. The tie
//! rule is thus direction-aware without reversing the walk, which is what makes the point
//! order `p0 → p1` and the set symmetry hold together.
//!
//! `A` and `B` are below 2³², so `|D| < 2³⁴` fits an `i64`; the set-up products (clipping)
//! use `i128`.
//!
//! # Clipping in O(1) (cost proportional to the visible points)
//! The minor offset at step `i` has a closed form (ties folded as above):
//! `k(i) = ⌈(2iB − A)/(2A)⌉` towards +, `⌊(2iB + A)/(2A)⌋` towards −. `k` never decreases, so
//! the steps whose pixel lies in the clip's minor range form one interval, whose ends come
//! from the inverse closed form (the first `i` with `k(i) >= K` is `⌊(2K−1)A/(2B)⌋ + 1`
//! towards +, `⌈(2K−1)A/(2B)⌉` towards −). Intersecting with the major range gives the first
//! and last visible step; `k` and `D` at the entry step are computed directly with `i128`
//! products, and the same incremental loop then runs over the visible steps only. An endpoint
//! at ±10⁹ costs the same as one on screen.

use crate::{Point, Rect};

/// An iterator over the pixels of a midpoint line (see [`line_points`]).
///
/// A small state machine: current point, the two unit steps, the decision variable and the
/// remaining count. No allocation.
#[derive(Debug, Clone)]
pub struct LinePoints {
    x: i32,
    y: i32,
    /// Unit step along the major axis.
    major: (i32, i32),
    /// Unit step along the minor axis.
    minor: (i32, i32),
    d: i64,
    /// `2·B`, added per major step.
    inc: i64,
    /// `2·A`, subtracted per minor step.
    dec: i64,
    remaining: u64,
}

impl LinePoints {
    fn empty() -> Self {
        Self {
            x: 0,
            y: 0,
            major: (0, 0),
            minor: (0, 0),
            d: 0,
            inc: 0,
            dec: 0,
            remaining: 0,
        }
    }

    /// Points still to come.
    pub fn remaining(&self) -> u64 {
        self.remaining
    }
}

impl Iterator for LinePoints {
    type Item = Point;

    #[inline]
    fn next(&mut self) -> Option<Point> {
        if self.remaining == 0 {
            return None;
        }
        self.remaining -= 1;
        let p = Point::new(self.x, self.y);
        // Step towards the next pixel. After the last point this step may leave the i32 range;
        // wrapping keeps that harmless (the value is never yielded).
        self.d += self.inc;
        self.x = self.x.wrapping_add(self.major.0);
        self.y = self.y.wrapping_add(self.major.1);
        if self.d >= 0 {
            self.d -= self.dec;
            self.x = self.x.wrapping_add(self.minor.0);
            self.y = self.y.wrapping_add(self.minor.1);
        }
        Some(p)
    }

    /// Internal iteration: the same loop with the state in registers (this is what
    /// `for_each` and `Canvas::draw_line` run).
    #[inline]
    fn fold<Acc, F: FnMut(Acc, Point) -> Acc>(self, init: Acc, mut f: F) -> Acc {
        let (mut x, mut y, mut d) = (self.x, self.y, self.d);
        let ((mx, my), (nx, ny)) = (self.major, self.minor);
        let mut acc = init;
        for _ in 0..self.remaining {
            acc = f(acc, Point::new(x, y));
            d += self.inc;
            x = x.wrapping_add(mx);
            y = y.wrapping_add(my);
            if d >= 0 {
                d -= self.dec;
                x = x.wrapping_add(nx);
                y = y.wrapping_add(ny);
            }
        }
        acc
    }

    #[inline]
    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = usize::try_from(self.remaining).unwrap_or(usize::MAX);
        (n, usize::try_from(self.remaining).ok())
    }
}

/// The line's geometry reduced to the first octant: major/minor axes, lengths and directions.
struct Setup {
    /// Start on the major axis, start on the minor axis.
    m0: i64,
    n0: i64,
    /// Signs of the major and minor directions (±1).
    sm: i64,
    sn: i64,
    /// |Δmajor| and |Δminor|; `b <= a`.
    a: i64,
    b: i64,
    x_major: bool,
}

impl Setup {
    fn new(p0: Point, p1: Point) -> Self {
        let dx = p1.x as i64 - p0.x as i64;
        let dy = p1.y as i64 - p0.y as i64;
        let x_major = dx.abs() >= dy.abs();
        let (m0, n0, dm, dn) = if x_major {
            (p0.x as i64, p0.y as i64, dx, dy)
        } else {
            (p0.y as i64, p0.x as i64, dy, dx)
        };
        Self {
            m0,
            n0,
            sm: if dm < 0 { -1 } else { 1 },
            sn: if dn < 0 { -1 } else { 1 },
            a: dm.abs(),
            b: dn.abs(),
            x_major,
        }
    }

    /// The tie bias folded into the decision variable: −1 when the minor axis walks in the
    /// positive direction (step only when `D > 0`), 0 when negative (step when `D >= 0`).
    fn bias(&self) -> i128 {
        if self.sn > 0 {
            -1
        } else {
            0
        }
    }

    /// Minor offset of the pixel at major step `i` (closed form, tie rule included).
    fn k_at(&self, i: i64) -> i64 {
        if self.a == 0 {
            return 0;
        }
        let (i, a, b) = (i as i128, self.a as i128, self.b as i128);
        let k = if self.sn > 0 {
            // ⌈(2iB − A) / 2A⌉
            ceil_div(2 * i * b - a, 2 * a)
        } else {
            // ⌊(2iB + A) / 2A⌋
            (2 * i * b + a).div_euclid(2 * a)
        };
        k as i64
    }

    /// The first major step whose minor offset is at least `kk` (may exceed `a`).
    fn first_step_with_k_at_least(&self, kk: i64) -> i64 {
        if kk <= 0 {
            return 0;
        }
        if self.b == 0 {
            return self.a + 1;
        }
        let (kk, a, b) = (kk as i128, self.a as i128, self.b as i128);
        let num = (2 * kk - 1) * a;
        let i = if self.sn > 0 {
            num.div_euclid(2 * b) + 1
        } else {
            ceil_div(num, 2 * b)
        };
        i.min(self.a as i128 + 1) as i64
    }

    /// The iterator over major steps `first..=last` (both within `0..=a`).
    fn iter(&self, first: i64, last: i64) -> LinePoints {
        if first > last {
            return LinePoints::empty();
        }
        let k = self.k_at(first);
        let (a, b) = (self.a as i128, self.b as i128);
        // D(i, k) = 2iB − (2k+1)A + bias, evaluated once at the entry step.
        let d = 2 * first as i128 * b - (2 * k as i128 + 1) * a + self.bias();
        let m = self.m0 + self.sm * first;
        let n = self.n0 + self.sn * k;
        let (x, y, major, minor) = if self.x_major {
            (m, n, (self.sm as i32, 0), (0, self.sn as i32))
        } else {
            (n, m, (0, self.sm as i32), (self.sn as i32, 0))
        };
        LinePoints {
            // In range: (x, y) is a pixel of the line, so it lies between the endpoints.
            x: x as i32,
            y: y as i32,
            major,
            minor,
            d: d as i64,
            inc: 2 * self.b,
            dec: 2 * self.a,
            remaining: (last - first + 1) as u64,
        }
    }
}

fn ceil_div(n: i128, d: i128) -> i128 {
    -((-n).div_euclid(d))
}

/// The pixels of the midpoint line from `p0` to `p1`, in order.
///
/// # Pixel rule
/// Let `dx = x1 − x0`, `dy = y1 − y0`. The line is **x-major** when `|dx| >= |dy|`. An x-major
/// line has exactly one pixel in every column `x` between the endpoints, at the row nearest the
/// ideal line `y(x) = y0 + (x − x0)·dy/dx`; when the ideal line passes exactly half-way between
/// two rows, the **smaller** y wins. A y-major line is the same with the axes swapped (one pixel
/// per row, ties to the smaller x). Equal endpoints give one point. Points come in order from
/// `p0` to `p1`.
///
/// Invariants (all tested): `Line(P,Q)` and `Line(Q,P)` are the same set; a line has
/// `max(|dx|,|dy|) + 1` points, includes both endpoints and is 8-connected.
///
/// ```
/// use scanray_raster::{line_points, Point};
/// let pts: Vec<Point> = line_points((0, 0), (4, 1)).collect();
/// // At x = 2 the ideal line is at y = ½: the tie goes to the smaller y.
/// assert_eq!(pts, [(0, 0), (1, 0), (2, 0), (3, 1), (4, 1)].map(Point::from));
/// ```
pub fn line_points(p0: impl Into<Point>, p1: impl Into<Point>) -> LinePoints {
    let s = Setup::new(p0.into(), p1.into());
    s.iter(0, s.a)
}

/// Exactly the points of [`line_points`] that lie inside `clip`, in the same order, at a cost
/// proportional to the visible points (the decision variable is computed at the clip entry).
///
/// ```
/// use scanray_raster::{line_points, line_points_clipped, Point, Rect};
/// let clip = Rect::new(0, 0, 100, 100);
/// let far: Vec<Point> = line_points_clipped((-1_000_000_000, 7), (1_000_000_000, 93), clip).collect();
/// assert_eq!(far.len(), 100);
/// ```
pub fn line_points_clipped(p0: impl Into<Point>, p1: impl Into<Point>, clip: Rect) -> LinePoints {
    if clip.is_empty() {
        return LinePoints::empty();
    }
    let s = Setup::new(p0.into(), p1.into());
    let (mlo, mhi, nlo, nhi) = if s.x_major {
        (clip.x0, clip.x1 - 1, clip.y0, clip.y1 - 1)
    } else {
        (clip.y0, clip.y1 - 1, clip.x0, clip.x1 - 1)
    };
    let (mlo, mhi, nlo, nhi) = (mlo as i64, mhi as i64, nlo as i64, nhi as i64);
    // Steps i with m0 + sm·i in [mlo, mhi].
    let (i_lo, i_hi) = if s.sm > 0 {
        (mlo - s.m0, mhi - s.m0)
    } else {
        (s.m0 - mhi, s.m0 - mlo)
    };
    // Minor offsets k with n0 + sn·k in [nlo, nhi].
    let (k_lo, k_hi) = if s.sn > 0 {
        (nlo - s.n0, nhi - s.n0)
    } else {
        (s.n0 - nhi, s.n0 - nlo)
    };
    let k_lo = k_lo.max(0);
    let k_hi = k_hi.min(s.b);
    if k_lo > k_hi {
        return LinePoints::empty();
    }
    let first = i_lo.max(0).max(s.first_step_with_k_at_least(k_lo));
    let last = i_hi
        .min(s.a)
        .min(s.first_step_with_k_at_least(k_hi + 1) - 1);
    s.iter(first, last)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closed_form_k_matches_the_walk() {
        for (p0, p1) in [
            ((0, 0), (7, 3)),
            ((0, 0), (7, -3)),
            ((5, 1), (-4, 2)),
            ((0, 0), (2, 1)),
        ] {
            let s = Setup::new(p0.into(), p1.into());
            let pts: Vec<Point> = line_points(p0, p1).collect();
            for (i, p) in pts.iter().enumerate() {
                let n = if s.x_major { p.y } else { p.x } as i64;
                assert_eq!(s.n0 + s.sn * s.k_at(i as i64), n);
            }
        }
    }
}
