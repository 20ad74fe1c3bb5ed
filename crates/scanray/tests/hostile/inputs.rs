//! Inputs: devices are refused before reading, sizes are limited by flags, `-` reads
//! standard input where it makes sense.

#[cfg(unix)]
use crate::harness::{link, rays_npy};
use crate::harness::{only, put, run, run_with_stdin, scratch, OBJ, SCENE, SVG};

#[cfg(unix)]
#[test]
fn devices_are_refused_as_every_input() {
    for dev in ["/dev/zero", "/dev/urandom"] {
        if !std::path::Path::new(dev).exists() {
            continue;
        }
        let dir = scratch(&format!("dev-{}", &dev[5..]));
        for name in ["s.toml", "in.svg", "m.obj", "m.ply", "r.npy"] {
            link(&dir, name, dev);
        }
        put(&dir, "ok.obj", OBJ);
        put(&dir, "ok.npy", rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]));
        run(&dir, &["render", "s.toml", "-o", "o.png"])
            .error(&["s.toml: the scene must be a regular file (this is a device)"]);
        run(&dir, &["draw", "in.svg", "-o", "o.png"])
            .error(&["in.svg: the SVG must be a regular file (this is a device)"]);
        for m in ["m.obj", "m.ply"] {
            run(
                &dir,
                &["rays", "--mesh", m, "--rays", "ok.npy", "--out", "o.npy"],
            )
            .error(&[m, "the mesh must be a regular file"]);
        }
        run(
            &dir,
            &[
                "rays", "--mesh", "ok.obj", "--rays", "r.npy", "--out", "o.npy",
            ],
        )
        .error(&["r.npy: the ray file must be a regular file"]);
        // A mesh named by a scene, and an MTL file named by a mesh.
        put(
            &dir,
            "mesh.toml",
            SCENE.to_owned() + "\n[[objects]]\ntype = \"mesh\"\nfile = \"m.obj\"\n",
        );
        run(&dir, &["render", "mesh.toml", "-o", "o.png"])
            .error(&["mesh.toml:", "m.obj: the mesh is not a regular file"]);
        put(&dir, "lib.obj", format!("mtllib m.ply\n{OBJ}"));
        run(
            &dir,
            &[
                "rays", "--mesh", "lib.obj", "--rays", "ok.npy", "--out", "o.npy",
            ],
        )
        .ok_with_warning("cannot read material library 'm.ply'");
        std::fs::remove_file(dir.join("o.npy")).unwrap();
        only(
            &dir,
            &[
                "in.svg",
                "lib.obj",
                "m.obj",
                "m.ply",
                "mesh.toml",
                "ok.npy",
                "ok.obj",
                "r.npy",
                "s.toml",
            ],
        );
    }
}

#[test]
fn size_limits_name_their_flag() {
    let dir = scratch("limits");
    put(&dir, "s.toml", SCENE);
    put(&dir, "in.svg", SVG);
    put(&dir, "m.obj", OBJ);
    put(
        &dir,
        "mesh.toml",
        SCENE.to_owned() + "\n[[objects]]\ntype = \"mesh\"\nfile = \"m.obj\"\nmaterial = \"red\"\n",
    );
    put(
        &dir,
        "r.npy",
        crate::harness::rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]),
    );
    run(
        &dir,
        &[
            "render",
            "s.toml",
            "-o",
            "o.png",
            "--max-scene-bytes",
            "100",
        ],
    )
    .error(&[
        "s.toml: the scene is",
        "over the limit of 100 bytes (raise it with --max-scene-bytes)",
    ]);
    run(
        &dir,
        &["draw", "in.svg", "-o", "o.png", "--max-svg-bytes", "10"],
    )
    .error(&[
        "in.svg: the SVG is",
        "over the limit of 10 bytes (raise it with --max-svg-bytes)",
    ]);
    run(
        &dir,
        &[
            "rays",
            "--mesh",
            "m.obj",
            "--rays",
            "r.npy",
            "--out",
            "o.npy",
            "--max-mesh-bytes",
            "5",
        ],
    )
    .error(&[
        "m.obj: the mesh is 32 bytes, over the limit of 5 bytes (raise it with --max-mesh-bytes)",
    ]);
    run(
        &dir,
        &[
            "render",
            "mesh.toml",
            "-o",
            "o.png",
            "--max-mesh-bytes",
            "5",
        ],
    )
    .error(&[
        "mesh.toml:",
        "m.obj: the mesh is 32 bytes, over the limit of 5 bytes",
    ]);
    only(&dir, &["in.svg", "m.obj", "mesh.toml", "r.npy", "s.toml"]);
    // Within the limits the same files work.
    let out = run(
        &dir,
        &[
            "render",
            "mesh.toml",
            "-o",
            "o.png",
            "--quiet",
            "--max-mesh-bytes",
            "32",
        ],
    );
    assert_eq!(out.code, Some(0), "{}", out.stderr);
}

#[test]
fn a_huge_scene_on_stdin_stops_at_the_limit() {
    let dir = scratch("stdin-big");
    // 1 MiB of comment lines through a 64 KiB limit.
    let big = "# padding padding padding padding padding padding padding\n".repeat(18_000);
    run_with_stdin(
        &dir,
        &["render", "-", "-o", "o.png", "--max-scene-bytes", "65536"],
        big.as_bytes(),
    )
    .error(&["-: the scene is more than 65536 bytes", "--max-scene-bytes"]);
    run_with_stdin(&dir, &["render", "-"], SCENE.as_bytes()).error(&["needs an output name (-o)"]);
    only(&dir, &[]);
    let out = run_with_stdin(
        &dir,
        &["render", "-", "-o", "o.png", "--quiet"],
        SCENE.as_bytes(),
    );
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    let out = run_with_stdin(&dir, &["draw", "-", "-o", "d.png"], SVG.as_bytes());
    assert_eq!(out.code, Some(0), "{}", out.stderr);
    only(&dir, &["d.png", "o.png"]);
}

#[test]
fn deep_toml_nesting_names_the_limit() {
    let dir = scratch("toml-deep");
    for (name, text) in [
        (
            "arrays.toml",
            format!("a = {}{}\n", "[".repeat(5000), "]".repeat(5000)),
        ),
        (
            "tables.toml",
            format!("a = {}{}\n", "{b = ".repeat(5000), "}".repeat(5000)),
        ),
    ] {
        put(&dir, name, text);
        run(&dir, &["render", name, "-o", "o.png"])
            .error(&[name, "nested more than 80 deep (the nesting limit)"]);
    }
    // Shallow nesting reaches the key check instead.
    put(
        &dir,
        "shallow.toml",
        format!("a = {}{}\n", "[".repeat(60), "]".repeat(60)),
    );
    run(&dir, &["render", "shallow.toml", "-o", "o.png"]).error(&["unknown key `a`"]);
    only(&dir, &["arrays.toml", "shallow.toml", "tables.toml"]);
}
