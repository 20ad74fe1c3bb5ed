//! `scanray draw` end to end: a valid SVG renders to a PNG of the right size and colours;
//! a malformed one fails with `file:line:col:`, a non-zero exit code and no output file.

use std::path::PathBuf;
use std::process::Command;

fn tmp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("scanray-cli-draw-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn decode(path: &std::path::Path) -> (u32, u32, Vec<u8>) {
    let dec = png::Decoder::new(std::fs::File::open(path).unwrap());
    let mut r = dec.read_info().unwrap();
    let mut buf = vec![0; r.output_buffer_size()];
    let info = r.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgba);
    (info.width, info.height, buf[..info.buffer_size()].to_vec())
}

/// Runs `scanray draw SVG -o OUT EXTRA...`, asserts success, and decodes the PNG.
fn draw_ok(svg: &std::path::Path, out: &std::path::Path, extra: &[&str]) -> (u32, u32, Vec<u8>) {
    let st = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["draw", svg.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .args(extra)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    decode(out)
}

#[test]
fn draws_an_svg() {
    let d = tmp_dir("ok");
    let svg = d.join("in.svg");
    std::fs::write(
        &svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 20 10">
  <rect x="0" y="0" width="10" height="10" fill="#00ff00"/>
  <line x1="10" y1="5" x2="20" y2="5" stroke="#0000ff" stroke-width="2"/>
</svg>"##,
    )
    .unwrap();
    for aa in ["exact", "ssaa4", "none"] {
        let out = d.join(format!("out-{aa}.png"));
        let (w, h, px) = draw_ok(&svg, &out, &["--aa", aa, "--width", "40"]);
        assert_eq!((w, h), (40, 20));
        let at = |x: usize, y: usize| &px[(y * 40 + x) * 4..(y * 40 + x) * 4 + 4];
        assert_eq!(at(5, 5), &[0, 255, 0, 255]); // inside the rect (scale 2)
        assert_eq!(at(30, 10), &[0, 0, 255, 255]); // on the line, rows 8..12 at scale 2
        assert_eq!(at(30, 2)[3], 0); // above the line: transparent
    }
}

#[test]
fn malformed_svg_fails_with_a_position_and_no_output() {
    let d = tmp_dir("bad");
    let svg = d.join("bad.svg");
    std::fs::write(
        &svg,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\">\n  <rect x=\"1\" y=\"1\"\n</svg>\n",
    )
    .unwrap();
    let out = d.join("out.png");
    let st = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["draw", svg.to_str().unwrap(), "-o", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(!st.status.success());
    let err = String::from_utf8_lossy(&st.stderr);
    let prefix = format!("scanray: error: {}:3:", svg.display());
    assert!(err.starts_with(&prefix), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(!out.exists());
    // No temporary file is left behind either.
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().flatten().collect();
    assert_eq!(left.len(), 1, "{left:?}");
}

#[test]
fn missing_input_is_one_line() {
    let d = tmp_dir("missing");
    let out = d.join("out.png");
    let st = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args([
            "draw",
            d.join("nope.svg").to_str().unwrap(),
            "-o",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!st.status.success());
    assert_eq!(
        String::from_utf8_lossy(&st.stderr)
            .trim_end()
            .lines()
            .count(),
        1
    );
    assert!(!out.exists());
}

/// The IEC 61966-2-1 sRGB encoding curve, written out independently of the library.
fn srgb_encode(l: f64) -> f64 {
    if l <= 0.0031308 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

#[test]
fn blend_space_changes_edges_and_translucent_paint_as_the_closed_form_says() {
    // White over opaque black: column 10 of rows 0-1 is half covered (the white rect ends
    // at x = 10.5, and SVG pixel 10 covers [10, 11]); rows 2-3 are white at 50 % opacity.
    // sRGB blending mixes the code values: round(0.5·255) = 128. Linear blending mixes
    // light: encode(0.5·1 + 0.5·0)·255 = 187.5.
    let d = tmp_dir("blend");
    let svg = d.join("in.svg");
    std::fs::write(
        &svg,
        r##"<svg xmlns="http://www.w3.org/2000/svg" width="20" height="4">
  <rect width="20" height="4" fill="#000"/>
  <rect width="10.5" height="2" fill="#fff"/>
  <rect y="2" width="20" height="2" fill="#fff" fill-opacity="0.5"/>
</svg>"##,
    )
    .unwrap();
    let render = |extra: &[&str], name: &str| {
        let (w, h, px) = draw_ok(&svg, &d.join(name), extra);
        assert_eq!((w, h), (20, 4));
        px
    };
    let default = render(&[], "default.png");
    let srgb = render(&["--blend", "srgb"], "srgb.png");
    let linear = render(&["--blend", "linear"], "linear.png");
    assert_eq!(default, srgb, "sRGB is the default");
    let at = |px: &[u8], x: usize, y: usize| px[(y * 20 + x) * 4..(y * 20 + x) * 4 + 4].to_vec();
    let alpha = (0.5f64 * 255.0).round() / 255.0; // fill-opacity as stored, 128/255
    let want_srgb_edge = (0.5f64 * 255.0).round();
    let want_lin_edge = srgb_encode(0.5) * 255.0;
    let want_srgb_half = alpha * 255.0;
    let want_lin_half = srgb_encode(alpha) * 255.0;
    for (px, edge, half) in [
        (&srgb, want_srgb_edge, want_srgb_half),
        (&linear, want_lin_edge, want_lin_half),
    ] {
        for y in 0..2 {
            assert_eq!(at(px, 9, y), [255, 255, 255, 255]);
            assert_eq!(at(px, 11, y), [0, 0, 0, 255]);
            let e = at(px, 10, y);
            assert!((e[0] as f64 - edge).abs() <= 1.0, "edge {e:?} vs {edge}");
            assert_eq!((e[0], e[1], e[3]), (e[2], e[2], 255));
        }
        for x in [0, 7, 19] {
            let h = at(px, x, 3);
            assert!((h[0] as f64 - half).abs() <= 1.0, "half {h:?} vs {half}");
        }
    }
    // The two spaces differ by about 60 code values here, the point of the option.
    assert!(at(&linear, 10, 0)[0] >= at(&srgb, 10, 0)[0] + 50);
}
