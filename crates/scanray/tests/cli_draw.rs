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
        let st = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .args(["draw", svg.to_str().unwrap(), "-o", out.to_str().unwrap()])
            .args(["--aa", aa, "--width", "40"])
            .output()
            .unwrap();
        assert!(
            st.status.success(),
            "{}",
            String::from_utf8_lossy(&st.stderr)
        );
        let (w, h, px) = decode(&out);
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
