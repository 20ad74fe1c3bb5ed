//! Renders the tests' demo-like scene and prints rays and time; for profiling:
//! `cargo run --release -p scanray-trace --example render_demo -- 640 480 1 [threads] [repeats]`.

use scanray_testkit::scenes as common;

use scanray_trace::{render, RenderOptions};

fn main() {
    let a: Vec<u32> = std::env::args()
        .skip(1)
        .map(|s| s.parse().expect("numeric arguments"))
        .collect();
    let arg = |k: usize, d: u32| a.get(k).copied().unwrap_or(d);
    let scene = common::demo_scene(arg(0, 640), arg(1, 480), arg(2, 1), 1.0);
    let threads = match arg(3, 1) {
        0 => None,
        n => Some(n as usize),
    };
    let opts = RenderOptions {
        threads,
        progress: None,
    };
    let start = std::time::Instant::now();
    let mut rays = 0;
    for _ in 0..arg(4, 1) {
        rays += render(&scene, &opts)
            .expect("demo scene is valid")
            .stats
            .rays;
    }
    let s = start.elapsed().as_secs_f64();
    println!(
        "{rays} rays in {s:.3} s wall: {:.2} Mrays/s",
        rays as f64 / s / 1e6
    );
}
