//! The resvg-suite comparison of `tests/resvg_suite.rs`: render each test at its reference
//! PNG's size, composite both over white, and count the pixels whose largest channel
//! difference exceeds 8/255.

use scanray_raster::{Antialias, Canvas};
use scanray_svg::{render_svg, Fonts, SvgOptions};
use std::path::{Path, PathBuf};

/// A channel difference above this (out of 255) makes a pixel "off".
pub const THRESHOLD: u8 = 8;

/// The suite's root folder.
pub fn suite_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/resvg")
}

/// Every `.svg` under `dir`, sorted.
pub fn list_svgs(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("read test dir").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "svg") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// Decodes any PNG (palette, grey, grey+alpha, RGB, RGBA; 1-16 bit) to straight RGBA8.
pub fn decode_png(path: &Path) -> (u32, u32, Vec<u8>) {
    let file = std::fs::File::open(path).expect("open png");
    let mut dec = png::Decoder::new(file);
    dec.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
    let mut reader = dec.read_info().expect("png header");
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).expect("png data");
    let px = (info.width * info.height) as usize;
    let mut rgba = Vec::with_capacity(px * 4);
    let b = &buf[..info.buffer_size()];
    match info.color_type {
        png::ColorType::Rgba => rgba.extend_from_slice(&b[..px * 4]),
        png::ColorType::Rgb => b.chunks_exact(3).take(px).for_each(|c| {
            rgba.extend_from_slice(&[c[0], c[1], c[2], 255]);
        }),
        png::ColorType::GrayscaleAlpha => b.chunks_exact(2).take(px).for_each(|c| {
            rgba.extend_from_slice(&[c[0], c[0], c[0], c[1]]);
        }),
        png::ColorType::Grayscale => b.iter().take(px).for_each(|&g| {
            rgba.extend_from_slice(&[g, g, g, 255]);
        }),
        png::ColorType::Indexed => panic!("EXPAND should have removed the palette"),
    }
    (info.width, info.height, rgba)
}

fn over_white_straight(c: &[u8]) -> [i32; 3] {
    let a = c[3] as f64 / 255.0;
    let f = |v: u8| (v as f64 * a + 255.0 * (1.0 - a)).round() as i32;
    [f(c[0]), f(c[1]), f(c[2])]
}

/// Fraction of pixels off by more than [`THRESHOLD`] between a canvas and a straight RGBA
/// reference, both composited over white.
pub fn fraction_off(ours: &Canvas, reference: &[u8]) -> f64 {
    let mut off = 0usize;
    let n = ours.data().len() / 4;
    for (p, r) in ours.data().chunks_exact(4).zip(reference.chunks_exact(4)) {
        // Premultiplied over white: c + (255 − a).
        let inv = 255 - p[3] as i32;
        let o = [p[0] as i32 + inv, p[1] as i32 + inv, p[2] as i32 + inv];
        let q = over_white_straight(r);
        let d = (0..3).map(|k| (o[k] - q[k]).abs()).max().unwrap_or(0);
        if d > THRESHOLD as i32 {
            off += 1;
        }
    }
    off as f64 / n as f64
}

/// One test's result.
pub struct Row {
    /// Path relative to the suite root, without `.svg`.
    pub name: String,
    /// Fraction of pixels off, per antialiasing mode (in the order asked).
    pub off: Vec<f64>,
    /// Warnings from the renderer.
    pub warnings: Vec<String>,
}

/// Runs the whole suite for each mode.
pub fn run_suite(modes: &[Antialias]) -> Vec<Row> {
    let root = suite_root();
    list_svgs(&root)
        .into_iter()
        .map(|svg| {
            let name = svg
                .strip_prefix(&root)
                .unwrap()
                .with_extension("")
                .to_string_lossy()
                .replace('\\', "/");
            let (w, h, reference) = decode_png(&svg.with_extension("png"));
            let data = std::fs::read(&svg).unwrap();
            let mut warnings = Vec::new();
            let off = modes
                .iter()
                .map(|&aa| {
                    let opts = SvgOptions {
                        aa,
                        width: Some(w),
                        ..SvgOptions::default()
                    };
                    let (canvas, warns) = render_svg(&data, &opts)
                        .unwrap_or_else(|e| panic!("{name}: {}", e.with_file(&name)));
                    assert_eq!((canvas.width(), canvas.height()), (w, h), "{name}: size");
                    warnings = warns.into_iter().map(|w| w.message).collect();
                    fraction_off(&canvas, &reference)
                })
                .collect();
            Row {
                name,
                off,
                warnings,
            }
        })
        .collect()
}

/// The markdown table of a run.
pub fn markdown(rows: &[Row], headers: &[&str]) -> String {
    let mut s = format!("| test | {} |\n|---|", headers.join(" | "));
    for _ in headers {
        s.push_str("---:|");
    }
    s.push('\n');
    for r in rows {
        let cells: Vec<String> = r.off.iter().map(|f| format!("{:.3}%", f * 100.0)).collect();
        s.push_str(&format!("| {} | {} |\n", r.name, cells.join(" | ")));
    }
    s
}

/// The suite's fonts, with the generic families that resvg's own test run maps them to.
#[allow(dead_code)] // resvg_full.rs and the vs_resvg bench use it; resvg_suite.rs does not
pub fn suite_fonts(root: &Path) -> Fonts {
    let mut fonts = Fonts::new();
    let stats = fonts
        .load_dir(&root.join("fonts"))
        .expect("load the suite's fonts");
    assert!(stats.faces >= 20, "{stats:?}");
    let db = fonts.database_mut();
    db.set_serif_family("Noto Serif");
    db.set_sans_serif_family("Noto Sans");
    db.set_cursive_family("Yellowtail");
    db.set_fantasy_family("Sedgwick Ave Display");
    db.set_monospace_family("Noto Mono");
    fonts
}
