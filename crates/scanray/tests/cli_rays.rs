//! `scanray rays` end to end: the binary answers a seeded mix of rays on the repository's
//! small bunny exactly as the library does ray by ray (`Accel::intersect1` / `occluded1`,
//! which `bvh_brute_force.rs` checks against brute force): the same `t` bits, primitive ids,
//! barycentrics and occlusion flags, for one thread and two, in an N×4 (or N×1) float32
//! array; bad ray files are one-line errors that leave no output file.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray::trace::{Accel, Ray32};
use std::path::{Path, PathBuf};
use std::process::Command;

fn bunny() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../mesh/tests/data/bun_zipper_res4.ply")
}

fn scratch(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli_rays-{name}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write_npy(path: &Path, data: &[f32], shape: &[u64]) {
    use npyz::WriterBuilder;
    let mut buf = Vec::new();
    let mut w = npyz::WriteOptions::new()
        .default_dtype()
        .shape(shape)
        .writer(&mut buf)
        .begin_nd()
        .unwrap();
    w.extend(data.iter().copied()).unwrap();
    w.finish().unwrap();
    std::fs::write(path, buf).unwrap();
}

fn read_npy(path: &Path) -> (Vec<u64>, Vec<f32>) {
    let bytes = std::fs::read(path).unwrap();
    let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
    let shape = npy.shape().to_vec();
    (shape, npy.into_vec::<f32>().unwrap())
}

/// Camera-like coherent rays toward the box, then random incoherent ones.
fn rays(lo: [f32; 3], hi: [f32; 3]) -> Vec<Ray32> {
    let mut g = Pcg64::seed_from_u64(5);
    let c: [f32; 3] = std::array::from_fn(|a| (lo[a] + hi[a]) / 2.0);
    let eye = [c[0], c[1], c[2] + 3.0 * (hi[2] - lo[2]).max(hi[0] - lo[0])];
    let mut v: Vec<Ray32> = (0..2000)
        .map(|k| {
            let (x, y) = ((k % 50) as f32 / 49.0, (k / 50) as f32 / 39.0);
            let t = [
                lo[0] + (hi[0] - lo[0]) * x,
                lo[1] + (hi[1] - lo[1]) * y,
                c[2],
            ];
            Ray32::new(eye, std::array::from_fn(|a| t[a] - eye[a]))
        })
        .collect();
    v.extend((0..3000).map(|_| {
        let o: [f32; 3] = std::array::from_fn(|a| c[a] + (hi[a] - lo[a]) * g.gen_range(-1.5..1.5));
        let t: [f32; 3] = std::array::from_fn(|a| lo[a] + (hi[a] - lo[a]) * g.gen::<f32>());
        Ray32::new(o, std::array::from_fn(|a| t[a] - o[a]))
    }));
    v
}

#[test]
fn rays_cli_matches_the_library() {
    let mesh = scanray::mesh::load(bunny()).unwrap();
    let accel = Accel::build(&mesh.positions, &mesh.indices).unwrap();
    let (lo, hi) = accel.bounds().unwrap();
    let rays = rays(lo, hi);
    let dir = scratch("match");
    let flat: Vec<f32> = rays
        .iter()
        .flat_map(|r| [r.origin, r.dir].concat())
        .collect();
    let rays_path = dir.join("rays.npy");
    write_npy(&rays_path, &flat, &[rays.len() as u64, 6]);
    let mut hits_seen = 0;
    for threads in ["1", "2"] {
        let out = dir.join(format!("hits{threads}.npy"));
        let p = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .args(["rays", "--mesh"])
            .arg(bunny())
            .arg("--rays")
            .arg(&rays_path)
            .arg("--out")
            .arg(&out)
            .args(["--threads", threads])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&p.stderr);
        assert!(p.status.success(), "{err}");
        assert!(
            err.contains("intersect: ") && err.contains("build: "),
            "{err}"
        );
        let (shape, data) = read_npy(&out);
        assert_eq!(shape, [rays.len() as u64, 4]);
        for (k, (row, r)) in data.chunks_exact(4).zip(&rays).enumerate() {
            let h = accel.intersect1(r);
            if h.is_hit() {
                hits_seen += 1;
                assert_eq!(row[0].to_bits(), h.t.to_bits(), "ray {k}");
                assert_eq!(row[1], h.prim as f32, "ray {k}");
                assert_eq!((row[2], row[3]), (h.u, h.v), "ray {k}");
            } else {
                assert_eq!(row, [f32::INFINITY, -1.0, 0.0, 0.0], "ray {k}");
            }
        }
        let occ_out = dir.join(format!("occ{threads}.npy"));
        let p = Command::new(env!("CARGO_BIN_EXE_scanray"))
            .args(["rays", "--occluded", "--mesh"])
            .arg(bunny())
            .arg("--rays")
            .arg(&rays_path)
            .arg("--out")
            .arg(&occ_out)
            .args(["--threads", threads])
            .output()
            .unwrap();
        assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
        let (shape, data) = read_npy(&occ_out);
        assert_eq!(shape, [rays.len() as u64, 1]);
        for (k, (o, r)) in data.iter().zip(&rays).enumerate() {
            assert_eq!(*o, if accel.occluded1(r) { 1.0 } else { 0.0 }, "ray {k}");
        }
    }
    assert!(hits_seen > 1000, "only {hits_seen} hits");
}

#[test]
fn bad_ray_files_are_one_line_errors_without_output() {
    let dir = scratch("bad");
    let rays_path = dir.join("rays.npy");
    write_npy(&rays_path, &[0.0; 10], &[2, 5]);
    let out = dir.join("hits.npy");
    let p = Command::new(env!("CARGO_BIN_EXE_scanray"))
        .args(["rays", "--mesh"])
        .arg(bunny())
        .arg("--rays")
        .arg(&rays_path)
        .arg("--out")
        .arg(&out)
        .output()
        .unwrap();
    assert!(!p.status.success());
    let err = String::from_utf8_lossy(&p.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("N×6"), "{err}");
    assert!(!out.exists());
}
