//! The midpoint circle step by step (the lecture's version of Shirley et al. §8.1's
//! implicit-curve drawing), next to the naive polar and explicit methods.
//!
//! The walk is the one of `scanray_raster::circle_points`, rebuilt here: in the octant
//! `0 <= x <= y` from `(0, r)`, `d = 4·F(x + 1, y − ½)` with `F = x² + y² − r²`, `d₀ = 5 − 4r`;
//! `d <= 0` keeps y (E, `d += ΔE`), else y decreases (SE, `d += ΔSE`); the first-order
//! differences `ΔE = 8x + 12` and `ΔSE = 8(x − y) + 20` change by the second-order
//! differences +8 (E: ΔE and ΔSE) or +8 and +16 (SE). `d` is always odd, so it is never 0:
//! the circle has no ties. Each step emits the distinct ones of the eight images
//! `(±x, ±y), (±y, ±x)`, exactly as the library does (pixels outside the `i32` plane are
//! skipped). The walk stops when `x > y`.
//!
//! Invariant (checked on every call, tested on random circles): the pixels equal
//! [`circle_points`] as a multiset.

use crate::line::{Naive, PixelNote};
use crate::{same_pixels, ExplainError, MAX_STEPS, SCHEMA};
use scanray_raster::{circle_points, Point};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};

/// The largest radius [`explain_circle`] traces.
pub const MAX_RADIUS: u32 = MAX_STEPS as u32;

/// One octant step.
#[derive(Debug, Clone, Serialize)]
pub struct CircleStep {
    /// Step index, 0 at `(0, r)`.
    pub i: u64,
    /// Octant offset from the centre.
    pub x: i64,
    /// Octant offset from the centre.
    pub y: i64,
    /// `4·F(x + 1, y − ½)`, tested for the move to the next column.
    pub d: i64,
    /// `ΔE = 8x + 12`.
    pub delta_e: i64,
    /// `ΔSE = 8(x − y) + 20`.
    pub delta_se: i64,
    /// `"E"` (`d <= 0`) or `"SE"`.
    pub choice: &'static str,
    /// What is added to ΔE after the move (always 8).
    pub dd_e: i64,
    /// What is added to ΔSE after the move (8 on E, 16 on SE).
    pub dd_se: i64,
    /// The midpoint `(x + 1, y − ½)` in pixel coordinates.
    pub midpoint: [f64; 2],
    /// The distinct symmetric pixels emitted at this step (absolute coordinates).
    pub pixels: Vec<[i32; 2]>,
    /// True at the last step: the move leads past `x = y` and the walk stops.
    pub last: bool,
}

/// The trace of `circle_points(center, r)`.
#[derive(Debug, Clone, Serialize)]
pub struct CircleTrace {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// `"circle"`.
    pub kind: &'static str,
    /// Centre pixel.
    pub center: [i32; 2],
    /// Radius.
    pub r: u32,
    /// `5 − 4r`.
    pub d0: i64,
    /// One step per octant column.
    pub steps: Vec<CircleStep>,
    /// Every pixel once, in emission order (equal to `circle_points`).
    pub pixels: Vec<[i32; 2]>,
    /// The polar and explicit methods, compared.
    pub naive: Vec<Naive>,
}

/// The eight images of octant point `(a, b)`, in the library's order.
fn image(phase: u32, a: i64, b: i64) -> (i64, i64) {
    match phase {
        0 => (a, b),
        1 => (b, a),
        2 => (b, -a),
        3 => (a, -b),
        4 => (-a, -b),
        5 => (-b, -a),
        6 => (-b, a),
        _ => (-a, b),
    }
}

/// The distinct images of `(a, b)`: one of each coinciding pair.
fn distinct_phases(a: i64, b: i64) -> &'static [u32] {
    match (a == 0, a == b) {
        (true, true) => &[0],
        (true, false) => &[0, 1, 3, 5],
        (false, true) => &[0, 2, 4, 6],
        (false, false) => &[0, 1, 2, 3, 4, 5, 6, 7],
    }
}

/// The step-by-step trace of the midpoint circle of radius `r` around `center`.
///
/// Errors: [`ExplainError::TooLarge`] for `r > MAX_RADIUS`; [`ExplainError::Mismatch`] if
/// the walk disagreed with [`circle_points`].
pub fn explain_circle(center: [i32; 2], r: u32) -> Result<CircleTrace, ExplainError> {
    if r > MAX_RADIUS {
        return Err(ExplainError::TooLarge(format!(
            "circle radius {r}: a trace is limited to radius {MAX_RADIUS}"
        )));
    }
    let (cx, cy) = (center[0] as i64, center[1] as i64);
    let ri = r as i64;
    let (mut x, mut y, mut d, mut de, mut dse) = (0i64, ri, 5 - 4 * ri, 12i64, 20 - 8 * ri);
    let mut steps = Vec::new();
    let mut pixels = Vec::new();
    loop {
        debug_assert_eq!(d, 4 * ((x + 1) * (x + 1) + y * y - ri * ri) - 4 * y + 1);
        let mut px = Vec::new();
        for &ph in distinct_phases(x, y) {
            let (ox, oy) = image(ph, x, y);
            if let (Ok(a), Ok(b)) = (i32::try_from(cx + ox), i32::try_from(cy + oy)) {
                px.push([a, b]);
            }
        }
        pixels.extend_from_slice(&px);
        let e = d <= 0;
        let mut step = CircleStep {
            i: steps.len() as u64,
            x,
            y,
            d,
            delta_e: de,
            delta_se: dse,
            choice: if e { "E" } else { "SE" },
            dd_e: 8,
            dd_se: if e { 8 } else { 16 },
            midpoint: [(cx + x + 1) as f64, (cy + y) as f64 - 0.5],
            pixels: px,
            last: false,
        };
        if e {
            d += de;
            dse += 8;
        } else {
            d += dse;
            dse += 16;
            y -= 1;
        }
        de += 8;
        x += 1;
        if x > y {
            step.last = true;
            steps.push(step);
            break;
        }
        steps.push(step);
    }
    let lib: Vec<[i32; 2]> = circle_points(Point::new(center[0], center[1]), r)
        .map(|p| [p.x, p.y])
        .collect();
    same_pixels("circle", pixels.clone(), lib)?;
    let naive = vec![
        naive_polar(center, r, &pixels),
        naive_explicit(center, r, &pixels),
    ];
    Ok(CircleTrace {
        schema: SCHEMA,
        kind: "circle",
        center,
        r,
        d0: 5 - 4 * ri,
        steps,
        pixels,
        naive,
    })
}

/// Fills `missing`, `extra`, `duplicates` and `summary` of a naive curve method.
pub(crate) fn compare(
    n: &mut Naive,
    mid: &[[i32; 2]],
    why_missing: impl Fn([i32; 2]) -> String,
    why_extra: impl Fn([i32; 2]) -> String,
) {
    let mut count: BTreeMap<[i32; 2], usize> = BTreeMap::new();
    for p in &n.pixels {
        *count.entry(*p).or_default() += 1;
    }
    let mid_set: BTreeSet<[i32; 2]> = mid.iter().copied().collect();
    for (p, &k) in &count {
        if k > 1 {
            n.duplicates.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: format!("drawn {k} times (a translucent colour would blend {k} times)"),
            });
        }
        if !mid_set.contains(p) {
            n.extra.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: why_extra(*p),
            });
        }
    }
    let mut seen = BTreeSet::new();
    for p in mid {
        if !count.contains_key(p) && seen.insert(*p) {
            n.missing.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: why_missing(*p),
            });
        }
    }
    n.summary = format!(
        "{} naive pixels ({} distinct) against {} midpoint pixels: {} missing, {} extra, {} drawn more than once",
        n.pixels.len(),
        count.len(),
        mid.len(),
        n.missing.len(),
        n.extra.len(),
        n.duplicates.len()
    );
}

fn naive_polar(center: [i32; 2], r: u32, mid: &[[i32; 2]]) -> Naive {
    // Δθ = 1/r: one radian-step per pixel of arc length.
    let rf = r as f64;
    let samples = if r == 0 {
        1
    } else {
        (std::f64::consts::TAU * rf).ceil() as u64
    };
    let mut n = Naive {
        method: format!(
            "polar: x = r·cos θ, y = r·sin θ for θ = k·Δθ, Δθ = 1/r, k = 0..{samples}, each rounded (⌊v + ½⌋)"
        ),
        pixels: Vec::new(),
        missing: Vec::new(),
        extra: Vec::new(),
        duplicates: Vec::new(),
        float_ties: Vec::new(),
        summary: String::new(),
    };
    for k in 0..samples {
        let t = if r == 0 { 0.0 } else { k as f64 / rf };
        let x = (rf * t.cos() + 0.5).floor() as i64 + center[0] as i64;
        let y = (rf * t.sin() + 0.5).floor() as i64 + center[1] as i64;
        if let (Ok(x), Ok(y)) = (i32::try_from(x), i32::try_from(y)) {
            n.pixels.push([x, y]);
        }
    }
    compare(
        &mut n,
        mid,
        |_| "gap: no θ = k/r lands on this pixel (fixed angle steps skip it)".into(),
        |p| {
            let (dx, dy) = ((p[0] - center[0]) as f64, (p[1] - center[1]) as f64);
            format!(
                "rounding x and y separately: this pixel's centre is at distance {:.3} from the centre (r = {r}); \
                 the midpoint circle picks a neighbour",
                dx.hypot(dy)
            )
        },
    );
    n
}

fn naive_explicit(center: [i32; 2], r: u32, mid: &[[i32; 2]]) -> Naive {
    let ri = r as i64;
    let mut n = Naive {
        method: "explicit: for x from −r to r, y = ±⌊√(r² − x²) + ½⌋".into(),
        pixels: Vec::new(),
        missing: Vec::new(),
        extra: Vec::new(),
        duplicates: Vec::new(),
        float_ties: Vec::new(),
        summary: String::new(),
    };
    for x in -ri..=ri {
        let y = (((ri * ri - x * x) as f64).sqrt() + 0.5).floor() as i64;
        for yy in [y, -y] {
            let (px, py) = (center[0] as i64 + x, center[1] as i64 + yy);
            if let (Ok(a), Ok(b)) = (i32::try_from(px), i32::try_from(py)) {
                n.pixels.push([a, b]);
            }
        }
    }
    let limit = r as f64 * std::f64::consts::FRAC_1_SQRT_2;
    compare(
        &mut n,
        mid,
        |p| {
            let x = (p[0] - center[0]).abs();
            if x as f64 > limit {
                format!(
                    "gap: one pixel per column, but at |x| = {x} > r/√2 the curve is steeper than 1 and needs several rows"
                )
            } else {
                "the explicit method takes another row in this column".into()
            }
        },
        |p| {
            let x = (p[0] - center[0]) as i64;
            let y = (p[1] - center[1]) as i64;
            format!(
                "√(r² − x²) = {:.3} rounds to row {}; in this steep column the midpoint circle's pixels lie elsewhere",
                (((ri * ri - x * x) as f64).sqrt()),
                y.abs()
            )
        },
    );
    n
}
