//! Eight-lane f32 arithmetic behind one trait, [`Lanes8`], with one backend per file: the
//! AVX2 one (`avx2`, private, x86_64 only, runtime-detected with `is_x86_feature_detected!`)
//! and the scalar fallback ([`Scalar8`]: plain `[f32; 8]` loops, which the compiler may
//! vectorize with the baseline SSE2 or NEON) everywhere else.
//!
//! Code generic over [`Lanes8`] is written once as a [`LaneKernel`] and run by [`run`] at
//! one of three levels ([`Isa`]): the scalar fallback, AVX2, and the very same AVX2 code
//! compiled with AVX-512 (F, VL, BW, DQ) enabled. The last uses no 512-bit arithmetic and
//! the same IEEE operations; what it gains is the encoding: 32 vector registers instead of
//! 16 (fewer spills of per-ray constants) and compares into mask registers.
//! [`Isa::current`] picks the best level the CPU has.
//!
//! All operations are IEEE single precision without fused multiply-add, and `min`/`max`
//! follow SSE's rule (`a < b ? a : b`), so every backend returns bit-identical results.
//!
//! This is the crate's one fenced `unsafe` module: the AVX2 backend calls `core::arch`
//! intrinsics. Soundness: its lane type is private to `avx2`, and a value of it only comes
//! into existence inside a kernel that [`run`] started in a `#[target_feature]` function of
//! that file, which [`run`] only calls with a level [`Isa::usable`] returned, i.e. after
//! `is_x86_feature_detected!` confirmed every one of its features.
//!
//! Invariant: kernels never feed NaN to `min`/`max` (SSE's `minps` is not symmetric in NaN),
//! which the callers guarantee by clamping inverse directions to finite values.
#![allow(unsafe_code)]

#[cfg(target_arch = "x86_64")]
mod avx2;
mod lanes;
mod scalar;

pub(crate) use lanes::{LaneKernel, Lanes8};
pub(crate) use scalar::Scalar8;

/// Runs `kernel` with the lane backend of `isa` (or the best level below it this CPU has):
/// the AVX-512 or AVX2 compilation of the AVX2 backend, else [`Scalar8`].
#[inline(always)]
pub(crate) fn run<K: LaneKernel>(isa: Isa, kernel: K) -> K::Output {
    match isa.usable() {
        // SAFETY (both arms): `usable` only returns a level the CPU was detected to have.
        #[cfg(target_arch = "x86_64")]
        Isa::Avx512 => unsafe { avx2::run_avx512(kernel) },
        #[cfg(target_arch = "x86_64")]
        Isa::Avx2 => unsafe { avx2::run_avx2(kernel) },
        _ => kernel.run::<Scalar8>(),
    }
}

/// The instruction set of the fast lane backends.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Isa {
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
pub(crate) fn has_avx2() -> bool {
    Isa::current() >= Isa::Avx2
}

/// Hints the CPU to start loading `lines` cache lines from `p` into L1. Any address is
/// allowed (a prefetch never faults and has no architectural effect); a no-op off x86_64.
#[inline(always)]
pub(crate) fn prefetch_lines(p: *const u8, lines: usize) {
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

#[cfg(test)]
mod tests {
    use super::{has_avx2, Isa};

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
        assert_eq!(has_avx2(), Isa::current() >= Isa::Avx2);
    }
}
