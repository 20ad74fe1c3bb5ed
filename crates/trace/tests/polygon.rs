//! Polygon against an exact oracle: the winding number of the hit point computed with exact
//! integer orientation predicates (even-odd = odd winding), on integer polygons in axis
//! planes and in a tilted plane, including vertices lying on the parity half-line.

use common::v;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_testkit::scenes as common;
use scanray_trace::{DVec3, Ray, Shape};
use scanray_trace::{Polygon, ShapeError};

/// Exact orientation of (a, b, p): the sign of (b − a) × (p − a).
fn orient(a: [i64; 2], b: [i64; 2], p: [i64; 2]) -> i128 {
    (b[0] - a[0]) as i128 * (p[1] - a[1]) as i128 - (b[1] - a[1]) as i128 * (p[0] - a[0]) as i128
}

fn on_segment(a: [i64; 2], b: [i64; 2], p: [i64; 2]) -> bool {
    orient(a, b, p) == 0
        && p[0] >= a[0].min(b[0])
        && p[0] <= a[0].max(b[0])
        && p[1] >= a[1].min(b[1])
        && p[1] <= a[1].max(b[1])
}

/// Winding number of `poly` around `p` (Sunday's algorithm), or `None` on the boundary.
fn winding(poly: &[[i64; 2]], p: [i64; 2]) -> Option<i32> {
    let mut w = 0;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if on_segment(a, b, p) {
            return None;
        }
        if a[1] <= p[1] {
            if b[1] > p[1] && orient(a, b, p) > 0 {
                w += 1;
            }
        } else if b[1] <= p[1] && orient(a, b, p) < 0 {
            w -= 1;
        }
    }
    Some(w)
}

/// A random simple-or-not polygon with integer vertices in [−r, r]².
fn random_poly(rng: &mut Pcg64, r: i64) -> Vec<[i64; 2]> {
    let n = rng.gen_range(3..12);
    (0..n)
        .map(|_| [rng.gen_range(-r..=r), rng.gen_range(-r..=r)])
        .collect()
}

/// Embeds 2D points scaled by 1/`scale` into 3D by `map`.
fn embed(poly: &[[i64; 2]], scale: f64, map: &dyn Fn(f64, f64) -> DVec3) -> Vec<DVec3> {
    poly.iter()
        .map(|p| map(p[0] as f64 / scale, p[1] as f64 / scale))
        .collect()
}

#[test]
fn random_polygons_match_exact_winding_parity() {
    let mut rng = Pcg64::seed_from_u64(0xb01_0001);
    // maps from (x, y) to the polygon's plane; all exact for dyadic inputs
    let maps: Vec<Box<dyn Fn(f64, f64) -> DVec3>> = vec![
        Box::new(|x, y| v(x, y, 3.0)),
        Box::new(|x, y| v(-2.0, x, y)),
        Box::new(|x, y| v(y, 0.5, x)),
        Box::new(|x, y| v(x, y, x + 2.0 * y)), // tilted: the projection drops y
    ];
    let (mut inside, mut outside) = (0, 0);
    for case in 0..3000 {
        let poly = random_poly(&mut rng, 8);
        let map = &maps[case % maps.len()];
        let scale = 64.0; // points are on a 1/64 grid, vertices on the integer grid
        let verts: Vec<[i64; 2]> = poly.iter().map(|p| [p[0] * 64, p[1] * 64]).collect();
        let pg = match Polygon::new(embed(&verts, scale, map.as_ref())) {
            Ok(p) => p,
            Err(ShapeError::DegeneratePolygon) => continue, // zero vector area (rare)
            Err(e) => panic!("{e}"),
        };
        for _ in 0..100 {
            let q = [
                rng.gen_range(-9 * 64..=9 * 64),
                rng.gen_range(-9 * 64..=9 * 64),
            ];
            let Some(w) = winding(&verts, q) else {
                continue;
            };
            // skip points within rounding distance of an edge (the projection of a
            // float hit point is not exact on tilted planes)
            let near_edge = (0..verts.len()).any(|i| {
                let (a, b) = (verts[i], verts[(i + 1) % verts.len()]);
                let len2 = ((b[0] - a[0]).pow(2) + (b[1] - a[1]).pow(2)) as f64;
                let o = orient(a, b, q) as f64;
                o * o < 1e-12 * len2 * 4096.0
            });
            if near_edge {
                continue;
            }
            let target = map(q[0] as f64 / scale, q[1] as f64 / scale);
            let dir = v(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            if dir.dot(pg.normal()).abs() < 0.05 {
                continue; // grazing: the hit point is ill-conditioned
            }
            let ray = Ray::new(target - dir * 7.0, dir);
            let got = pg.intersect(&ray, 0.0, f64::INFINITY);
            assert_eq!(got.is_some(), pg.hits_any(&ray, 0.0, f64::INFINITY));
            let expect = w % 2 != 0;
            assert_eq!(
                got.is_some(),
                expect,
                "poly {verts:?} point {q:?} winding {w}"
            );
            if let Some(h) = got {
                inside += 1;
                assert!((h.t - 7.0).abs() < 1e-12 * 7.0);
                let s = pg.surface(&ray, &h);
                assert!((s.point - target).length() < 1e-12 * (1.0 + target.length()));
            } else {
                outside += 1;
            }
        }
    }
    assert!(inside > 10_000 && outside > 10_000, "{inside} {outside}");
}

#[test]
fn vertices_on_the_parity_half_line() {
    // Zig-zag and star shapes with many vertices on y = 0 and y = ±1; rays straight down the
    // dropped axis give exact projected hit points, so every grid point is decided exactly.
    let shapes: Vec<Vec<[i64; 2]>> = vec![
        vec![[0, 0], [2, 2], [4, 0], [6, 2], [8, 0], [8, -2], [0, -2]],
        vec![
            [0, 0],
            [2, 0],
            [3, 1],
            [4, 0],
            [6, 0],
            [6, 2],
            [3, 3],
            [0, 2],
        ],
        vec![
            [-4, 0],
            [-1, 1],
            [0, 4],
            [1, 1],
            [4, 0],
            [1, -1],
            [0, -4],
            [-1, -1],
        ],
        // self-intersecting: a pentagram (even-odd leaves the centre empty)
        vec![[0, 4], [2, -3], [-4, 1], [4, 1], [-2, -3]],
        // touching vertex: a spike whose apex lies on a line of other vertices
        vec![[0, 0], [3, 2], [6, 0], [6, 3], [0, 3]],
    ];
    let mut checked = 0;
    for (k, poly) in shapes.iter().enumerate() {
        let s = 4i64; // sample on a quarter grid
        let verts: Vec<[i64; 2]> = poly.iter().map(|p| [p[0] * s, p[1] * s]).collect();
        for flip in [false, true] {
            let mut vs = verts.clone();
            if flip {
                vs.reverse(); // orientation must not matter
            }
            let pg = Polygon::new(embed(&vs, s as f64, &|x, y| v(x, y, 1.0))).unwrap();
            for qx in -6 * s..=10 * s {
                for qy in -5 * s..=5 * s {
                    let q = [qx, qy];
                    let Some(w) = winding(&vs, q) else {
                        continue;
                    };
                    for dz in [-1.0, 1.0] {
                        let p = v(qx as f64 / s as f64, qy as f64 / s as f64, 1.0);
                        let ray = Ray::new(p - v(-0.0, 0.0, dz) * 3.0, v(-0.0, 0.0, dz));
                        let got = pg.intersect(&ray, 0.0, f64::INFINITY).is_some();
                        assert_eq!(got, w % 2 != 0, "shape {k} flip {flip} point {q:?}");
                        checked += 1;
                    }
                }
            }
        }
    }
    assert!(checked > 10_000);
}

#[test]
fn newell_normal_follows_vertex_order_and_planarity_is_relative() {
    let sq = vec![v(0., 0., 0.), v(1., 0., 0.), v(1., 1., 0.), v(0., 1., 0.)];
    assert_eq!(Polygon::new(sq.clone()).unwrap().normal(), DVec3::Z);
    let mut rev = sq.clone();
    rev.reverse();
    assert_eq!(Polygon::new(rev).unwrap().normal(), -DVec3::Z);
    // 1e-6 of the diameter (√2) is allowed, 1e-5 is not, at any scale
    for scale in [1e-6, 1.0, 1e6] {
        let bump = |h: f64| {
            let mut p: Vec<DVec3> = sq.iter().map(|x| *x * scale).collect();
            p.push(v(0.5, -0.5, h) * scale);
            p
        };
        assert!(Polygon::new(bump(0.5e-6)).is_ok());
        assert_eq!(
            Polygon::new(bump(1e-4)).unwrap_err(),
            ShapeError::NonPlanarPolygon
        );
    }
    // first three vertices collinear
    let pg = Polygon::new(vec![
        v(0., 0., 5.),
        v(1., 0., 5.),
        v(2., 0., 5.),
        v(2., 2., 5.),
        v(0., 2., 5.),
    ])
    .unwrap();
    assert_eq!(pg.normal(), DVec3::Z);
    assert_eq!(
        Polygon::new(vec![v(0., 0., 0.), v(f64::NAN, 0., 0.), v(0., 1., 0.)]),
        Err(ShapeError::NonFinite)
    );
}

#[test]
fn eye_in_polygon_plane_sees_nothing() {
    let pg = Polygon::new(vec![v(0., 0., 0.), v(1., 0., 0.), v(0., 1., 0.)]).unwrap();
    let r = Ray::new(v(-1.0, 0.2, 0.0), v(1.0, 0.0, 0.0));
    assert!(pg.intersect(&r, 0.0, f64::INFINITY).is_none());
    let r = Ray::new(v(0.2, 0.2, 0.0), v(0.0, 0.0, 1.0));
    assert!(pg.intersect(&r, 0.0, f64::INFINITY).is_none());
}
