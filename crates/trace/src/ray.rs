//! Rays and hit records.
//!
//! A [`Hit`] is what the closest-hit search keeps (t and primitive data); a [`Surface`] is
//! computed once, for the winning hit only.

use glam::DVec3;

/// A ray `origin + t·dir`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray {
    /// Origin.
    pub origin: DVec3,
    /// Direction (not necessarily unit length).
    pub dir: DVec3,
}

impl Ray {
    /// Makes a ray.
    pub const fn new(origin: DVec3, dir: DVec3) -> Self {
        Self { origin, dir }
    }

    /// The point at parameter `t`.
    #[inline]
    pub fn at(&self, t: f64) -> DVec3 {
        self.origin + self.dir * t
    }
}

/// The result of a closest-hit query: the parameter and what the shape needs to compute
/// the surface later (a primitive index and two barycentric or parametric coordinates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit.
    pub t: f64,
    /// Primitive index within the shape (0 for single primitives).
    pub prim: u32,
    /// First surface coordinate (barycentric β for triangles).
    pub u: f64,
    /// Second surface coordinate (barycentric γ for triangles).
    pub v: f64,
}

/// Surface data at a hit, computed for the winning hit only.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    /// The hit point.
    pub point: DVec3,
    /// The geometric normal, unit length, in the shape's documented orientation
    /// (outward for closed shapes; (b−a)×(c−a) for triangles).
    pub geometric_normal: DVec3,
    /// The shading normal (interpolated for smooth meshes), unit length.
    pub shading_normal: DVec3,
    /// A bound on the absolute error of `point` per axis, for self-intersection offsets.
    pub point_error: DVec3,
}
