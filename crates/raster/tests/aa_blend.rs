//! Canvas coverage blending (sRGB and linear light), polygon painting and "render at k×
//! and downsample", against closed forms.

use scanray_raster::{
    decode_srgb8, encode_srgb8, linear_to_srgb, polygon_supersample, render_downsampled,
    srgb_to_linear, Antialias, BlendSpace, Canvas, DownsampleFilter, FillRule, Point, Rect, Rgba8,
};

#[test]
fn srgb_tables_match_the_iec_curve() {
    for c in 0..=255u8 {
        let want = srgb_to_linear(c as f64 / 255.0);
        assert!((decode_srgb8(c) as f64 - want).abs() < 1e-6);
        assert_eq!(encode_srgb8(decode_srgb8(c)), c, "round trip of {c}");
    }
    for i in 0..=10_000 {
        let l = i as f64 / 10_000.0;
        let want = linear_to_srgb(l) * 255.0;
        let got = encode_srgb8(l as f32) as f64;
        assert!((got - want).abs() <= 0.5 + 1e-3, "{l}: {got} vs {want}");
    }
}

#[test]
fn half_coverage_in_both_spaces() {
    let mut c = Canvas::filled(2, 1, Rgba8::BLACK).unwrap();
    c.blend_coverage(Point::new(0, 0), Rgba8::WHITE, 0.5, BlendSpace::Srgb);
    c.blend_coverage(Point::new(1, 0), Rgba8::WHITE, 0.5, BlendSpace::Linear);
    assert_eq!(c.pixel(Point::new(0, 0)), Some(Rgba8::rgb(128, 128, 128)));
    let want = (linear_to_srgb(0.5) * 255.0).round() as u8;
    assert_eq!(
        c.pixel(Point::new(1, 0)),
        Some(Rgba8::rgb(want, want, want))
    );
    assert_eq!(want, 188);
}

#[test]
fn linear_blend_matches_closed_form_over_a_sweep() {
    for (src, dst, cov) in [
        (Rgba8::rgb(200, 30, 90), Rgba8::rgb(10, 250, 128), 0.3f32),
        (Rgba8::new(255, 0, 0, 128), Rgba8::rgb(0, 0, 255), 0.8),
        (Rgba8::rgb(17, 17, 17), Rgba8::rgb(240, 240, 240), 0.05),
    ] {
        let mut c = Canvas::filled(1, 1, dst).unwrap();
        c.blend_coverage(Point::new(0, 0), src, cov, BlendSpace::Linear);
        let got = c.pixel(Point::new(0, 0)).unwrap();
        let a = src.a as f64 / 255.0 * cov as f64;
        let ch = |s: u8, d: u8| {
            let l =
                srgb_to_linear(s as f64 / 255.0) * a + srgb_to_linear(d as f64 / 255.0) * (1.0 - a);
            linear_to_srgb(l) * 255.0
        };
        for (g, w) in [
            (got.r, ch(src.r, dst.r)),
            (got.g, ch(src.g, dst.g)),
            (got.b, ch(src.b, dst.b)),
        ] {
            assert!((g as f64 - w).abs() <= 1.0, "{g} vs {w}");
        }
        assert_eq!(got.a, 255);
    }
}

#[test]
fn fill_coverage_checks_its_mask_and_full_coverage_is_exact() {
    let mut c = Canvas::filled(4, 4, Rgba8::WHITE).unwrap();
    assert!(c
        .fill_coverage(
            Rect::new(0, 0, 2, 2),
            &[1.0; 3],
            Rgba8::BLACK,
            BlendSpace::Srgb
        )
        .is_err());
    let sq = vec![vec![[0.5, 0.5], [2.5, 0.5], [2.5, 2.5], [0.5, 2.5]]];
    for aa in [Antialias::None, Antialias::Supersample(4), Antialias::Exact] {
        for space in [BlendSpace::Srgb, BlendSpace::Linear] {
            let mut c = Canvas::filled(4, 4, Rgba8::WHITE).unwrap();
            c.fill_polygon(&sq, FillRule::NonZero, Rgba8::rgb(9, 99, 199), aa, space)
                .unwrap();
            for y in 0..4 {
                for x in 0..4 {
                    let inside = (1..3).contains(&x) && (1..3).contains(&y);
                    let want = if inside {
                        Rgba8::rgb(9, 99, 199)
                    } else {
                        Rgba8::WHITE
                    };
                    assert_eq!(c.pixel(Point::new(x, y)), Some(want), "{aa:?} {space:?}");
                }
            }
        }
    }
}

#[test]
fn box_downsample_equals_supersampled_coverage() {
    let poly = vec![vec![[1.2, 0.7], [13.9, 3.3], [6.1, 12.8], [4.4, 5.0]]];
    let k = 4u32;
    let big = render_downsampled(16, 16, k, DownsampleFilter::Box, Rgba8::WHITE, |c| {
        let kf = k as f64;
        let scaled: Vec<Vec<[f64; 2]>> = poly
            .iter()
            .map(|v| {
                v.iter()
                    .map(|p| [p[0] * kf + (kf - 1.0) / 2.0, p[1] * kf + (kf - 1.0) / 2.0])
                    .collect()
            })
            .collect();
        c.fill_polygon(
            &scaled,
            FillRule::NonZero,
            Rgba8::BLACK,
            Antialias::None,
            BlendSpace::Srgb,
        )
        .unwrap();
    })
    .unwrap();
    let cov = polygon_supersample(&poly, FillRule::NonZero, Rect::new(0, 0, 16, 16), 4).unwrap();
    for y in 0..16 {
        for x in 0..16 {
            let want = 255.0 * (1.0 - cov[(y * 16 + x) as usize] as f64);
            let got = big.pixel(Point::new(x, y)).unwrap().r as f64;
            assert!((got - want).abs() <= 1.0, "({x},{y}) {got} vs {want}");
        }
    }
}

#[test]
fn tent_downsample_keeps_constants_and_symmetry() {
    let c = Canvas::filled(12, 8, Rgba8::new(40, 80, 120, 200)).unwrap();
    let d = c.downsample(4, DownsampleFilter::Tent).unwrap();
    assert_eq!((d.width(), d.height()), (3, 2));
    let want = c.pixel_premultiplied(Point::new(0, 0)).unwrap();
    assert!(d.data().chunks(4).all(|p| p == want));
    // A single bright column in the middle block spreads symmetrically to its neighbours.
    let mut c = Canvas::filled(12, 4, Rgba8::BLACK).unwrap();
    for y in 0..4 {
        c.fill_span(y, 4, 8, Rgba8::WHITE);
    }
    let d = c.downsample(4, DownsampleFilter::Tent).unwrap();
    let l = d.pixel(Point::new(0, 0)).unwrap().r;
    let r = d.pixel(Point::new(2, 0)).unwrap().r;
    let m = d.pixel(Point::new(1, 0)).unwrap().r;
    assert_eq!(l, r);
    assert!(m > l && l > 0);
    assert!(c.downsample(5, DownsampleFilter::Box).is_err());
}
