//! The active edge list (AEL) and the scan-line sweep that turns edges into spans.
//!
//! Algorithm (Foley et al. §3.6; Shirley et al., scan-line polygon fill): sweep the
//! scanlines of the clip from top to bottom; at each scanline merge the edge-table bucket
//! into the active edge list, keep the list sorted by crossing x (between neighbouring
//! scanlines the order changes only where edges cross), walk it left to right accumulating
//! winding, emit the runs where the fill rule says "inside", drop the edges whose last
//! scanline this was, and step every remaining edge to the next scanline.
//!
//! Exact incremental x. At scanline y (y in pixels, `Y = 256·y` in grid units) an edge from
//! `top` to `bot` (dy = bot.y − top.y > 0, dx = bot.x − top.x) crosses at
//! `x_e = top.x + (Y − top.y)·dx/dy` grid units. The first pixel centre at or right of the
//! crossing is `q = ceil(N / D)` with `N = top.x·dy + (Y − top.y)·dx` and `D = 256·dy`.
//! We keep `q` and the remainder `r = q·D − N ∈ [0, D)`; one scanline down adds `256·dx` to
//! `N`, which we split once per edge as `256·dx = qs·D + rs` (Euclidean, `0 <= rs < D`), so
//! a step is `q += qs; r −= rs; if r < 0 { r += D; q += 1 }` — the integer DDA of
//! Bresenham-style edge walkers, with no accumulated rounding (done without a branch: the
//! sign of `r` is the carry). The initial `N` is formed in `i128` (products of 2^49-unit
//! coordinates) when it does not fit `i64`; the table's edges hold the state in `i64`.
//!
//! Lane width ([`Lane`]). The list keeps the DDA state in `i32` lanes when the polygon is
//! small enough, in `i64` lanes otherwise; both are the same generic code. `i32` is exact
//! when every snapped vertex has `|x| < 2^30` grid units (4 194 304 px) and the vertices'
//! y extent is below `2^23` units (32 768 px), because then, for every edge:
//! - `D = 256·dy <= 2^31 − 256`, and `r`, `rs ∈ [0, D)`, `r − rs ∈ (−D, D)` and
//!   `r − rs + D < D` fit;
//! - `|dx| <= 2^31 − 2`, so `qs = ⌊dx/dy⌋` fits;
//! - every crossing column lies between `⌈x/256⌉` of the edge's endpoints, so
//!   `|q| <= 2^22 + 1`, and the step's `q + qs` (the next crossing or one less, for an
//!   edge stepped to a row it covers) fits. On a retiring row the edges that retire are
//!   stepped too, one row past their last, and the result is discarded: that crossing
//!   lies less than a row beyond the edge's end, so `|q| < 2^22 + 1 + (2^31 − 2)·255/256`
//!   and it fits as well.
//!
//! Both bounds are tight for some edge: a y extent of `2^23` units allows `D = 2^31`; two
//! vertices at `x = ∓2^30` with `dy = 1` give `qs = 2^31`. Larger polygons (the ±1e9 px
//! input the crate accepts) take the `i64` lanes, where every value fits with room.
//!
//! Layout (structure of arrays). The list keeps the crossings `q` in one dense lane array
//! (sorted), the rest of the DDA state (`r`, `D`, `qs`, `rs`) in groups of four edges, lane
//! by lane (edge `i` in lane `i % 4` of group `i / 4`), and the rest of each edge
//! ([`EdgeMeta`]: last row, winding, successor) in a third array, all in list order. The
//! lanes after the last edge, up to the end of its group, are padding: `q` = the lane's
//! maximum and everything else 0, fixed points of the step that sort after every edge. So
//! the DDA step is one branch-free pass over whole groups, which the compiler turns into
//! 4-wide (`i32`) vector arithmetic even on baseline x86-64 (SSE2; no `unsafe`: the groups
//! are plain arrays), with the order check (is any edge now left of its predecessor?) in the
//! same pass. The walk over a row reads only `q` (and, for NonZero, the windings); the list
//! is re-sorted (insertion sort, linear for the few swaps that crossings cause) only when
//! the step found an edge out of order or a bucket was merged in, and rewritten only on the
//! rows where some edge retires (the list tracks the next such row). On those rows every
//! edge is stepped by the same vector pass (a retiring edge's step is discarded),
//! retiring slots take their successors, and a branch-free pass over the neighbouring
//! pairs decides whether to re-sort.
//!
//! Successors. At a vertex that is not a local extremum in y, one edge of the contour ends
//! on row R−1 and the next one starts on row R (R = ⌈y/256⌉, horizontal edges between them
//! cover nothing). The edge table links the first to the second ([`ActiveEdge::succ`]), and
//! when the first retires its slot in the list is taken by the second (already at its first
//! row, next to where the first was): no compaction, no bucket merge, and at most a short
//! re-sort. Buckets then only bring in the edges that start at local minima.
//!
//! Spans from the sorted list, exactly. With the crossings sorted, `q_0 <= q_1 <= …`, the
//! number of edges with `q <= x` is k exactly on `[q_{k−1}, q_k)`. So under EvenOdd the
//! inside pixels are the union of the pairs `[q_{2j}, q_{2j+1})`; under NonZero they are the
//! pairs of consecutive *boundaries*, the edges where the running winding turns zero or
//! non-zero. Which edges are boundaries depends only on the sequence of windings in list
//! order, so their indices are kept until a merge, a sort that moves an edge, or an edge
//! leaving without a successor changes it (a successor has the winding of the edge whose
//! slot it takes); on a simple polygon's rows every edge is one and the crossings are used
//! directly. Empty pairs are skipped and pairs that touch are merged, so the emitted spans
//! are maximal. An odd count (edges right of the clip were dropped) closes the last run at
//! the clip's right side. [`ScanlineFiller::for_each_run`] hands out the same pairs without
//! merging those that touch (disjoint runs, for a caller that only stores pixels).
//!
//! Invariants: pixel `(x, y)` is inside iff the fill rule holds for the winding sum of the
//! covering edges with `q <= x`, i.e. `x_e <= 256·x`; spans are maximal, sorted by x,
//! clipped to the clip rect; no state exceeds its lane (checked by the bounds above, and
//! by `debug_assert`s where the table's `i64` state is narrowed).

use std::fmt::Debug;
use std::ops::{Add, BitAnd, Shr, Sub};

use super::edge_table::{
    ceil_div_rem, div_ceil, div_ceil_i128, floor_div_rem, Edge, EdgeTable, SnappedPoint, NIL,
    SUBPIXEL,
};
use super::FillRule;
use crate::{RasterError, Rect, Span};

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

impl ActiveEdge {
    /// Advances to the next scanline.
    #[inline(always)]
    pub fn step(&mut self) {
        let (q, r) = dda_step(self.q, self.r, self.d, self.qs, self.rs);
        self.q = q;
        self.r = r;
    }
}

/// The integer type of the active list's DDA state: `i32` for polygons within the bounds
/// of the module documentation, `i64` for the rest.
pub trait Lane:
    Copy
    + Ord
    + Default
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + BitAnd<Output = Self>
    + Shr<u32, Output = Self>
{
    /// The lane's bit count minus one: `v >> SIGN` is all ones for negative `v`, else 0.
    const SIGN: u32;
    /// The largest value: the `q` of a padding lane.
    const MAX: Self;
    /// The smallest value.
    const MIN: Self;
    /// Zero.
    const ZERO: Self;
    /// `v` in this lane type; `v` must fit (checked by a debug assertion).
    fn of(v: i64) -> Self;
    /// The value as `i64`.
    fn wide(self) -> i64;
}

impl Lane for i32 {
    const SIGN: u32 = 31;
    const MAX: Self = i32::MAX;
    const MIN: Self = i32::MIN;
    const ZERO: Self = 0;
    #[inline(always)]
    fn of(v: i64) -> Self {
        debug_assert!(i32::try_from(v).is_ok(), "{v} does not fit an i32 lane");
        v as i32
    }
    #[inline(always)]
    fn wide(self) -> i64 {
        self as i64
    }
}

impl Lane for i64 {
    const SIGN: u32 = 63;
    const MAX: Self = i64::MAX;
    const MIN: Self = i64::MIN;
    const ZERO: Self = 0;
    #[inline(always)]
    fn of(v: i64) -> Self {
        v
    }
    #[inline(always)]
    fn wide(self) -> i64 {
        self
    }
}

/// One DDA step without a branch: `q += qs; r −= rs; if r < 0 { r += d; q += 1 }`.
#[inline(always)]
fn dda_step<L: Lane>(q: L, r: L, d: L, qs: L, rs: L) -> (L, L) {
    let r = r - rs;
    // All ones when r < 0 (the carry), else zero.
    let carry = r >> L::SIGN;
    (q + qs - carry, r + (d & carry))
}

/// Edges per [`Group`].
const GROUP: usize = 4;

/// The DDA constants and remainders of [`GROUP`] consecutive edges of the list, lane by
/// lane (a structure of arrays per group, next to the dense `q` array): one group's step is
/// a few vector instructions.
#[derive(Debug, Clone, Copy)]
struct Group<L: Lane> {
    /// DDA remainders; padding 0.
    r: [L; GROUP],
    /// Denominators `D`; padding 0.
    d: [L; GROUP],
    /// Whole-pixel steps; padding 0.
    qs: [L; GROUP],
    /// Remainder steps; padding 0.
    rs: [L; GROUP],
}

impl<L: Lane> Group<L> {
    /// A group of padding lanes (with `q` = [`Lane::MAX`]: fixed points of the step that
    /// sort after every edge).
    const PAD: Self = Self {
        r: [L::ZERO; GROUP],
        d: [L::ZERO; GROUP],
        qs: [L::ZERO; GROUP],
        rs: [L::ZERO; GROUP],
    };
}

/// Steps every lane of `q` and `groups` (`q.len() == GROUP · groups.len()`) by
/// [`dda_step`] and returns whether any `q` is now less than the one before it. Not
/// inlined: as separate arguments the two slices are known not to overlap, so the groups
/// become vector arithmetic with no run-time alias checks.
#[inline(never)]
fn step_groups<L: Lane>(q: &mut [L], groups: &mut [Group<L>]) -> bool {
    let mut prev = L::MIN;
    let mut disorder = [false; GROUP];
    for (q, g) in q.chunks_exact_mut(GROUP).zip(groups) {
        let mut nq = [L::ZERO; GROUP];
        for k in 0..GROUP {
            let (a, b) = dda_step(q[k], g.r[k], g.d[k], g.qs[k], g.rs[k]);
            nq[k] = a;
            g.r[k] = b;
        }
        // Each lane against the one before it (the first against the last of the
        // previous group).
        let before = [prev, nq[0], nq[1], nq[2]];
        for k in 0..GROUP {
            disorder[k] |= nq[k] < before[k];
        }
        q.copy_from_slice(&nq);
        prev = nq[GROUP - 1];
    }
    disorder.iter().any(|&b| b)
}

/// The lanes `(q, r, d, qs, rs)` of one slot.
type Lanes<L> = (L, L, L, L, L);

/// The arrays of an [`ActiveEdgeList`], borrowed together: slot `i` is `q[i]`, lane
/// `i % 4` of `g[i / 4]` and `meta[i]`.
struct Slots<'a, L: Lane> {
    q: &'a mut [L],
    g: &'a mut [Group<L>],
    meta: &'a mut [EdgeMeta],
}

impl<L: Lane> Slots<'_, L> {
    /// The lanes of slot `i`.
    #[inline(always)]
    fn lanes(&self, i: usize) -> Lanes<L> {
        let (g, k) = (&self.g[i / GROUP], i % GROUP);
        (self.q[i], g.r[k], g.d[k], g.qs[k], g.rs[k])
    }

    /// Writes the lanes of slot `i`.
    #[inline(always)]
    fn set_lanes(&mut self, i: usize, (q, r, d, qs, rs): Lanes<L>) {
        self.q[i] = q;
        let (g, k) = (&mut self.g[i / GROUP], i % GROUP);
        g.r[k] = r;
        g.d[k] = d;
        g.qs[k] = qs;
        g.rs[k] = rs;
    }

    /// Moves the lanes and meta of slot `from` to slot `to`.
    #[inline(always)]
    fn move_slot(&mut self, from: usize, to: usize) {
        let l = self.lanes(from);
        self.set_lanes(to, l);
        self.meta[to] = self.meta[from];
    }

    /// Writes edge `e` (narrowed to the lanes) into slot `i`.
    #[inline(always)]
    fn put(&mut self, i: usize, e: &ActiveEdge) {
        self.set_lanes(
            i,
            (L::of(e.q), L::of(e.r), L::of(e.d), L::of(e.qs), L::of(e.rs)),
        );
        self.meta[i] = EdgeMeta::of(e);
    }
}

/// The constant part of an active edge besides its DDA increments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EdgeMeta {
    /// Last scanline covered (inclusive); always a row of the clip, so it fits `i32`.
    pub last: i32,
    /// +1 or −1.
    pub winding: i32,
    /// As [`ActiveEdge::succ`].
    pub succ: u32,
}

impl EdgeMeta {
    /// The meta part of `e` (its last row fits `i32`: it is a row of the clip).
    #[inline(always)]
    fn of(e: &ActiveEdge) -> Self {
        debug_assert!(e.last >= i32::MIN as i64 && e.last <= i32::MAX as i64);
        Self {
            last: e.last as i32,
            winding: e.winding,
            succ: e.succ,
        }
    }
}

/// The active edge list: the edges covering the current scanline, sorted by `q`, as a
/// structure of arrays in lanes of `L` (see the module documentation).
#[derive(Debug, Clone)]
pub struct ActiveEdgeList<L: Lane = i64> {
    /// Crossing columns, sorted ascending, padded with [`Lane::MAX`] to `GROUP · g.len()`.
    q: Vec<L>,
    /// The rest of the DDA state, edge `i` in lane `i % 4` of group `i / 4`; the lanes
    /// after the last edge are padding ([`Group::PAD`]), and there are exactly
    /// `⌈len / 4⌉` groups.
    g: Vec<Group<L>>,
    /// Last row, winding and successor of each edge, in list order; its length is the
    /// number of edges.
    meta: Vec<EdgeMeta>,
    /// The smallest `last` in the list (`i64::MAX` when empty): the next row where an edge
    /// retires.
    next_retire: i64,
    /// Edges being merged in, sorted by `q` before the merge.
    incoming: Vec<ActiveEdge>,
    /// Scratch: the NonZero boundaries of the current row.
    bounds: Vec<L>,
    /// Indices of the NonZero boundary edges in the current order (the first `nb`), valid
    /// while `bidx_valid`; `all_bounds` when every edge is one.
    bidx: Vec<u32>,
    nb: usize,
    bidx_valid: bool,
    all_bounds: bool,
}

impl<L: Lane> Default for ActiveEdgeList<L> {
    fn default() -> Self {
        Self {
            q: Vec::new(),
            g: Vec::new(),
            meta: Vec::new(),
            next_retire: i64::MAX,
            incoming: Vec::new(),
            bounds: Vec::new(),
            bidx: Vec::new(),
            nb: 0,
            bidx_valid: false,
            all_bounds: false,
        }
    }
}

impl<L: Lane> ActiveEdgeList<L> {
    /// An empty list.
    pub fn new() -> Self {
        Self::default()
    }

    /// Empties the list, keeping its allocations.
    pub fn clear(&mut self) {
        self.q.clear();
        self.g.clear();
        self.meta.clear();
        self.incoming.clear();
        self.next_retire = i64::MAX;
        self.bidx_valid = false;
    }

    /// Number of active edges.
    #[inline]
    pub fn len(&self) -> usize {
        self.meta.len()
    }

    /// True when no edge is active.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.meta.is_empty()
    }

    /// The crossing columns at the current scanline, sorted.
    #[inline]
    pub fn crossings(&self) -> &[L] {
        &self.q[..self.meta.len()]
    }

    /// The active edges in list order, as edge records (for tests and traces).
    pub fn edges(&self) -> impl Iterator<Item = ActiveEdge> + '_ {
        self.meta.iter().enumerate().map(|(i, m)| {
            let (g, k) = (&self.g[i / GROUP], i % GROUP);
            ActiveEdge {
                q: self.q[i].wide(),
                r: g.r[k].wide(),
                d: g.d[k].wide(),
                qs: g.qs[k].wide(),
                rs: g.rs[k].wide(),
                last: m.last as i64,
                winding: m.winding,
                succ: m.succ,
            }
        })
    }

    /// Sizes the groups for `n` edges (which must equal the new `meta.len()`) and writes
    /// padding into the lanes after the first `n`.
    fn repad(&mut self, n: usize) {
        self.g.resize(n.div_ceil(GROUP), Group::PAD);
        self.q.resize(self.g.len() * GROUP, L::MAX);
        let p = self.q.len();
        let mut sl = self.slots();
        for i in n..p {
            sl.set_lanes(i, (L::MAX, L::ZERO, L::ZERO, L::ZERO, L::ZERO));
        }
    }

    /// The list's arrays, borrowed once (so that stores into them are known not to
    /// change the vectors' own fields).
    #[inline(always)]
    fn slots(&mut self) -> Slots<'_, L> {
        Slots {
            q: &mut self.q,
            g: &mut self.g,
            meta: &mut self.meta,
        }
    }

    /// The slots `0..=last` of the list's arrays (`last` below their lengths), cut once:
    /// an index `i <= last` into them needs no bounds check (`i / 4 <= last / 4`).
    #[inline(always)]
    fn slots_to(&mut self, last: usize) -> Slots<'_, L> {
        Slots {
            q: &mut self.q[..=last],
            g: &mut self.g[..=last / GROUP],
            meta: &mut self.meta[..=last],
        }
    }

    /// Queues an edge to be merged by [`ActiveEdgeList::merge_incoming`]. Its `last` must
    /// fit in `i32` (rows of a clip always do), its state in `L`.
    #[inline]
    pub fn queue(&mut self, e: ActiveEdge) {
        self.incoming.push(e);
    }

    /// Merges the queued edges into the sorted list: up to four are inserted one by one;
    /// more are sorted by `q` (stable) and merged from the back, so a bucket of k edges
    /// into a list of n costs O(n + k log k), not the O(n·k) of inserting one by one.
    /// Either way the list ends as the stable sort of the listed edges followed by the
    /// queued ones (ties keep the listed edges first and the queue's order).
    #[inline]
    pub fn merge_incoming(&mut self) {
        if !self.incoming.is_empty() {
            self.merge_queue();
        }
    }

    /// Inserts one edge into the sorted list (after the listed edges with the same `q`):
    /// appended, then moved down past the edges with a greater `q`. Its `last` must fit
    /// in `i32`, its state in `L`.
    #[inline(never)]
    pub fn insert(&mut self, e: &ActiveEdge) {
        self.bidx_valid = false;
        self.insert_one(e);
    }

    #[inline(always)]
    fn insert_one(&mut self, e: &ActiveEdge) {
        let n = self.meta.len();
        if n == self.q.len() {
            // No padding lane left: add a group of them (slot n is overwritten below).
            self.q.extend([L::MAX; GROUP]);
            self.g.push(Group::PAD);
        }
        let m = EdgeMeta::of(e);
        self.meta.push(m);
        let eq = L::of(e.q);
        // (`j <= n` in every index below.)
        let mut sl = self.slots_to(n);
        let mut j = n;
        while j > 0 && sl.q[j - 1] > eq {
            sl.move_slot(j - 1, j);
            j -= 1;
        }
        sl.set_lanes(j, (eq, L::of(e.r), L::of(e.d), L::of(e.qs), L::of(e.rs)));
        if j != n {
            sl.meta[j] = m;
        }
        self.next_retire = self.next_retire.min(e.last);
    }

    #[inline(never)]
    fn merge_queue(&mut self) {
        self.bidx_valid = false;
        if self.incoming.len() <= 4 {
            // Most buckets hold one or two edges (a local minimum of a contour): each is
            // appended and moved down past the listed edges with a greater `q` (equal ones
            // stay before it, and queued edges keep their order among themselves).
            for i in 0..self.incoming.len() {
                let e = self.incoming[i];
                self.insert_one(&e);
            }
            self.incoming.clear();
            return;
        }
        // Buckets hold one or two edges at most vertices: an insertion sort skips the
        // general sort's set-up; big buckets take the O(k log k) sort.
        if self.incoming.len() <= 8 {
            let inc = &mut self.incoming;
            for i in 1..inc.len() {
                let cur = inc[i];
                let mut j = i;
                while j > 0 && inc[j - 1].q > cur.q {
                    inc[j] = inc[j - 1];
                    j -= 1;
                }
                inc[j] = cur;
            }
        } else {
            self.incoming.sort_by_key(|e| e.q);
        }
        let n = self.meta.len();
        let k = self.incoming.len();
        let filler = EdgeMeta {
            last: 0,
            winding: 0,
            succ: NIL,
        };
        self.meta.resize(n + k, filler);
        self.repad(n + k);
        let mut sl = Slots {
            q: &mut self.q,
            g: &mut self.g,
            meta: &mut self.meta,
        };
        let mut i = n;
        let mut out = n + k;
        for e in self.incoming.drain(..).rev() {
            let eq = L::of(e.q);
            while i > 0 && sl.q[i - 1] > eq {
                i -= 1;
                out -= 1;
                sl.move_slot(i, out);
            }
            out -= 1;
            sl.put(out, &e);
            self.next_retire = self.next_retire.min(e.last);
        }
    }

    /// Insertion sort by `q` (stable): linear when the list is nearly sorted, as it is
    /// between neighbouring scanlines, where each swap is one crossing of two edges. The
    /// cached NonZero boundaries stay valid when the sequence of windings in list order did
    /// not change (nothing moved, or edges only passed edges of their own winding).
    #[inline(never)]
    pub fn sort(&mut self) {
        let n = self.meta.len();
        let mut sl = self.slots();
        let mut mixed = false;
        let mut i = 0;
        // Each time, the next edge left of its predecessor (the prefix before it is sorted).
        while let Some(p) = sl.q[i..n].windows(2).position(|w| w[1] < w[0]) {
            i += p + 1;
            let cq = sl.q[i];
            // The order changed, and with it the NonZero boundaries if the winding
            // sequence did: only when the moved edge passes one of the other winding.
            if i < 2 || sl.q[i - 2] <= cq {
                // It moves by one place (two edges crossed): a swap.
                let (a, b) = (sl.lanes(i - 1), sl.lanes(i));
                sl.set_lanes(i - 1, b);
                sl.set_lanes(i, a);
                sl.meta.swap(i - 1, i);
                mixed |= sl.meta[i - 1].winding != sl.meta[i].winding;
                continue;
            }
            let (cl, cm) = (sl.lanes(i), sl.meta[i]);
            let mut j = i;
            while j > 0 && sl.q[j - 1] > cq {
                mixed |= sl.meta[j - 1].winding != cm.winding;
                sl.move_slot(j - 1, j);
                j -= 1;
            }
            sl.set_lanes(j, cl);
            sl.meta[j] = cm;
        }
        if mixed {
            self.bidx_valid = false;
        }
    }

    /// Removes the edges whose last scanline is `y` or earlier (keeping the order). Costs
    /// nothing on rows before the next retirement.
    #[inline]
    pub fn retire(&mut self, y: i64) {
        if y >= self.next_retire {
            self.compact(y);
        }
    }

    /// Keeps only the edges with `last > y`, in order, and re-pads the lanes.
    #[inline(never)]
    fn compact(&mut self, y: i64) {
        self.bidx_valid = false;
        let mut k = 0;
        let mut next = i64::MAX;
        let n = self.meta.len();
        let mut sl = self.slots();
        for i in 0..n {
            let last = sl.meta[i].last as i64;
            if last > y {
                sl.move_slot(i, k);
                next = next.min(last);
                k += 1;
            }
        }
        self.shrink(k, n);
        self.next_retire = next;
    }

    /// Steps every edge to the next scanline and restores the order by `q` when a step
    /// made two edges cross.
    #[inline]
    pub fn step(&mut self) {
        if step_groups(&mut self.q, &mut self.g) {
            self.sort();
        }
    }

    /// Moves the list from row `y` to row `y + 1`: steps every edge that covers `y + 1`;
    /// an edge whose last row is `y` is replaced, in its slot, by its successor
    /// ([`ActiveEdge::succ`], from `table`, which starts at `y + 1`), marked in `placed` so
    /// that its bucket does not merge it again, or dropped when it has none. Then restores
    /// the order by `q` if anything moved out of it. At a vertex that is not a local
    /// extremum this costs nothing beyond the step: no compaction, no merge.
    #[inline(always)]
    pub fn advance(&mut self, y: i64, table: &[ActiveEdge], placed: &mut [bool]) {
        if y < self.next_retire {
            self.step();
        } else {
            self.advance_retiring(y, table, placed);
        }
    }

    #[inline(never)]
    fn advance_retiring(&mut self, y: i64, table: &[ActiveEdge], placed: &mut [bool]) {
        let n = self.meta.len();
        // Step every edge (those that retire too, one row past their last: the result is
        // overwritten or dropped, and stays in the lanes, see the module documentation),
        // then give each retiring edge's slot to its successor, in place; only edges
        // without a successor (at a local maximum of their contour) leave the list, by
        // compaction below.
        step_groups(&mut self.q, &mut self.g);
        let mut next = i64::MAX;
        // The first slot whose edge leaves (n when none does).
        let mut first_drop = n;
        let mut sl = self.slots();
        for i in 0..n {
            let m = sl.meta[i];
            if m.last as i64 > y {
                next = next.min(m.last as i64);
            } else if m.succ != NIL {
                let e = table[m.succ as usize];
                debug_assert!(!placed[m.succ as usize]);
                placed[m.succ as usize] = true;
                sl.put(i, &e);
                next = next.min(e.last);
            } else {
                first_drop = first_drop.min(i);
            }
        }
        // A successor has the winding of the edge it replaces (the edge table links only
        // those), so the NonZero boundaries change only when an edge leaves (or, below,
        // when the sort moves one).
        if first_drop < n {
            // Successors start at y + 1, so `last > y` keeps exactly the edges that stay;
            // the slots before the first that leaves stay where they are.
            let mut k = first_drop;
            for i in first_drop + 1..n {
                if sl.meta[i].last as i64 > y {
                    sl.move_slot(i, k);
                    k += 1;
                }
            }
            self.bidx_valid = false;
            self.shrink(k, n);
        }
        self.next_retire = next;
        // Successors start where their predecessors ended, but may pass a neighbour (and
        // the step may have made two edges cross): a branch-free check of every
        // neighbouring pair, then the sort only if one is out of order.
        let q = &self.q[..self.meta.len()];
        let disorder = q
            .iter()
            .zip(q.iter().skip(1))
            .fold(false, |d, (a, b)| d | (b < a));
        if disorder {
            self.sort();
        }
    }

    /// Shrinks the list from `n` edges to its first `k` (which hold the edges kept),
    /// writing padding into the lanes from `k` to the end of its last group.
    #[inline(always)]
    fn shrink(&mut self, k: usize, n: usize) {
        let p = k.div_ceil(GROUP);
        let mut sl = self.slots();
        for i in k..n.min(p * GROUP) {
            sl.set_lanes(i, (L::MAX, L::ZERO, L::ZERO, L::ZERO, L::ZERO));
        }
        self.meta.truncate(k);
        self.q.truncate(p * GROUP);
        self.g.truncate(p);
    }

    /// Emits the maximal inside runs of the current (sorted) list on row `y`, clipped to
    /// `[cx0, cx1)`. `EVEN_ODD` selects the fill rule at compile time.
    #[inline]
    pub fn emit_row<const EVEN_ODD: bool>(
        &mut self,
        y: i64,
        cx0: i64,
        cx1: i64,
        emit: &mut impl FnMut(Span),
    ) {
        let n = self.meta.len();
        // The crossings (EvenOdd, or NonZero when every edge is a boundary) or the NonZero
        // boundaries, gathered into one sorted slice. Which edges are boundaries depends
        // only on the order of the windings, so it is found again only after the list
        // changed (a merge, retirement or re-sort).
        if !EVEN_ODD && !self.bidx_valid {
            self.find_boundaries();
        }
        if self.bounds.len() < n {
            self.bounds.resize(n, L::ZERO);
        }
        let m = if EVEN_ODD || self.all_bounds {
            self.bounds[..n].copy_from_slice(&self.q[..n]);
            n
        } else {
            for j in 0..self.nb {
                self.bounds[j] = self.q[self.bidx[j] as usize];
            }
            self.nb
        };
        emit_pairs(&self.bounds[..m], y as i32, cx0, cx1, emit);
    }

    /// Emits the inside pixels of the current (sorted) list, clipped to `[cx0, cx1)`, as
    /// the runs between consecutive crossings (EvenOdd) or boundaries (NonZero) without
    /// merging those that touch: `emit(x0, x1)` with `x0 < x1`, disjoint and sorted.
    #[inline(always)]
    pub fn emit_runs<const EVEN_ODD: bool, const CLAMP: bool>(
        &mut self,
        cx0: i64,
        cx1: i64,
        emit: &mut impl FnMut(i64, i64),
    ) {
        // Without `CLAMP` the caller guarantees every crossing lies in `[cx0, cx1]`, so
        // the pairs need no clipping (an odd last crossing is clipped either way).
        let clip = |a: L, e: L| {
            let (a, e) = (a.wide(), e.wide());
            if CLAMP {
                (a.max(cx0), e.min(cx1))
            } else {
                debug_assert!(cx0 <= a && a <= cx1 && cx0 <= e && e <= cx1);
                (a, e)
            }
        };
        if !EVEN_ODD && !self.bidx_valid {
            self.find_boundaries();
        }
        let n = self.meta.len();
        if EVEN_ODD || self.all_bounds {
            let mut pairs = self.q[..n].chunks_exact(2);
            for p in &mut pairs {
                let (a, e) = clip(p[0], p[1]);
                if a < e {
                    emit(a, e);
                }
            }
            if let [a] = *pairs.remainder() {
                let a = a.wide().max(cx0);
                if a < cx1 {
                    emit(a, cx1);
                }
            }
        } else {
            let q: &[L] = &self.q[..n];
            let q = |i: u32| q[i as usize];
            let mut pairs = self.bidx[..self.nb].chunks_exact(2);
            for p in &mut pairs {
                let (a, e) = clip(q(p[0]), q(p[1]));
                if a < e {
                    emit(a, e);
                }
            }
            if let [i] = *pairs.remainder() {
                let a = q(i).wide().max(cx0);
                if a < cx1 {
                    emit(a, cx1);
                }
            }
        }
    }

    /// The NonZero boundaries of the current order: the edges where the running winding
    /// turns zero or non-zero.
    #[inline(never)]
    fn find_boundaries(&mut self) {
        // Every index is written at the current count, which advances only at a boundary:
        // no branch per edge.
        let n = self.meta.len();
        if self.bidx.len() < n {
            grow(&mut self.bidx, n);
        }
        let b = &mut self.bidx[..n];
        let mut k = 0;
        let mut wind: i64 = 0;
        for (i, m) in self.meta.iter().enumerate() {
            let w0 = wind;
            wind += m.winding as i64;
            b[k] = i as u32;
            k += ((w0 == 0) != (wind == 0)) as usize;
        }
        self.nb = k;
        self.all_bounds = k == n;
        self.bidx_valid = true;
    }
}

/// Grows `v` to `n` entries (zeros): out of line, so that a caller whose buffer is
/// already big enough (every row once warm) saves no registers for it.
#[cold]
#[inline(never)]
fn grow(v: &mut Vec<u32>, n: usize) {
    v.resize(n, 0);
}

/// Emits the runs `[b_0, b_1), [b_2, b_3), …` (an odd last `b` runs to `cx1`), clipped to
/// `[cx0, cx1)`, merging runs that touch and skipping empty ones. `b` must be sorted.
///
/// Runs are merged on the unclipped values (a run ending where the next begins, or an empty
/// run between two that touch it), then clipped: the same result as clipping first and
/// merging after, with a single call of `emit`.
#[inline(always)]
fn emit_pairs<L: Lane>(b: &[L], y: i32, cx0: i64, cx1: i64, emit: &mut impl FnMut(Span)) {
    let n = b.len();
    // b_k, with b_n standing for the clip's right side (read only when n is odd).
    let at = |k: usize| if k < n { b[k].wide() } else { cx1 };
    let mut k = 0;
    while k < n {
        let a = b[k].wide();
        let mut e = at(k + 1);
        k += 2;
        while k < n && b[k].wide() == e {
            e = at(k + 1);
            k += 2;
        }
        let (a, e) = (a.max(cx0), e.min(cx1));
        if a < e {
            emit(Span {
                y,
                x0: a as i32,
                x1: e as i32,
            });
        }
    }
}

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
        if self.lanes32 {
            rows_with(
                table,
                placed,
                &mut self.ael32,
                row,
                (ry0, ry1),
                rule,
                (cx0, cx1),
                &mut emit,
            );
        } else {
            rows_with(
                table,
                placed,
                &mut self.ael,
                row,
                (ry0, ry1),
                rule,
                (cx0, cx1),
                &mut emit,
            );
        }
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
        let (rows, cols, inside) = ((ry0, ry1), (cx0, cx1), self.inside_x);
        if self.lanes32 {
            runs_with(
                table,
                placed,
                &mut self.ael32,
                rows,
                rule,
                cols,
                inside,
                &mut sink,
            );
        } else {
            runs_with(
                table,
                placed,
                &mut self.ael,
                rows,
                rule,
                cols,
                inside,
                &mut sink,
            );
        }
        Ok(())
    }

    /// Snaps the vertices and fills the edge table for `clip`; returns the rows to sweep
    /// (`None` when no edge covers a row of the clip). Leaves the active list empty.
    fn prepare(
        &mut self,
        contours: &[Vec<[f64; 2]>],
        clip: Rect,
    ) -> Result<Option<(i64, i64)>, RasterError> {
        super::edge_table::snap_contours(contours, &mut self.snapped)?;
        if clip.is_empty() {
            return Ok(None);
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
        for c in self.snapped.iter().filter(|c| c.len() >= 3) {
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
            return Ok(None);
        }
        // The `i32` lane bounds of the module documentation (every edge's `dy` is at most
        // the vertices' y extent, its `|dx|` at most `xmax − xmin`).
        self.lanes32 = xmin > -LANE32_X && xmax < LANE32_X && gymax - gymin < LANE32_DY;
        // (Exact on the right, where `q <= cx1` iff `x_e <= 256·cx1`; conservative on the
        // left, where `q >= cx0` already iff `x_e > 256·(cx0 − 1)`.)
        self.inside_x = xmin >= cx0 * SUBPIXEL && xmax <= cx1 * SUBPIXEL;
        self.table.reset(ry0, (ry1 - ry0) as usize);
        // Grid x of the last pixel centre inside the clip and of the first.
        let right_limit = (cx1 - 1) * SUBPIXEL;
        let left_limit = cx0 * SUBPIXEL;
        let table = &mut self.table;
        let lanes32 = self.lanes32;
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
        for c in self.snapped.iter().filter(|c| c.len() >= 3) {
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
        self.placed.clear();
        self.placed.resize(table.edges.len(), false);
        if self.lanes32 {
            self.ael32.clear();
        } else {
            self.ael.clear();
        }
        Ok(Some((ry0, ry1)))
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

/// `i32` lanes hold the DDA state exactly when every snapped `|x|` is below this (grid
/// units; 4 194 304 px) ...
pub const LANE32_X: i64 = 1 << 30;
/// ... and the snapped vertices' y extent is below this (grid units; 32 768 px).
pub const LANE32_DY: i64 = 1 << 23;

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
    emit: &mut impl FnMut(i32, &[Span]),
) {
    sweep(table, placed, ael, ry0, ry1, |ael, y| {
        row.clear();
        let mut push = |s: Span| row.push(s);
        match rule {
            FillRule::NonZero => ael.emit_row::<false>(y, cx0, cx1, &mut push),
            FillRule::EvenOdd => ael.emit_row::<true>(y, cx0, cx1, &mut push),
        }
        if !row.is_empty() {
            emit(y as i32, row);
        }
    });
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
    sink: &mut impl RunSink,
) {
    let mut run = |a: i64, b: i64, y: i64| sink.run(y as i32, a as i32, b as i32);
    // When every vertex lies in the clip's columns (grid x in `[256·cx0, 256·cx1]`),
    // every crossing does, and so does its first pixel centre at or right of it:
    // `cx0 <= q <= cx1`, and the runs need no clipping.
    match (rule, inside) {
        (FillRule::NonZero, false) => sweep(table, placed, ael, ry0, ry1, |ael, y| {
            ael.emit_runs::<false, true>(cx0, cx1, &mut |a, b| run(a, b, y))
        }),
        (FillRule::NonZero, true) => sweep(table, placed, ael, ry0, ry1, |ael, y| {
            ael.emit_runs::<false, false>(cx0, cx1, &mut |a, b| run(a, b, y))
        }),
        (FillRule::EvenOdd, false) => sweep(table, placed, ael, ry0, ry1, |ael, y| {
            ael.emit_runs::<true, true>(cx0, cx1, &mut |a, b| run(a, b, y))
        }),
        (FillRule::EvenOdd, true) => sweep(table, placed, ael, ry0, ry1, |ael, y| {
            ael.emit_runs::<true, false>(cx0, cx1, &mut |a, b| run(a, b, y))
        }),
    }
}

/// The sweep over rows `ry0..ry1` of a filled edge table: at each row the bucket's edges
/// (those not already placed as successors) are merged into the active list, `row(ael, y)`
/// reads the row, and the list advances to the next row.
#[inline(always)]
fn sweep<L: Lane>(
    table: &EdgeTable<ActiveEdge>,
    placed: &mut [bool],
    ael: &mut ActiveEdgeList<L>,
    ry0: i64,
    ry1: i64,
    mut row: impl FnMut(&mut ActiveEdgeList<L>, i64),
) {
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
        row(ael, y);
        if y + 1 < ry1 {
            ael.advance(y, &table.edges, placed);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn random_edge(rng: &mut Pcg64, y: i64) -> ActiveEdge {
        let d = rng.gen_range(1..2000i64);
        ActiveEdge {
            q: rng.gen_range(-6..10),
            r: rng.gen_range(0..d),
            d,
            qs: rng.gen_range(-4..5),
            rs: rng.gen_range(0..d),
            last: rng.gen_range(y..y + 3),
            winding: if rng.gen() { 1 } else { -1 },
            succ: NIL,
        }
    }

    /// The runs of one row by the definition: pixel x is inside when the fill rule holds
    /// for the winding sum of the edges with `q <= x`; maximal runs of inside pixels of
    /// `[cx0, cx1)`.
    fn runs_by_definition(
        edges: &[ActiveEdge],
        even_odd: bool,
        y: i32,
        cx0: i64,
        cx1: i64,
    ) -> Vec<Span> {
        let mut out: Vec<Span> = Vec::new();
        for x in cx0..cx1 {
            let (mut w, mut c) = (0i64, 0i64);
            for e in edges.iter().filter(|e| e.q <= x) {
                w += e.winding as i64;
                c += 1;
            }
            let inside = if even_odd { c & 1 != 0 } else { w != 0 };
            if !inside {
                continue;
            }
            match out.last_mut() {
                Some(s) if s.x1 as i64 == x => s.x1 += 1,
                _ => out.push(Span {
                    y,
                    x0: x as i32,
                    x1: x as i32 + 1,
                }),
            }
        }
        out
    }

    /// Row walk, merge, retirement, DDA step and re-sort against the definitions, on
    /// random lists with many equal `q` (ties), odd counts, edges crossing between rows and
    /// edges retiring at the row, in both lane widths.
    #[test]
    fn row_pass_matches_definitions() {
        row_pass_in_lanes::<i64>();
        row_pass_in_lanes::<i32>();
    }

    fn row_pass_in_lanes<L: Lane>() {
        let mut rng = Pcg64::seed_from_u64(31);
        for case in 0..20_000 {
            let y = 5i64;
            let n = rng.gen_range(0..12);
            let k = rng.gen_range(0..5);
            let old: Vec<ActiveEdge> = {
                let mut v: Vec<ActiveEdge> = (0..n).map(|_| random_edge(&mut rng, y)).collect();
                v.sort_by_key(|e| e.q);
                v
            };
            let new: Vec<ActiveEdge> = (0..k).map(|_| random_edge(&mut rng, y)).collect();
            let mut ael = ActiveEdgeList::<L>::new();
            for e in &old {
                ael.queue(*e);
            }
            ael.merge_incoming();
            for e in &new {
                ael.queue(*e);
            }
            ael.merge_incoming();
            // Merged = stable sort of the old list followed by the new edges.
            let mut want: Vec<ActiveEdge> = old.iter().chain(&new).copied().collect();
            want.sort_by_key(|e| e.q);
            assert_eq!(ael.edges().collect::<Vec<_>>(), want, "merge, case {case}");

            let (cx0, cx1) = (rng.gen_range(-8..3), rng.gen_range(3..12));
            for even_odd in [false, true] {
                let mut got = Vec::new();
                let mut push = |s: Span| got.push(s);
                if even_odd {
                    ael.emit_row::<true>(y, cx0, cx1, &mut push);
                } else {
                    ael.emit_row::<false>(y, cx0, cx1, &mut push);
                }
                let def = runs_by_definition(&want, even_odd, y as i32, cx0, cx1);
                assert_eq!(got, def, "case {case}, even_odd {even_odd}");
            }

            ael.retire(y);
            ael.step();
            let mut stepped: Vec<ActiveEdge> = want
                .iter()
                .filter(|e| e.last > y)
                .map(|e| {
                    // The DDA step with the branch, as the module documentation states it.
                    let mut e = *e;
                    e.q += e.qs;
                    e.r -= e.rs;
                    if e.r < 0 {
                        e.r += e.d;
                        e.q += 1;
                    }
                    e
                })
                .collect();
            stepped.sort_by_key(|e| e.q);
            assert_eq!(
                ael.edges().collect::<Vec<_>>(),
                stepped,
                "step, case {case}"
            );
            assert!(ael.crossings().windows(2).all(|w| w[0] <= w[1]));
            // The row after: the NonZero boundaries cached for the first row are reused
            // when the step kept the order and found again when it did not.
            for even_odd in [false, true] {
                let mut got = Vec::new();
                let mut push = |s: Span| got.push(s);
                if even_odd {
                    ael.emit_row::<true>(y + 1, cx0, cx1, &mut push);
                } else {
                    ael.emit_row::<false>(y + 1, cx0, cx1, &mut push);
                }
                let def = runs_by_definition(&stepped, even_odd, y as i32 + 1, cx0, cx1);
                assert_eq!(got, def, "next row, case {case}, even_odd {even_odd}");
            }
        }
    }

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

    /// A bucket of many edges merges in O(n + k log k) and stays sorted.
    #[test]
    fn large_bucket_merges_sorted() {
        let mut rng = Pcg64::seed_from_u64(5);
        let mut ael = ActiveEdgeList::<i64>::new();
        for _ in 0..3 {
            for _ in 0..5000 {
                let mut e = random_edge(&mut rng, 0);
                e.q = rng.gen_range(-1_000_000..1_000_000);
                ael.queue(e);
            }
            ael.merge_incoming();
            assert!(ael.crossings().windows(2).all(|w| w[0] <= w[1]));
        }
        assert_eq!(ael.len(), 15_000);
    }
}
