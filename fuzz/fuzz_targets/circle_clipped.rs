//! Fuzz `circle_points_clipped` and `disk_spans_clipped`: any i32 centre, any u32 radius,
//! any clip. No panic (overflow checks are on under cargo-fuzz), every point inside the clip,
//! every span inside the clip and non-empty.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{circle_points_clipped, disk_spans_clipped, Rect};

fuzz_target!(|v: ([i32; 6], u32)| {
    let ([cx, cy, x0, y0, x1, y1], r) = v;
    let clip = Rect::new(x0, y0, x1, y1);
    for p in circle_points_clipped((cx, cy), r, clip).take(1 << 14) {
        assert!(clip.contains(p), "{p:?} outside {clip:?}");
    }
    for s in disk_spans_clipped((cx, cy), r, clip).take(1 << 12) {
        assert!(
            s.x0 < s.x1 && s.x0 >= clip.x0 && s.x1 <= clip.x1,
            "{s:?} {clip:?}"
        );
        assert!(s.y >= clip.y0 && s.y < clip.y1);
    }
});
