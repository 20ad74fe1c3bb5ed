//! Axis-aligned box by the slab method (Shirley §4.4; Kay and Kajiya 1986), made robust as
//! in Williams, Barrus, Morley and Shirley, "An Efficient and Robust Ray–Box Intersection
//! Algorithm", JGT 10(1), 2005.
//!
//! The reciprocal direction carries the sign of a zero component (1/±0 = ±∞), so a ray
//! parallel to a slab gets ±∞ slab distances: it is inside the slab for all t or for none.
//! When the origin lies exactly on a slab plane and the ray is parallel to it, 0·∞ = NaN:
//! each slab's entry and exit take the min and max that drop a NaN (Rust's `f64::min`/`max`),
//! leaving the other plane's ±∞, which makes the slab empty — so a ray lying in a face's
//! plane misses the box (an eye in a face's plane sees nothing of it, as the contract says).
//! A slab whose both planes give NaN (a flat box seen edge-on from inside its plane) also
//! misses. The hit point is snapped onto the face's plane, so its error along the face
//! normal is exactly zero.

use super::Shape;
use super::{check_finite, ShapeError};
use crate::aabb::Aabb;
use crate::ray::{Hit, Ray, Surface};
use crate::robust::gamma;
use glam::DVec3;

/// An axis-aligned box `[min, max]` with outward normals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisBox {
    min: DVec3,
    max: DVec3,
}

/// Entry and exit parameters and the axes they came from.
struct Slabs {
    t_enter: f64,
    t_exit: f64,
    enter_axis: usize,
    exit_axis: usize,
}

impl AxisBox {
    /// The box with corners `min <= max` (per axis; equal is a flat box).
    pub fn new(min: DVec3, max: DVec3) -> Result<Self, ShapeError> {
        check_finite(&[min, max])?;
        if min.x > max.x || min.y > max.y || min.z > max.z {
            return Err(ShapeError::InvertedBox);
        }
        Ok(Self { min, max })
    }

    /// The lower corner.
    pub fn min(&self) -> DVec3 {
        self.min
    }

    /// The upper corner.
    pub fn max(&self) -> DVec3 {
        self.max
    }

    #[inline]
    fn slabs(&self, ray: &Ray) -> Option<Slabs> {
        self.slabs_inv(ray, ray.dir.recip())
    }

    /// The slab test with the reciprocal direction `inv = 1/ray.dir` precomputed.
    #[inline]
    fn slabs_inv(&self, ray: &Ray, inv: DVec3) -> Option<Slabs> {
        let mut s = Slabs {
            t_enter: f64::NEG_INFINITY,
            t_exit: f64::INFINITY,
            enter_axis: 0,
            exit_axis: 0,
        };
        for k in 0..3 {
            let t0 = (self.min[k] - ray.origin[k]) * inv[k];
            let t1 = (self.max[k] - ray.origin[k]) * inv[k];
            let near = t0.min(t1);
            let far = t0.max(t1);
            if near.is_nan() {
                return None; // both planes NaN: the ray lies in a flat box's plane
            }
            if near > s.t_enter {
                s.t_enter = near;
                s.enter_axis = k;
            }
            if far < s.t_exit {
                s.t_exit = far;
                s.exit_axis = k;
            }
        }
        (s.t_enter <= s.t_exit).then_some(s)
    }
}

impl AxisBox {
    /// [`Shape::intersect`] with `inv = ray.dir.recip()` precomputed (bit-identical result).
    #[inline]
    pub fn intersect_inv(&self, ray: &Ray, inv: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        let s = self.slabs_inv(ray, inv)?;
        Self::pick(s, t_min, t_max)
    }

    /// [`Shape::hits_any`] with `inv = ray.dir.recip()` precomputed.
    #[inline]
    pub fn hits_any_inv(&self, ray: &Ray, inv: DVec3, t_min: f64, t_max: f64) -> bool {
        self.intersect_inv(ray, inv, t_min, t_max).is_some()
    }

    #[inline]
    fn pick(s: Slabs, t_min: f64, t_max: f64) -> Option<Hit> {
        // prim encodes the face: 2·axis + (1 when the ray leaves through it)
        let (t, face) = if s.t_enter > t_min {
            (s.t_enter, 2 * s.enter_axis as u32)
        } else {
            (s.t_exit, 2 * s.exit_axis as u32 + 1)
        };
        (t > t_min && t < t_max && t.is_finite()).then_some(Hit {
            t,
            prim: face,
            u: 0.0,
            v: 0.0,
        })
    }
}

impl Shape for AxisBox {
    fn as_primitive(&self) -> Option<super::Primitive> {
        Some(super::Primitive::AxisBox(*self))
    }

    fn bounds(&self) -> Aabb {
        Aabb {
            min: self.min,
            max: self.max,
        }
    }

    #[inline]
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit> {
        let s = self.slabs(ray)?;
        // prim encodes the face: 2·axis + (1 when the ray leaves through it)
        let (t, face) = if s.t_enter > t_min {
            (s.t_enter, 2 * s.enter_axis as u32)
        } else {
            (s.t_exit, 2 * s.exit_axis as u32 + 1)
        };
        (t > t_min && t < t_max && t.is_finite()).then_some(Hit {
            t,
            prim: face,
            u: 0.0,
            v: 0.0,
        })
    }

    #[inline]
    fn hits_any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        match self.slabs(ray) {
            Some(s) => {
                let t = if s.t_enter > t_min {
                    s.t_enter
                } else {
                    s.t_exit
                };
                t > t_min && t < t_max
            }
            None => false,
        }
    }

    fn surface(&self, ray: &Ray, hit: &Hit) -> Surface {
        let axis = (hit.prim / 2) as usize;
        let leaving = hit.prim % 2 == 1;
        let d = ray.dir[axis];
        // entering through the min face when moving +, leaving through the max face when moving +
        let on_max = (d > 0.0) == leaving;
        let mut point = ray.at(hit.t);
        point[axis] = if on_max {
            self.max[axis]
        } else {
            self.min[axis]
        };
        let point = point.clamp(self.min, self.max);
        let mut n = DVec3::ZERO;
        n[axis] = if on_max { 1.0 } else { -1.0 };
        let mut point_error = gamma(4) * point.abs();
        point_error[axis] = 0.0;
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
    fn signed_zero_directions() {
        let b = AxisBox::new(DVec3::ZERO, DVec3::ONE).unwrap();
        for dx in [0.0, -0.0] {
            let inside = Ray::new(DVec3::new(0.5, 2.0, 0.5), DVec3::new(dx, -1.0, dx));
            let h = b.intersect(&inside, 0.0, f64::INFINITY).unwrap();
            assert_eq!(h.t, 1.0);
            assert_eq!(b.surface(&inside, &h).geometric_normal, DVec3::Y);
            let outside = Ray::new(DVec3::new(1.5, 2.0, 0.5), DVec3::new(dx, -1.0, dx));
            assert!(b.intersect(&outside, 0.0, f64::INFINITY).is_none());
            // on the x = 0 face's plane, parallel to it: misses
            let in_face = Ray::new(DVec3::new(0.0, 2.0, 0.5), DVec3::new(dx, -1.0, dx));
            assert!(b.intersect(&in_face, 0.0, f64::INFINITY).is_none());
        }
        assert_eq!(
            AxisBox::new(DVec3::ONE, DVec3::ZERO),
            Err(ShapeError::InvertedBox)
        );
    }
}
