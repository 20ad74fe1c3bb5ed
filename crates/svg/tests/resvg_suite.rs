//! The resvg test suite (29 tests: `basic/` shapes, painting, structure, and the
//! `with-path-underlay/` simple cases). Each test is rendered at its reference PNG's size;
//! both images are composited over white; a pixel is "off" when its largest channel
//! difference exceeds 8/255. Target: every test within 1% of its pixels, in exact-area mode
//! and in 4×4 supersampling. No test is excluded: the selected tests use only shapes, solid
//! fills and strokes, opacity, transforms and viewBox, all of which are supported.
//!
//! Run with `--nocapture` to see the per-test table.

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
