//! Profiling harness (not a benchmark of record): `raybench MESH RAYS.npy [reps] [occ]`
//! loads a mesh and an N×6 f32 .npy of rays, builds, and runs the serial batch query
//! `reps` times, printing the best. With a fifth argument `count`, it also prints work
//! counts of the closest-hit traversal (nodes, packets, entered children per ray).
use scanray_trace::{Accel, BuildOptions, Ray32};
use std::time::Instant;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let mesh = scanray_mesh::load(&a[1]).unwrap();
    let bytes = std::fs::read(&a[2]).unwrap();
    let hl = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    let data = &bytes[10 + hl..];
    let rays: Vec<Ray32> = data
        .chunks_exact(24)
        .map(|c| {
            let f = |i: usize| f32::from_le_bytes(c[i * 4..i * 4 + 4].try_into().unwrap());
            Ray32::new([f(0), f(1), f(2)], [f(3), f(4), f(5)])
        })
        .collect();
    let reps: usize = a.get(3).map_or(10, |s| s.parse().unwrap());
    let occ = a.get(4).is_some_and(|s| s == "occ");
    let t = Instant::now();
    // Build-parameter overrides for experiments: RB_TC (traversal cost), RB_ML (max leaf),
    // RB_BLOCK (binary leaf cost granularity), RB_NC (collapse node cost), RB_CML (collapse
    // max leaf).
    let mut opts = BuildOptions {
        stats: true,
        ..Default::default()
    };
    if let Some(v) = std::env::var("RB_TC").ok().and_then(|v| v.parse().ok()) {
        opts.params.traversal_cost = v;
    }
    if let Some(v) = std::env::var("RB_ML").ok().and_then(|v| v.parse().ok()) {
        opts.params.max_leaf = v;
    }
    if let Some(v) = std::env::var("RB_BLOCK").ok().and_then(|v| v.parse().ok()) {
        opts.params.block = v;
    }
    if let Some(v) = std::env::var("RB_NC").ok().and_then(|v| v.parse().ok()) {
        opts.collapse.node_cost = v;
    }
    if let Some(v) = std::env::var("RB_CML").ok().and_then(|v| v.parse().ok()) {
        opts.collapse.max_leaf = v;
    }
    let accel = Accel::build_with(&mesh.positions, &mesh.indices, opts).unwrap();
    eprintln!("build {:.2} ms", t.elapsed().as_secs_f64() * 1e3);
    eprintln!("{}", accel.stats().unwrap());
    if a.get(5).is_some_and(|s| s == "count") {
        let w = accel.traversal_work(&rays);
        let n = rays.len() as f64;
        println!(
            "per ray: {:.3} nodes, {:.3} packets, {:.3} entered children; nodes entering 0..8: {:?}",
            w.nodes as f64 / n,
            w.packets as f64 / n,
            w.entered as f64 / n,
            w.entered_per_node
        );
    }
    // On-CPU time of this thread (ns, from /proc/self/schedstat): insensitive to the time
    // other processes take the CPU from us, unlike the wall clock.
    let cpu = || -> f64 {
        std::fs::read_to_string("/proc/self/schedstat")
            .ok()
            .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
            .unwrap_or(0.0)
            * 1e-9
    };
    let mut best = f64::MAX;
    let mut sum = 0u64;
    let c0 = cpu();
    for _ in 0..reps {
        let t = Instant::now();
        if occ {
            let o = accel.occluded_serial(&rays);
            sum += o.iter().filter(|&&x| x).count() as u64;
        } else {
            let h = accel.intersect_serial(&rays);
            sum += h.iter().filter(|x| x.is_hit()).count() as u64;
        }
        best = best.min(t.elapsed().as_secs_f64());
    }
    // (schedstat advances at scheduler ticks: use the mean over all repetitions.)
    let mean_cpu = (cpu() - c0) / reps as f64;
    println!(
        "{} rays, best {:.2} ms, {:.2} Mrays/s (hits {}), mean on-CPU {:.2} Mrays/s",
        rays.len(),
        best * 1e3,
        rays.len() as f64 / best / 1e6,
        sum / reps as u64,
        rays.len() as f64 / mean_cpu / 1e6
    );
}
