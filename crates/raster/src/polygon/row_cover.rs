//! The row path of the exact-area coverage ([`super::coverage`]): pixel rows whose cells are
//! certified full or empty from a winding count, with the exact band sweep run only on the
//! cells where the fill rule's inside can end.
//!
//! # Method
//! Per pixel row, every edge that crosses it gives one *piece*: the straight segment
//! between its points at the row's top and bottom (or its ends), the x at a row boundary
//! computed once by the same formula for the rows on both sides, so the pieces form the
//! closed polygon exactly. Three difference arrays over the row's cells, filled in O(1)
//! per piece and summed once, give per cell `c`:
//! - `m`: the pieces that meet the closed cell (x-range of the piece meets `[c, c+1]`);
//! - `wr`: the winding just below the row's top at `x = c + ½ + ε` (pieces starting at the
//!   top with `x ≤ c + ½`);
//! - `v`: the winding just below the row's top at `x = c − ε` (pieces starting at the top
//!   with `x < c`).
//!
//! A straight path from the reference point to any point inside the cell crosses each
//! piece that meets the cell at most once and no other piece, and every piece has winding
//! ±1, so the winding inside the cell stays within `wr ± m`. So a cell with `m = 0` is
//! inside or outside whole (`wr` decides, either rule), and under non-zero a cell with
//! `|wr| > m` is full whatever its pieces do. Only the other cells, the *uncertain* ones, need
//! their area: each maximal run `[a, b)` of them is swept exactly by the band sweep, with
//! the pieces clipped to `a ≤ x ≤ b` and the winding left of the run given by vertical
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
    active: Vec<u32>,
    pieces: Vec<Piece>,
    /// Difference arrays over the row's cells (`w + 1` entries, all 0 between rows).
    mdiff: Vec<i64>,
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
        for d in [&mut self.mdiff, &mut self.wdiff, &mut self.vdiff] {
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
                self.active.push(by_top[next]);
                next += 1;
            }
            // Pieces, and the three difference arrays.
            self.pieces.clear();
            let mut kept = 0;
            for r in 0..self.active.len() {
                let k = self.active[r];
                let e = &edges[k as usize];
                if e.y1 <= ytop {
                    continue;
                }
                self.active[kept] = k;
                kept += 1;
                let (yt, xt) = if e.y0 >= ytop {
                    (e.y0, e.x0)
                } else {
                    (ytop, e.x_at(ytop))
                };
                let (yb, xb) = if e.y1 <= ybot {
                    (e.y1, e.x1)
                } else {
                    (ybot, e.x_at(ybot))
                };
                if yt == ytop {
                    let cf = ceil_i64(xt - 0.5).max(0);
                    if cf < wi {
                        self.wdiff[cf as usize] += e.winding as i64;
                    }
                    let cv = (floor_i64(xt) + 1).max(0);
                    if cv < wi {
                        self.vdiff[cv as usize] += e.winding as i64;
                    }
                }
                let (lo, hi) = if xt <= xb { (xt, xb) } else { (xb, xt) };
                if hi >= 0.0 && lo <= wf {
                    let c_lo = (ceil_i64(lo) - 1).max(0);
                    let c_hi = floor_i64(hi).min(wi - 1);
                    if c_lo <= c_hi {
                        self.mdiff[c_lo as usize] += 1;
                        self.mdiff[c_hi as usize + 1] -= 1;
                        self.pieces.push(Piece {
                            xt,
                            yt,
                            xb,
                            yb,
                            winding: e.winding,
                            c_lo: c_lo as u32,
                            c_hi: c_hi as u32,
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
                    self.mdiff[c_lo as usize] += 1;
                    self.mdiff[c_hi as usize + 1] -= 1;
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
            let (mut m, mut wr, mut v) = (0i64, 0i64, 0i64);
            for c in 0..w {
                m += self.mdiff[c];
                wr += self.wdiff[c];
                v += self.vdiff[c];
                self.mdiff[c] = 0;
                self.wdiff[c] = 0;
                self.vdiff[c] = 0;
                self.row[c] = if m == 0 {
                    inside(wr, mask) as u8 as f32
                } else if nonzero && wr.abs() > m {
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
            self.mdiff[w] = 0;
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
