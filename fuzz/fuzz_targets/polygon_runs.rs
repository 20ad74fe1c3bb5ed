//! Fuzz `ScanlineFiller::for_each_run` (the unmerged runs the opaque aliased painter stores):
//! arbitrary contours (NaN, ∞, huge, grid ties), both rules, small and full-width clips.
//! No panic (overflow checks on); the same error as `polygon_spans`; every run non-empty,
//! inside the clip, sorted and disjoint; merging the runs that touch gives exactly the spans
//! of `polygon_spans`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{polygon_spans, ScanlineFiller, Span};

#[path = "fill_input.rs"]
mod fill_input;

fuzz_target!(|data: &[u8]| {
    let Some(inp) = fill_input::decode(data) else {
        return;
    };
    let mut runs: Vec<Span> = Vec::new();
    let got = ScanlineFiller::new().for_each_run(&inp.contours, inp.rule, inp.clip, |y, x0, x1| {
        runs.push(Span { y, x0, x1 })
    });
    let want = polygon_spans(&inp.contours, inp.rule, inp.clip);
    match (got, want) {
        (Ok(()), Ok(spans)) => {
            for (i, s) in runs.iter().enumerate() {
                assert!(s.x0 < s.x1);
                assert!(s.y >= inp.clip.y0 && s.y < inp.clip.y1);
                assert!(s.x0 >= inp.clip.x0 && s.x1 <= inp.clip.x1);
                if i > 0 {
                    let p = runs[i - 1];
                    assert!((p.y, p.x1) <= (s.y, s.x0));
                }
            }
            let mut merged: Vec<Span> = Vec::new();
            for s in runs {
                match merged.last_mut() {
                    Some(p) if p.y == s.y && p.x1 == s.x0 => p.x1 = s.x1,
                    _ => merged.push(s),
                }
            }
            assert_eq!(merged, spans);
        }
        (Err(a), Err(b)) => assert_eq!(a.to_string(), b.to_string()),
        (a, b) => panic!("for_each_run {a:?}, polygon_spans {b:?}"),
    }
});
