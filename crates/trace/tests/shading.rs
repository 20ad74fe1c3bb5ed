//! Analytic checks of the shading contract: closed forms for the diffuse and specular
//! terms, pure ambient, mirrors seeing a known colour, the depth rule, shadows, and Snell's
//! law through a glass slab.

use common::v;
use scanray_testkit::scenes as common;
use scanray_trace::CameraFrame;
use scanray_trace::*;
use scanray_trace::{refract, Tracer};
use scanray_trace::{render, RenderOptions};
use scanray_trace::{AxisBox, Plane, Sphere};
use scanray_trace::{DVec3, Ray, Shape};
use std::sync::Arc;

fn scene(objects: Vec<Object>, materials: Vec<Material>, lights: Vec<Light>) -> Scene {
    Scene {
        camera: Camera {
            eye: v(0.0, 0.0, 5.0),
            look_at: DVec3::ZERO,
            up: DVec3::Y,
            fov_deg: 30.0,
        },
        image: ImageSettings {
            width: 5,
            height: 5,
            samples: 1,
            max_depth: 5,
        },
        world: World {
            background: v(0.3, 0.6, 0.9),
            ambient: v(0.5, 0.25, 1.0),
        },
        materials,
        lights,
        objects,
    }
}

fn obj(shape: impl Shape + 'static, material: usize) -> Object {
    Object {
        shape: Arc::new(shape),
        material,
    }
}

fn close(a: [f32; 3], b: DVec3, tol: f64) -> bool {
    (0..3).all(|k| (a[k] as f64 - b[k]).abs() <= tol)
}

#[test]
fn centre_pixel_diffuse_and_specular_closed_form() {
    let m = Material {
        color: v(0.9, 0.5, 0.2),
        ambient: 0.1,
        diffuse: 0.7,
        specular: 0.4,
        shininess: 8.0,
        reflect: 0.0,
        transmit: 0.0,
        ior: 1.0,
    };
    let il = v(1.0, 0.8, 0.6);
    // light at (3, 0, 5): from P = (0, 0, 1), L = (0.6, 0, 0.8), N = V = (0, 0, 1),
    // R = 2(N·L)N − L = (−0.6, 0, 0.8), R·V = 0.8
    let s = scene(
        vec![obj(Sphere::new(DVec3::ZERO, 1.0).unwrap(), 0)],
        vec![m],
        vec![Light::Point {
            position: v(3.0, 0.0, 5.0),
            color: il,
        }],
    );
    let img = render(&s, &RenderOptions::default()).unwrap();
    let ia = s.world.ambient;
    let expect = m.ambient * m.color * ia
        + m.diffuse * m.color * il * 0.8
        + m.specular * il * 0.8f64.powf(8.0);
    let got = img.get(2, 2).unwrap();
    assert!(close(got, expect, 1e-6), "{got:?} vs {expect}");
    // a corner pixel misses: background
    assert!(close(img.get(0, 0).unwrap(), s.world.background, 1e-7));
}

#[test]
fn pure_ambient_scene() {
    let m = Material {
        ambient: 0.7,
        ..Material::with_color(v(0.2, 0.4, 0.8))
    };
    let s = scene(
        vec![obj(Sphere::new(DVec3::ZERO, 1.0).unwrap(), 0)],
        vec![m],
        vec![],
    );
    let img = render(&s, &RenderOptions::default()).unwrap();
    let hit = m.ambient * m.color * s.world.ambient;
    let frame = CameraFrame::new(&s.camera, 5, 5).unwrap();
    let sphere = Sphere::new(DVec3::ZERO, 1.0).unwrap();
    for j in 0..5 {
        for i in 0..5 {
            let r = frame.ray(i, j, 0.5, 0.5);
            let expect = if sphere.hits_any(&r, 0.0, f64::INFINITY) {
                hit
            } else {
                s.world.background
            };
            assert!(close(img.get(i, j).unwrap(), expect, 1e-7), "pixel {i},{j}");
        }
    }
}

#[test]
fn mirror_sees_the_background_and_depth_limit_cuts_it() {
    // a mirror plane facing the camera: the reflected centre ray goes back past the eye
    let mirror = Material {
        ambient: 0.0,
        diffuse: 0.0,
        reflect: 0.5,
        ..Material::with_color(v(1.0, 1.0, 1.0))
    };
    let mut s = scene(
        vec![obj(
            Plane::from_normal_point(DVec3::Z, DVec3::ZERO).unwrap(),
            0,
        )],
        vec![mirror],
        vec![],
    );
    let img = render(&s, &RenderOptions::default()).unwrap();
    assert!(close(
        img.get(2, 2).unwrap(),
        0.5 * s.world.background,
        1e-7
    ));
    // a red ambient sphere behind the eye is what the mirror shows
    s.materials.push(Material {
        ambient: 1.0,
        ..Material::with_color(v(1.0, 0.0, 0.0))
    });
    s.objects
        .push(obj(Sphere::new(v(0.0, 0.0, 20.0), 3.0).unwrap(), 1));
    let img = render(&s, &RenderOptions::default()).unwrap();
    let red = 0.5 * v(1.0, 0.0, 0.0) * s.world.ambient;
    assert!(
        close(img.get(2, 2).unwrap(), red, 1e-7),
        "{:?}",
        img.get(2, 2)
    );
    // max_depth = 0: local shading only, the mirror term is 0 (not the background)
    s.image.max_depth = 0;
    let img = render(&s, &RenderOptions::default()).unwrap();
    assert!(close(img.get(2, 2).unwrap(), DVec3::ZERO, 0.0));
}

#[test]
fn shadows_from_point_and_directional_lights() {
    let m = Material {
        ambient: 0.2,
        diffuse: 0.8,
        ..Material::with_color(v(1.0, 1.0, 1.0))
    };
    // a floor box top at y = 0 is the screen; a small sphere above the centre blocks a light
    // straight above, and a directional light straight down
    for light in [
        Light::Point {
            position: v(0.0, 10.0, 0.0),
            color: DVec3::ONE,
        },
        Light::Directional {
            direction: v(0.0, -1.0, 0.0),
            color: DVec3::ONE,
        },
    ] {
        let mut s = scene(
            vec![
                obj(AxisBox::new(v(-5., -1., -5.), v(5., 0., 5.)).unwrap(), 0),
                obj(Sphere::new(v(0.0, 2.0, 0.0), 0.5).unwrap(), 0),
            ],
            vec![m],
            vec![light],
        );
        s.camera = Camera {
            eye: v(0.0, 1.0, 8.0),
            look_at: v(0.0, 0.0, 0.0),
            up: DVec3::Y,
            fov_deg: 20.0,
        };
        s.world.ambient = DVec3::ONE;
        let tracer = Tracer::new(&s);
        let mut rays = 0;
        // aim at the floor point under the sphere from the side: shadowed
        let p = v(0.0, 0.0, 0.0);
        let o = v(0.0, 1.0, 8.0);
        let c = tracer.trace(&Ray::new(o, (p - o).normalize()), 0, &mut rays);
        assert!((c - v(0.2, 0.2, 0.2)).abs().max_element() < 1e-12, "{c}");
        // a floor point away from the shadow: lit, with N = +y
        let p = v(3.0, 0.0, 1.0);
        let ndl = match s.lights[0] {
            Light::Point { position, .. } => (position - p).normalize().y,
            Light::Directional { .. } => 1.0,
        };
        let c = tracer.trace(&Ray::new(o, (p - o).normalize()), 0, &mut rays);
        assert!(
            (c - DVec3::splat(0.2 + 0.8 * ndl)).abs().max_element() < 1e-12,
            "{c}"
        );
        assert!(rays >= 4);
    }
}

#[test]
fn light_behind_the_surface_and_self_shadowing() {
    // the light is inside the sphere: the outside sees only ambient (shadowed by the sphere
    // itself, and N·L < 0 on the far side anyway)
    let m = Material::with_color(v(1.0, 1.0, 1.0));
    let s = scene(
        vec![obj(Sphere::new(DVec3::ZERO, 1.0).unwrap(), 0)],
        vec![m],
        vec![Light::Point {
            position: v(0.0, 0.0, 0.5),
            color: DVec3::ONE,
        }],
    );
    let img = render(&s, &RenderOptions::default()).unwrap();
    assert!(close(img.get(2, 2).unwrap(), 0.1 * s.world.ambient, 1e-7));
}

#[test]
fn refraction_follows_snell_and_a_slab_is_transparent() {
    // Snell: sin θt = η sin θi
    for &(eta, deg) in &[(1.0 / 1.5, 30.0f64), (1.0 / 1.33, 60.0), (1.5, 20.0)] {
        let th = deg.to_radians();
        let d = v(th.sin(), -th.cos(), 0.0);
        let n = DVec3::Y;
        let t = refract(d, n, eta);
        assert!((t.length() - 1.0).abs() < 1e-15);
        assert!((t.x - eta * th.sin()).abs() < 1e-15, "{t}");
        assert!(t.y < 0.0);
    }
    // total internal reflection reflects
    let th = 60f64.to_radians();
    let d = v(th.sin(), -th.cos(), 0.0);
    let t = refract(d, DVec3::Y, 1.5);
    assert!((t - v(th.sin(), th.cos(), 0.0)).length() < 1e-15);

    // a glass slab with k_t = 1 and no local terms: rays leave parallel to how they came,
    // so a slanted ray sees the background it was heading for, undimmed
    let glass = Material {
        ambient: 0.0,
        diffuse: 0.0,
        transmit: 1.0,
        ior: 1.5,
        ..Material::with_color(DVec3::ONE)
    };
    let s = scene(
        vec![obj(
            AxisBox::new(v(-10., -10., -0.5), v(10., 10., 0.5)).unwrap(),
            0,
        )],
        vec![glass],
        vec![],
    );
    let tracer = Tracer::new(&s);
    let mut rays = 0;
    let d = v(0.3, -0.2, -1.0).normalize();
    let c = tracer.trace(&Ray::new(v(0.0, 0.0, 3.0), d), 0, &mut rays);
    assert!((c - s.world.background).abs().max_element() < 1e-15, "{c}");
    assert_eq!(rays, 3, "camera ray, refraction in, refraction out");
}
