//! Fuzz the triangle BVH (`scanray_trace::accel::Accel`): a mesh of up to 96 triangles whose
//! vertices come from a small integer grid (so shared vertices and edges, slivers,
//! degenerate and axis-parallel triangles are common) and up to 32 rays, some of them
//! aimed exactly at grid points. Building never panics; every query agrees with brute force
//! over the same watertight triangle test: the same hit/miss and bit-identical `t` (ties at
//! one `t` may pick either triangle), the any-hit query agrees, the scalar fallback is bit
//! identical to the SIMD path, and the greedy collapse gives the same `t` as the
//! SAH-optimal one.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_trace::accel::triangle::{intersect_triangle, RayPre};
use scanray_trace::accel::{Accel, BuildOptions, Ray32};

fn coord(b: u8) -> f32 {
    // 16 grid values per axis, scaled so that some products are inexact.
    f32::from(b & 15) * 0.375 - 2.5
}

fuzz_target!(|data: &[u8]| {
    let Some((&head, rest)) = data.split_first() else {
        return;
    };
    let nt = (usize::from(head) % 96 + 1).min(rest.len() / 9);
    if nt == 0 {
        return;
    }
    let (tri_bytes, ray_bytes) = rest.split_at(nt * 9);
    let mut positions = Vec::with_capacity(nt * 3);
    let mut indices = Vec::with_capacity(nt);
    for (t, c) in tri_bytes.chunks_exact(9).enumerate() {
        for v in 0..3 {
            positions.push([coord(c[3 * v]), coord(c[3 * v + 1]), coord(c[3 * v + 2])]);
        }
        let i = 3 * t as u32;
        indices.push([i, i + 1, i + 2]);
    }
    let Ok(accel) = Accel::build(&positions, &indices) else {
        return;
    };
    let greedy = Accel::build_with(
        &positions,
        &indices,
        BuildOptions {
            greedy_collapse: true,
            ..Default::default()
        },
    )
    .expect("same mesh");
    let rays: Vec<Ray32> = ray_bytes
        .chunks_exact(6)
        .take(32)
        .map(|c| {
            let o = [coord(c[0]) * 1.7, coord(c[1]) * 1.7, coord(c[2]) * 1.7];
            // Toward a grid point (often a vertex), never a zero direction.
            let mut d = [coord(c[3]) - o[0], coord(c[4]) - o[1], coord(c[5]) - o[2]];
            if d == [0.0; 3] {
                d = [0.0, 0.0, 1.0];
            }
            Ray32::new(o, d)
        })
        .collect();
    for ray in &rays {
        let pre = RayPre::new(ray.origin, ray.dir);
        let mut want = f32::INFINITY;
        for tri in &indices {
            let [a, b, c] = tri.map(|k| positions[k as usize]);
            if let Some(h) = intersect_triangle(&pre, a, b, c, ray.t_min, want.min(ray.t_max)) {
                want = h.t;
            }
        }
        let got = accel.intersect1(ray);
        assert_eq!(got.t.to_bits(), want.to_bits(), "{ray:?}");
        assert_eq!(got, accel.intersect1_scalar(ray), "{ray:?}");
        assert_eq!(
            greedy.intersect1(ray).t.to_bits(),
            want.to_bits(),
            "{ray:?}"
        );
        assert_eq!(accel.occluded1(ray), want.is_finite(), "{ray:?}");
    }
    let batch = accel.intersect_serial(&rays);
    for (r, h) in rays.iter().zip(&batch) {
        assert_eq!(*h, accel.intersect1(r));
    }
});
