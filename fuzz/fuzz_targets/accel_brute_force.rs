//! Fuzz the triangle BVH (`scanray_trace::Accel`): a mesh of up to 96 triangles whose
//! vertices come from a small integer grid (so shared vertices and edges, slivers,
//! degenerate and axis-parallel triangles are common) and up to 32 rays, some of them
//! aimed exactly at grid points. Building never panics; every query agrees with brute force
//! over the same watertight triangle test: the same hit/miss and bit-identical `t` (ties at
//! one `t` may pick either triangle), the any-hit query agrees, the scalar fallback is bit
//! identical to the SIMD path, and the greedy collapse gives the same `t` as the
//! SAH-optimal one.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_trace::{intersect_triangle32, RayPre};
use scanray_trace::{Accel, BuildOptions};

use scanray_testkit::grid_mesh;

fuzz_target!(|data: &[u8]| {
    let Some((positions, indices, mut rays)) = grid_mesh::decode(data) else {
        return;
    };
    rays.truncate(32);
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
    for ray in &rays {
        let pre = RayPre::new(ray.origin, ray.dir);
        let mut want = f32::INFINITY;
        for tri in &indices {
            let [a, b, c] = tri.map(|k| positions[k as usize]);
            if let Some(h) = intersect_triangle32(&pre, a, b, c, ray.t_min, want.min(ray.t_max)) {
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
