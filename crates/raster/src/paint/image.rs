//! The image shader: a premultiplied RGBA8 picture placed on the canvas by an affine
//! transform, sampled per pixel centre, for SVG's `<image>` and for pattern tiles.
//!
//! A device pixel centre is mapped back into the picture's space, where picture pixel
//! `(i, j)` covers `[i, i+1] × [j, j+1]`. Nearest sampling takes the pixel that contains
//! the point; bilinear sampling weighs the four pixels whose centres surround it, on the
//! premultiplied values (so transparent pixels do not darken edges). Outside the picture,
//! [`Tiling::Clamp`] repeats the nearest edge pixel (tiny-skia's `SpreadMode::Pad`, which
//! resvg draws images with) and [`Tiling::Repeat`] wraps around, as a pattern tile does.
//! Clamping leaves the picture's outline to the shape that is filled: a device pixel that
//! the picture's edge covers only in part (its centre outside the picture) takes the edge
//! colour times that coverage, instead of being cut a second time by the shader. The
//! result is multiplied by an 8-bit opacity.

use crate::path::Affine;
use crate::Canvas;

/// How the picture is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Filter {
    /// The pixel containing the point (`image-rendering: pixelated`).
    Nearest,
    /// Bilinear interpolation of the four nearest pixel centres.
    #[default]
    Bilinear,
    /// The Mitchell–Netravali cubic (B = C = 1/3) over the 4×4 nearest pixel centres, as
    /// Skia's and tiny-skia's bicubic filter; the result is clamped to valid premultiplied
    /// values (the kernel's negative lobes can overshoot).
    Bicubic,
}

/// The Mitchell–Netravali (B = C = 1/3) kernel at distance `d`.
#[inline]
fn mitchell(d: f32) -> f32 {
    let d = d.abs();
    if d < 1.0 {
        (7.0 * d * d * d - 12.0 * d * d + 16.0 / 3.0) / 6.0
    } else if d < 2.0 {
        (-7.0 / 3.0 * d * d * d + 12.0 * d * d - 20.0 * d + 32.0 / 3.0) / 6.0
    } else {
        0.0
    }
}

/// What lies outside the picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Tiling {
    /// Points outside the picture take its nearest edge pixel: the filled shape bounds it.
    #[default]
    Clamp,
    /// The picture repeats in both directions (a pattern tile).
    Repeat,
}

/// A picture placed on the canvas.
#[derive(Debug, Clone)]
pub struct ImageShader<'a> {
    image: &'a Canvas,
    /// Device → picture space.
    inverse: Affine,
    filter: Filter,
    tiling: Tiling,
    opacity: u8,
}

impl<'a> ImageShader<'a> {
    /// `to_device` maps picture space (pixel `(i, j)` covering `[i, i+1] × [j, j+1]`) to
    /// the canvas (pixel centres at integers). `None` when it is not invertible.
    pub fn new(
        image: &'a Canvas,
        to_device: &Affine,
        filter: Filter,
        tiling: Tiling,
        opacity: u8,
    ) -> Option<Self> {
        Some(Self {
            image,
            inverse: super::invert(to_device)?,
            filter,
            tiling,
            opacity,
        })
    }

    #[inline]
    fn texel(&self, i: i64, j: i64) -> [u32; 4] {
        let (w, h) = (self.image.width() as i64, self.image.height() as i64);
        let (i, j) = match self.tiling {
            Tiling::Clamp => (i.clamp(0, w - 1), j.clamp(0, h - 1)),
            Tiling::Repeat => (i.rem_euclid(w), j.rem_euclid(h)),
        };
        let k = ((j * w + i) * 4) as usize;
        let d = &self.image.data()[k..k + 4];
        [d[0] as u32, d[1] as u32, d[2] as u32, d[3] as u32]
    }

    /// The premultiplied sample at picture-space point `(u, v)`.
    #[inline]
    fn sample(&self, u: f64, v: f64) -> [u8; 4] {
        let (w, h) = (self.image.width() as f64, self.image.height() as f64);
        if !(u.is_finite() && v.is_finite()) {
            return [0; 4];
        }
        // Every tap (bicubic reaches two pixels) of a point further out lands on the same
        // clamped texels: bring far points in, so the texel indices stay small.
        let (u, v) = match self.tiling {
            Tiling::Clamp => (u.clamp(-4.0, w + 4.0), v.clamp(-4.0, h + 4.0)),
            Tiling::Repeat => (u, v),
        };
        let px = match self.filter {
            Filter::Nearest => {
                let t = self.texel(u.floor() as i64, v.floor() as i64);
                [t[0] as u8, t[1] as u8, t[2] as u8, t[3] as u8]
            }
            Filter::Bilinear => {
                let (x, y) = (u - 0.5, v - 0.5);
                let (fx, fy) = (x.floor(), y.floor());
                let (i, j) = (fx as i64, fy as i64);
                // Weights in 1/256 steps: exact integer blending of the four taps.
                let ax = ((x - fx) * 256.0).round() as u32;
                let ay = ((y - fy) * 256.0).round() as u32;
                let (t00, t10) = (self.texel(i, j), self.texel(i + 1, j));
                let (t01, t11) = (self.texel(i, j + 1), self.texel(i + 1, j + 1));
                let mut out = [0u8; 4];
                for k in 0..4 {
                    let top = t00[k] * (256 - ax) + t10[k] * ax;
                    let bot = t01[k] * (256 - ax) + t11[k] * ax;
                    let v = top * (256 - ay) + bot * ay;
                    out[k] = ((v + (1 << 15)) >> 16) as u8;
                }
                out
            }
            Filter::Bicubic => {
                let (x, y) = (u - 0.5, v - 0.5);
                let (fx, fy) = (x.floor(), y.floor());
                let (tx, ty) = ((x - fx) as f32, (y - fy) as f32);
                let (i, j) = (fx as i64, fy as i64);
                let wx = [-1.0f32, 0.0, 1.0, 2.0].map(|k| mitchell(k - tx));
                let wy = [-1.0f32, 0.0, 1.0, 2.0].map(|k| mitchell(k - ty));
                let mut acc = [0f32; 4];
                for (dj, wyj) in wy.iter().enumerate() {
                    for (di, wxi) in wx.iter().enumerate() {
                        let t = self.texel(i + di as i64 - 1, j + dj as i64 - 1);
                        let w = wxi * wyj;
                        for k in 0..4 {
                            acc[k] += w * t[k] as f32;
                        }
                    }
                }
                let a = acc[3].clamp(0.0, 255.0);
                let q = |c: f32| (c.clamp(0.0, a) + 0.5) as u8;
                [q(acc[0]), q(acc[1]), q(acc[2]), (a + 0.5) as u8]
            }
        };
        if self.opacity == 255 {
            px
        } else {
            px.map(|c| crate::color::mul_div255(c, self.opacity))
        }
    }

    /// Shades pixels `(x0 + i, y)` into `out` as premultiplied RGBA8.
    pub(crate) fn shade(&self, y: i32, x0: i32, out: &mut [[u8; 4]]) {
        let [a, b, c, d, e, f] = self.inverse.0;
        let (xf, yf) = (x0 as f64, y as f64);
        let (u0, v0) = (a * xf + c * yf + e, b * xf + d * yf + f);
        for (i, px) in out.iter_mut().enumerate() {
            let k = i as f64;
            *px = self.sample(u0 + a * k, v0 + b * k);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Point, Rgba8};

    fn picture() -> Canvas {
        let mut c = Canvas::new(3, 2).unwrap();
        let colors = [
            Rgba8::rgb(255, 0, 0),
            Rgba8::rgb(0, 255, 0),
            Rgba8::rgb(0, 0, 255),
            Rgba8::new(255, 255, 255, 128),
            Rgba8::rgb(0, 0, 0),
            Rgba8::new(0, 0, 0, 0),
        ];
        for (k, col) in colors.iter().enumerate() {
            c.plot(Point::new(k as i32 % 3, k as i32 / 3), *col);
        }
        c
    }

    /// At scale 1 with the picture's pixel (0,0) on device pixel (5,7) (its square
    /// `[0,1]²` on `[4.5,5.5] × [6.5,7.5]`), both filters reproduce the picture exactly
    /// (bilinear taps land on pixel centres) and take the nearest edge pixel outside.
    #[test]
    fn identity_placement_reproduces_the_picture() {
        let pic = picture();
        let place = Affine::translate(4.5, 6.5);
        // (Bicubic is not interpolating: its kernel is 8/9 at a pixel centre.)
        for filter in [Filter::Nearest, Filter::Bilinear] {
            let sh = ImageShader::new(&pic, &place, filter, Tiling::Clamp, 255).unwrap();
            for y in 5..10 {
                let mut row = [[9u8; 4]; 7];
                sh.shade(y, 3, &mut row);
                for (i, px) in row.iter().enumerate() {
                    let (x, yy) = (3 + i as i32 - 5, y - 7);
                    let edge = Point::new(x.clamp(0, 2), yy.clamp(0, 1));
                    let want = pic.pixel_premultiplied(edge).unwrap();
                    assert_eq!(*px, want, "{filter:?} ({x},{yy})");
                }
            }
        }
    }

    /// The kernel's weights at any offset sum to 1, so a uniform picture stays uniform.
    #[test]
    fn mitchell_weights_sum_to_one() {
        for k in 0..=64 {
            let t = k as f32 / 64.0;
            let sum: f32 = [-1.0f32, 0.0, 1.0, 2.0]
                .iter()
                .map(|&d| mitchell(d - t))
                .sum();
            assert!((sum - 1.0).abs() < 1e-6, "{t}: {sum}");
        }
        assert!(
            (mitchell(0.0) - 8.0 / 9.0).abs() < 1e-6 && (mitchell(1.0) - 1.0 / 18.0).abs() < 1e-6
        );
    }

    /// Repeat tiling wraps; bilinear halfway between two pixel centres is their rounded
    /// mean; opacity scales the premultiplied sample.
    #[test]
    fn repeat_bilinear_and_opacity() {
        let pic = picture();
        let sh = ImageShader::new(
            &pic,
            &Affine::IDENTITY,
            Filter::Nearest,
            Tiling::Repeat,
            255,
        )
        .unwrap();
        let mut row = [[0u8; 4]; 1];
        sh.shade(0, 3, &mut row); // u = 3.0 wraps to column 0
        assert_eq!(row[0], [255, 0, 0, 255]);
        let sh = ImageShader::new(
            &pic,
            &Affine::IDENTITY,
            Filter::Bilinear,
            Tiling::Clamp,
            128,
        )
        .unwrap();
        sh.shade(0, 1, &mut row); // u = 1: halfway between the red and green centres
        let mean = |a: u32, b: u32| ((a * 128 + b * 128 + 128) >> 8) as u8;
        let want = [mean(255, 0), mean(0, 255), 0, 255].map(|c| crate::color::mul_div255(c, 128));
        assert_eq!(row[0], want);
    }
}
