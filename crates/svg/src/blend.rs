//! `mix-blend-mode`: compositing a group's layer onto its backdrop with one of the 16 blend
//! modes of Compositing and Blending Level 1, on the sRGB values as browsers and resvg do.
//!
//! With the backdrop `(Cb, αb)` and the source `(Cs, αs)` (straight colours in \[0, 1\];
//! the source's alpha includes the group opacity), the result is
//! `co = (1 − αb)·αs·Cs + (1 − αs)·αb·Cb + αs·αb·B(Cb, Cs)` (premultiplied) and
//! `αo = αs + αb·(1 − αs)`, where `B` is the mode's blend function: per channel for the
//! separable modes, and through `Lum`, `Sat`, `SetLum`, `SetSat` and `ClipColor` for
//! `hue`, `saturation`, `color` and `luminosity` as the specification writes them, except
//! that `ClipColor` clamps negative channels as tiny-skia does (see [`clip_color`]).
//! Only the `region` the layer drew on is read or written.

use scanray_raster::{Canvas, Rect};

type Rgb = [f32; 3];

fn separable(mode: usvg::BlendMode, b: f32, s: f32) -> f32 {
    use usvg::BlendMode as M;
    match mode {
        M::Multiply => b * s,
        M::Screen => b + s - b * s,
        M::Overlay => separable(M::HardLight, s, b),
        M::Darken => b.min(s),
        M::Lighten => b.max(s),
        M::ColorDodge => {
            if b == 0.0 {
                0.0
            } else if s >= 1.0 {
                1.0
            } else {
                (b / (1.0 - s)).min(1.0)
            }
        }
        M::ColorBurn => {
            if b >= 1.0 {
                1.0
            } else if s <= 0.0 {
                0.0
            } else {
                1.0 - ((1.0 - b) / s).min(1.0)
            }
        }
        M::HardLight => {
            if s <= 0.5 {
                b * 2.0 * s
            } else {
                let s2 = 2.0 * s - 1.0;
                b + s2 - b * s2
            }
        }
        M::SoftLight => {
            if s <= 0.5 {
                b - (1.0 - 2.0 * s) * b * (1.0 - b)
            } else {
                let d = if b <= 0.25 {
                    ((16.0 * b - 12.0) * b + 4.0) * b
                } else {
                    b.sqrt()
                };
                b + (2.0 * s - 1.0) * (d - b)
            }
        }
        M::Difference => (b - s).abs(),
        M::Exclusion => b + s - 2.0 * b * s,
        _ => s,
    }
}

fn lum(c: Rgb) -> f32 {
    0.3 * c[0] + 0.59 * c[1] + 0.11 * c[2]
}

/// ClipColor as tiny-skia (and so resvg) computes it, which differs from the specification
/// where a channel is negative: the specification pulls every channel towards the
/// luminosity until the smallest is 0; tiny-skia applies that only when all three are
/// negative and otherwise clamps the negative channels to 0 after the upper clip (which
/// both do alike, with the minimum, maximum and luminosity of the unclipped colour).
/// The suite's references follow tiny-skia, so this does too.
fn clip_color(c: Rgb) -> Rgb {
    let l = lum(c);
    let n = c[0].min(c[1]).min(c[2]);
    let x = c[0].max(c[1]).max(c[2]);
    c.map(|mut v| {
        if x < 0.0 {
            v = l + (v - l) * l / (l - n);
        }
        if x > 1.0 {
            v = l + (v - l) * (1.0 - l) / (x - l);
        }
        v.max(0.0)
    })
}

fn set_lum(c: Rgb, l: f32) -> Rgb {
    let d = l - lum(c);
    clip_color(c.map(|v| v + d))
}

fn sat(c: Rgb) -> f32 {
    c[0].max(c[1]).max(c[2]) - c[0].min(c[1]).min(c[2])
}

fn set_sat(c: Rgb, s: f32) -> Rgb {
    let mx = c[0].max(c[1]).max(c[2]);
    let mn = c[0].min(c[1]).min(c[2]);
    if mx > mn {
        c.map(|v| (v - mn) * s / (mx - mn))
    } else {
        [0.0; 3]
    }
}

fn blend(mode: usvg::BlendMode, b: Rgb, s: Rgb) -> Rgb {
    use usvg::BlendMode as M;
    match mode {
        M::Hue => set_lum(set_sat(s, sat(b)), lum(b)),
        M::Saturation => set_lum(set_sat(b, sat(s)), lum(b)),
        M::Color => set_lum(s, lum(b)),
        M::Luminosity => set_lum(b, lum(s)),
        _ => [0, 1, 2].map(|k| separable(mode, b[k], s[k])),
    }
}

/// Composites `layer` (premultiplied, transparent outside `region`) with opacity `alpha`
/// onto `canvas` with `mode`.
pub(crate) fn composite(
    canvas: &mut Canvas,
    layer: &Canvas,
    region: Rect,
    alpha: u8,
    mode: usvg::BlendMode,
) {
    let r = region
        .intersect(&layer.bounds())
        .intersect(&canvas.bounds());
    if r.is_empty() {
        return;
    }
    let stride = canvas.width() as usize * 4;
    let (src, dst) = (layer.data(), canvas.data_mut());
    let op = alpha as f32 / 255.0;
    for y in r.y0..r.y1 {
        for x in r.x0..r.x1 {
            let i = y as usize * stride + x as usize * 4;
            let s = [src[i], src[i + 1], src[i + 2], src[i + 3]];
            let mut d = [dst[i], dst[i + 1], dst[i + 2], dst[i + 3]];
            blend_pixel(mode, &mut d, s, op);
            dst[i..i + 4].copy_from_slice(&d);
        }
    }
}

/// Blends one premultiplied source pixel, scaled by `op`, onto `dst` with `mode`.
pub(crate) fn blend_pixel(mode: usvg::BlendMode, dst: &mut [u8; 4], src: [u8; 4], op: f32) {
    let sa = src[3] as f32 / 255.0 * op;
    if sa <= 0.0 {
        return;
    }
    let ba = dst[3] as f32 / 255.0;
    let sp = [0, 1, 2].map(|k| src[k] as f32 / 255.0 * op); // premultiplied
    let bp = [0, 1, 2].map(|k| dst[k] as f32 / 255.0);
    let s = sp.map(|v| (v / sa).min(1.0));
    let b = if ba > 0.0 {
        bp.map(|v| (v / ba).min(1.0))
    } else {
        [0.0; 3]
    };
    let f = blend(mode, b, s);
    let oa = sa + ba * (1.0 - sa);
    for k in 0..3 {
        let co = (1.0 - ba) * sp[k] + (1.0 - sa) * bp[k] + sa * ba * f[k];
        dst[k] = (co.clamp(0.0, oa) * 255.0 + 0.5) as u8;
    }
    dst[3] = (oa * 255.0 + 0.5) as u8;
}

#[cfg(test)]
mod tests {
    use super::*;
    use usvg::BlendMode as M;

    /// Spot values of the specification's functions.
    #[test]
    fn blend_functions_match_the_specification() {
        let (b, s) = (0.25f32, 0.75f32);
        let cases = [
            (M::Multiply, 0.1875),
            (M::Screen, 0.8125),
            (M::Overlay, 0.375),
            (M::Darken, 0.25),
            (M::Lighten, 0.75),
            (M::ColorDodge, 1.0),
            (M::ColorBurn, 0.0),
            (M::HardLight, 0.625),
            (M::SoftLight, 0.25 + 0.5 * (0.5 - 0.25)),
            (M::Difference, 0.5),
            (M::Exclusion, 0.625),
        ];
        for (m, want) in cases {
            let got = separable(m, b, s);
            assert!((got - want).abs() < 1e-6, "{m:?}: {got} vs {want}");
        }
        // Luminosity of a grey source on a colour keeps the hue with the source's lum.
        let out = blend(M::Luminosity, [1.0, 0.0, 0.0], [0.5, 0.5, 0.5]);
        assert!((lum(out) - 0.5).abs() < 1e-6, "{out:?}");
        // Any mode over a transparent backdrop is the source itself.
        let mut canvas = Canvas::new(1, 1).unwrap();
        let mut layer = Canvas::new(1, 1).unwrap();
        layer.plot((0, 0).into(), scanray_raster::Rgba8::new(200, 100, 50, 255));
        let all = canvas.bounds();
        composite(&mut canvas, &layer, all, 255, M::Difference);
        assert_eq!(canvas.data(), &[200, 100, 50, 255]);
    }

    /// `saturation` of a saturated source over mid green: SetLum takes the fully saturated
    /// green (0, 1, 0) down to the backdrop's luminosity, leaving red and blue negative;
    /// tiny-skia clamps them to 0 (green 1 − 0.59·(1 − 0.5) = 0.705), where the
    /// specification's ClipColor would pull green back to the backdrop's 0.5.
    #[test]
    fn clip_color_clamps_negative_channels_as_tiny_skia() {
        let out = blend(M::Saturation, [0.0, 0.5, 0.0], [1.0, 1.0, 0.0]);
        let want = [0.0, 1.0 - 0.59 * 0.5, 0.0];
        for k in 0..3 {
            assert!((out[k] - want[k]).abs() < 1e-6, "{out:?}");
        }
    }
}
