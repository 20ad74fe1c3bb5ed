//! Fuzz `polygon_spans`: arbitrary contours (NaN, ∞, huge, grid ties), both rules, small
//! and extreme clips. No panic (overflow checks on); every span non-empty, inside the clip,
//! sorted and maximal; errors only for non-finite or out-of-range vertices.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{polygon_spans, RasterError};

#[path = "fill_input.rs"]
mod fill_input;

fuzz_target!(|data: &[u8]| {
    let Some(inp) = fill_input::decode(data) else {
        return;
    };
    let bad = inp
        .contours
        .iter()
        .flatten()
        .any(|p| !p[0].is_finite() || !p[1].is_finite());
    match polygon_spans(&inp.contours, inp.rule, inp.clip) {
        Ok(spans) => {
            assert!(!bad);
            for (i, s) in spans.iter().enumerate() {
                assert!(s.x0 < s.x1);
                assert!(s.y >= inp.clip.y0 && s.y < inp.clip.y1);
                assert!(s.x0 >= inp.clip.x0 && s.x1 <= inp.clip.x1);
                if i > 0 {
                    let p = spans[i - 1];
                    assert!((p.y, p.x1) < (s.y, s.x0));
                }
            }
        }
        Err(RasterError::NonFinite(_)) => assert!(bad),
        Err(RasterError::OutOfRange(_)) => {}
        Err(e) => panic!("unexpected error {e}"),
    }
});
