//! The midpoint line step by step (Shirley et al. §3.5, "line drawing using implicit line
//! equations"), next to the naive `y = mx + b` with rounding.
//!
//! The line is first reflected into the lecture's octant: in the frame (X, Y) the walk goes
//! from P0 with `X0 <= X1` and slope in [0, 1]. There, with the lecture's implicit line
//! `f(X, Y) = (Y0 − Y1)X + (X1 − X0)Y + X0·Y1 − X1·Y0`, the decision variable is
//! `d = 2·f(X + 1, Y + ½)`: `d < 0` means the line passes above the midpoint, so the walk
//! takes NE (`d += 2(Y0 − Y1) + 2(X1 − X0)`), `d > 0` takes E (`d += 2(Y0 − Y1)`). A tie,
//! `d = 0`, is where scanray's rule shows: ties go to the smaller original minor coordinate
//! (docs/raster-lines.md), which is E when the reflection keeps the minor axis and NE when it
//! negates it; either way the same pixel is chosen walking from either end, which is why
//! `Line(P, Q) = Line(Q, P)`. In the lecture's setting (identity reflection) the `d`
//! sequence and every choice are exactly the lecture's.
//!
//! Invariant (checked on every call, tested on random lines): the pixels equal
//! [`line_points`] in order.

use crate::{same_pixels, ExplainError, Frac, MAX_STEPS, SCHEMA};
use scanray_raster::{line_points, Point};
use serde::Serialize;

/// How the original coordinates (x, y) map to the lecture's frame (X, Y).
#[derive(Debug, Clone, Serialize)]
pub struct Reflection {
    /// The major axis is y: x and y are exchanged first.
    pub swap_xy: bool,
    /// The major coordinate is negated.
    pub negate_major: bool,
    /// The minor coordinate is negated.
    pub negate_minor: bool,
    /// `X` in terms of x and y, e.g. `-y`.
    pub big_x: String,
    /// `Y` in terms of x and y, e.g. `x`.
    pub big_y: String,
}

/// The line in the lecture's frame.
#[derive(Debug, Clone, Serialize)]
pub struct LectureFrame {
    /// `[X0, Y0]`.
    pub p0: [i64; 2],
    /// `[X1, Y1]`.
    pub p1: [i64; 2],
    /// The implicit line with its coefficients filled in.
    pub f: String,
    /// `d` at the first pixel, `2·f(X0 + 1, Y0 + ½) = 2(Y0 − Y1) + (X1 − X0)`.
    pub d0: i64,
    /// `2(Y0 − Y1)`, added on E.
    pub inc_e: i64,
    /// `2(Y0 − Y1) + 2(X1 − X0)`, added on NE.
    pub inc_ne: i64,
}

/// One pixel of the walk and the decision taken there.
#[derive(Debug, Clone, Serialize)]
pub struct LineStep {
    /// Step index, 0 at P0.
    pub i: u64,
    /// The pixel, original coordinates.
    pub x: i32,
    /// The pixel, original coordinates.
    pub y: i32,
    /// The pixel in the lecture's frame.
    pub big_x: i64,
    /// The pixel in the lecture's frame.
    pub big_y: i64,
    /// `d = 2·f(X + 1, Y + ½)` (null at the last pixel: no decision left).
    pub d: Option<i64>,
    /// `"E"` or `"NE"` (lecture frame), null at the last pixel.
    pub choice: Option<&'static str>,
    /// The increment added to `d`.
    pub added: Option<i64>,
    /// The midpoint `(X + 1, Y + ½)` in original coordinates.
    pub midpoint: Option<[f64; 2]>,
    /// Set when `d = 0`: how the tie is broken and why.
    pub tie: Option<String>,
}

/// A pixel where the naive method and the midpoint line differ, and why.
#[derive(Debug, Clone, Serialize)]
pub struct PixelNote {
    /// Column.
    pub x: i32,
    /// Row.
    pub y: i32,
    /// Why (gap, duplicate, tie, floating point).
    pub reason: String,
}

/// The naive method the lecture starts from, compared pixel by pixel.
#[derive(Debug, Clone, Serialize)]
pub struct Naive {
    /// Which method, e.g. `y = m x + b, rounded`.
    pub method: String,
    /// The pixels it draws, in its order (with repeats, if any).
    pub pixels: Vec<[i32; 2]>,
    /// Midpoint pixels the naive method does not draw.
    pub missing: Vec<PixelNote>,
    /// Naive pixels not on the midpoint result.
    pub extra: Vec<PixelNote>,
    /// Pixels the naive method draws more than once.
    pub duplicates: Vec<PixelNote>,
    /// Pixels where the exact value is a tie but the floating-point value is not, so the
    /// naive method agrees with the midpoint result here only by the float's accident.
    pub float_ties: Vec<PixelNote>,
    /// One line summing it up.
    pub summary: String,
}

/// The trace of `line_points(p0, p1)`.
#[derive(Debug, Clone, Serialize)]
pub struct LineTrace {
    /// [`SCHEMA`].
    pub schema: &'static str,
    /// `"line"`.
    pub kind: &'static str,
    /// First endpoint.
    pub p0: [i32; 2],
    /// Second endpoint.
    pub p1: [i32; 2],
    /// Octant 1..8 of the direction p0 → p1, counted from +x towards +y.
    pub octant: u8,
    /// The map to the lecture's frame.
    pub reflection: Reflection,
    /// The lecture's quantities in that frame.
    pub lecture: LectureFrame,
    /// The tie rule in words.
    pub tie_rule: String,
    /// One step per pixel.
    pub steps: Vec<LineStep>,
    /// The pixels, in order from p0 (equal to `line_points`).
    pub pixels: Vec<[i32; 2]>,
    /// `y = mx + b` with rounding, compared.
    pub naive: Vec<Naive>,
}

/// The step-by-step trace of the midpoint line from `p0` to `p1`.
///
/// Errors: [`ExplainError::TooLarge`] beyond [`MAX_STEPS`] steps; [`ExplainError::Mismatch`]
/// if the walk ever disagreed with [`line_points`].
pub fn explain_line(p0: [i32; 2], p1: [i32; 2]) -> Result<LineTrace, ExplainError> {
    let (dx, dy) = (p1[0] as i64 - p0[0] as i64, p1[1] as i64 - p0[1] as i64);
    let x_major = dx.abs() >= dy.abs();
    let (m0, n0, dm, dn) = if x_major {
        (p0[0] as i64, p0[1] as i64, dx, dy)
    } else {
        (p0[1] as i64, p0[0] as i64, dy, dx)
    };
    let (sm, sn) = (if dm < 0 { -1 } else { 1 }, if dn < 0 { -1 } else { 1 });
    let (a, b) = (dm.abs(), dn.abs());
    if a as u64 > MAX_STEPS {
        return Err(ExplainError::TooLarge(format!(
            "line of {} steps: a trace is limited to {MAX_STEPS} steps",
            a
        )));
    }
    let octant = match (x_major, dx >= 0, dy >= 0) {
        (true, true, true) => 1,
        (false, true, true) => 2,
        (false, false, true) => 3,
        (true, false, true) => 4,
        (true, false, false) => 5,
        (false, false, false) => 6,
        (false, true, false) => 7,
        (true, true, false) => 8,
    };
    let (mv, nv) = if x_major { ("x", "y") } else { ("y", "x") };
    let sign = |s: i64, v: &str| {
        if s < 0 {
            format!("-{v}")
        } else {
            v.to_string()
        }
    };
    let reflection = Reflection {
        swap_xy: !x_major,
        negate_major: sm < 0,
        negate_minor: sn < 0,
        big_x: sign(sm, mv),
        big_y: sign(sn, nv),
    };
    // The lecture's frame: X = sm·major, Y = sn·minor.
    let (bx0, by0) = (sm * m0, sn * n0);
    let (bx1, by1) = (bx0 + a, by0 + b);
    let c = bx0 as i128 * by1 as i128 - bx1 as i128 * by0 as i128;
    let f = format!("f(X, Y) = {}·X + {}·Y + {}", by0 - by1, bx1 - bx0, c);
    // d = 2 f(X+1, Y+½) at pixel (X, Y), evaluated from the definition.
    let d_at = |bx: i64, by: i64| -> i128 {
        2 * (by0 - by1) as i128 * (bx as i128 + 1)
            + (bx1 - bx0) as i128 * (2 * by as i128 + 1)
            + 2 * c
    };
    let d0 = d_at(bx0, by0) as i64;
    let (inc_e, inc_ne) = (2 * (by0 - by1), 2 * (by0 - by1) + 2 * (bx1 - bx0));
    let lecture = LectureFrame {
        p0: [bx0, by0],
        p1: [bx1, by1],
        f,
        d0,
        inc_e,
        inc_ne,
    };
    let to_orig = |bx: f64, by: f64| -> [f64; 2] {
        let (m, n) = (sm as f64 * bx, sn as f64 * by);
        if x_major {
            [m, n]
        } else {
            [n, m]
        }
    };
    let tie_rule = format!(
        "at d = 0 scanray takes the smaller {nv}: {} here, because the walk's {nv} {}; \
         the lecture's `if d < 0 then NE` takes E",
        if sn > 0 { "E" } else { "NE" },
        if sn > 0 {
            "grows (or stays)"
        } else {
            "decreases"
        }
    );

    let mut steps = Vec::with_capacity(a as usize + 1);
    let mut pixels = Vec::with_capacity(a as usize + 1);
    let (mut bx, mut by, mut d) = (bx0, by0, d0);
    for i in 0..=a {
        debug_assert_eq!(d as i128, d_at(bx, by));
        let o = to_orig(bx as f64, by as f64);
        let (x, y) = (o[0] as i32, o[1] as i32);
        pixels.push([x, y]);
        if i == a {
            steps.push(LineStep {
                i: i as u64,
                x,
                y,
                big_x: bx,
                big_y: by,
                d: None,
                choice: None,
                added: None,
                midpoint: None,
                tie: None,
            });
            break;
        }
        let ne = d < 0 || (d == 0 && sn < 0);
        let tie = (d == 0).then(|| {
            format!(
                "d = 0: the line passes through the midpoint {}; ties go to the smaller {nv}, \
                 which is {} ({nv} = {}), the pixel the walk from the other end picks too",
                fmt_pt(to_orig(bx as f64 + 1.0, by as f64 + 0.5)),
                if ne { "NE" } else { "E" },
                if ne { sn * (by + 1) } else { sn * by }
            )
        });
        let added = if ne { inc_ne } else { inc_e };
        steps.push(LineStep {
            i: i as u64,
            x,
            y,
            big_x: bx,
            big_y: by,
            d: Some(d),
            choice: Some(if ne { "NE" } else { "E" }),
            added: Some(added),
            midpoint: Some(to_orig(bx as f64 + 1.0, by as f64 + 0.5)),
            tie,
        });
        d += added;
        bx += 1;
        if ne {
            by += 1;
        }
    }
    let lib: Vec<[i32; 2]> = line_points(Point::new(p0[0], p0[1]), Point::new(p1[0], p1[1]))
        .map(|p| [p.x, p.y])
        .collect();
    if lib != pixels {
        same_pixels("line", pixels.clone(), lib)?;
        return Err(ExplainError::Mismatch(
            "line: same pixels in another order".into(),
        ));
    }
    let naive = vec![naive_line(p0, p1, &pixels)];
    Ok(LineTrace {
        schema: SCHEMA,
        kind: "line",
        p0,
        p1,
        octant,
        reflection,
        lecture,
        tie_rule,
        steps,
        pixels,
        naive,
    })
}

pub(crate) fn fmt_pt(p: [f64; 2]) -> String {
    format!("({}, {})", p[0], p[1])
}

/// `for x = x0..x1: draw(x, round(m·x + b))` in `f64`, `round(v) = ⌊v + ½⌋`.
fn naive_line(p0: [i32; 2], p1: [i32; 2], mid: &[[i32; 2]]) -> Naive {
    let method =
        "y = m·x + b, rounded: for x from x0 to x1, draw (x, ⌊m·x + b + ½⌋) in f64".to_string();
    let (dx, dy) = (p1[0] as i64 - p0[0] as i64, p1[1] as i64 - p0[1] as i64);
    let mut n = Naive {
        method,
        pixels: Vec::new(),
        missing: Vec::new(),
        extra: Vec::new(),
        duplicates: Vec::new(),
        float_ties: Vec::new(),
        summary: String::new(),
    };
    if dx == 0 && dy != 0 {
        for p in mid {
            n.missing.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: "vertical line: m = dy/dx divides by zero, y = m·x + b is undefined".into(),
            });
        }
        n.summary = format!(
            "vertical line: the naive method draws nothing; {} pixels missing",
            mid.len()
        );
        return n;
    }
    // dx = 0 here means a single point: m = 0 draws it.
    let m = if dx == 0 { 0.0 } else { dy as f64 / dx as f64 };
    let bb = p0[1] as f64 - m * p0[0] as f64;
    let steep = dy.abs() > dx.abs();
    let sx = if dx < 0 { -1 } else { 1 };
    let mut naive_at = std::collections::BTreeMap::new();
    for i in 0..=dx.abs() {
        let x = p0[0] as i64 + sx * i;
        let yf = m * x as f64 + bb;
        let yn = (yf + 0.5).floor() as i64;
        let (x, yn) = (x as i32, yn.clamp(i32::MIN as i64, i32::MAX as i64) as i32);
        n.pixels.push([x, yn]);
        naive_at.insert(x, (yn, yf));
    }
    let mid_set: std::collections::BTreeSet<[i32; 2]> = mid.iter().copied().collect();
    let naive_set: std::collections::BTreeSet<[i32; 2]> = n.pixels.iter().copied().collect();
    let den = if dx == 0 { 1 } else { dx as i128 };
    let exact = |x: i32| {
        Frac::new(
            p0[1] as i128 * den + (x as i128 - p0[0] as i128) * dy as i128,
            den,
        )
    };
    let why_row = |x: i32, yn: i32, yf: f64| -> String {
        let e = exact(x);
        let er = e.round_half_up() as i32;
        let tie = (e + Frac::new(1, 2)).is_integer();
        if tie && yf == e.to_f64() {
            format!(
                "tie: y = {} lies half-way between rows {} and {}; rounding takes {yn}, scanray's tie rule the smaller y",
                e.mixed(),
                er - 1,
                er
            )
        } else if tie {
            format!(
                "floating-point tie: y = {} is half-way between rows {} and {}, but m·x + b = {yf:?} in f64, which rounds to {yn}",
                e.mixed(),
                er - 1,
                er
            )
        } else if yn != er {
            format!(
                "floating point: m·x + b = {yf:?} in f64, exactly {}; the float rounds to {yn}, the exact value to {er}",
                e.mixed()
            )
        } else {
            format!("y = m·x + b = {} puts column {x} at row {yn}", e.mixed())
        }
    };
    for p in &n.pixels {
        let (yn, yf) = naive_at[&p[0]];
        if !mid_set.contains(p) {
            n.extra.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: why_row(p[0], yn, yf),
            });
        } else if (exact(p[0]) + Frac::new(1, 2)).is_integer() && yf != exact(p[0]).to_f64() {
            n.float_ties.push(PixelNote {
                x: p[0],
                y: p[1],
                reason: why_row(p[0], yn, yf),
            });
        }
    }
    for p in mid {
        if naive_set.contains(p) {
            continue;
        }
        let reason = match naive_at.get(&p[0]) {
            Some(&(yn, _)) if steep => format!(
                "gap: the column loop draws one pixel per column (row {yn} here), but this line is steep \
                 (|m| = {} > 1) and needs {} pixels in column {}",
                Frac::new(dy.abs() as i128, dx.abs() as i128).mixed(),
                mid.iter().filter(|q| q[0] == p[0]).count(),
                p[0]
            ),
            Some(&(yn, _)) => format!("the naive method takes row {yn} in this column instead"),
            None => "not reached by the column loop".into(),
        };
        n.missing.push(PixelNote {
            x: p[0],
            y: p[1],
            reason,
        });
    }
    n.summary =
        format!(
        "{} naive pixels against {} midpoint pixels: {} missing, {} extra, {} floating-point ties",
        n.pixels.len(),
        mid.len(),
        n.missing.len(),
        n.extra.len(),
        n.extra.iter().chain(&n.float_ties).filter(|p| p.reason.starts_with("floating")).count()
    );
    n
}
