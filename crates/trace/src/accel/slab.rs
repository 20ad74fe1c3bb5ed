//! The robust slab test's per-ray constants, shared by the binary and the eight-wide BVH.
//!
//! Slab test (Kay and Kajiya 1986; Williams et al. 2005): a box is entered at the largest
//! near-plane distance and left at the smallest far-plane distance, each `(plane − o)·(1/d)`.
//! Robustness (Ize 2013, "Robust BVH ray traversal"): those distances are computed in f32
//! and the exit distance is multiplied by [`SLAB_SCALE`] `= 1 + 2·γ(3)`, with
//! `γ(n) = n·u/(1 − n·u)`, `u = 2⁻²⁴`, which bounds the rounding of the two operations; the
//! same factor widens the comparison against the current closest hit. Boxes are exact f32
//! min/max of f32 vertices, so traversal never culls a box the ray truly enters.
//!
//! Boxes as the eight-wide BVH stores them ([`outward`]) are the exact boxes moved one ulp,
//! and at least `2⁻¹⁰⁰`, outward. The clamp below makes a zero direction component's slab
//! `(plane − o)·(±f32::MAX)`, which is right (hugely negative near, hugely positive far)
//! except where the origin lies exactly on the far plane: there it is 0, and a ray lying in
//! a box's face plane (an axis-aligned ray along an axis-aligned wall) would be culled at
//! `t > 0` although it hits a triangle edge on that face. With the stored box moved
//! outward, a ray that can hit a triangle inside (its origin's coordinate along a zero
//! direction component within the triangle's range: otherwise every projected vertex lies
//! on one side and the watertight test misses) is strictly inside the slab, so its far
//! distance is at least `2⁻¹⁰¹·f32::MAX ≈ 1.3e8`; hits beyond that on such rays are the
//! one case left to the clamp.
//!
//! Invariant of [`TravRay`]: the inverse direction is clamped to ±`f32::MAX` (sign of the
//! direction), so no distance is NaN (`0·∞` cannot arise) and the SIMD `min`/`max`, which
//! are not symmetric in NaN, see none; the near/far plane indices follow the clamped sign.

use super::ray32::Ray32;
use crate::robust::next_f32_down;

/// `1 + 2·γ(3)` for f32 (Ize 2013; pbrt-v4 `Bounds3::IntersectP`).
pub const SLAB_SCALE: f32 = 1.0 + 2.0 * GAMMA3;
/// `γ(3) = 3u / (1 − 3u)` with the f32 unit roundoff `u = 2⁻²⁴`, rounded up.
const GAMMA3: f32 = 3.0 * (f32::EPSILON * 0.5) / (1.0 - 3.0 * (f32::EPSILON * 0.5)) * 1.0001;

/// The least outward move of a stored box plane, `2⁻¹⁰⁰` (see the module notes).
const PAD: f32 = 1.0 / (1u128 << 100) as f32;

/// The box `min..max` as the wide BVH stores it: each plane moved one ulp, and at least
/// `2⁻¹⁰⁰`, outward (finite planes only; empty boxes keep their infinities).
#[inline]
pub fn outward(min: [f32; 3], max: [f32; 3]) -> ([f32; 3], [f32; 3]) {
    let lo = |x: f32| {
        if x.is_finite() {
            next_f32_down(x).min(x - PAD)
        } else {
            x
        }
    };
    let hi = |x: f32| {
        if x.is_finite() {
            -next_f32_down(-x).min(-x - PAD)
        } else {
            x
        }
    };
    (min.map(lo), max.map(hi))
}

/// Per-ray traversal constants.
#[derive(Debug, Clone, Copy)]
pub struct TravRay {
    /// Origin.
    pub org: [f32; 3],
    /// Clamped inverse direction.
    pub idir: [f32; 3],
    /// Plane index of the near slab per axis (`axis` or `axis + 3`).
    pub near: [usize; 3],
    /// Plane index of the far slab per axis.
    pub far: [usize; 3],
}

impl TravRay {
    /// Precomputes; `None` for rays with non-finite or zero direction or non-finite origin.
    #[inline(always)]
    pub fn new(ray: &Ray32) -> Option<Self> {
        // Component by component (no iterator chains or array maps): keeps the per-ray
        // setup in registers.
        let [ox, oy, oz] = ray.origin;
        let [dx, dy, dz] = ray.dir;
        let finite = ox.is_finite()
            & oy.is_finite()
            & oz.is_finite()
            & dx.is_finite()
            & dy.is_finite()
            & dz.is_finite();
        if !finite || (dx == 0.0 && dy == 0.0 && dz == 0.0) {
            return None;
        }
        let idir = inv_dir_clamped([dx, dy, dz]);
        let near = [
            if idir[0] < 0.0 { 3 } else { 0 },
            if idir[1] < 0.0 { 4 } else { 1 },
            if idir[2] < 0.0 { 5 } else { 2 },
        ];
        Some(Self {
            org: ray.origin,
            idir,
            near,
            far: [(near[0] + 3) % 6, (near[1] + 3) % 6, (near[2] + 3) % 6],
        })
    }
}

/// `1/d` per component, clamped to ±`f32::MAX`: the slab test's inverse direction, also
/// used by the triangle setup ([`super::triangle::RayPre`]) so that a hit's box entry is
/// computed with the very same values. One packed division for the three components;
/// per component this is exactly `1/d`, or `±f32::MAX` (sign of d) where that overflows
/// (1/d is ±∞ only there, and never NaN for finite d), tested.
#[inline(always)]
pub fn inv_dir_clamped(d: [f32; 3]) -> [f32; 3] {
    (glam::Vec3A::ONE / glam::Vec3A::from_array(d))
        .max(glam::Vec3A::splat(-f32::MAX))
        .min(glam::Vec3A::splat(f32::MAX))
        .to_array()
}

/// `1/d`, clamped to ±`f32::MAX` (sign of `d`) where it overflows, so `0·(1/d)` is never NaN:
/// the scalar definition [`inv_dir_clamped`] is tested against.
#[cfg(test)]
fn inv_clamped(d: f32) -> f32 {
    let r = 1.0 / d;
    if r.is_finite() {
        r
    } else {
        f32::MAX.copysign(d)
    }
}

/// Direction components for tests of the inverse-direction clamp: zeros of both signs,
/// subnormals, the extremes, and seeded random finite bit patterns.
#[cfg(test)]
pub(crate) fn direction_components() -> Vec<f32> {
    use rand::{Rng, SeedableRng};
    let special = [
        0.0f32,
        -0.0,
        f32::MIN_POSITIVE,
        -f32::MIN_POSITIVE,
        1e-45,
        -1e-45,
        1e-39,
        2.9e-39,
        -2.9e-39,
        1.0,
        -3.5,
        f32::MAX,
        -f32::MAX,
    ];
    let mut r = rand_pcg::Pcg64::seed_from_u64(11);
    let mut values: Vec<f32> = special.to_vec();
    values.extend(
        (0..3000)
            .map(|_| f32::from_bits(r.gen::<u32>()))
            .filter(|x| x.is_finite()),
    );
    values
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn stored_boxes_lie_strictly_outside_by_at_least_the_pad() {
        let mut r = Pcg64::seed_from_u64(12);
        let mut values = vec![0.0f32, -0.0, 1e-45, -1e-45, 1e-38, 1.0, -1.0, 3e38, -3e38];
        values.extend(
            (0..3000)
                .map(|_| f32::from_bits(r.gen::<u32>()))
                .filter(|x| x.is_finite()),
        );
        for &x in &values {
            let (lo, hi) = outward([x; 3], [x; 3]);
            let (l, h) = (f64::from(lo[0]), f64::from(hi[0]));
            assert!(l < f64::from(x) && h > f64::from(x), "{x}: {l} {h}");
            assert!(
                f64::from(x) - l >= f64::from(PAD).min(f64::from(x.abs()) * 1e-8),
                "{x}"
            );
            assert!(
                h - f64::from(x) >= f64::from(PAD).min(f64::from(x.abs()) * 1e-8),
                "{x}"
            );
            // At most one ulp beyond the pad: the box stays tight.
            assert!(f64::from(x) - l <= f64::from(PAD) * 2.0 + f64::from(x.abs()) * 2.4e-7);
        }
        let (lo, hi) = outward([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        assert_eq!((lo, hi), ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]));
    }

    #[test]
    fn packed_inverse_direction_equals_the_scalar_clamp() {
        let values = direction_components();
        for w in values.windows(3) {
            let ray = Ray32::new([0.0; 3], [w[0], w[1], w[2]]);
            match TravRay::new(&ray) {
                None => assert!(w.iter().all(|&x| x == 0.0)),
                Some(t) => {
                    for a in 0..3 {
                        assert_eq!(t.idir[a].to_bits(), inv_clamped(w[a]).to_bits(), "{w:?}");
                        let near = if t.idir[a] < 0.0 { a + 3 } else { a };
                        assert_eq!((t.near[a], t.far[a]), (near, (near + 3) % 6));
                    }
                }
            }
        }
    }
}
