//! [`Span`]: one horizontal run of pixels in a row, the common output of the filled-shape
//! scan converters (disk spans here, polygon spans in `polygon`).
//!
//! Invariant: a span is half-open, `x0 <= x < x1` on row `y`; an emitted span is never empty
//! (`x0 < x1`).

/// A half-open horizontal run of pixels `x0 <= x < x1` on row `y`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Span {
    /// Row.
    pub y: i32,
    /// First pixel, inclusive.
    pub x0: i32,
    /// One past the last pixel, exclusive.
    pub x1: i32,
}
