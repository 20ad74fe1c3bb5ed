//! `.npy` rays: the header's size is checked against the file, trailing bytes are errors,
//! and rays that cannot hit anything warn.

use crate::harness::{npy, only, put, rays_npy, run, scratch, OBJ};

#[test]
fn npy_sizes_must_match_the_header() {
    let dir = scratch("npy-size");
    put(&dir, "m.obj", OBJ);
    let one = rays_npy(&[[0.2, 0.2, -1.0, 0.0, 0.0, 1.0]]);
    let mut trailing = one.clone();
    trailing.extend_from_slice(b"xyz");
    put(&dir, "trailing.npy", trailing);
    let data: Vec<u8> = [0f32; 6].iter().flat_map(|x| x.to_le_bytes()).collect();
    put(
        &dir,
        "huge.npy",
        npy(
            "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000000000, 6), }",
            &data,
        ),
    );
    put(&dir, "short.npy", &one[..one.len() - 1]);
    put(
        &dir,
        "ints.npy",
        npy(
            "{'descr': '<i4', 'fortran_order': False, 'shape': (1, 6), }",
            &[0; 24],
        ),
    );
    put(
        &dir,
        "shape.npy",
        npy(
            "{'descr': '<f4', 'fortran_order': False, 'shape': (2, 3), }",
            &[0; 24],
        ),
    );
    put(&dir, "garbage.npy", b"not numpy at all");
    let rays = |f: &str| {
        run(
            &dir,
            &["rays", "--mesh", "m.obj", "--rays", f, "--out", "o.npy"],
        )
    };
    rays("trailing.npy")
        .error(&["trailing.npy: 3 trailing bytes after the 24 data bytes the header describes"]);
    rays("huge.npy").error(&["huge.npy: the header says 1000000000000 rays of <f4 (24000000000000 data bytes), but the file holds only 24"]);
    rays("short.npy").error(&[
        "short.npy: the header says 1 rays of <f4 (24 data bytes), but the file holds only 23",
    ]);
    rays("ints.npy").error(&["ints.npy: expected float32 or float64 data, found dtype '<i4'"]);
    rays("shape.npy").error(&["shape.npy: expected an N×6 array, found shape [2, 3]"]);
    rays("garbage.npy").error(&["garbage.npy: not a .npy file"]);
    only(
        &dir,
        &[
            "garbage.npy",
            "huge.npy",
            "ints.npy",
            "m.obj",
            "shape.npy",
            "short.npy",
            "trailing.npy",
        ],
    );
}

#[test]
fn rays_that_cannot_hit_warn() {
    let dir = scratch("npy-bad-rays");
    put(&dir, "m.obj", OBJ);
    put(
        &dir,
        "r.npy",
        rays_npy(&[
            [0.2, 0.2, -1.0, 0.0, 0.0, 1.0],
            [0.2, 0.2, -1.0, 0.0, 0.0, 0.0],
            [0.2, 0.2, -1.0, f32::NAN, 0.0, 1.0],
            [0.2, 0.2, -1.0, 0.0, f32::INFINITY, 1.0],
            [f32::NAN, 0.2, -1.0, 0.0, 0.0, 1.0],
        ]),
    );
    run(&dir, &["rays", "--mesh", "m.obj", "--rays", "r.npy", "--out", "o.npy"])
        .ok_with_warning("r.npy: 4 of 5 rays have a NaN or infinite origin or direction, or a zero direction (the first is row 1)");
    // The good ray still hits, the others answer as misses.
    let hits = std::fs::read(dir.join("o.npy")).unwrap();
    let data = &hits[hits.len() - 5 * 16..];
    let t = |row: usize| f32::from_le_bytes(data[row * 16..row * 16 + 4].try_into().unwrap());
    assert_eq!(t(0), 1.0);
    for row in 1..5 {
        assert_eq!(t(row), f32::INFINITY, "row {row}");
    }
}
