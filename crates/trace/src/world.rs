//! Scene intersection: the one place where rays meet the scene's objects.
//!
//! [`SceneIntersector`] answers the two queries the renderer asks — the closest hit in an
//! interval ([`SceneIntersector::closest`]) and whether any hit lies in an interval
//! ([`SceneIntersector::any_hit`], for shadow rays) — over a slice of [`Object`]s. Today it is
//! a linear loop with a slab pre-test against each bounded object's [`Aabb`] (unbounded
//! objects such as planes are tested directly); a BVH can replace the inside without changing
//! this interface.
//!
//! Invariant: results do not depend on evaluation order beyond ties — for equal `t`, the
//! object with the lower index wins — so any acceleration structure must keep that rule to
//! keep images bit-identical.

use crate::scene::Object;
use crate::{Aabb, Hit, Ray};

/// The closest hit of a ray: which object, and the shape's hit record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectHit {
    /// Index into the object slice.
    pub object: usize,
    /// The shape's hit.
    pub hit: Hit,
}

/// A ray's reciprocal direction for slab tests against bounds (Williams et al. 2005).
#[derive(Debug, Clone, Copy)]
pub struct BoundsRay {
    origin: glam::DVec3,
    inv_dir: glam::DVec3,
}

impl BoundsRay {
    /// Prepares `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        Self {
            origin: ray.origin,
            inv_dir: ray.dir.recip(),
        }
    }

    /// True when the ray's segment `[t_min, t_max]` may meet `b` (conservative, NaN-safe).
    #[inline]
    pub fn overlaps(&self, b: &Aabb, t_min: f64, t_max: f64) -> bool {
        let mut lo = t_min;
        let mut hi = t_max;
        for k in 0..3 {
            let t0 = (b.min[k] - self.origin[k]) * self.inv_dir[k];
            let t1 = (b.max[k] - self.origin[k]) * self.inv_dir[k];
            // 0·∞ = NaN: the origin lies on a bounds plane and the ray is parallel to it, so
            // it lies in the closed slab; this axis then constrains nothing.
            let (near, far) = if t0 <= t1 {
                (t0, t1)
            } else if t1 < t0 {
                (t1, t0)
            } else {
                continue;
            };
            lo = lo.max(near);
            // widen the exit by the slab arithmetic's rounding (pbrt-v4 §6.8.2: 1 + 2γ3)
            hi = hi.min(far + far.abs() * (2.0 * crate::robust::gamma(3)));
        }
        lo <= hi
    }
}

/// Closest-hit and any-hit queries over a scene's objects.
#[derive(Debug, Clone)]
pub struct SceneIntersector<'a> {
    objects: &'a [Object],
    /// Bounded objects and their bounds, in index order.
    bounded: Vec<(Aabb, usize)>,
    /// Objects with infinite or non-finite bounds, in index order.
    unbounded: Vec<usize>,
}

impl<'a> SceneIntersector<'a> {
    /// Builds the intersector (computes every object's bounds once).
    pub fn new(objects: &'a [Object]) -> Self {
        let mut bounded = Vec::new();
        let mut unbounded = Vec::new();
        for (i, o) in objects.iter().enumerate() {
            let b = o.shape.bounds();
            if b.is_finite() && !b.is_empty() {
                bounded.push((b, i));
            } else if !b.is_empty() || !b.is_finite() {
                unbounded.push(i);
            }
        }
        Self {
            objects,
            bounded,
            unbounded,
        }
    }

    /// The objects.
    pub fn objects(&self) -> &'a [Object] {
        self.objects
    }

    /// The closest hit with `t_min < t < t_max`; on equal `t`, the lower object index.
    #[inline]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ObjectHit> {
        let br = BoundsRay::new(ray);
        let mut best: Option<ObjectHit> = None;
        let mut t_best = t_max;
        let consider = |i: usize, best: &mut Option<ObjectHit>, t_best: &mut f64| {
            // allow an equal t through so that the lower index can win the tie
            let limit = next_up(*t_best);
            if let Some(h) = self.objects[i].shape.intersect(ray, t_min, limit) {
                let better = match best {
                    None => h.t < t_max,
                    Some(b) => h.t < b.hit.t || (h.t == b.hit.t && i < b.object),
                };
                if better {
                    *t_best = h.t;
                    *best = Some(ObjectHit { object: i, hit: h });
                }
            }
        };
        for &i in &self.unbounded {
            consider(i, &mut best, &mut t_best);
        }
        for (b, i) in &self.bounded {
            if br.overlaps(b, t_min, t_best) {
                consider(*i, &mut best, &mut t_best);
            }
        }
        best
    }

    /// True when any object has a hit with `t_min < t < t_max`.
    #[inline]
    pub fn any_hit(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        for &i in &self.unbounded {
            if self.objects[i].shape.hits_any(ray, t_min, t_max) {
                return true;
            }
        }
        let br = BoundsRay::new(ray);
        self.bounded.iter().any(|(b, i)| {
            br.overlaps(b, t_min, t_max) && self.objects[*i].shape.hits_any(ray, t_min, t_max)
        })
    }
}

#[inline]
fn next_up(t: f64) -> f64 {
    crate::robust::next_float_up(t)
}
