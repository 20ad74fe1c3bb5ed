//! The mesh example scenes (`examples/scenes/meshes/*.toml`: the Stanford bunny, the Cornell
//! box from OBJ with its MTL materials, two instanced teapots) rendered small by the
//! `scanray` binary and compared with golden PNGs in `tests/golden/mesh_*.png`.
//!
//! Tolerance (as `render_golden.rs`): at least 99.9% of pixels within 2/255 in every
//! channel, and a mean absolute difference under 0.5/255 per channel.
//! Re-bless with `UPDATE_GOLDEN=1 cargo test -p scanray --test render_mesh_golden`.

mod common;

use std::path::Path;
use std::process::Command;

/// Scene, width, height.
const CASES: &[(&str, u32, u32)] = &[
    ("bunny", 160, 120),
    ("cornell_obj", 128, 128),
    ("teapot", 160, 120),
];

#[test]
fn mesh_scenes_match_their_goldens() {
    common::golden::check_goldens(
        "examples/scenes/meshes",
        CASES,
        "mesh_",
        "render_mesh_golden",
    );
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
