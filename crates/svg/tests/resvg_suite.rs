//! The resvg test suite (29 tests: `basic/` shapes, painting, structure, and the
//! `with-path-underlay/` simple cases). Each test is rendered at its reference PNG's size;
//! both images are composited over white; a pixel is "off" when its largest channel
//! difference exceeds 8/255. Target: every test within 1% of its pixels, in exact-area mode
//! and in 4×4 supersampling. No test is excluded: the selected tests use only shapes, solid
//! fills and strokes, opacity, transforms and viewBox, all of which are supported.
//!
//! Run with `--nocapture` to see the per-test table. The table of the docs (exact, 4×4
//! supersampling and no antialiasing, with the worst test of each):
//! `cargo test --release -p scanray-svg --test resvg_suite -- --ignored --nocapture`.

mod common;

use scanray_raster::Antialias;

/// The tolerance: at most 1% of the pixels off.
const MAX_OFF: f64 = 0.01;

#[test]
fn every_resvg_test_is_within_one_percent() {
    let rows = common::run_suite(&[Antialias::Exact, Antialias::Supersample(4)]);
    assert_eq!(rows.len(), 29, "the suite has 29 tests");
    println!("{}", common::markdown(&rows, &["exact", "ssaa4"]));
    let bad: Vec<String> = rows
        .iter()
        .filter(|r| r.off.iter().any(|&f| f > MAX_OFF))
        .map(|r| format!("{} {:?}", r.name, r.off))
        .collect();
    assert!(bad.is_empty(), "tests over 1%: {bad:#?}");
    for r in &rows {
        assert!(r.warnings.is_empty(), "{}: {:?}", r.name, r.warnings);
    }
}

/// The comparison can fail: an empty canvas against a reference with green shapes is off
/// on many pixels.
#[test]
fn the_comparison_detects_a_wrong_render() {
    let root = common::suite_root();
    let png = root.join("basic/shapes/rect/rx-attribute-clamping.png");
    let (w, h, reference) = common::decode_png(&png);
    let blank = scanray_raster::Canvas::new(w, h).unwrap();
    assert!(common::fraction_off(&blank, &reference) > 0.2);
}

/// Prints the per-test table (markdown) in all three antialiasing modes, for the docs.
#[test]
#[ignore = "prints the docs table; run with --ignored --nocapture"]
fn resvg_table() {
    let rows = common::run_suite(&[Antialias::Exact, Antialias::Supersample(4), Antialias::None]);
    println!(
        "Fraction of pixels whose largest channel difference from the reference exceeds \
         {}/255 (both over white), at the reference size.\n",
        common::THRESHOLD
    );
    print!("{}", common::markdown(&rows, &["exact", "ssaa4", "none"]));
    let worst = |k: usize| rows.iter().map(|r| r.off[k]).fold(0.0, f64::max) * 100.0;
    println!(
        "\nWorst test: exact {:.3}%, ssaa4 {:.3}%, none {:.3}%.",
        worst(0),
        worst(1),
        worst(2)
    );
}
