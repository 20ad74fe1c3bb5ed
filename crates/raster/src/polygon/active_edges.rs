//! The active edge list (AEL) of the scan-line fill: the edges covering the current
//! scanline, kept sorted by the x where each crosses it, stepped from one scanline to the
//! next by an exact integer DDA, and read left to right into the runs the fill rule calls
//! inside (Foley et al. §3.6; Shirley et al., scan-line polygon fill). The sweep that
//! merges edge-table buckets into it row by row is [`super::scanline`]; its edge records
//! ([`ActiveEdge`]) come from [`super::edge_table`].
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
//! Dense rows, without a sort. A row crossed by many edges that cross each other between
//! rows would spend most of its time re-sorting. [`ActiveEdgeList::emit_dense`] reads the
//! row from the list in any order instead: each edge adds its winding at column `q`
//! (clamped to the clip) of a difference array over the columns the crossings span, and the
//! prefix sum is the winding sum of the edges with `q <= x` at every column `x`, the same
//! test on the same exact `q` as the sorted walk: O(n + width) per row. On such rows
//! ([`ActiveEdgeList::advance`] with `keep_sorted` false) merges append, the step does not
//! check the order, and an edge that leaves takes the list's last edge into its slot; the
//! next sorted row sorts the list once. [`ActiveEdgeList::prefers_dense`] is the per-row
//! cost estimate the sweep uses to choose; as it takes a dense row only where the crossings
//! span at most `n·⌈log2 n⌉` columns, the difference array stays within a small multiple
//! of the edges (and within the clip's width).
//!
//! Invariants: pixel `(x, y)` is inside iff the fill rule holds for the winding sum of the
//! covering edges with `q <= x`, i.e. `x_e <= 256·x`; spans are maximal, sorted by x,
//! clipped to the clip rect; no state exceeds its lane (checked by the bounds above, and
//! by `debug_assert`s where the table's `i64` state is narrowed).

use std::fmt::Debug;
use std::ops::{Add, BitAnd, Shr, Sub};

use super::edge_table::{ActiveEdge, NIL};
use crate::Span;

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

/// Below this many active edges a row always takes the sorted path: sorting them costs
/// next to nothing ([`ActiveEdgeList::prefers_dense`]).
pub const DENSE_MIN_EDGES: usize = 32;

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
    /// Scanlines left on which [`ActiveEdgeList::sort`] goes straight to the full sort
    /// (set when a scanline needed it: its neighbours usually have as many crossings).
    heavy: u8,
    /// Scratch of the full sort.
    scratch: Vec<(Lanes<L>, EdgeMeta)>,
    /// The list is in order of `q` (the sorted path); false after a step or merge of the
    /// dense path, which leaves the order as it falls.
    sorted: bool,
    /// The dense path's per-column winding changes, all 0 between rows.
    deltas: Vec<i32>,
    /// The width of the clamped crossing range of the last dense row.
    range: i64,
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
            heavy: 0,
            scratch: Vec::new(),
            sorted: true,
            deltas: Vec::new(),
            range: 0,
        }
    }
}

impl<L: Lane> ActiveEdgeList<L> {
    /// Empties the list, keeping its allocations.
    pub fn clear(&mut self) {
        self.q.clear();
        self.g.clear();
        self.meta.clear();
        self.incoming.clear();
        self.next_retire = i64::MAX;
        self.bidx_valid = false;
        self.heavy = 0;
        self.sorted = true;
    }

    /// Whether the list is in order of `q`: rows read with [`ActiveEdgeList::emit_row`] and
    /// [`ActiveEdgeList::emit_runs`] need it; [`ActiveEdgeList::emit_dense`] does not.
    #[inline(always)]
    pub fn is_sorted(&self) -> bool {
        self.sorted
    }

    /// Lets the (empty or just cleared) list take edges in any order from now on: merges
    /// append, and the next [`ActiveEdgeList::advance`] asked to keep it sorted sorts it.
    pub fn unsorted(&mut self) {
        self.sorted = false;
        self.bidx_valid = false;
    }

    /// The cost estimate that chooses the path of the next row: the dense path when the
    /// list holds at least [`DENSE_MIN_EDGES`] edges and a sort of them,
    /// `n·⌈log2 n⌉`, would cost at least the width of the columns their crossings span
    /// in `[cx0, cx1]` (on the last row). Both paths give the same pixels; the estimate
    /// only keeps each where it is cheap: the dense row costs `O(n + width)`, a sorted row
    /// `O(n)` without crossings and up to `O(n log n)` with many.
    pub fn prefers_dense(&self, cx0: i64, cx1: i64) -> bool {
        let n = self.meta.len();
        if n < DENSE_MIN_EDGES {
            return false;
        }
        let range = if self.sorted {
            let c = |q: L| q.wide().clamp(cx0, cx1);
            c(self.q[n - 1]) - c(self.q[0])
        } else {
            self.range
        };
        let log = (usize::BITS - (n - 1).leading_zeros()) as i64;
        n as i64 * log >= range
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
        // An unsorted list takes the edge at its end.
        let sorted = self.sorted;
        // (`j <= n` in every index below.)
        let mut sl = self.slots_to(n);
        let mut j = n;
        while sorted && j > 0 && sl.q[j - 1] > eq {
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
        if self.incoming.len() <= 4 || !self.sorted {
            // (An unsorted list appends them all.)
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
    ///
    /// A scanline with many crossings (a scribble, a long self-overlapping stroke) would
    /// make the insertion sort quadratic in the list's length, so after
    /// `4·n + 64` moved places it finishes with a stable `O(n log n)` sort instead. Both are
    /// stable sorts of the same sequence, so the order, and every span, is the same. The
    /// next 8 scanlines after one that needed it take the full sort at once.
    #[inline(never)]
    pub fn sort(&mut self) {
        if self.heavy > 0 {
            self.heavy -= 1;
            self.full_sort();
            return;
        }
        let n = self.meta.len();
        let mut sl = self.slots();
        let mut mixed = false;
        let mut i = 0;
        let mut budget = 4 * n + 64;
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
            budget = budget.saturating_sub(i - j);
            if budget == 0 {
                self.heavy = 8;
                self.full_sort();
                return;
            }
        }
        if mixed {
            self.bidx_valid = false;
        }
    }

    /// The stable `O(n log n)` sort by `q` of [`ActiveEdgeList::sort`].
    fn full_sort(&mut self) {
        let n = self.meta.len();
        let mut all = std::mem::take(&mut self.scratch);
        all.clear();
        {
            let sl = self.slots();
            all.extend((0..n).map(|k| (sl.lanes(k), sl.meta[k])));
        }
        all.sort_by_key(|e| e.0 .0);
        let mut sl = self.slots();
        for (k, &(l, m)) in all.iter().enumerate() {
            sl.set_lanes(k, l);
            sl.meta[k] = m;
        }
        self.scratch = all;
        self.bidx_valid = false;
        self.sorted = true;
    }

    /// Steps every edge to the next scanline; with `keep_sorted`, restores the order by `q`
    /// when a step made two edges cross (or sorts a list the dense path left unsorted),
    /// else leaves the order as it falls.
    #[inline]
    fn step(&mut self, keep_sorted: bool) {
        let disorder = step_groups(&mut self.q, &mut self.g);
        self.reorder(keep_sorted, disorder);
    }

    /// After a step: with `keep_sorted`, sorts the list if the step left it out of order
    /// (`disorder`) or it was unsorted; without, marks it unsorted.
    #[inline(always)]
    fn reorder(&mut self, keep_sorted: bool, disorder: bool) {
        if !keep_sorted {
            self.sorted = false;
            self.bidx_valid = false;
        } else if !self.sorted {
            self.full_sort();
        } else if disorder {
            self.sort();
        }
    }

    /// Moves the list from row `y` to row `y + 1`: steps every edge that covers `y + 1`;
    /// an edge whose last row is `y` is replaced, in its slot, by its successor
    /// ([`ActiveEdge::succ`], from `table`, which starts at `y + 1`), marked in `placed` so
    /// that its bucket does not merge it again, or dropped when it has none. Then restores
    /// the order by `q` if anything moved out of it (with `keep_sorted`; the dense path
    /// passes false and leaves the order as it falls). At a vertex that is not a local
    /// extremum this costs nothing beyond the step: no compaction, no merge.
    #[inline(always)]
    pub fn advance(
        &mut self,
        y: i64,
        table: &[ActiveEdge],
        placed: &mut [bool],
        keep_sorted: bool,
    ) {
        if y < self.next_retire {
            self.step(keep_sorted);
        } else {
            self.advance_retiring(y, table, placed, keep_sorted);
        }
    }

    #[inline(never)]
    fn advance_retiring(
        &mut self,
        y: i64,
        table: &[ActiveEdge],
        placed: &mut [bool],
        keep_sorted: bool,
    ) {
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
        if first_drop < n && !keep_sorted {
            // Successors start at y + 1, so `last > y` keeps exactly the edges that stay.
            // The next row is dense and needs no order: each slot that leaves takes the
            // list's last edge (looked at again in that slot), so the leaving edges cost
            // O(1) each instead of moving every edge after the first of them.
            let (mut i, mut k) = (first_drop, n);
            while i < k {
                if sl.meta[i].last as i64 > y {
                    i += 1;
                } else {
                    k -= 1;
                    sl.move_slot(k, i);
                }
            }
            self.shrink(k, n);
        } else if first_drop < n {
            // The slots before the first that leaves stay where they are.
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
        let disorder = keep_sorted
            && self.sorted
            && q.iter()
                .zip(q.iter().skip(1))
                .fold(false, |d, (a, b)| d | (b < a));
        self.reorder(keep_sorted, disorder);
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

    /// Emits the maximal inside runs of the current row, clipped to `[cx0, cx1)`, from the
    /// list in any order (the dense path): `emit(x0, x1)` with `x0 < x1`, sorted, and no two
    /// touching. Pixel x is inside when the fill rule holds for the winding sum of the
    /// edges with `q <= x`, so each edge adds its winding at column `q` (clamped to
    /// `[cx0, cx1]`: an edge left of the clip counts from its first column, one right of it
    /// at `cx1`, where no pixel reads it) of a difference array over the columns the
    /// crossings span, whose prefix sum is the winding at every column: the same test on
    /// the same exact `q` as the sorted walk, so the same pixels. Under EvenOdd the parity
    /// of the sum of ±1 windings is the parity of the count. `O(n + width)`, no sort.
    #[inline(never)]
    pub fn emit_dense<const EVEN_ODD: bool>(
        &mut self,
        cx0: i64,
        cx1: i64,
        emit: &mut impl FnMut(i64, i64),
    ) {
        let n = self.meta.len();
        if n == 0 {
            return;
        }
        let q = &self.q[..n];
        let (mut qmin, mut qmax) = (L::MAX, L::MIN);
        for &v in q {
            qmin = qmin.min(v);
            qmax = qmax.max(v);
        }
        let lo = qmin.wide().clamp(cx0, cx1);
        let hi = qmax.wide().clamp(cx0, cx1);
        self.range = hi - lo;
        let len = (hi - lo) as usize + 1;
        if self.deltas.len() < len {
            self.deltas.resize(len, 0);
        }
        let deltas = &mut self.deltas[..len];
        for (&v, m) in q.iter().zip(&self.meta) {
            deltas[(v.wide().clamp(lo, hi) - lo) as usize] += m.winding;
        }
        let inside = |w: i32| if EVEN_ODD { w & 1 != 0 } else { w != 0 };
        // The winding at column lo + i, and the start of the open run; column hi's state
        // holds on to cx1 (no crossing lies between). Every cell is returned to 0.
        let mut w = 0i32;
        let mut start: Option<i64> = None;
        for (x, d) in (lo..).zip(deltas.iter_mut()) {
            w += *d;
            *d = 0;
            match (start, inside(w)) {
                (None, true) => start = Some(x),
                (Some(a), false) => {
                    emit(a, x);
                    start = None;
                }
                _ => {}
            }
        }
        if let Some(a) = start {
            if a < cx1 {
                emit(a, cx1);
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

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    /// The listed edges in list order, as edge records.
    fn edges<L: Lane>(ael: &ActiveEdgeList<L>) -> Vec<ActiveEdge> {
        ael.meta
            .iter()
            .enumerate()
            .map(|(i, m)| {
                let (g, k) = (&ael.g[i / GROUP], i % GROUP);
                ActiveEdge {
                    q: ael.q[i].wide(),
                    r: g.r[k].wide(),
                    d: g.d[k].wide(),
                    qs: g.qs[k].wide(),
                    rs: g.rs[k].wide(),
                    last: m.last as i64,
                    winding: m.winding,
                    succ: m.succ,
                }
            })
            .collect()
    }

    /// The crossing columns of the listed edges, in list order.
    fn crossings<L: Lane>(ael: &ActiveEdgeList<L>) -> &[L] {
        &ael.q[..ael.meta.len()]
    }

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
            let mut ael = ActiveEdgeList::<L>::default();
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
            assert_eq!(edges(&ael), want, "merge, case {case}");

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

            // No successors: the retiring edges leave.
            ael.advance(y, &[], &mut [], true);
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
            assert_eq!(edges(&ael), stepped, "step, case {case}");
            assert!(crossings(&ael).windows(2).all(|w| w[0] <= w[1]));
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

    /// A bucket of many edges merges in O(n + k log k) and stays sorted.
    #[test]
    fn large_bucket_merges_sorted() {
        let mut rng = Pcg64::seed_from_u64(5);
        let mut ael = ActiveEdgeList::<i64>::default();
        for _ in 0..3 {
            for _ in 0..5000 {
                let mut e = random_edge(&mut rng, 0);
                e.q = rng.gen_range(-1_000_000..1_000_000);
                ael.queue(e);
            }
            ael.merge_incoming();
            assert!(crossings(&ael).windows(2).all(|w| w[0] <= w[1]));
        }
        assert_eq!(ael.meta.len(), 15_000);
    }
}
