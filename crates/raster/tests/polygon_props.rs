//! proptest invariants of the polygon fill and coverage.

use proptest::prelude::*;
use scanray_raster::{polygon_coverage, polygon_spans, polygon_supersample, FillRule, Rect};

fn coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        (-12i32..24).prop_map(|v| v as f64),
        (-24i32..48).prop_map(|v| v as f64 / 2.0),
        -12.0f64..24.0,
        (-1e9f64..1e9),
    ]
}

fn contours() -> impl Strategy<Value = Vec<Vec<[f64; 2]>>> {
    prop::collection::vec(prop::collection::vec([coord(), coord()], 0..8), 0..3)
}

fn rule() -> impl Strategy<Value = FillRule> {
    prop_oneof![Just(FillRule::NonZero), Just(FillRule::EvenOdd)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    #[test]
    fn spans_are_sorted_maximal_and_in_clip(c in contours(), r in rule(), x0 in -5i32..5, y0 in -5i32..5) {
        let clip = Rect::new(x0, y0, x0 + 16, y0 + 12);
        let spans = polygon_spans(&c, r, clip).unwrap();
        for w in spans.windows(2) {
            prop_assert!((w[0].y, w[0].x1) < (w[1].y, w[1].x0));
        }
        for s in &spans {
            prop_assert!(s.x0 < s.x1 && clip.contains((s.x0, s.y).into()) && s.x1 <= clip.x1);
        }
    }

    #[test]
    fn translation_by_whole_pixels_translates_spans(c in contours(), r in rule(), dx in -3i32..3, dy in -3i32..3) {
        let clip = Rect::new(0, 0, 12, 12);
        let moved: Vec<Vec<[f64; 2]>> = c.iter().map(|k| k.iter().map(|p| [p[0] + dx as f64, p[1] + dy as f64]).collect()).collect();
        let a = polygon_spans(&c, r, clip).unwrap();
        let b = polygon_spans(&moved, r, Rect::new(dx, dy, 12 + dx, 12 + dy)).unwrap();
        // Only compare when the translation is exact in f64 (small coordinates).
        if c.iter().flatten().all(|p| p[0].abs() < 1e6 && p[1].abs() < 1e6) {
            let shifted: Vec<_> = a.iter().map(|s| (s.y + dy, s.x0 + dx, s.x1 + dx)).collect();
            let got: Vec<_> = b.iter().map(|s| (s.y, s.x0, s.x1)).collect();
            prop_assert_eq!(shifted, got);
        }
    }

    #[test]
    fn coverage_is_in_unit_interval_and_reversal_invariant(c in contours(), r in rule()) {
        let clip = Rect::new(-2, -2, 14, 14);
        let a = polygon_coverage(&c, r, clip).unwrap();
        prop_assert!(a.iter().all(|&v| (0.0..=1.0).contains(&v)));
        let rev: Vec<Vec<[f64; 2]>> = c.iter().map(|k| k.iter().rev().copied().collect()).collect();
        let b = polygon_coverage(&rev, r, clip).unwrap();
        for (x, y) in a.iter().zip(&b) {
            prop_assert!((x - y).abs() < 1e-4);
        }
    }

    #[test]
    fn supersampling_converges_to_coverage(c in contours(), r in rule()) {
        // Only small coordinates: the bound below assumes a bounded boundary length.
        prop_assume!(c.iter().flatten().all(|p| p[0].abs() < 100.0 && p[1].abs() < 100.0));
        let clip = Rect::new(0, 0, 10, 10);
        let exact = polygon_coverage(&c, r, clip).unwrap();
        let ss = polygon_supersample(&c, r, clip, 16).unwrap();
        let te: f64 = exact.iter().map(|&v| v as f64).sum();
        let ts: f64 = ss.iter().map(|&v| v as f64).sum();
        // Total over the clip: the sampling error is at most about boundary length / 16.
        let perim: f64 = c.iter().filter(|k| k.len() >= 3).map(|k| (0..k.len()).map(|i| {
            let (p, q) = (k[i], k[(i + 1) % k.len()]);
            ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
        }).sum::<f64>()).sum();
        prop_assert!((te - ts).abs() <= perim / 16.0 * 1.5 + 0.5, "{} vs {}", te, ts);
    }

    #[test]
    fn supersample_one_is_the_aliased_fill(c in contours(), r in rule()) {
        let clip = Rect::new(-1, -1, 11, 11);
        let ss = polygon_supersample(&c, r, clip, 1).unwrap();
        let mut m = vec![0.0f32; 144];
        for s in polygon_spans(&c, r, clip).unwrap() {
            for x in s.x0..s.x1 {
                m[((s.y + 1) * 12 + x + 1) as usize] = 1.0;
            }
        }
        prop_assert_eq!(ss, m);
    }
}
