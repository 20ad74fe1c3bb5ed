//! Every `examples/scenes/*.toml` rendered small by the `scanray` binary and compared with
//! a golden PNG in `tests/golden/`.
//!
//! Tolerance: at least 99.9% of pixels within 2/255 in every channel of the golden, and the
//! mean absolute difference under 0.5/255 per channel. (The render is deterministic on one
//! machine; the tolerance absorbs libm `powf`/`sqrt` rounding differences elsewhere.)
//! Re-bless with `UPDATE_GOLDEN=1 cargo test -p scanray --test render_golden`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Scene, width, height (small, same aspect as the file's own).
const CASES: &[(&str, u32, u32)] = &[
    ("demo", 160, 120),
    ("cornell", 128, 128),
    ("glass_mirror", 160, 120),
    ("polygons", 160, 120),
];

fn root() -> PathBuf {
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

#[test]
fn every_example_scene_has_a_golden_and_matches_it() {
    let scenes = root().join("examples/scenes");
    let mut on_disk: Vec<String> = std::fs::read_dir(&scenes)
        .unwrap()
        .filter_map(|e| {
            let p = e.unwrap().path();
            (p.extension()? == "toml").then(|| p.file_stem().unwrap().to_string_lossy().into())
        })
        .collect();
    on_disk.sort();
    let mut listed: Vec<String> = CASES.iter().map(|c| c.0.to_owned()).collect();
    listed.sort();
    assert_eq!(on_disk, listed, "every example scene needs a golden case");

    let bless = std::env::var_os("UPDATE_GOLDEN").is_some();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render_golden");
    std::fs::create_dir_all(&tmp).unwrap();
    let mut failures = Vec::new();
    for &(name, w, h) in CASES {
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
        let golden_path = root().join(format!("crates/scanray/tests/golden/{name}.png"));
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
        let mut off = 0;
        let mut sum = 0u64;
        for (a, b) in g.chunks(3).zip(o.chunks(3)) {
            let d = a
                .iter()
                .zip(b)
                .map(|(x, y)| x.abs_diff(*y))
                .collect::<Vec<_>>();
            sum += d.iter().map(|&x| u64::from(x)).sum::<u64>();
            if d.iter().any(|&x| x > 2) {
                off += 1;
            }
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
