//! Exact-area coverage: the fraction of each pixel square inside the polygon.
//!
//! # Method
//! Signed-area cell accumulation, the family of font-rs (Raph Levien, 2016), libart/AGG
//! (Maxim Shemanarev's `rasterizer_scanline_aa`) and stb_truetype v2: every boundary
//! segment adds, to the cell it passes through, the signed area between itself and the
//! cell's right side, and a unit "cover" to the cell after; a prefix sum along the row then
//! yields, per pixel, the area to the right of all boundaries — the coverage.
//!
//! AGG and tiny-skia accumulate *every* edge with its winding and then map the accumulated
//! value through the fill rule (`min(|a|, 1)` for non-zero, a triangle wave for even-odd).
//! That is exact only where the winding number inside a pixel takes the values 0 and one
//! other value ±1: a pixel where windings 1 and 2 meet (overlapping contours) or where a
//! self-intersection passes gets the wrong area. We are exact in every case by applying the
//! fill rule *before* accumulating, per horizontal band:
//!
//! 1. The pixel row `[y−½, y+½]` is cut into bands at every vertex y inside it and at every
//!    y where two edges cross inside it (found from order inversions between the band's top
//!    and bottom, as in the Bentley–Ottmann sweep). Inside a band every edge spans the band
//!    and no two edges cross, so the edges have one left-to-right order and the winding
//!    number between two neighbours is constant.
//! 2. Walking the band's edges left to right with the winding sum, only the edges where the
//!    fill rule's inside/outside flips are *boundaries*; they are accumulated with weight
//!    +1 (entering) or −1 (leaving). Edges between windings 1 and 2, say, are skipped.
//! 3. The accumulated row therefore sums, per pixel, the exact area of a union of disjoint
//!    trapezoids, which is the exact inside area whatever the rule and the overlaps.
//!
//! Horizontal clipping splits boundary segments at the clip's left and right sides and
//! clamps the outer parts onto them, which preserves the area to the right of the segment
//! inside the clip exactly.
//!
//! # Guarantee
//! Vertices are snapped to the 1/256 grid exactly as for [`super::polygon_spans`]; the
//! returned value for a pixel is the area of the pixel square inside the snapped polygon
//! (under the fill rule), computed in `f64` and rounded to `f32`. The only errors are `f64`
//! rounding in crossing positions (relative 1e−16 of the coordinates; far below the 1/1024
//! promised for coordinates up to 2^40 px). Coverages of polygons sharing an edge sum to 1
//! along it, because the shared edge is accumulated with opposite weights from the same
//! snapped endpoints.

use super::edge_table::{for_each_edge, snap_contours, EdgeTable, SnappedPoint, SUBPIXEL};
use super::FillRule;
use crate::{canvas::MAX_PIXELS, RasterError, Rect};

/// An edge in clip-local pixel-edge coordinates: the clip's top-left pixel square is
/// `[0,1]²`. `y0 < y1`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FloatEdge {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    /// `(x1 − x0) / (y1 − y0)`, formed once per edge.
    dxdy: f64,
    winding: i32,
    last_row: i64,
}

impl FloatEdge {
    #[inline]
    fn x_at(&self, y: f64) -> f64 {
        if y <= self.y0 {
            self.x0
        } else if y >= self.y1 {
            self.x1
        } else {
            self.x0 + (y - self.y0) * self.dxdy
        }
    }
}

/// An edge restricted to one band: x at the band's top and bottom.
#[derive(Debug, Clone, Copy)]
struct BandEdge {
    xa: f64,
    xb: f64,
    winding: i32,
}

/// One piece of a coverage row, as streamed by [`CoverageRasterizer::for_each_run`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoverageRun<'a> {
    /// Pixels `(x + i, y)` have coverage `cov[i]` (cells crossed by a boundary; values may
    /// be 0).
    Cells {
        /// The row.
        y: i32,
        /// The first pixel's column.
        x: i32,
        /// One coverage per pixel, in [0, 1].
        cov: &'a [f32],
    },
    /// Pixels `x0 <= x < x1` of row `y` all have coverage `cov`, in (0, 1] (between
    /// boundaries: `cov` is 1 in a fully covered interior).
    Span {
        /// The row.
        y: i32,
        /// First column.
        x0: i32,
        /// One past the last column.
        x1: i32,
        /// The coverage of every pixel of the run.
        cov: f32,
    },
}

/// The accumulation row of one pixel row: signed-area cells, the cell ranges written since
/// the row began, and a per-pixel scratch row. Invariant: between rows every cell is 0.
#[derive(Debug, Default, Clone)]
struct RowAcc {
    /// `w + 2` cells (a boundary at x = W writes cells W and W+1).
    acc: Vec<f64>,
    /// One bit per cell: written this row. All 0 between rows.
    bits: Vec<u64>,
    /// The lowest and highest word of `bits` with a bit set (`lo > hi`: none).
    wlo: usize,
    whi: usize,
    /// Per-pixel coverages of the current row.
    row: Vec<f32>,
}

/// A prefix sum as a coverage: clamped to [0, 1], with `f64` noise within 1e−9 of 0 or 1
/// snapped to it (so that empty gaps are skipped and interiors are solid).
#[inline]
fn to_cov(sum: f64) -> f32 {
    if sum <= 1e-9 {
        0.0
    } else if sum >= 1.0 - 1e-9 {
        1.0
    } else {
        sum as f32
    }
}

/// A reusable exact-area rasterizer: holds the edge table, active list, band scratch and
/// the accumulation row, so that repeated calls allocate nothing once warm.
#[derive(Debug, Default, Clone)]
pub struct CoverageRasterizer {
    snapped: Vec<Vec<SnappedPoint>>,
    table: EdgeTable<FloatEdge>,
    active: Vec<FloatEdge>,
    ys: Vec<f64>,
    band: Vec<BandEdge>,
    sub: Vec<BandEdge>,
    cuts: Vec<f64>,
    cells: RowAcc,
}

impl CoverageRasterizer {
    /// A new rasterizer with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Streams the coverage of the polygon over `clip` as runs, row by row in increasing
    /// y and left to right within a row: [`CoverageRun::Cells`] for the pixels that
    /// boundaries cross, [`CoverageRun::Span`] for each stretch of constant non-zero
    /// coverage between them (a fully covered interior is one `Span` with coverage 1).
    /// Pixels not mentioned have coverage 0. The values are bit-identical to
    /// [`CoverageRasterizer::for_each_row`]'s.
    ///
    /// This is the scan-line form of the AGG / font-rs accumulation: cells are summed only
    /// where boundaries wrote them; between two written cell ranges the prefix sum is
    /// constant, so the work per row is proportional to the boundary cells, not the width.
    pub fn for_each_run(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut f: impl FnMut(CoverageRun<'_>),
    ) -> Result<(), RasterError> {
        let (x0, y0) = (clip.x0, clip.y0);
        self.sweep(contours, rule, clip, |cells, j, w| {
            cells.finish_runs(y0 + j as i32, x0, w, &mut f)
        })
    }

    /// Calls `f(y, x_start, coverage)` for each row of `clip` that the polygon touches, in
    /// increasing y; `coverage[i]` is the coverage of pixel `(x_start + i, y)`, and every
    /// pixel of the row outside that slice has coverage 0. (The dense form: the slice
    /// spans every pixel from the first boundary cell to the last covered pixel.)
    pub fn for_each_row(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut f: impl FnMut(i32, i32, &[f32]),
    ) -> Result<(), RasterError> {
        let (x0, y0) = (clip.x0, clip.y0);
        self.sweep(contours, rule, clip, |cells, j, w| {
            cells.finish_dense(y0 + j as i32, x0, w, &mut f)
        })
    }

    /// The sweep shared by the streaming forms: snaps, builds the edge table, and for each
    /// clip-relative row `j` the polygon touches accumulates the row's cells and calls
    /// `finish(cells, j, w)`, which must return every cell to 0.
    fn sweep(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut finish: impl FnMut(&mut RowAcc, i64, usize),
    ) -> Result<(), RasterError> {
        snap_contours(contours, &mut self.snapped)?;
        if clip.is_empty() {
            return Ok(());
        }
        let w = clip.width();
        let h = clip.height();
        if w > MAX_PIXELS as i64 {
            return Err(RasterError::OutOfRange(format!(
                "coverage clip width {w} exceeds {MAX_PIXELS}"
            )));
        }
        let w = w as usize;
        // Local coordinates: u = X/256 − (cx0 − ½), exact in f64 (|X| ≤ 2^48, 8 fraction bits).
        let ox = clip.x0 as f64 - 0.5;
        let oy = clip.y0 as f64 - 0.5;
        let s = 1.0 / SUBPIXEL as f64;
        let wf = w as f64;
        let (mut r0, mut r1) = (i64::MAX, i64::MIN);
        let conv = |p: SnappedPoint| (p.x as f64 * s - ox, p.y as f64 * s - oy);
        let rows_of = |y0: f64, y1: f64| -> (i64, i64) {
            let first = (y0.floor() as i64).max(0);
            let last = ((y1.ceil() as i64) - 1).min(h - 1);
            (first, last)
        };
        for_each_edge(&self.snapped, |e| {
            let (_, y0) = conv(e.top);
            let (_, y1) = conv(e.bot);
            let (a, b) = rows_of(y0, y1);
            if a <= b {
                r0 = r0.min(a);
                r1 = r1.max(b + 1);
            }
        });
        if r0 >= r1 {
            return Ok(());
        }
        self.table.reset(r0, (r1 - r0) as usize);
        let table = &mut self.table;
        for_each_edge(&self.snapped, |e| {
            let (x0, y0) = conv(e.top);
            let (x1, y1) = conv(e.bot);
            let (a, b) = rows_of(y0, y1);
            if a > b || (x0 >= wf && x1 >= wf) {
                // Edges wholly right of the clip only bound area right of it.
                return;
            }
            table.insert(
                a,
                FloatEdge {
                    x0,
                    y0,
                    x1,
                    y1,
                    dxdy: (x1 - x0) / (y1 - y0),
                    winding: e.winding,
                    last_row: b,
                },
            );
        });
        // The cells are all 0 between calls (every row returns them to 0), so only a
        // change of width needs a reset.
        if self.cells.acc.len() != w + 2 {
            self.cells.acc.clear();
            self.cells.acc.resize(w + 2, 0.0);
        }
        if self.cells.row.len() < w {
            self.cells.row.resize(w, 0.0);
        }
        let nwords = (w + 2).div_ceil(64);
        if self.cells.bits.len() != nwords {
            self.cells.bits.clear();
            self.cells.bits.resize(nwords, 0);
        }
        self.cells.wlo = usize::MAX;
        self.cells.whi = 0;
        self.active.clear();
        for j in r0..r1 {
            let rel = (j - r0) as usize;
            let mut it = self.table.head[rel];
            while it != super::edge_table::NIL {
                let i = it as usize;
                self.active.push(self.table.edges[i]);
                it = self.table.next[i];
            }
            if !self.active.is_empty() {
                self.row_strip(j as f64, rule, wf);
                if self.cells.wlo <= self.cells.whi {
                    finish(&mut self.cells, j, w);
                }
                self.active.retain(|e| e.last_row > j);
            }
        }
        debug_assert!(self.cells.acc.iter().all(|&a| a == 0.0));
        Ok(())
    }

    /// Coverage of every pixel of `clip`, row-major, into `out` (resized to the clip).
    pub fn coverage_into(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        out: &mut Vec<f32>,
    ) -> Result<(), RasterError> {
        let n = clip.width() as u64 * clip.height() as u64;
        if n > MAX_PIXELS {
            return Err(RasterError::OutOfRange(format!(
                "coverage clip of {n} pixels exceeds {MAX_PIXELS}"
            )));
        }
        out.clear();
        out.resize(n as usize, 0.0);
        let w = clip.width() as usize;
        let (cx0, cy0) = (clip.x0, clip.y0);
        self.for_each_run(contours, rule, clip, |run| match run {
            CoverageRun::Cells { y, x, cov } => {
                let o = (y - cy0) as usize * w + (x - cx0) as usize;
                out[o..o + cov.len()].copy_from_slice(cov);
            }
            CoverageRun::Span { y, x0, x1, cov } => {
                let o = (y - cy0) as usize * w;
                out[o + (x0 - cx0) as usize..o + (x1 - cx0) as usize].fill(cov);
            }
        })
    }

    /// Accumulates the exact inside area of the strip `[j, j+1]` into `acc`.
    fn row_strip(&mut self, j: f64, rule: FillRule, wf: f64) {
        let (top, bot) = (j, j + 1.0);
        // Keep the active list ordered by x at the row's middle: it changes little from
        // row to row, so this is near-linear, and every band below is then built nearly
        // sorted (the order affects speed, and for coincident edges the f64 summation
        // order; nothing else).
        let mid = j + 0.5;
        insertion_sort_by(&mut self.active, |a, b| a.x_at(mid) < b.x_at(mid));
        self.ys.clear();
        self.ys.push(top);
        self.ys.push(bot);
        for e in &self.active {
            if e.y0 > top && e.y0 < bot {
                self.ys.push(e.y0);
            }
            if e.y1 > top && e.y1 < bot {
                self.ys.push(e.y1);
            }
        }
        if self.ys.len() > 2 {
            insertion_sort_by(&mut self.ys, |a, b| a < b);
            self.ys.dedup();
        }
        for k in 0..self.ys.len() - 1 {
            let (ya, yb) = (self.ys[k], self.ys[k + 1]);
            self.band.clear();
            for e in &self.active {
                if e.y0 <= ya && e.y1 >= yb {
                    self.band.push(BandEdge {
                        xa: e.x_at(ya),
                        xb: e.x_at(yb),
                        winding: e.winding,
                    });
                }
            }
            if self.band.is_empty() {
                continue;
            }
            insertion_sort_by(&mut self.band, |a, b| {
                a.xa < b.xa || (a.xa == b.xa && a.xb < b.xb)
            });
            let crossing = self.band.windows(2).any(|p| p[0].xb > p[1].xb);
            if !crossing {
                let band = std::mem::take(&mut self.band);
                self.emit_band(&band, ya, yb, rule, wf);
                self.band = band;
                continue;
            }
            // Cut the band at every crossing (pairs whose order inverts top to bottom).
            self.cuts.clear();
            let n = self.band.len();
            for i in 0..n {
                for k2 in i + 1..n {
                    let (p, q) = (self.band[i], self.band[k2]);
                    if p.xb > q.xb {
                        let da = q.xa - p.xa;
                        let db = p.xb - q.xb;
                        let t = da / (da + db);
                        if t > 0.0 && t < 1.0 {
                            self.cuts.push(t);
                        }
                    }
                }
            }
            self.cuts.push(0.0);
            self.cuts.push(1.0);
            insertion_sort_by(&mut self.cuts, |a, b| a < b);
            self.cuts.dedup();
            let band = std::mem::take(&mut self.band);
            let mut sub = std::mem::take(&mut self.sub);
            for c in 0..self.cuts.len() - 1 {
                let (ta, tb) = (self.cuts[c], self.cuts[c + 1]);
                sub.clear();
                sub.extend(band.iter().map(|e| BandEdge {
                    xa: e.xa + (e.xb - e.xa) * ta,
                    xb: if tb == 1.0 {
                        e.xb
                    } else {
                        e.xa + (e.xb - e.xa) * tb
                    },
                    winding: e.winding,
                }));
                let sya = ya + (yb - ya) * ta;
                let syb = if tb == 1.0 { yb } else { ya + (yb - ya) * tb };
                insertion_sort_by(&mut sub, |a, b| a.xa + a.xb < b.xa + b.xb);
                self.emit_band(&sub, sya, syb, rule, wf);
            }
            self.band = band;
            self.sub = sub;
        }
    }

    /// Accumulates the boundaries of one crossing-free band whose edges are sorted left to
    /// right.
    fn emit_band(&mut self, band: &[BandEdge], ya: f64, yb: f64, rule: FillRule, wf: f64) {
        let mut wind: i64 = 0;
        let mut inside = false;
        for e in band {
            wind += e.winding as i64;
            let now = rule.is_inside(wind);
            if now != inside {
                let w = if now { 1.0 } else { -1.0 };
                self.cells.add_clipped(e.xa, ya, e.xb, yb, w, wf);
                inside = now;
            }
        }
    }
}

impl RowAcc {
    /// Accumulates a boundary clipped to `[0, W]` (see [`RowAcc::add_clipped_slow`]); the
    /// common case, a boundary inside the clip, goes straight to [`RowAcc::add_line`].
    #[inline]
    fn add_clipped(&mut self, xa: f64, ya: f64, xb: f64, yb: f64, w: f64, wf: f64) {
        if xa >= 0.0 && xb >= 0.0 && xa <= wf && xb <= wf {
            self.add_line(xa, ya, xb, yb, w);
        } else {
            self.add_clipped_slow(xa, ya, xb, yb, w, wf);
        }
    }

    /// Splits a boundary at x = 0 and x = W and accumulates the clamped pieces.
    fn add_clipped_slow(&mut self, xa: f64, ya: f64, xb: f64, yb: f64, w: f64, wf: f64) {
        for bound in [0.0, wf] {
            if (xa < bound && xb > bound) || (xa > bound && xb < bound) {
                let ym = ya + (yb - ya) * ((bound - xa) / (xb - xa));
                let ym = ym.clamp(ya, yb);
                self.add_clipped_slow(xa, ya, bound, ym, w, wf);
                self.add_clipped_slow(bound, ym, xb, yb, w, wf);
                return;
            }
        }
        self.add_line(xa.clamp(0.0, wf), ya, xb.clamp(0.0, wf), yb, w);
    }

    /// The cell accumulation of one segment with `0 <= x <= W`, `ya <= yb`, weight `w`:
    /// each column piece of the segment adds `dy·(c+1 − x_mid)` to cell `c` and
    /// `dy·(x_mid − c)` to cell `c+1`, so that the prefix sum is the area to its right.
    #[inline]
    fn add_line(&mut self, xa: f64, ya: f64, xb: f64, yb: f64, w: f64) {
        let d = (yb - ya) * w;
        if d == 0.0 {
            return;
        }
        let (xl, xr) = if xa <= xb { (xa, xb) } else { (xb, xa) };
        // x >= 0 here, so truncation is floor (and avoids a libm call).
        let c0 = (xl as i64) as f64;
        if xr <= c0 + 1.0 {
            let c = c0 as i64 as usize;
            let xm = 0.5 * (xl + xr) - c0;
            self.acc[c] += d * (1.0 - xm);
            self.acc[c + 1] += d * xm;
            self.mark(c, c + 2);
            return;
        }
        let inv = d / (xr - xl);
        let c1 = {
            // ceil(xr), exclusive end; xr >= 0.
            let t = xr as i64 as usize;
            if (t as f64) < xr {
                t + 1
            } else {
                t
            }
        };
        let mut c = c0 as i64 as usize;
        self.mark(c, c1 + 1);
        let acc = &mut self.acc;
        while c < c1 {
            let cf = c as f64;
            let a = xl.max(cf);
            let b = xr.min(cf + 1.0);
            let dp = (b - a) * inv;
            let xm = 0.5 * (a + b) - cf;
            acc[c] += dp * (1.0 - xm);
            acc[c + 1] += dp * xm;
            c += 1;
        }
    }

    /// Marks cells `a..b` (half-open, `a < b`) as written.
    #[inline(always)]
    fn mark(&mut self, a: usize, b: usize) {
        let (wa, wb) = (a / 64, (b - 1) / 64);
        if wa == wb && wa >= self.wlo && wa <= self.whi {
            // The common case: a few cells inside the words already in use.
            self.bits[wa] |= (!0u64 << (a % 64)) & (!0u64 >> (63 - (b - 1) % 64));
            return;
        }
        let (la, hb) = (a % 64, (b - 1) % 64);
        if wa == wb {
            self.bits[wa] |= (!0u64 << la) & (!0u64 >> (63 - hb));
        } else {
            self.bits[wa] |= !0u64 << la;
            for word in &mut self.bits[wa + 1..wb] {
                *word = !0;
            }
            self.bits[wb] |= !0u64 >> (63 - hb);
        }
        self.wlo = self.wlo.min(wa);
        self.whi = self.whi.max(wb);
    }

    /// The first written cell at or after `from`, if any.
    #[inline]
    fn next_set(&self, from: usize) -> Option<usize> {
        let mut wi = from / 64;
        if wi > self.whi {
            return None;
        }
        let mut word = self.bits[wi] & (!0u64 << (from % 64));
        while word == 0 {
            wi += 1;
            if wi > self.whi {
                return None;
            }
            word = self.bits[wi];
        }
        Some(wi * 64 + word.trailing_zeros() as usize)
    }

    /// The first unwritten cell at or after `from` (at most the end of word `whi`).
    #[inline]
    fn next_clear(&self, from: usize) -> usize {
        let mut wi = from / 64;
        let mut word = !self.bits[wi] & (!0u64 << (from % 64));
        while word == 0 {
            wi += 1;
            if wi > self.whi {
                return wi * 64;
            }
            word = !self.bits[wi];
        }
        wi * 64 + word.trailing_zeros() as usize
    }

    /// Clears the written-cell bits.
    #[inline]
    fn clear_marks(&mut self) {
        for word in &mut self.bits[self.wlo..=self.whi] {
            *word = 0;
        }
        self.wlo = usize::MAX;
        self.whi = 0;
    }

    /// Ends a row as runs: walks the maximal ranges of written cells left to right, sums
    /// only inside them (returning them to 0), and emits the constant stretches between
    /// them as spans.
    fn finish_runs(&mut self, y: i32, x0: i32, w: usize, f: &mut impl FnMut(CoverageRun<'_>)) {
        let mut sum = 0.0f64;
        // Every cell before `pos` has been summed.
        let mut pos = 0usize;
        let mut from = self.wlo * 64;
        while let Some(a) = self.next_set(from) {
            let b = self.next_clear(a);
            from = b;
            let ga = a.min(w);
            if pos < ga {
                let v = to_cov(sum);
                if v > 0.0 {
                    f(CoverageRun::Span {
                        y,
                        x0: x0 + pos as i32,
                        x1: x0 + ga as i32,
                        cov: v,
                    });
                }
            }
            let cb = b.min(w);
            for i in a..cb {
                sum += self.acc[i];
                self.acc[i] = 0.0;
                self.row[i] = to_cov(sum);
            }
            for i in cb.max(a)..b {
                // Cells W and W+1 (a boundary on the right side): no pixel, only cleared.
                sum += self.acc[i];
                self.acc[i] = 0.0;
            }
            if ga < cb {
                f(CoverageRun::Cells {
                    y,
                    x: x0 + ga as i32,
                    cov: &self.row[ga..cb],
                });
            }
            pos = b;
        }
        self.clear_marks();
        if pos < w {
            let v = to_cov(sum);
            if v > 0.0 {
                f(CoverageRun::Span {
                    y,
                    x0: x0 + pos as i32,
                    x1: x0 + w as i32,
                    cov: v,
                });
            }
        }
    }

    /// Ends a row densely (the original per-pixel form): one prefix sum over every pixel
    /// from the first written cell to the last, then the constant tail up to the clip's
    /// right side when it is non-zero.
    fn finish_dense(&mut self, y: i32, x0: i32, w: usize, f: &mut impl FnMut(i32, i32, &[f32])) {
        let lo = self.next_set(self.wlo * 64).unwrap_or(0);
        let end = self.whi * 64 + 64 - self.bits[self.whi].leading_zeros() as usize;
        let (plo, phi) = (lo.min(w), end.min(w));
        let mut sum = 0.0f64;
        for i in plo..phi {
            sum += self.acc[i];
            self.row[i] = to_cov(sum);
        }
        let mut hi = phi;
        if phi < w {
            let v = to_cov(sum);
            if v > 0.0 {
                self.row[phi..w].fill(v);
                hi = w;
            }
        }
        for a in &mut self.acc[lo..end] {
            *a = 0.0;
        }
        self.clear_marks();
        if plo < hi {
            f(y, x0 + plo as i32, &self.row[plo..hi]);
        }
    }
}

/// Sorts by a strict "less": insertion sort for the short lists of a band (the standard
/// library's sort costs more on a few elements), the standard unstable sort beyond 32
/// elements (so that a row crossed by thousands of edges is not quadratic).
#[inline]
fn insertion_sort_by<T: Copy>(v: &mut [T], less: impl Fn(&T, &T) -> bool) {
    if v.len() > 32 {
        v.sort_unstable_by(|a, b| {
            if less(a, b) {
                std::cmp::Ordering::Less
            } else if less(b, a) {
                std::cmp::Ordering::Greater
            } else {
                std::cmp::Ordering::Equal
            }
        });
        return;
    }
    for i in 1..v.len() {
        if !less(&v[i], &v[i - 1]) {
            continue;
        }
        let cur = v[i];
        let mut j = i;
        while j > 0 && less(&cur, &v[j - 1]) {
            v[j] = v[j - 1];
            j -= 1;
        }
        v[j] = cur;
    }
}
