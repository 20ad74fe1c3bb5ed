//! Ray-query throughput of the triangle BVH: the same rays through the three traversal
//! paths, peers in one criterion group per ray set (read the ratios):
//! - `batch`: `Accel::intersect_serial`, the batch path (coherent groups one ray at a
//!   time, incoherent groups interleaved with prefetching), AVX2 node tests when available;
//! - `one_ray`: `Accel::intersect1` in a loop (always one ray at a time);
//! - `scalar`: `Accel::intersect1_scalar`, the portable fallback;
//!
//! and two Rust-reachable peers, each on its fastest CPU layout for single rays:
//! - `tinybvh BVH8_CPU`: tinybvh (C++, through `tinybvh-rs`, compiled with
//!   `-march=native`): its binned-SAH BVH (`SAH`) or its high-quality spatial-split BVH
//!   (`HQ`), leaves split to 4 triangles, converted to its 8-wide AVX2 layout, one
//!   `intersect` per ray;
//! - `obvhs CWBVH`: obvhs' compressed 8-wide BVH (PLOC with pre-splits, its slowest and
//!   best build preset), traversed with its SIMD node test, with the triangles reordered
//!   into BVH order as its own examples do.
//!
//! Before timing, each peer's hits are checked against ours (the same triangle, or t within
//! 1e-3 relative where two triangles tie) on at least 99.9% of the rays, so a peer that
//! skipped work would fail the bench.
//!
//! Mesh: the full Stanford bunny from the shared data directory when present (it is not in
//! the repository), else the repository's small bunny (`bun_zipper_res4.ply`). Rays: the
//! recipe of `bench/vs_embree.py` (a pinhole camera framing the mesh; origins on the bounding
//! sphere toward uniform points in the box), generated here with a fixed seed.
//!
//! `RUSTFLAGS="-C target-cpu=native" cargo bench -p scanray-trace --bench accel --
//! --warm-up-time 1 --measurement-time 3` (without the flag tinybvh is left out: tinybvh-rs
//! offers its 8-wide traversal only to builds with AVX2 enabled at compile time).

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_trace::{Accel, Hit32, Ray32};
use std::path::PathBuf;
use std::time::Duration;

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

/// tinybvh's BVH8_CPU over the mesh (tinybvh-rs offers its traversal only to builds with
/// AVX2 enabled at compile time); the vec4 positions (tinybvh's layout) are leaked so the
/// bench owns nothing that borrows them.
#[cfg(target_feature = "avx2")]
fn tinybvh_build(
    positions: &[[f32; 3]],
    indices: &[[u32; 3]],
    hq: bool,
) -> tinybvh_rs::bvh8_cpu::BVH {
    let soup: Vec<[f32; 4]> = indices
        .iter()
        .flat_map(|t| t.map(|i| positions[i as usize]))
        .map(|p| [p[0], p[1], p[2], 0.0])
        .collect();
    let soup: &'static [[f32; 4]] = Box::leak(soup.into_boxed_slice());
    let mut bvh = if hq {
        tinybvh_rs::bvh::BVH::new_hq(soup.into())
    } else {
        tinybvh_rs::bvh::BVH::new(soup.into())
    }
    .expect("tinybvh build");
    bvh.split_leaves(4);
    let mbvh = tinybvh_rs::mbvh::BVH::new(&bvh);
    tinybvh_rs::bvh8_cpu::BVH::new(&mbvh).expect("tinybvh BVH8_CPU")
}

/// tinybvh's `Ray` is 64-byte aligned in C++ (its constructor and traversal may use aligned
/// wide stores), tinybvh-rs declares it 16-byte aligned, and a stack copy at 16 crashes: the
/// bench keeps its rays in 64-byte aligned storage and fills them as tinybvh's constructor
/// does (normalised direction, its safe reciprocal, t = BVH_FAR, mask = all).
#[cfg(target_feature = "avx2")]
#[repr(C, align(64))]
struct TinyRay(tinybvh_rs::Ray);

#[cfg(target_feature = "avx2")]
fn tinybvh_trace(bvh: &tinybvh_rs::bvh8_cpu::BVH, rays: &[Ray32]) -> Vec<(u32, f32)> {
    use tinybvh_rs::Intersector;
    let safe_rcp = |x: f32| {
        if !(-1e-12..=1e-12).contains(&x) {
            1.0 / x
        } else if x >= 0.0 {
            tinybvh_rs::INFINITE
        } else {
            -tinybvh_rs::INFINITE
        }
    };
    rays.iter()
        .map(|r| {
            let len = r.dir.iter().map(|x| x * x).sum::<f32>().sqrt();
            let d = r.dir.map(|x| x / len);
            let mut ray = TinyRay(tinybvh_rs::Ray {
                origin: r.origin,
                padding_0: 0xFFFF,
                dir: d,
                padding_1: 0,
                r_d: d.map(safe_rcp),
                padding_2: 0,
                hit: tinybvh_rs::Intersection {
                    t: tinybvh_rs::INFINITE,
                    ..Default::default()
                },
            });
            bvh.intersect(&mut ray.0);
            // tinybvh's t is in units of length along the normalised direction.
            if ray.0.hit.t < tinybvh_rs::INFINITE {
                (ray.0.hit.prim, ray.0.hit.t / len)
            } else {
                (u32::MAX, f32::INFINITY)
            }
        })
        .collect()
}

struct Obvhs {
    bvh: obvhs::cwbvh::CwBvh,
    /// The triangles in BVH order (`bvh.primitive_indices` maps them back).
    tris: Vec<obvhs::rt_triangle::RtTriangle>,
}

fn obvhs_build(positions: &[[f32; 3]], indices: &[[u32; 3]]) -> Obvhs {
    let v = |i: u32| glam034::Vec3A::from_array(positions[i as usize]);
    let tris: Vec<obvhs::triangle::Triangle> = indices
        .iter()
        .map(|t| obvhs::triangle::Triangle {
            v0: v(t[0]),
            v1: v(t[1]),
            v2: v(t[2]),
        })
        .collect();
    let bvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(
        &tris,
        obvhs::BvhBuildParams::slow_build(),
        &mut Duration::default(),
    );
    let tris = bvh
        .primitive_indices
        .iter()
        .map(|&i| {
            let t = &tris[i as usize];
            obvhs::rt_triangle::RtTriangle::new(t.v0, t.v1, t.v2)
        })
        .collect();
    Obvhs { bvh, tris }
}

fn obvhs_trace(o: &Obvhs, rays: &[Ray32]) -> Vec<(u32, f32)> {
    rays.iter()
        .map(|r| {
            let ray = obvhs::ray::Ray::new(
                glam034::Vec3A::from_array(r.origin),
                glam034::Vec3A::from_array(r.dir),
                r.t_min,
                f32::INFINITY,
            );
            let mut hit = obvhs::ray::RayHit::none();
            if o.bvh
                .ray_traverse(ray, &mut hit, |ray, id| o.tris[id].intersect(ray))
            {
                (o.bvh.primitive_indices[hit.primitive_id as usize], hit.t)
            } else {
                (u32::MAX, f32::INFINITY)
            }
        })
        .collect()
}

/// Panics unless `theirs` agrees with `ours` on at least 99.9% of the rays.
fn agrees(peer: &str, ours: &[Hit32], theirs: &[(u32, f32)]) {
    let same = ours
        .iter()
        .zip(theirs)
        .filter(|(h, &(prim, t))| {
            h.prim == prim || (h.t.is_finite() && t.is_finite() && (h.t - t).abs() <= 1e-3 * h.t)
        })
        .count();
    let share = same as f64 / ours.len() as f64;
    eprintln!(
        "accel bench: {peer} agrees with scanray on {:.4}% of the rays",
        100.0 * share
    );
    assert!(
        share >= 0.999,
        "{peer} disagrees with scanray on {:.3}% of the rays",
        100.0 * (1.0 - share)
    );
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
    #[cfg(target_feature = "avx2")]
    let tiny = tinybvh_build(&mesh.positions, &mesh.indices, false);
    #[cfg(target_feature = "avx2")]
    let tiny_hq = tinybvh_build(&mesh.positions, &mesh.indices, true);
    #[cfg(not(target_feature = "avx2"))]
    eprintln!(
        "accel bench: tinybvh left out: tinybvh-rs traverses only in AVX2 builds \
         (RUSTFLAGS=\"-C target-cpu=native\")"
    );
    let ob = obvhs_build(&mesh.positions, &mesh.indices);
    for (kind, rays) in [
        ("primary_320x240", camera_rays(lo, hi, 320, 240)),
        ("incoherent_100k", incoherent_rays(lo, hi, 100_000)),
    ] {
        let ours = accel.intersect_serial(&rays);
        #[cfg(target_feature = "avx2")]
        agrees("tinybvh SAH", &ours, &tinybvh_trace(&tiny, &rays));
        #[cfg(target_feature = "avx2")]
        agrees("tinybvh HQ", &ours, &tinybvh_trace(&tiny_hq, &rays));
        agrees("obvhs", &ours, &obvhs_trace(&ob, &rays));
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
        #[cfg(target_feature = "avx2")]
        g.bench_function("tinybvh BVH8_CPU SAH", |b| {
            b.iter(|| tinybvh_trace(&tiny, &rays))
        });
        #[cfg(target_feature = "avx2")]
        g.bench_function("tinybvh BVH8_CPU HQ", |b| {
            b.iter(|| tinybvh_trace(&tiny_hq, &rays))
        });
        g.bench_function("obvhs CWBVH", |b| b.iter(|| obvhs_trace(&ob, &rays)));
        g.finish();
    }
}

criterion_group!(benches, bench_accel);
criterion_main!(benches);
