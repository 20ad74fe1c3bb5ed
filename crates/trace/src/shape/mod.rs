//! The [`Shape`] interface and one primitive per file.
//!
//! Every shape answers three questions, cheapest first (pbrt-v4's split): does the ray hit
//! anything in `(t_min, t_max)` ([`Shape::hits_any`], for shadow rays); where is the closest
//! hit ([`Shape::intersect`], returning only a [`Hit`]); and what is the surface there
//! ([`Shape::surface`], for the winner only).

use crate::{Aabb, Hit, Ray, Surface};

/// A ray-intersectable primitive (or a group of them, such as a mesh).
pub trait Shape: Send + Sync + std::fmt::Debug {
    /// Conservative world-space bounds. Unbounded shapes (planes) return infinite bounds.
    fn bounds(&self) -> Aabb;

    /// The closest hit with `t_min < t < t_max`, or `None`.
    fn intersect(&self, ray: &Ray, t_min: f64, t_max: f64) -> Option<Hit>;

    /// True when any hit has `t_min < t < t_max`. May stop at the first one found.
    fn hits_any(&self, ray: &Ray, t_min: f64, t_max: f64) -> bool {
        self.intersect(ray, t_min, t_max).is_some()
    }

    /// Surface data for a hit this shape returned for `ray`.
    fn surface(&self, ray: &Ray, hit: &Hit) -> Surface;

    /// A per-primitive material (an index into `Scene::materials`) that overrides the
    /// object's own, as for meshes whose faces carry MTL materials. `None` by default.
    fn material(&self, _hit: &Hit) -> Option<usize> {
        None
    }
}
