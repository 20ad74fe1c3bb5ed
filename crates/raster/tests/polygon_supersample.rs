//! Supersampling by downsampling: n×n samples per pixel through the exact sampler, checked
//! against the exact point-in-polygon oracle evaluated at the sample points.

mod fill_oracle;

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{polygon_mask, polygon_supersample, Antialias, FillRule, Rect};

#[test]
fn supersample_counts_match_oracle() {
    let mut rng = Pcg64::seed_from_u64(51);
    let clip = Rect::new(-2, -1, 9, 8);
    for _ in 0..120 {
        let c: Vec<Vec<[f64; 2]>> = (0..rng.gen_range(1..3))
            .map(|_| {
                (0..rng.gen_range(3..7))
                    .map(|_| [rng.gen_range(-3.0..10.0), rng.gen_range(-3.0..10.0)])
                    .collect()
            })
            .collect();
        let n = rng.gen_range(1..=6u8);
        for rule in [FillRule::NonZero, FillRule::EvenOdd] {
            let got = polygon_supersample(&c, rule, clip, n).unwrap();
            assert_eq!(
                got,
                fill_oracle::supersampled(&c, rule, clip, n as i64),
                "n={n} {rule:?} {c:?}"
            );
        }
    }
    assert!(polygon_supersample(&[], FillRule::NonZero, clip, 0).is_err());
    assert!(polygon_supersample(&[], FillRule::NonZero, clip, 17).is_err());
}

#[test]
fn mask_modes_agree_on_axis_aligned_pixel_squares() {
    // A polygon made of whole pixel squares is exact in every mode.
    let c = vec![vec![
        [0.5, 0.5],
        [4.5, 0.5],
        [4.5, 2.5],
        [2.5, 2.5],
        [2.5, 4.5],
        [0.5, 4.5],
    ]];
    let clip = Rect::new(0, 0, 6, 6);
    let a = polygon_mask(&c, FillRule::NonZero, clip, Antialias::Exact).unwrap();
    let b = polygon_mask(&c, FillRule::NonZero, clip, Antialias::Supersample(4)).unwrap();
    let n = polygon_mask(&c, FillRule::NonZero, clip, Antialias::None).unwrap();
    assert_eq!(a, b);
    assert_eq!(a, n);
    assert_eq!(a.iter().sum::<f32>(), 12.0);
}
