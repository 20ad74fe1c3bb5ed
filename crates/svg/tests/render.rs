//! The SVG renderer on small hand-made documents: the coordinate mapping, group opacity
//! layers, paint order, fill rules, the output width, warnings for skipped features, and error
//! positions.

use scanray_raster::{Antialias, BlendSpace, Canvas, Point, Rgba8};
use scanray_svg::{render_svg, SvgError, SvgOptions};

fn render(svg: &str) -> Canvas {
    let (c, w) = render_svg(svg.as_bytes(), &SvgOptions::default()).unwrap();
    assert!(w.is_empty(), "{w:?}");
    c
}

/// The options of every antialiasing mode in both blend spaces.
fn every_mode() -> Vec<SvgOptions> {
    let aas = [Antialias::Exact, Antialias::Supersample(4), Antialias::None];
    aas.into_iter()
        .flat_map(|aa| {
            [BlendSpace::Srgb, BlendSpace::Linear].map(|blend| SvgOptions {
                aa,
                blend,
                ..SvgOptions::default()
            })
        })
        .collect()
}

fn px(c: &Canvas, x: i32, y: i32) -> Rgba8 {
    c.pixel(Point::new(x, y)).unwrap()
}

/// SVG pixel (0,0) covers [0,1]²: a unit rect at (2,1) fills exactly pixel (2,1), in every
/// antialiasing mode; a rect at (0.5, 0) half-covers two pixels.
#[test]
fn svg_pixels_map_onto_scanray_pixels() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="3">
        <rect x="2" y="1" width="1" height="1" fill="#ff0000"/>
        <rect x="0.5" y="2" width="1" height="1" fill="#0000ff"/></svg>"##;
    for aa in [Antialias::Exact, Antialias::Supersample(4), Antialias::None] {
        let opts = SvgOptions {
            aa,
            ..SvgOptions::default()
        };
        let (c, _) = render_svg(svg.as_bytes(), &opts).unwrap();
        assert_eq!(px(&c, 2, 1), Rgba8::rgb(255, 0, 0), "{aa:?}");
        for (x, y) in [(1, 1), (3, 1), (2, 0)] {
            assert_eq!(px(&c, x, y).a, 0, "{aa:?} ({x},{y})");
        }
        if aa != Antialias::None {
            assert_eq!(px(&c, 0, 2).a, 128, "{aa:?}");
            assert_eq!(px(&c, 1, 2).a, 128, "{aa:?}");
        }
    }
}

/// Group opacity composites the group as one layer: where its two opaque children overlap,
/// the result is the same as where only one of them is (no double blending).
#[test]
fn group_opacity_uses_a_layer() {
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="30" height="10">
        <g opacity="0.5">
          <rect x="0" y="0" width="20" height="10" fill="#000000"/>
          <rect x="10" y="0" width="20" height="10" fill="#000000"/>
        </g></svg>"##,
    );
    assert_eq!(px(&c, 5, 5), px(&c, 15, 5));
    assert_eq!(px(&c, 15, 5).a, 128);
    // Per-element fill-opacity, by contrast, blends twice where they overlap.
    let d = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="30" height="10">
          <rect x="0" y="0" width="20" height="10" fill="#000000" fill-opacity="0.5"/>
          <rect x="10" y="0" width="20" height="10" fill="#000000" fill-opacity="0.5"/>
        </svg>"##,
    );
    assert_eq!(px(&d, 5, 5).a, 128);
    assert_eq!(px(&d, 15, 5).a, 192);
}

/// A translucent group is composited only over the region its children drew on; the result
/// equals rendering the children alone on a transparent canvas (the layer) and compositing
/// that whole canvas pixel by pixel over the background, in both blend spaces and every AA
/// mode. The children are far apart, nested, transformed and stroked with miters, so a
/// region that missed any of them would show.
#[test]
fn group_layer_composite_equals_whole_canvas_composite() {
    let children = r##"<g transform="translate(3 4) rotate(20)">
          <rect x="2" y="1" width="9" height="5" fill="#ff0000"/>
          <path d="M40 3 L58 9 L41 14" fill="none" stroke="#00a0ff" stroke-width="3"
                stroke-miterlimit="10"/>
        </g>
        <g opacity="0.7"><circle cx="50" cy="34" r="5" fill="#102030"/></g>
        <rect x="1" y="33" width="3" height="3" fill="#00ff00" fill-opacity="0.5"/>"##;
    let doc = |body: &str| {
        format!(r##"<svg xmlns="http://www.w3.org/2000/svg" width="64" height="40">{body}</svg>"##)
    };
    let background = r##"<rect x="0" y="0" width="64" height="40" fill="#c0b0a0"/>"##;
    for opts in every_mode() {
        let (aa, blend) = (opts.aa, opts.blend);
        let go = |body: &str| render_svg(doc(body).as_bytes(), &opts).unwrap().0;
        let got = go(&format!(r#"{background}<g opacity="0.4">{children}</g>"#));
        let layer = go(children);
        let mut want = go(background);
        for y in 0..40 {
            for x in 0..64 {
                let p = Point::new(x, y);
                let c = layer.pixel(p).unwrap();
                if c.a == 0 {
                    continue;
                }
                match blend {
                    BlendSpace::Srgb => want.blend_pixel(p, c, 102),
                    BlendSpace::Linear => want.blend_coverage(p, c, 102.0 / 255.0, blend),
                }
            }
        }
        assert_eq!(got.data(), want.data(), "{aa:?} {blend:?}");
        // The group is really translucent, and the background shows where it drew.
        assert_ne!(got.data(), go(background).data(), "{aa:?} {blend:?}");
    }
}

#[test]
fn fill_rules_and_stroke_over_fill() {
    // Two nested squares in one path, same direction: NonZero fills the hole, EvenOdd not.
    let doc = |rule: &str| {
        format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
            <path fill-rule="{rule}" fill="#00ff00" d="M0 0H10V10H0Z M3 3H7V7H3Z"/></svg>"##
        )
    };
    assert_eq!(px(&render(&doc("nonzero")), 5, 5).g, 255);
    assert_eq!(px(&render(&doc("evenodd")), 5, 5).a, 0);
    // The stroke is painted over the fill (default paint-order).
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
        <rect x="2" y="2" width="6" height="6" fill="#00ff00" stroke="#0000ff" stroke-width="2"/>
        </svg>"##,
    );
    assert_eq!(px(&c, 2, 5), Rgba8::rgb(0, 0, 255));
    assert_eq!(px(&c, 5, 5), Rgba8::rgb(0, 255, 0));
    assert_eq!(px(&c, 0, 5).a, 0);
}

/// A stroke under a non-uniform scale is the transformed pen: scale(4,1) of a vertical
/// line of width 1 covers 4 pixels horizontally.
#[test]
fn stroke_follows_the_transform() {
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="10">
        <line transform="scale(4 1)" x1="2.5" y1="0" x2="2.5" y2="10"
              stroke="#000000" stroke-width="1"/></svg>"##,
    );
    for x in 0..20 {
        let a = px(&c, x, 5).a;
        assert_eq!(a, if (8..12).contains(&x) { 255 } else { 0 }, "x={x}");
    }
}

#[test]
fn width_override_keeps_the_aspect_ratio() {
    let svg = br##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 200 100">
        <rect x="0" y="0" width="100" height="100" fill="#ff0000"/></svg>"##;
    let opts = SvgOptions {
        width: Some(50),
        ..SvgOptions::default()
    };
    let (c, _) = render_svg(svg, &opts).unwrap();
    assert_eq!((c.width(), c.height()), (50, 25));
    assert_eq!(px(&c, 24, 24).r, 255);
    assert_eq!(px(&c, 25, 0).a, 0);
    let zero = SvgOptions {
        width: Some(0),
        ..SvgOptions::default()
    };
    assert!(matches!(render_svg(svg, &zero), Err(SvgError::Options(_))));
}

/// A filter chain in device pixels: a flood cropped to a subregion, moved by an offset that
/// the 2× scale doubles, merged under the source graphic.
#[test]
fn filters_run_in_device_pixels() {
    let svg =
        br##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20" viewBox="0 0 10 10">
      <filter id="f" filterUnits="userSpaceOnUse" x="0" y="0" width="10" height="10">
        <feFlood flood-color="#0000ff" x="1" y="1" width="2" height="2"/>
        <feOffset dx="3" dy="0"/>
        <feMerge><feMergeNode/><feMergeNode in="SourceGraphic"/></feMerge>
      </filter>
      <rect x="6" y="6" width="2" height="2" fill="#ff0000" filter="url(#f)"/>
    </svg>"##;
    let (c, w) = render_svg(svg, &SvgOptions::default()).unwrap();
    assert!(w.is_empty(), "{w:?}");
    // The flood covers user (1..3, 1..3) = device (2..6); moved by 3 user units = 6 px.
    assert_eq!(px(&c, 8, 2), Rgba8::new(0, 0, 255, 255));
    assert_eq!(px(&c, 11, 5), Rgba8::new(0, 0, 255, 255));
    assert_eq!(px(&c, 7, 3).a, 0);
    assert_eq!(px(&c, 12, 3).a, 0);
    assert_eq!(px(&c, 13, 13), Rgba8::new(255, 0, 0, 255));
}

/// A blur spreads a shape past its edge; a huge deviation leaves nothing, without panicking.
#[test]
fn blur_spreads_and_huge_deviations_fade() {
    let blur = |sd: &str| {
        let svg = format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">
              <filter id="f"><feGaussianBlur stdDeviation="{sd}"/></filter>
              <rect x="10" y="10" width="20" height="20" fill="#000" filter="url(#f)"/></svg>"##
        );
        render_svg(svg.as_bytes(), &SvgOptions::default())
            .unwrap()
            .0
    };
    let c = blur("2");
    assert!(px(&c, 9, 20).a > 0 && px(&c, 9, 20).a < 255);
    assert!(px(&c, 20, 20).a == 255);
    let c = blur("1e30");
    assert!(c.data().iter().all(|&v| v == 0));
}

/// Every primitive with hostile values (huge and tiny numbers, a near-degenerate skew, an
/// enormous region), one filter at a time and all chained: each render finishes with
/// well-formed premultiplied pixels, and the ones whose result is not empty draw something.
#[test]
fn hostile_filters_do_not_panic() {
    let primitives = [
        (r#"<feGaussianBlur stdDeviation="1e30 0.5"/>"#, false),
        (r#"<feGaussianBlur stdDeviation="0.01 3"/>"#, true),
        (r#"<feOffset dx="1e9" dy="-3"/>"#, false),
        (
            r#"<feFlood flood-color="red" x="2" y="2" width="1" height="1e9"/>"#,
            true,
        ),
        (
            r#"<feMerge><feMergeNode/><feMergeNode in="SourceAlpha"/></feMerge>"#,
            true,
        ),
        (
            r#"<feComposite operator="arithmetic" k1="1e30" k2="-1e30" k3="3" k4="-0.5" in2="SourceGraphic"/>"#,
            false,
        ),
        (r#"<feBlend mode="color-burn" in2="SourceAlpha"/>"#, true),
        (r#"<feColorMatrix type="hueRotate" values="1e38"/>"#, false),
        (
            r#"<feComponentTransfer><feFuncR type="gamma" exponent="-1e30"/><feFuncA type="table" tableValues="1 0 1e9"/></feComponentTransfer>"#,
            false,
        ),
        (
            r#"<feConvolveMatrix order="3" kernelMatrix="1 -1 1 -1 1e30 -1 1 -1 1" divisor="1e-30" edgeMode="wrap"/>"#,
            false,
        ),
        (
            r#"<feMorphology radius="1e30 0.1" operator="dilate"/>"#,
            true,
        ),
        (r#"<feMorphology radius="3" operator="erode"/>"#, true),
        (r#"<feOffset dx="3"/><feTile/>"#, true),
        // Drawn over the unfiltered original, whose pixels are not counted.
        (r##"<feImage xlink:href="#other"/>"##, false),
        (
            r#"<feTurbulence baseFrequency="1e30 0.01" numOctaves="1000000" seed="-1e30" stitchTiles="stitch"/>"#,
            false,
        ),
        (
            r#"<feTurbulence baseFrequency="0.05" numOctaves="3" type="fractalNoise"/>"#,
            true,
        ),
        (
            r#"<feDisplacementMap in2="SourceAlpha" scale="1e30" xChannelSelector="R"/>"#,
            false,
        ),
        (r#"<feDropShadow dx="-1e9" stdDeviation="1e-30"/>"#, true),
        (
            r#"<feDiffuseLighting surfaceScale="1e30"><fePointLight x="1e30" y="0" z="-1e30"/></feDiffuseLighting>"#,
            false,
        ),
        (
            r#"<feSpecularLighting specularExponent="128"><feSpotLight x="5" y="5" z="1e30" limitingConeAngle="-1e30" specularExponent="1e30"/></feSpecularLighting>"#,
            false,
        ),
        (
            r#"<feDiffuseLighting><feDistantLight azimuth="1e38" elevation="45"/></feDiffuseLighting>"#,
            true,
        ),
    ];
    // A kernel over the size limit is refused with a warning, not convolved for minutes.
    let big = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">
          <filter id="f"><feConvolveMatrix order="100" kernelMatrix="{}"/></filter>
          <rect x="10" y="10" width="20" height="20" fill="blue" filter="url(#f)"/></svg>"#,
        "1 ".repeat(100 * 100)
    );
    let (_, w) = render_svg(big.as_bytes(), &SvgOptions::default()).unwrap();
    assert!(
        w.iter().any(|w| w.message.contains("100×100 kernel")),
        "{w:?}"
    );
    // A region wider than the filter budget even after clipping is skipped with a warning.
    let wide = br##"<svg xmlns="http://www.w3.org/2000/svg" width="2000" height="2000">
          <filter id="f" filterUnits="userSpaceOnUse" x="-1e8" y="-1e8" width="1e9" height="1e9">
          <feFlood flood-color="red"/></filter>
          <rect id="r" x="10" y="10" width="20" height="20" filter="url(#f)"/></svg>"##;
    let (c, w) = render_svg(wide, &SvgOptions::default()).unwrap();
    assert!(
        w.iter()
            .any(|w| w.message.contains("over the filter budget")),
        "{w:?}"
    );
    assert!(c.data().iter().all(|&v| v == 0));
    let all: String = primitives.iter().map(|p| p.0).collect();
    let cases = primitives
        .iter()
        .map(|&(p, draws)| (p.to_string(), draws))
        .chain([(all, false)]);
    for (body, draws) in cases {
        for (region, transform) in [
            (r#"x="-50%" y="-50%" width="200%" height="200%""#, ""),
            (r#"x="-1e8" y="-1e8" width="1e9" height="1e9""#, ""),
            (r#""#, r#"transform="rotate(30) skewX(89.9)""#),
        ] {
            let svg = format!(
                r##"<svg xmlns="http://www.w3.org/2000/svg" xmlns:xlink="http://www.w3.org/1999/xlink" width="40" height="40">
                  <filter id="f" {region}>{body}</filter>
                  <rect id="other" x="2" y="2" width="4" height="4" fill="green"/>
                  <rect x="10" y="10" width="20" height="20" fill="blue" filter="url(#f)" {transform}/>
                </svg>"##
            );
            for width in [40, 120] {
                let opts = SvgOptions {
                    width: Some(width),
                    ..SvgOptions::default()
                };
                let (c, _) = render_svg(svg.as_bytes(), &opts).unwrap();
                let mut drawn = 0;
                let s = width as usize / 40;
                for (i, p) in c.data().chunks_exact(4).enumerate() {
                    assert!(
                        p[0] <= p[3] && p[1] <= p[3] && p[2] <= p[3],
                        "{body}: {p:?}"
                    );
                    // The green rect at (2..6)² is drawn unfiltered; count the rest.
                    let (x, y) = (i % width as usize, i / width as usize);
                    let green = (2 * s..6 * s).contains(&x) && (2 * s..6 * s).contains(&y);
                    drawn += (p[3] > 0 && !green) as usize;
                }
                if draws && transform.is_empty() && region.contains("200%") {
                    assert!(drawn > 0, "{body} at {width} px drew nothing");
                }
            }
        }
    }
    // The same hostile chain, as one document, is a seed of the svg_render fuzz target; its
    // filter region of 1e38 bounding boxes would overflow usvg's region maths (a panic), so
    // it is refused before usvg sees it.
    let seed = include_bytes!("data/filters_every_primitive.svg");
    let err = render_svg(seed, &SvgOptions::default()).unwrap_err();
    assert!(
        matches!(err, SvgError::Syntax { line: 2, ref message, .. } if message.contains("region limit")),
        "{err}"
    );
    // An unparsable attribute before the oversized one does not hide it (found by fuzzing).
    let garbled = String::from_utf8_lossy(seed).replace(r#"x="-1e30""#, r#"x="-310e""#);
    assert!(garbled.contains(r#"x="-310e""#));
    let err = render_svg(garbled.as_bytes(), &SvgOptions::default()).unwrap_err();
    assert!(
        matches!(err, SvgError::Syntax { line: 2, ref message, .. } if message.contains("`width` holds 1e38")),
        "{err}"
    );
    let tamed = String::from_utf8_lossy(seed).replace(r#"x="-1e30""#, r#"x="-1e8""#);
    let tamed = tamed.replace(r#"width="1e38""#, r#"width="1e9""#);
    let (c, _) = render_svg(tamed.as_bytes(), &SvgOptions::default()).unwrap();
    assert!(c
        .data()
        .chunks_exact(4)
        .all(|p| p[0] <= p[3] && p[1] <= p[3] && p[2] <= p[3]));
}

#[test]
fn skipped_features_are_warnings() {
    let svg = br##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="10">
      <text x="1" y="8">hi</text>
      <rect width="10" height="10" fill="none" stroke="#000" stroke-linejoin="miter-clip"/>
    </svg>"##;
    let (_, w) = render_svg(svg, &SvgOptions::default()).unwrap();
    let msgs: Vec<String> = w.iter().map(|w| w.with_file("f.svg")).collect();
    assert!(
        msgs.iter().any(|m| m.starts_with("f.svg:2:7: <text>")),
        "{msgs:?}"
    );
    assert!(msgs.iter().any(|m| m.contains("miter-clip")), "{msgs:?}");
}

#[test]
fn errors_carry_positions() {
    let bad = b"<svg xmlns=\"http://www.w3.org/2000/svg\">\n  <rect x=\"1\"\n  </svg>";
    match render_svg(bad, &SvgOptions::default()) {
        Err(e @ SvgError::Syntax { line: 3, .. }) => {
            assert!(e.with_file("a.svg").starts_with("a.svg:3:"), "{e}");
        }
        other => panic!("{other:?}"),
    }
    let not_utf8 = b"<svg>\n  \xff</svg>";
    assert!(matches!(
        render_svg(not_utf8, &SvgOptions::default()),
        Err(SvgError::Syntax {
            line: 2,
            column: 3,
            ..
        })
    ));
    let not_svg = b"<html/>";
    assert!(matches!(
        render_svg(not_svg, &SvgOptions::default()),
        Err(SvgError::Syntax {
            line: 1,
            column: 1,
            ..
        })
    ));
    assert!(render_svg(b"", &SvgOptions::default()).is_err());
}

/// The renderer blends through the run-based painter; a path's pixels must equal the
/// per-pixel reference: its coverage mask (`polygon_mask` on the same contours, SVG − ½)
/// quantized to 8 bits and blended pixel by pixel. Two overlapping translucent polygons,
/// a self-intersecting even-odd star, every antialiasing mode, both blend spaces.
#[test]
fn painter_output_equals_per_pixel_mask_blending() {
    use scanray_raster::{polygon_mask, BlendSpace, FillRule, Rect};
    let a = [[1.3, 2.7], [30.2, 5.1], [12.5, 28.9]];
    let b = [
        [4.0, 30.0],
        [20.25, 1.5],
        [31.0, 26.0],
        [2.0, 9.0],
        [28.0, 12.0],
    ];
    let pts = |p: &[[f64; 2]]| {
        p.iter()
            .map(|q| format!("{},{}", q[0], q[1]))
            .collect::<Vec<_>>()
            .join(" ")
    };
    let svg = format!(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="32" height="32">
        <polygon points="{}" fill="#1e78dc" fill-opacity="0.6"/>
        <polygon points="{}" fill="#f0a000" fill-rule="evenodd"/></svg>"##,
        pts(&a),
        pts(&b)
    );
    let shifted = |p: &[[f64; 2]]| vec![p.iter().map(|q| [q[0] - 0.5, q[1] - 0.5]).collect()];
    let layers = [
        (
            shifted(&a),
            FillRule::NonZero,
            Rgba8::new(0x1e, 0x78, 0xdc, 153),
        ),
        (shifted(&b), FillRule::EvenOdd, Rgba8::rgb(0xf0, 0xa0, 0x00)),
    ];
    for opts in every_mode() {
        let (aa, blend) = (opts.aa, opts.blend);
        let (got, _) = render_svg(svg.as_bytes(), &opts).unwrap();
        let mut want = Canvas::new(32, 32).unwrap();
        let clip = Rect::new(0, 0, 32, 32);
        for (contours, rule, color) in &layers {
            let mask = polygon_mask(contours, *rule, clip, aa).unwrap();
            want.fill_coverage(clip, &mask, *color, blend).unwrap();
        }
        assert!(got == want, "{aa:?} {blend:?}");
        if blend == BlendSpace::Srgb {
            // And in sRGB, each pixel's coverage rounded to 8 bits and blended on its own.
            let mut per_pixel = Canvas::new(32, 32).unwrap();
            for (contours, rule, color) in &layers {
                let mask = polygon_mask(contours, *rule, clip, aa).unwrap();
                for (i, &m) in mask.iter().enumerate() {
                    let cov = (m.min(1.0) * 255.0).round() as u8;
                    if cov > 0 {
                        per_pixel.blend_pixel(
                            Point::new(i as i32 % 32, i as i32 / 32),
                            *color,
                            cov,
                        );
                    }
                }
            }
            assert!(got == per_pixel, "{aa:?} vs the per-pixel blend");
        }
    }
}

/// A shape whose exact coverage is over the raster crate's work limit (a 200-wide stroke
/// with 0.01-long dashes: hundreds of thousands of edges, each spanning many vertex
/// heights) is drawn with 4×4 supersampling and a warning, not dropped and not an error:
/// the result equals rendering the whole file with `Supersample(4)`.
#[test]
fn shapes_over_the_exact_work_limit_fall_back_to_supersampling() {
    let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" width="256" height="256">
        <circle id="ring" cx="128" cy="128" r="80" fill="none" stroke="black"
                stroke-width="100" stroke-dasharray="0.01"/></svg>"#;
    let (exact, warnings) = render_svg(svg.as_bytes(), &SvgOptions::default()).unwrap();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    let w = &warnings[0].message;
    assert!(
        w.starts_with("path 'ring': ") && w.contains("4x4 supersampling"),
        "{w}"
    );
    let ssaa = SvgOptions {
        aa: Antialias::Supersample(4),
        ..SvgOptions::default()
    };
    let (reference, none) = render_svg(svg.as_bytes(), &ssaa).unwrap();
    assert!(none.is_empty(), "{none:?}");
    assert!(exact.data() == reference.data());
    // Something was drawn: the ring's pixels are not all transparent.
    assert!(exact.data().chunks(4).any(|p| p[3] > 0));
}

/// A horizontal linear gradient from red to blue across a 10-pixel rect: each pixel centre
/// `x + ½` takes `t = (x + ½) / 10`, so the red channel falls as `255·(1 − t)`.
#[test]
fn linear_gradients_are_painted() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="2">
      <linearGradient id="g"><stop offset="0" stop-color="#ff0000"/><stop offset="1" stop-color="#0000ff"/></linearGradient>
      <rect width="10" height="2" fill="url(#g)"/></svg>"##;
    let c = render(svg);
    for x in 0..10 {
        let t = (x as f64 + 0.5) / 10.0;
        let p = px(&c, x, 1);
        assert_eq!(p.a, 255);
        assert!((p.r as f64 - 255.0 * (1.0 - t)).abs() <= 1.0, "{x}: {p:?}");
        assert!((p.b as f64 - 255.0 * t).abs() <= 1.0, "{x}: {p:?}");
    }
}

/// A clip path keeps exactly the pixels inside it; a luminance mask of white keeps the
/// content, of grey `#808080` scales its alpha by 0.2125·128 + 0.7154·128 + 0.0721·128 ≈
/// 128, and of black removes it; an alpha mask uses the mask's alpha.
#[test]
fn clip_paths_and_masks_cut_the_content() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="10" height="4">
      <clipPath id="c"><rect x="2" y="0" width="3" height="4"/></clipPath>
      <rect width="10" height="1" fill="#ff0000" clip-path="url(#c)"/>
      <mask id="m" maskUnits="userSpaceOnUse" x="0" y="0" width="10" height="4">
        <rect x="0" y="1" width="3" height="1" fill="#ffffff"/>
        <rect x="3" y="1" width="3" height="1" fill="#808080"/>
      </mask>
      <rect y="1" width="10" height="1" fill="#0000ff" mask="url(#m)"/>
      <mask id="a" mask-type="alpha" maskUnits="userSpaceOnUse" x="0" y="0" width="10" height="4">
        <rect x="0" y="2" width="10" height="1" fill="#000000" fill-opacity="0.5"/>
      </mask>
      <rect y="2" width="10" height="1" fill="#00ff00" mask="url(#a)"/>
    </svg>"##;
    let c = render(svg);
    for x in 0..10 {
        let inside = (2..5).contains(&x);
        assert_eq!(px(&c, x, 0).a, if inside { 255 } else { 0 }, "clip {x}");
        let want = match x {
            0..=2 => 255,
            3..=5 => 128,
            _ => 0,
        };
        assert!(
            (px(&c, x, 1).a as i32 - want).abs() <= 1,
            "luminance {x}: {:?}",
            px(&c, x, 1)
        );
        assert!((px(&c, x, 2).a as i32 - 128).abs() <= 1, "alpha {x}");
    }
}

/// A nested `<svg>` is one group: its `transform` and `opacity` apply once (usvg before 0.48
/// wrapped it in a second group carrying both again).
#[test]
fn nested_svg_applies_its_transform_and_opacity_once() {
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
        <svg width="5" height="5" overflow="visible" opacity="0.5" transform="translate(5 5)">
          <rect width="5" height="5" fill="#000000"/>
        </svg></svg>"##,
    );
    assert_eq!(px(&c, 7, 7).a, 128);
    assert_eq!(px(&c, 12, 12).a, 0);
}

/// `font-variation-settings` reaches the variable font's outlines: a heavier `wght` draws
/// more ink than the default instance.
#[test]
fn font_variation_settings_select_the_instance() {
    let mut fonts = scanray_svg::Fonts::new();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/resvg-suite/fonts");
    fonts.load_dir(&dir).unwrap();
    let ink = |settings: &str| -> u64 {
        let svg = format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="200" height="60">
            <text x="10" y="45" font-family="Roboto Flex" font-size="40"
                  style="font-variation-settings: {settings}">Bold</text></svg>"##
        );
        let opts = SvgOptions {
            fonts: fonts.clone(),
            ..SvgOptions::default()
        };
        let (c, w) = render_svg(svg.as_bytes(), &opts).unwrap();
        assert!(w.is_empty(), "{w:?}");
        (0..c.height() as i32)
            .flat_map(|y| (0..c.width() as i32).map(move |x| (x, y)))
            .map(|(x, y)| u64::from(px(&c, x, y).a))
            .sum()
    };
    let (regular, bold) = (ink("normal"), ink("'wght' 700"));
    assert!(regular > 0);
    assert!(bold as f64 > 1.2 * regular as f64, "{regular} {bold}");
}

/// A raster image's outline is its rectangle's exact coverage on all four sides: a pixel its
/// right or bottom edge covers in part (the pixel centre outside the picture) takes the edge
/// pixel's colour times that coverage, as on the left and top (resvg pads the picture).
#[test]
fn image_edges_are_antialiased_on_every_side() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
        <image x="2.5" y="2.25" width="10" height="10" href="image.jpg"/></svg>"##;
    let opts = SvgOptions {
        base_dir: Some(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data/resvg-suite/resources"),
        ),
        ..SvgOptions::default()
    };
    let (c, w) = render_svg(svg.as_bytes(), &opts).unwrap();
    assert!(w.is_empty(), "{w:?}");
    for (x, y, a) in [
        (2, 6, 128),
        (12, 6, 128),
        (6, 2, 191),
        (6, 12, 64),
        (6, 6, 255),
    ] {
        assert_eq!(px(&c, x, y).a, a, "({x},{y})");
    }
    assert_eq!(px(&c, 12, 12).a, 32);
    assert_eq!(px(&c, 13, 6).a, 0);
}

/// A radial gradient's focal radius `fr` (SVG 2): with the focal point at the centre, the
/// gradient runs from the circle of radius `fr` (offset 0) to `r`, so `t = (d − fr)/(r − fr)`
/// at distance `d`, padded inside the focal circle.
#[test]
fn radial_gradients_start_at_the_focal_radius() {
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="40" height="40">
        <radialGradient id="g" gradientUnits="userSpaceOnUse" cx="20" cy="20" r="20" fr="10">
          <stop offset="0" stop-color="#000000"/><stop offset="1" stop-color="#ffffff"/>
        </radialGradient>
        <rect width="40" height="40" fill="url(#g)"/></svg>"##,
    );
    for x in [20, 24, 28, 31, 34, 37] {
        // Pixel (x, 19)'s centre is at (x + ½, 19.5) in SVG units.
        let d = (x as f64 + 0.5 - 20.0).hypot(0.5);
        let want = 255.0 * ((d - 10.0) / 10.0).clamp(0.0, 1.0);
        let got = px(&c, x, 19).r as f64;
        assert!((got - want).abs() <= 2.0, "x {x}: {got} vs {want}");
    }
}

/// A pattern tile that lands on the device by a pure translation, here by half a pixel
/// (`x = 0.5`), is sampled nearest-neighbour as tiny-skia does: its columns stay solid
/// instead of being blurred into two half-tone columns.
#[test]
fn translated_pattern_tiles_keep_hard_edges() {
    let c = render(
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="4">
        <pattern id="p" patternUnits="userSpaceOnUse" x="0.5" width="4" height="4">
          <rect width="2" height="4" fill="#000000"/>
        </pattern>
        <rect width="20" height="4" fill="url(#p)"/></svg>"##,
    );
    for x in 2..18 {
        let a = px(&c, x, 1).a;
        assert!(a == 0 || a == 255, "x {x}: {a}");
    }
}

/// A gzip-compressed SVG (`.svgz`) is drawn as a nested SVG image.
#[test]
fn svgz_images_are_drawn() {
    let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="20">
        <image width="20" height="20" href="image.svgz"/></svg>"##;
    let opts = SvgOptions {
        base_dir: Some(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/data/resvg-suite/resources"),
        ),
        ..SvgOptions::default()
    };
    let (c, w) = render_svg(svg.as_bytes(), &opts).unwrap();
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(px(&c, 10, 10).a, 255);
}

/// `shape-rendering="crispEdges"` samples each pixel once at its centre: a rect over
/// x 0.3–2.5, y 0.5–2.5 fills the pixels whose centres are inside, and a centre on its right
/// or bottom edge counts as inside, on its left or top edge as outside (tiny-skia rounds
/// edges half up, and so resvg's renders); `auto` keeps the exact coverage.
#[test]
fn crisp_edges_are_not_antialiased() {
    let svg = |mode: &str| {
        format!(
            r##"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4">
            <rect x="0.3" y="0.5" width="2.2" height="2" fill="#000000" shape-rendering="{mode}"/>
            </svg>"##
        )
    };
    let crisp = render(&svg("crispEdges"));
    for y in 0..4 {
        let row: Vec<u8> = (0..4).map(|x| px(&crisp, x, y).a).collect();
        let want = if y == 0 || y == 3 {
            [0; 4]
        } else {
            [255, 255, 255, 0]
        };
        assert_eq!(row, want, "row {y}");
    }
    let smooth = render(&svg("auto"));
    assert_eq!(px(&smooth, 0, 1).a, 178);
    assert_eq!(px(&smooth, 2, 1).a, 128);
}
