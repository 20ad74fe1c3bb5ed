//! Encoding rendered images: PNG and binary PPM (8-bit sRGB) and PFM (linear float).
//!
//! - PNG and PPM: each linear channel is clamped to [0, 1] (NaN becomes 0), encoded with the
//!   sRGB transfer function of IEC 61966-2-1 (12.92·c below 0.0031308, otherwise
//!   1.055·c^(1/2.4) − 0.055) and rounded to the nearest of the 256 levels. The PNG carries an
//!   `sRGB` chunk.
//! - PFM: the linear values unclamped, as little-endian float32, header `PF\nW H\n-1.0\n`
//!   (negative scale = little-endian), rows from the bottom of the image to the top as the
//!   format defines.
//!
//! Invariant: encoding is a pure function of the pixels; files are written elsewhere
//! ([`super::output::write_atomic`]).

use super::CliError;
use scanray_trace::Image;
use std::path::Path;

/// An output file format, chosen by the file extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// PNG, 8-bit sRGB.
    Png,
    /// Binary PPM (P6), 8-bit sRGB.
    Ppm,
    /// Portable float map, linear float32.
    Pfm,
}

impl Format {
    /// The format named by `path`'s extension (case-insensitive).
    pub fn from_path(path: &Path) -> Result<Self, CliError> {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("png") => Ok(Format::Png),
            Some("ppm") => Ok(Format::Ppm),
            Some("pfm") => Ok(Format::Pfm),
            _ => Err(CliError(format!(
                "{}: unknown output format (use .png, .ppm or .pfm)",
                path.display()
            ))),
        }
    }
}

/// Encodes `image` in `format`.
pub fn encode(image: &Image, format: Format) -> Result<Vec<u8>, CliError> {
    match format {
        Format::Png => encode_png(image),
        Format::Ppm => Ok(encode_ppm(image)),
        Format::Pfm => Ok(encode_pfm(image)),
    }
}

/// One linear channel to an 8-bit sRGB level (IEC 61966-2-1, clamped, nearest level).
///
/// Bit-identical to [`srgb8_curve`], which evaluates the curve in f64, but without a `powf`
/// per channel: the result is a step function of the f32 input, so it is read from the 255
/// step thresholds (each the least f32 whose curve value rounds up to its level, found by
/// bisection on the curve itself) and a table of the level at the start of each block of
/// 2¹⁶ consecutive f32 bit patterns.
#[inline]
pub fn srgb8(linear: f32) -> u8 {
    if linear.is_nan() || linear <= 0.0 {
        return 0;
    }
    if linear >= 1.0 {
        return 255;
    }
    let t = srgb_table();
    let mut v = t.block_level[(linear.to_bits() >> SRGB_BLOCK_SHIFT) as usize];
    while v < 255 && linear >= t.threshold[usize::from(v) + 1] {
        v += 1;
    }
    v
}

/// The reference: one linear channel to an 8-bit sRGB level by evaluating the curve in f64.
pub fn srgb8_curve(linear: f32) -> u8 {
    let c = if linear.is_nan() {
        0.0
    } else {
        f64::from(linear).clamp(0.0, 1.0)
    };
    let v = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    // v is in [0, 1]; round half away from zero to the nearest level.
    (v * 255.0).round() as u8
}

/// f32 bit patterns per block of [`SrgbTable::block_level`].
const SRGB_BLOCK_SHIFT: u32 = 16;

/// The step thresholds of [`srgb8_curve`] on the f32 inputs in [0, 1].
struct SrgbTable {
    /// `threshold[k]` is the least f32 `x` with `srgb8_curve(x) >= k` (index 0 unused).
    threshold: [f32; 256],
    /// The level of the first f32 of each block of 2¹⁶ bit patterns below 1.0.
    block_level: Vec<u8>,
}

fn srgb_table() -> &'static SrgbTable {
    static TABLE: std::sync::OnceLock<SrgbTable> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        let one = 1.0f32.to_bits();
        let mut threshold = [0.0f32; 256];
        for (k, t) in threshold.iter_mut().enumerate().skip(1) {
            // The curve is monotone in x, and so in the bits of non-negative x.
            let (mut lo, mut hi) = (0u32, one); // curve(lo) < k <= curve(hi)
            while hi - lo > 1 {
                let mid = lo + (hi - lo) / 2;
                if usize::from(srgb8_curve(f32::from_bits(mid))) >= k {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            *t = f32::from_bits(hi);
        }
        let block_level = (0..=(one >> SRGB_BLOCK_SHIFT))
            .map(|b| srgb8_curve(f32::from_bits(b << SRGB_BLOCK_SHIFT)))
            .collect();
        SrgbTable {
            threshold,
            block_level,
        }
    })
}

/// The image as 8-bit sRGB, row-major from the top, 3 bytes per pixel.
pub fn to_srgb8(image: &Image) -> Vec<u8> {
    let mut out = Vec::with_capacity(image.pixels.len() * 3);
    for p in &image.pixels {
        out.extend_from_slice(&[srgb8(p[0]), srgb8(p[1]), srgb8(p[2])]);
    }
    out
}

/// PNG bytes (8-bit RGB, sRGB chunk).
pub fn encode_png(image: &Image) -> Result<Vec<u8>, CliError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, image.width, image.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        enc.set_source_srgb(png::SrgbRenderingIntent::Perceptual);
        let mut w = enc
            .write_header()
            .map_err(|e| CliError(format!("PNG encoding failed: {e}")))?;
        w.write_image_data(&to_srgb8(image))
            .map_err(|e| CliError(format!("PNG encoding failed: {e}")))?;
    }
    Ok(out)
}

/// Binary PPM (P6) bytes.
pub fn encode_ppm(image: &Image) -> Vec<u8> {
    let mut out = format!("P6\n{} {}\n255\n", image.width, image.height).into_bytes();
    out.extend(to_srgb8(image));
    out
}

/// PFM bytes: linear float32, little-endian, bottom row first.
pub fn encode_pfm(image: &Image) -> Vec<u8> {
    let mut out = format!("PF\n{} {}\n-1.0\n", image.width, image.height).into_bytes();
    let w = image.width as usize;
    out.reserve(image.pixels.len() * 12);
    for row in image.pixels.chunks(w.max(1)).rev() {
        for p in row {
            for c in p {
                out.extend_from_slice(&c.to_le_bytes());
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sRGB level by exact search: the level whose value k/255 is nearest the encoded
    /// value, computed from the inverse curve (decode each level boundary), in f64.
    fn srgb8_by_inverse(c: f64) -> u8 {
        let decode = |v: f64| {
            if v <= 0.04045 {
                v / 12.92
            } else {
                ((v + 0.055) / 1.055).powf(2.4)
            }
        };
        let c = c.clamp(0.0, 1.0);
        // Level k covers encoded values [(k - 0.5)/255, (k + 0.5)/255); decode the boundary.
        (0..=255u32)
            .rev()
            .find(|&k| k == 0 || c >= decode((f64::from(k) - 0.5) / 255.0))
            .unwrap() as u8
    }

    #[test]
    fn srgb_matches_the_inverse_curve() {
        for i in 0..=100_000 {
            let c = i as f32 / 100_000.0;
            assert_eq!(srgb8(c), srgb8_by_inverse(f64::from(c)), "c = {c}");
        }
    }

    #[test]
    fn srgb_table_is_the_curve_at_every_step() {
        // Both are monotone step functions of the input, so agreeing on both sides of every
        // step of the curve (and at the ends) makes them equal on every f32.
        let t = srgb_table();
        for k in 1..=255usize {
            let x = t.threshold[k];
            let below = f32::from_bits(x.to_bits() - 1);
            assert_eq!(usize::from(srgb8_curve(x)), k, "curve at threshold {k}");
            assert_eq!(usize::from(srgb8_curve(below)), k - 1, "curve below {k}");
            for y in [x, below, f32::from_bits(x.to_bits() + 1)] {
                assert_eq!(srgb8(y), srgb8_curve(y), "x = {y:e}");
            }
        }
        // Seeded random bit patterns in [0, 1], and the special values.
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        for _ in 0..200_000 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            let x = f32::from_bits((s >> 32) as u32 % (1.0f32.to_bits() + 1));
            assert_eq!(srgb8(x), srgb8_curve(x), "x = {x:e}");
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
            assert_eq!(srgb8(x), srgb8_curve(x), "x = {x:e}");
        }
    }

    #[test]
    fn srgb_fixed_points_and_clamping() {
        assert_eq!(srgb8(0.0), 0);
        assert_eq!(srgb8(1.0), 255);
        assert_eq!(srgb8(-3.0), 0);
        assert_eq!(srgb8(7.0), 255);
        assert_eq!(srgb8(f32::NAN), 0);
        assert_eq!(srgb8(f32::INFINITY), 255);
        // 0.5 encodes to 0.73536 -> 187.52 -> 188.
        assert_eq!(srgb8(0.5), 188);
        // The linear segment: 0.002 * 12.92 * 255 = 6.59 -> 7.
        assert_eq!(srgb8(0.002), 7);
    }

    fn sample() -> Image {
        // 2 × 2: top row red, green; bottom row blue, (2, -1, 0.5).
        Image::new(
            2,
            2,
            vec![
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 0.0, 1.0],
                [2.0, -1.0, 0.5],
            ],
        )
    }

    #[test]
    fn pfm_layout() {
        let b = encode_pfm(&sample());
        let header = b"PF\n2 2\n-1.0\n";
        assert_eq!(&b[..header.len()], header);
        let floats: Vec<f32> = b[header.len()..]
            .chunks(4)
            .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
            .collect();
        // Bottom row first, unclamped.
        assert_eq!(
            floats,
            [0.0, 0.0, 1.0, 2.0, -1.0, 0.5, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
        );
    }

    #[test]
    fn ppm_layout() {
        let b = encode_ppm(&sample());
        let header = b"P6\n2 2\n255\n";
        assert_eq!(&b[..header.len()], header);
        assert_eq!(
            &b[header.len()..],
            [255, 0, 0, 0, 255, 0, 0, 0, 255, 255, 0, 188]
        );
    }

    #[test]
    fn png_round_trips() {
        let bytes = encode_png(&sample()).unwrap();
        let dec = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (2, 2));
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&buf[..info.buffer_size()], to_srgb8(&sample()).as_slice());
        assert!(reader.info().srgb.is_some());
    }

    #[test]
    fn format_from_extension() {
        assert_eq!(
            Format::from_path(Path::new("a/b.PNG")).unwrap(),
            Format::Png
        );
        assert_eq!(Format::from_path(Path::new("x.ppm")).unwrap(), Format::Ppm);
        assert_eq!(Format::from_path(Path::new("x.pfm")).unwrap(), Format::Pfm);
        assert!(Format::from_path(Path::new("x.jpg")).is_err());
        assert!(Format::from_path(Path::new("x")).is_err());
    }
}
