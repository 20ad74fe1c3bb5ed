//! Render throughput: the demo-like scene of the tests at 320×240, one thread and all
//! threads, reported as rays per second (criterion "elements").

#![allow(missing_docs)] // criterion_group! generates undocumented items

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use scanray_trace::{render, RenderOptions};

use scanray_testkit::scenes as common;

fn bench_render(c: &mut Criterion) {
    let scene = common::demo_scene(320, 240, 1, 1.0);
    let rays = render(&scene, &RenderOptions::default())
        .unwrap()
        .stats
        .rays;
    let mut g = c.benchmark_group("render");
    g.sample_size(20);
    g.throughput(Throughput::Elements(rays));
    for threads in [Some(1), None] {
        let opts = RenderOptions {
            threads,
            progress: None,
        };
        let name = match threads {
            Some(n) => format!("demo_320x240/threads={n}"),
            None => "demo_320x240/threads=all".to_string(),
        };
        g.bench_function(name, |b| b.iter(|| render(&scene, &opts).unwrap()));
    }
    g.finish();
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
