//! Shared test fixtures: a demo-like scene builder with a scale factor, and 8-bit encoding.

use scanray_trace::{
    AxisBox, Camera, DVec3, ImageSettings, Light, Material, Object, Plane, Polygon, Scene, Shape,
    Sphere, Triangle, World,
};
use std::sync::Arc;

/// `DVec3::new(x, y, z)`, short for fixtures.
pub fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// A scene like the lecture's "Images with Planes and Polygons": spheres, a floor plane, a
/// concave polygon, triangles, a box, two lights (point and directional), a mirror sphere and
/// a glass sphere. Every length is multiplied by `s`.
pub fn demo_scene(width: u32, height: u32, samples: u32, s: f64) -> Scene {
    let mut materials = vec![
        Material {
            specular: 0.4,
            shininess: 32.0,
            diffuse: 0.7,
            ..Material::with_color(v(0.9, 0.15, 0.1))
        },
        Material::with_color(v(0.8, 0.8, 0.75)),
        Material {
            reflect: 0.8,
            diffuse: 0.1,
            specular: 0.5,
            ..Material::with_color(v(0.9, 0.9, 0.9))
        },
        Material {
            specular: 0.3,
            ..Material::with_color(v(0.1, 0.6, 0.2))
        },
        Material {
            transmit: 0.9,
            diffuse: 0.05,
            specular: 0.6,
            shininess: 80.0,
            ior: 1.5,
            ..Material::with_color(v(0.9, 0.95, 1.0))
        },
        Material::with_color(v(0.2, 0.3, 0.9)),
    ];
    materials[1].ambient = 0.15;
    let obj = |shape: Arc<dyn Shape>, material| Object { shape, material };
    let objects = vec![
        obj(
            Arc::new(Plane::from_normal_point(DVec3::Y, v(0.0, 0.0, 0.0) * s).unwrap()),
            1,
        ),
        obj(
            Arc::new(Sphere::new(v(-1.2, 1.0, 0.0) * s, 1.0 * s).unwrap()),
            0,
        ),
        obj(
            Arc::new(Sphere::new(v(1.3, 0.8, -0.6) * s, 0.8 * s).unwrap()),
            2,
        ),
        obj(
            Arc::new(Sphere::new(v(0.4, 0.5, 1.6) * s, 0.5 * s).unwrap()),
            4,
        ),
        obj(
            Arc::new(AxisBox::new(v(-3.2, 0.0, -1.8) * s, v(-2.2, 1.4, -0.8) * s).unwrap()),
            5,
        ),
        obj(
            Arc::new(
                Triangle::new(
                    v(2.2, 0.0, 1.0) * s,
                    v(3.2, 0.0, 0.6) * s,
                    v(2.7, 1.5, 0.8) * s,
                )
                .unwrap(),
            ),
            3,
        ),
        obj(
            Arc::new(
                Triangle::new(
                    v(-0.5, 0.0, -2.5) * s,
                    v(0.5, 0.0, -2.5) * s,
                    v(0.0, 0.9, -2.6) * s,
                )
                .unwrap(),
            ),
            3,
        ),
        // a concave "arrow" polygon standing behind the scene
        obj(
            Arc::new(
                Polygon::new(
                    [
                        (-2.0, 1.5),
                        (0.0, 3.2),
                        (2.0, 1.5),
                        (2.0, 2.1),
                        (0.0, 3.8),
                        (-2.0, 2.1),
                    ]
                    .iter()
                    .map(|&(x, y)| v(x, y, -3.0) * s)
                    .collect(),
                )
                .unwrap(),
            ),
            0,
        ),
    ];
    Scene {
        camera: Camera {
            eye: v(0.0, 1.6, 6.0) * s,
            look_at: v(0.0, 0.8, 0.0) * s,
            up: DVec3::Y,
            fov_deg: 45.0,
        },
        image: ImageSettings {
            width,
            height,
            samples,
            max_depth: 5,
        },
        world: World {
            background: v(0.05, 0.05, 0.1),
            ambient: v(0.3, 0.3, 0.3),
        },
        materials,
        lights: vec![
            Light::Point {
                position: v(4.0, 6.0, 5.0) * s,
                color: v(0.8, 0.8, 0.8),
            },
            Light::Directional {
                direction: v(-1.0, -2.0, -0.5),
                color: v(0.3, 0.3, 0.35),
            },
        ],
        objects,
    }
}

/// IEC 61966-2-1 sRGB encoding to 8 bits (clamped).
pub fn srgb8(x: f32) -> u8 {
    let x = x.clamp(0.0, 1.0) as f64;
    let e = if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0).round() as u8
}
