//! Whitted-style Phong shading: the exact contract that `scanray render` implements
//! (Shirley §4.5–4.8 and §13.1, with the lecture's conventions).
//!
//! At the closest hit P of a ray with unit direction D (only hits with t > 0 beyond the
//! self-intersection offset count), with the unit shading normal N flipped so that N·D < 0,
//! V = −D, and material (C, k_a, k_d, k_s, n, k_r, k_t, ior):
//!
//! ```text
//! I = k_a·C∘I_a
//!   + Σ over unshadowed lights [ k_d·C∘I_L·max(0, N·L) + k_s·I_L·max(0, R·V)^n ]
//!   + k_r·trace(reflect(D)) + k_t·trace(refract(D))
//! R = 2(N·L)N − L,   reflect(D) = D − 2(D·N)N
//! ```
//!
//! - ∘ is the per-channel product; there is no distance falloff; a miss returns the
//!   background colour.
//! - A point light at `pos` has L = normalize(pos − P) and is shadowed when any object hits
//!   the open segment from P to `pos`. A directional light shining along `direction` has
//!   L = −normalize(direction) and is shadowed by any hit along L. Every object occludes —
//!   transmissive ones and the shaded object itself included.
//! - A light with N·L <= 0 contributes nothing (its diffuse term is 0 and the specular term
//!   counts only where N·L > 0), so no shadow ray is cast for it.
//! - Reflection and refraction recurse only while depth < max_depth; camera rays have
//!   depth 0. At a hit with depth = max_depth both terms are 0 (not the background), so
//!   max_depth = 0 means local shading only. A term whose coefficient is 0 is not traced.
//! - refract(D) follows Snell's law with η = 1/ior when entering (geometric normal · D < 0)
//!   and η = ior when leaving: with cos θᵢ = −N·D and k = 1 − η²(1 − cos²θᵢ), the direction
//!   is η·D + (η·cos θᵢ − √k)·N; when k < 0 (total internal reflection) it is reflect(D).
//! - Secondary rays (shadow, reflection, refraction) start at
//!   [`offset_ray_origin`]`(P, error(P), N_g, direction)`: P pushed off the surface, towards
//!   the side the ray leaves to, by its rounding-error bound.
//! - A per-primitive material from [`Shape::material`](crate::Shape::material) overrides the
//!   object's when it names an existing material.

use crate::intersect::SceneIntersector;
use crate::ray::Ray;
use crate::robust::offset_ray_origin;
use crate::scene::{Light, Material, Scene};
use glam::DVec3;

/// A light prepared for shading.
#[derive(Debug, Clone, Copy)]
enum PreparedLight {
    Point { position: DVec3, color: DVec3 },
    Directional { to_light: DVec3, color: DVec3 },
}

/// Traces rays through a scene by the shading contract of this module.
#[derive(Debug, Clone)]
pub struct Tracer<'a> {
    scene: &'a Scene,
    intersector: SceneIntersector<'a>,
    lights: Vec<PreparedLight>,
}

impl<'a> Tracer<'a> {
    /// Prepares `scene`, which should have passed [`crate::render::validate`] (objects with
    /// a material index out of range use the first material, or black when there is none).
    pub fn new(scene: &'a Scene) -> Self {
        let lights = scene
            .lights
            .iter()
            .map(|l| match *l {
                Light::Point { position, color } => PreparedLight::Point { position, color },
                Light::Directional { direction, color } => PreparedLight::Directional {
                    to_light: -direction.normalize_or_zero(),
                    color,
                },
            })
            .collect();
        Self {
            scene,
            intersector: SceneIntersector::new(&scene.objects),
            lights,
        }
    }

    /// The scene intersector.
    pub fn intersector(&self) -> &SceneIntersector<'a> {
        &self.intersector
    }

    /// The radiance along `ray` (any nonzero direction) at recursion depth `depth`;
    /// `rays` counts every ray cast (this one, shadow rays and secondary rays).
    pub fn trace(&self, ray: &Ray, depth: u32, rays: &mut u64) -> DVec3 {
        *rays += 1;
        let Some(oh) = self.intersector.closest(ray, 0.0, f64::INFINITY) else {
            return self.scene.world.background;
        };
        let object = &self.intersector.objects()[oh.object];
        let surface = object.shape.surface(ray, &oh.hit);
        let m = self.material(
            object
                .shape
                .material(&oh.hit)
                .filter(|&k| k < self.scene.materials.len())
                .unwrap_or(object.material),
        );
        let d = ray.dir.normalize();
        let p = surface.point;
        let err = surface.point_error;
        let ng = surface.geometric_normal;
        let mut n = surface.shading_normal;
        if n.dot(d) > 0.0 {
            n = -n;
        }
        let v = -d;

        let mut color = m.ambient * m.color * self.scene.world.ambient;
        for light in &self.lights {
            let (l, intensity) = match *light {
                PreparedLight::Point { position, color } => ((position - p).normalize(), color),
                PreparedLight::Directional { to_light, color } => (to_light, color),
            };
            let ndl = n.dot(l);
            if ndl <= 0.0 || ndl.is_nan() {
                continue;
            }
            let origin = offset_ray_origin(p, err, ng, l);
            *rays += 1;
            let shadowed = match *light {
                PreparedLight::Point { position, .. } => {
                    self.intersector
                        .any_hit(&Ray::new(origin, position - origin), 0.0, 1.0)
                }
                PreparedLight::Directional { .. } => {
                    self.intersector
                        .any_hit(&Ray::new(origin, l), 0.0, f64::INFINITY)
                }
            };
            if shadowed {
                continue;
            }
            color += m.diffuse * ndl * m.color * intensity;
            if m.specular != 0.0 {
                let r = 2.0 * ndl * n - l;
                let rv = r.dot(v).max(0.0);
                color += m.specular * rv.powf(m.shininess) * intensity;
            }
        }

        if depth < self.scene.image.max_depth {
            if m.reflect != 0.0 {
                let r = reflect(d, n);
                let o = offset_ray_origin(p, err, ng, r);
                color += m.reflect * self.trace(&Ray::new(o, r), depth + 1, rays);
            }
            if m.transmit != 0.0 {
                let entering = ng.dot(d) < 0.0;
                let eta = if entering { 1.0 / m.ior } else { m.ior };
                let t = refract(d, n, eta);
                let o = offset_ray_origin(p, err, ng, t);
                color += m.transmit * self.trace(&Ray::new(o, t), depth + 1, rays);
            }
        }
        color
    }

    fn material(&self, k: usize) -> Material {
        self.scene
            .materials
            .get(k)
            .or_else(|| self.scene.materials.first())
            .copied()
            .unwrap_or(Material::with_color(DVec3::ZERO))
    }
}

/// The mirror direction D − 2(D·N)N.
#[inline]
pub fn reflect(d: DVec3, n: DVec3) -> DVec3 {
    d - 2.0 * d.dot(n) * n
}

/// Snell refraction of unit `d` through unit `n` (with N·D <= 0) for the ratio
/// η = n₁/n₂; total internal reflection returns [`reflect`]`(d, n)`. The result is unit.
#[inline]
pub fn refract(d: DVec3, n: DVec3, eta: f64) -> DVec3 {
    let cos_i = -n.dot(d);
    let k = 1.0 - eta * eta * (1.0 - cos_i * cos_i);
    if k < 0.0 {
        return reflect(d, n);
    }
    (eta * d + (eta * cos_i - k.sqrt()) * n).normalize()
}
