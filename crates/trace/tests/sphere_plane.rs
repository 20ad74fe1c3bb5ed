//! Sphere and plane against exact integer oracles: seeded random rays with integer origins
//! and directions, whose hit/miss decision is an exact i128 sign and whose t is then
//! computed from the exact integers in a different closed form.

use common::v;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_testkit::scenes as common;
use scanray_trace::{DVec3, Ray, Shape};
use scanray_trace::{Plane, Sphere};

fn ivec(rng: &mut Pcg64, r: i64) -> [i64; 3] {
    [
        rng.gen_range(-r..=r),
        rng.gen_range(-r..=r),
        rng.gen_range(-r..=r),
    ]
}

fn dot(a: [i64; 3], b: [i64; 3]) -> i128 {
    (0..3).map(|k| a[k] as i128 * b[k] as i128).sum()
}

fn f(a: [i64; 3]) -> DVec3 {
    v(a[0] as f64, a[1] as f64, a[2] as f64)
}

#[test]
fn sphere_matches_exact_discriminant() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_0001);
    let (mut hits, mut misses, mut tangents, mut inside) = (0, 0, 0, 0);
    for _ in 0..200_000 {
        let o = ivec(&mut rng, 9);
        let c = ivec(&mut rng, 5);
        let r = rng.gen_range(1..=6i64);
        let d = ivec(&mut rng, 5);
        if d == [0, 0, 0] {
            continue;
        }
        let fv = [o[0] - c[0], o[1] - c[1], o[2] - c[2]];
        let a = dot(d, d);
        let b = dot(fv, d);
        let cc = dot(fv, fv) - (r * r) as i128;
        let disc = b * b - a * cc;
        let sphere = Sphere::new(f(c), r as f64).unwrap();
        let ray = Ray::new(f(o), f(d));
        let got = sphere.intersect(&ray, 0.0, f64::INFINITY);
        let any = sphere.hits_any(&ray, 0.0, f64::INFINITY);
        assert_eq!(got.is_some(), any);
        // exact: which root is the first positive one
        let expect: Option<f64> = if cc < 0 {
            inside += 1;
            // far root (−b + √disc)/a = cc/(−b − √disc)
            let sq = (disc as f64).sqrt();
            Some(if b <= 0 {
                (-b as f64 + sq) / a as f64
            } else {
                cc as f64 / (-b as f64 - sq)
            })
        } else if cc == 0 {
            (b < 0).then(|| -2.0 * b as f64 / a as f64)
        } else if b < 0 && disc > 0 {
            Some(cc as f64 / (-b as f64 + (disc as f64).sqrt()))
        } else if b < 0 && disc == 0 {
            tangents += 1;
            continue; // a tangent ray may go either way in floating point
        } else {
            None
        };
        match (expect, got) {
            (None, None) => misses += 1,
            (Some(t), Some(h)) => {
                hits += 1;
                assert!(
                    (h.t - t).abs() <= 1e-9 * t.abs(),
                    "t {} vs exact {t} for o={o:?} c={c:?} r={r} d={d:?}",
                    h.t
                );
                let s = sphere.surface(&ray, &h);
                let n = (ray.at(t) - f(c)) / r as f64;
                assert!((s.geometric_normal - n).length() < 1e-9);
                assert!((s.point - f(c)).length() - r as f64 <= 1e-12 * r as f64);
            }
            (e, g) => panic!("o={o:?} c={c:?} r={r} d={d:?}: expected {e:?}, got {g:?}"),
        }
    }
    assert!(
        hits > 10_000 && misses > 10_000 && inside > 1000,
        "{hits} {misses} {inside}"
    );
    let _ = tangents;
}

#[test]
fn sphere_tangent_rays_are_consistent() {
    // exactly tangent rays: either answer is acceptable, but intersect and hits_any agree
    let s = Sphere::new(DVec3::ZERO, 1.0).unwrap();
    for x in [-3.0, 0.5, 7.0] {
        let r = Ray::new(v(x, 1.0, 5.0), v(0.0, 0.0, -1.0));
        assert_eq!(
            s.intersect(&r, 0.0, f64::INFINITY).is_some(),
            s.hits_any(&r, 0.0, f64::INFINITY)
        );
    }
}

#[test]
fn plane_matches_exact_rational() {
    let mut rng = Pcg64::seed_from_u64(0x5eed_0002);
    let mut hits = 0;
    for _ in 0..100_000 {
        let n = ivec(&mut rng, 4);
        if n == [0, 0, 0] {
            continue;
        }
        let dd = rng.gen_range(-30..=30i64);
        let o = ivec(&mut rng, 20);
        let d = ivec(&mut rng, 5);
        let plane =
            Plane::from_coefficients([n[0] as f64, n[1] as f64, n[2] as f64, dd as f64]).unwrap();
        let via_point = {
            // the same plane from a normal and a point on it (not on integer coordinates)
            let k = dd as f64 / dot(n, n) as f64;
            Plane::from_normal_point(f(n), f(n) * k).unwrap()
        };
        let ray = Ray::new(f(o), f(d));
        let num = dd as i128 - dot(n, o);
        let den = dot(n, d);
        let expect =
            (den != 0 && num != 0 && (num > 0) == (den > 0)).then(|| num as f64 / den as f64);
        let got = plane.intersect(&ray, 0.0, f64::INFINITY);
        assert_eq!(got.is_some(), plane.hits_any(&ray, 0.0, f64::INFINITY));
        match (expect, got) {
            (None, None) => {}
            (Some(t), Some(h)) => {
                hits += 1;
                assert!((h.t - t).abs() <= 1e-12 * t.abs());
                let s = plane.surface(&ray, &h);
                let nn = f(n).normalize();
                assert!((s.geometric_normal - nn).length() < 1e-15);
                assert!((s.point - ray.at(t)).length() <= 1e-9 * (1.0 + ray.at(t).length()));
                let g = via_point.intersect(&ray, 0.0, f64::INFINITY).unwrap();
                assert!((g.t - t).abs() <= 1e-9 * t.abs());
            }
            (e, g) => panic!("n={n:?} D={dd} o={o:?} d={d:?}: expected {e:?}, got {g:?}"),
        }
    }
    assert!(hits > 10_000);
}
