//! `ScanlineFiller::for_each_run`, the unmerged run stream that the opaque aliased painter
//! stores from: its runs must be non-empty, inside the clip, sorted and disjoint, their
//! union exactly the oracle's inside pixels (exact rational point-in-polygon on the snapped
//! vertices), and merging the runs that touch must give `polygon_spans` span for span.
//! Polygons: random many-edge multi-contour polygons with 1/256 ties and coarse-grid
//! crossings, stars (re-sorts on most rows), tiny polygons (a few rows, every row merges and
//! retires), and clips that drop edges on either side (odd crossing counts).

mod fill_oracle;

use fill_oracle::{assert_mask_matches_oracle, cutting_clips, random_contours, tie_coord};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_spans, FillRule, Rect, ScanlineFiller, Span};

/// Checks the run stream of `contours` against the oracle and against `polygon_spans`.
#[track_caller]
fn check(filler: &mut ScanlineFiller, contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) {
    let mut runs: Vec<Span> = Vec::new();
    filler
        .for_each_run(contours, rule, clip, |y, x0, x1| {
            runs.push(Span { y, x0, x1 })
        })
        .unwrap();
    let w = clip.width() as usize;
    let mut mask = vec![false; w * clip.height() as usize];
    for (i, s) in runs.iter().enumerate() {
        assert!(s.x0 < s.x1, "empty run {s:?}");
        assert!(
            s.y >= clip.y0 && s.y < clip.y1 && s.x0 >= clip.x0 && s.x1 <= clip.x1,
            "{s:?} outside {clip:?}"
        );
        if i > 0 {
            let p = runs[i - 1];
            assert!(
                (p.y, p.x1) <= (s.y, s.x0),
                "runs {p:?} and {s:?} overlap or are unsorted"
            );
        }
        for x in s.x0..s.x1 {
            mask[(s.y - clip.y0) as usize * w + (x - clip.x0) as usize] = true;
        }
    }
    assert_mask_matches_oracle(&mask, contours, rule, clip);
    // Merging touching runs gives the maximal spans.
    let mut merged: Vec<Span> = Vec::new();
    for s in runs {
        match merged.last_mut() {
            Some(p) if p.y == s.y && p.x1 == s.x0 => p.x1 = s.x1,
            _ => merged.push(s),
        }
    }
    assert_eq!(merged, polygon_spans(contours, rule, clip).unwrap());
}

#[test]
fn random_polygons_runs_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(23);
    // One filler for every case: reuse across polygons, rules and clips must not leak state.
    let mut filler = ScanlineFiller::new();
    for _ in 0..80 {
        let contours = random_contours(&mut rng, 3..=40);
        for clip in cutting_clips(&mut rng) {
            for rule in [FillRule::EvenOdd, FillRule::NonZero] {
                check(&mut filler, &contours, rule, clip);
            }
        }
    }
}

/// Polygons a few pixels across (the 8×8 bench's regime): every row merges a bucket or
/// retires an edge, and the NonZero boundaries change on most rows.
#[test]
fn tiny_polygons_runs_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(29);
    let mut filler = ScanlineFiller::new();
    for _ in 0..2000 {
        let n = rng.gen_range(3..=12);
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                [
                    tie_coord(&mut rng, -1.0, 9.0),
                    tie_coord(&mut rng, -1.0, 9.0),
                ]
            })
            .collect();
        let contours = vec![c];
        for rule in [FillRule::EvenOdd, FillRule::NonZero] {
            check(&mut filler, &contours, rule, Rect::new(-2, -2, 11, 11));
            check(&mut filler, &contours, rule, Rect::new(1, 2, 6, 7));
        }
    }
}

/// Stars: every edge crosses many others, so the list is re-sorted on most rows, and the
/// NonZero boundaries are a subset of the edges.
#[test]
fn stars_runs_match_oracle() {
    let mut filler = ScanlineFiller::new();
    for (n, k) in [(5usize, 2usize), (7, 3), (11, 4), (17, 8), (31, 13)] {
        let c: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = (i * k) as f64 * std::f64::consts::TAU / n as f64;
                [40.0 + 37.3 * t.cos(), 40.0 + 36.1 * t.sin()]
            })
            .collect();
        for rule in [FillRule::EvenOdd, FillRule::NonZero] {
            check(
                &mut filler,
                std::slice::from_ref(&c),
                rule,
                Rect::new(0, 0, 80, 80),
            );
            check(
                &mut filler,
                std::slice::from_ref(&c),
                rule,
                Rect::new(20, 10, 50, 70),
            );
        }
    }
}

/// Vertices on the clip's left and right sides, and 1/256 px inside or beyond them: the
/// run stream skips its clipping exactly when every vertex lies in the clip's columns
/// (crossings then lie in `[x0, x1]`); beyond the right side by one grid unit, or a whole
/// pixel left of the left side, must take the clipped path.
#[test]
fn vertices_on_and_beyond_the_clip_sides_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(37);
    let mut filler = ScanlineFiller::new();
    let clip = Rect::new(3, 2, 29, 30);
    let u = 1.0 / 256.0;
    let (l, r) = (clip.x0 as f64, clip.x1 as f64);
    let xs = [
        l,
        r,
        l + u,
        r - u,
        l - u,
        r + u,
        r - 0.5,
        l + 0.5,
        r + 0.5 * u,
        l - 0.5 * u,
        l - 1.0,
        l - 1.0 + u,
    ];
    for case in 0..3000 {
        let n = rng.gen_range(3..=9);
        // Mostly inside-or-on, so that the unclipped path is taken often; now and then one
        // vertex just beyond a side.
        let beyond = case % 3 == 0;
        let c: Vec<[f64; 2]> = (0..n)
            .map(|_| {
                let x = match rng.gen_range(0..3) {
                    0 => xs[rng.gen_range(0..if beyond { xs.len() } else { 4 })],
                    1 => xs[rng.gen_range(0..2)],
                    _ => tie_coord(&mut rng, l, r),
                };
                [x, tie_coord(&mut rng, 0.0, 32.0)]
            })
            .collect();
        let contours = vec![c];
        for rule in [FillRule::EvenOdd, FillRule::NonZero] {
            check(&mut filler, &contours, rule, clip);
        }
    }
}
