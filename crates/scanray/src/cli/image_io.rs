//! Encoding rendered images: PNG and binary PPM (8-bit sRGB) and PFM (linear float).
//!
//! - PNG and PPM: each linear channel is clamped to [0, 1] (NaN becomes 0), encoded with the
//!   sRGB transfer function of IEC 61966-2-1 (12.92·c below 0.0031308, otherwise
//!   1.055·c^(1/2.4) − 0.055) and rounded to the nearest of the 256 levels, exactly on every
//!   f32 ([`scanray_raster::encode_srgb8`], the encoder the raster canvas uses too). The PNG
//!   carries an `sRGB` chunk.
//! - PFM: the linear values unclamped, as little-endian float32, header `PF\nW H\n-1.0\n`
//!   (negative scale = little-endian), rows from the bottom of the image to the top as the
//!   format defines.
//!
//! Invariant: encoding is a pure function of the pixels; files are written elsewhere
//! ([`super::output::write_atomic`]).

use super::CliError;
use scanray_raster::encode_srgb8;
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

/// The image as 8-bit sRGB, row-major from the top, 3 bytes per pixel.
pub fn to_srgb8(image: &Image) -> Vec<u8> {
    let mut out = Vec::with_capacity(image.pixels.len() * 3);
    for p in &image.pixels {
        out.extend_from_slice(&[encode_srgb8(p[0]), encode_srgb8(p[1]), encode_srgb8(p[2])]);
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
