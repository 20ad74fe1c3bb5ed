//! Dashing: cutting polylines into the "on" intervals of a periodic pattern, before stroking.
//!
//! # Semantics (SVG `stroke-dasharray` / `stroke-dashoffset`)
//! - The pattern alternates on/off lengths, starting with "on". An odd-length pattern is
//!   repeated once to make it even. All entries must be finite and ≥ 0; a pattern summing to
//!   0 means a solid stroke.
//! - The offset shifts the pattern: the subpath starts at distance `offset` into it (negative
//!   offsets wrap around, `offset mod period`).
//! - The pattern restarts at every subpath, and for a closed subpath the closing edge is
//!   dashed too; when a closed subpath both starts and ends inside an "on" interval, the two
//!   pieces are one dash (joined at the start point, not capped there).
//! - A zero-length "on" entry gives a zero-length dash, which round and square caps paint as
//!   a dot.
//!
//! # Invariant
//! The total length of the dashes equals `F(offset + L) − F(offset)`, where `L` is the
//! subpath length and `F(x)` the "on" measure of `[0, x)` under the periodic pattern
//! (tested against that closed form).

use super::Polyline;
use crate::RasterError;

/// The most dashes one call may produce.
pub const MAX_DASHES: usize = 1 << 22;

/// A dash pattern.
#[derive(Debug, Clone, PartialEq)]
pub struct Dash {
    /// Alternating on/off lengths, starting with "on".
    pub array: Vec<f64>,
    /// Distance into the pattern at which each subpath starts.
    pub offset: f64,
}

impl Dash {
    /// A pattern with an offset.
    pub fn new(array: Vec<f64>, offset: f64) -> Self {
        Self { array, offset }
    }

    /// Cuts `lines` into their dashes (all open polylines, except a closed subpath that is
    /// entirely "on", which stays closed).
    pub fn apply(&self, lines: &[Polyline]) -> Result<Vec<Polyline>, RasterError> {
        if !self.offset.is_finite() || self.array.iter().any(|v| !v.is_finite()) {
            return Err(RasterError::NonFinite("dash pattern"));
        }
        if self.array.iter().any(|&v| v < 0.0) {
            return Err(RasterError::OutOfRange(
                "dash lengths must not be negative".into(),
            ));
        }
        let mut pattern = self.array.clone();
        if pattern.len() % 2 == 1 {
            pattern.extend_from_slice(&self.array);
        }
        let total: f64 = pattern.iter().sum();
        if !(total > 0.0 && total.is_finite()) {
            return Ok(lines.to_vec());
        }
        let n = pattern.len();
        // Fail fast when the dash count is certain to exceed the cap: each full period of
        // the path makes n/2 dashes. Without this a hostile path (1e300 long) generated
        // MAX_DASHES dashes before failing (0.8 s in release, minutes under the fuzzer).
        let path_len: f64 = lines
            .iter()
            .map(|l| {
                let open: f64 = l
                    .points
                    .windows(2)
                    .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                    .sum();
                match (l.closed, l.points.first(), l.points.last()) {
                    (true, Some(a), Some(b)) => open + (b[0] - a[0]).hypot(b[1] - a[1]),
                    _ => open,
                }
            })
            .sum();
        let full_periods = (path_len / total).floor();
        let certain = full_periods * (n / 2) as f64;
        if certain.is_nan() || certain > MAX_DASHES as f64 {
            return Err(RasterError::OutOfRange(format!(
                "dashing produces more than {MAX_DASHES} dashes"
            )));
        }
        let mut out: Vec<Polyline> = Vec::new();
        for l in lines {
            if l.points.is_empty() {
                continue;
            }
            let mut pts = l.points.clone();
            if l.closed && pts.len() > 1 {
                pts.push(pts[0]);
            }
            // Initial phase.
            let mut o = self.offset.rem_euclid(total);
            let mut i = 0;
            for _ in 0..n {
                // A zero-length entry right at the start is still painted (a dot).
                if o < pattern[i] || (o == 0.0 && pattern[i] == 0.0) {
                    break;
                }
                o -= pattern[i];
                i = (i + 1) % n;
            }
            let mut remaining = (pattern[i] - o).max(0.0);
            let mut on = i % 2 == 0;
            let started_on = on;
            let first = out.len();
            let mut cur: Vec<[f64; 2]> = if on { vec![pts[0]] } else { Vec::new() };
            for seg in pts.windows(2) {
                let (a, b) = (seg[0], seg[1]);
                let len = (b[0] - a[0]).hypot(b[1] - a[1]);
                let mut pos = 0.0;
                loop {
                    let left = len - pos;
                    if remaining > left {
                        remaining -= left;
                        if on && cur.last() != Some(&b) {
                            cur.push(b);
                        }
                        break;
                    }
                    pos += remaining;
                    let t = if len > 0.0 { (pos / len).min(1.0) } else { 0.0 };
                    let p = [a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t];
                    if on {
                        cur.push(p);
                        out.push(Polyline {
                            points: std::mem::take(&mut cur),
                            closed: false,
                        });
                        if out.len() > MAX_DASHES {
                            return Err(RasterError::OutOfRange(format!(
                                "dashing produces more than {MAX_DASHES} dashes"
                            )));
                        }
                    } else {
                        cur = vec![p];
                    }
                    on = !on;
                    i = (i + 1) % n;
                    remaining = pattern[i];
                }
            }
            // An open dash at the end has a positive pattern entry (zero entries are emitted
            // at once); if it started exactly at the end it has no length and is not painted.
            if on && cur.iter().any(|p| *p != cur[0]) {
                out.push(Polyline {
                    points: cur,
                    closed: false,
                });
            }
            // A closed subpath whose dashes reach its start point from both sides: one dash.
            let start = pts[0];
            let reaches_end = out.len() > first
                && out[first].points.first() == Some(&start)
                && out.last().and_then(|d| d.points.last()) == Some(&start);
            if l.closed && started_on && reaches_end {
                if out.len() == first + 1 {
                    // One dash covers the whole loop: it stays a closed polyline.
                    pts.pop();
                    out[first] = Polyline {
                        points: pts,
                        closed: true,
                    };
                } else if let Some(mut tail) = out.pop() {
                    let head = std::mem::take(&mut out[first].points);
                    tail.points.extend_from_slice(&head[1..]);
                    out[first].points = tail.points;
                }
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn length(l: &Polyline) -> f64 {
        let mut s: f64 = l
            .points
            .windows(2)
            .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
            .sum();
        if l.closed {
            let (a, b) = (l.points[l.points.len() - 1], l.points[0]);
            s += (b[0] - a[0]).hypot(b[1] - a[1]);
        }
        s
    }

    /// The "on" measure of [0, x) under the periodic (even) pattern: the closed form.
    fn on_measure(pattern: &[f64], x: f64) -> f64 {
        let total: f64 = pattern.iter().sum();
        let on: f64 = pattern.iter().step_by(2).sum();
        let periods = (x / total).floor();
        let mut r = x - periods * total;
        let mut m = periods * on;
        for (k, &v) in pattern.iter().enumerate() {
            let take = r.min(v);
            if k % 2 == 0 {
                m += take;
            }
            r -= take;
        }
        m
    }

    #[test]
    fn hostile_dash_counts_fail_before_dashing() {
        // The stroke fuzzer's slow unit: a path through 1e300-sized coordinates with a
        // 180-unit dash. It must be an OutOfRange error, as must an infinite path length.
        // (That it is now decided from the path length before any dash is made, in
        // microseconds instead of 0.8 s, is not asserted: no timing in tests.)
        let d = Dash::new(vec![179.78125], 5.25);
        for far in [5e300, f64::MAX] {
            let lines = [Polyline {
                points: vec![[0.0, 0.0], [far, -far], [3.0, 4.0]],
                closed: true,
            }];
            assert!(matches!(d.apply(&lines), Err(RasterError::OutOfRange(_))));
        }
        // Just below the cap still dashes: (MAX_DASHES − 1) periods of [1, 1].
        let d = Dash::new(vec![1.0, 1.0], 0.0);
        let l = 2.0 * (MAX_DASHES - 1) as f64;
        let lines = [Polyline {
            points: vec![[0.0, 0.0], [l, 0.0]],
            closed: false,
        }];
        assert_eq!(d.apply(&lines).unwrap().len(), MAX_DASHES - 1);
    }

    #[test]
    fn dash_lengths_match_the_closed_form() {
        let mut rng = Pcg64::seed_from_u64(0xda5_0001);
        for case in 0..400 {
            let k = rng.gen_range(1..5);
            let array: Vec<f64> = (0..k).map(|_| rng.gen_range(0.0..6.0)).collect();
            let offset = rng.gen_range(-20.0..20.0);
            let m = rng.gen_range(2..7);
            let pts: Vec<[f64; 2]> = (0..m)
                .map(|_| [rng.gen_range(0.0..40.0), rng.gen_range(0.0..40.0)])
                .collect();
            let closed = case % 2 == 1;
            let pl = Polyline {
                points: pts,
                closed,
            };
            let dashes = Dash::new(array.clone(), offset)
                .apply(std::slice::from_ref(&pl))
                .unwrap();
            let got: f64 = dashes.iter().map(length).sum();
            let mut pattern = array.clone();
            if pattern.len() % 2 == 1 {
                pattern.extend_from_slice(&array);
            }
            let total: f64 = pattern.iter().sum();
            let big_l = length(&pl);
            let o = offset.rem_euclid(total);
            let want = on_measure(&pattern, o + big_l) - on_measure(&pattern, o);
            assert!(
                (got - want).abs() < 1e-9 * (1.0 + big_l),
                "case {case}: {got} vs {want}"
            );
        }
    }

    #[test]
    fn straight_line_dashes() {
        let pl = Polyline {
            points: vec![[0.0, 0.0], [100.0, 0.0]],
            closed: false,
        };
        let d = Dash::new(vec![7.0, 3.0], 0.0)
            .apply(std::slice::from_ref(&pl))
            .unwrap();
        assert_eq!(d.len(), 10);
        assert_eq!(d[1].points, vec![[10.0, 0.0], [17.0, 0.0]]);
        // An odd pattern repeats: [5] = [5, 5].
        let d = Dash::new(vec![5.0], 2.0)
            .apply(std::slice::from_ref(&pl))
            .unwrap();
        assert_eq!(d[0].points, vec![[0.0, 0.0], [3.0, 0.0]]);
        assert_eq!(d[1].points, vec![[8.0, 0.0], [13.0, 0.0]]);
        // Zero-length dashes are dots.
        let d = Dash::new(vec![0.0, 10.0], 0.0)
            .apply(std::slice::from_ref(&pl))
            .unwrap();
        assert_eq!(d.len(), 11);
        assert!(d.iter().all(|l| l.points[0] == l.points[1]));
        // Zero sum: solid.
        let d = Dash::new(vec![0.0, 0.0], 0.0)
            .apply(std::slice::from_ref(&pl))
            .unwrap();
        assert_eq!(d, vec![pl.clone()]);
        assert!(Dash::new(vec![-1.0, 2.0], 0.0)
            .apply(std::slice::from_ref(&pl))
            .is_err());
        assert!(Dash::new(vec![1.0, f64::NAN], 0.0).apply(&[pl]).is_err());
    }

    #[test]
    fn closed_dash_merges_across_the_start() {
        let sq = Polyline {
            points: vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]],
            closed: true,
        };
        // Period 15 over length 40: on [0,10), [15,25), [30,40) → the last joins the first.
        let d = Dash::new(vec![10.0, 5.0], 0.0).apply(&[sq]).unwrap();
        assert_eq!(d.len(), 2);
        assert_eq!(
            d[0].points,
            vec![[0.0, 0.0 + 10.0], [0.0, 0.0], [10.0, 0.0]],
            "the merged dash runs from (0,10) through the start point"
        );
    }
}
