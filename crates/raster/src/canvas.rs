//! The RGBA8 canvas: the only code in scanray that writes pixel memory.
//!
//! Colours come in *straight* (non-premultiplied) and are stored *premultiplied*, so that
//! source-over is one multiply-add per channel (Porter & Duff 1984):
//! `dst' = src·α_s + dst·(1 − α_s)`, with every product rounded to nearest through
//! [`mul_div255`]. Invariants: a stored channel never exceeds the stored alpha; drawing an
//! opaque colour with full coverage stores exactly that colour.
//!
//! Output: PNG through the `png` crate (un-premultiplied, 8-bit RGBA) and binary PPM (P6,
//! composited over black, which for premultiplied storage is the stored RGB).

use crate::{Point, RasterError, Rect};
use std::io::Write;

/// The largest canvas, in pixels (2^28): 1 GiB of RGBA8.
pub const MAX_PIXELS: u64 = 1 << 28;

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

/// An RGBA8 canvas with premultiplied storage, row-major from the top-left pixel.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Canvas {
    width: u32,
    height: u32,
    /// Premultiplied RGBA, 4 bytes a pixel, row-major.
    data: Vec<u8>,
}

impl Canvas {
    /// A transparent canvas. Errors for a zero side or more than [`MAX_PIXELS`] pixels;
    /// never aborts on allocation for sizes within the limit it checks.
    pub fn new(width: u32, height: u32) -> Result<Self, RasterError> {
        if width == 0 || height == 0 {
            return Err(RasterError::EmptyCanvas);
        }
        if width as u64 * height as u64 > MAX_PIXELS {
            return Err(RasterError::CanvasTooLarge { width, height });
        }
        let len = width as usize * height as usize * 4;
        let mut data = Vec::new();
        data.try_reserve_exact(len)
            .map_err(|_| RasterError::CanvasTooLarge { width, height })?;
        data.resize(len, 0);
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// A canvas filled with one colour.
    pub fn filled(width: u32, height: u32, color: Rgba8) -> Result<Self, RasterError> {
        let mut c = Self::new(width, height)?;
        c.clear(color);
        Ok(c)
    }

    /// Width in pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The canvas bounds as a half-open rect, for clipping.
    pub fn bounds(&self) -> Rect {
        Rect::from_size(self.width, self.height)
    }

    /// Premultiplied RGBA bytes, row-major.
    pub fn data(&self) -> &[u8] {
        &self.data
    }

    /// Mutable premultiplied RGBA bytes, row-major.
    pub fn data_mut(&mut self) -> &mut [u8] {
        &mut self.data
    }

    /// Sets every pixel to `color` (replacing, not blending).
    pub fn clear(&mut self, color: Rgba8) {
        let p = premultiply(color);
        for px in self.data.chunks_exact_mut(4) {
            px.copy_from_slice(&p);
        }
    }

    #[inline]
    fn index(&self, x: i32, y: i32) -> Option<usize> {
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            return None;
        }
        Some((y as usize * self.width as usize + x as usize) * 4)
    }

    /// The stored premultiplied pixel, or `None` outside the canvas.
    pub fn pixel_premultiplied(&self, p: Point) -> Option<[u8; 4]> {
        let i = self.index(p.x, p.y)?;
        Some([self.data[i], self.data[i + 1], self.data[i + 2], self.data[i + 3]])
    }

    /// The pixel as a straight colour, or `None` outside the canvas.
    pub fn pixel(&self, p: Point) -> Option<Rgba8> {
        self.pixel_premultiplied(p).map(unpremultiply)
    }

    /// Source-over blends `color` at `p` with coverage `cov` (0..=255). Points outside the
    /// canvas are ignored.
    #[inline]
    pub fn blend_pixel(&mut self, p: Point, color: Rgba8, cov: u8) {
        if let Some(i) = self.index(p.x, p.y) {
            let src = premultiply(color);
            blend_px(&mut self.data[i..i + 4], src, cov);
        }
    }

    /// Source-over blends `color` at `p` with full coverage.
    #[inline]
    pub fn plot(&mut self, p: Point, color: Rgba8) {
        self.blend_pixel(p, color, 255);
    }

    /// Source-over blends `color` over the half-open run `x0 <= x < x1` of row `y`, clipped
    /// to the canvas.
    pub fn fill_span(&mut self, y: i32, x0: i32, x1: i32, color: Rgba8) {
        if y < 0 || y as u32 >= self.height {
            return;
        }
        let x0 = x0.max(0);
        let x1 = x1.min(self.width.min(i32::MAX as u32) as i32);
        if x0 >= x1 {
            return;
        }
        let row = y as usize * self.width as usize * 4;
        let span = &mut self.data[row + x0 as usize * 4..row + x1 as usize * 4];
        let src = premultiply(color);
        if src[3] == 255 {
            for px in span.chunks_exact_mut(4) {
                px.copy_from_slice(&src);
            }
        } else {
            for px in span.chunks_exact_mut(4) {
                blend_px(px, src, 255);
            }
        }
    }

    /// PNG bytes (8-bit straight RGBA).
    pub fn encode_png(&self) -> Result<Vec<u8>, RasterError> {
        let mut out = Vec::new();
        {
            let mut enc = png::Encoder::new(&mut out, self.width, self.height);
            enc.set_color(png::ColorType::Rgba);
            enc.set_depth(png::BitDepth::Eight);
            let mut w = enc
                .write_header()
                .map_err(|e| RasterError::Io(e.to_string()))?;
            let straight: Vec<u8> = self
                .data
                .chunks_exact(4)
                .flat_map(|p| {
                    let c = unpremultiply([p[0], p[1], p[2], p[3]]);
                    [c.r, c.g, c.b, c.a]
                })
                .collect();
            w.write_image_data(&straight)
                .map_err(|e| RasterError::Io(e.to_string()))?;
        }
        Ok(out)
    }

    /// Binary PPM (P6) bytes: RGB composited over black.
    pub fn encode_ppm(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.data.len() / 4 * 3 + 32);
        let _ = write!(out, "P6\n{} {}\n255\n", self.width, self.height);
        for p in self.data.chunks_exact(4) {
            out.extend_from_slice(&p[..3]);
        }
        out
    }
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

/// Source-over of premultiplied `src` scaled by coverage onto premultiplied `dst`.
#[inline]
fn blend_px(dst: &mut [u8], src: [u8; 4], cov: u8) {
    let s = if cov == 255 {
        src
    } else {
        [
            mul_div255(src[0], cov),
            mul_div255(src[1], cov),
            mul_div255(src[2], cov),
            mul_div255(src[3], cov),
        ]
    };
    let inv = 255 - s[3];
    for k in 0..4 {
        dst[k] = s[k] + mul_div255(dst[k], inv);
    }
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

    #[test]
    fn sizes_are_checked() {
        assert_eq!(Canvas::new(0, 5), Err(RasterError::EmptyCanvas));
        assert!(matches!(
            Canvas::new(1 << 15, 1 << 14),
            Err(RasterError::CanvasTooLarge { .. })
        ));
        assert!(Canvas::new(u32::MAX, u32::MAX).is_err());
    }

    #[test]
    fn opaque_plot_stores_colour_and_half_alpha_blends() {
        let mut c = Canvas::filled(2, 1, Rgba8::WHITE).unwrap();
        c.plot(Point::new(0, 0), Rgba8::rgb(10, 20, 30));
        assert_eq!(c.pixel(Point::new(0, 0)), Some(Rgba8::rgb(10, 20, 30)));
        c.plot(Point::new(1, 0), Rgba8::new(0, 0, 0, 128));
        // 255·(1−128/255) = 127 exactly.
        assert_eq!(c.pixel(Point::new(1, 0)), Some(Rgba8::rgb(127, 127, 127)));
        assert_eq!(c.pixel(Point::new(2, 0)), None);
    }

    #[test]
    fn ppm_header_and_size() {
        let c = Canvas::filled(3, 2, Rgba8::rgb(1, 2, 3)).unwrap();
        let ppm = c.encode_ppm();
        assert!(ppm.starts_with(b"P6\n3 2\n255\n"));
        assert_eq!(ppm.len(), 11 + 18);
        assert_eq!(&ppm[11..14], &[1, 2, 3]);
    }
}
