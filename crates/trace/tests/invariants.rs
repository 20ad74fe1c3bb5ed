//! Property tests (proptest): for arbitrary rays — including zero, ±0 and huge components —
//! every primitive agrees between `intersect` and `hits_any`, never panics, returns t inside
//! the interval, a unit normal and a point on the ray; sample offsets stay in [0,1)² and
//! camera rays are unit.

use proptest::prelude::*;
use scanray_trace::Camera;
use scanray_trace::CameraFrame;
use scanray_trace::SamplePattern;
use scanray_trace::{AxisBox, Plane, Polygon, Sphere, Triangle};
use scanray_trace::{DVec3, Ray, Shape};

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        -10.0..10.0f64,
        Just(0.0),
        Just(-0.0),
        Just(1.0),
        Just(-1.0),
        (-1e6..1e6f64),
    ]
}

fn vec3() -> impl Strategy<Value = DVec3> {
    (coord(), coord(), coord()).prop_map(|(x, y, z)| DVec3::new(x, y, z))
}

fn shapes() -> Vec<Box<dyn Shape>> {
    let v = DVec3::new;
    vec![
        Box::new(Sphere::new(v(0.5, -0.25, 1.0), 1.5).unwrap()),
        Box::new(Plane::from_coefficients([1.0, 2.0, -0.5, 0.75]).unwrap()),
        Box::new(Triangle::new(v(-1., 0., 0.), v(1., 0., 0.), v(0., 1., 1.)).unwrap()),
        Box::new(
            Polygon::new(vec![
                v(-1., -1., 0.),
                v(1., -1., 0.),
                v(0., 0., 0.),
                v(1., 1., 0.),
                v(-1., 1., 0.),
            ])
            .unwrap(),
        ),
        Box::new(AxisBox::new(v(-1., -1., -1.), v(1., 0., 2.)).unwrap()),
    ]
}

proptest! {
    #[test]
    fn primitives_are_consistent(o in vec3(), d in vec3(), t_min in prop_oneof![Just(0.0), 0.0..1.0f64]) {
        prop_assume!(d != DVec3::ZERO);
        let ray = Ray::new(o, d);
        for s in shapes() {
            let h = s.intersect(&ray, t_min, f64::INFINITY);
            prop_assert_eq!(h.is_some(), s.hits_any(&ray, t_min, f64::INFINITY), "{:?}", s);
            if let Some(h) = h {
                prop_assert!(h.t > t_min && h.t.is_finite());
                let surf = s.surface(&ray, &h);
                prop_assert!((surf.geometric_normal.length() - 1.0).abs() < 1e-12);
                let p = ray.at(h.t);
                prop_assert!((surf.point - p).length() <= 1e-6 * (1.0 + p.length()),
                    "{:?}: point {} vs ray {}", s, surf.point, p);
                prop_assert!(surf.point_error.is_finite() && surf.point_error.min_element() >= 0.0);
                // a shorter interval that excludes the hit misses it
                prop_assert!(!matches!(s.intersect(&ray, t_min, h.t), Some(g) if g.t >= h.t));
            }
        }
    }

    #[test]
    fn offsets_and_camera_rays(i in 0u32..4000, j in 0u32..4000, n in 1u32..40, s in 0u32..40) {
        let p = SamplePattern::new(n);
        let (sx, sy) = p.offset(i, j, s % n);
        prop_assert!((0.0..1.0).contains(&sx) && (0.0..1.0).contains(&sy));
        let cam = Camera { eye: DVec3::new(1., 2., 3.), look_at: DVec3::ZERO, up: DVec3::Y, fov_deg: 60.0 };
        let f = CameraFrame::new(&cam, 4000, 3000).unwrap();
        let r = f.ray(i, j, sx, sy);
        prop_assert!((r.dir.length() - 1.0).abs() < 1e-15);
    }
}
