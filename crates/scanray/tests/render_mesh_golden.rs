//! The mesh example scenes (`examples/scenes/meshes/*.toml`: the Stanford bunny, the Cornell
//! box from OBJ with its MTL materials, two instanced teapots) rendered small by the
//! `scanray` binary and compared with golden PNGs in `tests/golden/mesh_*.png`.
//!
//! Tolerance (as `render_golden.rs`): at least 99.9% of pixels within 2/255 in every
//! channel, and a mean absolute difference under 0.5/255 per channel.
//! Re-bless with `UPDATE_GOLDEN=1 cargo test -p scanray --test render_mesh_golden`.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Scene, width, height.
const CASES: &[(&str, u32, u32)] = &[
    ("bunny", 160, 120),
    ("cornell_obj", 128, 128),
    ("teapot", 160, 120),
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
fn mesh_scenes_match_their_goldens() {
    let scenes = root().join("examples/scenes/meshes");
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
    assert_eq!(
        on_disk, listed,
        "every mesh example scene needs a golden case"
    );

    let bless = std::env::var_os("UPDATE_GOLDEN").is_some();
    let tmp = Path::new(env!("CARGO_TARGET_TMPDIR")).join("render_mesh_golden");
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
        let golden_path = root().join(format!("crates/scanray/tests/golden/mesh_{name}.png"));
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

#[test]
fn mesh_scene_errors_are_located() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("mesh_scene_errors");
    std::fs::create_dir_all(&dir).unwrap();
    let base = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nup = [0, 1, 0]\nfov = 40\n\n[image]\nwidth = 8\nheight = 8\n\n[materials.m]\ncolor = [1, 1, 1]\n\n[[objects]]\ntype = \"mesh\"\n";
    let cases = [
        ("file = \"missing.ply\"\n", ":16:8:", "missing.ply"),
        ("file = \"bad.obj\"\n", ":16:8:", "bad.obj:4:"),
        (
            "file = \"ok.obj\"\ntransform = { scale = 0 }\n",
            ":17:",
            "scale",
        ),
        (
            "file = \"ok.obj\"\nmaterial = \"nope\"\n",
            ":17:",
            "not defined",
        ),
    ];
    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n").unwrap();
    std::fs::write(dir.join("ok.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
    for (i, (extra, loc, what)) in cases.iter().enumerate() {
        let scene = dir.join(format!("s{i}.toml"));
        std::fs::write(&scene, format!("{base}{extra}")).unwrap();
        let out = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .arg("render")
            .arg(&scene)
            .arg("-o")
            .arg(dir.join("o.png"))
            .arg("--quiet")
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "case {i}");
        assert!(err.contains(loc) && err.contains(what), "case {i}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "case {i}: {err}");
    }
}
