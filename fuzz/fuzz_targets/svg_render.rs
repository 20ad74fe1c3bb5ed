//! Fuzz the SVG input: arbitrary bytes through `scanray_svg::parse` and the renderer, in
//! all three antialiasing modes. No panic (overflow checks on); every failure is an
//! `SvgError`. The output is capped at 48 px wide and 4:1 aspect so that runs stay fast.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::Antialias;
use scanray_svg::{parse, render_tree, SvgOptions};

fuzz_target!(|data: &[u8]| {
    let Ok((tree, _warnings)) = parse(data) else {
        return;
    };
    let size = tree.size();
    if size.height() / size.width() > 4.0 {
        return;
    }
    let aa = match data.len() % 3 {
        0 => Antialias::Exact,
        1 => Antialias::Supersample(4),
        _ => Antialias::None,
    };
    let opts = SvgOptions {
        aa,
        width: Some(48),
        ..SvgOptions::default()
    };
    if let Ok((canvas, _)) = render_tree(&tree, &opts) {
        assert_eq!(canvas.width(), 48);
        // Premultiplied storage: no channel exceeds alpha.
        for px in canvas.data().chunks_exact(4) {
            assert!(px[0] <= px[3] && px[1] <= px[3] && px[2] <= px[3]);
        }
    }
});
