//! The golden-image harness shared by `render_golden.rs` and `render_mesh_golden.rs`.
//!
//! Tolerance: at least 99.9% of pixels within 2/255 in every channel of the golden, and the
//! mean absolute difference under 0.5/255 per channel. (The render is deterministic on one
//! machine; the tolerance absorbs libm `powf`/`sqrt` rounding differences elsewhere.)
//! `UPDATE_GOLDEN=1` rewrites the goldens instead of comparing.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(std::io::Cursor::new(bytes))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!(info.color_type, png::ColorType::Rgb);
    buf.truncate(info.buffer_size());
    (info.width, info.height, buf)
}

/// Renders every `(scene, width, height)` of `cases` from `scene_dir` (relative to the
/// repository root) with the `scanray` binary and compares it with
/// `crates/scanray/tests/golden/{golden_prefix}{scene}.png`. First checks that `cases`
/// lists exactly the `.toml` files of `scene_dir`.
pub fn check_goldens(
    scene_dir: &str,
    cases: &[(&str, u32, u32)],
    golden_prefix: &str,
    tmp_name: &str,
) {
    let scenes = root().join(scene_dir);
    let mut on_disk: Vec<String> = std::fs::read_dir(&scenes)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = cases.iter().map(|c| c.0.to_owned()).collect();
    listed.sort();
    assert_eq!(
        on_disk, listed,
        "every scene in {scene_dir} needs a golden case"
    );

    let bless = std::env::var_os("UPDATE_GOLDEN").is_some();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join(tmp_name);
    std::fs::create_dir_all(&tmp).unwrap();
    let mut failures = Vec::new();
    for &(name, w, h) in cases {
        let out = tmp.join(format!("{name}.png"));
        let status = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .arg("render")
            .arg(scenes.join(format!("{name}.toml")))
            .arg("-o")
            .arg(&out)
            .args([
                "--width",
                &w.to_string(),
                "--height",
                &h.to_string(),
                "--quiet",
            ])
            .status()
            .unwrap();
        assert!(status.success(), "{name}: render failed");
        let got = std::fs::read(&out).unwrap();
        let golden_path = root().join(format!(
            "crates/scanray/tests/golden/{golden_prefix}{name}.png"
        ));
        if bless {
            std::fs::write(&golden_path, &got).unwrap();
            continue;
        }
        let golden = std::fs::read(&golden_path).unwrap_or_else(|_| {
            panic!(
                "{}: missing; run with UPDATE_GOLDEN=1",
                golden_path.display()
            )
        });
        let (gw, gh, g) = decode(&golden);
        let (ow, oh, o) = decode(&got);
        assert_eq!((ow, oh), (gw, gh), "{name}: size");
        let pixels = (gw * gh) as usize;
        let (mut off, mut sum) = (0usize, 0u64);
        for (a, b) in g.chunks(3).zip(o.chunks(3)) {
            let d: Vec<u8> = a.iter().zip(b).map(|(x, y)| x.abs_diff(*y)).collect();
            sum += d.iter().map(|&x| u64::from(x)).sum::<u64>();
            off += usize::from(d.iter().any(|&x| x > 2));
        }
        let mean = sum as f64 / (pixels * 3) as f64;
        if off * 1000 > pixels || mean >= 0.5 {
            let keep = tmp.join(format!("{name}.actual.png"));
            std::fs::copy(&out, &keep).unwrap();
            failures.push(format!(
                "{name}: {off} of {pixels} pixels off by > 2/255, mean diff {mean:.3}/255 (actual: {})",
                keep.display()
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
