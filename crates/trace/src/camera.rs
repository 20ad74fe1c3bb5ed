//! The pinhole camera of the shading contract (Shirley §4.3, perspective views).
//!
//! w = normalize(eye − look_at), u = normalize(up × w), v = w × u, h = tan(fov/2) with `fov`
//! vertical, aspect = width/height. Pixel (i, j) — column i from the left, row j from the
//! top — with sample offset (sx, sy) ∈ [0,1)² maps to
//! a = (2(i+sx)/width − 1)·h·aspect, b = (1 − 2(j+sy)/height)·h, and the ray starts at the eye
//! with direction normalize(a·u + b·v − w).

use crate::error::TraceError;
use crate::ray::Ray;
use crate::scene::Camera;
use glam::DVec3;

/// The camera's orthonormal frame and image mapping, computed once per render.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraFrame {
    /// Eye position.
    pub eye: DVec3,
    /// Right.
    pub u: DVec3,
    /// Up.
    pub v: DVec3,
    /// Backwards (from the scene to the eye).
    pub w: DVec3,
    /// tan(fov/2).
    pub h: f64,
    /// width / height.
    pub aspect: f64,
    /// Image width in pixels.
    pub width: f64,
    /// Image height in pixels.
    pub height: f64,
}

impl CameraFrame {
    /// The frame for `camera` and an image of `width × height` (both at least 1).
    pub fn new(camera: &Camera, width: u32, height: u32) -> Result<Self, TraceError> {
        if width == 0 || height == 0 {
            return Err(TraceError::ZeroImageSize);
        }
        if !(camera.eye.is_finite() && camera.look_at.is_finite() && camera.up.is_finite()) {
            return Err(TraceError::BadCamera("eye, look_at or up is not finite"));
        }
        if !(camera.fov_deg > 0.0 && camera.fov_deg < 180.0) {
            return Err(TraceError::BadCamera(
                "fov must be strictly between 0 and 180 degrees",
            ));
        }
        let w = (camera.eye - camera.look_at)
            .try_normalize()
            .ok_or(TraceError::BadCamera("eye and look_at coincide"))?;
        let u = camera
            .up
            .cross(w)
            .try_normalize()
            .ok_or(TraceError::BadCamera(
                "up is zero or parallel to the view direction",
            ))?;
        let v = w.cross(u);
        Ok(Self {
            eye: camera.eye,
            u,
            v,
            w,
            h: (camera.fov_deg.to_radians() * 0.5).tan(),
            aspect: width as f64 / height as f64,
            width: width as f64,
            height: height as f64,
        })
    }

    /// The camera ray through pixel (i, j) at sample offset (sx, sy); its direction is unit.
    #[inline]
    pub fn ray(&self, i: u32, j: u32, sx: f64, sy: f64) -> Ray {
        let a = (2.0 * (i as f64 + sx) / self.width - 1.0) * self.h * self.aspect;
        let b = (1.0 - 2.0 * (j as f64 + sy) / self.height) * self.h;
        Ray::new(self.eye, (self.u * a + self.v * b - self.w).normalize())
    }
}
