//! Fuzz `polygon_coverage`: arbitrary contours, both rules, small clips. No panic; the mask
//! has the clip's size and every value is in [0, 1]; a polygon and its reversal agree.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{polygon_coverage, RasterError, Rect};

#[path = "fill_input.rs"]
mod fill_input;

fuzz_target!(|data: &[u8]| {
    let Some(mut inp) = fill_input::decode(data) else {
        return;
    };
    if inp.clip.width() > 64 {
        inp.clip = Rect::new(0, inp.clip.y0, 64, inp.clip.y1);
    }
    let bad = inp
        .contours
        .iter()
        .flatten()
        .any(|p| !p[0].is_finite() || !p[1].is_finite());
    match polygon_coverage(&inp.contours, inp.rule, inp.clip) {
        Ok(cov) => {
            assert!(!bad);
            assert_eq!(cov.len() as i64, inp.clip.width() * inp.clip.height());
            assert!(cov.iter().all(|v| (0.0..=1.0).contains(v)), "{cov:?}");
            let rev: Vec<Vec<[f64; 2]>> = inp
                .contours
                .iter()
                .map(|c| c.iter().rev().copied().collect())
                .collect();
            let r = polygon_coverage(&rev, inp.rule, inp.clip).unwrap();
            for (a, b) in cov.iter().zip(&r) {
                assert!((a - b).abs() < 1e-3, "{a} vs {b}");
            }
        }
        Err(RasterError::NonFinite(_)) => assert!(bad),
        Err(RasterError::OutOfRange(_)) => {}
        Err(e) => panic!("unexpected error {e}"),
    }
});
