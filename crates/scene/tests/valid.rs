//! Valid scenes parse to exactly the values written, with the documented defaults for the
//! rest; every example scene and the built-in demo parse.

use scanray_scene::demo_scene;
use scanray_scene::parse_scene;
use scanray_trace::{DVec3, Ray};
use scanray_trace::{Light, Material};
use std::path::Path;

const FULL: &str = r#"
[camera]
eye = [0, 1, 6]
look_at = [0, 0.5, 0]
up = [0, 1, 0]
fov = 45          # vertical, degrees
[image]
width = 640
height = 480
samples = 4
max_depth = 3
[world]
background = [0.05, 0.05, 0.1]
ambient = [0.2, 0.2, 0.2]
[materials.red]
color = [0.9, 0.1, 0.1]
ambient = 0.15
diffuse = 0.7
specular = 0.4
shininess = 32
reflect = 0.25
transmit = 0.5
ior = 1.5
[materials.plain]
color = [1, 1, 1]
[[lights]]
type = "point"
position = [5, 8, 5]
color = [1, 0.5, 0.25]
[[lights]]
type = "directional"
direction = [0, -1, 0]
color = [0.5, 0.5, 0.5]
[[objects]]
type = "sphere"
center = [0, 1, 0]
radius = 1
material = "red"
[[objects]]
type = "plane"
normal = [0, 2, 0]
point = [0, -1, 0]
material = "plain"
[[objects]]
type = "plane"
coefficients = [0, 0, 1, -5]
material = "plain"
[[objects]]
type = "triangle"
vertices = [[0, 0, 0], [1, 0, 0], [0, 1, 0]]
material = "red"
[[objects]]
type = "polygon"
vertices = [[0, 0, 0], [2, 0, 0], [2, 2, 0], [1, 1, 0], [0, 2, 0]]
material = "plain"
[[objects]]
type = "box"
min = [-1, -2, -3]
max = [1, 2, 3]
material = "red"
"#;

#[test]
fn full_scene_values() {
    let s = parse_scene(FULL, "full.toml", Path::new(".")).unwrap();
    assert_eq!(s.camera.eye, DVec3::new(0.0, 1.0, 6.0));
    assert_eq!(s.camera.look_at, DVec3::new(0.0, 0.5, 0.0));
    assert_eq!(s.camera.up, DVec3::Y);
    assert_eq!(s.camera.fov_deg, 45.0);
    assert_eq!((s.image.width, s.image.height), (640, 480));
    assert_eq!((s.image.samples, s.image.max_depth), (4, 3));
    assert_eq!(s.world.background, DVec3::new(0.05, 0.05, 0.1));
    assert_eq!(s.world.ambient, DVec3::splat(0.2));
    assert_eq!(s.materials.len(), 2);
    let red = Material {
        color: DVec3::new(0.9, 0.1, 0.1),
        ambient: 0.15,
        diffuse: 0.7,
        specular: 0.4,
        shininess: 32.0,
        reflect: 0.25,
        transmit: 0.5,
        ior: 1.5,
    };
    assert_eq!(s.materials[0], red);
    // Unset material keys take POV-Ray's finish defaults.
    let plain = Material {
        color: DVec3::ONE,
        ambient: 0.1,
        diffuse: 0.6,
        specular: 0.0,
        shininess: 40.0,
        reflect: 0.0,
        transmit: 0.0,
        ior: 1.0,
    };
    assert_eq!(s.materials[1], plain);
    assert_eq!(
        s.lights,
        vec![
            Light::Point {
                position: DVec3::new(5.0, 8.0, 5.0),
                color: DVec3::new(1.0, 0.5, 0.25)
            },
            Light::Directional {
                direction: DVec3::NEG_Y,
                color: DVec3::splat(0.5)
            },
        ]
    );
    let mats: Vec<usize> = s.objects.iter().map(|o| o.material).collect();
    assert_eq!(mats, [0, 1, 1, 0, 1, 0]);

    // The shapes are the ones written: probe each with a ray whose answer is known.
    let down = |x: f64, z: f64| Ray::new(DVec3::new(x, 10.0, z), DVec3::NEG_Y);
    let sphere = &s.objects[0].shape;
    let hit = sphere
        .intersect(&down(0.0, 0.0), 0.0, f64::INFINITY)
        .unwrap();
    assert!((hit.t - 8.0).abs() < 1e-12, "sphere top at y = 2");
    let floor = &s.objects[1].shape;
    let hit = floor
        .intersect(&down(3.0, 4.0), 0.0, f64::INFINITY)
        .unwrap();
    assert!((hit.t - 11.0).abs() < 1e-12, "plane y = -1");
    let wall = &s.objects[2].shape;
    let toward = Ray::new(DVec3::new(0.3, 0.2, 0.0), DVec3::NEG_Z);
    let hit = wall.intersect(&toward, 0.0, f64::INFINITY).unwrap();
    assert!((hit.t - 5.0).abs() < 1e-12, "plane z = -5");
    let tri = &s.objects[3].shape;
    let front = |x: f64, y: f64| Ray::new(DVec3::new(x, y, 3.0), DVec3::NEG_Z);
    assert!(tri
        .intersect(&front(0.2, 0.2), 0.0, f64::INFINITY)
        .is_some());
    assert!(tri
        .intersect(&front(0.6, 0.6), 0.0, f64::INFINITY)
        .is_none());
    // The concave polygon has a notch above (1, 1).
    let poly = &s.objects[4].shape;
    assert!(poly
        .intersect(&front(0.5, 1.0), 0.0, f64::INFINITY)
        .is_some());
    assert!(poly
        .intersect(&front(1.0, 1.5), 0.0, f64::INFINITY)
        .is_none());
    let b = s.objects[5].shape.bounds();
    assert_eq!(
        (b.min, b.max),
        (DVec3::new(-1.0, -2.0, -3.0), DVec3::new(1.0, 2.0, 3.0))
    );
}

#[test]
fn defaults_of_a_minimal_scene() {
    let text = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 60\n[image]\nwidth = 8\nheight = 6\n";
    let s = parse_scene(text, "min.toml", Path::new(".")).unwrap();
    assert_eq!((s.image.samples, s.image.max_depth), (1, 5));
    assert_eq!(s.world.background, DVec3::ZERO);
    assert_eq!(s.world.ambient, DVec3::ONE);
    assert!(s.materials.is_empty() && s.lights.is_empty() && s.objects.is_empty());
}

#[test]
fn demo_and_examples_parse() {
    let demo = demo_scene().unwrap();
    assert_eq!((demo.image.width, demo.image.height), (640, 480));
    assert!(demo.objects.len() >= 8);
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/scenes");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            scanray_scene::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 4, "expected at least 4 example scenes, found {n}");
}
