//! Outputs: an extension the command does not write, an output that is one of the inputs
//! (links and hard links included) and a link to a device are refused before any work.

use crate::harness::{only, put, rays_npy, run, scratch, OBJ, SCENE, SVG};

#[test]
fn unwritable_extensions_are_refused() {
    let dir = scratch("ext");
    put(&dir, "in.svg", SVG);
    put(&dir, "s.toml", SCENE);
    put(&dir, "m.obj", OBJ);
    put(&dir, "r.npy", rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]));
    for out in ["o.jpg", "o.pfm", "o.ppm", "o", "in.svg"] {
        run(&dir, &["draw", "in.svg", "-o", out]).error(&[out, "unknown output format (use .png)"]);
    }
    for out in ["o.jpg", "o", "s.toml"] {
        run(&dir, &["render", "s.toml", "-o", out])
            .error(&["unknown output format (use .png, .ppm or .pfm)"]);
    }
    for out in ["m.obj", "o.png", "o"] {
        run(
            &dir,
            &["rays", "--mesh", "m.obj", "--rays", "r.npy", "--out", out],
        )
        .error(&["unknown output format (use .npy)"]);
    }
    for out in ["o.jpg", "o"] {
        run(&dir, &["raster-demo", "-o", out]).error(&["unknown output format (use .png or .ppm)"]);
    }
    only(&dir, &["in.svg", "m.obj", "r.npy", "s.toml"]);
}

#[cfg(unix)]
#[test]
fn an_output_that_is_an_input_is_refused() {
    use crate::harness::link;
    let dir = scratch("same");
    put(&dir, "in.svg", SVG);
    put(&dir, "s.toml", SCENE);
    put(&dir, "m.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
    put(&dir, "r.npy", rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]));
    put(
        &dir,
        "mesh.toml",
        SCENE.to_owned() + "\n[[objects]]\ntype = \"mesh\"\nfile = \"m.ply\"\n",
    );
    link(&dir, "svg.png", "in.svg");
    link(&dir, "scene.png", "s.toml");
    link(&dir, "mesh.png", "m.ply");
    link(&dir, "hits.npy", "r.npy");
    std::fs::hard_link(dir.join("m.ply"), dir.join("hard.npy")).unwrap();
    let before: Vec<Vec<u8>> = ["in.svg", "s.toml", "m.ply", "r.npy"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    run(&dir, &["draw", "in.svg", "-o", "svg.png"])
        .error(&["svg.png: the output is the input in.svg; refusing to overwrite it"]);
    run(&dir, &["render", "s.toml", "-o", "scene.png"]).error(&["the output is the input s.toml"]);
    run(&dir, &["render", "mesh.toml", "-o", "mesh.png", "--quiet"])
        .error(&["mesh.png: the output is the input m.ply"]);
    run(
        &dir,
        &[
            "rays", "--mesh", "m.ply", "--rays", "r.npy", "--out", "hits.npy",
        ],
    )
    .error(&["the output is the input r.npy"]);
    run(
        &dir,
        &[
            "rays", "--mesh", "m.ply", "--rays", "r.npy", "--out", "hard.npy",
        ],
    )
    .error(&["hard.npy: the output is the input m.ply"]);
    let after: Vec<Vec<u8>> = ["in.svg", "s.toml", "m.ply", "r.npy"]
        .iter()
        .map(|f| std::fs::read(dir.join(f)).unwrap())
        .collect();
    assert!(before == after, "an input changed");
    only(
        &dir,
        &[
            "hard.npy",
            "hits.npy",
            "in.svg",
            "m.ply",
            "mesh.png",
            "mesh.toml",
            "r.npy",
            "s.toml",
            "scene.png",
            "svg.png",
        ],
    );
}

#[cfg(unix)]
#[test]
fn links_to_devices_are_refused_and_links_to_files_written_through() {
    use crate::harness::link;
    let dir = scratch("links");
    put(&dir, "in.svg", SVG);
    if std::path::Path::new("/dev/full").exists() {
        link(&dir, "full.png", "/dev/full");
        run(&dir, &["draw", "in.svg", "-o", "full.png"]).error(&[
            "full.png: the output must be a regular file or a new name (this is a device)",
        ]);
        let meta = std::fs::symlink_metadata(dir.join("full.png")).unwrap();
        assert!(meta.file_type().is_symlink(), "the link was replaced");
    }
    link(&dir, "dangling.png", "nowhere/x.png");
    run(&dir, &["draw", "in.svg", "-o", "dangling.png"])
        .error(&["dangling.png: the output is a link that cannot be followed"]);
    run(&dir, &["draw", "in.svg", "-o", "no/such/dir.png"])
        .error(&["the output folder no/such does not exist"]);
    // A link to a regular file: the file it points to is replaced, the link stays.
    std::fs::create_dir(dir.join("real")).unwrap();
    put(&dir, "real/target.png", b"old");
    link(&dir, "via.png", "real/target.png");
    let out = run(&dir, &["draw", "in.svg", "-o", "via.png"]);
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    assert!(std::fs::symlink_metadata(dir.join("via.png"))
        .unwrap()
        .file_type()
        .is_symlink());
    assert!(std::fs::read(dir.join("real/target.png"))
        .unwrap()
        .starts_with(b"\x89PNG"));
    let mut real = crate::harness::files_in(&dir.join("real"));
    real.retain(|f| f != "target.png");
    assert!(real.is_empty(), "temporary files left: {real:?}");
}
