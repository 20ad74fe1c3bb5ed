//! Strokes through the scan converter: the outline polygons filled NonZero by
//! `polygon_spans` (point membership) and `polygon_coverage` (exact area), checked against
//! closed forms and the Minkowski-sum definition of a round stroke.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    polygon_coverage, polygon_spans, Dash, FillRule, LineCap, LineJoin, Path, Polyline, Rect,
    Stroke,
};
use std::f64::consts::PI;

/// Snapping moves a vertex by at most √2/512 px.
const SNAP: f64 = 0.0028;

fn dist_seg(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let l2 = d[0] * d[0] + d[1] * d[1];
    let t = if l2 == 0.0 {
        0.0
    } else {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / l2).clamp(0.0, 1.0)
    };
    (p[0] - a[0] - t * d[0]).hypot(p[1] - a[1] - t * d[1])
}

fn stroke(w: f64, cap: LineCap, join: LineJoin) -> Stroke {
    Stroke {
        width: w,
        cap,
        join,
        dash: None,
    }
}

fn total(cov: &[f32]) -> f64 {
    cov.iter().map(|&c| c as f64).sum()
}

/// A pixel centre is inside a round-capped, round-joined stroke iff its distance to the
/// polyline is ≤ w/2 (up to the flattening tolerance and the 1/256 snap).
#[test]
fn round_stroke_pixels_match_the_distance_oracle() {
    let mut rng = Pcg64::seed_from_u64(0x0dd_57a0);
    let tol = 0.05;
    let clip = Rect::new(-8, -8, 48, 48);
    for case in 0..80 {
        let w = rng.gen_range(0.5..9.0);
        let n = rng.gen_range(2..9);
        let mut pts: Vec<[f64; 2]> = (0..n)
            .map(|_| [rng.gen_range(0.0..40.0), rng.gen_range(0.0..40.0)])
            .collect();
        if case % 4 == 0 {
            let (a, b) = (pts[0], pts[1]);
            pts.splice(1..1, [b, a, a]); // a 180° turn and a repeated point
        }
        let closed = case % 3 == 0;
        let line = Polyline {
            points: pts.clone(),
            closed,
        };
        let contours = stroke(w, LineCap::Round, LineJoin::Round)
            .outline_polylines(&[line], tol)
            .unwrap();
        let spans = polygon_spans(&contours, FillRule::NonZero, clip).unwrap();
        let mut inside = vec![false; (clip.width() * clip.height()) as usize];
        for s in &spans {
            for x in s.x0..s.x1 {
                inside[((s.y - clip.y0) as i64 * clip.width() + (x - clip.x0) as i64) as usize] =
                    true;
            }
        }
        let mut segs: Vec<_> = pts.windows(2).map(|s| (s[0], s[1])).collect();
        if closed {
            segs.push((pts[pts.len() - 1], pts[0]));
        }
        let h = w / 2.0;
        for y in clip.y0..clip.y1 {
            for x in clip.x0..clip.x1 {
                let p = [x as f64, y as f64];
                let d = segs
                    .iter()
                    .map(|&(a, b)| dist_seg(p, a, b))
                    .fold(f64::INFINITY, f64::min);
                let got =
                    inside[((y - clip.y0) as i64 * clip.width() + (x - clip.x0) as i64) as usize];
                if d < h - tol - SNAP {
                    assert!(
                        got,
                        "case {case}: ({x},{y}) at distance {d} < {h} not filled"
                    );
                } else if d > h + SNAP {
                    assert!(!got, "case {case}: ({x},{y}) at distance {d} > {h} filled");
                }
            }
        }
    }
}

/// Exact-area coverage of single segments against w·L, w·L + w², w·L + πw²/4.
#[test]
fn segment_stroke_areas() {
    let (w, len) = (3.0, 40.0);
    let (a, b) = ([4.25, 6.5], [4.25 + len * 0.6, 6.5 + len * 0.8]);
    let mut p = Path::new();
    p.move_to(a[0], a[1]).line_to(b[0], b[1]);
    let clip = Rect::new(-10, -10, 50, 50);
    let tol = 0.01;
    let area = |cap| {
        let c = stroke(w, cap, LineJoin::Miter(4.0))
            .outline(&p, tol)
            .unwrap();
        total(&polygon_coverage(&c, FillRule::NonZero, clip).unwrap())
    };
    // Snapping moves each of the ≤ 100 outline vertices by ≤ SNAP: area error ≤ perimeter·SNAP.
    let perim = 2.0 * (len + 2.0 * w);
    assert!((area(LineCap::Butt) - w * len).abs() < perim * SNAP);
    assert!((area(LineCap::Square) - (w * len + w * w)).abs() < perim * SNAP);
    let round = area(LineCap::Round);
    let exact = w * len + PI * w * w / 4.0;
    assert!(
        round < exact + perim * SNAP && round > exact - tol * PI * w - perim * SNAP,
        "{round} vs {exact}"
    );
}

/// A closed square stroked with miter joins: the frame (L+w)² − (L−w)² = 4Lw, counted once
/// where the per-segment pieces overlap (exact NonZero area of a self-overlapping outline).
#[test]
fn closed_square_frame_area_is_exact() {
    let (l, w) = (10.0, 2.0);
    let p = Path::rect(3.0, 3.0, l, l);
    let c = stroke(w, LineCap::Butt, LineJoin::Miter(4.0))
        .outline(&p, 0.1)
        .unwrap();
    let cov = polygon_coverage(&c, FillRule::NonZero, Rect::new(0, 0, 20, 20)).unwrap();
    assert!((total(&cov) - 4.0 * l * w).abs() < 1e-3, "{}", total(&cov));
    // Bevel joins cut a right triangle of legs w/2 off each outer corner.
    let c = stroke(w, LineCap::Butt, LineJoin::Bevel)
        .outline(&p, 0.1)
        .unwrap();
    let cov = polygon_coverage(&c, FillRule::NonZero, Rect::new(0, 0, 20, 20)).unwrap();
    let want = 4.0 * l * w - 4.0 * (w / 2.0) * (w / 2.0) / 2.0;
    assert!(
        (total(&cov) - want).abs() < 1e-3,
        "{} vs {want}",
        total(&cov)
    );
}

/// Dashes: the painted area of a dashed horizontal line with butt caps is w × the "on"
/// length.
#[test]
fn dashed_line_area() {
    let mut p = Path::new();
    p.move_to(0.5, 5.0).line_to(100.5, 5.0);
    let mut s = stroke(2.0, LineCap::Butt, LineJoin::Miter(4.0));
    s.dash = Some(Dash::new(vec![6.0, 4.0, 1.0, 2.0], 3.0));
    let c = s.outline(&p, 0.1).unwrap();
    let cov = polygon_coverage(&c, FillRule::NonZero, Rect::new(-5, 0, 110, 10)).unwrap();
    // Pattern period 13 starting 3 in: on [0,3) then every 13: [7,8) [13,19) [20,21) ...
    let mut on = 0.0;
    for k in 0..1000 {
        let s = k as f64 / 10.0 + 0.05; // sample the pattern at 0.1 steps (all edges are on it)
        let ph = (s + 3.0) % 13.0;
        if ph < 6.0 || (10.0..11.0).contains(&ph) {
            on += 0.1;
        }
    }
    assert!(
        (total(&cov) - 2.0 * on).abs() < 1e-3,
        "{} vs {}",
        total(&cov),
        2.0 * on
    );
}
