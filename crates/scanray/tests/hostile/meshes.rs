//! Meshes: empty meshes warn, PLY errors are one line at the file's own line, headers that
//! claim more than the file holds fail at once.

use crate::harness::{only, put, rays_npy, run, scratch};

const PLY_HEAD: &str = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";

fn rays_dir(name: &str) -> std::path::PathBuf {
    let dir = scratch(name);
    put(&dir, "r.npy", rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]));
    dir
}

#[test]
fn meshes_without_faces_warn() {
    let dir = rays_dir("empty-mesh");
    put(&dir, "empty.obj", "");
    put(&dir, "verts.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    put(
        &dir,
        "noface.ply",
        PLY_HEAD.replace("element face 1", "element face 0") + "0 0 0\n1 0 0\n0 1 0\n",
    );
    for m in ["empty.obj", "verts.obj", "noface.ply"] {
        run(
            &dir,
            &["rays", "--mesh", m, "--rays", "r.npy", "--out", "o.npy"],
        )
        .ok_with_warning(&format!("{m}: the mesh has no faces; every ray misses it"));
    }
}

#[test]
fn ply_errors_are_one_line_at_the_file_line() {
    let dir = rays_dir("ply-errors");
    for (name, body, needle) in [
        (
            "nan.ply",
            "0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n",
            "nan.ply:11: vertex 1 is not finite: [1, 0, NaN]",
        ),
        (
            "inf.ply",
            "0 0 0\n1 0 0\n0 1 -inf\n3 0 1 2\n",
            "inf.ply:12: vertex 2 is not finite",
        ),
        (
            "token.ply",
            "0 0 0\n1 0 0\n0 1 x\n3 0 1 2\n",
            "token.ply:12: vertex 2: property 'z': 'x' is not a valid float value",
        ),
        (
            "short.ply",
            "0 0 0\n1 0\n0 1 0\n3 0 1 2\n",
            "short.ply:11: vertex 1: too few values",
        ),
        (
            "index.ply",
            "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
            "index.ply:13: face 0: vertex index 7 out of range",
        ),
        (
            "uchar.ply",
            "0 0 0\n1 0 0\n0 1 0\n300 0 1 2\n",
            "uchar.ply:13: face 0: property 'vertex_indices': '300' is not a valid uchar value",
        ),
        (
            "count.ply",
            "0 0 0\n1 0 0\n0 1 0\n5 0 1 2\n",
            "count.ply:13: face 0: too few values (property 'vertex_indices')",
        ),
    ] {
        put(&dir, name, PLY_HEAD.to_owned() + body);
        let out = run(
            &dir,
            &["rays", "--mesh", name, "--rays", "r.npy", "--out", "o.npy"],
        );
        out.error(&[needle]);
        assert!(
            !out.stderr.contains("Custom {") && !out.stderr.contains("kind:"),
            "{}",
            out.stderr
        );
    }
    only(
        &dir,
        &[
            "count.ply",
            "index.ply",
            "inf.ply",
            "nan.ply",
            "r.npy",
            "short.ply",
            "token.ply",
            "uchar.ply",
        ],
    );
}

#[test]
fn ply_headers_claiming_more_than_the_file_fail_at_once() {
    let dir = rays_dir("ply-huge");
    put(
        &dir,
        "ascii.ply",
        PLY_HEAD.replace("element vertex 3", "element vertex 1000000000000") + "0 0 0\n",
    );
    let mut bin = b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\nproperty float y\nproperty float z\nend_header\n".to_vec();
    bin.extend_from_slice(&[0; 12]);
    put(&dir, "bin.ply", bin);
    // Elements without properties take no bytes: a huge count must not loop.
    put(
        &dir,
        "empty_el.ply",
        "ply\nformat binary_little_endian 1.0\nelement junk 1000000000000000\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nend_header\n",
    );
    put(
        &dir,
        "list.ply",
        b"ply\nformat binary_little_endian 1.0\nelement vertex 0\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n\xff\xff\xff\xff",
    );
    run(&dir, &["rays", "--mesh", "ascii.ply", "--rays", "r.npy", "--out", "o.npy"])
        .error(&["ascii.ply:3: PLY header: element 'vertex' declares 1000000000000 instances, more than the file holds (1 lines follow)"]);
    run(&dir, &["rays", "--mesh", "bin.ply", "--rays", "r.npy", "--out", "o.npy"])
        .error(&["bin.ply:3: PLY header: element 'vertex' declares 1000000000000 instances, more than the file holds (12 bytes follow)"]);
    run(
        &dir,
        &[
            "rays",
            "--mesh",
            "empty_el.ply",
            "--rays",
            "r.npy",
            "--out",
            "o.npy",
        ],
    )
    .ok_with_warning("the mesh has no faces");
    run(
        &dir,
        &[
            "rays", "--mesh", "list.ply", "--rays", "r.npy", "--out", "o2.npy",
        ],
    )
    .error(&["list.ply: face 0: list 'vertex_indices' has a bad length 4294967295"]);
}
