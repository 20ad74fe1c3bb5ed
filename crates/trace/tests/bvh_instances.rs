//! The scene-level BVH and mesh instancing.
//! - The BVH-backed [`SceneIntersector`] gives exactly the linear loop's answer (least t,
//!   then lowest object index) on scenes of many spheres, triangles, boxes and planes.
//! - Instanced, transformed meshes (one shared BVH, many transforms) hit where brute force
//!   over the transformed triangles (f64 watertight [`Triangle`]) hits: same object and
//!   `t` within 1e-5 relative, away from triangle edges (where f32 and f64 may differ).

use scanray_testkit::bvh as support;

use glam::DVec3;
use rand::Rng;
use scanray_trace::Object;
use scanray_trace::SceneIntersector;
use scanray_trace::{AxisBox, MeshData, MeshShape, MeshTransform, Plane, Sphere, Triangle};
use scanray_trace::{Ray, Shape};
use std::sync::Arc;
use support::*;

fn v(p: [f32; 3]) -> DVec3 {
    DVec3::new(p[0].into(), p[1].into(), p[2].into())
}

fn rand_ray(r: &mut rand_pcg::Pcg64, s: f32) -> Ray {
    let o = point(r, -s, s);
    let t = point(r, -s / 2.0, s / 2.0);
    Ray::new(v(o), v(t) - v(o))
}

fn linear(objects: &[Object], ray: &Ray, t_min: f64, t_max: f64) -> Option<(usize, f64)> {
    let mut best = None;
    let mut limit = t_max;
    for (i, o) in objects.iter().enumerate() {
        if let Some(h) = o.shape.intersect(ray, t_min, limit) {
            best = Some((i, h.t));
            limit = h.t;
        }
    }
    best
}

#[test]
fn scene_bvh_equals_linear_loop() {
    let mut r = rng(31);
    let mut objects = Vec::new();
    for k in 0..400 {
        let c = v(point(&mut r, -10.0, 10.0));
        let shape: Arc<dyn Shape> = match k % 4 {
            0 => Arc::new(Sphere::new(c, r.gen_range(0.1..1.5)).unwrap()),
            1 => Arc::new(AxisBox::new(c, c + v(point(&mut r, 0.1, 2.0))).unwrap()),
            // duplicates of the previous object at a higher index: ties must go to the lower
            2 => objects.last().map(|o: &Object| o.shape.clone()).unwrap(),
            _ => match Triangle::new(
                c,
                c + v(point(&mut r, -2.0, 2.0)),
                c + v(point(&mut r, -2.0, 2.0)),
            ) {
                Ok(t) => Arc::new(t),
                Err(_) => continue,
            },
        };
        objects.push(Object { shape, material: 0 });
    }
    objects.push(Object {
        shape: Arc::new(Plane::from_normal_point(DVec3::Y, DVec3::new(0.0, -9.0, 0.0)).unwrap()),
        material: 0,
    });
    let w = SceneIntersector::new(&objects);
    let mut hits = 0;
    for k in 0..20_000 {
        let ray = rand_ray(&mut r, 15.0);
        let (t_min, t_max) = if k % 3 == 0 {
            (0.5, r.gen_range(0.5..3.0))
        } else {
            (0.0, f64::INFINITY)
        };
        let want = linear(&objects, &ray, t_min, t_max);
        let got = w.closest(&ray, t_min, t_max).map(|h| (h.object, h.hit.t));
        assert_eq!(got, want, "ray {k}");
        assert_eq!(w.any_hit(&ray, t_min, t_max), want.is_some(), "ray {k}");
        hits += usize::from(want.is_some());
    }
    assert!(hits > 2000, "{hits}");
}

#[test]
fn instances_hit_where_transformed_brute_force_hits() {
    let (pos, idx) = icosphere(2);
    let (spos, sidx) = soup(32, 200);
    let ico = Arc::new(MeshData::new(pos.clone(), None, idx.clone(), vec![]).unwrap());
    let sp = Arc::new(MeshData::new(spos.clone(), None, sidx.clone(), vec![]).unwrap());
    let mut r = rng(33);
    let mut objects = Vec::new();
    let mut world_tris: Vec<Vec<Triangle>> = Vec::new();
    for k in 0..16 {
        let xf = MeshTransform::new(
            v(point(&mut r, -8.0, 8.0)),
            v(point(&mut r, -1.0, 1.0)),
            r.gen_range(-180.0..180.0),
            v(point(&mut r, 0.3, 2.0)),
        )
        .unwrap();
        let (data, p, ix) = if k % 2 == 0 {
            (&ico, &pos, &idx)
        } else {
            (&sp, &spos, &sidx)
        };
        objects.push(Object {
            shape: Arc::new(MeshShape::new(data.clone(), Some(xf), None)),
            material: 0,
        });
        world_tris.push(
            ix.iter()
                .filter_map(|t| {
                    let [a, b, c] = t.map(|i| xf.to_world.transform_point3(v(p[i as usize])));
                    Triangle::new(a, b, c).ok()
                })
                .collect(),
        );
    }
    // Both meshes are stored once, however many instances.
    assert_eq!(Arc::strong_count(&ico), 9);
    let w = SceneIntersector::new(&objects);
    let (mut compared, mut hits) = (0, 0);
    for k in 0..4000 {
        let ray = rand_ray(&mut r, 12.0);
        let mut best: Option<(usize, f64, f64)> = None; // object, t, edge margin
        for (i, tris) in world_tris.iter().enumerate() {
            for t in tris {
                if let Some(h) = t.intersect(&ray, 0.0, best.map_or(f64::INFINITY, |b| b.1)) {
                    let margin = h.u.min(h.v).min(1.0 - h.u - h.v);
                    best = Some((i, h.t, margin));
                }
            }
        }
        let got = w.closest(&ray, 0.0, f64::INFINITY);
        if best.is_some_and(|b| b.2 < 1e-4) {
            continue;
        }
        compared += 1;
        match (got, best) {
            (None, None) => {}
            (Some(g), Some((i, t, _))) => {
                hits += 1;
                assert!(
                    (g.hit.t - t).abs() <= 1e-5 * t,
                    "ray {k}: t {} vs {t}",
                    g.hit.t
                );
                assert_eq!(g.object, i, "ray {k}");
                let s = objects[g.object].shape.surface(&ray, &g.hit);
                assert!((s.point - ray.at(t)).length() <= 1e-4 * (1.0 + t * ray.dir.length()));
                assert!((s.geometric_normal.length() - 1.0).abs() < 1e-9);
            }
            (g, b) => panic!("ray {k}: instance {g:?} vs brute force {b:?}"),
        }
        assert_eq!(w.any_hit(&ray, 0.0, f64::INFINITY), got.is_some());
    }
    assert!(compared > 3500 && hits > 500, "{compared} {hits}");
}

#[test]
fn bad_transforms_are_errors() {
    assert!(MeshTransform::new(DVec3::ZERO, DVec3::Y, 10.0, DVec3::new(1.0, 0.0, 1.0)).is_err());
    assert!(MeshTransform::new(DVec3::ZERO, DVec3::ZERO, 10.0, DVec3::ONE).is_err());
    assert!(MeshTransform::new(DVec3::splat(f64::NAN), DVec3::Y, 0.0, DVec3::ONE).is_err());
    assert!(MeshTransform::new(DVec3::ZERO, DVec3::ZERO, 0.0, DVec3::ONE).is_ok());
}
