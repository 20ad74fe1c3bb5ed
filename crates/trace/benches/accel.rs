//! Ray-query throughput of the triangle BVH: the same rays through the three traversal
//! paths, peers in one criterion group per ray set (read the ratios):
//! - `batch`: `Accel::intersect_serial`, the batch path (coherent groups one ray at a
//!   time, incoherent groups interleaved with prefetching), AVX2 node tests when available;
//! - `one_ray`: `Accel::intersect1` in a loop (always one ray at a time);
//! - `scalar`: `Accel::intersect1_scalar`, the portable fallback.
//!
//! Mesh: the full Stanford bunny from the shared data directory when present (it is not in
//! the repository), else the repository's small bunny (`bun_zipper_res4.ply`). Rays: the
//! recipe of `bench/vs_embree.py` (a pinhole camera framing the mesh; origins on the bounding
//! sphere toward uniform points in the box), generated here with a fixed seed.
//!
//! `cargo bench -p scanray-trace --bench accel -- --warm-up-time 1 --measurement-time 3`

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_trace::{Accel, Ray32};
use std::path::PathBuf;

fn mesh_path() -> PathBuf {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let shared = root.join("../../../shared/data/meshes/stanford-bunny/bun_zipper.ply");
    if shared.exists() {
        return shared;
    }
    root.join("../mesh/tests/data/bun_zipper_res4.ply")
}

fn camera_rays(lo: [f32; 3], hi: [f32; 3], w: usize, h: usize) -> Vec<Ray32> {
    let c: [f32; 3] = std::array::from_fn(|a| (lo[a] + hi[a]) / 2.0);
    let r = (0..3).map(|a| (hi[a] - lo[a]).powi(2)).sum::<f32>().sqrt() / 2.0;
    let fov = 40f32.to_radians();
    let dist = r / (fov / 2.0).sin() * 0.9;
    let eye = [c[0], c[1], c[2] + dist];
    let half_h = (fov / 2.0).tan();
    let half_w = half_h * w as f32 / h as f32;
    let mut rays = Vec::with_capacity(w * h);
    for y in 0..h {
        for x in 0..w {
            let px = (2.0 * (x as f32 + 0.5) / w as f32 - 1.0) * half_w;
            let py = (1.0 - 2.0 * (y as f32 + 0.5) / h as f32) * half_h;
            rays.push(Ray32::new(eye, [px, py, -1.0]));
        }
    }
    rays
}

fn incoherent_rays(lo: [f32; 3], hi: [f32; 3], n: usize) -> Vec<Ray32> {
    let mut g = Pcg64::seed_from_u64(20131213);
    let c: [f32; 3] = std::array::from_fn(|a| (lo[a] + hi[a]) / 2.0);
    let r = (0..3).map(|a| (hi[a] - lo[a]).powi(2)).sum::<f32>().sqrt() / 2.0;
    (0..n)
        .map(|_| {
            let mut s: [f32; 3];
            loop {
                s = std::array::from_fn(|_| g.gen_range(-1.0..1.0));
                let l = s.iter().map(|x| x * x).sum::<f32>();
                if l > 1e-4 && l <= 1.0 {
                    let l = l.sqrt();
                    s = s.map(|x| x / l);
                    break;
                }
            }
            let o: [f32; 3] = std::array::from_fn(|a| c[a] + r * s[a]);
            let t: [f32; 3] = std::array::from_fn(|a| lo[a] + (hi[a] - lo[a]) * g.gen::<f32>());
            Ray32::new(o, std::array::from_fn(|a| t[a] - o[a]))
        })
        .collect()
}

fn bench_accel(c: &mut Criterion) {
    let path = mesh_path();
    let mesh = scanray_mesh::load(&path).expect("bench mesh");
    let accel = Accel::build(&mesh.positions, &mesh.indices).unwrap();
    let (lo, hi) = accel.bounds().unwrap();
    let name = path.file_stem().unwrap().to_string_lossy().into_owned();
    eprintln!(
        "accel bench: {} ({} triangles), AVX2 node tests: {}",
        path.display(),
        mesh.indices.len(),
        Accel::uses_avx2()
    );
    for (kind, rays) in [
        ("primary_320x240", camera_rays(lo, hi, 320, 240)),
        ("incoherent_100k", incoherent_rays(lo, hi, 100_000)),
    ] {
        let mut g = c.benchmark_group(format!("accel/{name}/{kind}"));
        g.sample_size(10);
        g.throughput(Throughput::Elements(rays.len() as u64));
        g.bench_function("batch", |b| b.iter(|| accel.intersect_serial(&rays)));
        g.bench_function("one_ray", |b| {
            b.iter(|| rays.iter().map(|r| accel.intersect1(r)).collect::<Vec<_>>())
        });
        g.bench_function("scalar", |b| {
            b.iter(|| {
                rays.iter()
                    .map(|r| accel.intersect1_scalar(r))
                    .collect::<Vec<_>>()
            })
        });
        g.finish();
    }
}

criterion_group!(benches, bench_accel);
criterion_main!(benches);
