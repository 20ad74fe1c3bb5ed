//! Fills whose active edge lists hold tens of thousands of edges per scanline: a
//! 100 000-point random polyline stroked with round joins (about 66 000 outline edges cross
//! every row of its 512² canvas) draws with every antialiasing mode, writing its PNG; exact
//! coverage takes the row path (its overlapping pieces certify the stroke's interior) and
//! needs no fallback to supersampling.

use crate::harness::{only, put, run, scratch};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// The SVG of `bench/hostile_fill.py`'s stroke: `n` random points in the 512² box,
/// stroke-width 3, round joins.
fn round_stroke(n: usize) -> String {
    let mut rng = Pcg64::seed_from_u64(16);
    let pts: Vec<String> = (0..n)
        .map(|_| {
            format!(
                "{:.3},{:.3}",
                rng.gen_range(0.0..512.0),
                rng.gen_range(0.0..512.0)
            )
        })
        .collect();
    format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="512" height="512"><polyline points="{}" fill="none" stroke="black" stroke-width="3" stroke-linejoin="round"/></svg>"#,
        pts.join(" ")
    )
}

/// A decodable 512² PNG.
fn assert_png(path: &std::path::Path) {
    let bytes = std::fs::read(path).unwrap();
    let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
    let reader = decoder.read_info().expect("a PNG");
    let info = reader.info();
    assert_eq!((info.width, info.height), (512, 512));
}

#[test]
fn a_100k_point_round_stroke_draws_in_every_mode() {
    let svg = round_stroke(100_000);
    for aa in ["none", "ssaa4", "exact"] {
        let dir = scratch(&format!("fill-round-stroke-{aa}"));
        put(&dir, "in.svg", &svg);
        let out = run(&dir, &["draw", "in.svg", "-o", "out.png", "--aa", aa]);
        assert_eq!(out.code, Some(0), "{aa}: {}", out.stderr);
        assert!(
            !out.stderr.contains("supersampling instead"),
            "{}",
            out.stderr
        );
        out.clean();
        only(&dir, &["in.svg", "out.png"]);
        assert_png(&dir.join("out.png"));
    }
}
