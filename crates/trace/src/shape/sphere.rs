//! Sphere: the quadratic of Shirley §4.4.1, solved in the numerically stable form of
//! Haines et al., *Ray Tracing Gems* ch. 7.
//!
//! With f = o − c, the roots of a·t² + 2b'·t + c' = 0 (a = d·d, b' = f·d, c' = f·f − r²) are
//! q/a and c'/q with q = −b' − sign(b')·√(a·Δ) and Δ = r² − |f − (b'/a)·d|², which avoids the
//! cancellation of b'² − a·c'. Which roots are positive is decided from the signs of c'
//! (origin outside or inside) and b' (moving towards or away), not from the rounded roots,
//! so a ray leaving the surface from an offset origin never re-hits it.
//!
//! The surface point is re-projected onto the sphere (pbrt-v4 §6.8.5), so its error bound is
//! a few ulps of |p − c| plus the rounding of adding the centre back.

use super::Shape;
use super::{check_finite, ShapeError};
use crate::aabb::Aabb;
use crate::ray::{Hit, Ray, Surface};
use crate::robust::gamma;
use glam::DVec3;

/// A sphere with outward normals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    center: DVec3,
    radius: f64,
    radius2: f64,
    inv_radius: f64,
}

impl Sphere {
    /// A sphere of centre `center` and radius `radius > 0`.
    pub fn new(center: DVec3, radius: f64) -> Result<Self, ShapeError> {
        check_finite(&[center])?;
        if !radius.is_finite() {
            return Err(ShapeError::NonFinite);
        }
        if radius <= 0.0 {
            return Err(ShapeError::NonPositiveRadius);
        }
        let radius2 = radius * radius;
        if !radius2.is_finite() || radius2 == 0.0 {
            return Err(ShapeError::NonFinite);
        }
        Ok(Self {
            center,
            radius,
            radius2,
            inv_radius: 1.0 / radius,
        })
    }

    /// The centre.
    pub fn center(&self) -> DVec3 {
        self.center
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Both roots of the ray's quadratic that may be positive, nearest first, or `None`
    /// when the ray misses or only meets the sphere behind its origin.
    #[inline]
    fn roots(&self, ray: &Ray) -> Option<(f64, f64)> {
        let f = ray.origin - self.center;
        let d = ray.dir;
        let bp = f.dot(d);
        let cp = f.dot(f) - self.radius2;
        if cp > 0.0 && bp >= 0.0 {
            return None; // outside and moving away (or tangentially)
        }
        let a = d.dot(d);
        let l = f - d * (bp / a);
        let disc = self.radius2 - l.dot(l);
        if disc < 0.0 || disc.is_nan() {
            return None;
        }
        let sq = (a * disc).sqrt();
        let q = if bp >= 0.0 { -bp - sq } else { -bp + sq };
        if q == 0.0 {
            return None; // tangent at the origin: a zero-length intersection
        }
        let (r0, r1) = (cp / q, q / a);
        let (near, far) = if r0 <= r1 { (r0, r1) } else { (r1, r0) };
        if cp < 0.0 {
            // inside: only the far root is ahead
            Some((f64::NAN, far))
        } else if cp == 0.0 {
            // on the surface: the zero root does not count
            Some((f64::NAN, if bp < 0.0 { far } else { f64::NAN }))
        } else {
            Some((near, far))
        }
    }
}

impl Shape for Sphere {
    fn as_primitive(&self) -> Option<super::Primitive> {
        Some(super::Primitive::Sphere(*self))
    }

    fn bounds(&self) -> Aabb {
        let r = DVec3::splat(self.radius);
        Aabb {
            min: self.center - r,
            max: self.center + r,
        }
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let (near, far) = self.roots(ray)?;
        let t = if near > t_min && near < t_max {
            near
        } else if far > t_min && far < t_max {
            far
        } else {
            return None;
        };
        Some(Hit {
            t,
            prim: 0,
            u: 0.0,
            v: 0.0,
        })
    }

    #[inline]
    fn hits_any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        match self.roots(ray) {
            Some((near, far)) => (near > t_min && near < t_max) || (far > t_min && far < t_max),
            None => false,
        }
    }

    fn surface(&self, ray: &Ray, hit: &Hit) -> Surface {
        let rel = ray.at(hit.t) - self.center;
        let len = rel.length();
        let rel = if len > 0.0 {
            rel * (self.radius / len)
        } else {
            DVec3::new(self.radius, 0.0, 0.0)
        };
        let point = self.center + rel;
        let n = rel * self.inv_radius;
        let n = n.try_normalize().unwrap_or(DVec3::X);
        // pbrt-v4: γ5·|p| for the re-projection, plus the rounding of adding the centre back;
        // doubled for margin (the offset stays ~1e-15 relative).
        let point_error = gamma(10) * rel.abs() + gamma(4) * point.abs();
        Surface {
            point,
            geometric_normal: n,
            shading_normal: n,
            point_error,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_input() {
        assert_eq!(
            Sphere::new(DVec3::ZERO, 0.0),
            Err(ShapeError::NonPositiveRadius)
        );
        assert_eq!(
            Sphere::new(DVec3::ZERO, -1.0),
            Err(ShapeError::NonPositiveRadius)
        );
        assert_eq!(
            Sphere::new(DVec3::ZERO, f64::NAN),
            Err(ShapeError::NonFinite)
        );
        assert_eq!(
            Sphere::new(DVec3::new(f64::INFINITY, 0.0, 0.0), 1.0),
            Err(ShapeError::NonFinite)
        );
    }

    #[test]
    fn inside_and_outside() {
        let s = Sphere::new(DVec3::ZERO, 2.0).unwrap();
        let out = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(s.intersect(&out, 0.0, f64::INFINITY).unwrap().t, 3.0);
        let inside = Ray::new(DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0));
        assert_eq!(s.intersect(&inside, 0.0, f64::INFINITY).unwrap().t, 2.0);
        let away = Ray::new(DVec3::new(0.0, 0.0, 5.0), DVec3::new(0.0, 0.0, 1.0));
        assert!(s.intersect(&away, 0.0, f64::INFINITY).is_none());
    }
}
