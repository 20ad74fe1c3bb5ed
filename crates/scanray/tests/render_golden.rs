//! Every `examples/scenes/*.toml` rendered small by the `scanray` binary and compared with
//! a golden PNG in `tests/golden/`.
//!
//! Tolerance: at least 99.9% of pixels within 2/255 in every channel of the golden, and the
//! mean absolute difference under 0.5/255 per channel. (The render is deterministic on one
//! machine; the tolerance absorbs libm `powf`/`sqrt` rounding differences elsewhere.)
//! Re-bless with `UPDATE_GOLDEN=1 cargo test -p scanray --test render_golden`.

mod common;

/// Scene, width, height (small, same aspect as the file's own).
const CASES: &[(&str, u32, u32)] = &[
    ("demo", 160, 120),
    ("cornell", 128, 128),
    ("glass_mirror", 160, 120),
    ("polygons", 160, 120),
    ("mirrors", 160, 120),
];

#[test]
fn every_example_scene_has_a_golden_and_matches_it() {
    common::golden::check_goldens("examples/scenes", CASES, "", "render_golden");
}
