//! Supersampling by downsampling ("render at k× and downsample"): draw at k× resolution,
//! then reduce by an integer factor with a box filter (the mean of each k×k block) or a
//! tent filter (separable, radius k high-resolution pixels, renormalised at the borders),
//! in premultiplied space.
//!
//! Invariants: each output channel is rounded to nearest and never exceeds its alpha (the
//! premultiplied invariant), and a uniform k×k block gives back its colour.

use crate::{Canvas, RasterError, Rgba8};

/// The downsampling filter of [`Canvas::downsample`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DownsampleFilter {
    /// The mean of each k×k block.
    #[default]
    Box,
    /// A separable tent (triangle) of radius k high-resolution pixels around each output
    /// pixel's centre, renormalised at the borders.
    Tent,
}

impl Canvas {
    /// Reduces the canvas by an integer factor `k` (both sides must be multiples of k),
    /// averaging premultiplied values with `filter`: the "render at k× and downsample"
    /// antialiasing.
    pub fn downsample(&self, k: u32, filter: DownsampleFilter) -> Result<Canvas, RasterError> {
        if k == 0 || self.width() / k * k != self.width() || self.height() / k * k != self.height()
        {
            return Err(RasterError::OutOfRange(format!(
                "downsampling factor {k} does not divide {}x{}",
                self.width(),
                self.height()
            )));
        }
        let (ow, oh) = (self.width() / k, self.height() / k);
        let mut out = Canvas::new(ow, oh)?;
        match filter {
            DownsampleFilter::Box => {
                let n = k * k;
                let w = self.width() as usize;
                let mut acc = vec![0u32; ow as usize * 4];
                for oy in 0..oh as usize {
                    acc.iter_mut().for_each(|a| *a = 0);
                    for sy in oy * k as usize..(oy + 1) * k as usize {
                        let row = &self.data()[sy * w * 4..(sy + 1) * w * 4];
                        for (sx, px) in row.chunks_exact(4).enumerate() {
                            let o = sx / k as usize * 4;
                            for c in 0..4 {
                                acc[o + c] += px[c] as u32;
                            }
                        }
                    }
                    let dst = &mut out.data_mut()[oy * ow as usize * 4..(oy + 1) * ow as usize * 4];
                    for (d, a) in dst.iter_mut().zip(&acc) {
                        *d = ((a + n / 2) / n) as u8;
                    }
                }
            }
            DownsampleFilter::Tent => {
                let wx = tent_weights(self.width(), k);
                let wy = tent_weights(self.height(), k);
                // Horizontal pass into f32, then vertical.
                let (w, h) = (self.width() as usize, self.height() as usize);
                let mut tmp = vec![0f32; ow as usize * h * 4];
                for y in 0..h {
                    for (ox, taps) in wx.iter().enumerate() {
                        let mut a = [0f32; 4];
                        for &(sx, wt) in taps {
                            let i = (y * w + sx) * 4;
                            for (ac, &d) in a.iter_mut().zip(&self.data()[i..i + 4]) {
                                *ac += wt * d as f32;
                            }
                        }
                        tmp[(y * ow as usize + ox) * 4..][..4].copy_from_slice(&a);
                    }
                }
                for (oy, taps) in wy.iter().enumerate() {
                    for ox in 0..ow as usize {
                        let mut a = [0f32; 4];
                        for &(sy, wt) in taps {
                            let i = (sy * ow as usize + ox) * 4;
                            for (ac, &t) in a.iter_mut().zip(&tmp[i..i + 4]) {
                                *ac += wt * t;
                            }
                        }
                        let o = (oy * ow as usize + ox) * 4;
                        let al = (a[3] + 0.5).clamp(0.0, 255.0) as u8;
                        out.data_mut()[o + 3] = al;
                        for (d, &ac) in out.data_mut()[o..o + 3].iter_mut().zip(&a[..3]) {
                            // Keep the premultiplied invariant channel <= alpha.
                            *d = ((ac + 0.5).clamp(0.0, 255.0) as u8).min(al);
                        }
                    }
                }
            }
        }
        Ok(out)
    }
}

/// "Render at k× and downsample": makes a `width·k × height·k` canvas filled with
/// `background`, lets `draw` paint it (in coordinates scaled by k), and reduces it with
/// `filter`.
pub fn render_downsampled(
    width: u32,
    height: u32,
    k: u32,
    filter: DownsampleFilter,
    background: Rgba8,
    draw: impl FnOnce(&mut Canvas),
) -> Result<Canvas, RasterError> {
    let kw = width.checked_mul(k);
    let kh = height.checked_mul(k);
    let (Some(kw), Some(kh)) = (kw, kh) else {
        return Err(RasterError::CanvasTooLarge { width, height });
    };
    let mut big = Canvas::filled(kw, kh, background)?;
    draw(&mut big);
    big.downsample(k, filter)
}

/// Per output pixel, the (source index, weight) taps of a tent of radius k around the
/// output pixel's centre `k·o + (k−1)/2`, normalised to sum 1.
fn tent_weights(src_len: u32, k: u32) -> Vec<Vec<(usize, f32)>> {
    let kf = k as f64;
    (0..src_len / k)
        .map(|o| {
            let c = kf * o as f64 + (kf - 1.0) / 2.0;
            let lo = (c - kf).ceil().max(0.0) as i64;
            let hi = ((c + kf).floor() as i64).min(src_len as i64 - 1);
            let mut taps: Vec<(usize, f32)> = (lo..=hi)
                .filter_map(|i| {
                    let w = kf - (i as f64 - c).abs();
                    (w > 0.0).then_some((i as usize, w as f32))
                })
                .collect();
            let s: f32 = taps.iter().map(|t| t.1).sum();
            for t in &mut taps {
                t.1 /= s;
            }
            taps
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Point;

    /// A uniform canvas reduces to the same colour under both filters, for every factor
    /// that divides it, and a factor that does not divide it is refused.
    #[test]
    fn uniform_blocks_give_back_their_colour() {
        for color in [
            Rgba8::rgb(10, 200, 77),
            Rgba8::new(255, 128, 3, 90),
            Rgba8::TRANSPARENT,
        ] {
            let big = Canvas::filled(12, 6, color).unwrap();
            let want = big.pixel_premultiplied(Point::new(0, 0)).unwrap();
            for k in [1, 2, 3, 6] {
                for filter in [DownsampleFilter::Box, DownsampleFilter::Tent] {
                    let small = big.downsample(k, filter).unwrap();
                    assert_eq!((small.width(), small.height()), (12 / k, 6 / k));
                    for px in small.data().chunks_exact(4) {
                        assert_eq!(px, want, "{color:?} k {k} {filter:?}");
                    }
                }
            }
            assert!(big.downsample(4, DownsampleFilter::Box).is_err());
            assert!(big.downsample(0, DownsampleFilter::Tent).is_err());
        }
    }
}
