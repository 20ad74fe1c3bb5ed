//! Watertight ray/triangle intersection (Woop, Benthin, Wald 2013, "Watertight
//! Ray/Triangle Intersection", JCGT 2(1)), in f32 with an f64 fallback.
//!
//! The ray is made the +z axis of a sheared frame (largest direction component becomes z,
//! the other two are sheared away); the three 2D edge functions `U, V, W` of the projected
//! triangle decide the hit. Shared edges are evaluated from the same transformed vertices,
//! so a neighbouring triangle sees exactly `−U`: a ray can never slip between two
//! triangles. When an edge function is exactly 0 in f32 it is recomputed in f64, where the
//! products of f32 values are exact, so its sign is the exact sign (Woop et al. §3.3).
//!
//! The same arithmetic runs eight triangles at a time in [`Tri8::intersect`] (generic over
//! [`Lanes8`]: AVX2 or the scalar fallback), for the eight-wide BVH's leaves; lanes needing
//! the f64 fallback go through the scalar [`intersect_triangle`]. Every lane's result is
//! the scalar kernel's, bit for bit (same IEEE operations in the same order, no FMA).
//! Barycentrics follow Embree: the hit is `(1−u−v)·a + u·b + v·c`.
//!
//! A hit's `t` is raised to the ray's entry into the triangle's own bounding box
//! ([`RayPre::hit_t`]), so it is never before any BVH box holding the triangle.

use super::simd::Lanes8;
use super::slab::inv_dir_clamped;

/// Per-ray constants of the watertight test.
#[derive(Debug, Clone, Copy)]
pub struct RayPre {
    /// Origin.
    pub org: [f32; 3],
    /// The origin permuted: `(org[kx], org[ky], org[kz])`.
    pub ok: [f32; 3],
    /// Axis permutation: `kz` is the largest |dir| component.
    pub k: [usize; 3],
    /// Shear `(dir[kx]/dir[kz], dir[ky]/dir[kz], 1/dir[kz])`.
    pub s: [f32; 3],
    /// `1/dir`, clamped to ±`f32::MAX` exactly as the BVH's slab test clamps it
    /// (`TravRay`), for [`RayPre::box_entry`].
    pub idir: [f32; 3],
}

impl RayPre {
    /// Precomputes for a ray with a finite, non-zero direction.
    #[inline(always)]
    pub fn new(org: [f32; 3], dir: [f32; 3]) -> Self {
        let [dx, dy, dz] = dir;
        // The slab test's clamp (`TravRay::new`), for `box_entry`.
        let idir = inv_dir_clamped(dir);
        // Component by component (no array maps): keeps the per-ray setup in registers.
        let (ax, ay, az) = (dx.abs(), dy.abs(), dz.abs());
        let kz = if ax >= ay && ax >= az {
            0
        } else if ay >= az {
            1
        } else {
            2
        };
        let mut kx = if kz == 2 { 0 } else { kz + 1 };
        let mut ky = if kx == 2 { 0 } else { kx + 1 };
        if dir[kz] < 0.0 {
            std::mem::swap(&mut kx, &mut ky);
        }
        let dkz = dir[kz];
        Self {
            org,
            ok: [org[kx], org[ky], org[kz]],
            k: [kx, ky, kz],
            s: [dir[kx] / dkz, dir[ky] / dkz, 1.0 / dkz],
            idir,
        }
    }

    /// The ray's entry distance into the bounding box of `a, b, c`, computed with exactly
    /// the f32 operations of the BVH's slab test (`(plane − o)·(1/d)`, largest over the
    /// axes), so it is never below the entry distance of any BVH box holding the triangle.
    #[inline(always)]
    pub fn box_entry(&self, a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> f32 {
        // min/max as SSE and the lane backends compute them (`a < b ? a : b`), so the
        // packet kernels' lane-wise form below is bit-identical.
        let mn = |x: f32, y: f32| if x < y { x } else { y };
        let mx = |x: f32, y: f32| if x > y { x } else { y };
        let d = |axis: usize| {
            let id = self.idir[axis];
            let near = if id < 0.0 {
                mx(mx(a[axis], b[axis]), c[axis])
            } else {
                mn(mn(a[axis], b[axis]), c[axis])
            };
            (near - self.org[axis]) * id
        };
        mx(d(2), mx(d(1), d(0)))
    }

    /// The hit distance `t` of the watertight test, raised to the triangle's box entry when
    /// it lies before it. For a well-shaped triangle `t` is the distance of a point on the
    /// triangle, inside its box, so this changes nothing (beyond rounding); for a
    /// degenerate or sliver triangle the barycentric weights are dominated by rounding and
    /// `t` (a weighted mean of the vertices' depths along the ray's dominant axis) can lie
    /// before the box, where a BVH would cull it once a farther hit is known. Raising it
    /// keeps every hit inside the boxes that hold its triangle, so the BVH finds exactly
    /// what the brute-force loop over the same kernel finds; hit or miss is unchanged
    /// (watertightness is the edge test's), only `t` may rise and then fail `t < t_max`.
    /// Callers check `t_min < t < t_max` on the kernel's `t` first, then `t < t_max` on
    /// the raised one.
    #[inline(always)]
    pub fn hit_t(&self, t: f32, a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> f32 {
        let e = self.box_entry(a, b, c);
        if t < e {
            e
        } else {
            t
        }
    }

    /// A vertex in the sheared frame: `(x, y)` and the unsheared z (still to scale by `s[2]`).
    #[inline(always)]
    fn project(&self, p: [f32; 3]) -> [f32; 3] {
        let [kx, ky, kz] = self.k;
        let z = p[kz] - self.ok[2];
        [
            (p[kx] - self.ok[0]) - self.s[0] * z,
            (p[ky] - self.ok[1]) - self.s[1] * z,
            z,
        ]
    }
}

/// The closest-hit record of a kernel: `t`, barycentrics `u, v` (weights of b and c).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriHit {
    /// Ray parameter.
    pub t: f32,
    /// Weight of the second vertex.
    pub u: f32,
    /// Weight of the third vertex.
    pub v: f32,
}

/// Edge functions `(U, V, W)` from projected vertices, f64 when any is zero in f32.
///
/// Their signs are exact for the projected vertices: an f32 difference of two rounded
/// products has the exact difference's sign or is 0 (rounding is monotone), and a 0 is
/// recomputed in f64, where the products are exact. The f64 value is returned in f32 with
/// its sign kept: one below half the least subnormal (`2⁻¹⁵⁰`, an edge function of
/// coordinates around 1e-23 and below) would round to 0, which the hit test reads as "on
/// the edge" (a hit where the exact sign says miss), so it becomes ±`2⁻¹⁴⁹` instead.
#[inline(always)]
fn edges(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> (f32, f32, f32) {
    let mut u = c[0] * b[1] - c[1] * b[0];
    let mut v = a[0] * c[1] - a[1] * c[0];
    let mut w = b[0] * a[1] - b[1] * a[0];
    if u == 0.0 || v == 0.0 || w == 0.0 {
        let d = |p: [f32; 3]| [f64::from(p[0]), f64::from(p[1])];
        let (a, b, c) = (d(a), d(b), d(c));
        u = to_f32_signed(c[0] * b[1] - c[1] * b[0]);
        v = to_f32_signed(a[0] * c[1] - a[1] * c[0]);
        w = to_f32_signed(b[0] * a[1] - b[1] * a[0]);
    }
    (u, v, w)
}

/// `x` rounded to f32, except that a non-zero `x` never becomes 0: it keeps its sign as the
/// least subnormal `±2⁻¹⁴⁹`.
#[inline]
fn to_f32_signed(x: f64) -> f32 {
    let y = x as f32;
    if y == 0.0 && x != 0.0 {
        f32::from_bits(1).copysign(y)
    } else {
        y
    }
}

/// The watertight test of one triangle: the hit with `t_min < t < t_max`, if any.
#[inline]
pub fn intersect_triangle(
    pre: &RayPre,
    a: [f32; 3],
    b: [f32; 3],
    c: [f32; 3],
    t_min: f32,
    t_max: f32,
) -> Option<TriHit> {
    let (pa, pb, pc) = (pre.project(a), pre.project(b), pre.project(c));
    let (u, v, w) = edges(pa, pb, pc);
    if (u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0) {
        return None;
    }
    let det = u + v + w;
    if det == 0.0 {
        return None;
    }
    let sz = pre.s[2];
    let tt = u * (sz * pa[2]) + v * (sz * pb[2]) + w * (sz * pc[2]);
    let t = tt / det;
    if !(t > t_min && t < t_max) {
        return None;
    }
    // (No NaN here: t passed the test above, and box entries are never NaN.)
    let t = pre.hit_t(t, a, b, c);
    if t >= t_max {
        return None;
    }
    Some(TriHit {
        t,
        u: v / det,
        v: w / det,
    })
}

/// Eight triangles in SoA layout (`v[vertex][axis][lane]`), with their primitive ids
/// (320 bytes, exactly five 64-byte cache lines). Unused lanes repeat lane 0 and carry
/// `prim = u32::MAX`: they compute exactly lane 0's result, and lane 0 wins ties (lanes are
/// scanned in order with a strict `<`), so they never change a result and need no mask.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Tri8 {
    /// Vertex coordinates.
    pub v: [[[f32; 8]; 3]; 3],
    /// Primitive ids (`u32::MAX` in unused lanes).
    pub prim: [u32; 8],
}

impl Tri8 {
    /// Packs one to eight triangles with their ids.
    pub fn pack(tris: &[([[f32; 3]; 3], u32)]) -> Self {
        debug_assert!(!tris.is_empty() && tris.len() <= 8);
        let mut p = Tri8 {
            v: [[[0.0; 8]; 3]; 3],
            prim: [u32::MAX; 8],
        };
        for lane in 0..8 {
            let (tri, prim) = tris.get(lane).copied().unwrap_or((tris[0].0, u32::MAX));
            for (vi, q) in tri.iter().enumerate() {
                for (axis, &c) in q.iter().enumerate() {
                    p.v[vi][axis][lane] = c;
                }
            }
            p.prim[lane] = prim;
        }
        p
    }

    /// Vertex `vi` of lane `lane`.
    #[inline]
    pub fn vertex(&self, lane: usize, vi: usize) -> [f32; 3] {
        [
            self.v[vi][0][lane],
            self.v[vi][1][lane],
            self.v[vi][2][lane],
        ]
    }

    /// Bit mask of lanes hit with `t_min < t < t_max`, and the lanes' `t, u, v`: the
    /// operations of [`intersect_triangle`] eight lanes wide, so every lane's result is the
    /// scalar kernel's (tested).
    #[inline(always)]
    pub fn intersect<N: Lanes8>(
        &self,
        pre: &RayPre,
        t_min: f32,
        t_max: f32,
    ) -> (u32, [f32; 8], [f32; 8], [f32; 8]) {
        let [kx, ky, kz] = pre.k;
        let (ox, oy, oz) = (
            N::splat(pre.ok[0]),
            N::splat(pre.ok[1]),
            N::splat(pre.ok[2]),
        );
        let (sx, sy, sz) = (N::splat(pre.s[0]), N::splat(pre.s[1]), N::splat(pre.s[2]));
        // (No closure: it would not inherit `#[inline(always)]` into the AVX2 callers.)
        let za = N::load(&self.v[0][kz]).sub(oz);
        let zb = N::load(&self.v[1][kz]).sub(oz);
        let zc = N::load(&self.v[2][kz]).sub(oz);
        let ax = N::load(&self.v[0][kx]).sub(ox).sub(sx.mul(za));
        let ay = N::load(&self.v[0][ky]).sub(oy).sub(sy.mul(za));
        let bx = N::load(&self.v[1][kx]).sub(ox).sub(sx.mul(zb));
        let by = N::load(&self.v[1][ky]).sub(oy).sub(sy.mul(zb));
        let cx = N::load(&self.v[2][kx]).sub(ox).sub(sx.mul(zc));
        let cy = N::load(&self.v[2][ky]).sub(oy).sub(sy.mul(zc));
        let u = cx.mul(by).sub(cy.mul(bx));
        let v = ax.mul(cy).sub(ay.mul(cx));
        let w = bx.mul(ay).sub(by.mul(ax));
        let zero = N::splat(0.0);
        let needs_f64 = u.eq(zero) | v.eq(zero) | w.eq(zero);
        let neg = u.lt(zero) | v.lt(zero) | w.lt(zero);
        let pos = zero.lt(u) | zero.lt(v) | zero.lt(w);
        let det = u.add(v).add(w);
        let tt = u
            .mul(sz.mul(za))
            .add(v.mul(sz.mul(zb)))
            .add(w.mul(sz.mul(zc)));
        // A division-free prefilter for t = tt/det in (t_min, t_max) (Woop et al. 2013,
        // listing 1: det's sign folded into tt, here by flipping sign bits, the same as
        // negating where det < 0 except at det = −0, which is rejected anyway), widened by
        // 1e-6 relative so that it never rejects what the exact test below (the scalar
        // kernel's) accepts.
        let (tt_s, det_s) = (tt.xor_sign(det), det.xor_sign(det));
        let t_lo = N::splat(t_min - t_min.abs() * 1e-6);
        let t_hi = N::splat(t_max + t_max.abs() * 1e-6);
        let in_range = det_s.mul(t_lo).le(tt_s) & tt_s.le(det_s.mul(t_hi));
        let mut mask = !(neg & pos) & !det.eq(zero) & in_range & !needs_f64 & 255;
        let (mut ts, mut us, mut vs) = ([0f32; 8], [0f32; 8], [0f32; 8]);
        if mask != 0 {
            // `RayPre::box_entry` of every lane at once (no closure: it would not inherit
            // `#[inline(always)]` into the AVX2 callers).
            let mut e = N::splat(f32::NEG_INFINITY);
            for axis in 0..3 {
                let id = pre.idir[axis];
                let (a, b, c) = (
                    N::load(&self.v[0][axis]),
                    N::load(&self.v[1][axis]),
                    N::load(&self.v[2][axis]),
                );
                let p = if id < 0.0 {
                    a.max(b).max(c)
                } else {
                    a.min(b).min(c)
                };
                e = p.sub(N::splat(pre.org[axis])).mul(N::splat(id)).max(e);
            }
            let e = e.store();
            let (tt, det, v, w) = (tt.store(), det.store(), v.store(), w.store());
            let mut m = mask;
            while m != 0 {
                let i = m.trailing_zeros() as usize;
                m &= m - 1;
                let t = tt[i] / det[i];
                // Division may round onto the bounds; keep the open interval exact (on the
                // kernel's own t, then on the raised one, as `intersect_triangle` does).
                let t = if t > t_min && t < t_max {
                    if t < e[i] {
                        e[i]
                    } else {
                        t
                    }
                } else {
                    t_max
                };
                if t < t_max {
                    (ts[i], us[i], vs[i]) = (t, v[i] / det[i], w[i] / det[i]);
                } else {
                    mask &= !(1 << i);
                }
            }
        }
        if needs_f64 != 0 {
            let mut m = needs_f64;
            while m != 0 {
                let lane = m.trailing_zeros() as usize;
                m &= m - 1;
                let hit = intersect_triangle(
                    pre,
                    self.vertex(lane, 0),
                    self.vertex(lane, 1),
                    self.vertex(lane, 2),
                    t_min,
                    t_max,
                );
                if let Some(h) = hit {
                    mask |= 1 << lane;
                    (ts[lane], us[lane], vs[lane]) = (h.t, h.u, h.v);
                }
            }
        }
        (mask, ts, us, vs)
    }
}

#[cfg(test)]
mod tests {
    use super::RayPre;
    use crate::accel::ray32::Ray32;
    use crate::accel::slab::{direction_components, TravRay};

    #[test]
    fn inverse_direction_is_the_slab_tests_clamp() {
        let values = direction_components();
        let mut checked = 0;
        for d in values.windows(3).map(|w| [w[0], w[1], w[2]]) {
            // (Only all-zero directions have no traversal constants.)
            if let Some(t) = TravRay::new(&Ray32::new([0.0; 3], d)) {
                let pre = RayPre::new([0.0; 3], d);
                assert_eq!(
                    pre.idir.map(f32::to_bits),
                    t.idir.map(f32::to_bits),
                    "{d:?}"
                );
                checked += 1;
            }
        }
        assert!(checked > 2000);
    }
}
