//! Eight-lane f32 arithmetic behind one trait, [`Lanes8`] (the BVH8's node tests and its
//! [`super::triangle::Tri8`] leaves), with two backends: a private AVX2 one on x86_64 CPUs
//! that have it (runtime-detected with `is_x86_feature_detected!`) and the scalar fallback
//! [`Scalar8`] (plain `[f32; 8]` loops, which the compiler may vectorize with the
//! baseline SSE2 or NEON) everywhere else.
//!
//! The batch entry points exist at three levels ([`Isa`]): the scalar fallback, the AVX2
//! kernels, and the very same AVX2 kernels compiled with AVX-512 (F, VL, BW, DQ) enabled.
//! The last uses no 512-bit arithmetic and the same IEEE operations; what it gains is the
//! encoding: 32 vector registers instead of 16 (fewer spills of the per-ray constants) and
//! compares into mask registers. [`Isa::current`] picks the best level the CPU has.
//!
//! Every traversal and leaf kernel is generic over this trait, so all backends run the
//! very same algorithm; tests assert bit-identical results (`Accel::intersect1` against
//! `Accel::intersect1_scalar`, and every level against the scalar reference in
//! `bvh8::tests`). All operations are IEEE single precision without fused multiply-add,
//! and `min`/`max` follow SSE's rule (`a < b ? a : b`), so backends agree exactly.
//!
//! This is the crate's one fenced `unsafe` module: the AVX2 backend calls `core::arch`
//! intrinsics. Soundness: the `Avx8` type is private to this module, and it is only used
//! inside `#[target_feature]` functions (`avx2`, or `avx2` plus the AVX-512 subsets) that
//! are only called with a level [`Isa::usable`] returned, i.e. after
//! `is_x86_feature_detected!` confirmed every one of those features.
//!
//! Invariant: kernels never feed NaN to `min`/`max` (SSE's `minps` is not symmetric in NaN),
//! which the callers guarantee by clamping inverse directions to finite values.
#![allow(unsafe_code)]

use super::bvh8::Bvh8;
use super::{Hit32, Ray32};

/// Eight f32 lanes: the operations of the node test and the triangle-packet kernel.
pub trait Lanes8: Copy {
    /// All lanes `x`.
    fn splat(x: f32) -> Self;
    /// From an array.
    fn load(a: &[f32; 8]) -> Self;
    /// To an array.
    fn store(self) -> [f32; 8];
    /// Lane-wise difference.
    fn sub(self, o: Self) -> Self;
    /// Lane-wise product.
    fn mul(self, o: Self) -> Self;
    /// Lane-wise minimum, `a < b ? a : b` (inputs never NaN).
    fn min(self, o: Self) -> Self;
    /// Lane-wise maximum, `a > b ? a : b` (inputs never NaN).
    fn max(self, o: Self) -> Self;
    /// Bit `i` set when lane `i` has `self <= o`.
    fn le(self, o: Self) -> u32;
    /// Bit `i` set when lane `i` has `self < o`.
    fn lt(self, o: Self) -> u32;
    /// Lane-wise sum.
    fn add(self, o: Self) -> Self;
    /// Lane-wise quotient.
    fn div(self, o: Self) -> Self;
    /// Bit `i` set when lane `i` has `self == o`.
    fn eq(self, o: Self) -> u32;
    /// `self` with its sign bit flipped in the lanes where `s`'s sign bit is set (an exact
    /// negation there, for every non-NaN value).
    fn xor_sign(self, s: Self) -> Self;
}

/// The scalar reference backend for eight lanes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scalar8(pub [f32; 8]);

impl Scalar8 {
    #[inline(always)]
    fn zip(self, o: Self, f: impl Fn(f32, f32) -> f32) -> Self {
        let mut r = [0f32; 8];
        for (i, x) in r.iter_mut().enumerate() {
            *x = f(self.0[i], o.0[i]);
        }
        Scalar8(r)
    }
}

impl Lanes8 for Scalar8 {
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Scalar8([x; 8])
    }
    #[inline(always)]
    fn load(a: &[f32; 8]) -> Self {
        Scalar8(*a)
    }
    #[inline(always)]
    fn store(self) -> [f32; 8] {
        self.0
    }
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        self.zip(o, |a, b| a - b)
    }
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        self.zip(o, |a, b| a * b)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        self.zip(o, |a, b| if a < b { a } else { b })
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        self.zip(o, |a, b| if a > b { a } else { b })
    }
    #[inline(always)]
    fn le(self, o: Self) -> u32 {
        (0..8).fold(0, |m, i| m | (u32::from(self.0[i] <= o.0[i]) << i))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> u32 {
        (0..8).fold(0, |m, i| m | (u32::from(self.0[i] < o.0[i]) << i))
    }
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        self.zip(o, |a, b| a + b)
    }
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        self.zip(o, |a, b| a / b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> u32 {
        (0..8).fold(0, |m, i| m | (u32::from(self.0[i] == o.0[i]) << i))
    }
    #[inline(always)]
    fn xor_sign(self, s: Self) -> Self {
        self.zip(s, |a, b| {
            f32::from_bits(a.to_bits() ^ (b.to_bits() & 0x8000_0000))
        })
    }
}

#[cfg(target_arch = "x86_64")]
mod avx {
    //! The AVX2 backend. Private: only reachable through the detected entry points below.
    use super::{Bvh8, Hit32, Lanes8, Ray32};
    use core::arch::x86_64::*;

    /// Eight lanes in a `__m256`. Its methods must only run on a CPU with AVX (they are
    /// only inlined into the `#[target_feature(enable = "avx2")]` functions of this module).
    #[derive(Clone, Copy)]
    pub(super) struct Avx8(__m256);

    impl Lanes8 for Avx8 {
        #[inline(always)]
        fn splat(x: f32) -> Self {
            // SAFETY: only executed where AVX is available (module invariant).
            Avx8(unsafe { _mm256_set1_ps(x) })
        }
        #[inline(always)]
        fn load(a: &[f32; 8]) -> Self {
            // SAFETY: AVX available; `a` is 8 readable f32s (unaligned load).
            Avx8(unsafe { _mm256_loadu_ps(a.as_ptr()) })
        }
        #[inline(always)]
        fn store(self) -> [f32; 8] {
            let mut a = [0f32; 8];
            // SAFETY: AVX available; `a` is 8 writable f32s (unaligned store).
            unsafe { _mm256_storeu_ps(a.as_mut_ptr(), self.0) };
            a
        }
        #[inline(always)]
        fn sub(self, o: Self) -> Self {
            // SAFETY: AVX available.
            Avx8(unsafe { _mm256_sub_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn mul(self, o: Self) -> Self {
            // SAFETY: AVX available.
            Avx8(unsafe { _mm256_mul_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            // SAFETY: AVX available. vminps returns the second operand unless a < b.
            Avx8(unsafe { _mm256_min_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            // SAFETY: AVX available. vmaxps returns the second operand unless a > b.
            Avx8(unsafe { _mm256_max_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn le(self, o: Self) -> u32 {
            // SAFETY: AVX available.
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LE_OQ>(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        fn lt(self, o: Self) -> u32 {
            // SAFETY: AVX available.
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_LT_OQ>(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        fn add(self, o: Self) -> Self {
            // SAFETY: AVX available.
            Avx8(unsafe { _mm256_add_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn div(self, o: Self) -> Self {
            // SAFETY: AVX available.
            Avx8(unsafe { _mm256_div_ps(self.0, o.0) })
        }
        #[inline(always)]
        fn eq(self, o: Self) -> u32 {
            // SAFETY: AVX available.
            unsafe { _mm256_movemask_ps(_mm256_cmp_ps::<_CMP_EQ_OQ>(self.0, o.0)) as u32 }
        }
        #[inline(always)]
        fn xor_sign(self, s: Self) -> Self {
            // SAFETY: AVX available.
            Avx8(unsafe { _mm256_xor_ps(self.0, _mm256_and_ps(s.0, _mm256_set1_ps(-0.0))) })
        }
    }

    /// One batch entry point: the `Bvh8` method `$name` over the AVX2 lanes, compiled with
    /// the target features `$feat` (callable only on a CPU that has them).
    macro_rules! entry_point {
        ($feat:literal, $name:ident($($arg:ident: $ty:ty),*)) => {
            #[doc = concat!("[`Bvh8::", stringify!($name), "`] over the AVX2 lanes.")]
            ///
            /// # Safety
            /// The CPU must support the module's target features.
            #[target_feature(enable = $feat)]
            pub(in super::super) unsafe fn $name(bvh: &Bvh8, $($arg: $ty),*) {
                bvh.$name::<Avx8>($($arg),*)
            }
        };
    }

    /// The batch entry points, compiled once per instruction set: `$feat` is the
    /// `target_feature` list, and the functions may only be called on a CPU that has it.
    macro_rules! entry_points {
        ($m:ident, $feat:literal) => {
            pub(super) mod $m {
                use super::{Avx8, Bvh8, Hit32, Ray32};
                entry_point!($feat, intersect_each(
                    rays: &[Ray32], out: &mut [Hit32], stack: &mut Vec<(u32, f32)>
                ));
                entry_point!($feat, intersect_stream(rays: &[Ray32], out: &mut [Hit32]));
                entry_point!($feat, occluded_each(
                    rays: &[Ray32], out: &mut [bool], stack: &mut Vec<u32>
                ));
                entry_point!($feat, occluded_stream(rays: &[Ray32], out: &mut [bool]));
            }
        };
    }

    entry_points!(avx2, "avx2,bmi1,bmi2,lzcnt,popcnt");
    // The same kernels with AVX-512 (VL) enabled: the same 256-bit IEEE operations, but 32
    // vector registers and mask compares, so the node test's per-ray constants stay in
    // registers.
    entry_points!(
        avx512,
        "avx2,bmi1,bmi2,lzcnt,popcnt,avx512f,avx512vl,avx512bw,avx512dq"
    );
}

/// The instruction set of the fast lane backends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Isa {
    /// The portable fallback ([`Scalar8`] node tests).
    Scalar,
    /// AVX2 node tests (with BMI1, BMI2, LZCNT and POPCNT, which every AVX2 CPU has, for
    /// the bit scans and the popcounts of the child ordering).
    Avx2,
    /// The AVX2 kernels compiled with AVX-512 (F, VL, BW, DQ) enabled too.
    Avx512,
}

impl Isa {
    /// Every level, slowest first.
    pub const ALL: [Isa; 3] = [Isa::Scalar, Isa::Avx2, Isa::Avx512];

    /// True when this CPU can run the level.
    pub fn available(self) -> bool {
        match self {
            Isa::Scalar => true,
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => {
                std::arch::is_x86_feature_detected!("avx2")
                    && std::arch::is_x86_feature_detected!("bmi1")
                    && std::arch::is_x86_feature_detected!("bmi2")
                    && std::arch::is_x86_feature_detected!("lzcnt")
                    && std::arch::is_x86_feature_detected!("popcnt")
            }
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => {
                Isa::Avx2.available()
                    && std::arch::is_x86_feature_detected!("avx512f")
                    && std::arch::is_x86_feature_detected!("avx512vl")
                    && std::arch::is_x86_feature_detected!("avx512bw")
                    && std::arch::is_x86_feature_detected!("avx512dq")
            }
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The level queries use: the best available one, or a lower one named by the
    /// environment variable `SCANRAY_ISA` (`scalar`, `avx2`, `avx512`; a diagnostic for
    /// comparing backends, read once). Results never depend on it.
    pub fn current() -> Isa {
        static CURRENT: std::sync::OnceLock<Isa> = std::sync::OnceLock::new();
        *CURRENT.get_or_init(|| {
            let best = Isa::ALL
                .into_iter()
                .rev()
                .find(|i| i.available())
                .unwrap_or(Isa::Scalar);
            let asked = match std::env::var("SCANRAY_ISA").as_deref() {
                Ok("scalar") => Isa::Scalar,
                Ok("avx2") => Isa::Avx2,
                _ => best,
            };
            asked.min(best)
        })
    }

    /// `self` if the CPU can run it, else the best level it can (never above `self`).
    pub fn usable(self) -> Isa {
        Isa::ALL
            .into_iter()
            .rev()
            .find(|i| *i <= self && i.available())
            .unwrap_or(Isa::Scalar)
    }
}

/// True when the fast 8-lane backend (AVX2 or better) is used on this CPU.
#[inline]
pub fn has_avx2() -> bool {
    Isa::current() >= Isa::Avx2
}

/// Runs the `Bvh8` method `$name` with the lane backend of `$isa` (or the best level below
/// it this CPU has): the AVX-512 or AVX2 entry point, else the [`Scalar8`] fallback.
macro_rules! dispatch {
    ($isa:expr, $bvh:expr, $name:ident($($arg:expr),*)) => {
        match $isa.usable() {
            // SAFETY (both arms): `usable` only returns a level the CPU was detected to have.
            #[cfg(target_arch = "x86_64")]
            Isa::Avx512 => unsafe { avx::avx512::$name($bvh, $($arg),*) },
            #[cfg(target_arch = "x86_64")]
            Isa::Avx2 => unsafe { avx::avx2::$name($bvh, $($arg),*) },
            _ => $bvh.$name::<Scalar8>($($arg),*),
        }
    };
}

/// Closest hits of `rays` into `out` (same length), one ray at a time, with the fastest
/// node and triangle-packet backend the CPU supports ([`Isa::current`]).
#[inline]
pub fn intersect8(bvh: &Bvh8, rays: &[Ray32], out: &mut [Hit32], stack: &mut Vec<(u32, f32)>) {
    intersect8_isa(Isa::current(), bvh, rays, out, stack);
}

/// [`intersect8`] with the backend `isa` (or the best one below it this CPU has).
pub fn intersect8_isa(
    isa: Isa,
    bvh: &Bvh8,
    rays: &[Ray32],
    out: &mut [Hit32],
    stack: &mut Vec<(u32, f32)>,
) {
    dispatch!(isa, bvh, intersect_each(rays, out, stack))
}

/// Any-hit queries of `rays` into `out`, one ray at a time (see [`intersect8`]).
#[inline]
pub fn occluded8(bvh: &Bvh8, rays: &[Ray32], out: &mut [bool], stack: &mut Vec<u32>) {
    occluded8_isa(Isa::current(), bvh, rays, out, stack);
}

/// [`occluded8`] with the backend `isa` (or the best one below it this CPU has).
pub fn occluded8_isa(isa: Isa, bvh: &Bvh8, rays: &[Ray32], out: &mut [bool], stack: &mut Vec<u32>) {
    dispatch!(isa, bvh, occluded_each(rays, out, stack))
}

/// Hints the CPU to start loading `lines` cache lines from `p` into L1. Any address is
/// allowed (a prefetch never faults and has no architectural effect); a no-op off x86_64.
#[inline(always)]
pub fn prefetch_lines(p: *const u8, lines: usize) {
    #[cfg(target_arch = "x86_64")]
    {
        use core::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        for l in 0..lines {
            // SAFETY: a prefetch never faults and has no architectural effect; SSE (which
            // provides it) is part of the x86_64 baseline. `wrapping_add` never dereferences.
            unsafe { _mm_prefetch::<_MM_HINT_T0>(p.wrapping_add(64 * l).cast::<i8>()) };
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = (p, lines);
    }
}

/// Closest hits of a batch (`out.len() == rays.len()`), tracing several rays interleaved
/// ([`Bvh8::intersect_stream`]) with the fastest node backend; results are identical to
/// [`intersect8`]'s.
#[inline]
pub fn intersect8_stream(bvh: &Bvh8, rays: &[Ray32], out: &mut [Hit32]) {
    intersect8_stream_isa(Isa::current(), bvh, rays, out);
}

/// [`intersect8_stream`] with the backend `isa` (or the best one below it this CPU has).
pub fn intersect8_stream_isa(isa: Isa, bvh: &Bvh8, rays: &[Ray32], out: &mut [Hit32]) {
    dispatch!(isa, bvh, intersect_stream(rays, out))
}

/// Any-hit queries of a batch, several rays interleaved (see [`intersect8_stream`]).
#[inline]
pub fn occluded8_stream(bvh: &Bvh8, rays: &[Ray32], out: &mut [bool]) {
    occluded8_stream_isa(Isa::current(), bvh, rays, out);
}

/// [`occluded8_stream`] with the backend `isa` (or the best one below it this CPU has).
pub fn occluded8_stream_isa(isa: Isa, bvh: &Bvh8, rays: &[Ray32], out: &mut [bool]) {
    dispatch!(isa, bvh, occluded_stream(rays, out))
}

#[cfg(test)]
mod tests {
    use super::Isa;

    #[test]
    fn dispatch_only_picks_levels_the_cpu_has() {
        assert!(Isa::Scalar.available());
        for isa in Isa::ALL {
            let u = isa.usable();
            assert!(u <= isa && u.available(), "{isa:?} -> {u:?}");
            if isa.available() {
                assert_eq!(u, isa);
            }
        }
        assert!(Isa::current().available());
        assert_eq!(super::has_avx2(), Isa::current() >= Isa::Avx2);
    }
}
