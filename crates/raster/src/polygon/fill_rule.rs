//! Fill rules: which winding numbers count as inside.
//!
//! The winding number of a point is the signed count of edges crossed by a ray from the
//! point to x = −∞ (Foley et al., *Computer Graphics: Principles and Practice*, §3.6 and
//! §19.3; the SVG `fill-rule` property). An edge going down (+y) counts +1, up −1.
//! Invariant: a point outside every contour has winding 0 and is outside under both rules.

/// How a winding number maps to inside/outside.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum FillRule {
    /// Inside when the number of crossings is odd (SVG `evenodd`).
    EvenOdd,
    /// Inside when the winding number is non-zero (SVG `nonzero`, the default).
    #[default]
    NonZero,
}

impl FillRule {
    /// True when a point with this winding number (for [`FillRule::EvenOdd`], any integer
    /// with the parity of the crossing count) is inside.
    #[inline]
    pub const fn is_inside(self, winding: i64) -> bool {
        match self {
            FillRule::EvenOdd => winding & 1 != 0,
            FillRule::NonZero => winding != 0,
        }
    }
}
