//! Integer pixel geometry: [`Point`] (a pixel centre), [`Rect`] (a half-open pixel box), and
//! [`MAX_PIXELS`], the largest pixel area that a canvas or a coverage mask may have.
//!
//! Invariant: a [`Rect`] contains (x,y) iff `x0 <= x < x1 && y0 <= y < y1`; an empty rect
//! (`x0 >= x1` or `y0 >= y1`) contains nothing.

/// The largest canvas or coverage mask, in pixels (2^28): 1 GiB of RGBA8.
pub const MAX_PIXELS: u64 = 1 << 28;

/// A pixel centre. x grows right, y grows down; (0,0) is the top-left pixel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct Point {
    /// Column.
    pub x: i32,
    /// Row.
    pub y: i32,
}

impl Point {
    /// Makes a point.
    pub const fn new(x: i32, y: i32) -> Self {
        Self { x, y }
    }
}

impl From<(i32, i32)> for Point {
    fn from((x, y): (i32, i32)) -> Self {
        Self { x, y }
    }
}

impl From<[i32; 2]> for Point {
    fn from([x, y]: [i32; 2]) -> Self {
        Self { x, y }
    }
}

/// A half-open box of pixels: `x0 <= x < x1`, `y0 <= y < y1`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Rect {
    /// Left edge, inclusive.
    pub x0: i32,
    /// Top edge, inclusive.
    pub y0: i32,
    /// Right edge, exclusive.
    pub x1: i32,
    /// Bottom edge, exclusive.
    pub y1: i32,
}

impl Rect {
    /// Makes a rect from its half-open bounds.
    pub const fn new(x0: i32, y0: i32, x1: i32, y1: i32) -> Self {
        Self { x0, y0, x1, y1 }
    }

    /// The rect `[0, width) × [0, height)` of a canvas. Sizes above `i32::MAX` saturate.
    pub const fn from_size(width: u32, height: u32) -> Self {
        let w = if width > i32::MAX as u32 {
            i32::MAX
        } else {
            width as i32
        };
        let h = if height > i32::MAX as u32 {
            i32::MAX
        } else {
            height as i32
        };
        Self::new(0, 0, w, h)
    }

    /// True when the rect holds no pixel.
    pub const fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// True when `p` lies inside (half-open).
    pub const fn contains(&self, p: Point) -> bool {
        p.x >= self.x0 && p.x < self.x1 && p.y >= self.y0 && p.y < self.y1
    }

    /// Width in pixels (0 when empty), as i64 so that no i32 rect overflows.
    pub const fn width(&self) -> i64 {
        if self.is_empty() {
            0
        } else {
            self.x1 as i64 - self.x0 as i64
        }
    }

    /// Height in pixels (0 when empty), as i64 so that no i32 rect overflows.
    pub const fn height(&self) -> i64 {
        if self.is_empty() {
            0
        } else {
            self.y1 as i64 - self.y0 as i64
        }
    }

    /// The intersection of two rects (possibly empty).
    pub fn intersect(&self, other: &Rect) -> Rect {
        Rect::new(
            self.x0.max(other.x0),
            self.y0.max(other.y0),
            self.x1.min(other.x1),
            self.y1.min(other.y1),
        )
    }
}
