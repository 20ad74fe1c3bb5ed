//! `scanray-trace`: the ray tracer of Shirley et al. ch. 4, made exact and fast.
//!
//! # Conventions
//! - Right-handed world space, `f64` throughout the analytic shapes ([`glam::DVec3`]).
//! - A [`Ray`] is `origin + t·dir`; `dir` need not be unit length unless a function says so.
//! - Intersection is split as in pbrt-v4: a cheap occlusion test ([`Shape::hits_any`]), a
//!   closest hit that returns only `t` and primitive data ([`Shape::intersect`]), and full
//!   surface data ([`Shape::surface`]) computed for the winning hit alone.
//!
//! # Modules
//! - [`ray`]: [`Ray`], [`Hit`], [`Surface`].
//! - [`aabb`]: axis-aligned bounds.
//! - [`shape`]: the [`Shape`] trait, one primitive per file.
//! - [`scene`]: the plain-data scene description that the renderer consumes.
//! - [`accel`]: bounding volume hierarchies.
#![forbid(unsafe_code)]

pub mod aabb;
pub mod accel;
pub mod ray;
pub mod scene;
pub mod shape;

pub use aabb::Aabb;
pub use glam::DVec3;
pub use ray::{Hit, Ray, Surface};
pub use shape::Shape;
