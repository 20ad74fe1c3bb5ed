//! `scanray raster-demo` end to end: the binary writes a decodable, non-blank image of the
//! right size, and a bad output path fails with one line on stderr and no file.

use std::process::Command;

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("scanray-raster-demo-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn writes_a_png_with_lines_and_circles() {
    let out = scratch("demo.png");
    let status = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["raster-demo", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let file = std::fs::File::open(&out).unwrap();
    let mut reader = png::Decoder::new(file).read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (640, 640));
    assert_eq!(info.color_type, png::ColorType::Rgba);
    let px = &buf[..info.buffer_size()];
    let non_white = px
        .chunks_exact(4)
        .filter(|p| p[..3] != [255, 255, 255])
        .count();
    // Lines and circles cover a few percent of the canvas, not nothing and not everything.
    assert!(
        non_white > 20_000 && non_white < 200_000,
        "{non_white} non-white pixels"
    );
    // Colour, not only grey.
    assert!(px.chunks_exact(4).any(|p| p[0] != p[1] || p[1] != p[2]));
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn writes_ppm_by_extension() {
    let out = scratch("demo.ppm");
    let status = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["raster-demo", "-o"])
        .arg(&out)
        .status()
        .unwrap();
    assert!(status.success());
    let bytes = std::fs::read(&out).unwrap();
    assert!(bytes.starts_with(b"P6\n640 640\n255\n"));
    assert_eq!(bytes.len(), 15 + 640 * 640 * 3);
    std::fs::remove_file(&out).unwrap();
}

#[test]
fn unwritable_output_fails_with_one_line_and_no_file() {
    let bad = std::path::Path::new("/nonexistent/dir/x.png");
    let out = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["raster-demo", "-o"])
        .arg(bad)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stderr.trim_end().lines().count(), 1, "stderr: {stderr}");
    assert!(stderr.starts_with("scanray: error:"));
    assert!(!bad.exists());
}
