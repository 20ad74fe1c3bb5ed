//! Infinite plane n·x = D (Shirley §4.4; the slide's Ax + By + Cz = D).
//!
//! t = (D − n·o)/(n·d). A ray lying in the plane gives 0/0 = NaN and a ray starting on it
//! gives t = 0; neither passes `t_min < t` with `t_min = 0`, so an eye in the plane sees
//! nothing of it. The hit point is projected back onto the plane, which bounds its distance
//! from the plane by a few ulps of |p| and |D| whatever the ray's length.

use super::Shape;
use super::{check_finite, ShapeError};
use crate::aabb::Aabb;
use crate::ray::{Hit, Ray, Surface};
use crate::robust::gamma;
use glam::DVec3;

/// A plane n·x = D with unit normal n; its geometric normal is the given normal (or (A,B,C)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// The unit normal.
    normal: DVec3,
    /// n·x = d with the unit normal.
    d: f64,
    /// The normal as given, rescaled by a power of two (exactly): the intersection uses it
    /// so that t = (D − n·o)/(n·d) carries no normalisation rounding (a ray parallel to the
    /// plane in exact arithmetic stays parallel).
    raw: DVec3,
    /// D for `raw`.
    raw_d: f64,
    /// 1/|raw|.
    inv_len: f64,
}

impl Plane {
    /// The plane through `point` with normal `normal` (any nonzero length).
    pub fn from_normal_point(normal: DVec3, point: DVec3) -> Result<Self, ShapeError> {
        check_finite(&[normal, point])?;
        let n = unit_normal(normal)?;
        let raw = pow2_rescale(normal);
        Self::build(n, raw, raw.dot(point))
    }

    fn build(n: DVec3, raw: DVec3, raw_d: f64) -> Result<Self, ShapeError> {
        let len = raw.length();
        let d = raw_d / len;
        if !(d.is_finite() && raw_d.is_finite() && len.is_finite()) {
            return Err(ShapeError::NonFinite);
        }
        Ok(Self {
            normal: n,
            d,
            raw,
            raw_d,
            inv_len: 1.0 / len,
        })
    }

    /// The plane Ax + By + Cz = D from `[A, B, C, D]`; its normal is (A, B, C).
    pub fn from_coefficients(c: [f64; 4]) -> Result<Self, ShapeError> {
        if !c.iter().all(|x| x.is_finite()) {
            return Err(ShapeError::NonFinite);
        }
        let raw = DVec3::new(c[0], c[1], c[2]);
        let n = unit_normal(raw)?;
        let scale = pow2_rescale(raw).x / raw.x;
        let scale = if scale.is_finite() && scale != 0.0 {
            scale
        } else {
            pow2_rescale(raw).abs().max_element() / raw.abs().max_element()
        };
        Self::build(n, raw * scale, c[3] * scale)
    }

    /// The unit normal.
    pub fn normal(&self) -> DVec3 {
        self.normal
    }

    /// The offset D of n·x = D (with the unit normal).
    pub fn offset(&self) -> f64 {
        self.d
    }

    #[inline]
    fn hit_t(&self, ray: &Ray) -> f64 {
        (self.raw_d - self.raw.dot(ray.origin)) / self.raw.dot(ray.dir)
    }
}

/// `n` multiplied by the power of two that brings its largest component into [1, 2): exact.
fn pow2_rescale(n: DVec3) -> DVec3 {
    let m = n.abs().max_element();
    let e = m.log2().floor() as i32;
    let mut s = 1.0f64;
    // 2^−e built in steps so that neither factor overflows
    let mut k = -e;
    while k > 0 {
        let step = k.min(1000);
        s *= 2f64.powi(step);
        k -= step;
    }
    let mut r = n * s;
    while k < 0 {
        let step = (-k).min(1000);
        r *= 2f64.powi(-step);
        k += step;
    }
    r
}

/// Normalises a normal, rescaling first so that tiny or huge finite inputs work.
pub(crate) fn unit_normal(n: DVec3) -> Result<DVec3, ShapeError> {
    let s = n.abs().max_element();
    if s == 0.0 {
        return Err(ShapeError::ZeroNormal);
    }
    (n / s).try_normalize().ok_or(ShapeError::ZeroNormal)
}

/// The point of the ray at `t`, projected onto the plane raw·x = raw_d (unit normal `n`,
/// `inv_len` = 1/|raw|), and its per-axis error bound.
#[inline]
pub(crate) fn plane_point(
    ray: &Ray,
    t: f64,
    n: DVec3,
    raw: DVec3,
    raw_d: f64,
    inv_len: f64,
) -> (DVec3, DVec3) {
    let p = ray.at(t);
    let s = (raw.dot(p) - raw_d) * inv_len;
    let point = p - n * s;
    // The residual distance to the plane is bounded by γ4(Σ|raw_i p_i| + |raw_d|)/|raw| plus
    // the rounding of the projection; doubled for margin, spread over every axis.
    let e = gamma(8) * (raw.abs().dot(point.abs()) + raw_d.abs()) * inv_len;
    let point_error = DVec3::splat(e) + gamma(2) * point.abs();
    (point, point_error)
}

impl Shape for Plane {
    fn as_primitive(&self) -> Option<super::Primitive> {
        Some(super::Primitive::Plane(*self))
    }

    fn bounds(&self) -> Aabb {
        Aabb {
            min: DVec3::splat(f64::NEG_INFINITY),
            max: DVec3::splat(f64::INFINITY),
        }
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let t = self.hit_t(ray);
        (t > t_min && t < t_max).then_some(Hit {
            t,
            prim: 0,
            u: 0.0,
            v: 0.0,
        })
    }

    #[inline]
    fn hits_any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let t = self.hit_t(ray);
        t > t_min && t < t_max
    }

    fn surface(&self, ray: &Ray, hit: &Hit) -> Surface {
        let (point, point_error) =
            plane_point(ray, hit.t, self.normal, self.raw, self.raw_d, self.inv_len);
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
    fn coefficients_match_normal_point() {
        let a = Plane::from_coefficients([0.0, 2.0, 0.0, 4.0]).unwrap();
        assert_eq!(a.normal(), DVec3::Y);
        assert_eq!(a.offset(), 2.0);
        let b =
            Plane::from_normal_point(DVec3::new(0.0, 5.0, 0.0), DVec3::new(3.0, 2.0, 1.0)).unwrap();
        assert_eq!((a.normal(), a.offset()), (b.normal(), b.offset()));
        assert_eq!(
            Plane::from_coefficients([0.0, 0.0, 0.0, 1.0]),
            Err(ShapeError::ZeroNormal)
        );
        assert_eq!(
            Plane::from_coefficients([f64::NAN, 0.0, 1.0, 1.0]),
            Err(ShapeError::NonFinite)
        );
    }

    #[test]
    fn eye_in_plane_sees_nothing() {
        let p = Plane::from_normal_point(DVec3::Y, DVec3::ZERO).unwrap();
        let along = Ray::new(DVec3::ZERO, DVec3::X);
        let down = Ray::new(DVec3::ZERO, -DVec3::Y);
        assert!(p.intersect(&along, 0.0, f64::INFINITY).is_none());
        assert!(p.intersect(&down, 0.0, f64::INFINITY).is_none());
    }
}
