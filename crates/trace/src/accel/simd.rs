//! Four-lane f32 arithmetic behind one trait, [`Lanes`], with two backends:
//! - [`glam::Vec4`]: SSE2 on x86_64 (NEON on aarch64, scalar elsewhere) — the fast path;
//! - [`Scalar4`]: plain `[f32; 4]` loops — the reference the SIMD path is tested against.
//!
//! Every traversal and leaf kernel is generic over [`Lanes`], so both backends run the very
//! same algorithm; tests assert bit-identical results. All operations are IEEE single
//! precision without fused multiply-add, so the backends agree exactly. No `unsafe` is
//! needed: glam wraps the intrinsics.
//!
//! Invariant: kernels never feed NaN to `min`/`max` (SSE's `minps` is not symmetric in NaN),
//! which the callers guarantee by clamping inverse directions to finite values.

use glam::Vec4;

/// Four f32 lanes.
pub trait Lanes: Copy {
    /// All lanes `x`.
    fn splat(x: f32) -> Self;
    /// From an array.
    fn load(a: &[f32; 4]) -> Self;
    /// To an array.
    fn store(self) -> [f32; 4];
    /// Lane-wise sum.
    fn add(self, o: Self) -> Self;
    /// Lane-wise difference.
    fn sub(self, o: Self) -> Self;
    /// Lane-wise product.
    fn mul(self, o: Self) -> Self;
    /// Lane-wise quotient.
    fn div(self, o: Self) -> Self;
    /// Lane-wise minimum (inputs never NaN).
    fn min(self, o: Self) -> Self;
    /// Lane-wise maximum (inputs never NaN).
    fn max(self, o: Self) -> Self;
    /// Bit `i` set when lane `i` has `self < o`.
    fn lt(self, o: Self) -> u32;
    /// Bit `i` set when lane `i` has `self <= o`.
    fn le(self, o: Self) -> u32;
    /// Bit `i` set when lane `i` has `self == o`.
    fn eq(self, o: Self) -> u32;
    /// Negates the lanes whose bit is set in `mask`.
    fn mul_sign(self, mask: u32) -> Self {
        let a = self.store();
        let mut r = a;
        for i in 0..4 {
            if mask & (1 << i) != 0 {
                r[i] = -a[i];
            }
        }
        Self::load(&r)
    }
}

impl Lanes for Vec4 {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Vec4::splat(x)
    }
    #[inline(always)]
    fn load(a: &[f32; 4]) -> Self {
        Vec4::from_array(*a)
    }
    #[inline(always)]
    fn store(self) -> [f32; 4] {
        self.to_array()
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self + o
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self - o
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self * o
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self / o
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Vec4::min(self, o)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Vec4::max(self, o)
    }
    #[inline(always)]
    fn lt(self, o: Self) -> u32 {
        self.cmplt(o).bitmask()
    }
    #[inline(always)]
    fn le(self, o: Self) -> u32 {
        self.cmple(o).bitmask()
    }
    #[inline(always)]
    fn eq(self, o: Self) -> u32 {
        self.cmpeq(o).bitmask()
    }
    #[inline(always)]
    fn mul_sign(self, mask: u32) -> Self {
        const SIGNS: [Vec4; 16] = {
            let mut t = [Vec4::ONE; 16];
            let mut m = 0;
            while m < 16 {
                t[m] = Vec4::new(
                    if m & 1 != 0 { -1.0 } else { 1.0 },
                    if m & 2 != 0 { -1.0 } else { 1.0 },
                    if m & 4 != 0 { -1.0 } else { 1.0 },
                    if m & 8 != 0 { -1.0 } else { 1.0 },
                );
                m += 1;
            }
            t
        };
        self * SIGNS[(mask & 15) as usize]
    }
}

/// The scalar reference backend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scalar4(pub [f32; 4]);

impl Scalar4 {
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        Scalar4([
            f(self.0[0], o.0[0]),
            f(self.0[1], o.0[1]),
            f(self.0[2], o.0[2]),
            f(self.0[3], o.0[3]),
        ])
    }
    #[inline(always)]
    fn mask(self, o: Self, f: impl Fn(f32, f32) -> bool) -> u32 {
        (0..4).fold(0, |m, i| m | (u32::from(f(self.0[i], o.0[i])) << i))
    }
}

impl Lanes for Scalar4 {
    fn splat(x: f32) -> Self {
        Scalar4([x; 4])
    }
    fn load(a: &[f32; 4]) -> Self {
        Scalar4(*a)
    }
    fn store(self) -> [f32; 4] {
        self.0
    }
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
    fn div(self, o: Self) -> Self {
        self.zip(o, |a, b| a / b)
    }
    fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    fn lt(self, o: Self) -> u32 {
        self.mask(o, |a, b| a < b)
    }
    fn le(self, o: Self) -> u32 {
        self.mask(o, |a, b| a <= b)
    }
    fn eq(self, o: Self) -> u32 {
        self.mask(o, |a, b| a == b)
    }
}
