//! Vertex snapping and the edge table (ET) of the scan-line fill.
//!
//! Algorithm: the classic edge table of Foley et al. (*Computer Graphics: Principles and
//! Practice*, 2nd ed., §3.6 "Filling polygons") and Shirley et al. (*Fundamentals of
//! Computer Graphics*, scan-line polygon fill): every non-horizontal edge is put into the
//! bucket of the first scanline it covers, so that the sweep can merge each bucket into the
//! active edge list when it reaches that scanline. Buckets are singly linked lists threaded
//! through one `next` array (no allocation per bucket).
//!
//! Snapping: every vertex is first rounded to the 1/256-pixel grid with `f64::round` (ties
//! away from zero); from then on all geometry is integer and exact. Invariants:
//! - a snapped coordinate has magnitude at most [`MAX_SNAPPED`] (2^48), so that every product
//!   of two coordinate differences fits in an `i128` with room to spare;
//! - horizontal edges (equal snapped y) are dropped: they cover no scanline under the
//!   half-open rule `min(a.y, b.y) <= y < max(a.y, b.y)`.

use crate::{RasterError, Rect};

/// Subpixel grid: vertices are snapped to multiples of 1/256 pixel.
pub const SUBPIXEL: i64 = 256;

/// The largest snapped coordinate magnitude accepted (2^48 units, about 1.1e12 pixels).
pub const MAX_SNAPPED: i64 = 1 << 48;

/// A snapped vertex in 1/256-pixel units.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SnappedPoint {
    /// x in 1/256 pixel.
    pub x: i64,
    /// y in 1/256 pixel.
    pub y: i64,
}

/// Snaps one coordinate to the 1/256 grid: `round(v·256)`, ties away from zero.
///
/// Errors: [`RasterError::NonFinite`] for NaN/∞, [`RasterError::OutOfRange`] beyond
/// [`MAX_SNAPPED`] units.
#[inline]
pub fn snap(v: f64) -> Result<i64, RasterError> {
    if !v.is_finite() {
        return Err(RasterError::NonFinite("polygon vertex"));
    }
    // Multiplying by 256 is exact in binary floating point, so this is the rounding of v·256.
    let t = v * SUBPIXEL as f64;
    // Far beyond the limit: out of range whatever the rounding (and kept out of the integer
    // rounding below).
    let s = if t.abs() < (1u64 << 60) as f64 {
        round_half_away(t)
    } else {
        i64::MAX
    };
    if s.unsigned_abs() > MAX_SNAPPED as u64 {
        return Err(RasterError::OutOfRange(format!(
            "polygon vertex coordinate {v} exceeds ±2^40 pixels"
        )));
    }
    Ok(s)
}

/// `t.round() as i64` (nearest, ties away from zero) for `|t| < 2^60`, without the C
/// library's `round` call (baseline x86-64 has no rounding instruction). Exact: `i` is `t`
/// truncated toward zero; when `|t| >= 1`, `i` and `t` are within a factor of two, so
/// `t − i` is exact (Sterbenz), and when `|t| >= 2^52`, `t` is already an integer and
/// `i as f64 == t`.
#[inline]
pub fn round_half_away(t: f64) -> i64 {
    debug_assert!(t.abs() < (1u64 << 60) as f64);
    round_unchecked(t)
}

/// [`round_half_away`] without its range assertion: its value for `|t| < 2^60` (where the
/// additions cannot wrap), and some value for the rest (`as` saturates, NaN gives 0, the
/// additions wrap), which the caller discards.
#[inline(always)]
fn round_unchecked(t: f64) -> i64 {
    let i = t as i64;
    let f = t - i as f64;
    i.wrapping_add((f >= 0.5) as i64)
        .wrapping_sub((f <= -0.5) as i64)
}

/// Snaps every vertex of every contour, checking all of them first (an error anywhere
/// returns before any work is done).
pub fn snap_contours(
    contours: &[Vec<[f64; 2]>],
    out: &mut Vec<Vec<SnappedPoint>>,
) -> Result<(), RasterError> {
    // Reuse the inner vectors of earlier calls.
    out.truncate(contours.len());
    while out.len() < contours.len() {
        out.push(Vec::new());
    }
    for (c, v) in contours.iter().zip(out.iter_mut()) {
        v.clear();
        // Fast path: when every coordinate times 256 is below 2^48 in magnitude (false for
        // NaN and ∞), every `snap` succeeds and equals `round_half_away`, so the contour is
        // snapped in one pass that rounds every coordinate and checks the bound on the side
        // (the rounding of a coordinate beyond it is well defined, a saturating cast, and is
        // thrown away). Otherwise each coordinate goes through `snap`, which reports the
        // first bad one.
        let mut fits = true;
        v.extend(c.iter().map(|p| {
            let (tx, ty) = (p[0] * SUBPIXEL as f64, p[1] * SUBPIXEL as f64);
            fits &= (tx.abs() < FAST_SNAP_LIMIT) & (ty.abs() < FAST_SNAP_LIMIT);
            SnappedPoint {
                x: round_unchecked(tx),
                y: round_unchecked(ty),
            }
        }));
        if !fits {
            v.clear();
            for p in c {
                v.push(SnappedPoint {
                    x: snap(p[0])?,
                    y: snap(p[1])?,
                });
            }
        }
    }
    Ok(())
}

/// Below this magnitude (in 1/256 units), a coordinate rounds to at most [`MAX_SNAPPED`]
/// and is finite: [`snap`] cannot fail.
const FAST_SNAP_LIMIT: f64 = MAX_SNAPPED as f64;

/// A non-horizontal edge, stored top (smaller y) to bottom, with the winding of its
/// original direction: +1 when it went down (b.y > a.y), −1 when it went up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Edge {
    /// Upper endpoint (smaller y).
    pub top: SnappedPoint,
    /// Lower endpoint (larger y).
    pub bot: SnappedPoint,
    /// +1 or −1.
    pub winding: i32,
}

impl Edge {
    /// The edge a→b, or `None` when it is horizontal.
    #[inline]
    pub fn new(a: SnappedPoint, b: SnappedPoint) -> Option<Edge> {
        use std::cmp::Ordering::*;
        match a.y.cmp(&b.y) {
            Equal => None,
            Less => Some(Edge {
                top: a,
                bot: b,
                winding: 1,
            }),
            Greater => Some(Edge {
                top: b,
                bot: a,
                winding: -1,
            }),
        }
    }

    /// First scanline covered: the least integer y with `256·y >= top.y`.
    #[inline]
    pub fn first_row(&self) -> i64 {
        div_ceil(self.top.y, SUBPIXEL)
    }

    /// Last scanline covered (inclusive): the greatest y with `256·y < bot.y`.
    #[inline]
    pub fn last_row(&self) -> i64 {
        div_ceil(self.bot.y, SUBPIXEL) - 1
    }
}

/// `ceil(a / b)` for `b > 0`.
#[inline]
pub fn div_ceil(a: i64, b: i64) -> i64 {
    debug_assert!(b > 0);
    -((-a).div_euclid(b))
}

/// `(⌈n/d⌉, ⌈n/d⌉·d − n)` for `d > 0`: the quotient rounded up and its remainder, in
/// `[0, d)`, from one truncating division (`t = n/d` toward zero, `m = n − t·d ∈ (−d, d)`;
/// the quotient is `t + 1` exactly when `m > 0`) and no branch.
#[inline]
pub fn ceil_div_rem(n: i64, d: i64) -> (i64, i64) {
    debug_assert!(d > 0);
    let (t, m) = (n / d, n % d);
    let c = (m > 0) as i64;
    (t + c, (d & -c) - m)
}

/// `(⌊a/b⌋, a − ⌊a/b⌋·b)` for `b > 0` (Euclidean: the remainder is in `[0, b)`), from one
/// truncating division and no branch.
#[inline]
pub fn floor_div_rem(a: i64, b: i64) -> (i64, i64) {
    debug_assert!(b > 0);
    let (t, m) = (a / b, a % b);
    let c = (m < 0) as i64;
    (t - c, m + (b & -c))
}

/// `ceil(a / b)` for `b > 0`, in i128.
#[inline]
pub fn div_ceil_i128(a: i128, b: i128) -> i128 {
    debug_assert!(b > 0);
    -((-a).div_euclid(b))
}

/// Edge table: edges bucketed by their first scanline relative to a base row, as singly
/// linked lists through `next` (Foley et al. §3.6).
#[derive(Debug, Clone)]
pub struct EdgeTable<E> {
    /// The edges, in insertion order.
    pub edges: Vec<E>,
    /// Per edge, the next edge in the same bucket (`u32::MAX` ends a list).
    pub next: Vec<u32>,
    /// Per scanline (relative to `base`), the first edge of its bucket.
    pub head: Vec<u32>,
    /// The scanline of bucket 0.
    pub base: i64,
}

impl<E> Default for EdgeTable<E> {
    fn default() -> Self {
        Self {
            edges: Vec::new(),
            next: Vec::new(),
            head: Vec::new(),
            base: 0,
        }
    }
}

/// End-of-list marker in [`EdgeTable`].
pub const NIL: u32 = u32::MAX;

impl<E> EdgeTable<E> {
    /// Empties the table and sizes it for scanlines `base .. base + rows`, keeping the
    /// allocations.
    pub fn reset(&mut self, base: i64, rows: usize) {
        self.edges.clear();
        self.next.clear();
        self.head.clear();
        self.head.resize(rows, NIL);
        self.base = base;
    }

    /// Adds an edge to the bucket of scanline `row` (which must lie in the table's range).
    #[inline]
    pub fn insert(&mut self, row: i64, e: E) {
        let b = (row - self.base) as usize;
        let id = self.edges.len() as u32;
        // One bounds check for the bucket (the pushes cannot move `head`).
        let h = &mut self.head[b];
        self.edges.push(e);
        self.next.push(*h);
        *h = id;
    }
}

/// One edge as the edge table holds it: its DDA state at its first scanline.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ActiveEdge {
    /// First pixel column at or right of the crossing at the current scanline.
    pub q: i64,
    /// Remainder `q·D − N`, in `[0, D)`.
    pub r: i64,
    /// Denominator `D = 256·dy`.
    pub d: i64,
    /// Whole-pixel part of the per-scanline x step.
    pub qs: i64,
    /// Remainder part of the per-scanline x step, in `[0, D)`.
    pub rs: i64,
    /// Last scanline covered (inclusive).
    pub last: i64,
    /// +1 or −1.
    pub winding: i32,
    /// The edge-table index of the edge that continues this one from the row after its
    /// last (the next edge of the contour through a vertex that is not a local extremum in
    /// y), or [`NIL`] when none does.
    pub succ: u32,
}

/// `i32` lanes hold the DDA state exactly when every snapped `|x|` is below this (grid
/// units; 4 194 304 px) ...
pub const LANE32_X: i64 = 1 << 30;
/// ... and the snapped vertices' y extent is below this (grid units; 32 768 px).
pub const LANE32_DY: i64 = 1 << 23;

/// What [`fill_table`] found out about the polygon besides its edges.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct TableRows {
    /// The rows to sweep, half-open: the rows of the clip that some edge covers.
    pub rows: (i64, i64),
    /// The DDA state fits `i32` lanes (the bounds [`LANE32_X`] and [`LANE32_DY`]).
    pub lanes32: bool,
    /// Every vertex lies in the clip's columns (grid x in `[256·cx0, 256·cx1]`), so every
    /// crossing `q` is in `[cx0, cx1]`.
    pub inside_x: bool,
}

/// Fills `table` with the edges of the snapped contours that affect a pixel of `clip`, each
/// as its DDA state at its first row inside the clip, in the bucket of that row, and linked
/// to its successor ([`ActiveEdge::succ`]). Returns `None` when no edge covers a row of the
/// clip (the table is then left as it was).
///
/// Edges are clipped to the clip's rows before any work; an edge wholly left of the clip
/// becomes a vertical edge at its left side and one wholly right of it is dropped, so that
/// huge coordinates cost no more than small ones. The initial crossing is exact: formed in
/// `i64` when the products fit, else in `i128`.
pub(crate) fn fill_table(
    snapped: &[Vec<SnappedPoint>],
    clip: Rect,
    table: &mut EdgeTable<ActiveEdge>,
) -> Option<TableRows> {
    if clip.is_empty() {
        return None;
    }
    let (cx0, cy0, cx1, cy1) = (
        clip.x0 as i64,
        clip.y0 as i64,
        clip.x1 as i64,
        clip.y1 as i64,
    );
    // Vertical extent of all edges, clipped: sizes the bucket array. The edges of a
    // closed contour cover exactly the rows from its highest vertex to its lowest
    // (`Edge::first_row` of the one, `Edge::last_row` of the other), so the vertices
    // give the extent without forming the edges; flat contours cover nothing.
    let (mut ry0, mut ry1) = (i64::MAX, i64::MIN);
    let (mut xmin, mut xmax) = (i64::MAX, i64::MIN);
    let (mut gymin, mut gymax) = (i64::MAX, i64::MIN);
    for c in snapped.iter().filter(|c| c.len() >= 3) {
        let (mut ymin, mut ymax) = (i64::MAX, i64::MIN);
        for p in c {
            ymin = ymin.min(p.y);
            ymax = ymax.max(p.y);
            xmin = xmin.min(p.x);
            xmax = xmax.max(p.x);
        }
        gymin = gymin.min(ymin);
        gymax = gymax.max(ymax);
        let f = div_ceil(ymin, SUBPIXEL).max(cy0);
        let l = div_ceil(ymax, SUBPIXEL).min(cy1);
        if f < l {
            ry0 = ry0.min(f);
            ry1 = ry1.max(l);
        }
    }
    if ry0 >= ry1 {
        return None;
    }
    // The `i32` lane bounds of the module documentation (every edge's `dy` is at most
    // the vertices' y extent, its `|dx|` at most `xmax − xmin`).
    let lanes32 = xmin > -LANE32_X && xmax < LANE32_X && gymax - gymin < LANE32_DY;
    // (Exact on the right, where `q <= cx1` iff `x_e <= 256·cx1`; conservative on the
    // left, where `q >= cx0` already iff `x_e > 256·(cx0 − 1)`.)
    let inside_x = xmin >= cx0 * SUBPIXEL && xmax <= cx1 * SUBPIXEL;
    table.reset(ry0, (ry1 - ry0) as usize);
    // Grid x of the last pixel centre inside the clip and of the first.
    let right_limit = (cx1 - 1) * SUBPIXEL;
    let left_limit = cx0 * SUBPIXEL;
    // The DDA state of an edge at its first row inside the clip, or None when it
    // affects no pixel of the clip.
    let build = |e: &Edge| -> Option<(i64, ActiveEdge)> {
        let first = e.first_row().max(cy0);
        let last = e.last_row().min(cy1 - 1);
        if first > last {
            return None;
        }
        let (minx, maxx) = (e.top.x.min(e.bot.x), e.top.x.max(e.bot.x));
        if minx > right_limit {
            // Every crossing lies right of the last pixel centre of the clip: the edge
            // affects no pixel in the clip.
            return None;
        }
        let act = if maxx <= left_limit {
            // Every crossing is at or left of the first pixel centre: for the clip the
            // edge acts as a vertical edge at column cx0.
            ActiveEdge {
                q: cx0,
                r: 0,
                d: 1,
                qs: 0,
                rs: 0,
                last,
                winding: e.winding,
                succ: NIL,
            }
        } else {
            let dy = e.bot.y - e.top.y;
            let dx = e.bot.x - e.top.x;
            let d = SUBPIXEL * dy;
            let fy = first * SUBPIXEL - e.top.y;
            let small = |v: i64| v.unsigned_abs() < 1 << 31;
            // Within the `i32` lane bounds every factor is small without the checks:
            // `|top.x| < 2^30`, `|dx| < 2^31`, `dy < 2^23`, and `0 <= fy < dy + 256`
            // (the edge's first row in the clip is at most its last).
            let (q, r) = if lanes32 || small(e.top.x) & small(dx) & small(dy) & small(fy) {
                // Both products are below 2^62: N fits i64, and so does q·D − N.
                ceil_div_rem(e.top.x * dy + fy * dx, d)
            } else {
                let n = e.top.x as i128 * dy as i128 + fy as i128 * dx as i128;
                // i128 division is slow; most inputs fit i64.
                let (q, r) = match i64::try_from(n) {
                    Ok(n64) => {
                        let (q, r) = ceil_div_rem(n64, d);
                        (q as i128, r as i128)
                    }
                    _ => {
                        let q = div_ceil_i128(n, d as i128);
                        (q, q * d as i128 - n)
                    }
                };
                (q as i64, r as i64)
            };
            let (qs, rs) = floor_div_rem(SUBPIXEL * dx, d);
            ActiveEdge {
                q,
                r,
                d,
                qs,
                rs,
                last,
                winding: e.winding,
                succ: NIL,
            }
        };
        Some((first, act))
    };
    // Links each edge to its successor: of two consecutive non-horizontal edges of a
    // contour (horizontal ones between them cover no row), when both go down the second
    // continues the first, when both go up the first continues the second; either way
    // the continuing edge starts on the row after the other's last (checked).
    let link = |table: &mut EdgeTable<ActiveEdge>, a: (Edge, u32), b: (Edge, u32)| {
        let ((ea, ia), (eb, ib)) = (a, b);
        if ia == NIL || ib == NIL || ea.winding != eb.winding {
            return;
        }
        let (from, to, to_first) = if ea.winding > 0 {
            (ia, ib, eb.first_row())
        } else {
            (ib, ia, ea.first_row())
        };
        if table.edges[from as usize].last + 1 == to_first.max(cy0) {
            table.edges[from as usize].succ = to;
        }
    };
    for c in snapped.iter().filter(|c| c.len() >= 3) {
        let mut first: Option<(Edge, u32)> = None;
        let mut prev: Option<(Edge, u32)> = None;
        let mut a = c[c.len() - 1];
        for &b in c {
            let Some(e) = Edge::new(a, b) else {
                a = b;
                continue;
            };
            a = b;
            let id = match build(&e) {
                Some((row, act)) => {
                    table.insert(row, act);
                    (table.edges.len() - 1) as u32
                }
                None => NIL,
            };
            if let Some(p) = prev {
                link(table, p, (e, id));
            } else {
                first = Some((e, id));
            }
            prev = Some((e, id));
        }
        if let (Some(p), Some(f)) = (prev, first) {
            if p.1 != f.1 {
                link(table, p, f);
            }
        }
    }
    Some(TableRows {
        rows: (ry0, ry1),
        lanes32,
        inside_x,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn snapping_rounds_ties_away_from_zero() {
        assert_eq!(snap(0.5 / 256.0).unwrap(), 1);
        assert_eq!(snap(-0.5 / 256.0).unwrap(), -1);
        assert_eq!(snap(1.5 / 256.0).unwrap(), 2);
        assert_eq!(snap(0.49 / 256.0).unwrap(), 0);
        assert_eq!(snap(1e9).unwrap(), 256_000_000_000);
        assert!(matches!(snap(f64::NAN), Err(RasterError::NonFinite(_))));
        assert!(matches!(
            snap(f64::INFINITY),
            Err(RasterError::NonFinite(_))
        ));
        assert!(matches!(snap(1e300), Err(RasterError::OutOfRange(_))));
    }

    /// The integer rounding equals `f64::round` on ties, near-ties, tiny and huge values.
    #[test]
    fn integer_rounding_equals_f64_round() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(17);
        let check = |t: f64| {
            if t.abs() < (1u64 << 60) as f64 {
                assert_eq!(round_half_away(t), t.round() as i64, "{t:e}");
            }
        };
        for k in -2000..2000 {
            let h = k as f64 + 0.5;
            for t in [
                h,
                h.next_up(),
                h.next_down(),
                k as f64,
                (k as f64).next_down(),
            ] {
                check(t);
            }
        }
        for _ in 0..200_000 {
            let e = rng.gen_range(-10..61);
            let m: f64 = rng.gen_range(-1.0..1.0);
            check(m * 2f64.powi(e));
            let k = rng.gen_range(-(1i64 << 52)..(1i64 << 52)) as f64;
            check(k + 0.5);
            check(k);
        }
        for e in 50..61 {
            for t in [2f64.powi(e), -(2f64.powi(e)), 2f64.powi(e).next_down()] {
                check(t);
            }
        }
        // The range limit is unchanged: ±2^48 units pass, one more fails.
        let lim = MAX_SNAPPED as f64 / 256.0;
        assert_eq!(snap(lim).unwrap(), MAX_SNAPPED);
        assert_eq!(snap(-lim).unwrap(), -MAX_SNAPPED);
        assert!(snap(lim + 1.0 / 256.0).is_err());
        assert!(snap(lim + 0.4 / 256.0).is_ok());
        assert!(snap(lim + 0.5 / 256.0).is_err());
        assert!(snap(-1e18).is_err());
    }

    /// `snap_contours` (with its fast path for contours whose coordinates all lie well
    /// inside the limit) equals `snap` of every coordinate, value for value, and fails with
    /// the same error as the first bad coordinate: on random contours mixing ordinary
    /// values, 1/256 ties, values at and just beyond ±2^40 px, NaN and ∞.
    #[test]
    fn snap_contours_equals_snap_of_every_coordinate() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_pcg::Pcg64::seed_from_u64(41);
        let lim = MAX_SNAPPED as f64 / 256.0;
        let mut out = Vec::new();
        for case in 0..20_000 {
            let nc = rng.gen_range(1..4);
            let contours: Vec<Vec<[f64; 2]>> = (0..nc)
                .map(|_| {
                    (0..rng.gen_range(0..8))
                        .map(|_| {
                            let mut v = || match rng.gen_range(0..40) {
                                0 => f64::NAN,
                                1 => f64::INFINITY,
                                2 => lim * if rng.gen() { 1.0 } else { -1.0 },
                                3 => {
                                    (lim + rng.gen_range(0.0..2.0) / 256.0)
                                        * rng.gen_range(-1..=1) as f64
                                }
                                4 => (lim - rng.gen_range(0.0..2.0) / 256.0).next_down(),
                                5..=10 => (rng.gen_range(-4000i64..4000) as f64 + 0.5) / 256.0,
                                _ => rng.gen_range(-1e4..1e4),
                            };
                            [v(), v()]
                        })
                        .collect()
                })
                .collect();
            let want: Result<Vec<Vec<SnappedPoint>>, RasterError> = contours
                .iter()
                .map(|c| {
                    c.iter()
                        .map(|p| {
                            Ok(SnappedPoint {
                                x: snap(p[0])?,
                                y: snap(p[1])?,
                            })
                        })
                        .collect()
                })
                .collect();
            let got = snap_contours(&contours, &mut out).map(|_| out.clone());
            match (got, want) {
                (Ok(g), Ok(w)) => assert_eq!(g, w, "case {case}"),
                (Err(g), Err(w)) => assert_eq!(g.to_string(), w.to_string(), "case {case}"),
                (g, w) => panic!("case {case}: {g:?} vs {w:?}"),
            }
        }
    }

    /// `ceil_div_rem` and `floor_div_rem` against the definitions in `i128` (the least
    /// `q` with `q·d >= n`, the greatest with `q·b <= a`), exhaustively over small ranges
    /// and on random values up to the `i64` limits, with the remainder in `[0, d)`.
    #[test]
    fn division_helpers_match_definitions() {
        use rand::{Rng, SeedableRng};
        let check = |n: i64, d: i64| {
            let (q, r) = ceil_div_rem(n, d);
            let (n1, d1) = (n as i128, d as i128);
            let want = (n1 + d1 - 1).div_euclid(d1);
            assert_eq!(q as i128, want, "ceil {n} / {d}");
            assert_eq!(r as i128, want * d1 - n1, "ceil rem {n} / {d}");
            assert!((0..d).contains(&r), "ceil rem {n} / {d}");
            let (q, r) = floor_div_rem(n, d);
            let want = n1.div_euclid(d1);
            assert_eq!(q as i128, want, "floor {n} / {d}");
            assert_eq!(r as i128, n1 - want * d1, "floor rem {n} / {d}");
            assert!((0..d).contains(&r), "floor rem {n} / {d}");
        };
        for d in 1..=40 {
            for n in -200..=200 {
                check(n, d);
            }
        }
        let mut rng = rand_pcg::Pcg64::seed_from_u64(5);
        for _ in 0..200_000 {
            let d = match rng.gen_range(0..3) {
                0 => rng.gen_range(1..=1 << 20),
                1 => rng.gen_range(1..=i64::MAX),
                _ => 256 * rng.gen_range(1..=1 << 23),
            };
            let n = match rng.gen_range(0..3) {
                0 => rng.gen_range(-(1 << 40)..1 << 40),
                1 => rng.gen(),
                // Near multiples of d (wrapping for the largest d).
                _ => d
                    .wrapping_mul(rng.gen_range(-1000..1000))
                    .wrapping_add(rng.gen_range(-1..=1)),
            };
            check(n, d);
        }
        for d in [1, 2, 255, 256, i64::MAX] {
            for n in [i64::MIN, i64::MIN + 1, -1, 0, 1, i64::MAX - 1, i64::MAX] {
                check(n, d);
            }
        }
    }

    #[test]
    fn rows_are_half_open() {
        let p = |x, y| SnappedPoint { x, y };
        // From y = 0 (a pixel centre) to y = 2 (a pixel centre): rows 0 and 1.
        let e = Edge::new(p(0, 512), p(0, 0)).unwrap();
        assert_eq!((e.first_row(), e.last_row(), e.winding), (0, 1, -1));
        // From y = 0.1 to y = 2.1: rows 1 and 2.
        let e = Edge::new(p(0, 26), p(0, 538)).unwrap();
        assert_eq!((e.first_row(), e.last_row(), e.winding), (1, 2, 1));
        // Negative: from −1.5 to −0.5: row −1 only.
        let e = Edge::new(p(0, -384), p(0, -128)).unwrap();
        assert_eq!((e.first_row(), e.last_row()), (-1, -1));
        assert!(Edge::new(p(0, 5), p(9, 5)).is_none());
    }
}
