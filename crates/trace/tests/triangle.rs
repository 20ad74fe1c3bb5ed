//! Triangle against Cramer's rule in exact i128 arithmetic (Shirley §4.4.2), and the
//! watertightness guarantee on closed meshes with exactly representable vertices.

use common::v;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_testkit::scenes as common;
use scanray_trace::{intersect_triangle, ShearedRay, Triangle};
use scanray_trace::{DVec3, Ray, Shape};

type I3 = [i128; 3];

fn sub(a: I3, b: I3) -> I3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn cross(a: I3, b: I3) -> I3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn dot(a: I3, b: I3) -> i128 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
/// det[c0 c1 c2] of column vectors.
fn det(c0: I3, c1: I3, c2: I3) -> i128 {
    dot(c0, cross(c1, c2))
}
fn f(a: I3) -> DVec3 {
    v(a[0] as f64, a[1] as f64, a[2] as f64)
}

/// Exact Cramer solution of o + t·d = a + β(b−a) + γ(c−a): (det, Nβ, Nγ, Nt).
fn cramer(a: I3, b: I3, c: I3, o: I3, d: I3) -> (i128, i128, i128, i128) {
    let e1 = sub(b, a);
    let e2 = sub(c, a);
    let nd = [-d[0], -d[1], -d[2]];
    let s = sub(o, a);
    (
        det(e1, e2, nd),
        det(s, e2, nd),
        det(e1, s, nd),
        det(e1, e2, s),
    )
}

#[test]
fn matches_exact_cramer() {
    let mut rng = Pcg64::seed_from_u64(0x7a1a_0001);
    let mut g = |r: i128| -> I3 {
        [
            rng.gen_range(-r..=r),
            rng.gen_range(-r..=r),
            rng.gen_range(-r..=r),
        ]
    };
    let (mut hits, mut misses) = (0, 0);
    for _ in 0..200_000 {
        let (a, b, c) = (g(10), g(10), g(10));
        let o = g(30);
        let target = g(10);
        let d = sub(target, o);
        let Ok(tri) = Triangle::new(f(a), f(b), f(c)) else {
            assert_eq!(cross(sub(b, a), sub(c, a)), [0, 0, 0]);
            continue;
        };
        if d == [0, 0, 0] {
            continue;
        }
        let (dt, nb, ng, nt) = cramer(a, b, c, o, d);
        let ray = Ray::new(f(o), f(d));
        let got = tri.intersect(&ray, 0.0, f64::INFINITY);
        assert_eq!(got.is_some(), tri.hits_any(&ray, 0.0, f64::INFINITY));
        if dt == 0 {
            // ray parallel to the plane: a miss, or lying in it: also a miss (det = 0)
            assert!(got.is_none(), "parallel ray hit");
            continue;
        }
        // normalise to det > 0
        let sgn = dt.signum();
        let (dt, nb, ng, nt) = (dt * sgn, nb * sgn, ng * sgn, nt * sgn);
        let na = dt - nb - ng;
        if nb == 0 || ng == 0 || na == 0 || nt == 0 {
            continue; // exactly on an edge or at the origin: covered by the watertight tests
        }
        let inside = nb > 0 && ng > 0 && na > 0 && nt > 0;
        match got {
            None => {
                assert!(
                    !inside,
                    "missed inside hit a={a:?} b={b:?} c={c:?} o={o:?} d={d:?}"
                );
                misses += 1;
            }
            Some(h) => {
                assert!(inside, "false hit a={a:?} b={b:?} c={c:?} o={o:?} d={d:?}");
                hits += 1;
                let t = nt as f64 / dt as f64;
                assert!((h.t - t).abs() <= 1e-12 * t.abs());
                assert!((h.u - nb as f64 / dt as f64).abs() <= 1e-12);
                assert!((h.v - ng as f64 / dt as f64).abs() <= 1e-12);
                let s = tri.surface(&ray, &h);
                let n = f(cross(sub(b, a), sub(c, a))).normalize();
                assert!((s.geometric_normal - n).length() < 1e-15);
                assert!((s.point - ray.at(t)).length() < 1e-12 * (1.0 + s.point.length()));
            }
        }
    }
    assert!(hits > 10_000 && misses > 10_000, "{hits} {misses}");
}

/// A closed mesh: the triangles and a point strictly inside.
fn octahedron() -> Vec<[DVec3; 3]> {
    let p = [v(1., 0., 0.), v(-1., 0., 0.)];
    let q = [v(0., 1., 0.), v(0., -1., 0.)];
    let r = [v(0., 0., 1.), v(0., 0., -1.)];
    let mut tris = Vec::new();
    for (i, &x) in p.iter().enumerate() {
        for (j, &y) in q.iter().enumerate() {
            for (k, &z) in r.iter().enumerate() {
                // outward winding
                if (i + j + k) % 2 == 0 {
                    tris.push([x, y, z]);
                } else {
                    tris.push([x, z, y]);
                }
            }
        }
    }
    tris
}

/// A cube [−2, 2]³ whose faces are split into 4×4 grids of squares, two triangles each, with
/// the diagonals alternating: many shared edges and vertices of valence 4 to 8.
fn tessellated_cube() -> Vec<[DVec3; 3]> {
    let mut tris = Vec::new();
    for axis in 0..3 {
        for side in [-2.0, 2.0] {
            for a in 0..4 {
                for b in 0..4 {
                    let corner = |da: i32, db: i32| {
                        let mut p = DVec3::ZERO;
                        p[axis] = side;
                        p[(axis + 1) % 3] = -2.0 + (a + da) as f64;
                        p[(axis + 2) % 3] = -2.0 + (b + db) as f64;
                        p
                    };
                    let (p00, p10, p01, p11) =
                        (corner(0, 0), corner(1, 0), corner(0, 1), corner(1, 1));
                    if (a + b) % 2 == 0 {
                        tris.push([p00, p10, p11]);
                        tris.push([p00, p11, p01]);
                    } else {
                        tris.push([p00, p10, p01]);
                        tris.push([p10, p11, p01]);
                    }
                }
            }
        }
    }
    tris
}

fn count_hits(tris: &[[DVec3; 3]], ray: &Ray) -> usize {
    let sr = ShearedRay::new(ray);
    tris.iter()
        .filter(|t| intersect_triangle(&sr, t[0], t[1], t[2], 0.0, f64::INFINITY).is_some())
        .count()
}

/// Points on every edge and at every vertex of the mesh, at dyadic edge parameters.
fn edge_points(tris: &[[DVec3; 3]]) -> Vec<DVec3> {
    let mut pts = Vec::new();
    for t in tris {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            for s in [0.0, 0.125, 0.25, 0.375, 0.5, 0.8125, 1.0] {
                pts.push(a + (b - a) * s);
            }
        }
    }
    pts
}

/// Rays through edge and vertex points that truly enter the solid (the point a little
/// beyond the surface point along the ray is strictly inside) must hit at least one
/// triangle. Grazing rays that only touch the surface are excluded: missing them is correct.
fn watertight(tris: &[[DVec3; 3]], inside: &dyn Fn(DVec3) -> bool, seed: u64) {
    let mut rng = Pcg64::seed_from_u64(seed);
    let pts = edge_points(tris);
    let mut rays = 0;
    let check = |o: DVec3, p: DVec3, rays: &mut usize| {
        let d = p - o;
        if !inside(p + d.normalize() * 1e-3) {
            return;
        }
        *rays += 1;
        let ray = Ray::new(o, d);
        assert!(
            count_hits(tris, &ray) >= 1,
            "leak: ray from {o} through {p}"
        );
    };
    for p in &pts {
        for _ in 0..40 {
            let dir = v(
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
                rng.gen_range(-1.0..1.0),
            );
            if dir.length() < 1e-3 {
                continue;
            }
            let dist = [3.0, 10.0, 1e3][rng.gen_range(0..3)];
            let o = *p + dir.normalize() * dist;
            if inside(o) {
                continue;
            }
            check(o, *p, &mut rays);
        }
        // axis-aligned directions with +0 and −0 components
        for axis in 0..3 {
            for sign in [1.0, -1.0] {
                for zero in [0.0, -0.0] {
                    let mut d = DVec3::splat(zero);
                    d[axis] = sign;
                    let o = *p - d * 10.0;
                    let ray = Ray::new(o, d);
                    if inside(*p + d * 1e-3) {
                        rays += 1;
                        assert!(
                            count_hits(tris, &ray) >= 1,
                            "leak: axis ray {d} through {p}"
                        );
                    }
                }
            }
        }
    }
    assert!(rays > 1000, "{rays}");
}

#[test]
fn octahedron_is_watertight() {
    watertight(
        &octahedron(),
        &|p| p.x.abs() + p.y.abs() + p.z.abs() < 1.0 - 1e-9,
        11,
    );
}

#[test]
fn tessellated_cube_is_watertight() {
    watertight(
        &tessellated_cube(),
        &|p| p.abs().max_element() < 2.0 - 1e-9,
        12,
    );
}

#[test]
fn lattice_rays_into_a_closed_mesh_never_leak() {
    // rays from outside through surface lattice points (edges, vertices) that enter the cube
    let tris = tessellated_cube();
    let mut rng = Pcg64::seed_from_u64(13);
    for _ in 0..20_000 {
        // integer-grid targets on the surface lattice: edge and vertex crossings
        let mut p = DVec3::new(
            rng.gen_range(-4..=4) as f64 * 0.5,
            rng.gen_range(-4..=4) as f64 * 0.5,
            rng.gen_range(-4..=4) as f64 * 0.5,
        );
        let axis = rng.gen_range(0..3);
        p[axis] = if rng.gen::<bool>() { 2.0 } else { -2.0 };
        let o = p * 4.0
            + v(
                rng.gen_range(-3.0..3.0),
                rng.gen_range(-3.0..3.0),
                rng.gen_range(-3.0..3.0),
            );
        let d = p - o;
        if (p + d.normalize() * 1e-3).abs().max_element() < 2.0 - 1e-9 {
            assert!(
                count_hits(&tris, &Ray::new(o, d)) >= 1,
                "leak at {p} from {o}"
            );
        }
    }
}
