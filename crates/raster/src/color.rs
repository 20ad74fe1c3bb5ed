//! Colours: [`Rgba8`], premultiplied alpha, and the IEC 61966-2-1 sRGB transfer curves.
//!
//! Premultiplying rounds to nearest through [`mul_div255`] (`round(a·b / 255)`, exact for
//! every byte pair), so a premultiplied channel never exceeds its alpha.
//!
//! The sRGB curves are given in f64 ([`srgb_to_linear`], [`linear_to_srgb`]); the 8-bit
//! conversions are tables built from them. [`encode_srgb8`] is the one encoder of linear light
//! to 8-bit sRGB in scanray (the canvas's linear-light blending and the ray tracer's PNG and
//! PPM output both use it). It is exact: for every `f32` it returns
//! `round(255 · linear_to_srgb(clamp(l, 0, 1)))` evaluated in f64 (NaN gives 0), without a
//! `powf` per call. The result is a monotone step function of the input, so it is read from
//! the 255 step thresholds (each the least `f32` whose curve value rounds up to its level,
//! found by bisection on the f64 curve itself) and the level at the start of each block of
//! 2¹⁶ consecutive `f32` bit patterns; from there at most a step or two is walked.

use std::sync::OnceLock;

/// A straight (non-premultiplied) 8-bit sRGB colour with alpha.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Rgba8 {
    /// Red.
    pub r: u8,
    /// Green.
    pub g: u8,
    /// Blue.
    pub b: u8,
    /// Alpha (255 = opaque).
    pub a: u8,
}

impl Rgba8 {
    /// Makes a colour.
    pub const fn new(r: u8, g: u8, b: u8, a: u8) -> Self {
        Self { r, g, b, a }
    }
    /// An opaque colour.
    pub const fn rgb(r: u8, g: u8, b: u8) -> Self {
        Self { r, g, b, a: 255 }
    }
    /// Opaque black.
    pub const BLACK: Rgba8 = Rgba8::rgb(0, 0, 0);
    /// Opaque white.
    pub const WHITE: Rgba8 = Rgba8::rgb(255, 255, 255);
    /// Fully transparent.
    pub const TRANSPARENT: Rgba8 = Rgba8::new(0, 0, 0, 0);
}

/// `round(a·b / 255)` for bytes, exact for all inputs (Blinn's trick).
#[inline]
pub const fn mul_div255(a: u8, b: u8) -> u8 {
    let t = a as u32 * b as u32 + 128;
    ((t + (t >> 8)) >> 8) as u8
}

/// Straight → premultiplied, rounded to nearest.
#[inline]
pub const fn premultiply(c: Rgba8) -> [u8; 4] {
    [
        mul_div255(c.r, c.a),
        mul_div255(c.g, c.a),
        mul_div255(c.b, c.a),
        c.a,
    ]
}

/// Premultiplied → straight, rounded to nearest; alpha 0 gives transparent black.
#[inline]
pub fn unpremultiply(p: [u8; 4]) -> Rgba8 {
    let a = p[3] as u32;
    if a == 0 {
        return Rgba8::TRANSPARENT;
    }
    let f = |c: u8| -> u8 {
        let v = (c as u32 * 255 + a / 2) / a;
        if v > 255 {
            255
        } else {
            v as u8
        }
    };
    Rgba8::new(f(p[0]), f(p[1]), f(p[2]), p[3])
}

/// The IEC 61966-2-1 sRGB decoding curve (code value in \[0,1\] → linear light).
pub fn srgb_to_linear(c: f64) -> f64 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The IEC 61966-2-1 sRGB encoding curve (linear light in \[0,1\] → code value).
pub fn linear_to_srgb(l: f64) -> f64 {
    if l <= 0.0031308 {
        l * 12.92
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// Linear light of an 8-bit sRGB code value, by table.
#[inline]
pub fn decode_srgb8(c: u8) -> f32 {
    tables().decode[c as usize]
}

/// The 8-bit sRGB code value of linear light `l`: `round(255 · linear_to_srgb(l))` in f64
/// with `l` clamped to \[0,1\] and NaN taken as 0, exactly, by table (see the module
/// documentation).
#[inline]
pub fn encode_srgb8(l: f32) -> u8 {
    if l.is_nan() || l <= 0.0 {
        return 0;
    }
    if l >= 1.0 {
        return 255;
    }
    let t = tables();
    let mut v = t.block_level[(l.to_bits() >> BLOCK_SHIFT) as usize];
    while v < 255 && l >= t.threshold[usize::from(v) + 1] {
        v += 1;
    }
    v
}

/// The definition [`encode_srgb8`] tabulates: the f64 curve, rounded half away from zero.
fn encode_by_curve(l: f32) -> u8 {
    let c = if l.is_nan() {
        0.0
    } else {
        f64::from(l).clamp(0.0, 1.0)
    };
    // The curve maps [0, 1] onto [0, 1].
    (linear_to_srgb(c) * 255.0).round() as u8
}

/// `f32` bit patterns per block of [`SrgbTables::block_level`].
const BLOCK_SHIFT: u32 = 16;

struct SrgbTables {
    /// Linear light of each 8-bit code value.
    decode: [f32; 256],
    /// `threshold[k]` is the least `f32` `x` with `encode_by_curve(x) >= k` (index 0 unused).
    threshold: [f32; 256],
    /// The level of the first `f32` of each block of 2¹⁶ bit patterns up to 1.0.
    block_level: Vec<u8>,
}

fn tables() -> &'static SrgbTables {
    static T: OnceLock<SrgbTables> = OnceLock::new();
    T.get_or_init(|| {
        let mut decode = [0f32; 256];
        for (i, d) in decode.iter_mut().enumerate() {
            *d = srgb_to_linear(i as f64 / 255.0) as f32;
        }
        let one = 1.0f32.to_bits();
        let mut threshold = [0.0f32; 256];
        for (k, t) in threshold.iter_mut().enumerate().skip(1) {
            // The curve is monotone in x, and so in the bits of non-negative x.
            let (mut lo, mut hi) = (0u32, one); // curve(lo) < k <= curve(hi)
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if usize::from(encode_by_curve(f32::from_bits(mid))) >= k {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *t = f32::from_bits(hi);
        }
        let block_level = (0..=(one >> BLOCK_SHIFT))
            .map(|b| encode_by_curve(f32::from_bits(b << BLOCK_SHIFT)))
            .collect();
        SrgbTables {
            decode,
            threshold,
            block_level,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mul_div255_is_exact_rounding() {
        for a in 0..=255u32 {
            for b in 0..=255u32 {
                let exact = ((a * b) as f64 / 255.0).round() as u32;
                assert_eq!(mul_div255(a as u8, b as u8) as u32, exact, "{a}*{b}");
            }
        }
    }

    /// The sRGB level by exact search, independent of the forward curve: the level whose
    /// value k/255 is nearest the encoded value, found by decoding each level boundary in f64.
    fn encode_by_inverse(c: f64) -> u8 {
        let c = c.clamp(0.0, 1.0);
        // Level k covers encoded values [(k − ½)/255, (k + ½)/255); decode the boundary.
        (0..=255u32)
            .rev()
            .find(|&k| k == 0 || c >= srgb_to_linear((f64::from(k) - 0.5) / 255.0))
            .unwrap() as u8
    }

    #[test]
    fn encoder_matches_the_inverse_curve() {
        for i in 0..=100_000 {
            let c = i as f32 / 100_000.0;
            assert_eq!(encode_srgb8(c), encode_by_inverse(f64::from(c)), "c = {c}");
        }
    }

    #[test]
    fn encoder_is_the_f64_curve_at_every_step() {
        // Both are monotone step functions of the input, so agreeing on both sides of every
        // step of the curve (and at the ends) makes them equal on every f32.
        let t = tables();
        for k in 1..=255usize {
            let x = t.threshold[k];
            let below = f32::from_bits(x.to_bits() - 1);
            assert_eq!(usize::from(encode_by_curve(x)), k, "curve at threshold {k}");
            assert_eq!(
                usize::from(encode_by_curve(below)),
                k - 1,
                "curve below {k}"
            );
            for y in [x, below, f32::from_bits(x.to_bits() + 1)] {
                assert_eq!(encode_srgb8(y), encode_by_curve(y), "x = {y:e}");
            }
        }
        // Seeded random bit patterns in [0, 1], and the special values.
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = f32::from_bits((s >> 32) as u32 % (1.0f32.to_bits() + 1));
            assert_eq!(encode_srgb8(x), encode_by_curve(x), "x = {x:e}");
        }
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            1e-45,
        ] {
            assert_eq!(encode_srgb8(x), encode_by_curve(x), "x = {x:e}");
        }
    }

    #[test]
    fn encoder_fixed_points_and_clamping() {
        assert_eq!(encode_srgb8(0.0), 0);
        assert_eq!(encode_srgb8(1.0), 255);
        assert_eq!(encode_srgb8(-3.0), 0);
        assert_eq!(encode_srgb8(7.0), 255);
        assert_eq!(encode_srgb8(f32::NAN), 0);
        assert_eq!(encode_srgb8(f32::INFINITY), 255);
        // 0.5 encodes to 0.73536 -> 187.52 -> 188.
        assert_eq!(encode_srgb8(0.5), 188);
        // The linear segment: 0.002 * 12.92 * 255 = 6.59 -> 7.
        assert_eq!(encode_srgb8(0.002), 7);
    }

    #[test]
    fn premultiply_round_trips_opaque_and_keeps_channels_below_alpha() {
        for a in 0..=255u8 {
            for c in 0..=255u8 {
                let p = premultiply(Rgba8::new(c, c, c, a));
                assert!(p[0] <= p[3]);
                if a == 255 {
                    assert_eq!(unpremultiply(p), Rgba8::rgb(c, c, c));
                }
            }
        }
        assert_eq!(unpremultiply([0, 0, 0, 0]), Rgba8::TRANSPARENT);
    }
}
