//! How far tiny-skia's antialiasing is from the exact area, measured on the same polygons
//! (vertices on the 1/256 grid, so that our snapping changes nothing). Prints the table
//! that docs/raster-fill.md quotes; asserts only our own exactness.
//!
//! `cargo test -p scanray-raster --test coverage_vs_tiny_skia -- --nocapture`

mod fill_oracle;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_coverage, FillRule, Rect};

const S: u32 = 64;

fn tiny_skia_alpha(poly: &[[f64; 2]], rule: FillRule) -> Vec<f64> {
    let mut pm = tiny_skia::Pixmap::new(S, S).unwrap();
    let mut pb = tiny_skia::PathBuilder::new();
    // tiny-skia's pixel (0,0) covers [0,1]²; ours is centred on (0,0).
    pb.move_to(poly[0][0] as f32 + 0.5, poly[0][1] as f32 + 0.5);
    for p in &poly[1..] {
        pb.line_to(p[0] as f32 + 0.5, p[1] as f32 + 0.5);
    }
    pb.close();
    let path = pb.finish().unwrap();
    let mut paint = tiny_skia::Paint::default();
    paint.set_color_rgba8(0, 0, 0, 255);
    paint.anti_alias = true;
    let r = match rule {
        FillRule::NonZero => tiny_skia::FillRule::Winding,
        FillRule::EvenOdd => tiny_skia::FillRule::EvenOdd,
    };
    pm.fill_path(&path, &paint, r, tiny_skia::Transform::identity(), None);
    pm.data().chunks(4).map(|p| p[3] as f64).collect()
}

#[test]
fn tiny_skia_aa_error_vs_exact_area() {
    let mut rng = Pcg64::seed_from_u64(61);
    let clip = Rect::new(0, 0, S as i32, S as i32);
    let grid = |r: &mut Pcg64| (r.gen_range(2.0..62.0f64) * 256.0).round() / 256.0;
    let mut worst_skia: f64 = 0.0;
    let mut worst_ours: f64 = 0.0;
    let mut sum_skia = 0.0;
    let mut n = 0usize;
    for (name, count) in [("triangles", 3usize), ("poly10", 10), ("poly40", 40)] {
        let mut w_case: f64 = 0.0;
        for _ in 0..20 {
            let poly: Vec<[f64; 2]> = (0..count)
                .map(|_| [grid(&mut rng), grid(&mut rng)])
                .collect();
            for rule in [FillRule::NonZero, FillRule::EvenOdd] {
                let exact = polygon_coverage(std::slice::from_ref(&poly), rule, clip).unwrap();
                let oracle = fill_oracle::slab_coverage(std::slice::from_ref(&poly), rule, clip);
                let skia = tiny_skia_alpha(&poly, rule);
                for i in 0..exact.len() {
                    let e = exact[i] as f64 * 255.0;
                    worst_ours = worst_ours.max((e - oracle[i] * 255.0).abs());
                    let d = (skia[i] - oracle[i] * 255.0).abs();
                    w_case = w_case.max(d);
                    sum_skia += d;
                    n += 1;
                }
            }
        }
        println!("{name:>9}: max |tiny-skia − exact| = {w_case:.2}/255");
        worst_skia = worst_skia.max(w_case);
    }
    println!(
        "all: tiny-skia max {worst_skia:.2}/255, mean {:.3}/255; scanray max {worst_ours:.5}/255",
        sum_skia / n as f64
    );
    assert!(worst_ours <= 255.0 / 1024.0);
}
