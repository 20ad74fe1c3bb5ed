//! `scanray render` end to end: the binary is run on small scenes.
//!
//! Checks: a bad scene fails with exactly one `scanray: error: file:line:col: ...` line and
//! leaves no file; PFM has the header, size, little-endian floats and bottom-up rows of the
//! format, and agrees with the PPM through the sRGB curve; PNG decodes at the requested
//! size; no arguments writes the demo to `scanray-demo.png`; mesh loader warnings (a missing
//! MTL file or material) reach stderr as `scanray: warning: scene.toml:line:col: ...` lines.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_scanray"))
}

/// A fresh empty folder for one test.
fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_render-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn run(dir: &Path, args: &[&str]) -> Output {
    bin().current_dir(dir).args(args).output().unwrap()
}

fn files_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Floor (y = 0, red) seen from above at an angle under a black sky: the bottom rows are
/// floor, the top rows background.
const HALF: &str = r#"[camera]
eye = [0, 1, 4]
look_at = [0, 1, 0]
up = [0, 1, 0]
fov = 60
[image]
width = 8
height = 6
[world]
background = [0, 0, 0.25]
ambient = [1, 1, 1]
[materials.red]
color = [0.8, 0.2, 0.1]
ambient = 0.5
[[lights]]
type = "directional"
direction = [0, -1, 0]
color = [1, 1, 1]
[[objects]]
type = "plane"
normal = [0, 1, 0]
point = [0, 0, 0]
material = "red"
"#;

#[test]
fn bad_scene_fails_with_one_located_line_and_no_file() {
    let dir = scratch("bad");
    let bad = HALF.replace("fov = 60", "fov = 60\nzoom = 2");
    std::fs::write(dir.join("bad.toml"), bad).unwrap();
    let out = run(&dir, &["render", "bad.toml", "-o", "out.png"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        stderr,
        "scanray: error: bad.toml:6:1: camera: unknown key `zoom` (expected one of: eye, look_at, up, fov)\n"
    );
    assert!(out.stdout.is_empty());
    assert_eq!(files_in(&dir), ["bad.toml"]);

    // A value error deeper in the file, and a file that does not exist.
    let bad = HALF.replace("point = [0, 0, 0]", "point = [0, nan, 0]");
    std::fs::write(dir.join("bad.toml"), bad).unwrap();
    let out = run(&dir, &["render", "bad.toml", "-o", "out.pfm", "--quiet"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("scanray: error: bad.toml:22:13: objects[0].point[1]: NaN"),
        "{stderr}"
    );
    let out = run(&dir, &["render", "missing.toml", "-o", "out.png"]);
    assert!(!out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.starts_with("scanray: error: missing.toml: cannot read"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1);
    assert_eq!(files_in(&dir), ["bad.toml"]);
}

#[test]
fn bad_options_fail_before_rendering() {
    let dir = scratch("options");
    std::fs::write(dir.join("s.toml"), HALF).unwrap();
    for (args, needle) in [
        (vec!["-o", "x.jpg"], "unknown output format"),
        (
            vec!["-o", "x.png", "--threads", "0"],
            "--threads must be at least 1",
        ),
        (
            vec!["-o", "x.png", "--width", "100000", "--height", "100000"],
            "over the limit",
        ),
        (
            vec!["-o", "x.png", "--samples", "0"],
            "samples must be in 1..=",
        ),
    ] {
        let mut all = vec!["render", "s.toml"];
        all.extend(args);
        let out = run(&dir, &all);
        assert!(!out.status.success());
        let stderr = String::from_utf8(out.stderr).unwrap();
        assert_eq!(stderr.lines().count(), 1, "{stderr}");
        assert!(
            stderr.starts_with("scanray: error: ") && stderr.contains(needle),
            "{stderr}"
        );
    }
    assert_eq!(files_in(&dir), ["s.toml"]);
}

fn srgb8(c: f32) -> u8 {
    let c = f64::from(c).clamp(0.0, 1.0);
    let v = if c <= 0.0031308 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (v * 255.0).round() as u8
}

#[test]
fn pfm_layout_and_agreement_with_ppm() {
    let dir = scratch("pfm");
    std::fs::write(dir.join("s.toml"), HALF).unwrap();
    let out = run(&dir, &["render", "s.toml", "-o", "s.pfm", "--quiet"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(out.stderr.is_empty(), "--quiet prints nothing");
    let out = run(&dir, &["render", "s.toml", "-o", "s.ppm", "--quiet"]);
    assert!(out.status.success());

    let pfm = std::fs::read(dir.join("s.pfm")).unwrap();
    let header = b"PF\n8 6\n-1.0\n";
    assert_eq!(&pfm[..header.len()], header);
    assert_eq!(pfm.len(), header.len() + 8 * 6 * 3 * 4);
    let floats: Vec<f32> = pfm[header.len()..]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    // PFM row 0 is the bottom of the image: floor. Its last row is the top: the sky.
    let pfm_px = |i: usize, row_from_bottom: usize| {
        let k = (row_from_bottom * 8 + i) * 3;
        [floats[k], floats[k + 1], floats[k + 2]]
    };
    assert_eq!(pfm_px(3, 5), [0.0, 0.0, 0.25], "top row is background");
    // Floor: k_a C I_a + k_d C (N·L = 1) = (0.5 + 0.6) C, exactly in f64 before rounding.
    let floor = pfm_px(3, 0);
    for (c, want) in floor.iter().zip([0.88, 0.22, 0.11]) {
        assert!((f64::from(*c) - want).abs() < 1e-6, "{floor:?}");
    }

    let ppm = std::fs::read(dir.join("s.ppm")).unwrap();
    let header = b"P6\n8 6\n255\n";
    assert_eq!(&ppm[..header.len()], header);
    let bytes = &ppm[header.len()..];
    assert_eq!(bytes.len(), 8 * 6 * 3);
    // PPM rows are top-down: its row j is PFM row 5 - j.
    for j in 0..6 {
        for i in 0..8 {
            let p = pfm_px(i, 5 - j);
            for c in 0..3 {
                assert_eq!(bytes[(j * 8 + i) * 3 + c], srgb8(p[c]), "pixel ({i}, {j})");
            }
        }
    }
}

#[test]
fn png_decodes_at_the_requested_size_and_reports_speed() {
    let dir = scratch("png");
    std::fs::write(dir.join("s.toml"), HALF).unwrap();
    let out = run(
        &dir,
        &[
            "render",
            "s.toml",
            "--width",
            "20",
            "--height",
            "10",
            "--threads",
            "1",
        ],
    );
    assert!(out.status.success());
    // Without -o the output is <stem>.png; stderr is not a terminal, so no progress bar,
    // just the summary line.
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    assert!(
        stderr.starts_with("s.png: 20×10, 1 spp in ") && stderr.contains("Mrays/s"),
        "{stderr}"
    );
    let dec = png::Decoder::new(std::fs::File::open(dir.join("s.png")).unwrap());
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (20, 10));
    assert_eq!(info.color_type, png::ColorType::Rgb);
    assert_eq!(info.bit_depth, png::BitDepth::Eight);
    // Top-left is sky (0, 0, 0.25) -> sRGB (0, 0, 137); bottom-left is floor.
    assert_eq!(&buf[..3], [0, 0, srgb8(0.25)]);
    let last_row = 9 * 20 * 3;
    assert_eq!(
        &buf[last_row..last_row + 3],
        [srgb8(0.88), srgb8(0.22), srgb8(0.11)]
    );
    assert_eq!(files_in(&dir), ["s.png", "s.toml"]);
}

#[test]
fn no_arguments_writes_the_demo() {
    let dir = scratch("demo");
    let out = bin().current_dir(&dir).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(files_in(&dir), ["scanray-demo.png"]);
    let dec = png::Decoder::new(std::fs::File::open(dir.join("scanray-demo.png")).unwrap());
    let info = dec.read_info().unwrap().info().clone();
    assert_eq!((info.width, info.height), (640, 480));
}

/// A camera, a light and one mesh object named `file`, for the mesh warning tests.
fn mesh_scene(file: &str) -> String {
    format!(
        r#"[camera]
eye = [0, 1, 4]
look_at = [0, 1, 0]
up = [0, 1, 0]
fov = 60
[image]
width = 6
height = 4
[[lights]]
type = "point"
position = [0, 1.5, 1]
color = [1, 1, 1]
[[objects]]
type = "mesh"
file = "{file}"
"#
    )
}

#[test]
fn mesh_loader_warnings_reach_the_user_with_the_scene_location() {
    // CornellBox-Glossy uses a material `light` its MTL file does not define.
    let dir = scratch("mesh-warn");
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("../mesh/tests/data");
    for f in ["CornellBox-Glossy.obj", "CornellBox-Glossy.mtl"] {
        std::fs::copy(data.join(f), dir.join(f)).unwrap();
    }
    std::fs::write(dir.join("s.toml"), mesh_scene("CornellBox-Glossy.obj")).unwrap();
    let out = run(&dir, &["render", "s.toml", "--quiet", "-o", "s.png"]);
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    let lines: Vec<&str> = stderr.lines().collect();
    assert_eq!(lines.len(), 1, "{stderr}");
    // `file = ...` is on line 15, its value starts at column 8.
    assert!(
        lines[0].starts_with("scanray: warning: s.toml:15:8: objects[0]: ")
            && lines[0].contains("CornellBox-Glossy.obj:")
            && lines[0].contains("material 'light' is not defined; using the default material"),
        "{stderr}"
    );
    // The mesh is named as the scene names it, not by its canonical absolute path.
    let canonical = std::fs::canonicalize(&dir).unwrap();
    assert!(!lines[0].contains(canonical.to_str().unwrap()), "{stderr}");
    assert_eq!(
        files_in(&dir)[..2],
        ["CornellBox-Glossy.mtl", "CornellBox-Glossy.obj"]
    );
    assert!(dir.join("s.png").exists());

    // A missing MTL file is a warning too, and the mesh still renders.
    let obj = "mtllib missing.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl red\nf 1 2 3\n";
    std::fs::write(dir.join("tri.obj"), obj).unwrap();
    std::fs::write(dir.join("t.toml"), mesh_scene("tri.obj")).unwrap();
    let out = run(&dir, &["render", "t.toml", "--quiet", "-o", "t.png"]);
    assert!(out.status.success());
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(
        stderr.lines().any(
            |l| l.starts_with("scanray: warning: t.toml:15:8: objects[0]: ")
                && l.contains("cannot read material library 'missing.mtl'")
        ),
        "{stderr}"
    );
    assert!(dir.join("t.png").exists());
}
