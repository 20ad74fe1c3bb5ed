//! The active edge list (AEL) and the scan-line sweep that turns edges into spans.
//!
//! Algorithm (Foley et al. §3.6; Shirley et al., scan-line polygon fill): sweep the
//! scanlines of the clip from top to bottom; at each scanline merge the edge-table bucket
//! into the active edge list, keep the list sorted by crossing x (insertion sort: between
//! neighbouring scanlines the order changes only where edges cross), walk it left to right
//! accumulating winding, emit the runs where the fill rule says "inside", drop the edges
//! whose last scanline this was, and step every remaining edge to the next scanline.
//!
//! Exact incremental x. At scanline y (y in pixels, `Y = 256·y` in grid units) an edge from
//! `top` to `bot` (dy = bot.y − top.y > 0, dx = bot.x − top.x) crosses at
//! `x_e = top.x + (Y − top.y)·dx/dy` grid units. The first pixel centre at or right of the
//! crossing is `q = ceil(N / D)` with `N = top.x·dy + (Y − top.y)·dx` and `D = 256·dy`.
//! We keep `q` and the remainder `r = q·D − N ∈ [0, D)`; one scanline down adds `256·dx` to
//! `N`, which we split once per edge as `256·dx = qs·D + rs` (Euclidean, `0 <= rs < D`), so
//! a step is `q += qs; r −= rs; if r < 0 { r += D; q += 1 }` — the integer DDA of
//! Bresenham-style edge walkers, with no accumulated rounding. The initial `N` is formed in
//! `i128` (products of 2^49-unit coordinates); afterwards all state fits in `i64`.
//!
//! Invariants: pixel `(x, y)` is inside iff the fill rule holds for the winding sum of the
//! covering edges with `q <= x`, i.e. `x_e <= 256·x`; spans are maximal, sorted by x,
//! clipped to the clip rect; no state exceeds `i64`.

use super::edge_table::{
    div_ceil, div_ceil_i128, for_each_edge, EdgeTable, SnappedPoint, SUBPIXEL,
};
use super::FillRule;
use crate::{RasterError, Rect, Span};

/// One edge of the active edge list: its DDA state at the current scanline.
#[derive(Debug, Clone, Copy)]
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
}

impl ActiveEdge {
    /// Advances to the next scanline.
    #[inline(always)]
    pub fn step(&mut self) {
        self.q += self.qs;
        self.r -= self.rs;
        if self.r < 0 {
            self.r += self.d;
            self.q += 1;
        }
    }
}

/// The active edge list: edges covering the current scanline, sorted by `q`.
#[derive(Debug, Default, Clone)]
pub struct ActiveEdgeList {
    /// The edges, sorted by `q` after [`ActiveEdgeList::sort`].
    pub edges: Vec<ActiveEdge>,
}

impl ActiveEdgeList {
    /// Insertion sort by `q`: linear when the list is nearly sorted, as it is between
    /// neighbouring scanlines.
    #[inline]
    pub fn sort(&mut self) {
        let e = &mut self.edges;
        for i in 1..e.len() {
            // The common case, already in order, compares one field and copies nothing:
            // copying the whole edge here right after `retire_and_step` wrote it field by
            // field stalls on store forwarding (measured: 60 % of an aliased rect fill).
            if e[i - 1].q <= e[i].q {
                continue;
            }
            let cur = e[i];
            let mut j = i;
            while j > 0 && e[j - 1].q > cur.q {
                e[j] = e[j - 1];
                j -= 1;
            }
            e[j] = cur;
        }
    }

    /// Removes the edges whose last scanline is `y` and steps the rest to `y + 1`.
    #[inline]
    pub fn retire_and_step(&mut self, y: i64) {
        // `retain_mut` by hand: one pass, no per-element closure bookkeeping.
        let e = &mut self.edges;
        let mut k = 0;
        for i in 0..e.len() {
            let mut cur = e[i];
            if cur.last > y {
                cur.step();
                e[k] = cur;
                k += 1;
            }
        }
        e.truncate(k);
    }
}

/// A reusable scan-line polygon filler: holds the edge table, the active edge list and the
/// snapped vertices so that repeated fills allocate nothing once warm.
#[derive(Debug, Default, Clone)]
pub struct ScanlineFiller {
    snapped: Vec<Vec<SnappedPoint>>,
    table: EdgeTable<ActiveEdge>,
    ael: ActiveEdgeList,
}

impl ScanlineFiller {
    /// A new filler with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Calls `emit` with every span of the polygon inside `clip`, sorted by y then x.
    /// The sampling rule is documented in [`crate::polygon`].
    pub fn for_each_span(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut emit: impl FnMut(Span),
    ) -> Result<(), RasterError> {
        super::edge_table::snap_contours(contours, &mut self.snapped)?;
        if clip.is_empty() {
            return Ok(());
        }
        let (cx0, cy0, cx1, cy1) = (
            clip.x0 as i64,
            clip.y0 as i64,
            clip.x1 as i64,
            clip.y1 as i64,
        );
        // Vertical extent of all edges, clipped: sizes the bucket array.
        let (mut ry0, mut ry1) = (i64::MAX, i64::MIN);
        for_each_edge(&self.snapped, |e| {
            let f = e.first_row().max(cy0);
            let l = e.last_row().min(cy1 - 1);
            if f <= l {
                ry0 = ry0.min(f);
                ry1 = ry1.max(l + 1);
            }
        });
        if ry0 >= ry1 {
            return Ok(());
        }
        self.table.reset(ry0, (ry1 - ry0) as usize);
        // Grid x of the last pixel centre inside the clip and of the first.
        let right_limit = (cx1 - 1) * SUBPIXEL;
        let left_limit = cx0 * SUBPIXEL;
        let table = &mut self.table;
        for_each_edge(&self.snapped, |e| {
            let first = e.first_row().max(cy0);
            let last = e.last_row().min(cy1 - 1);
            if first > last {
                return;
            }
            let (minx, maxx) = (e.top.x.min(e.bot.x), e.top.x.max(e.bot.x));
            if minx > right_limit {
                // Every crossing lies right of the last pixel centre of the clip: the edge
                // affects no pixel in the clip.
                return;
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
                }
            } else {
                let dy = e.bot.y - e.top.y;
                let dx = e.bot.x - e.top.x;
                let d = SUBPIXEL * dy;
                let n = e.top.x as i128 * dy as i128
                    + (first * SUBPIXEL - e.top.y) as i128 * dx as i128;
                // i128 division is slow; most inputs fit i64.
                let (q, r) = match i64::try_from(n) {
                    Ok(n64) if n64 != i64::MIN => {
                        let q = div_ceil(n64, d);
                        (q as i128, q as i128 * d as i128 - n64 as i128)
                    }
                    _ => {
                        let q = div_ceil_i128(n, d as i128);
                        (q, q * d as i128 - n)
                    }
                };
                let r = r as i64;
                let inc = SUBPIXEL * dx;
                ActiveEdge {
                    q: q as i64,
                    r,
                    d,
                    qs: inc.div_euclid(d),
                    rs: inc.rem_euclid(d),
                    last,
                    winding: e.winding,
                }
            };
            table.insert(first, act);
        });

        let ael = &mut self.ael;
        ael.edges.clear();
        for y in ry0..ry1 {
            let rel = (y - ry0) as usize;
            let mut added = false;
            for e in table.bucket(rel) {
                ael.edges.push(*e);
                added = true;
            }
            // The fused pass below leaves the list sorted for the next scanline, so only a
            // merged bucket can put it out of order.
            if added {
                ael.sort();
            }
            match rule {
                FillRule::NonZero => {
                    emit_row_and_step::<false>(&mut ael.edges, y, cx0, cx1, &mut emit)
                }
                FillRule::EvenOdd => {
                    emit_row_and_step::<true>(&mut ael.edges, y, cx0, cx1, &mut emit)
                }
            }
        }
        Ok(())
    }

    /// All spans of the polygon inside `clip`, appended to `out`.
    pub fn spans_into(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        out: &mut Vec<Span>,
    ) -> Result<(), RasterError> {
        self.for_each_span(contours, rule, clip, |s| out.push(s))
    }
}

/// Walks one sorted scanline `y` of active edges and emits its maximal inside runs,
/// clipped to `[cx0, cx1)`; in the same pass, drops the edges whose last scanline is `y`,
/// steps the others to `y + 1` and keeps them sorted by `q` (each stepped edge is
/// insertion-sorted into the already written prefix, which lies wholly behind the read
/// position, so no unread edge is overwritten). `EVEN_ODD` selects the fill rule at
/// compile time.
///
/// This is the walk `emit_row` followed by [`ActiveEdgeList::retire_and_step`] and
/// [`ActiveEdgeList::sort`], in one pass over the list instead of three (the unit test
/// below checks that on random lists with ties, crossings and retirements).
#[inline]
fn emit_row_and_step<const EVEN_ODD: bool>(
    edges: &mut Vec<ActiveEdge>,
    y: i64,
    cx0: i64,
    cx1: i64,
    emit: &mut impl FnMut(Span),
) {
    let yi = y as i32;
    let n = edges.len();
    let e = edges.as_mut_slice();
    let mut wind: i64 = 0;
    let mut inside = false;
    let mut start = 0i64;
    let mut kept = 0usize;
    let mut i = 0usize;
    while i < n {
        let x = e[i].q;
        while i < n && e[i].q == x {
            let mut cur = e[i];
            i += 1;
            wind += cur.winding as i64;
            if cur.last > y {
                cur.step();
                if kept == i - 1 && (kept == 0 || e[kept - 1].q <= cur.q) {
                    // The common case: nothing retired before it and still in order, so the
                    // edge stays where it is and only its moving state is written back.
                    e[kept].q = cur.q;
                    e[kept].r = cur.r;
                } else {
                    let mut j = kept;
                    while j > 0 && e[j - 1].q > cur.q {
                        e[j] = e[j - 1];
                        j -= 1;
                    }
                    e[j] = cur;
                }
                kept += 1;
            }
        }
        let now = if EVEN_ODD { wind & 1 != 0 } else { wind != 0 };
        if now != inside {
            if now {
                start = x;
            } else {
                push_clipped(start, x, yi, cx0, cx1, emit);
            }
            inside = now;
        }
    }
    if inside {
        // Only when edges right of the clip were dropped: the run reaches the clip's end.
        push_clipped(start, cx1, yi, cx0, cx1, emit);
    }
    edges.truncate(kept);
}

/// Walks one sorted scanline of active edges and emits its maximal inside runs, clipped to
/// `[cx0, cx1)`. `EVEN_ODD` selects the fill rule at compile time. (The sweep uses the
/// fused [`emit_row_and_step`]; this unfused walk is its reference in the tests.)
#[cfg(test)]
fn emit_row<const EVEN_ODD: bool>(
    edges: &[ActiveEdge],
    y: i32,
    cx0: i64,
    cx1: i64,
    emit: &mut impl FnMut(Span),
) {
    let mut wind: i64 = 0;
    let mut inside = false;
    let mut start = 0i64;
    let mut i = 0;
    let n = edges.len();
    while i < n {
        let x = edges[i].q;
        while i < n && edges[i].q == x {
            wind += edges[i].winding as i64;
            i += 1;
        }
        let now = if EVEN_ODD { wind & 1 != 0 } else { wind != 0 };
        if now != inside {
            if now {
                start = x;
            } else {
                push_clipped(start, x, y, cx0, cx1, emit);
            }
            inside = now;
        }
    }
    if inside {
        push_clipped(start, cx1, y, cx0, cx1, emit);
    }
}

#[inline(always)]
fn push_clipped(a: i64, b: i64, y: i32, cx0: i64, cx1: i64, emit: &mut impl FnMut(Span)) {
    let a = a.max(cx0);
    let b = b.min(cx1);
    if a < b {
        emit(Span {
            y,
            x0: a as i32,
            x1: b as i32,
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn key(e: &ActiveEdge) -> (i64, i64, i64, i64, i64, i64, i32) {
        (e.q, e.r, e.d, e.qs, e.rs, e.last, e.winding)
    }

    /// The fused walk-retire-step-sort pass equals the three separate passes (spans and
    /// the resulting list, order included) on random sorted lists with many equal `q`,
    /// edges crossing between rows, and edges retiring at the row.
    #[test]
    fn fused_row_pass_equals_separate_passes() {
        let mut rng = Pcg64::seed_from_u64(31);
        for case in 0..20_000 {
            let n = rng.gen_range(0..12);
            let y = 5i64;
            let mut edges: Vec<ActiveEdge> = (0..n)
                .map(|_| {
                    let d = rng.gen_range(1..2000i64);
                    ActiveEdge {
                        q: rng.gen_range(-6..10),
                        r: rng.gen_range(0..d),
                        d,
                        qs: rng.gen_range(-4..5),
                        rs: rng.gen_range(0..d),
                        last: rng.gen_range(y..y + 3),
                        winding: if rng.gen() { 1 } else { -1 },
                    }
                })
                .collect();
            edges.sort_by_key(|e| e.q);
            let (cx0, cx1) = (rng.gen_range(-8..3), rng.gen_range(3..12));
            for even_odd in [false, true] {
                let mut a_spans = Vec::new();
                let mut a = ActiveEdgeList {
                    edges: edges.clone(),
                };
                let mut push = |s: Span| a_spans.push(s);
                if even_odd {
                    emit_row::<true>(&a.edges, y as i32, cx0, cx1, &mut push);
                } else {
                    emit_row::<false>(&a.edges, y as i32, cx0, cx1, &mut push);
                }
                a.retire_and_step(y);
                a.sort();
                let mut b_spans = Vec::new();
                let mut b = edges.clone();
                let mut push = |s: Span| b_spans.push(s);
                if even_odd {
                    emit_row_and_step::<true>(&mut b, y, cx0, cx1, &mut push);
                } else {
                    emit_row_and_step::<false>(&mut b, y, cx0, cx1, &mut push);
                }
                assert_eq!(a_spans, b_spans, "case {case}");
                let ka: Vec<_> = a.edges.iter().map(key).collect();
                let kb: Vec<_> = b.iter().map(key).collect();
                assert_eq!(ka, kb, "case {case}");
                assert!(kb.windows(2).all(|w| w[0].0 <= w[1].0));
            }
        }
    }
}
