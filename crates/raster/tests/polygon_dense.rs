//! The dense row path of the aliased and supersampled fill (winding prefix sums over the
//! columns, no sort) against the sorted active edge list: forced on every row through the
//! filler's hidden switch, the same spans, runs and supersampled masks bit for bit, and
//! both equal to the exact rational point-in-polygon oracle. Exhaustive on small lattices
//! (degenerate and horizontal edges, vertices on pixel centres, edges through centres, 1/256
//! ties, vertices left and right of the clip), seeded random scribbles (both rules, n = 1,
//! 2, 4, `i32` and `i64` lanes), and the per-row choice on inputs where it picks each path.

mod fill_oracle;

use fill_oracle::{assert_spans_match_oracle, spans_mask, tie_coord};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    polygon_supersample_path, Antialias, BlendSpace, Canvas, FillRule, PolygonPainter, Rect, Rgba8,
    ScanlineFiller, Span,
};

type Contours = Vec<Vec<[f64; 2]>>;

/// The spans of a filler fixed to one row path (`Some(true)` dense, `Some(false)` sorted,
/// `None` chosen), checking that the row form gives the same spans and that the run form
/// (runs need not be maximal) covers exactly the same pixels, disjoint and sorted.
fn spans(path: Option<bool>, c: &Contours, rule: FillRule, clip: Rect) -> Vec<Span> {
    let mut f = ScanlineFiller::new();
    f.force_path(path);
    let mut out = Vec::new();
    f.for_each_span(c, rule, clip, |s| out.push(s)).unwrap();
    let mut rows = Vec::new();
    f.for_each_row(c, rule, clip, |_, r| rows.extend_from_slice(r))
        .unwrap();
    assert_eq!(rows, out, "rows and spans differ ({path:?}): {c:?}");
    let mut runs: Vec<Span> = Vec::new();
    f.for_each_run(c, rule, clip, |y, x0, x1| {
        if let Some(p) = runs.last() {
            assert!((p.y, p.x1) <= (y, x0), "runs unsorted or overlapping");
        }
        runs.push(Span { y, x0, x1 });
    })
    .unwrap();
    // Merge touching runs into spans: then they must be the spans.
    let mut merged: Vec<Span> = Vec::new();
    for r in runs {
        assert!(r.x0 < r.x1 && r.x0 >= clip.x0 && r.x1 <= clip.x1);
        match merged.last_mut() {
            Some(p) if p.y == r.y && p.x1 == r.x0 => p.x1 = r.x1,
            _ => merged.push(r),
        }
    }
    assert_eq!(merged, out, "runs and spans differ ({path:?}): {c:?}");
    out
}

/// Dense and sorted spans equal (and equal to the chosen path's), and the oracle's.
#[track_caller]
fn check_spans(c: &Contours, rule: FillRule, clip: Rect) {
    let dense = spans(Some(true), c, rule, clip);
    let sorted = spans(Some(false), c, rule, clip);
    assert_eq!(dense, sorted, "{rule:?} {clip:?}: {c:?}");
    assert_eq!(spans(None, c, rule, clip), sorted, "chosen path: {c:?}");
    assert_spans_match_oracle(&dense, c, rule, clip);
}

/// Supersampled masks by both paths (and the chosen one) bit for bit equal; with
/// `oracle`, also equal to the sample-point oracle.
#[track_caller]
fn check_supersample(c: &Contours, rule: FillRule, clip: Rect, n: u8, oracle: bool) {
    let dense = polygon_supersample_path(c, rule, clip, n, Some(true)).unwrap();
    let sorted = polygon_supersample_path(c, rule, clip, n, Some(false)).unwrap();
    let bits = |v: &[f32]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&dense), bits(&sorted), "n={n} {rule:?}: {c:?}");
    let chosen = polygon_supersample_path(c, rule, clip, n, None).unwrap();
    assert_eq!(
        bits(&chosen),
        bits(&sorted),
        "chosen, n={n} {rule:?}: {c:?}"
    );
    if oracle {
        assert_eq!(
            dense,
            fill_oracle::supersampled(c, rule, clip, n as i64),
            "oracle, n={n} {rule:?}: {c:?}"
        );
    }
}

const RULES: [FillRule; 2] = [FillRule::NonZero, FillRule::EvenOdd];

/// Every triangle on a 4×4 lattice whose coordinates are left of the clip, on a pixel
/// centre, on a pixel edge and just off a 1/256 tie right of the clip: degenerate
/// (collinear, repeated) and horizontal edges included; spans and n = 2, 4 masks.
#[test]
fn exhaustive_lattice_triangles() {
    let coords = [-1.0, 0.0, 1.5, 3.0 + 0.5 / 256.0];
    let pts: Vec<[f64; 2]> = coords
        .iter()
        .flat_map(|&x| coords.iter().map(move |&y| [x, y]))
        .collect();
    let clip = Rect::new(0, -1, 3, 4);
    let mut n = 0;
    for a in &pts {
        for b in &pts {
            for c in &pts {
                let poly = vec![vec![*a, *b, *c]];
                for rule in RULES {
                    check_spans(&poly, rule, clip);
                    for k in [2, 4] {
                        check_supersample(&poly, rule, clip, k, true);
                    }
                    n += 1;
                }
            }
        }
    }
    assert_eq!(n, 2 * 16usize.pow(3));
}

/// Every quadrilateral (simple, bow-tie, degenerate, with horizontal edges) on a 3×3
/// lattice of pixel centres and pixel edges; spans and n = 2 masks.
#[test]
fn exhaustive_lattice_quads() {
    let clip = Rect::new(-1, -1, 4, 4);
    let mut n = 0;
    for poly in fill_oracle::lattice_quads(&[0.0, 1.5, 3.0]) {
        for rule in RULES {
            check_spans(&poly, rule, clip);
            check_supersample(&poly, rule, clip, 2, true);
            n += 1;
        }
    }
    assert_eq!(n, 2 * 9usize.pow(4));
}

/// A random scribble of `n` points with lattice and 1/256 ties in `[lo, hi)²`, as one or
/// more contours.
fn scribble(rng: &mut Pcg64, contours: usize, n: usize, lo: f64, hi: f64) -> Contours {
    (0..contours)
        .map(|_| {
            (0..n)
                .map(|_| [tie_coord(rng, lo, hi), tie_coord(rng, lo, hi)])
                .collect()
        })
        .collect()
}

/// Seeded random scribbles, tens to hundreds of edges per row (so that the chosen path
/// takes dense rows too), clips inside and around them: spans against the oracle, and
/// n = 1, 2, 4 masks (the oracle for the smaller ones).
#[test]
fn random_scribbles_match_sorted_path_and_oracle() {
    let mut rng = Pcg64::seed_from_u64(1616);
    for case in 0..60 {
        let pts = rng.gen_range(20..300);
        let k = rng.gen_range(1..=3);
        let c = scribble(&mut rng, k, pts, -4.0, 44.0);
        let clip = match case % 3 {
            0 => Rect::new(-6, -6, 46, 46),
            1 => Rect::new(3, 5, 30, 37),
            _ => Rect::new(rng.gen_range(-8..20), rng.gen_range(-8..20), 41, 47),
        };
        for rule in RULES {
            check_spans(&c, rule, clip);
            for n in [1, 2, 4] {
                check_supersample(&c, rule, clip, n, pts < 60);
            }
        }
    }
}

/// Coordinates of ±1e9 (the `i64` lanes) and a scribble far outside the clip on the left
/// (every edge clamped to the clip's left side): the same spans by both paths.
#[test]
fn huge_and_clamped_scribbles() {
    let mut rng = Pcg64::seed_from_u64(77);
    for _ in 0..20 {
        let mut c = scribble(&mut rng, 1, 120, -10.0, 50.0);
        c[0].push([-1e9, 20.0]);
        c[0].push([1e9, 30.5]);
        for rule in RULES {
            check_spans(&c, rule, Rect::new(-5, -5, 55, 55));
        }
        let left: Contours = vec![c[0].iter().map(|p| [p[0] - 500.0, p[1]]).collect()];
        for rule in RULES {
            check_spans(&left, rule, Rect::new(-5, -5, 55, 55));
        }
    }
}

/// The per-row choice: a 2000-point scribble over a 256² clip takes dense rows and a
/// triangle over a 20 000-pixel-wide clip takes none, each with the sorted path's spans;
/// the painter's aliased fill (runs into pixel stores) is byte-identical to storing the
/// sorted path's spans.
#[test]
fn the_choice_takes_each_path_where_it_is_cheap() {
    let mut rng = Pcg64::seed_from_u64(2000);
    let heavy: Contours = vec![(0..2000)
        .map(|_| [rng.gen_range(0.0..256.0), rng.gen_range(0.0..256.0)])
        .collect()];
    let clip = Rect::new(0, 0, 256, 256);
    for rule in RULES {
        let mut f = ScanlineFiller::new();
        let mut got = Vec::new();
        f.for_each_span(&heavy, rule, clip, |s| got.push(s))
            .unwrap();
        assert!(f.dense_rows() > 200, "{} dense rows", f.dense_rows());
        assert_eq!(got, spans(Some(false), &heavy, rule, clip));
        assert_spans_match_oracle(&got, &heavy, rule, clip);

        let mut canvas = Canvas::new(256, 256).unwrap();
        let color = Rgba8::rgb(30, 120, 220);
        PolygonPainter::new()
            .fill(
                &mut canvas,
                &heavy,
                rule,
                color,
                Antialias::None,
                BlendSpace::Srgb,
            )
            .unwrap();
        let mut want = Canvas::new(256, 256).unwrap();
        want.fill_spans(&spans(Some(false), &heavy, rule, clip), color);
        assert!(canvas.data() == want.data(), "painter differs, {rule:?}");
    }
    let tri: Contours = vec![vec![[0.0, 0.0], [20_000.0, 3.0], [5.0, 90.0]]];
    let wide = Rect::new(0, 0, 20_000, 100);
    let mut f = ScanlineFiller::new();
    let mut got = Vec::new();
    f.for_each_span(&tri, FillRule::NonZero, wide, |s| got.push(s))
        .unwrap();
    assert_eq!(f.dense_rows(), 0);
    assert_eq!(got, spans(Some(false), &tri, FillRule::NonZero, wide));
    let mask = spans_mask(&got, wide);
    assert!(mask.iter().any(|&b| b));
}
