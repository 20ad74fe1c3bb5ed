//! The batch entry points of the eight-wide BVH, each run with the lane backend of an
//! [`Isa`] level: [`crate::accel::simd::run`] compiles the traversal once per level (with
//! that level's target features) and picks the best level the CPU has. Results never
//! depend on the level.

use super::node::Bvh8;
use crate::accel::ray32::{Hit32, Ray32};
use crate::accel::simd::{self, Isa, LaneKernel, Lanes8};

/// A batch query as a [`LaneKernel`]: the `Bvh8` method `$method` over the given
/// arguments, and the functions that run it with the current or a given backend.
macro_rules! entry_point {
    ($kernel:ident, $method:ident, $current:ident, $with_isa:ident,
     ($($arg:ident: $ty:ty),*), $doc:literal) => {
        struct $kernel<'a> {
            bvh: &'a Bvh8,
            $($arg: $ty,)*
        }

        impl LaneKernel for $kernel<'_> {
            type Output = ();
            #[inline(always)]
            fn run<N: Lanes8>(self) {
                self.bvh.$method::<N>($(self.$arg),*)
            }
        }

        #[doc = $doc]
        #[doc = "with the fastest lane backend the CPU supports ([`Isa::current`])."]
        #[inline]
        pub(crate) fn $current<'a>(bvh: &'a Bvh8, $($arg: $ty),*) {
            $with_isa(Isa::current(), bvh, $($arg),*)
        }

        #[doc = concat!("[`", stringify!($current), "`] with the backend `isa` (or the best one below it this CPU has).")]
        pub(crate) fn $with_isa<'a>(isa: Isa, bvh: &'a Bvh8, $($arg: $ty),*) {
            simd::run(isa, $kernel { bvh, $($arg),* })
        }
    };
}

entry_point!(
    IntersectEach,
    intersect_each,
    intersect8,
    intersect8_isa,
    (rays: &'a [Ray32], out: &'a mut [Hit32], stack: &'a mut Vec<(u32, f32)>),
    "Closest hits of `rays` into `out` (same length), one ray at a time,"
);
entry_point!(
    OccludedEach,
    occluded_each,
    occluded8,
    occluded8_isa,
    (rays: &'a [Ray32], out: &'a mut [bool], stack: &'a mut Vec<u32>),
    "Any-hit queries of `rays` into `out`, one ray at a time,"
);
entry_point!(
    IntersectStream,
    intersect_stream,
    intersect8_stream,
    intersect8_stream_isa,
    (rays: &'a [Ray32], out: &'a mut [Hit32]),
    "Closest hits of a batch, several rays interleaved (identical to [`intersect8`]'s),"
);
entry_point!(
    OccludedStream,
    occluded_stream,
    occluded8_stream,
    occluded8_stream_isa,
    (rays: &'a [Ray32], out: &'a mut [bool]),
    "Any-hit queries of a batch, several rays interleaved,"
);
