//! The scan-line sweep: polygon edges to the runs of inside pixels, row by row.
//!
//! Algorithm (Foley et al. §3.6; Shirley et al., scan-line polygon fill): snap the vertices
//! and build the edge table for the clip ([`super::edge_table`]); sweep the scanlines of the
//! clip from top to bottom; at each scanline merge the edge-table bucket into the active
//! edge list ([`super::active_edges`]), walk it left to right accumulating winding, emit the
//! runs where the fill rule says "inside", and advance the list to the next scanline
//! (edges whose last scanline this was give their slot to their successor or leave; every
//! other edge takes one DDA step). Each row is read either by the sorted walk or, where
//! many edges cross it, by the dense prefix sums of [`super::active_edges`], chosen before
//! the list is stepped to it by [`ActiveEdgeList::prefers_dense`], so that a dense row never
//! pays for the sort; both give the row's pixels exactly.
//!
//! [`ScanlineFiller`] keeps the table, both lane widths of the list and its scratch buffers
//! between fills, so that repeated fills allocate nothing once warm. It hands out maximal
//! spans ([`ScanlineFiller::for_each_span`], a row at a time with
//! [`ScanlineFiller::for_each_row`]) or, for callers that only store pixels, the unmerged
//! runs between consecutive crossings ([`ScanlineFiller::for_each_run`] into a [`RunSink`]).
//!
//! Invariants: the spans of every entry point are those of the sampling rule of
//! [`crate::polygon_spans`], clipped to the clip rect and sorted by y then x; the sweep
//! visits only the rows some edge covers; the lane width is the one the table chose for
//! the polygon, so no DDA state exceeds its lane.

use super::active_edges::{ActiveEdgeList, Lane};
use super::edge_table::{fill_table, snap_contours, ActiveEdge, EdgeTable, SnappedPoint, NIL};
use super::FillRule;
use crate::{RasterError, Rect, Span};

/// A reusable scan-line polygon filler: holds the edge table, the active edge list and the
/// snapped vertices so that repeated fills allocate nothing once warm.
#[derive(Debug, Default, Clone)]
pub struct ScanlineFiller {
    snapped: Vec<Vec<SnappedPoint>>,
    table: EdgeTable<ActiveEdge>,
    /// The active list in `i64` lanes, for polygons beyond the `i32` bounds.
    ael: ActiveEdgeList<i64>,
    /// The active list in `i32` lanes (see the module documentation for the bounds).
    ael32: ActiveEdgeList<i32>,
    /// The last prepared polygon fits `i32` lanes.
    lanes32: bool,
    /// Per table edge: already put in the list as a successor (its bucket skips it).
    placed: Vec<bool>,
    /// The spans of the current row.
    row: Vec<Span>,
    /// Every vertex of the last prepared polygon lies in the clip's columns (grid x in
    /// `[256·cx0, 256·cx1]`), so every crossing `q` is in `[cx0, cx1]`.
    inside_x: bool,
    /// The row path: `None` chooses per row, `Some(true)` the dense path on every row,
    /// `Some(false)` the sorted path (see [`ScanlineFiller::force_path`]).
    path: Option<bool>,
    /// Rows read by the dense path since the filler was made.
    dense_rows: u64,
}

impl ScanlineFiller {
    /// A new filler with empty buffers.
    pub fn new() -> Self {
        Self::default()
    }

    /// Fixes the row path for tests: `Some(true)` the dense path (winding prefix sums over
    /// the columns) on every row, `Some(false)` the sorted active edge list on every row,
    /// `None` (the default) chooses per row by cost. Both give the same pixels; not a
    /// stable interface.
    #[doc(hidden)]
    pub fn force_path(&mut self, dense: Option<bool>) {
        self.path = dense;
    }

    /// The rows read by the dense path since this filler was made: a probe of the per-row
    /// choice for tests; not a stable interface.
    #[doc(hidden)]
    pub fn dense_rows(&self) -> u64 {
        self.dense_rows
    }

    /// Calls `emit` with every span of the polygon inside `clip`, sorted by y then x.
    /// The sampling rule is that of [`crate::polygon_spans`].
    pub fn for_each_span(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut emit: impl FnMut(Span),
    ) -> Result<(), RasterError> {
        self.for_each_row(contours, rule, clip, |_, spans| {
            for s in spans {
                emit(*s);
            }
        })
    }

    /// Calls `emit(y, spans)` once for every row of the clip that has spans, top to
    /// bottom, with that row's spans sorted by x: the same spans as
    /// [`ScanlineFiller::for_each_span`], a row at a time, so that a caller storing pixels
    /// runs its own loop over a row instead of being called from inside the edge walk.
    pub fn for_each_row(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut emit: impl FnMut(i32, &[Span]),
    ) -> Result<(), RasterError> {
        let Some((ry0, ry1)) = self.prepare(contours, clip)? else {
            return Ok(());
        };
        let (cx0, cx1) = (clip.x0 as i64, clip.x1 as i64);
        let (table, placed, row) = (&self.table, &mut self.placed, &mut self.row);
        let path = self.path;
        self.dense_rows += if self.lanes32 {
            rows_with(
                table,
                placed,
                &mut self.ael32,
                row,
                (ry0, ry1),
                rule,
                (cx0, cx1),
                path,
                &mut emit,
            )
        } else {
            rows_with(
                table,
                placed,
                &mut self.ael,
                row,
                (ry0, ry1),
                rule,
                (cx0, cx1),
                path,
                &mut emit,
            )
        };
        Ok(())
    }

    /// Calls `sink.run(y, x0, x1)` (a closure `FnMut(y, x0, x1)` is a [`RunSink`]) with
    /// runs `[x0, x1)` of row `y` whose union is exactly the
    /// inside pixels of [`ScanlineFiller::for_each_span`]: non-empty, inside `clip`,
    /// disjoint and sorted by y then x, but not necessarily maximal (two runs of a row may
    /// touch). For callers that only store pixels, where touching runs cost nothing extra
    /// and merging them would: the runs come straight from the sorted crossings, with no
    /// span buffer in between.
    pub fn for_each_run(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        rule: FillRule,
        clip: Rect,
        mut sink: impl RunSink,
    ) -> Result<(), RasterError> {
        let Some((ry0, ry1)) = self.prepare(contours, clip)? else {
            return Ok(());
        };
        let (cx0, cx1) = (clip.x0 as i64, clip.x1 as i64);
        let (table, placed) = (&self.table, &mut self.placed);
        let (rows, cols, inside, path) = ((ry0, ry1), (cx0, cx1), self.inside_x, self.path);
        self.dense_rows += if self.lanes32 {
            runs_with(
                table,
                placed,
                &mut self.ael32,
                rows,
                rule,
                cols,
                inside,
                path,
                &mut sink,
            )
        } else {
            runs_with(
                table,
                placed,
                &mut self.ael,
                rows,
                rule,
                cols,
                inside,
                path,
                &mut sink,
            )
        };
        Ok(())
    }
    /// Snaps the vertices and fills the edge table for `clip`; returns the rows to sweep
    /// (`None` when no edge covers a row of the clip). Leaves the active list empty.
    fn prepare(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        clip: Rect,
    ) -> Result<Option<(i64, i64)>, RasterError> {
        snap_contours(contours, &mut self.snapped)?;
        let Some(t) = fill_table(&self.snapped, clip, &mut self.table) else {
            return Ok(None);
        };
        self.lanes32 = t.lanes32;
        self.inside_x = t.inside_x;
        self.placed.clear();
        self.placed.resize(self.table.edges.len(), false);
        if self.lanes32 {
            self.ael32.clear();
        } else {
            self.ael.clear();
        }
        Ok(Some(t.rows))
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

/// A consumer of the runs of [`ScanlineFiller::for_each_run`]. Any `FnMut(y, x0, x1)` is
/// one; a type of its own lets a pixel store mark its `run` `#[inline(always)]`, so that
/// the store is compiled into the sweep's run loop instead of being called per run.
pub trait RunSink {
    /// Takes the run `[x0, x1)` of row `y`.
    fn run(&mut self, y: i32, x0: i32, x1: i32);
}

impl<F: FnMut(i32, i32, i32)> RunSink for F {
    #[inline(always)]
    fn run(&mut self, y: i32, x0: i32, x1: i32) {
        self(y, x0, x1)
    }
}

/// The maximal spans of every row, handed to `emit` a row at a time (the sweep of
/// [`ScanlineFiller::for_each_row`] in lanes of `L`).
#[allow(clippy::too_many_arguments)]
fn rows_with<L: Lane>(
    table: &EdgeTable<ActiveEdge>,
    placed: &mut [bool],
    ael: &mut ActiveEdgeList<L>,
    row: &mut Vec<Span>,
    (ry0, ry1): (i64, i64),
    rule: FillRule,
    (cx0, cx1): (i64, i64),
    path: Option<bool>,
    emit: &mut impl FnMut(i32, &[Span]),
) -> u64 {
    sweep(
        table,
        placed,
        ael,
        (ry0, ry1),
        (cx0, cx1),
        path,
        |ael, y| {
            row.clear();
            let mut push = |s: Span| row.push(s);
            if ael.is_sorted() {
                match rule {
                    FillRule::NonZero => ael.emit_row::<false>(y, cx0, cx1, &mut push),
                    FillRule::EvenOdd => ael.emit_row::<true>(y, cx0, cx1, &mut push),
                }
            } else {
                let mut dense = |a: i64, b: i64| {
                    push(Span {
                        y: y as i32,
                        x0: a as i32,
                        x1: b as i32,
                    })
                };
                match rule {
                    FillRule::NonZero => ael.emit_dense::<false>(cx0, cx1, &mut dense),
                    FillRule::EvenOdd => ael.emit_dense::<true>(cx0, cx1, &mut dense),
                }
            }
            if !row.is_empty() {
                emit(y as i32, row);
            }
        },
    )
}

/// The unmerged runs of every row into `sink` (the sweep of
/// [`ScanlineFiller::for_each_run`] in lanes of `L`). `inside` says every crossing lies in
/// `[cx0, cx1]`, so the runs need no clipping.
#[allow(clippy::too_many_arguments)]
fn runs_with<L: Lane>(
    table: &EdgeTable<ActiveEdge>,
    placed: &mut [bool],
    ael: &mut ActiveEdgeList<L>,
    (ry0, ry1): (i64, i64),
    rule: FillRule,
    (cx0, cx1): (i64, i64),
    inside: bool,
    path: Option<bool>,
    sink: &mut impl RunSink,
) -> u64 {
    let mut run = |a: i64, b: i64, y: i64| sink.run(y as i32, a as i32, b as i32);
    let (rows, cols) = ((ry0, ry1), (cx0, cx1));
    // When every vertex lies in the clip's columns (grid x in `[256·cx0, 256·cx1]`),
    // every crossing does, and so does its first pixel centre at or right of it:
    // `cx0 <= q <= cx1`, and the runs need no clipping. (The dense rows clamp anyway.)
    macro_rules! rows {
        ($eo:literal, $clamp:literal) => {
            sweep(table, placed, ael, rows, cols, path, |ael, y| {
                if ael.is_sorted() {
                    ael.emit_runs::<$eo, $clamp>(cx0, cx1, &mut |a, b| run(a, b, y))
                } else {
                    ael.emit_dense::<$eo>(cx0, cx1, &mut |a, b| run(a, b, y))
                }
            })
        };
    }
    match (rule, inside) {
        (FillRule::NonZero, false) => rows!(false, true),
        (FillRule::NonZero, true) => rows!(false, false),
        (FillRule::EvenOdd, false) => rows!(true, true),
        (FillRule::EvenOdd, true) => rows!(true, false),
    }
}

/// The sweep over rows `ry0..ry1` of a filled edge table: at each row the bucket's edges
/// (those not already placed as successors) are merged into the active list, `row(ael, y)`
/// reads the row (by the sorted walk when the list is sorted, else by the dense path), and
/// the list advances to the next row, kept sorted or not as the next row's path needs:
/// `path` forces it (`Some(true)` dense), else [`ActiveEdgeList::prefers_dense`] chooses.
/// Returns the number of rows read by the dense path.
#[inline(always)]
fn sweep<L: Lane>(
    table: &EdgeTable<ActiveEdge>,
    placed: &mut [bool],
    ael: &mut ActiveEdgeList<L>,
    (ry0, ry1): (i64, i64),
    (cx0, cx1): (i64, i64),
    path: Option<bool>,
    mut row: impl FnMut(&mut ActiveEdgeList<L>, i64),
) -> u64 {
    if path == Some(true) {
        ael.unsorted();
    }
    let mut dense_rows = 0;
    let heads = &table.head[..(ry1 - ry0) as usize];
    for (y, &head) in (ry0..ry1).zip(heads) {
        if head != NIL {
            // The first few edges of a bucket go straight in (most buckets hold one or
            // two: a local minimum of a contour); the rest of a big bucket is sorted and
            // merged in O(n + k log k). Either way the list ends as the stable sort of
            // the listed edges followed by the bucket's.
            let mut it = head;
            let mut direct = 0;
            while it != NIL {
                if !placed[it as usize] {
                    if direct < 4 {
                        ael.insert(&table.edges[it as usize]);
                        direct += 1;
                    } else {
                        ael.queue(table.edges[it as usize]);
                    }
                }
                it = table.next[it as usize];
            }
            ael.merge_incoming();
        }
        dense_rows += !ael.is_sorted() as u64;
        row(ael, y);
        if y + 1 < ry1 {
            let dense = path.unwrap_or_else(|| ael.prefers_dense(cx0, cx1));
            ael.advance(y, &table.edges, placed, !dense);
        }
    }
    dense_rows
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The lane width follows the bounds of the module documentation: `i32` exactly when
    /// every snapped `|x| < 2^30` and the y extent is below `2^23` grid units.
    #[test]
    fn lane_choice_follows_the_bounds() {
        // Written out, not the constants of the module (a moved constant must fail here).
        const LANE32_X: i64 = 1 << 30;
        const LANE32_DY: i64 = 1 << 23;
        let px = |g: i64| g as f64 / 256.0;
        let clip = Rect::new(-10, -10, 10, 10);
        let mut f = ScanlineFiller::new();
        let lanes32 = |f: &mut ScanlineFiller, c: Vec<[f64; 2]>| {
            assert!(f.prepare(&[c], clip).unwrap().is_some());
            f.lanes32
        };
        let y0 = -2560;
        // Wide: a flat edge from x = −a to x = b.
        let wide = |a: i64, b: i64| vec![[px(-a), px(y0)], [px(b), px(y0 + 1)], [0.0, 20.0]];
        assert!(lanes32(&mut f, wide(LANE32_X - 1, LANE32_X - 1)));
        assert!(!lanes32(&mut f, wide(LANE32_X, LANE32_X - 1)));
        assert!(!lanes32(&mut f, wide(LANE32_X - 1, LANE32_X)));
        // Tall: the y extent of all contours.
        let tall = |ext: i64| vec![[px(-2560), px(y0)], [px(2560), px(y0)], [0.0, px(y0 + ext)]];
        assert!(lanes32(&mut f, tall(LANE32_DY - 1)));
        assert!(!lanes32(&mut f, tall(LANE32_DY)));
        let two = [tall(5120), {
            let mut c = tall(5120);
            c[2][1] = px(y0 - (LANE32_DY - 5120));
            c
        }];
        assert!(f.prepare(&two, clip).unwrap().is_some() && !f.lanes32);
        // Huge input takes the i64 lanes.
        assert!(!lanes32(
            &mut f,
            vec![[-1e9, -1e9], [1e9, -1e9], [0.0, 1e9]]
        ));
        assert!(lanes32(
            &mut f,
            vec![[-50.0, -50.0], [50.0, -50.0], [0.0, 50.0]]
        ));
    }
}
