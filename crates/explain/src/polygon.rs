//! The scan-line polygon fill step by step (Foley et al. §3.6; Shirley et al.'s scan-line
//! fill): the edge table as built and after preprocessing, then per scan line the active
//! edge list (AEL) after the merge and sort, the filled runs, the edges removed and the x
//! values after the 1/m increment, every number an exact [`Frac`].
//!
//! Edges are named `e1..en`, `e_i` joining vertex `i` and vertex `i + 1` (`e_n` closes the
//! contour). A table entry holds the edge's x at its smaller-y end, its larger y and 1/m.
//!
//! Two modes:
//! - [`PolygonMode::Lecture`], the lecture's algorithm as written, on integer vertices:
//!   horizontal edges are dropped; at a vertex where one edge ends and the next continues
//!   (one has the vertex as its upper end, the other as its lower end) the upper edge starts
//!   one scan line later (x += 1/m); per scan line y: merge bucket y, sort by x (then 1/m),
//!   fill between pairs (pixels `round(x_left) ..= round(x_right)`, halves up), remove the
//!   edges whose top is y, add 1/m to the rest. The lecture draws y up.
//! - [`PolygonMode::Scanray`], scanray's exact rule (docs/raster-fill.md): vertices snapped
//!   to the 1/256 grid, an edge covers the pixel-centre rows `y_min <= y < y_max`
//!   (half-open: no vertex needs shortening), pixel x is inside when the fill rule holds
//!   for the edges crossing at `x_e <= x`; its first row is `⌈y_min⌉`, its last
//!   `⌈y_max⌉ − 1`. Invariant (checked on every call, tested on random polygons): the spans
//!   equal [`polygon_spans`].

use crate::{ExplainError, Frac, MAX_STEPS, SCHEMA};
use scanray_raster::{polygon_spans, FillRule, Rect, Span};
use serde::Serialize;
use std::cmp::Ordering;

/// The largest vertex count a trace takes.
pub const MAX_VERTICES: usize = 10_000;

/// The largest coordinate magnitude a trace takes (pixels): spans and the check against
/// the library stay inside the `i32` plane.
pub const MAX_COORD: f64 = (1u64 << 30) as f64;

/// The most AEL entries summed over all scan lines.
pub const MAX_AEL_ENTRIES: usize = 2_000_000;

/// Which algorithm the trace runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum PolygonMode {
    /// scanray's exact half-open rule on the 1/256 grid; spans equal `polygon_spans`.
    Scanray,
    /// The lecture's algorithm as written (integer vertices, closed edges, rounded pairs).
    Lecture,
}

/// An edge of the contour.
#[derive(Debug, Clone, Serialize)]
pub struct EdgeInfo {
    /// `e1`, `e2`, ...
    pub name: String,
    /// 1-based vertex index of its start.
    pub from: usize,
    /// 1-based vertex index of its end.
    pub to: usize,
    /// +1 when it goes towards larger y, −1 towards smaller, 0 when horizontal.
    pub winding: i32,
}

/// One edge-table entry.
#[derive(Debug, Clone, Serialize)]
pub struct EtEntry {
    /// Edge name.
    pub edge: String,
    /// True for a horizontal edge (only in the table as built).
    pub horizontal: bool,
    /// x at the bucket's y (for a horizontal edge: its smaller x).
    pub x: Frac,
    /// The edge's larger y; after preprocessing, the last scan line it is active on.
    pub y_max: Option<Frac>,
    /// 1/m = dx/dy (null for a horizontal edge).
    pub inv_slope: Option<Frac>,
}

/// A bucket of the edge table.
#[derive(Debug, Clone, Serialize)]
pub struct Bucket {
    /// The bucket's y: the edges' smaller y (after preprocessing: their first scan line).
    pub y: Frac,
    /// Its entries, sorted by x, then 1/m (horizontal last).
    pub edges: Vec<EtEntry>,
}

/// An active edge on one scan line.
#[derive(Debug, Clone, Serialize)]
pub struct AelEntry {
    /// Edge name.
    pub edge: String,
    /// Exact crossing x.
    pub x: Frac,
    /// The pixel this crossing starts or ends: lecture `round(x)`, scanray `⌈x⌉`.
    pub px: i64,
    /// +1 or −1.
    pub winding: i32,
}

/// A filled run between two active edges, pixels `x0 <= x < x1`.
#[derive(Debug, Clone, Serialize)]
pub struct Run {
    /// Left edge.
    pub left: String,
    /// Right edge.
    pub right: String,
    /// Exact x of the left crossing.
    pub x_left: Frac,
    /// Exact x of the right crossing.
    pub x_right: Frac,
    /// First pixel.
    pub x0: i64,
    /// One past the last pixel.
    pub x1: i64,
}

/// An edge's x after the increment.
#[derive(Debug, Clone, Serialize)]
pub struct EdgeX {
    /// Edge name.
    pub edge: String,
    /// x on the next scan line.
    pub x: Frac,
}

/// One scan line of the sweep.
#[derive(Debug, Clone, Serialize)]
pub struct Scanline {
    /// The scan line.
    pub y: i64,
    /// Edges merged in from the bucket.
    pub entered: Vec<String>,
    /// The AEL after the merge and sort.
    pub ael: Vec<AelEntry>,
    /// The filled runs (lecture: the pairs).
    pub runs: Vec<Run>,
    /// The runs merged into maximal spans, `x0 <= x < x1`.
    pub spans: Vec<SpanOut>,
    /// Edges removed after this scan line.
    pub removed: Vec<String>,
    /// The remaining edges' x after the 1/m increment.
    pub x_after: Vec<EdgeX>,
}

/// A half-open span of pixels `x0 <= x < x1` on row `y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SpanOut {
    /// Row.
    pub y: i32,
    /// First pixel.
    pub x0: i32,
    /// One past the last pixel.
    pub x1: i32,
}

/// The trace of a scan-line fill.
#[derive(Debug, Clone, Serialize)]
pub struct PolygonTrace {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// `"polygon"`.
    pub kind: &'static str,
    /// Which algorithm.
    pub mode: PolygonMode,
    /// `"nonzero"`, `"evenodd"`, or `"pairs"` (lecture).
    pub rule: &'static str,
    /// True when the coordinates are meant y up (the lecture's figures).
    pub y_up: bool,
    /// The vertices as used (scanray: snapped to 1/256).
    pub vertices: Vec<[Frac; 2]>,
    /// The edges.
    pub edges: Vec<EdgeInfo>,
    /// The edge table as built.
    pub edge_table: Vec<Bucket>,
    /// The edge table after preprocessing.
    pub edge_table_preprocessed: Vec<Bucket>,
    /// What preprocessing did, one line per change.
    pub preprocessing: Vec<String>,
    /// One entry per scan line with active edges.
    pub scanlines: Vec<Scanline>,
    /// Every span, sorted by y then x (scanray mode: equal to `polygon_spans`).
    pub spans: Vec<SpanOut>,
}

/// An edge in the working form: exact endpoints, lower (smaller y) first.
#[derive(Debug, Clone)]
struct WorkEdge {
    index: usize,
    lo: [Frac; 2],
    hi: [Frac; 2],
    winding: i32,
    inv_slope: Frac,
    /// First and last scan line (inclusive) after preprocessing.
    first: i64,
    last: i64,
    /// x on the first scan line.
    x_first: Frac,
}

fn name(i: usize) -> String {
    format!("e{}", i + 1)
}

fn parse_rule(mode: PolygonMode, rule: FillRule) -> &'static str {
    match (mode, rule) {
        (PolygonMode::Lecture, _) => "pairs",
        (_, FillRule::NonZero) => "nonzero",
        (_, FillRule::EvenOdd) => "evenodd",
    }
}

/// Checks the vertices the way the library does and converts them to exact fractions.
fn exact_vertices(
    vertices: &[[f64; 2]],
    mode: PolygonMode,
) -> Result<Vec<[Frac; 2]>, ExplainError> {
    if vertices.len() < 3 {
        return Err(ExplainError::Input(format!(
            "a polygon needs at least 3 vertices, got {}",
            vertices.len()
        )));
    }
    if vertices.len() > MAX_VERTICES {
        return Err(ExplainError::TooLarge(format!(
            "{} vertices: a trace is limited to {MAX_VERTICES}",
            vertices.len()
        )));
    }
    let mut out = Vec::with_capacity(vertices.len());
    for (i, v) in vertices.iter().enumerate() {
        let mut p = [Frac::int(0); 2];
        for (k, &c) in v.iter().enumerate() {
            let axis = if k == 0 { "x" } else { "y" };
            if !c.is_finite() {
                return Err(ExplainError::Input(format!(
                    "vertex {}: {axis} is {c}",
                    i + 1
                )));
            }
            if c.abs() >= (1u64 << 40) as f64 {
                return Err(ExplainError::Input(format!(
                    "vertex {}: {axis} = {c} exceeds the raster limit of ±2^40 px",
                    i + 1
                )));
            }
            if c.abs() > MAX_COORD {
                return Err(ExplainError::TooLarge(format!(
                    "vertex {}: {axis} = {c}: a trace is limited to ±2^30 px",
                    i + 1
                )));
            }
            p[k] = match mode {
                PolygonMode::Lecture => {
                    if c.fract() != 0.0 {
                        return Err(ExplainError::Input(format!(
                            "vertex {}: {axis} = {c}: --lecture runs the lecture's algorithm, which needs integer vertices",
                            i + 1
                        )));
                    }
                    Frac::int(c as i128)
                }
                // Multiplying by 256 is exact; `round` is the library's ties-away rounding.
                PolygonMode::Scanray => Frac::new((c * 256.0).round() as i128, 256),
            };
        }
        out.push(p);
    }
    Ok(out)
}

/// The step-by-step trace of the scan-line fill of one contour.
///
/// Errors: [`ExplainError::Input`] for fewer than 3 vertices, NaN/∞, coordinates beyond the
/// library's ±2^40 px, or non-integer vertices in lecture mode; [`ExplainError::TooLarge`]
/// beyond ±2^30 px, [`MAX_STEPS`] scan lines or [`MAX_VERTICES`]; [`ExplainError::Mismatch`]
/// if scanray mode disagreed with [`polygon_spans`].
pub fn explain_polygon(
    vertices: &[[f64; 2]],
    rule: FillRule,
    mode: PolygonMode,
) -> Result<PolygonTrace, ExplainError> {
    let verts = exact_vertices(vertices, mode)?;
    let n = verts.len();
    let lo_y = verts.iter().map(|p| p[1]).min().expect("3 vertices");
    let hi_y = verts.iter().map(|p| p[1]).max().expect("3 vertices");
    let rows = hi_y.ceil() - lo_y.ceil() + 1;
    if rows > MAX_STEPS as i128 {
        return Err(ExplainError::TooLarge(format!(
            "polygon spans {rows} scan lines: a trace is limited to {MAX_STEPS}"
        )));
    }
    let mut edges = Vec::with_capacity(n);
    let mut built: Vec<TableRow> = Vec::new();
    let mut work: Vec<WorkEdge> = Vec::new();
    for i in 0..n {
        let (a, b) = (verts[i], verts[(i + 1) % n]);
        let winding = match a[1].cmp(&b[1]) {
            Ordering::Less => 1,
            Ordering::Greater => -1,
            Ordering::Equal => 0,
        };
        edges.push(EdgeInfo {
            name: name(i),
            from: i + 1,
            to: (i + 1) % n + 1,
            winding,
        });
        if winding == 0 {
            built.push(TableRow {
                y: a[1],
                index: i,
                x: a[0].min(b[0]),
                y_max: None,
                inv_slope: None,
            });
            continue;
        }
        let (lo, hi) = if winding > 0 { (a, b) } else { (b, a) };
        let inv = Frac::new(
            (hi[0] - lo[0]).num() * (hi[1] - lo[1]).den(),
            (hi[0] - lo[0]).den() * (hi[1] - lo[1]).num(),
        );
        built.push(TableRow {
            y: lo[1],
            index: i,
            x: lo[0],
            y_max: Some(hi[1]),
            inv_slope: Some(inv),
        });
        work.push(WorkEdge {
            index: i,
            lo,
            hi,
            winding,
            inv_slope: inv,
            first: 0,
            last: 0,
            x_first: lo[0],
        });
    }
    let edge_table = buckets(built);

    // Preprocessing.
    let mut notes = Vec::new();
    for e in edges.iter().filter(|e| e.winding == 0) {
        notes.push(format!("{} is horizontal: dropped", e.name));
    }
    match mode {
        PolygonMode::Lecture => {
            for w in work.iter_mut() {
                w.first = w.lo[1].floor() as i64;
                w.last = w.hi[1].floor() as i64;
            }
            // Vertex v_i sits between e_{i−1} (ends there) and e_i (starts there).
            for (i, &v) in verts.iter().enumerate() {
                let prev = (i + n - 1) % n;
                let (Some(pi), Some(ni)) = (
                    work.iter().position(|w| w.index == prev),
                    work.iter().position(|w| w.index == i),
                ) else {
                    continue;
                };
                let (p, q) = (&work[pi], &work[ni]);
                let upper = if p.hi == v && q.lo == v {
                    Some((ni, pi))
                } else if q.hi == v && p.lo == v {
                    Some((pi, ni))
                } else {
                    None
                };
                if let Some((up, down)) = upper {
                    let w = &mut work[up];
                    w.first += 1;
                    w.x_first = w.x_first + w.inv_slope;
                    notes.push(format!(
                        "v{} ({}, {}): {} ends here and {} continues upward: {} starts one scan line later, at y = {} with x = {} {} {} = {}",
                        i + 1,
                        v[0].mixed(),
                        v[1].mixed(),
                        name(work[down].index),
                        name(work[up].index),
                        name(work[up].index),
                        work[up].first,
                        work[up].lo[0].mixed(),
                        if work[up].inv_slope < Frac::int(0) { "−" } else { "+" },
                        (if work[up].inv_slope < Frac::int(0) { Frac::int(0) - work[up].inv_slope } else { work[up].inv_slope }).mixed(),
                        work[up].x_first.mixed()
                    ));
                }
            }
        }
        PolygonMode::Scanray => {
            for w in work.iter_mut() {
                w.first = w.lo[1].ceil() as i64;
                w.last = w.hi[1].ceil() as i64 - 1;
                w.x_first = w.lo[0] + (Frac::int(w.first as i128) - w.lo[1]) * w.inv_slope;
                if w.first > w.last {
                    notes.push(format!(
                        "{} (y {} to {}) covers no pixel-centre row: dropped",
                        name(w.index),
                        w.lo[1].mixed(),
                        w.hi[1].mixed()
                    ));
                } else if !w.lo[1].is_integer() {
                    notes.push(format!(
                        "{} starts at y = {}: its first scan line is {}, where x = {}",
                        name(w.index),
                        w.lo[1].mixed(),
                        w.first,
                        w.x_first.mixed()
                    ));
                }
            }
            work.retain(|w| w.first <= w.last);
            notes.push(
                "each edge covers the rows y_min <= y < y_max (half-open), so a vertex where one edge ends and \
                 the next continues is counted once without shortening; y_max below is the last row"
                    .into(),
            );
        }
    }
    let edge_table_preprocessed = buckets(
        work.iter()
            .map(|w| TableRow {
                y: Frac::int(w.first as i128),
                index: w.index,
                x: w.x_first,
                y_max: Some(Frac::int(w.last as i128)),
                inv_slope: Some(w.inv_slope),
            })
            .collect(),
    );

    // The sweep.
    let mut pending: Vec<&WorkEdge> = work.iter().collect();
    pending.sort_by_key(|w| (w.first, w.index));
    let mut next = 0;
    let mut ael: Vec<(usize, Frac, Frac, i64, i32)> = Vec::new(); // index, x, 1/m, last, winding
    let mut scanlines = Vec::new();
    let mut all_spans = Vec::new();
    let mut total = 0usize;
    let mut y = pending.first().map_or(0, |w| w.first);
    while next < pending.len() || !ael.is_empty() {
        if ael.is_empty() && pending[next].first > y {
            y = pending[next].first;
        }
        let mut entered = Vec::new();
        while next < pending.len() && pending[next].first == y {
            let w = pending[next];
            ael.push((w.index, w.x_first, w.inv_slope, w.last, w.winding));
            entered.push(name(w.index));
            next += 1;
        }
        ael.sort_by(|a, b| a.1.cmp(&b.1).then(a.2.cmp(&b.2)).then(a.0.cmp(&b.0)));
        total += ael.len();
        if total > MAX_AEL_ENTRIES {
            return Err(ExplainError::TooLarge(format!(
                "the active edge lists exceed {MAX_AEL_ENTRIES} entries in all: too large to trace"
            )));
        }
        let px = |x: Frac| -> i64 {
            match mode {
                PolygonMode::Lecture => x.round_half_up() as i64,
                PolygonMode::Scanray => x.ceil() as i64,
            }
        };
        let entries: Vec<AelEntry> = ael
            .iter()
            .map(|e| AelEntry {
                edge: name(e.0),
                x: e.1,
                px: px(e.1),
                winding: e.4,
            })
            .collect();
        let mut runs = Vec::new();
        match mode {
            PolygonMode::Lecture => {
                for pair in entries.chunks_exact(2) {
                    runs.push(Run {
                        left: pair[0].edge.clone(),
                        right: pair[1].edge.clone(),
                        x_left: pair[0].x,
                        x_right: pair[1].x,
                        x0: pair[0].px,
                        x1: pair[1].px + 1,
                    });
                }
            }
            PolygonMode::Scanray => {
                let mut wsum = 0i64;
                for k in 0..entries.len().saturating_sub(1) {
                    wsum += entries[k].winding as i64;
                    if rule.is_inside(wsum) && entries[k].px < entries[k + 1].px {
                        runs.push(Run {
                            left: entries[k].edge.clone(),
                            right: entries[k + 1].edge.clone(),
                            x_left: entries[k].x,
                            x_right: entries[k + 1].x,
                            x0: entries[k].px,
                            x1: entries[k + 1].px,
                        });
                    }
                }
            }
        }
        let mut spans: Vec<SpanOut> = Vec::new();
        let mut sorted: Vec<(i64, i64)> = runs.iter().map(|r| (r.x0, r.x1)).collect();
        sorted.sort_unstable();
        for (x0, x1) in sorted {
            match spans.last_mut() {
                Some(s) if x0 <= s.x1 as i64 => s.x1 = s.x1.max(x1 as i32),
                _ => spans.push(SpanOut {
                    y: y as i32,
                    x0: x0 as i32,
                    x1: x1 as i32,
                }),
            }
        }
        all_spans.extend_from_slice(&spans);
        let removed: Vec<String> = ael.iter().filter(|e| e.3 == y).map(|e| name(e.0)).collect();
        ael.retain(|e| e.3 != y);
        for e in ael.iter_mut() {
            e.1 = e.1 + e.2;
        }
        let x_after = ael
            .iter()
            .map(|e| EdgeX {
                edge: name(e.0),
                x: e.1,
            })
            .collect();
        scanlines.push(Scanline {
            y,
            entered,
            ael: entries,
            runs,
            spans,
            removed,
            x_after,
        });
        y += 1;
    }

    if mode == PolygonMode::Scanray {
        let contour: Vec<Vec<[f64; 2]>> = vec![vertices.to_vec()];
        let lo_x = verts
            .iter()
            .map(|p| p[0])
            .min()
            .expect("3 vertices")
            .floor() as i32
            - 1;
        let hi_x = verts.iter().map(|p| p[0]).max().expect("3 vertices").ceil() as i32 + 2;
        let clip = Rect::new(lo_x, lo_y.floor() as i32 - 1, hi_x, hi_y.ceil() as i32 + 2);
        let lib =
            polygon_spans(&contour, rule, clip).map_err(|e| ExplainError::Input(e.to_string()))?;
        let ours: Vec<Span> = all_spans
            .iter()
            .map(|s| Span {
                y: s.y,
                x0: s.x0,
                x1: s.x1,
            })
            .collect();
        if ours != lib {
            let k = ours
                .iter()
                .zip(&lib)
                .position(|(a, b)| a != b)
                .unwrap_or(ours.len().min(lib.len()));
            return Err(ExplainError::Mismatch(format!(
                "polygon: {} spans traced, {} from polygon_spans, first difference at index {k}",
                ours.len(),
                lib.len()
            )));
        }
    }
    Ok(PolygonTrace {
        schema: SCHEMA,
        kind: "polygon",
        mode,
        rule: parse_rule(mode, rule),
        y_up: mode == PolygonMode::Lecture,
        vertices: verts,
        edges,
        edge_table,
        edge_table_preprocessed,
        preprocessing: notes,
        scanlines,
        spans: all_spans,
    })
}

/// One edge-table row before grouping; horizontal when `inv_slope` is `None`.
struct TableRow {
    y: Frac,
    index: usize,
    x: Frac,
    y_max: Option<Frac>,
    inv_slope: Option<Frac>,
}

/// Groups rows into buckets by y, each sorted by x, then 1/m (horizontal last), then edge.
fn buckets(mut v: Vec<TableRow>) -> Vec<Bucket> {
    v.sort_by(|a, b| {
        a.y.cmp(&b.y)
            .then(a.x.cmp(&b.x))
            .then_with(|| match (a.inv_slope, b.inv_slope) {
                (Some(x), Some(y)) => x.cmp(&y),
                (Some(_), None) => Ordering::Less,
                (None, Some(_)) => Ordering::Greater,
                (None, None) => Ordering::Equal,
            })
            .then(a.index.cmp(&b.index))
    });
    let mut out: Vec<Bucket> = Vec::new();
    for r in v {
        let e = EtEntry {
            edge: name(r.index),
            horizontal: r.inv_slope.is_none(),
            x: r.x,
            y_max: r.y_max,
            inv_slope: r.inv_slope,
        };
        match out.last_mut() {
            Some(b) if b.y == r.y => b.edges.push(e),
            _ => out.push(Bucket {
                y: r.y,
                edges: vec![e],
            }),
        }
    }
    out
}
