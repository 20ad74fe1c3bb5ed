//! The two lane widths of the active edge list (`polygon::active_edges`): the sweep keeps
//! the DDA state in `i32` lanes when every snapped `|x|` is below 2^30 grid units and the
//! vertices' y extent is below 2^23 units, in `i64` lanes otherwise. Polygons just inside
//! and just beyond each bound (both rules, several contours, 1/256 ties) must fill exactly
//! the pixels of the exact rational point-in-polygon oracle on the snapped vertices, through
//! both `polygon_spans` (maximal spans) and `ScanlineFiller::for_each_run` (the runs the
//! opaque painter stores).

mod fill_oracle;

use fill_oracle::{assert_mask_matches_oracle, assert_spans_match_oracle};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_spans, FillRule, Rect, ScanlineFiller};

const RULES: [FillRule; 2] = [FillRule::NonZero, FillRule::EvenOdd];

/// The bounds, written out (not the crate's constants, so that a test of "just beyond"
/// still probes the same polygons if those constants move).
const LANE32_X: i64 = 1 << 30;
const LANE32_DY: i64 = 1 << 23;

/// Pixels of a grid coordinate (exact: a multiple of 1/256).
fn px(grid: i64) -> f64 {
    grid as f64 / 256.0
}

/// Checks the spans and the runs of `contours` against the oracle.
#[track_caller]
fn check(filler: &mut ScanlineFiller, contours: &[Vec<[f64; 2]>], rule: FillRule, clip: Rect) {
    let spans = polygon_spans(contours, rule, clip).unwrap();
    assert_spans_match_oracle(&spans, contours, rule, clip);
    let w = clip.width() as usize;
    let mut mask = vec![false; w * clip.height() as usize];
    filler
        .for_each_run(contours, rule, clip, |y, x0, x1| {
            assert!(x0 < x1 && clip.x0 <= x0 && x1 <= clip.x1 && clip.y0 <= y && y < clip.y1);
            for x in x0..x1 {
                let i = (y - clip.y0) as usize * w + (x - clip.x0) as usize;
                assert!(!mask[i], "pixel ({x}, {y}) stored twice");
                mask[i] = true;
            }
        })
        .unwrap();
    assert_mask_matches_oracle(&mask, contours, rule, clip);
}

/// A grid x near the clip columns: on the coarse half-pixel grid, a 1/256 tie, or anywhere.
fn near_x(rng: &mut Pcg64) -> i64 {
    match rng.gen_range(0..3) {
        0 => rng.gen_range(-40..100) * 128,
        1 => rng.gen_range(-40 * 256..100 * 256) | 128,
        _ => rng.gen_range(-40 * 256..100 * 256),
    }
}

/// Polygons `extent` grid units tall (top vertex at `top`, bottom at `top + extent`):
/// their long edges have `D = 256·dy` up to `256·extent`, and remainders near it. At
/// `extent = 2^23 − 1` they take the `i32` lanes (the largest `D` there, `2^31 − 256`); at
/// `2^23`, the `i64` lanes.
fn tall_polygons_match_oracle(extent: i64) {
    let mut rng = Pcg64::seed_from_u64(41 + extent as u64);
    let top = -(1i64 << 22);
    let bot = top + extent;
    let (r0, r1) = (top.div_euclid(256), (bot - 1).div_euclid(256));
    let clips = [
        Rect::new(-30, r0 as i32, 80, r0 as i32 + 40),
        Rect::new(-30, -20, 80, 20),
        Rect::new(-30, r1 as i32 - 39, 80, r1 as i32 + 1),
    ];
    let mut filler = ScanlineFiller::new();
    for _ in 0..30 {
        let contours: Vec<Vec<[f64; 2]>> = (0..rng.gen_range(1..=3))
            .map(|c| {
                let n = rng.gen_range(3..=7);
                let mut v: Vec<[f64; 2]> = (0..n)
                    .map(|_| {
                        let y = match rng.gen_range(0..3) {
                            0 => top,
                            1 => bot,
                            _ => rng.gen_range(top..=bot),
                        };
                        [px(near_x(&mut rng)), px(y)]
                    })
                    .collect();
                // The first contour spans the whole extent.
                if c == 0 {
                    v[0][1] = px(top);
                    v[1][1] = px(bot);
                }
                v
            })
            .collect();
        for rule in RULES {
            for clip in clips {
                check(&mut filler, &contours, rule, clip);
            }
        }
    }
}

#[test]
fn tall_polygons_just_inside_the_i32_bound_match_oracle() {
    tall_polygons_match_oracle(LANE32_DY - 1);
}

#[test]
fn tall_polygons_at_the_i32_bound_take_i64_and_match_oracle() {
    tall_polygons_match_oracle(LANE32_DY);
}

/// Polygons with vertices at `x = ±far` grid units: a flat edge from `(−far, 256·row)` to
/// `(far, 256·row + 1)` covers row `row` with `qs = 2·far` (`2^31 − 2` just inside the
/// `i32` bound, `2^31` at it), and edges from the far vertices into the clip step large
/// `q` and `qs` over many rows.
fn wide_polygons_match_oracle(far: i64) {
    let mut rng = Pcg64::seed_from_u64(57 + far as u64);
    let clips = [Rect::new(-30, -10, 80, 40), Rect::new(0, 0, 48, 30)];
    let mut filler = ScanlineFiller::new();
    for case in 0..60 {
        let row = rng.gen_range(-5..30i64);
        let y = |rng: &mut Pcg64| match rng.gen_range(0..3) {
            0 => rng.gen_range(-12..42) * 256,
            1 => rng.gen_range(-12 * 256..42 * 256) | 128,
            _ => rng.gen_range(-12 * 256..42 * 256),
        };
        let mut c0 = vec![[px(-far), px(256 * row)], [px(far), px(256 * row + 1)]];
        for _ in 0..rng.gen_range(1..=4) {
            let x = if rng.gen() {
                near_x(&mut rng)
            } else if rng.gen() {
                far
            } else {
                -far
            };
            c0.push([px(x), px(y(&mut rng))]);
        }
        if case % 2 == 1 {
            c0.reverse();
        }
        let mut contours = vec![c0];
        if rng.gen() {
            contours.push(
                (0..rng.gen_range(3..=5))
                    .map(|_| {
                        let x = if rng.gen_range(0..3) == 0 {
                            far
                        } else {
                            near_x(&mut rng)
                        };
                        [px(if rng.gen() { x } else { -x }), px(y(&mut rng))]
                    })
                    .collect(),
            );
        }
        for rule in RULES {
            for clip in clips {
                check(&mut filler, &contours, rule, clip);
            }
        }
    }
}

#[test]
fn wide_polygons_just_inside_the_i32_bound_match_oracle() {
    wide_polygons_match_oracle(LANE32_X - 1);
}

#[test]
fn wide_polygons_at_the_i32_bound_take_i64_and_match_oracle() {
    wide_polygons_match_oracle(LANE32_X);
}
