//! Triangle: barycentric coordinates by Cramer's rule (Shirley §4.4.2), evaluated in the
//! watertight form of Woop, Benthin and Wald, "Watertight Ray/Triangle Intersection",
//! JCGT 2(1), 2013.
//!
//! The ray is mapped to the +z axis by translating the vertices by the origin, permuting the
//! axes so that z is the direction's dominant axis (swapping x and y when that component is
//! negative, to keep the winding), and shearing. In that frame the three 2D edge functions
//! U, V, W are the Cramer numerators of the barycentric coordinates: the hit point is
//! (U·a + V·b + W·c)/(U + V + W).
//!
//! # Watertightness guarantee
//! A vertex shared by two triangles is transformed by the same operations, so it gets the
//! same coordinates in both; the edge function of a shared edge P→Q is `Px·Qy − Py·Qx`, and
//! the neighbour computes `Qx·Py − Qy·Px`, which is its exact negation in IEEE arithmetic.
//! Hence the two triangles classify every ray consistently against the shared edge, and a
//! ray that crosses a closed mesh's surface hits at least one of the triangles around any
//! edge or vertex it passes through (edges on the boundary count as inside: a ray exactly
//! through an edge hits both triangles). When an edge function rounds to exactly 0, it alone
//! is recomputed with Kahan's FMA difference of products, whose sign is exact (the paper
//! falls back to double precision for the same reason; we are already in double). Both
//! neighbours see the same 0 and recompute the same edge, so consistency holds.
//!
//! The hit distance is accepted only when it exceeds pbrt-v4's conservative bound on its
//! rounding error (§6.8.4), so a secondary ray from an offset origin never re-hits the
//! triangle it leaves. A ray in the triangle's plane (U + V + W = 0) misses.

use super::Shape;
use super::{check_finite, max_dim, ShapeError};
use crate::aabb::Aabb;
use crate::ray::{Hit, Ray, Surface};
use crate::robust::{diff_of_products, gamma};
use glam::DVec3;

/// A ray prepared for watertight triangle tests: the permutation and shear of Woop et al.
/// Build it once per ray and test many triangles against it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShearedRay {
    /// Ray origin.
    pub origin: DVec3,
    /// Permuted axes: `kz` is the dominant axis of the direction.
    pub kx: usize,
    /// See `kx`.
    pub ky: usize,
    /// See `kx`.
    pub kz: usize,
    /// Shear constants d_kx/d_kz, d_ky/d_kz, 1/d_kz (the paper's S).
    pub sx: f64,
    /// See `sx`.
    pub sy: f64,
    /// See `sx`.
    pub sz: f64,
}

impl ShearedRay {
    /// Prepares `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let d = ray.dir;
        let kz = max_dim(d);
        let mut kx = if kz == 2 { 0 } else { kz + 1 };
        let mut ky = if kx == 2 { 0 } else { kx + 1 };
        if d[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        Self {
            origin: ray.origin,
            kx,
            ky,
            kz,
            sx: d[kx] / d[kz],
            sy: d[ky] / d[kz],
            sz: 1.0 / d[kz],
        }
    }
}

/// A triangle hit: distance and barycentric weights of `a`, `b`, `c` (summing to 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    /// Ray parameter.
    pub t: f64,
    /// Weight of `a` (α).
    pub b0: f64,
    /// Weight of `b` (β).
    pub b1: f64,
    /// Weight of `c` (γ).
    pub b2: f64,
}

#[inline]
fn edge(px: f64, py: f64, qx: f64, qy: f64) -> f64 {
    let e = px * qy - py * qx;
    if e == 0.0 {
        diff_of_products(px, qy, py, qx)
    } else {
        e
    }
}

/// The watertight test of triangle (a, b, c) against a prepared ray: a hit with
/// `t_min < t < t_max` (and t above its own rounding-error bound), two-sided.
#[inline]
pub fn intersect_triangle(
    r: &ShearedRay,
    a: DVec3,
    b: DVec3,
    c: DVec3,
    t_min: f64,
    t_max: f64,
) -> Option<TriangleHit> {
    let a = a - r.origin;
    let b = b - r.origin;
    let c = c - r.origin;
    let (kx, ky, kz) = (r.kx, r.ky, r.kz);
    let ax = a[kx] - r.sx * a[kz];
    let ay = a[ky] - r.sy * a[kz];
    let bx = b[kx] - r.sx * b[kz];
    let by = b[ky] - r.sy * b[kz];
    let cx = c[kx] - r.sx * c[kz];
    let cy = c[ky] - r.sy * c[kz];
    let u = edge(cx, cy, bx, by);
    let v = edge(ax, ay, cx, cy);
    let w = edge(bx, by, ax, ay);
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 || det.is_nan() {
        return None;
    }
    let az = r.sz * a[kz];
    let bz = r.sz * b[kz];
    let cz = r.sz * c[kz];
    let tn = u * az + v * bz + w * cz;
    let inv = 1.0 / det;
    let t = tn * inv;
    if !(t > t_min && t < t_max) {
        return None;
    }
    // pbrt-v4 §6.8.4: reject t not conservatively greater than zero.
    let max_zt = az.abs().max(bz.abs()).max(cz.abs());
    let max_xt = ax.abs().max(bx.abs()).max(cx.abs());
    let max_yt = ay.abs().max(by.abs()).max(cy.abs());
    let delta_z = gamma(3) * max_zt;
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = u.abs().max(v.abs()).max(w.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv.abs();
    if t <= delta_t {
        return None;
    }
    Some(TriangleHit {
        t,
        b0: u * inv,
        b1: v * inv,
        b2: w * inv,
    })
}

/// The surface point and its error bound from barycentric weights (pbrt-v4 §6.8.5).
#[inline]
pub(crate) fn barycentric_point(
    a: DVec3,
    b: DVec3,
    c: DVec3,
    b0: f64,
    b1: f64,
    b2: f64,
) -> (DVec3, DVec3) {
    let point = a * b0 + b * b1 + c * b2;
    let err = gamma(7) * ((a * b0).abs() + (b * b1).abs() + (c * b2).abs())
        + gamma(3) * a.abs().max(b.abs()).max(c.abs());
    (point, err)
}

/// A triangle (a, b, c) with geometric normal normalize((b−a)×(c−a)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    a: DVec3,
    b: DVec3,
    c: DVec3,
    normal: DVec3,
    /// Centre and squared radius (slightly enlarged) of a bounding sphere, for a
    /// conservative early reject that leaves every ray it does not reject to the exact test.
    center: DVec3,
    radius: f64,
    center_max: f64,
}

impl Triangle {
    /// A triangle; collinear vertices are an error.
    pub fn new(a: DVec3, b: DVec3, c: DVec3) -> Result<Self, ShapeError> {
        check_finite(&[a, b, c])?;
        let n = (b - a).cross(c - a);
        if !n.is_finite() {
            return Err(ShapeError::NonFinite);
        }
        let s = n.abs().max_element();
        if s == 0.0 {
            return Err(ShapeError::DegenerateTriangle);
        }
        let normal = (n / s)
            .try_normalize()
            .ok_or(ShapeError::DegenerateTriangle)?;
        let center = (a + b + c) / 3.0;
        let r2 = center
            .distance_squared(a)
            .max(center.distance_squared(b))
            .max(center.distance_squared(c));
        if !r2.is_finite() {
            return Err(ShapeError::NonFinite);
        }
        Ok(Self {
            a,
            b,
            c,
            normal,
            center,
            radius: r2.sqrt() * (1.0 + 1e-6),
            center_max: center.abs().max_element(),
        })
    }

    /// True when the ray certainly misses the bounding sphere ahead of `t_min >= 0`: the line
    /// passes farther than the radius from the centre, or the origin is outside and moving
    /// away. Margins: the rounding of f = o − centre (γ2 of the coordinates' magnitude, added
    /// to the radius) and of the test itself (γ16·|f|²|d|²).
    #[inline]
    fn surely_misses(&self, ray: &Ray, t_min: f64) -> bool {
        let f = ray.origin - self.center;
        let d = ray.dir;
        let dd = d.dot(d);
        let ff = f.dot(f);
        let cr = f.cross(d);
        let r = self.radius + gamma(4) * (ray.origin.abs().max_element() + self.center_max);
        if cr.dot(cr) > r * r * dd + gamma(16) * ff * dd {
            return true;
        }
        t_min >= 0.0 && ff > r * r * (1.0 + gamma(8)) && f.dot(d) > 0.0
    }

    /// The vertices in order.
    pub fn vertices(&self) -> [DVec3; 3] {
        [self.a, self.b, self.c]
    }

    /// The unit geometric normal.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }
}

impl Shape for Triangle {
    fn as_primitive(&self) -> Option<super::Primitive> {
        Some(super::Primitive::Triangle(*self))
    }

    fn bounds(&self) -> Aabb {
        Aabb::from_points(self.a, self.b).grow(self.c)
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        if self.surely_misses(ray, t_min) {
            return None;
        }
        let r = ShearedRay::new(ray);
        intersect_triangle(&r, self.a, self.b, self.c, t_min, t_max).map(|h| Hit {
            t: h.t,
            prim: 0,
            u: h.b1,
            v: h.b2,
        })
    }

    fn surface(&self, _ray: &Ray, hit: &Hit) -> Surface {
        let b0 = 1.0 - hit.u - hit.v;
        let (point, point_error) = barycentric_point(self.a, self.b, self.c, b0, hit.u, hit.v);
        Surface {
            point,
            geometric_normal: self.normal,
            shading_normal: self.normal,
            point_error,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn degenerate_is_an_error() {
        let z = DVec3::ZERO;
        assert_eq!(
            Triangle::new(z, DVec3::X, DVec3::X * 2.0),
            Err(ShapeError::DegenerateTriangle)
        );
        assert_eq!(
            Triangle::new(z, DVec3::X, DVec3::splat(f64::NAN)),
            Err(ShapeError::NonFinite)
        );
    }

    #[test]
    fn centre_hit() {
        let t = Triangle::new(DVec3::ZERO, DVec3::X, DVec3::Y).unwrap();
        let r = Ray::new(DVec3::new(0.25, 0.25, 2.0), -DVec3::Z);
        let h = t.intersect(&r, 0.0, f64::INFINITY).unwrap();
        assert_eq!((h.t, h.u, h.v), (2.0, 0.25, 0.25));
        assert_eq!(t.normal(), DVec3::Z);
    }
}
