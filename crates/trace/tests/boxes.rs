//! Axis-aligned box against an exact oracle that clips the ray against each slab
//! independently in rational arithmetic (integer inputs, i128 cross-multiplication), with
//! ±0 direction components, origins on slab planes, and rays through box edges and corners.

use common::v;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_testkit::scenes as common;
use scanray_trace::AxisBox;
use scanray_trace::{DVec3, Ray, Shape};

/// A rational p/q with q > 0.
#[derive(Clone, Copy, Debug)]
struct Q(i128, i128);
impl Q {
    fn new(p: i128, q: i128) -> Q {
        if q < 0 {
            Q(-p, -q)
        } else {
            Q(p, q)
        }
    }
    fn lt(self, o: Q) -> bool {
        self.0 * o.1 < o.0 * self.1
    }
    fn f(self) -> f64 {
        self.0 as f64 / self.1 as f64
    }
}

/// What the contract expects: entry and exit of the ray, or `None`.
/// A slab with d_k = 0 holds the ray when min < o < max strictly (a ray lying in a face's
/// plane misses). Returns (t, axis of the face, entering).
enum Expect {
    Miss,
    Hit(Q, usize, bool),
    /// an exact tie between two slabs at the chosen t: the face is ambiguous, or the ray
    /// only touches an edge (t_enter = t_exit): the hit is optional
    Boundary,
}

fn oracle(lo: [i64; 3], hi: [i64; 3], o: [i64; 3], d: [i64; 3]) -> Expect {
    let mut enter: Option<(Q, usize)> = None;
    let mut exit: Option<(Q, usize)> = None;
    let mut tie_enter = false;
    let mut tie_exit = false;
    for k in 0..3 {
        if d[k] == 0 {
            if !(lo[k] < o[k] && o[k] < hi[k]) {
                return Expect::Miss;
            }
            continue;
        }
        let a = Q::new((lo[k] - o[k]) as i128, d[k] as i128);
        let b = Q::new((hi[k] - o[k]) as i128, d[k] as i128);
        let (n, f) = if a.lt(b) { (a, b) } else { (b, a) };
        match enter {
            Some((e, _)) if !e.lt(n) => tie_enter |= !n.lt(e),
            _ => {
                tie_enter = false;
                enter = Some((n, k));
            }
        }
        match exit {
            Some((x, _)) if !f.lt(x) => tie_exit |= !x.lt(f),
            _ => {
                tie_exit = false;
                exit = Some((f, k));
            }
        }
    }
    let ((tn, kn), (tf, kf)) = (enter.unwrap(), exit.unwrap());
    if tf.lt(tn) {
        return Expect::Miss;
    }
    if !tn.lt(tf) {
        return Expect::Boundary; // touches an edge or corner only
    }
    let zero = Q(0, 1);
    if zero.lt(tn) {
        if tie_enter {
            Expect::Boundary
        } else {
            Expect::Hit(tn, kn, true)
        }
    } else if zero.lt(tf) {
        if tie_exit || tn.0 == 0 {
            Expect::Boundary
        } else {
            Expect::Hit(tf, kf, false)
        }
    } else {
        Expect::Miss
    }
}

fn f3(a: [i64; 3]) -> DVec3 {
    v(a[0] as f64, a[1] as f64, a[2] as f64)
}

#[test]
fn matches_exact_slab_clipping() {
    let mut rng = Pcg64::seed_from_u64(0xb0c5_0001);
    let (mut hits, mut misses, mut zeros) = (0, 0, 0);
    for _ in 0..300_000 {
        let mut lo = [0i64; 3];
        let mut hi = [0i64; 3];
        for k in 0..3 {
            let a = rng.gen_range(-6..=6);
            let b = rng.gen_range(-6..=6);
            lo[k] = a.min(b);
            hi[k] = a.max(b);
        }
        // origins and directions on a small grid, so that origins often lie on slab planes
        // and directions often have zero components (of either sign)
        let o = [0; 3].map(|_| rng.gen_range(-8..=8i64));
        let d = [0; 3].map(|_| rng.gen_range(-2..=2i64));
        if d == [0, 0, 0] {
            continue;
        }
        let mut df = f3(d);
        for k in 0..3 {
            if d[k] == 0 && rng.gen::<bool>() {
                df[k] = -0.0;
                zeros += 1;
            }
        }
        let bx = AxisBox::new(f3(lo), f3(hi)).unwrap();
        let ray = Ray::new(f3(o), df);
        let got = bx.intersect(&ray, 0.0, f64::INFINITY);
        assert_eq!(got.is_some(), bx.hits_any(&ray, 0.0, f64::INFINITY));
        match oracle(lo, hi, o, d) {
            Expect::Boundary => {}
            Expect::Miss => {
                assert!(got.is_none(), "false hit {lo:?} {hi:?} o={o:?} d={df}");
                misses += 1;
            }
            Expect::Hit(t, k, entering) => {
                let h = got.unwrap_or_else(|| panic!("missed {lo:?} {hi:?} o={o:?} d={df}"));
                hits += 1;
                assert!(
                    (h.t - t.f()).abs() <= 1e-15 * t.f().abs(),
                    "t {} vs {}",
                    h.t,
                    t.f()
                );
                let s = bx.surface(&ray, &h);
                let mut n = DVec3::ZERO;
                // outward: entering against d, leaving along d
                n[k] = if entering {
                    -(d[k].signum() as f64)
                } else {
                    d[k].signum() as f64
                };
                assert_eq!(s.geometric_normal, n, "{lo:?} {hi:?} o={o:?} d={df}");
                assert_eq!(
                    s.point[k],
                    if n[k] > 0.0 {
                        hi[k] as f64
                    } else {
                        lo[k] as f64
                    }
                );
                assert_eq!(s.point_error[k], 0.0);
            }
        }
    }
    assert!(
        hits > 5_000 && misses > 20_000 && zeros > 20_000,
        "{hits} {misses} {zeros}"
    );
}

#[test]
fn rays_through_box_edges_and_corners() {
    // The exact-tie case skipped above: rays aimed at an edge or corner from outside so
    // that they enter the box there hit it, with a face normal adjacent to that edge.
    let bx = AxisBox::new(v(-1., -1., -1.), v(1., 1., 1.)).unwrap();
    let mut rng = Pcg64::seed_from_u64(7);
    for _ in 0..20_000 {
        // a point on an edge or corner
        let mut p = DVec3::ZERO;
        let free = rng.gen_range(0..4); // 3 = corner
        for k in 0..3 {
            p[k] = if k == free {
                rng.gen_range(-8..=8) as f64 / 8.0
            } else if rng.gen::<bool>() {
                1.0
            } else {
                -1.0
            };
        }
        // a direction into the box through p
        let target = v(
            rng.gen_range(-0.9..0.9),
            rng.gen_range(-0.9..0.9),
            rng.gen_range(-0.9..0.9),
        );
        let d = target - p;
        let o = p - d * rng.gen_range(0.5..4.0);
        let ray = Ray::new(o, d);
        let h = bx
            .intersect(&ray, 0.0, f64::INFINITY)
            .unwrap_or_else(|| panic!("missed edge point {p} from {o}"));
        let s = bx.surface(&ray, &h);
        assert!((s.point - p).length() < 1e-12);
        let k = s.geometric_normal.abs().max_element();
        assert_eq!(k, 1.0);
        assert!(
            s.geometric_normal.dot(p) > 0.0,
            "normal not on an adjacent face"
        );
        assert!(
            s.geometric_normal.dot(d) < 0.0,
            "entering normal must face the ray"
        );
    }
}

#[test]
fn signed_zeros_and_slab_plane_origins() {
    let bx = AxisBox::new(v(0., 0., 0.), v(2., 2., 2.)).unwrap();
    for zx in [0.0, -0.0] {
        for zy in [0.0, -0.0] {
            // parallel to x and y, inside both slabs: hits the z faces
            let r = Ray::new(v(1.0, 1.0, 5.0), v(zx, zy, -1.0));
            assert_eq!(bx.intersect(&r, 0.0, f64::INFINITY).unwrap().t, 3.0);
            // parallel, outside a slab: misses
            let r = Ray::new(v(3.0, 1.0, 5.0), v(zx, zy, -1.0));
            assert!(bx.intersect(&r, 0.0, f64::INFINITY).is_none());
            // on a slab plane (x = 0 or x = 2), parallel to it: lies in a face plane: misses
            for x in [0.0, 2.0] {
                let r = Ray::new(v(x, 1.0, 5.0), v(zx, zy, -1.0));
                assert!(bx.intersect(&r, 0.0, f64::INFINITY).is_none());
                assert!(!bx.hits_any(&r, 0.0, f64::INFINITY));
            }
            // origin on a slab plane but not parallel: an ordinary hit
            let r = Ray::new(v(0.0, 1.0, 5.0), v(0.25, zy, -1.0));
            assert_eq!(bx.intersect(&r, 0.0, f64::INFINITY).unwrap().t, 3.0);
        }
    }
    // origin on a face, looking in: the face itself is at t = 0 and does not count
    let r = Ray::new(v(1.0, 1.0, 2.0), v(0.0, 0.0, -1.0));
    let h = bx.intersect(&r, 0.0, f64::INFINITY).unwrap();
    assert_eq!(h.t, 2.0);
    assert_eq!(bx.surface(&r, &h).geometric_normal, v(0., 0., -1.));
    // a flat box seen from within its plane misses; from above it hits
    let flat = AxisBox::new(v(0., 0., 0.), v(1., 1., 0.)).unwrap();
    assert!(flat
        .intersect(
            &Ray::new(v(-1., 0.5, 0.), v(1., 0., 0.)),
            0.0,
            f64::INFINITY
        )
        .is_none());
    assert_eq!(
        flat.intersect(
            &Ray::new(v(0.5, 0.5, 1.), v(0., -0.0, -1.)),
            0.0,
            f64::INFINITY
        )
        .unwrap()
        .t,
        1.0
    );
}
