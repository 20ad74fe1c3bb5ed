//! The two-region midpoint ellipse step by step (Pitteway 1967; Van Aken 1984; Shirley et al.
//! §8.1), the walk of `scanray_raster::ellipse_points` rebuilt with its decision variables.
//!
//! Quadrant `u, v >= 0`, `F(u, v) = b²u² + a²v² − a²b²`, from `(0, b)`:
//! - region 1 (flat, one pixel per column) while `u < a`, `v > 0` and the flatness test
//!   `g = a²(2v − 1) − 2b²(u + 1) > 0`: `d = 4F(u + 1, v − ½)`; `d <= 0` moves E
//!   (`d += ΔE = 4b²(2u + 3)`), else SE (`d += ΔSE = ΔE − 8a²(v − 1)`); second-order
//!   differences: ΔE grows by `8b²`, ΔSE by `8b²` (E) or `8b² + 8a²` (SE);
//! - the region switch re-evaluates `d = 4F(u + ½, v − 1)`;
//! - region 2 (steep, one pixel per row) while `v > 0`: `d <= 0` moves SE (`d += ΔSE =
//!   8b²(u + 1) + 4a²(1 − 2w)`, w = v − 1), else S (`d += ΔS = 4a²(1 − 2w)`); ΔS grows by
//!   `8a²`, ΔSE by `8a²` (S) or `8a² + 8b²` (SE);
//! - a tail along row 0 up to `u = a` when region 1 reached `v = 0` early.
//!
//! Each quadrant pixel emits its distinct mirror images (axis pixels once). Invariant
//! (checked on every call, tested on random ellipses): the pixels equal [`ellipse_points`]
//! as a multiset.

use crate::{exact, same_pixels, ExplainError, MAX_STEPS, SCHEMA};
use scanray_raster::{ellipse_points, Point};
use serde::Serialize;

/// One quadrant pixel and the move that leaves it.
#[derive(Debug, Clone, Serialize)]
pub struct EllipseStep {
    /// Step index, 0 at `(0, b)`.
    pub i: u64,
    /// Quadrant offset from the centre.
    pub u: i64,
    /// Quadrant offset from the centre.
    pub v: i64,
    /// Region of the move: 1, 2, 3 (the tail along row 0), or 0 at the last pixel.
    pub region: u8,
    /// True when region 1 ends here and `d` was re-evaluated for region 2.
    pub switch: bool,
    /// The decision variable tested (regions 1 and 2).
    pub d: Option<i64>,
    /// Region 1's flatness test `a²(2v − 1) − 2b²(u + 1)` (the region continues while > 0).
    pub g: Option<i64>,
    /// The straight move's first-order difference: ΔE (region 1) or ΔS (region 2).
    pub delta_straight: Option<i64>,
    /// The diagonal move's first-order difference ΔSE.
    pub delta_se: Option<i64>,
    /// `"E"`, `"SE"`, `"S"`, `"tail"`, or null at the last pixel.
    pub choice: Option<&'static str>,
    /// Second-order difference: what the straight move's Δ grows by after this move.
    pub dd_straight: Option<i64>,
    /// Second-order difference: what ΔSE grows by after this move.
    pub dd_se: Option<i64>,
    /// The midpoint tested, in pixel coordinates.
    pub midpoint: Option<[f64; 2]>,
    /// The distinct mirror images emitted at this step (absolute coordinates).
    pub pixels: Vec<[i32; 2]>,
}

/// The trace of `ellipse_points(center, a, b)`.
#[derive(Debug, Clone, Serialize)]
pub struct EllipseTrace {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// `"ellipse"`.
    pub kind: &'static str,
    /// Centre pixel.
    pub center: [i32; 2],
    /// Semi-axis along x.
    pub a: u32,
    /// Semi-axis along y.
    pub b: u32,
    /// Index of the step where region 1 ends (null when region 2 is never entered).
    pub region_switch: Option<u64>,
    /// One step per quadrant pixel.
    pub steps: Vec<EllipseStep>,
    /// Every pixel once, in emission order (equal to `ellipse_points`).
    pub pixels: Vec<[i32; 2]>,
}

/// The step-by-step trace of the midpoint ellipse with semi-axes `a` (x) and `b` (y).
///
/// Errors: [`ExplainError::TooLarge`] for a semi-axis above [`MAX_STEPS`] or a value beyond
/// 2^53; [`ExplainError::Mismatch`] if the walk disagreed with [`ellipse_points`].
pub fn explain_ellipse(center: [i32; 2], a: u32, b: u32) -> Result<EllipseTrace, ExplainError> {
    if a as u64 > MAX_STEPS || b as u64 > MAX_STEPS {
        return Err(ExplainError::TooLarge(format!(
            "ellipse semi-axes {a}, {b}: a trace is limited to semi-axes of {MAX_STEPS}"
        )));
    }
    let (cx, cy) = (center[0] as i64, center[1] as i64);
    let (ai, bi) = (a as i128, b as i128);
    let (a2, b2) = (ai * ai, bi * bi);
    let (mut u, mut v) = (0i128, bi);
    let mut d = 4 * b2 + a2 * (2 * bi - 1) * (2 * bi - 1) - 4 * a2 * b2;
    let mut g = a2 * (2 * bi - 1) - 2 * b2;
    let mut region = 1u8;
    let mut steps: Vec<EllipseStep> = Vec::new();
    let mut pixels = Vec::new();
    let mut region_switch = None;
    let opt = |v: i128, w: &str| exact(v, w).map(Some);
    loop {
        let mut px = Vec::new();
        let (uu, vv) = (u as i64, v as i64);
        let imgs: &[(i64, i64)] = match (uu == 0, vv == 0) {
            (true, true) => &[(1, 1)],
            (true, false) => &[(1, 1), (1, -1)],
            (false, true) => &[(1, 1), (-1, 1)],
            (false, false) => &[(1, 1), (-1, 1), (1, -1), (-1, -1)],
        };
        for &(sx, sy) in imgs {
            if let (Ok(x), Ok(y)) = (i32::try_from(cx + sx * uu), i32::try_from(cy + sy * vv)) {
                px.push([x, y]);
            }
        }
        pixels.extend_from_slice(&px);
        let mut step = EllipseStep {
            i: steps.len() as u64,
            u: uu,
            v: vv,
            region: 0,
            switch: false,
            d: None,
            g: None,
            delta_straight: None,
            delta_se: None,
            choice: None,
            dd_straight: None,
            dd_se: None,
            midpoint: None,
            pixels: px,
        };
        if region == 1 {
            if u < ai && v > 0 && g > 0 {
                let de = 4 * b2 * (2 * u + 3);
                let dse = de - 8 * a2 * (v - 1);
                let e = d <= 0;
                step.region = 1;
                step.d = opt(d, "ellipse d")?;
                step.g = opt(g, "ellipse g")?;
                step.delta_straight = opt(de, "ellipse ΔE")?;
                step.delta_se = opt(dse, "ellipse ΔSE")?;
                step.choice = Some(if e { "E" } else { "SE" });
                step.dd_straight = opt(8 * b2, "ellipse 8b²")?;
                step.dd_se = opt(
                    if e { 8 * b2 } else { 8 * b2 + 8 * a2 },
                    "ellipse 8a² + 8b²",
                )?;
                step.midpoint = Some([(cx as i128 + u + 1) as f64, (cy as i128 + v) as f64 - 0.5]);
                if e {
                    d += de;
                } else {
                    d += dse;
                    v -= 1;
                    g -= 2 * a2;
                }
                g -= 2 * b2;
                u += 1;
                steps.push(step);
                continue;
            }
            region = 2;
            region_switch = Some(steps.len() as u64);
            step.switch = true;
            let w = v - 1;
            d = b2 * (2 * u + 1) * (2 * u + 1) + 4 * a2 * w * w - 4 * a2 * b2;
        }
        if region == 2 {
            if v > 0 {
                let w = v - 1;
                let ds = 4 * a2 * (1 - 2 * w);
                let dse = 8 * b2 * (u + 1) + ds;
                let se = d <= 0;
                step.region = 2;
                step.d = opt(d, "ellipse d")?;
                step.delta_straight = opt(ds, "ellipse ΔS")?;
                step.delta_se = opt(dse, "ellipse ΔSE")?;
                step.choice = Some(if se { "SE" } else { "S" });
                step.dd_straight = opt(8 * a2, "ellipse 8a²")?;
                step.dd_se = opt(
                    if se { 8 * a2 + 8 * b2 } else { 8 * a2 },
                    "ellipse 8a² + 8b²",
                )?;
                step.midpoint = Some([(cx as i128 + u) as f64 + 0.5, (cy as i128 + w) as f64]);
                d += if se { dse } else { ds };
                if se {
                    u += 1;
                }
                v = w;
                steps.push(step);
                continue;
            }
            region = 3;
        }
        if region == 3 && u < ai {
            step.region = 3;
            step.choice = Some("tail");
            u += 1;
            steps.push(step);
            continue;
        }
        steps.push(step);
        break;
    }
    let lib: Vec<[i32; 2]> = ellipse_points(Point::new(center[0], center[1]), a, b)
        .map_err(|e| ExplainError::Input(e.to_string()))?
        .map(|p| [p.x, p.y])
        .collect();
    same_pixels("ellipse", pixels.clone(), lib)?;
    Ok(EllipseTrace {
        schema: SCHEMA,
        kind: "ellipse",
        center,
        a,
        b,
        region_switch,
        steps,
        pixels,
    })
}
