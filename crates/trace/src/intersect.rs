//! Scene intersection: the one place where rays meet the scene's objects.
//!
//! [`SceneIntersector`] answers the two queries the renderer asks — the closest hit in an
//! interval ([`SceneIntersector::closest`]) and whether any hit lies in an interval
//! ([`SceneIntersector::any_hit`], for shadow rays) — over a slice of [`Object`]s. Small scenes
//! are a linear loop in object order: the small analytic primitives (sphere, plane, triangle,
//! box; see [`Shape::as_primitive`]) are stored by value and tested with static dispatch,
//! and other shapes (polygons, meshes) get a slab pre-test against their [`Aabb`] before
//! their dynamic call. Scenes with at least [`BVH_MIN_OBJECTS`] bounded objects put those in
//! a BVH ([`ShapeBvh`], binned SAH over the shapes' bounds); unbounded ones (planes) stay in
//! a linear list. Mesh instances ([`crate::shape::MeshShape`]) make this the top level of a
//! two-level BVH.
//!
//! Invariant: the closest hit is the one with the least `t`, and for equal `t` the object
//! with the lower index wins (the loop shrinks `t_max` to each hit's `t` and the test is
//! strict), so any acceleration structure must keep that rule to keep images identical.

use crate::aabb::{Aabb, BoundsRay};
use crate::accel::ShapeBvh;
use crate::ray::{Hit, Ray};
use crate::robust::next_float_up;
use crate::scene::Object;
use crate::shape::Primitive;
use crate::shape::Shape;

/// Bounded objects needed before the intersector builds a BVH (below, a linear loop is as fast).
pub const BVH_MIN_OBJECTS: usize = 8;

/// The closest hit of a ray: which object, and the shape's hit record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObjectHit {
    /// Index into the object slice.
    pub object: usize,
    /// The shape's hit.
    pub hit: Hit,
}

/// One object as the intersector stores it: small analytic primitives by value (static
/// dispatch, no bounds pre-test: their own test is as cheap), anything else behind its
/// trait object with a bounds pre-test.
#[derive(Debug, Clone)]
enum Entry<'a> {
    Prim(Primitive),
    Dyn(&'a dyn Shape, Aabb),
}

impl Entry<'_> {
    #[inline(always)]
    fn intersect(&self, ray: &Ray, br: &BoundsRay, t_min: f64, t_max: f64) -> Option<Hit> {
        match self {
            Entry::Prim(Primitive::Sphere(s)) => s.intersect(ray, t_min, t_max),
            Entry::Prim(Primitive::Plane(s)) => s.intersect(ray, t_min, t_max),
            Entry::Prim(Primitive::Triangle(s)) => s.intersect(ray, t_min, t_max),
            Entry::Prim(Primitive::AxisBox(s)) => s.intersect_inv(ray, br.inv_dir, t_min, t_max),
            Entry::Dyn(s, b) => {
                if b.is_finite() && !br.overlaps(b, t_min, t_max) {
                    return None;
                }
                s.intersect(ray, t_min, t_max)
            }
        }
    }

    #[inline(always)]
    fn hits_any(&self, ray: &Ray, br: &BoundsRay, t_min: f64, t_max: f64) -> bool {
        match self {
            Entry::Prim(Primitive::Sphere(s)) => s.hits_any(ray, t_min, t_max),
            Entry::Prim(Primitive::Plane(s)) => s.hits_any(ray, t_min, t_max),
            Entry::Prim(Primitive::Triangle(s)) => s.hits_any(ray, t_min, t_max),
            Entry::Prim(Primitive::AxisBox(s)) => s.hits_any_inv(ray, br.inv_dir, t_min, t_max),
            Entry::Dyn(s, b) => {
                (!b.is_finite() || br.overlaps(b, t_min, t_max)) && s.hits_any(ray, t_min, t_max)
            }
        }
    }
}

/// Closest-hit and any-hit queries over a scene's objects.
#[derive(Debug, Clone)]
pub struct SceneIntersector<'a> {
    objects: &'a [Object],
    /// Objects tested linearly, in index order: all of them in small scenes, else the
    /// unbounded ones. Empty-bounds objects are left out.
    entries: Vec<(Entry<'a>, usize)>,
    /// Bounded objects, indexed by `bvh` items (in index order).
    bounded: Vec<(Entry<'a>, usize)>,
    bvh: ShapeBvh,
}

impl<'a> SceneIntersector<'a> {
    /// Builds the intersector (computes every object's bounds once).
    pub fn new(objects: &'a [Object]) -> Self {
        let mut entries = Vec::with_capacity(objects.len());
        let mut bounded = Vec::new();
        let mut boxes = Vec::new();
        for (i, o) in objects.iter().enumerate() {
            let b = o.shape.bounds();
            let e = match o.shape.as_primitive() {
                Some(p) => Entry::Prim(p),
                None => {
                    if b.is_finite() && b.is_empty() {
                        continue; // holds no point: can never be hit
                    }
                    Entry::Dyn(o.shape.as_ref(), b)
                }
            };
            if b.is_finite() && !b.is_empty() {
                bounded.push((e, i));
                boxes.push(b);
            } else {
                entries.push((e, i));
            }
        }
        if bounded.len() < BVH_MIN_OBJECTS {
            entries.append(&mut bounded);
            entries.sort_by_key(|(_, i)| *i);
            boxes.clear();
        }
        let bvh = ShapeBvh::build(&boxes);
        Self {
            objects,
            entries,
            bounded,
            bvh,
        }
    }

    /// The objects.
    pub fn objects(&self) -> &'a [Object] {
        self.objects
    }

    /// The closest hit with `t_min < t < t_max`; on equal `t`, the lower object index.
    #[inline(always)]
    pub fn closest(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<ObjectHit> {
        let br = BoundsRay::new(ray);
        let mut best: Option<ObjectHit> = None;
        let mut limit = t_max;
        for (e, i) in &self.entries {
            if let Some(h) = e.intersect(ray, &br, t_min, limit) {
                // entries are in index order, so an equal t never replaces a lower index
                best = Some(ObjectHit { object: *i, hit: h });
                limit = h.t;
            }
        }
        if !self.bvh.is_empty() {
            self.bvh.closest(ray, t_min, limit, |item| {
                let (e, i) = &self.bounded[item as usize];
                // BVH order is not index order: look for a hit at exactly `limit` too when
                // this object's index is lower than the current winner's.
                let lower = best.is_some_and(|b| *i < b.object);
                let hi = if lower { next_float_up(limit) } else { limit };
                if let Some(h) = e.intersect(ray, &br, t_min, hi) {
                    if h.t < limit || (h.t == limit && lower) {
                        best = Some(ObjectHit { object: *i, hit: h });
                        limit = h.t;
                    }
                }
                limit
            });
        }
        best
    }

    /// True when any object has a hit with `t_min < t < t_max`.
    #[inline(always)]
    pub fn any_hit(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        let br = BoundsRay::new(ray);
        self.entries
            .iter()
            .any(|(e, _)| e.hits_any(ray, &br, t_min, t_max))
            || self.bvh.any(ray, t_min, t_max, |item| {
                self.bounded[item as usize]
                    .0
                    .hits_any(ray, &br, t_min, t_max)
            })
    }
}
