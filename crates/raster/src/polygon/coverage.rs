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
//! fill rule *before* accumulating, per horizontal band of one sweep over the whole polygon:
//!
//! 1. The plane is cut into bands at every edge's top and bottom y (the sweep's events: the
//!    next one is the lower of the next edge's top and the active edges' lowest bottom),
//!    and a band in which edges cross also at the pixel-row boundaries. Every active edge
//!    spans its band. Sorting the band's edges by x at its top, the walk with the winding sum gives
//!    each edge the winding on its left there.
//! 2. Inside the band the edges cross; the crossings are the pairs whose order inverts
//!    between the band's top and bottom (as in the Bentley–Ottmann sweep). An insertion sort
//!    of the top order by x at the bottom moves each edge left past exactly the edges it
//!    crosses, so it lists them in O(A + k) for A edges and k crossings. At a crossing at
//!    parameter t, the winding on one edge's left gains or loses the other edge's winding,
//!    and nothing else changes for either: so each edge's left winding along the band is
//!    its top value plus its own crossings in t order (bucketed by edge with a counting
//!    sort; the crossings at one t act together, as for edges through one point).
//! 3. From its left winding `l` and winding `w`, an edge is a *boundary* of the fill rule's
//!    inside where exactly one of `l`, `l + w` is inside: weight +1 (entering) or −1
//!    (leaving), else 0. Edges between windings 1 and 2, say, are skipped.
//! 4. Each edge keeps one pending segment (from where its weight last changed, or from the
//!    last pixel-row boundary) and accumulates it into the row's cells when its weight
//!    changes, when it ends, and at every row boundary, after which the finished row is
//!    handed out. The area right of a segment is additive over its pieces, so this sums the
//!    same trapezoids as accumulating piece by piece, with fewer and longer segments.
//! 5. The accumulated row therefore sums, per pixel, the exact area of a union of disjoint
//!    trapezoids, which is the exact inside area whatever the rule and the overlaps.
//!
//! # Cost
//! With n edges, B bands and A_b active edges in band b, k crossings inside the clip's
//! rows and P cells written: O(n log n) for the admission sort, O(Σ_b A_b) for the bands
//! (each x update, near-sorted re-sort and walk is linear, since the list leaves a band in
//! its bottom order and the next band's re-sort only places the admitted edges and breaks
//! ties; a re-sort that would move more than 4·A + 64 elements falls back to an
//! O(A log A) sort), O(k log k) for the crossings (enumeration, bucketing and the per-edge
//! sorts of the few crossings each edge has in a band), and O(P) for the cells. The bands
//! are the distinct snapped event ys and the row boundaries, at most 257 per row (the 1/256
//! grid), so Σ_b A_b ≤ 257 · Σ_e (rows edge e crosses + 1); no term is a product of the
//! crossings and the edges. [`MAX_SWEEP_WORK`] bounds Σ_b A_b: an upper bound on it (every
//! band cut at every row) is counted in O(n log n) before the sweep (only when n·(2n + rows) could exceed it), and a polygon
//! over the limit (for example a wide stroke with dashes much shorter than its width:
//! long edges whose ends lie at a hundred thousand heights) fails at once. The crossings
//! themselves are not limited: they cost O(k log k) where k ≤ Σ_b A_b² / 2.
//!
//! Horizontal clipping splits boundary segments at the clip's left and right sides and
//! clamps the outer parts onto them, which preserves the area to the right of the segment
//! inside the clip exactly.
//!
//! # The row path
//! Where the bound on Σ_b A_b is large, the sweep first tries [`super::row_cover`]: pixel
//! rows whose cells are certified full or empty from a winding count, with this band sweep
//! run only on the runs of cells where the rule's inside can end. It computes all rows
//! before handing any out, and gives up for this sweep (or the limit's error) once its
//! counted work passes the limit or projects past half this sweep's bound.
//!
//! # Guarantee
//! Vertices are snapped to the 1/256 grid exactly as for [`super::polygon_spans`]; the
//! returned value for a pixel is the area of the pixel square inside the snapped polygon
//! (under the fill rule), computed in `f64` and rounded to `f32`. The only errors are `f64`
//! rounding in crossing positions (relative 1e−16 of the coordinates; far below the 1/1024
//! promised for coordinates up to 2^40 px). Coverages of polygons sharing an edge sum to 1
//! along it, because the shared edge is accumulated with opposite weights from the same
//! snapped endpoints.

use super::edge_table::{snap, MAX_SNAPPED, SUBPIXEL};
use super::row_acc::RowAcc;
use super::row_cover::RowCover;
use super::sort::{adaptive_sort_by, insertion_sort_by};
use super::FillRule;
use crate::{geom::MAX_PIXELS, RasterError, Rect};

/// The most edge-band steps (bands × active edges, summed over the bands) one exact
/// coverage sweep may take; beyond it the sweep fails before any output. At this limit a
/// sweep takes on the order of a second.
pub const MAX_SWEEP_WORK: u64 = 1 << 26;

/// Clips up to this many rows count [`CoverageRasterizer::band_work_bound`] on the 1/256
/// grid of their rows (a `u32` per grid step: 16 MiB at the most) instead of sorting.
const GRID_BOUND_MAX_ROWS: f64 = 16384.0;

/// Polygons whose band-sweep bound ([`CoverageRasterizer::band_work_bound`]) is over this
/// try the row path first ([`super::row_cover`]).
const ROW_PATH_MIN_WORK: u64 = 1 << 21;

/// An edge in clip-local pixel-edge coordinates (the clip's top-left pixel square is
/// `[0,1]²`, `y0 < y1`) with its sweep state: its x at the current band's top and bottom,
/// and its pending piece, the part from `py` (where x is `px`) down to the sweep line not
/// yet accumulated, with boundary weight `pw` (+1, −1, or 0: nothing pending).
#[derive(Debug, Clone, Copy)]
pub(super) struct FloatEdge {
    pub(super) x0: f64,
    pub(super) y0: f64,
    pub(super) x1: f64,
    pub(super) y1: f64,
    /// `(x1 − x0) / (y1 − y0)`, formed once per edge.
    pub(super) dxdy: f64,
    xa: f64,
    xb: f64,
    py: f64,
    px: f64,
    pub(super) winding: i32,
    pw: i32,
}

impl FloatEdge {
    /// An edge from `(x0, y0)` down to `(x1, y1)` (`y0 < y1`) with winding `winding`.
    #[inline]
    pub(super) fn new(x0: f64, y0: f64, x1: f64, y1: f64, winding: i32) -> Self {
        FloatEdge {
            x0,
            y0,
            x1,
            y1,
            dxdy: (x1 - x0) / (y1 - y0),
            xa: 0.0,
            xb: 0.0,
            py: 0.0,
            px: 0.0,
            winding,
            pw: 0,
        }
    }

    /// x at `y` (clamped to the edge's ends; exact at them).
    #[inline]
    pub(super) fn x_at(&self, y: f64) -> f64 {
        if y <= self.y0 {
            self.x0
        } else if y >= self.y1 {
            self.x1
        } else {
            self.x0 + (y - self.y0) * self.dxdy
        }
    }

    /// x at `y` for `y > y0` (the sweep line below the edge's top; exact at the bottom).
    #[inline(always)]
    fn x_below(&self, y: f64) -> f64 {
        if y >= self.y1 {
            self.x1
        } else {
            self.x0 + (y - self.y0) * self.dxdy
        }
    }

    /// Accumulates the pending piece down to `y` (in the current row, below the piece's
    /// start) and restarts it there.
    #[inline(always)]
    fn flush(&mut self, y: f64, cells: &mut RowAcc, wf: f64) {
        if self.pw != 0 {
            let x = self.x_below(y);
            cells.add_clipped(self.px, self.py, x, y, self.pw as f64, wf);
            self.py = y;
            self.px = x;
        }
    }
}

impl FloatEdge {
    /// Gives the edge boundary weight `w` from `y` on (in the current row, below its top):
    /// a changed weight accumulates the pending piece down to `y` and starts a new one there.
    #[inline(always)]
    fn set_weight(&mut self, w: i32, y: f64, cells: &mut RowAcc, wf: f64) {
        if self.pw != w {
            self.flush(y, cells, wf);
            if self.pw == 0 {
                self.py = y;
                self.px = self.x_at(y);
            }
            self.pw = w;
        }
    }
}

/// A horizontal edge at clip-local height `y` (not a row boundary) over `lo < x < hi`;
/// crossing it downwards changes the winding by `d`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Flat {
    pub(super) y: f64,
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) d: i32,
}

/// A crossing inside a band: at parameter `t` (of the band's height), between the edges at
/// top-order positions `a` (left at the top) and `b`.
#[derive(Debug, Clone, Copy)]
struct Cut {
    t: f64,
    a: u32,
    b: u32,
}

/// A crossing seen from one of its edges: at parameter `t` the winding sum on the edge's
/// left changes by `d`.
#[derive(Debug, Clone, Copy)]
struct Hit {
    t: f64,
    d: i32,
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

/// A finished row handed to the streaming forms: the band sweep's accumulation row (clip
/// row `j`, `w` pixels), or a row of coverages of the row path (clip row `j`, from column
/// `lo`; every other pixel of the row is 0).
pub(super) enum RowOut<'a> {
    Acc(&'a mut RowAcc, i64, usize),
    Dense(i64, usize, &'a [f32]),
}

/// Streams a row of coverages (pixels `x..` of row `y`) as runs: stretches of coverage 1
/// as [`CoverageRun::Span`], stretches of other non-zero values as [`CoverageRun::Cells`],
/// zeros skipped.
fn emit_runs(y: i32, x: i32, cov: &[f32], f: &mut impl FnMut(CoverageRun<'_>)) {
    let class = |v: f32| (v > 0.0) as u8 + (v >= 1.0) as u8;
    let mut i = 0;
    while i < cov.len() {
        let k = class(cov[i]);
        let mut e = i + 1;
        while e < cov.len() && class(cov[e]) == k {
            e += 1;
        }
        match k {
            2 => f(CoverageRun::Span {
                y,
                x0: x + i as i32,
                x1: x + e as i32,
                cov: 1.0,
            }),
            1 => f(CoverageRun::Cells {
                y,
                x: x + i as i32,
                cov: &cov[i..e],
            }),
            _ => {}
        }
        i = e;
    }
}

/// A reusable exact-area rasterizer: holds the edges, the active list, the crossing scratch and
/// the accumulation row, so that repeated calls allocate nothing once warm.
#[derive(Debug, Default, Clone)]
pub struct CoverageRasterizer {
    /// Every edge that can bound area inside the clip.
    pub(super) edges: Vec<FloatEdge>,
    /// Indices into `edges` by increasing top y.
    pub(super) by_top: Vec<u32>,
    /// The active edges, ordered left to right in the current band.
    active: Vec<FloatEdge>,
    /// The crossings of the current band.
    cuts: Vec<Cut>,
    /// Scratch of the crossing enumeration: top-order positions sorted by x at the bottom.
    perm: Vec<u32>,
    /// `hits[start[i]..start[i + 1]]`: the crossings of the edge at top-order position `i`.
    start: Vec<u32>,
    /// The counting sort's fill cursors.
    fill: Vec<u32>,
    hits: Vec<Hit>,
    /// The active list's other buffer (for the reorder to the bottom order).
    spare: Vec<FloatEdge>,
    /// The distinct event ys of [`CoverageRasterizer::band_work_bound`].
    ys: Vec<f64>,
    /// Its count of event ys per 1/256 grid step, as a prefix sum.
    grid: Vec<u32>,
    /// The horizontal edges strictly inside the clip's rows (for the row path).
    pub(super) flats: Vec<Flat>,
    /// The row path's buffers ([`super::row_cover`]).
    pub(super) rows: RowCover,
    /// The rasterizer of the row path's local sweeps.
    pub(super) inner: Option<Box<CoverageRasterizer>>,
    /// The sweep to use: `None` chooses, `Some(true)` the row path, `Some(false)` the band
    /// sweep (see [`CoverageRasterizer::force_path`]).
    path: Option<bool>,
    /// Work units of the sweeps so far (see [`CoverageRasterizer::work_units`]).
    pub(super) work: u64,
    cells: RowAcc,
}

impl CoverageRasterizer {
    /// A new rasterizer with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fixes the sweep for tests: `Some(true)` the row path (certified rows, local band
    /// sweeps), `Some(false)` the band sweep over the whole polygon, `None` (the default)
    /// chooses by cost. Both give the exact coverage; not a stable interface.
    #[doc(hidden)]
    pub fn force_path(&mut self, rows: Option<bool>) {
        self.path = rows;
    }

    /// The sweeps' work units since this rasterizer was made: per band, one per active edge
    /// and one per crossing found in it. A complexity probe for tests (it grows with
    /// bands × active edges + crossings, never with crossings × edges); not a stable
    /// interface.
    #[doc(hidden)]
    pub fn work_units(&self) -> u64 {
        self.work
    }

    /// The error of a band sweep whose bound on its edge-band steps,
    /// [`CoverageRasterizer::band_work_bound`], is `work`, over [`MAX_SWEEP_WORK`].
    pub(super) fn band_limit_error(&self, work: u64) -> RasterError {
        let n = self.edges.len();
        RasterError::WorkLimit(format!(
            "exact coverage of {n} edges needs up to {work} edge-band steps, over the limit of \
             {MAX_SWEEP_WORK} (many long edges with their vertices at many heights, such \
             as a wide stroke with dashes much shorter than its width: supersample it)"
        ))
    }

    /// An upper bound on the band sweep's bands × active edges (the work outside the
    /// crossings, module docs): `n·(2n + rows + 1)` when that is at most `quick`, else the
    /// count over the distinct event ys, formed in O(n log n): every edge spans at most one
    /// band more than the distinct event ys and row boundaries strictly inside its clipped
    /// y-range.
    pub(super) fn band_work_bound(&mut self, hf: f64, quick: u64) -> u64 {
        let n = self.edges.len() as u64;
        let q = n.saturating_mul(2 * n + hf as u64 + 1);
        if q <= quick {
            return q;
        }
        // Every event y is a multiple of 1/256 (snapped vertices, the clip's rows offset by
        // ½): when the grid of the clip's rows is not larger than a few steps per edge
        // (and not too tall), the distinct ones are counted on it, O(n + 256·rows) with no
        // sort, to the same value.
        if hf <= GRID_BOUND_MAX_ROWS && hf * SUBPIXEL as f64 <= 16.0 * n as f64 {
            return self.band_work_bound_on_grid(hf);
        }
        self.band_work_bound_sorted(hf)
    }

    /// [`CoverageRasterizer::band_work_bound`]'s count over the distinct event ys, sorted.
    fn band_work_bound_sorted(&mut self, hf: f64) -> u64 {
        // The non-integer event ys inside the clip's rows, sorted and distinct (the
        // integer ones are row boundaries, counted apart).
        let ys = &mut self.ys;
        ys.clear();
        for e in &self.edges {
            for y in [e.y0, e.y1] {
                if y > 0.0 && y < hf && y.fract() != 0.0 {
                    ys.push(y);
                }
            }
        }
        ys.sort_unstable_by(f64::total_cmp);
        ys.dedup();
        let mut work = 0u64;
        for e in &self.edges {
            let (lo, hi) = (e.y0.max(0.0), e.y1.min(hf));
            let inner = ys.partition_point(|&y| y < hi) - ys.partition_point(|&y| y <= lo);
            // Integers strictly inside (lo, hi).
            let rows = (hi.ceil() - lo.floor() - 1.0).max(0.0) as u64;
            work += inner as u64 + rows + 1;
        }
        work
    }

    /// [`CoverageRasterizer::band_work_bound`]'s count over the distinct event ys, with the
    /// ys marked on the 1/256 grid of the clip's rows (`hf` at most
    /// [`GRID_BOUND_MAX_ROWS`]) and counted by a prefix sum instead of sorted: for an edge
    /// over `(lo, hi)` the distinct non-integer event ys strictly inside are
    /// `count[256·hi] − count[256·lo + 1]`, `count[k]` those at grid index below `k`.
    fn band_work_bound_on_grid(&mut self, hf: f64) -> u64 {
        let cells = (hf * SUBPIXEL as f64) as usize + 1;
        let count = &mut self.grid;
        count.clear();
        count.resize(cells + 1, 0);
        for e in &self.edges {
            for y in [e.y0, e.y1] {
                if y > 0.0 && y < hf && y.fract() != 0.0 {
                    // Exact: y is a multiple of 1/256 (see `sweep`).
                    count[(y * SUBPIXEL as f64) as usize + 1] = 1;
                }
            }
        }
        for k in 1..count.len() {
            count[k] += count[k - 1];
        }
        let mut work = 0u64;
        for e in &self.edges {
            let (lo, hi) = (e.y0.max(0.0), e.y1.min(hf));
            let (l, h) = (
                (lo * SUBPIXEL as f64) as usize,
                (hi * SUBPIXEL as f64) as usize,
            );
            let inner = count[h].saturating_sub(count[(l + 1).min(h)]);
            let rows = (hi.ceil() - lo.floor() - 1.0).max(0.0) as u64;
            work += inner as u64 + rows + 1;
        }
        work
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
        self.sweep(contours, rule, clip, |out| match out {
            RowOut::Acc(cells, j, w) => cells.finish_runs(y0 + j as i32, x0, w, &mut f),
            RowOut::Dense(j, lo, cov) => emit_runs(y0 + j as i32, x0 + lo as i32, cov, &mut f),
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
        self.sweep(contours, rule, clip, |out| match out {
            RowOut::Acc(cells, j, w) => cells.finish_dense(y0 + j as i32, x0, w, &mut f),
            RowOut::Dense(j, lo, cov) => f(y0 + j as i32, x0 + lo as i32, cov),
        })
    }

    /// The sweep shared by the streaming forms: snaps, collects the edges and the event ys,
    /// and sweeps the bands between consecutive events (module docs), accumulating each
    /// clip-relative row `j` that boundaries cross and then calling `finish(cells, j, w)`,
    /// which must return every cell to 0.
    fn sweep(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut finish: impl FnMut(RowOut<'_>),
    ) -> Result<(), RasterError> {
        let w = clip.width();
        let hf = clip.height() as f64;
        // Local coordinates: u = X/256 − (cx0 − ½), exact in f64 (|X| ≤ 2^48, 8 fraction bits).
        let ox = clip.x0 as f64 - 0.5;
        let oy = clip.y0 as f64 - 0.5;
        let s = 1.0 / SUBPIXEL as f64;
        let wf = w as f64;
        self.edges.clear();
        self.flats.clear();
        // Snap every vertex (checking all of them before any output) and collect the
        // non-horizontal edges of the contours of 3 or more vertices, each closed from its
        // last vertex back to its first, as `edge_table::for_each_edge` walks them.
        let sp = |p: &[f64; 2]| -> Result<(f64, i64), RasterError> {
            let x = snap_fast(p[0])?;
            let y = snap_fast(p[1])?;
            Ok((x as f64 * s - ox, y))
        };
        for c in contours {
            let Some(last) = c.last() else { continue };
            if c.len() < 3 {
                for p in c {
                    sp(p)?;
                }
                continue;
            }
            let mut prev = match sp(last) {
                Ok(v) => v,
                // Report the first bad vertex in order, as `snap_contours` does.
                Err(e) => {
                    for p in c {
                        sp(p)?;
                    }
                    return Err(e);
                }
            };
            for p in c {
                let q = sp(p)?;
                if q.1 == prev.1 {
                    // Horizontal: no winding across a row, but a boundary inside one
                    // (the row path's certificate, `row_cover`).
                    let y = q.1 as f64 * s - oy;
                    let (lo, hi) = if prev.0 <= q.0 {
                        (prev.0, q.0)
                    } else {
                        (q.0, prev.0)
                    };
                    if y > 0.0 && y < hf && y.fract() != 0.0 && hi >= 0.0 && lo < wf && lo < hi {
                        // Crossed downwards, a rightward edge takes 1 from the winding.
                        let d = if q.0 > prev.0 { -1 } else { 1 };
                        self.flats.push(Flat { y, lo, hi, d });
                    }
                } else {
                    let (top, bot, winding) = if q.1 > prev.1 {
                        (prev, q, 1)
                    } else {
                        (q, prev, -1)
                    };
                    let (x0, y0) = (top.0, top.1 as f64 * s - oy);
                    let (x1, y1) = (bot.0, bot.1 as f64 * s - oy);
                    // Edges above or below the clip's rows cover none of them; edges
                    // wholly right of the clip only bound area right of it.
                    if !(y1 <= 0.0 || y0 >= hf || (x0 >= wf && x1 >= wf)) {
                        self.edges.push(FloatEdge::new(x0, y0, x1, y1, winding));
                    }
                }
                prev = q;
            }
        }
        if clip.is_empty() {
            return Ok(());
        }
        if self.edges.len() > u32::MAX as usize {
            return Err(RasterError::OutOfRange(format!(
                "{} polygon edges exceed the rasterizer's u32 edge index",
                self.edges.len()
            )));
        }
        if w > MAX_PIXELS as i64 {
            return Err(RasterError::OutOfRange(format!(
                "coverage clip width {w} exceeds {MAX_PIXELS}"
            )));
        }
        let w = w as usize;
        if self.edges.is_empty() {
            return Ok(());
        }
        let bound = self.band_work_bound(hf, ROW_PATH_MIN_WORK);
        if self.path != Some(false) && (self.path == Some(true) || bound > ROW_PATH_MIN_WORK) {
            // The row path, abandoned (before any output) once it projects to cost more
            // than the band sweep's bound, or more than the limit when that is over it.
            let give_up = if self.path == Some(true) {
                u64::MAX
            } else if bound <= MAX_SWEEP_WORK {
                bound / 2
            } else {
                MAX_SWEEP_WORK
            };
            if self.sweep_rows(rule, w, hf as usize, give_up, &mut finish)? {
                return Ok(());
            }
        }
        if bound > MAX_SWEEP_WORK {
            return Err(self.band_limit_error(bound));
        }
        self.sweep_edges(rule, w, hf, |cells, j, w| finish(RowOut::Acc(cells, j, w)))
    }

    /// The band sweep over the collected `edges` (non-empty, clip-local, `w` pixels wide and
    /// `hf` rows high), accumulating each row `j` that boundaries cross and then calling
    /// `finish(cells, j, w)`, which must return every cell to 0.
    pub(super) fn sweep_edges(
        &mut self,
        rule: FillRule,
        w: usize,
        hf: f64,
        mut finish: impl FnMut(&mut RowAcc, i64, usize),
    ) -> Result<(), RasterError> {
        let wf = w as f64;
        // Admission order: by top y, sorted as indices (the edges are large to move).
        self.by_top.clear();
        self.by_top.extend(0..self.edges.len() as u32);
        {
            let edges = &self.edges;
            insertion_sort_by(&mut self.by_top, |&a, &b| {
                edges[a as usize].y0 < edges[b as usize].y0
            });
        }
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
        let n = self.by_top.len();
        let mut next = 0usize;
        // The lowest bottom y of the active edges: no edge retires before it.
        let mut min_end = f64::INFINITY;
        // The sweep line: the top of the next band.
        let mut ya = self.edges[self.by_top[0] as usize].y0.max(0.0);
        // The row being accumulated: every pending piece starts in it.
        let mut row = floor_i64(ya);
        let mut fin = |cells: &mut RowAcc, row: i64| {
            if cells.wlo <= cells.whi {
                finish(cells, row, w);
            }
        };
        loop {
            self.advance_rows(ya, &mut row, wf, &mut fin);
            // Retire the edges that end here (their last piece ends at `ya`) and admit the
            // edges that start here.
            if ya >= min_end {
                min_end = f64::INFINITY;
                // Compact the list in place; an edge that starts here takes the slot of
                // one that ends here (at a vertex the contour passes through, the two have
                // the same x, so the slot is already in order).
                let mut wi = 0;
                for r in 0..self.active.len() {
                    let a = &mut self.active[r];
                    if a.y1 <= ya {
                        let y1 = a.y1;
                        a.flush(y1, &mut self.cells, wf);
                        match self.by_top.get(next) {
                            Some(&k) if self.edges[k as usize].y0 <= ya => {
                                let mut e = self.edges[k as usize];
                                e.xb = e.x_at(ya);
                                min_end = min_end.min(e.y1);
                                self.active[wi] = e;
                                wi += 1;
                                next += 1;
                            }
                            _ => {}
                        }
                    } else {
                        min_end = min_end.min(a.y1);
                        if wi != r {
                            self.active[wi] = self.active[r];
                        }
                        wi += 1;
                    }
                }
                self.active.truncate(wi);
            }
            let mut next_top = f64::INFINITY;
            while next < n {
                let e = self.edges[self.by_top[next] as usize];
                if e.y0 > ya {
                    next_top = e.y0;
                    break;
                }
                min_end = min_end.min(e.y1);
                // `band` takes an edge's x at the band's top from `xb`, its x at the
                // previous band's bottom: the same y, so the same value.
                let mut e = e;
                e.xb = e.x_at(ya);
                self.active.push(e);
                next += 1;
            }
            if self.active.is_empty() {
                if next == n {
                    break;
                }
                ya = next_top;
                continue;
            }
            // The band down to the next event: an edge's top or bottom, the next row
            // boundary or the clip's bottom. Every active edge spans it.
            let yb = next_top.min(min_end).min(hf);
            let yb = self.band(ya, yb, (row + 1) as f64, rule, wf);
            ya = yb;
            if ya >= hf {
                break;
            }
        }
        self.advance_rows(ya, &mut row, wf, &mut fin);
        for a in &mut self.active {
            a.flush(ya, &mut self.cells, wf);
        }
        fin(&mut self.cells, row);
        debug_assert!(self.cells.acc.iter().all(|&a| a == 0.0));
        Ok(())
    }

    /// Sweeps the band from `ya` down to `yb`, which every active edge spans, or only down
    /// to the row boundary `yr` when the edges cross and `yb` is below it (so that a band
    /// with crossings lies inside one pixel row); returns the band's bottom. Orders the
    /// edges at its top, finds the crossings (pairs whose order inverts between top and
    /// bottom) and gives each edge its boundary weight along the band from the winding sum
    /// on its left, which changes only at its own crossings. Leaves the active list in the
    /// band's bottom order.
    fn band(&mut self, ya: f64, yb: f64, yr: f64, rule: FillRule, wf: f64) -> f64 {
        for a in &mut self.active {
            // x at `ya`: `xb` holds it (the previous band's bottom, or set on admission).
            a.xa = a.xb;
            a.xb = a.x_below(yb);
        }
        // Nearly sorted: the previous band's bottom order, with the admitted edges appended.
        adaptive_sort_by(&mut self.active, |a, b| {
            a.xa < b.xa || (a.xa == b.xa && a.xb < b.xb)
        });
        let mut yb = yb;
        if !self.active.windows(2).any(|p| p[0].xb > p[1].xb) {
            // No crossing: the band may span rows (their boundaries only flush pieces).
            self.work += self.active.len() as u64;
            self.assign(ya, rule, wf);
            return yb;
        }
        if yb > yr {
            yb = yr;
            for a in &mut self.active {
                a.xb = a.x_below(yb);
            }
        }
        // The crossings are the inverted pairs: an insertion sort of the top order by x at
        // the bottom moves each edge left past exactly the edges it crosses, so listing the
        // pairs as it goes costs O(A + crossings), not a test of all A² pairs.
        let n = self.active.len();
        self.cuts.clear();
        self.perm.clear();
        self.perm.extend(0..n as u32);
        for i in 1..n {
            let cur = self.perm[i];
            let q = &self.active[cur as usize];
            let mut j = i;
            while j > 0 {
                let prev = self.perm[j - 1];
                let p = &self.active[prev as usize];
                if p.xb <= q.xb {
                    break;
                }
                let da = q.xa - p.xa;
                let db = p.xb - q.xb;
                let t = da / (da + db);
                if t > 0.0 && t < 1.0 {
                    self.cuts.push(Cut { t, a: prev, b: cur });
                }
                self.perm[j] = prev;
                j -= 1;
            }
            self.perm[j] = cur;
        }
        self.work += (n + self.cuts.len()) as u64;
        if self.cuts.is_empty() && self.perm.iter().enumerate().all(|(i, &p)| p as usize == i) {
            self.assign(ya, rule, wf);
            return yb;
        }
        // Each crossing, as seen from each of its two edges: at `t` the other edge passes
        // to the edge's other side, so the winding sum on the edge's left gains or loses
        // the other edge's winding. Bucketed by edge (a counting sort, O(A + k)).
        self.start.clear();
        self.start.resize(n + 1, 0);
        for c in &self.cuts {
            self.start[c.a as usize + 1] += 1;
            self.start[c.b as usize + 1] += 1;
        }
        for i in 0..n {
            self.start[i + 1] += self.start[i];
        }
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..n]);
        self.hits.clear();
        self.hits.resize(2 * self.cuts.len(), Hit { t: 0.0, d: 0 });
        for c in &self.cuts {
            let (ea, eb) = (c.a as usize, c.b as usize);
            // `a` is left of `b` at the top: `b` moves from `a`'s right to its left.
            let (wa, wb) = (self.active[ea].winding, self.active[eb].winding);
            self.hits[self.fill[ea] as usize] = Hit { t: c.t, d: wb };
            self.fill[ea] += 1;
            self.hits[self.fill[eb] as usize] = Hit { t: c.t, d: -wa };
            self.fill[eb] += 1;
        }
        let mask = rule_mask(rule);
        let mut wind: i64 = 0;
        let cells = &mut self.cells;
        for (i, a) in self.active.iter_mut().enumerate() {
            let left = wind;
            wind += a.winding as i64;
            let w = inside(wind, mask) as i32 - inside(left, mask) as i32;
            a.set_weight(w, ya, cells, wf);
            let hits = &mut self.hits[self.start[i] as usize..self.start[i + 1] as usize];
            if hits.is_empty() {
                continue;
            }
            insertion_sort_by(hits, |p, q| p.t < q.t);
            let mut left = left;
            let mut j = 0;
            while j < hits.len() {
                // All the crossings at one parameter act together (edges through one point).
                let t = hits[j].t;
                while j < hits.len() && hits[j].t == t {
                    left += hits[j].d as i64;
                    j += 1;
                }
                let w = inside(left + a.winding as i64, mask) as i32 - inside(left, mask) as i32;
                a.set_weight(w, ya + (yb - ya) * t, cells, wf);
            }
        }
        // The bottom order, for the next band.
        self.spare.clear();
        self.spare
            .extend(self.perm.iter().map(|&i| self.active[i as usize]));
        std::mem::swap(&mut self.active, &mut self.spare);
        yb
    }

    /// Moves the sweep's row down to the one containing `y`: at every row boundary on the
    /// way, the pending pieces are accumulated up to it and the finished row is handed to
    /// `fin`. With no active edge the empty rows are skipped at once.
    #[inline(always)]
    fn advance_rows(
        &mut self,
        y: f64,
        row: &mut i64,
        wf: f64,
        fin: &mut impl FnMut(&mut RowAcc, i64),
    ) {
        // Most events and crossings fall inside the current row: test that inline.
        if ((*row + 1) as f64) <= y {
            self.advance_rows_to(y, row, wf, fin);
        }
    }

    /// [`CoverageRasterizer::advance_rows`] past at least one row boundary.
    #[inline(never)]
    fn advance_rows_to(
        &mut self,
        y: f64,
        row: &mut i64,
        wf: f64,
        fin: &mut impl FnMut(&mut RowAcc, i64),
    ) {
        while ((*row + 1) as f64) <= y {
            if self.active.is_empty() {
                fin(&mut self.cells, *row);
                *row = floor_i64(y);
                return;
            }
            let rb = (*row + 1) as f64;
            for a in &mut self.active {
                a.flush(rb, &mut self.cells, wf);
            }
            fin(&mut self.cells, *row);
            *row += 1;
        }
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

    /// Gives the active edges, ordered left to right over a crossing-free band that starts
    /// at `y`, their boundary weights: walking with the winding sum, +1 where the fill
    /// rule's inside begins, −1 where it ends, 0 elsewhere.
    #[inline(always)]
    fn assign(&mut self, y: f64, rule: FillRule, wf: f64) {
        let mask = rule_mask(rule);
        let mut wind: i64 = 0;
        let mut was = false;
        for a in &mut self.active {
            wind += a.winding as i64;
            let now = inside(wind, mask);
            a.set_weight(now as i32 - was as i32, y, &mut self.cells, wf);
            was = now;
        }
    }
}

/// The winding sum's inside test as a mask: non-zero tests every bit, even-odd bit 0.
#[inline(always)]
pub(super) fn rule_mask(rule: FillRule) -> i64 {
    let mask: i64 = match rule {
        FillRule::NonZero => !0,
        FillRule::EvenOdd => 1,
    };
    debug_assert!((-3..4).all(|k| ((k & mask) != 0) == rule.is_inside(k)));
    mask
}

/// Whether winding sum `wind` is inside under the rule of `mask` ([`rule_mask`]).
#[inline(always)]
pub(super) fn inside(wind: i64, mask: i64) -> bool {
    wind & mask != 0
}

/// [`snap`] without its libm call: `round(v·256)`, ties away from zero, computed by
/// truncation (`x − trunc(x)` is exact below 2^52) when `|v·256| <= 2^48`; every other value
/// (out of range, NaN, ∞) goes to [`snap`] itself, so the results and errors are the same.
#[inline(always)]
fn snap_fast(v: f64) -> Result<i64, RasterError> {
    let x = v * SUBPIXEL as f64;
    if x.abs() <= MAX_SNAPPED as f64 {
        let i = x as i64;
        let f = x - i as f64;
        Ok(i + (f >= 0.5) as i64 - (f <= -0.5) as i64)
    } else {
        snap(v)
    }
}

/// `floor(v)` for `|v| < 2^62` without a libm call (the conversion truncates toward 0).
#[inline(always)]
pub(super) fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    t - ((t as f64) > v) as i64
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The band bound counted on the 1/256 grid equals the sorted count, on random edges
    /// (ys on the grid, many shared, on row boundaries, reaching past the clip's rows).
    #[test]
    fn grid_band_bound_is_the_sorted_one() {
        let mut rng = Pcg64::seed_from_u64(1024);
        let mut r = CoverageRasterizer::new();
        for case in 0..300 {
            let hf = rng.gen_range(1..40) as f64;
            let grid = |rng: &mut Pcg64| match rng.gen_range(0..3) {
                0 => rng.gen_range(-3..44) as f64,
                1 => rng.gen_range(-30..30) as f64 / 8.0 + hf / 2.0,
                _ => rng.gen_range(-512..(44 * 256)) as f64 / 256.0,
            };
            r.edges.clear();
            for _ in 0..rng.gen_range(1..200) {
                let (a, b) = (grid(&mut rng), grid(&mut rng));
                if a == b || a.max(b) <= 0.0 || a.min(b) >= hf {
                    continue;
                }
                let (x0, x1) = (rng.gen_range(0.0..9.0), rng.gen_range(0.0..9.0));
                r.edges.push(FloatEdge::new(x0, a.min(b), x1, a.max(b), 1));
            }
            assert_eq!(
                r.band_work_bound_on_grid(hf),
                r.band_work_bound_sorted(hf),
                "case {case}"
            );
        }
    }

    /// The libm-free snap is [`snap`]: on ties of every kind (±k/512 are exact halves of the
    /// 1/256 grid), random values at several scales, the range limits and non-finite input.
    #[test]
    fn snap_fast_is_snap() {
        let mut rng = Pcg64::seed_from_u64(256);
        let mut vals: Vec<f64> = (-2000..=2000).map(|k| k as f64 / 512.0).collect();
        for scale in [1.0, 1e3, 1e6, 1e9, 1e12] {
            for _ in 0..2000 {
                vals.push(rng.gen_range(-1.0..1.0) * scale);
            }
        }
        let lim = MAX_SNAPPED as f64 / SUBPIXEL as f64;
        for v in [
            lim,
            -lim,
            lim + 1.0 / 1024.0,
            lim + 1.0 / 256.0,
            2.0 * lim,
            1e300,
        ] {
            vals.push(v);
            vals.push(-v);
        }
        vals.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0]);
        for v in vals {
            assert_eq!(snap_fast(v), snap(v), "{v:e}");
        }
    }
}
