//! The active-edge sweep on polygons large enough to exercise it: many edges active at
//! once, buckets merged into a long list, edges crossing (re-sorts) and retiring on the same
//! rows, odd edge counts from edges dropped right of the clip, and edges left of the clip
//! turned vertical. Checked pixel by pixel against the exact rational point-in-polygon
//! oracle on the snapped vertices, and span by span for maximality.

mod fill_oracle;

use fill_oracle::{assert_spans_match_oracle, cutting_clips, random_contours};
use rand::SeedableRng;
use rand_pcg::Pcg64;
use scanray_raster::{polygon_spans, FillRule, Rect, Span};

fn check(contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) {
    let spans = polygon_spans(contours, rule, clip).unwrap();
    // Sorted by (y, x), non-empty, inside the clip, and maximal (two spans of a row never
    // touch).
    for s in &spans {
        assert!(s.x0 < s.x1 && s.x0 >= clip.x0 && s.x1 <= clip.x1);
        assert!(s.y >= clip.y0 && s.y < clip.y1);
    }
    for w in spans.windows(2) {
        let (a, b): (&Span, &Span) = (&w[0], &w[1]);
        assert!(a.y < b.y || (a.y == b.y && a.x1 < b.x0), "{a:?} then {b:?}");
    }
    assert_spans_match_oracle(&spans, contours, rule, clip);
}

#[test]
fn random_many_edge_polygons_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(11);
    for _ in 0..60 {
        let contours = random_contours(&mut rng, 10..=48);
        // The whole polygon, and clips that cut it on every side.
        for clip in cutting_clips(&mut rng) {
            for rule in [FillRule::EvenOdd, FillRule::NonZero] {
                check(&contours, rule, clip);
            }
        }
    }
}

/// Stars: every edge crosses many others, so the list is re-sorted on most rows.
#[test]
fn stars_with_many_crossings_match_oracle() {
    for (n, k) in [(7usize, 3usize), (11, 4), (17, 8), (31, 13)] {
        let c: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = (i * k) as f64 * std::f64::consts::TAU / n as f64;
                [40.0 + 37.3 * t.cos(), 40.0 + 36.1 * t.sin()]
            })
            .collect();
        for rule in [FillRule::EvenOdd, FillRule::NonZero] {
            check(std::slice::from_ref(&c), rule, Rect::new(0, 0, 80, 80));
            check(std::slice::from_ref(&c), rule, Rect::new(20, 10, 50, 70));
        }
    }
}

/// Flat contours (all vertices on one row) cover no row and do not widen the sweep: two of
/// them a billion pixels apart, with a small triangle, over the full `i32` clip, give just
/// the triangle's spans, immediately.
#[test]
fn flat_contours_do_not_widen_the_sweep() {
    let tri = vec![[0.0, 0.0], [6.0, 0.0], [0.0, 6.0]];
    let contours = vec![
        vec![[-1e9, -1e9], [1e9, -1e9], [0.0, -1e9]],
        tri.clone(),
        vec![[-1e9, 1e9], [5.0, 1e9], [1e9, 1e9]],
    ];
    let clip = Rect::new(i32::MIN, i32::MIN, i32::MAX, i32::MAX);
    for rule in [FillRule::EvenOdd, FillRule::NonZero] {
        let got = polygon_spans(&contours, rule, clip).unwrap();
        let want = polygon_spans(std::slice::from_ref(&tri), rule, clip).unwrap();
        assert_eq!(got, want);
        assert_eq!(got.len(), 6);
    }
}
