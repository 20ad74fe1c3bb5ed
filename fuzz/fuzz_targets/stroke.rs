//! Fuzz the stroker: arbitrary paths (lines, quads, cubics, closes; coincident points, huge
//! and non-finite coordinates), widths, caps, joins, miter limits and dash patterns, then
//! the outline filled NonZero by exact coverage over a 64×64 clip. No panic; every coverage
//! value in [0, 1]; non-finite input gives an error.
#![no_main]

use libfuzzer_sys::fuzz_target;
use scanray_raster::{polygon_coverage, Dash, FillRule, LineCap, LineJoin, Path, Rect, Stroke};

struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn u8(&mut self) -> Option<u8> {
        let (&b, rest) = self.0.split_first()?;
        self.0 = rest;
        Some(b)
    }
    /// Mostly small coordinates on a 1/16 grid (so ties and coincidences are common),
    /// sometimes raw f64 bits (NaN, ∞, 1e300).
    fn coord(&mut self) -> Option<f64> {
        let tag = self.u8()?;
        if tag == 255 {
            let mut b = [0u8; 8];
            for x in &mut b {
                *x = self.u8()?;
            }
            return Some(f64::from_le_bytes(b));
        }
        let hi = self.u8()? as i16;
        let lo = self.u8()? as i16;
        Some(((hi << 8) | lo) as f64 / 16.0 / (1 + tag as i32 % 4) as f64)
    }
    fn point(&mut self) -> Option<[f64; 2]> {
        Some([self.coord()?, self.coord()?])
    }
}

fuzz_target!(|data: &[u8]| {
    let mut b = Bytes(data);
    let Some(head) = b.u8() else { return };
    let Some(width) = b.coord() else { return };
    let cap = [LineCap::Butt, LineCap::Square, LineCap::Round][head as usize % 3];
    let join = match (head / 3) % 3 {
        0 => LineJoin::Miter(1.0 + (head / 9) as f64 / 8.0),
        1 => LineJoin::Bevel,
        _ => LineJoin::Round,
    };
    let dash = if head & 0x80 != 0 {
        let n = b.u8().unwrap_or(0) % 5;
        let array: Vec<f64> = (0..n).filter_map(|_| b.coord().map(f64::abs)).collect();
        Some(Dash::new(array, b.coord().unwrap_or(0.0)))
    } else {
        None
    };
    let mut path = Path::new();
    let mut any_bad = !width.is_finite();
    // An upper bound on the path length (the control polygon's length, jumps included).
    let mut length = 0.0f64;
    let mut last = [0.0f64; 2];
    while let Some(op) = b.u8() {
        let pts: Option<Vec<[f64; 2]>> = match op % 5 {
            0 => b.point().map(|p| {
                path.move_to(p[0], p[1]);
                vec![p]
            }),
            1 => b.point().map(|p| {
                path.line_to(p[0], p[1]);
                vec![p]
            }),
            2 => b.point().zip(b.point()).map(|(c, p)| {
                path.quad_to(c[0], c[1], p[0], p[1]);
                vec![c, p]
            }),
            3 => b
                .point()
                .zip(b.point())
                .zip(b.point())
                .map(|((c1, c2), p)| {
                    path.cubic_to(c1, c2, p);
                    vec![c1, c2, p]
                }),
            _ => {
                path.close();
                Some(vec![])
            }
        };
        let Some(pts) = pts else { break };
        any_bad |= pts.iter().any(|p| !p[0].is_finite() || !p[1].is_finite());
        for p in &pts {
            length += (p[0] - last[0]).hypot(p[1] - last[1]);
            last = *p;
        }
    }
    // A period far shorter than the path gives millions of dashes: valid (the dasher caps
    // them at MAX_DASHES with an error) but seconds per input under ASan, which starved the
    // run (2 inputs/s). Keep the dash count of an input below 20 000.
    if let Some(d) = &dash {
        let period: f64 =
            d.array.iter().sum::<f64>() * if d.array.len() % 2 == 1 { 2.0 } else { 1.0 };
        if period > 0.0 && length.is_finite() && length / period > 20_000.0 {
            return;
        }
    }
    let stroke = Stroke {
        width: width.abs().min(200.0),
        cap,
        join,
        dash,
    };
    match stroke.outline(&path, 0.1) {
        Ok(outline) => {
            assert!(!any_bad || !width.is_finite());
            if let Ok(cov) = polygon_coverage(&outline, FillRule::NonZero, Rect::new(0, 0, 64, 64))
            {
                assert!(cov.iter().all(|&c| (0.0..=1.0).contains(&c)));
            }
        }
        Err(_) => {}
    }
});
