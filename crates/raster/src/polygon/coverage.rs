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
            self.x0 + (y - self.y0) * (self.x1 - self.x0) / (self.y1 - self.y0)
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
    acc: Vec<f64>,
    row: Vec<f32>,
    lo: usize,
    hi: usize,
}

impl CoverageRasterizer {
    /// A new rasterizer with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Calls `f(y, x_start, coverage)` for each row of `clip` that the polygon touches, in
    /// increasing y; `coverage[i]` is the coverage of pixel `(x_start + i, y)`, and every
    /// pixel of the row outside that slice has coverage 0.
    pub fn for_each_row(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut f: impl FnMut(i32, i32, &[f32]),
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
                    winding: e.winding,
                    last_row: b,
                },
            );
        });
        self.acc.clear();
        self.acc.resize(w + 2, 0.0);
        self.row.clear();
        self.row.resize(w, 0.0);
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
                self.lo = usize::MAX;
                self.hi = 0;
                self.row_strip(j as f64, rule, wf);
                if self.lo <= self.hi {
                    let lo = self.lo.min(w);
                    let hi = (self.hi + 1).min(w);
                    let mut sum = 0.0f64;
                    for i in lo..hi {
                        sum += self.acc[i];
                        self.row[i] = sum.clamp(0.0, 1.0) as f32;
                    }
                    // Past the last touched cell the coverage is constant; it is non-zero
                    // where edges right of the clip were dropped.
                    let mut hi = hi;
                    if sum > 1e-9 && hi < w {
                        let v = sum.clamp(0.0, 1.0) as f32;
                        self.row[hi..w].fill(v);
                        hi = w;
                    }
                    for a in &mut self.acc[self.lo..(self.hi + 2).min(w + 2)] {
                        *a = 0.0;
                    }
                    if lo < hi {
                        f(clip.y0 + j as i32, clip.x0 + lo as i32, &self.row[lo..hi]);
                    }
                }
                self.active.retain(|e| e.last_row > j);
            }
        }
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
        self.for_each_row(contours, rule, clip, |y, x, cov| {
            let o = (y - cy0) as usize * w + (x - cx0) as usize;
            out[o..o + cov.len()].copy_from_slice(cov);
        })
    }

    /// Accumulates the exact inside area of the strip `[j, j+1]` into `acc`.
    fn row_strip(&mut self, j: f64, rule: FillRule, wf: f64) {
        let (top, bot) = (j, j + 1.0);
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
            self.ys.sort_unstable_by(f64::total_cmp);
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
            self.band
                .sort_unstable_by(|a, b| a.xa.total_cmp(&b.xa).then(a.xb.total_cmp(&b.xb)));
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
            self.cuts.sort_unstable_by(f64::total_cmp);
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
                sub.sort_unstable_by(|a, b| (a.xa + a.xb).total_cmp(&(b.xa + b.xb)));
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
                self.add_clipped(e.xa, ya, e.xb, yb, w, wf);
                inside = now;
            }
        }
    }

    /// Splits a boundary at x = 0 and x = W and accumulates the clamped pieces.
    fn add_clipped(&mut self, xa: f64, ya: f64, xb: f64, yb: f64, w: f64, wf: f64) {
        for bound in [0.0, wf] {
            if (xa < bound && xb > bound) || (xa > bound && xb < bound) {
                let ym = ya + (yb - ya) * ((bound - xa) / (xb - xa));
                let ym = ym.clamp(ya, yb);
                self.add_clipped(xa, ya, bound, ym, w, wf);
                self.add_clipped(bound, ym, xb, yb, w, wf);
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
        let c0 = xl.floor();
        let acc = &mut self.acc;
        if xr <= c0 + 1.0 {
            let c = c0 as usize;
            let xm = 0.5 * (xl + xr) - c0;
            acc[c] += d * (1.0 - xm);
            acc[c + 1] += d * xm;
            self.lo = self.lo.min(c);
            self.hi = self.hi.max(c + 1);
            return;
        }
        let inv = d / (xr - xl);
        let c1 = xr.ceil() as usize; // exclusive
        let mut c = c0 as usize;
        self.lo = self.lo.min(c);
        self.hi = self.hi.max(c1);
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
}
