//! The plain-data scene that the renderer consumes. The scene-file crate builds it; this
//! crate never parses text.
//!
//! Defaults follow the scene-file contract: samples 1, max_depth 5; materials ambient 0.1,
//! diffuse 0.6, specular 0, shininess 40, reflect 0, transmit 0, ior 1 (POV-Ray's finish
//! defaults); background black; ambient light \[1,1,1\].

use crate::shape::Shape;
use glam::DVec3;
use std::sync::Arc;

/// The pinhole camera of the shading contract.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position.
    pub eye: DVec3,
    /// Point looked at.
    pub look_at: DVec3,
    /// Up hint.
    pub up: DVec3,
    /// Vertical field of view, degrees.
    pub fov_deg: f64,
}

/// Image settings.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ImageSettings {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Rays per pixel.
    pub samples: u32,
    /// Recursion limit for reflection and refraction (camera rays have depth 0).
    pub max_depth: u32,
}

/// Global lighting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct World {
    /// Colour of rays that miss everything.
    pub background: DVec3,
    /// Ambient light I_a.
    pub ambient: DVec3,
}

/// A Phong material (C, k_a, k_d, k_s, n, k_r, k_t, ior).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Surface colour C.
    pub color: DVec3,
    /// k_a.
    pub ambient: f64,
    /// k_d.
    pub diffuse: f64,
    /// k_s.
    pub specular: f64,
    /// Phong exponent n.
    pub shininess: f64,
    /// k_r.
    pub reflect: f64,
    /// k_t.
    pub transmit: f64,
    /// Index of refraction.
    pub ior: f64,
}

impl Material {
    /// A material of colour `color` with the documented defaults.
    pub const fn with_color(color: DVec3) -> Self {
        Self {
            color,
            ambient: 0.1,
            diffuse: 0.6,
            specular: 0.0,
            shininess: 40.0,
            reflect: 0.0,
            transmit: 0.0,
            ior: 1.0,
        }
    }
}

/// A light source. There is no distance falloff.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Light {
    /// A point light at `position`.
    Point {
        /// Position.
        position: DVec3,
        /// Intensity I_L.
        color: DVec3,
    },
    /// A directional light shining along `direction`.
    Directional {
        /// Direction the light travels.
        direction: DVec3,
        /// Intensity I_L.
        color: DVec3,
    },
}

/// An object: a shape and the index of its material in [`Scene::materials`].
#[derive(Debug, Clone)]
pub struct Object {
    /// The geometry.
    pub shape: Arc<dyn Shape>,
    /// Index into [`Scene::materials`].
    pub material: usize,
}

/// Everything the renderer needs.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The camera.
    pub camera: Camera,
    /// Image size and sampling.
    pub image: ImageSettings,
    /// Background and ambient light.
    pub world: World,
    /// Materials, indexed by [`Object::material`].
    pub materials: Vec<Material>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Objects.
    pub objects: Vec<Object>,
}
