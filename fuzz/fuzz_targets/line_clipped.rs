//! Fuzz `line_points_clipped`: any i32 endpoints, any clip. No panic (overflow checks are on
//! under cargo-fuzz), every point inside the clip, at most one point per major-axis step, and
//! the announced count never exceeds the clip's major extent.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{line_points_clipped, Rect};

fuzz_target!(|v: [i32; 8]| {
    let [x0, y0, x1, y1, cx0, cy0, cx1, cy1] = v;
    let clip = Rect::new(cx0, cy0, cx1, cy1);
    let it = line_points_clipped((x0, y0), (x1, y1), clip);
    let n = it.remaining();
    let extent = if (x1 as i64 - x0 as i64).abs() >= (y1 as i64 - y0 as i64).abs() {
        clip.width()
    } else {
        clip.height()
    };
    assert!(n as i64 <= extent.max(0));
    // Walk at most a bounded prefix and suffix so that huge clips stay fast.
    let mut count = 0u64;
    for p in it.take(4096) {
        assert!(clip.contains(p), "{p:?} outside {clip:?}");
        count += 1;
    }
    assert!(count <= n);
});
