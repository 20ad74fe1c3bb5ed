//! `--threads` far above the machine's parallelism is clamped with a warning.

use crate::harness::{only, put, rays_npy, run, scratch, OBJ, SCENE};

#[test]
fn huge_thread_counts_are_clamped() {
    let dir = scratch("threads");
    put(&dir, "s.toml", SCENE);
    put(&dir, "m.obj", OBJ);
    put(&dir, "r.npy", rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let clamp = format!(
        "--threads 10000 is more than 4 × the {cores} available cores; using {}",
        4 * cores
    );
    run(
        &dir,
        &[
            "render",
            "s.toml",
            "-o",
            "o.png",
            "--threads",
            "10000",
            "--quiet",
        ],
    )
    .ok_with_warning(&clamp);
    run(
        &dir,
        &[
            "rays",
            "--mesh",
            "m.obj",
            "--rays",
            "r.npy",
            "--out",
            "h.npy",
            "--threads",
            "10000",
        ],
    )
    .ok_with_warning(&clamp);
    run(&dir, &["render", "s.toml", "-o", "z.png", "--threads", "0"])
        .error(&["--threads must be at least 1"]);
    only(&dir, &["h.npy", "m.obj", "o.png", "r.npy", "s.toml"]);
}
