//! Scan-line polygon fill with an exact sampling rule, exact-area coverage, and
//! supersampling. The sampling rule and the limits on the input are stated on
//! [`polygon_spans`].
//!
//! # The scan-line fill (Shirley et al.; Foley et al.)
//! The lecture's algorithm (Shirley et al., *Fundamentals of Computer Graphics*, 4th ed.,
//! §8.1.2 and the scan-line polygon fill of the course notes; Foley, van Dam, Feiner &
//! Hughes, *Computer Graphics: Principles and Practice*, 2nd ed., §3.6):
//! 1. an **edge table** ([`edge_table`]) holds every non-horizontal edge in the bucket of
//!    the first scanline it covers;
//! 2. an **active edge list** ([`active_edges`]) is swept down the scanlines ([`scanline`]): each bucket
//!    is merged in when its scanline is reached, the list is kept sorted by the x where
//!    each edge crosses the scanline, and edges leave after their last scanline;
//! 3. x is stepped from one scanline to the next by 1/m, here with an **exact integer DDA
//!    with remainder** (no float accumulating 1/m), so that the crossing used at every
//!    scanline is the exact one;
//! 4. between crossings, the [`FillRule`] applied to the running winding decides which
//!    runs are inside.
//!
//! # Antialiasing
//! [`Antialias::Supersample`] samples n×n points per pixel through the same exact sampler
//! (the polygon scaled by n) and box-filters them down ("antialiasing by downsampling");
//! [`Antialias::Exact`] is [`polygon_coverage`], exact area by signed-area accumulation
//! ([`coverage`]).
//!
//! # Allocation
//! [`polygon_spans`] and [`polygon_coverage`] allocate their result and working buffers on
//! every call (the convenience); [`polygon_spans_into`] and [`polygon_coverage_into`] fill a
//! caller's `Vec` and keep the working buffers per thread, as a
//! [`PolygonPainter`](crate::PolygonPainter) keeps its own.

mod active_edges;
mod coverage;
mod edge_table;
mod fill_rule;
mod row_acc;
mod row_cover;
mod scanline;
mod sort;

pub use coverage::{CoverageRasterizer, CoverageRun, MAX_SWEEP_WORK};
pub use fill_rule::FillRule;
pub use scanline::{RunSink, ScanlineFiller};

use crate::geom::MAX_PIXELS;
use crate::{RasterError, Rect, Span};
use std::cell::RefCell;

thread_local! {
    /// The working buffers of [`polygon_spans_into`], kept per thread between calls.
    static FILLER: RefCell<ScanlineFiller> = RefCell::new(ScanlineFiller::new());
    /// The working buffers of [`polygon_coverage_into`], kept per thread between calls.
    static COVERAGE: RefCell<CoverageRasterizer> = RefCell::new(CoverageRasterizer::new());
}

/// The spans of a polygon (one or more closed contours) inside `clip`, by the exact
/// sampling rule below, sorted by y then x.
///
/// # The sampling rule, exactly
/// - Every vertex is snapped to the 1/256-pixel grid: `round(v·256)`, ties away from zero
///   (`f64::round`).
/// - An edge (a, b) covers scanline y (an integer, a row of pixel centres) when
///   `min(a.y, b.y) <= y < max(a.y, b.y)`; there it crosses at `x_e`, exact on the snapped
///   vertices. Its winding is +1 if `b.y > a.y`, else −1. Horizontal edges cover nothing.
/// - Pixel (x, y) is inside when, over the covering edges with `x_e <= x`, the count is
///   odd ([`FillRule::EvenOdd`]) or the winding sum is non-zero ([`FillRule::NonZero`]).
/// - Spans are the maximal runs of inside pixels within the clip, sorted by y then x.
///
/// This is the top-left rule of GPU rasterisation and the lecture's "preprocessing the
/// edges" (shorten each edge by its last scanline) made exact. Because both half-open
/// tests are taken on the same exact numbers, polygons that tile a region fill each of its
/// pixels exactly once: a shared edge is "≤" for one side and ">" for the other.
///
/// # Limits
/// NaN or ∞ gives [`RasterError::NonFinite`]; a coordinate beyond ±2^40 px gives
/// [`RasterError::OutOfRange`]. Coordinates of ±1e9 are cheap: edges are clipped to the
/// clip's rows before any work, an edge wholly left of the clip becomes a vertical edge at
/// its left side, one wholly right of it is dropped, and all products are formed in `i128`.
/// Contours with fewer than 3 vertices, and zero-area polygons, give nothing.
///
/// ```
/// use scanray_raster::{polygon_spans, FillRule, Rect, Span};
/// // The square with corners on pixel centres (0,0) and (2,2) covers pixels 0 and 1 of
/// // rows 0 and 1 (half-open on both axes).
/// let sq = vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]];
/// let spans = polygon_spans(&sq, FillRule::NonZero, Rect::new(-5, -5, 5, 5)).unwrap();
/// assert_eq!(spans, vec![Span { y: 0, x0: 0, x1: 2 }, Span { y: 1, x0: 0, x1: 2 }]);
/// ```
///
/// This is the slow convenience: every call allocates the result and the filler's working
/// buffers (edge table, active edges) anew. In a loop use [`polygon_spans_into`], which
/// reuses both, or a [`PolygonPainter`](crate::PolygonPainter) to fill a canvas.
pub fn polygon_spans(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) -> Result<Vec<Span>, RasterError> {
    let mut out = Vec::new();
    ScanlineFiller::new().spans_into(contours, rule, clip, &mut out)?;
    Ok(out)
}

/// The exact area coverage of every pixel of `clip`, row-major: the fraction of the pixel
/// square `[x−½, x+½] × [y−½, y+½]` inside the (snapped) polygon under `rule`, whatever
/// the overlaps and self-intersections (the fill rule is applied before the areas are
/// accumulated). Vertices are snapped as for [`polygon_spans`]; the only error is `f64`
/// rounding of the crossings, far below 1/1024 for coordinates up to 2^40 px, and the
/// coverages of polygons that share an edge sum to 1 along it.
///
/// ```
/// use scanray_raster::{polygon_coverage, FillRule, Rect};
/// // A triangle covering the lower-left half of pixel (0,0).
/// let tri = vec![vec![[-0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]]];
/// let cov = polygon_coverage(&tri, FillRule::NonZero, Rect::new(0, 0, 1, 1)).unwrap();
/// assert!((cov[0] - 0.5).abs() < 1e-6);
/// ```
///
/// This is the slow convenience: every call allocates the mask and the rasterizer's
/// working buffers anew. In a loop use [`polygon_coverage_into`], which reuses both, or a
/// [`PolygonPainter`](crate::PolygonPainter) to fill a canvas.
pub fn polygon_coverage(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
) -> Result<Vec<f32>, RasterError> {
    let mut out = Vec::new();
    CoverageRasterizer::new().coverage_into(contours, rule, clip, &mut out)?;
    Ok(out)
}

/// [`polygon_spans`] into `out` (cleared first), reusing `out`'s allocation and this
/// thread's filler buffers between calls: after the first calls of a given size it
/// allocates nothing. Same spans, same errors.
///
/// ```
/// use scanray_raster::{polygon_spans, polygon_spans_into, FillRule, Rect};
/// let sq = vec![vec![[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]];
/// let clip = Rect::new(-5, -5, 5, 5);
/// let mut spans = Vec::new();
/// for _ in 0..3 {
///     polygon_spans_into(&sq, FillRule::NonZero, clip, &mut spans).unwrap();
/// }
/// assert_eq!(spans, polygon_spans(&sq, FillRule::NonZero, clip).unwrap());
/// ```
pub fn polygon_spans_into(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
    out: &mut Vec<Span>,
) -> Result<(), RasterError> {
    out.clear();
    FILLER.with(|f| match f.try_borrow_mut() {
        Ok(mut f) => f.spans_into(contours, rule, clip, out),
        // (Only re-entered from a panic unwinding through a previous call's borrow.)
        Err(_) => ScanlineFiller::new().spans_into(contours, rule, clip, out),
    })
}

/// [`polygon_coverage`] into `out` (resized to `clip`), reusing `out`'s allocation and
/// this thread's rasterizer buffers between calls. Same values, same errors. Pass a tight
/// `clip` (e.g. [`fill_bounds`](crate::fill_bounds) of the polygon): every pixel of it is
/// written.
///
/// ```
/// use scanray_raster::{polygon_coverage, polygon_coverage_into, FillRule, Rect};
/// let tri = vec![vec![[-0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]]];
/// let clip = Rect::new(0, 0, 1, 1);
/// let mut cov = Vec::new();
/// polygon_coverage_into(&tri, FillRule::NonZero, clip, &mut cov).unwrap();
/// assert_eq!(cov, polygon_coverage(&tri, FillRule::NonZero, clip).unwrap());
/// ```
pub fn polygon_coverage_into(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
    out: &mut Vec<f32>,
) -> Result<(), RasterError> {
    COVERAGE.with(|c| match c.try_borrow_mut() {
        Ok(mut c) => c.coverage_into(contours, rule, clip, out),
        Err(_) => CoverageRasterizer::new().coverage_into(contours, rule, clip, out),
    })
}

/// How to antialias a polygon fill.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Antialias {
    /// One sample per pixel, at its centre ([`polygon_spans`]).
    None,
    /// n×n samples per pixel at `x − ½ + (i + ½)/n`, box-filtered (n in 1..=16).
    Supersample(u8),
    /// Exact area coverage ([`polygon_coverage`]).
    #[default]
    Exact,
}

/// The coverage mask of a polygon over `clip`, row-major, under an antialiasing mode.
/// With [`Antialias::None`] every value is 0 or 1; with `Supersample(n)` a multiple of
/// 1/n²; with `Exact` the exact area.
pub fn polygon_mask(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
    aa: Antialias,
) -> Result<Vec<f32>, RasterError> {
    match aa {
        Antialias::Exact => polygon_coverage(contours, rule, clip),
        Antialias::None => polygon_supersample(contours, rule, clip, 1),
        Antialias::Supersample(n) => polygon_supersample(contours, rule, clip, n),
    }
}

/// Supersampling by downsampling: the polygon is sampled at n×n points per pixel, at
/// `(x − ½ + (i + ½)/n, y − ½ + (j + ½)/n)`, by the exact sampler of [`polygon_spans`]
/// applied to the polygon mapped by `p ↦ n·p + (n−1)/2` (which sends those points to
/// integer pixel centres), then box-filtered: the value is the fraction of samples inside.
///
/// Errors: n outside 1..=16 gives [`RasterError::OutOfRange`]; bad vertices as for
/// [`polygon_spans`].
pub fn polygon_supersample(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
    n: u8,
) -> Result<Vec<f32>, RasterError> {
    polygon_supersample_path(contours, rule, clip, n, None)
}

/// [`polygon_supersample`] with the filler's row path fixed as by
/// [`ScanlineFiller::force_path`] (`Some(true)` dense, `Some(false)` sorted, `None`
/// chosen per row): the same values whichever it is. For tests; not a stable interface.
#[doc(hidden)]
pub fn polygon_supersample_path(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    clip: Rect,
    n: u8,
    dense: Option<bool>,
) -> Result<Vec<f32>, RasterError> {
    if !(1..=16).contains(&n) {
        return Err(RasterError::OutOfRange(format!(
            "supersampling factor {n} is not in 1..=16"
        )));
    }
    let npix = clip.width() as u64 * clip.height() as u64;
    if npix > MAX_PIXELS {
        return Err(RasterError::OutOfRange(format!(
            "mask of {npix} pixels exceeds {MAX_PIXELS}"
        )));
    }
    let mut counts = vec![0u32; npix as usize];
    if npix == 0 {
        return Ok(Vec::new());
    }
    // Validate before scaling, so that the errors name the input.
    for c in contours {
        for p in c {
            edge_table::snap(p[0])?;
            edge_table::snap(p[1])?;
        }
    }
    let k = n as f64;
    let off = (k - 1.0) / 2.0;
    let scaled: Vec<Vec<[f64; 2]>> = contours
        .iter()
        .map(|c| c.iter().map(|p| [p[0] * k + off, p[1] * k + off]).collect())
        .collect();
    let ni = n as i64;
    let sub_clip = Rect::new(
        (clip.x0 as i64 * ni).clamp(i32::MIN as i64, i32::MAX as i64) as i32,
        (clip.y0 as i64 * ni).clamp(i32::MIN as i64, i32::MAX as i64) as i32,
        (clip.x1 as i64 * ni).clamp(i32::MIN as i64, i32::MAX as i64) as i32,
        (clip.y1 as i64 * ni).clamp(i32::MIN as i64, i32::MAX as i64) as i32,
    );
    let w = clip.width() as usize;
    let (cx0, cy0) = (clip.x0 as i64, clip.y0 as i64);
    let mut filler = ScanlineFiller::new();
    filler.force_path(dense);
    filler.for_each_span(&scaled, rule, sub_clip, |s| {
        let py = (s.y as i64).div_euclid(ni);
        if py < cy0 || py >= cy0 + clip.height() {
            return;
        }
        let row = &mut counts[(py - cy0) as usize * w..(py - cy0 + 1) as usize * w];
        let (a, b) = (s.x0 as i64, s.x1 as i64);
        let (pa, pb) = (a.div_euclid(ni), (b - 1).div_euclid(ni));
        for px in pa..=pb {
            if px < cx0 || px >= cx0 + w as i64 {
                continue;
            }
            let lo = a.max(px * ni);
            let hi = b.min((px + 1) * ni);
            row[(px - cx0) as usize] += (hi - lo) as u32;
        }
    })?;
    let nn = n as f32 * n as f32;
    Ok(counts.into_iter().map(|c| c as f32 / nn).collect())
}
