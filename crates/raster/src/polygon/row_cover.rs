//! The row path of the exact-area coverage ([`super::coverage`]): pixel rows whose cells are
//! certified full or empty from a winding count, with the exact band sweep run only on the
//! cells where the fill rule's inside can end.
//!
//! # Method
//! Per pixel row, every edge that crosses it gives one *piece*: the straight segment
//! between its points at the row's top and bottom (or its ends), the x at a row boundary
//! computed once and carried from the row above to the row below, so the pieces form the
//! closed polygon exactly. Difference arrays over the row's cells, filled in O(1) per
//! piece and summed once, give per cell `c`:
//! - `wr`: the winding just below the row's top at `x = c + ½ + ε` (pieces starting at the
//!   top with `x ≤ c + ½`), the cell's *reference point*;
//! - `v`: the winding just below the row's top at `x = c − ε` (pieces starting at the top
//!   with `x < c`);
//! - `p` and `n`: how far the winding can rise and fall inside the cell (kept as `p + n`
//!   and `p − n`, eight updates per piece).
//!
//! A straight path from the reference point to any point inside the cell crosses each
//! piece that meets the closed cell (x-range of the piece meets `[c, c+1]`) at most once
//! and no other piece, and crossing a piece changes the winding by the piece's winding `w`
//! when the path goes from the piece's left (smaller x at the same height) to its right,
//! by `−w` the other way. The reference point's side of the piece's line is fixed, so each
//! piece can only raise the winding (it adds `|w|` to `p`) or only lower it (it adds `|w|`
//! to `n`); a piece starting inside the row, whose line's x at the top is extrapolated,
//! adds to both where that x is within a rounding margin of the reference point, and so
//! does a horizontal edge. The side changes once along the row, at the line's x at the
//! row's top, so `p` and `n` are difference arrays too. The winding inside the cell stays
//! within `[wr − n, wr + p]`: a cell that no piece meets (`p + n = 0`) is inside or
//! outside whole (`wr` decides, either rule), and under non-zero a cell with `wr − n > 0`
//! or `wr + p < 0` is full whatever its pieces do. Only the other cells, the *uncertain*
//! ones, need their area: each maximal run `[a, b)` of them is swept exactly by the band
//! sweep, with the pieces clipped to `a ≤ x ≤ b` and the winding left of the run given by vertical
//! edges on `x = a`: `v` of cell `a` down the whole row, and at every height where a piece
//! crosses `x = a` the change it makes (a piece leaving the left side takes its winding
//! away, one entering adds it). The winding left of `x = a` changes nowhere else inside the
//! row: where a contour's vertex lies left of the run, the edges on both sides of it are
//! both left, so their windings continue or cancel. Pieces right of the run do not affect
//! the winding inside it.
//!
//! Even-odd has no such certificate: every cell that a piece meets is uncertain, and the
//! local sweeps together cost what the band sweep costs (they find the same crossings).
//!
//! # Cost
//! O(n log n) for the admission order, O(Σ_rows (A_row + W)) for the pieces and the
//! arrays (A_row the edges crossing the row, W the clip's width), O(pieces × runs each
//! meets) to clip the pieces to the runs, plus the local sweeps: the band sweep's cost
//! on each run's parts alone. Crossings in certified cells are never visited. The rows
//! are computed before any is handed out, so a sweep over [`super::MAX_SWEEP_WORK`] fails
//! with [`RasterError::WorkLimit`] before any output: the pieces, the cells and each
//! local sweep's edge-band steps and crossings are counted against the limit, and a local
//! sweep is refused before it starts when its own bound would pass it.
//!
//! # Guarantee
//! The certified cells are exact (0 or 1) for the polygon of pieces; the uncertain ones
//! carry the band sweep's guarantee. The polygon of pieces differs from the snapped polygon
//! only by the rounding of its x at row boundaries (relative 1e−16), so the values agree
//! with the band sweep's to far below 1/1024.

use super::coverage::{floor_i64, inside, rule_mask, CoverageRasterizer, Flat, FloatEdge, RowOut};
use super::sort::insertion_sort_by;
use super::FillRule;
use super::MAX_SWEEP_WORK;
use crate::RasterError;

/// One edge's piece in the current row: from `(xt, yt)` down to `(xb, yb)`, meeting cells
/// `c_lo..=c_hi` of the clip.
#[derive(Debug, Clone, Copy)]
struct Piece {
    xt: f64,
    yt: f64,
    xb: f64,
    yb: f64,
    winding: i32,
    c_lo: u32,
    c_hi: u32,
}

/// An edge crossing the current row: its line and where it enters the row, the x at a row
/// boundary carried over from the row above so both rows use the same value.
#[derive(Debug, Clone, Copy)]
struct Live {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
    dxdy: f64,
    yt: f64,
    xt: f64,
    winding: i32,
}

impl Live {
    /// The edge `e` entering the row that starts at `ytop` (`e.y0 < ytop + 1`).
    fn enter(e: &FloatEdge, ytop: f64) -> Self {
        let (yt, xt) = if e.y0 >= ytop {
            (e.y0, e.x0)
        } else {
            (ytop, e.x_at(ytop))
        };
        Live {
            x0: e.x0,
            y0: e.y0,
            x1: e.x1,
            y1: e.y1,
            dxdy: e.dxdy,
            yt,
            xt,
            winding: e.winding,
        }
    }

    /// The point where the edge leaves the row ending at `ybot` (`FloatEdge::x_at`'s value).
    #[inline(always)]
    fn exit(&self, ybot: f64) -> (f64, f64) {
        if self.y1 <= ybot {
            (self.y1, self.x1)
        } else {
            (ybot, self.x0 + (ybot - self.y0) * self.dxdy)
        }
    }
}

/// A maximal run of uncertain cells `a..b` of the row, with the winding `v` just left of
/// `x = a` below the row's top.
#[derive(Debug, Clone, Copy)]
struct Run {
    a: u32,
    b: u32,
    v: i64,
}

/// The working buffers of the row path.
#[derive(Debug, Default, Clone)]
pub(super) struct RowCover {
    /// The edges crossing the current row, copied in admission order: the row loop reads
    /// them in sequence instead of chasing indices into the whole edge list.
    active: Vec<Live>,
    pieces: Vec<Piece>,
    /// Difference arrays over the row's cells (`w + 1` entries, all 0 between rows).
    /// `p + n` and `p − n` per cell (module docs), so one piece costs eight updates.
    tdiff: Vec<i64>,
    ddiff: Vec<i64>,
    wdiff: Vec<i64>,
    vdiff: Vec<i64>,
    runs: Vec<Run>,
    /// Per cell: the first run that ends after it.
    first_run: Vec<u32>,
    /// The parts of the pieces clipped to the runs, with their run, then sorted by run.
    tagged: Vec<(u32, FloatEdge)>,
    parts: Vec<FloatEdge>,
    start: Vec<u32>,
    /// The current row's coverages.
    row: Vec<f32>,
    /// The finished rows: `(row, first column, offset into vals, length)`.
    done: Vec<(i64, u32, u32, u32)>,
    vals: Vec<f32>,
}

/// `ceil(v)` for `|v| < 2^62` without a libm call.
#[inline(always)]
fn ceil_i64(v: f64) -> i64 {
    -floor_i64(-v)
}

impl CoverageRasterizer {
    /// The row path's fixed work: one piece per edge and row it crosses, and the cells of
    /// every row from the first edge's top.
    fn row_work(&self, hf: f64, w: usize) -> u64 {
        let mut top = hf;
        let mut work = 0u64;
        for e in &self.edges {
            let (lo, hi) = (e.y0.max(0.0), e.y1.min(hf));
            top = top.min(lo);
            work += (hi.ceil() - lo.floor()).max(1.0) as u64;
        }
        work + (hf - top.floor()).max(0.0) as u64 * w as u64
    }

    /// The row path (module docs) over the collected edges, `w` × `h` pixels; hands every
    /// row with non-zero coverage to `finish` once all rows are computed and returns true.
    /// Returns false, having handed out nothing, when its work passes [`MAX_SWEEP_WORK`] or
    /// projects to pass `give_up` (its local sweeps' work so far, scaled to all rows, once
    /// a thirty-second of them, and at least 8, are done).
    pub(super) fn sweep_rows(
        &mut self,
        rule: FillRule,
        w: usize,
        h: usize,
        give_up: u64,
        finish: &mut impl FnMut(RowOut<'_>),
    ) -> Result<bool, RasterError> {
        let fixed = self.row_work(h as f64, w);
        if fixed > MAX_SWEEP_WORK.min(give_up) {
            return Ok(false);
        }
        self.by_top.clear();
        self.by_top.extend(0..self.edges.len() as u32);
        {
            let edges = &self.edges;
            insertion_sort_by(&mut self.by_top, |&a, &b| {
                edges[a as usize].y0 < edges[b as usize].y0
            });
        }
        self.flats.sort_unstable_by(|a, b| a.y.total_cmp(&b.y));
        let mut inner = self.inner.take().unwrap_or_default();
        let r = self.rows.cover(
            &self.edges,
            &self.by_top,
            &self.flats,
            rule,
            (w, h),
            &mut inner,
            fixed,
            give_up,
        );
        self.inner = Some(inner);
        let Some(work) = r? else {
            return Ok(false);
        };
        self.work += work;
        let rows = &self.rows;
        for &(j, lo, off, len) in &rows.done {
            finish(RowOut::Dense(
                j,
                lo as usize,
                &rows.vals[off as usize..(off + len) as usize],
            ));
        }
        Ok(true)
    }
}

impl RowCover {
    /// Computes every row of the `w` × `h` clip into `done`/`vals`; returns the work
    /// counted (`fixed` plus the local sweeps' work units), or `None` when it gave up
    /// ([`CoverageRasterizer::sweep_rows`]).
    #[allow(clippy::too_many_arguments)]
    fn cover(
        &mut self,
        edges: &[FloatEdge],
        by_top: &[u32],
        flats: &[Flat],
        rule: FillRule,
        (w, h): (usize, usize),
        inner: &mut CoverageRasterizer,
        fixed: u64,
        give_up: u64,
    ) -> Result<Option<u64>, RasterError> {
        let mask = rule_mask(rule);
        let nonzero = rule == FillRule::NonZero;
        let wf = w as f64;
        let wi = w as i64;
        for d in [
            &mut self.tdiff,
            &mut self.ddiff,
            &mut self.wdiff,
            &mut self.vdiff,
        ] {
            d.clear();
            d.resize(w + 1, 0);
        }
        self.row.clear();
        self.row.resize(w, 0.0);
        self.first_run.clear();
        self.first_run.resize(w, 0);
        self.done.clear();
        self.vals.clear();
        self.active.clear();
        let mut work = fixed;
        let n = by_top.len();
        let mut next = 0usize;
        let mut j = floor_i64(edges[by_top[0] as usize].y0.max(0.0));
        let (first, rows) = (j, h as u64 - j as u64);
        let mut next_flat = 0usize;
        while (j as usize) < h {
            let ytop = j as f64;
            let ybot = ytop + 1.0;
            while next < n && edges[by_top[next] as usize].y0 < ybot {
                self.active
                    .push(Live::enter(&edges[by_top[next] as usize], ytop));
                next += 1;
            }
            // Pieces, and the three difference arrays.
            self.pieces.clear();
            let mut kept = 0;
            for r in 0..self.active.len() {
                let e = &mut self.active[r];
                if e.y1 <= ytop {
                    continue;
                }
                let (yt, xt) = (e.yt, e.xt);
                let (yb, xb) = e.exit(ybot);
                (e.yt, e.xt) = (yb, xb);
                let (winding, dxdy) = (e.winding, e.dxdy);
                if kept != r {
                    self.active[kept] = self.active[r];
                }
                kept += 1;
                // The reference points `c + ½` left of the piece's line at the row's top
                // are the cells `c < s_lo`, those right of it `c ≥ s_hi`.
                let (s_lo, s_hi) = if yt == ytop {
                    let cf = ceil_i64(xt - 0.5);
                    if (0..wi).contains(&cf) {
                        self.wdiff[cf as usize] += winding as i64;
                    } else if cf < 0 {
                        self.wdiff[0] += winding as i64;
                    }
                    let cv = (floor_i64(xt) + 1).max(0);
                    if cv < wi {
                        self.vdiff[cv as usize] += winding as i64;
                    }
                    // `wr` puts its reference point just right of `x = c + ½`, so a piece
                    // through `c + ½` lies left of it: the tie needs no margin.
                    (cf, cf)
                } else {
                    split_below(xt, yt, ytop, dxdy, wi)
                };
                let lo = xt.min(xb);
                let hi = xt.max(xb);
                if hi >= 0.0 && lo <= wf {
                    let c_lo = (ceil_i64(lo) - 1).max(0);
                    let c_hi = floor_i64(hi).min(wi - 1);
                    if c_lo <= c_hi {
                        let s_lo = s_lo.clamp(c_lo, c_hi + 1) as usize;
                        let s_hi = (s_hi.clamp(c_lo, c_hi + 1) as usize).max(s_lo);
                        let (c_lo, c_end) = (c_lo as usize, c_hi as usize + 1);
                        let w = winding as i64;
                        let a = w.abs();
                        self.tdiff[c_lo] += a;
                        self.tdiff[c_end] -= a;
                        self.tdiff[s_lo] += a;
                        self.tdiff[s_hi] -= a;
                        self.ddiff[c_lo] += w;
                        self.ddiff[s_lo] -= w;
                        self.ddiff[s_hi] -= w;
                        self.ddiff[c_end] += w;
                        self.pieces.push(Piece {
                            xt,
                            yt,
                            xb,
                            yb,
                            winding,
                            c_lo: c_lo as u32,
                            c_hi: c_end as u32 - 1,
                        });
                    }
                }
            }
            self.active.truncate(kept);
            // The horizontal edges inside the row bound the cells they pass through.
            while next_flat < flats.len() && flats[next_flat].y < ytop {
                next_flat += 1;
            }
            let row_flats = next_flat;
            while next_flat < flats.len() && flats[next_flat].y < ybot {
                let f = &flats[next_flat];
                let c_lo = (ceil_i64(f.lo) - 1).max(0);
                let c_hi = floor_i64(f.hi).min(wi - 1);
                if c_lo <= c_hi {
                    // It may raise and lower the winding: `p` and `n` both gain `|d|`.
                    let d = 2 * (f.d as i64).abs().max(1);
                    self.tdiff[c_lo as usize] += d;
                    self.tdiff[c_hi as usize + 1] -= d;
                }
                next_flat += 1;
            }
            let row_flats = &flats[row_flats..next_flat];
            if self.active.is_empty() {
                if next == n {
                    break;
                }
                j = j.max(floor_i64(edges[by_top[next] as usize].y0));
                if (j as f64) == ytop {
                    j += 1;
                }
                continue;
            }
            // Certify the cells; collect the runs of uncertain ones.
            self.runs.clear();
            let (mut t, mut d, mut wr, mut v) = (0i64, 0i64, 0i64, 0i64);
            for c in 0..w {
                t += self.tdiff[c];
                d += self.ddiff[c];
                wr += self.wdiff[c];
                v += self.vdiff[c];
                self.tdiff[c] = 0;
                self.ddiff[c] = 0;
                self.wdiff[c] = 0;
                self.vdiff[c] = 0;
                // With p = (t + d) / 2 and n = (t − d) / 2: wr − n > 0 or wr + p < 0.
                self.row[c] = if t == 0 {
                    inside(wr, mask) as u8 as f32
                } else if nonzero && (2 * wr - t + d > 0 || 2 * wr + t + d < 0) {
                    1.0
                } else {
                    match self.runs.last_mut() {
                        Some(run) if run.b as usize == c => run.b += 1,
                        _ => self.runs.push(Run {
                            a: c as u32,
                            b: c as u32 + 1,
                            v,
                        }),
                    }
                    0.0
                };
            }
            self.tdiff[w] = 0;
            self.ddiff[w] = 0;
            if !self.runs.is_empty() {
                match self.cover_runs(rule, ytop, row_flats, inner, work)? {
                    Some(wk) => work = wk,
                    None => return Ok(None),
                }
                let done = (j - first + 1) as u64;
                if done >= 8.max(rows / 32) && (work - fixed).saturating_mul(rows) / done > give_up
                {
                    return Ok(None);
                }
            }
            // Keep the row from its first to its last non-zero pixel.
            if let Some(lo) = self.row.iter().position(|&c| c != 0.0) {
                let hi = self.row.iter().rposition(|&c| c != 0.0).unwrap_or(lo) + 1;
                self.done
                    .push((j, lo as u32, self.vals.len() as u32, (hi - lo) as u32));
                self.vals.extend_from_slice(&self.row[lo..hi]);
            }
            j += 1;
        }
        Ok(Some(work))
    }

    /// Sweeps the current row's runs of uncertain cells exactly (module docs) into `row`;
    /// returns the work so far, or `None` once a local sweep would pass [`MAX_SWEEP_WORK`].
    fn cover_runs(
        &mut self,
        rule: FillRule,
        ytop: f64,
        flats: &[Flat],
        inner: &mut CoverageRasterizer,
        mut work: u64,
    ) -> Result<Option<u64>, RasterError> {
        let w = self.row.len();
        let mut r = 0;
        for c in 0..w {
            while r < self.runs.len() && self.runs[r].b as usize <= c {
                r += 1;
            }
            self.first_run[c] = r as u32;
        }
        self.tagged.clear();
        for p in &self.pieces {
            let mut r = self.first_run[p.c_lo as usize] as usize;
            while r < self.runs.len() && self.runs[r].a <= p.c_hi {
                let run = self.runs[r];
                clip_piece(
                    p,
                    run.a as f64,
                    run.b as f64,
                    ytop,
                    r as u32,
                    &mut self.tagged,
                );
                r += 1;
            }
        }
        // A horizontal edge across a run's left side changes the winding left of it.
        for f in flats {
            let c_lo = (ceil_i64(f.lo) - 1).max(0) as usize;
            if c_lo >= w {
                continue;
            }
            let mut r = self.first_run[c_lo] as usize;
            while r < self.runs.len() && (self.runs[r].a as f64) <= f.hi {
                if (self.runs[r].a as f64) > f.lo {
                    let e = FloatEdge::new(0.0, f.y - ytop, 0.0, 1.0, f.d);
                    self.tagged.push((r as u32, e));
                }
                r += 1;
            }
        }
        // Counting sort of the parts by run.
        let nr = self.runs.len();
        self.start.clear();
        self.start.resize(nr + 1, 0);
        for &(r, _) in &self.tagged {
            self.start[r as usize + 1] += 1;
        }
        for i in 0..nr {
            self.start[i + 1] += self.start[i];
        }
        self.parts.clear();
        self.parts
            .resize(self.tagged.len(), FloatEdge::new(0.0, 0.0, 0.0, 1.0, 0));
        {
            let mut fill: Vec<u32> = self.start[..nr].to_vec();
            for &(r, e) in &self.tagged {
                self.parts[fill[r as usize] as usize] = e;
                fill[r as usize] += 1;
            }
        }
        for (ri, run) in self.runs.iter().enumerate() {
            inner.edges.clear();
            inner.edges.extend_from_slice(
                &self.parts[self.start[ri] as usize..self.start[ri + 1] as usize],
            );
            // The winding left of the run at the row's top, down the whole row.
            let mut v = run.v;
            while v != 0 {
                let s = v.clamp(i32::MIN as i64 + 1, i32::MAX as i64);
                inner
                    .edges
                    .push(FloatEdge::new(0.0, 0.0, 0.0, 1.0, s as i32));
                v -= s;
            }
            let (a, b) = (run.a as usize, run.b as usize);
            if inner.edges.is_empty() {
                continue;
            }
            let left = MAX_SWEEP_WORK.saturating_sub(work);
            let bound = inner.band_work_bound(1.0, left);
            if bound > left {
                return Ok(None);
            }
            let before = inner.work;
            let row = &mut self.row[a..b];
            inner.sweep_edges(rule, b - a, 1.0, |cells, _, bw| {
                cells.finish_runs(0, 0, bw, &mut |run| match run {
                    super::CoverageRun::Cells { x, cov, .. } => {
                        row[x as usize..x as usize + cov.len()].copy_from_slice(cov)
                    }
                    super::CoverageRun::Span { x0, x1, cov, .. } => {
                        row[x0 as usize..x1 as usize].fill(cov)
                    }
                })
            })?;
            work += inner.work - before;
        }
        Ok(Some(work))
    }
}

/// `(s_lo, s_hi)` for a piece that starts at `(xt, yt)` below the row's top `ytop`: the
/// cells whose reference point `(c + ½, ytop)` lies surely left of the piece's line are
/// `c < s_lo`, surely right `c ≥ s_hi`; the line's x at the top is extrapolated, so a
/// margin far above its rounding makes the cells near it count both ways.
fn split_below(xt: f64, yt: f64, ytop: f64, dxdy: f64, wi: i64) -> (i64, i64) {
    let x0 = xt + (ytop - yt) * dxdy;
    if !x0.is_finite() {
        return (0, wi);
    }
    let x0 = x0.clamp(-2.0, wi as f64 + 2.0);
    let tol = 1e-9 * (1.0 + x0.abs() + (xt - x0).abs());
    (ceil_i64(x0 - 0.5 - tol), floor_i64(x0 - 0.5 + tol) + 1)
}

/// Clips piece `p` to the run `xa ≤ x ≤ xb` of the row starting at `ytop`, in the run's
/// local coordinates (`x − xa`, `y − ytop`): the part inside, and where the piece crosses
/// `x = xa`, a vertical edge on it from there to the row's bottom carrying the change of
/// the winding left of the run.
fn clip_piece(p: &Piece, xa: f64, xb: f64, ytop: f64, run: u32, out: &mut Vec<(u32, FloatEdge)>) {
    let y_at = |x: f64| -> f64 {
        let y = p.yt + (x - p.xt) * ((p.yb - p.yt) / (p.xb - p.xt));
        y.clamp(p.yt, p.yb)
    };
    let (mut sx, mut sy, mut ex, mut ey) = (p.xt, p.yt, p.xb, p.yb);
    let (left_t, left_b) = (p.xt < xa, p.xb < xa);
    if left_t != left_b {
        let y = y_at(xa);
        if left_t {
            sx = xa;
            sy = y;
        } else {
            ex = xa;
            ey = y;
        }
        if y < ytop + 1.0 {
            let d = if left_t { -p.winding } else { p.winding };
            out.push((run, FloatEdge::new(0.0, y - ytop, 0.0, 1.0, d)));
        }
    }
    if p.xt > xb {
        sx = xb;
        sy = y_at(xb);
    }
    if p.xb > xb {
        ex = xb;
        ey = y_at(xb);
    }
    if sy < ey {
        out.push((
            run,
            FloatEdge::new(sx - xa, sy - ytop, ex - xa, ey - ytop, p.winding),
        ));
    }
}
