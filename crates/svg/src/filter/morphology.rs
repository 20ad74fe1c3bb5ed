//! `feMorphology` (Filter Effects 1 §9.14): each channel's minimum (`erode`) or maximum
//! (`dilate`) over a `2⌈rx⌉ × 2⌈ry⌉` window, capped at the image size, from `x − ⌈rx⌉` to
//! `x + ⌈rx⌉ − 1` (and likewise in y). The specification's window is `2r + 1` wide and
//! centred; resvg's is one pixel narrower, ending before the pixel's right and bottom
//! neighbours at distance `⌈r⌉`, and the suite's references are resvg's. Pixels
//! outside the image are left out of the window, as resvg does, so erosion does not eat in
//! from the image's edges. Min and max over a rectangle are separable: rows, then columns.
//! A radius that is not positive on either axis gives a transparent image. Each pass costs
//! O(1) per pixel, so a radius as wide as the image is as cheap as a small one.

use super::Pixmap;
use usvg::filter::MorphologyOperator;

/// `out[i] = op(line[i − before ..= i + after])`, positions outside the line left out, in
/// O(1) per pixel whatever the window (van Herk 1992, Gil & Werman 1993): the line is padded
/// with the operator's identity and cut into blocks of the window's length `k`; every window
/// then spans at most two blocks, so it is the suffix of one block combined with the prefix
/// of the next.
fn pass(line: &[[u8; 4]], out: &mut [[u8; 4]], before: usize, after: usize, erode: bool) {
    let n = line.len();
    let k = before + after + 1;
    let id = if erode { [255u8; 4] } else { [0u8; 4] };
    let op = |a: [u8; 4], b: [u8; 4]| {
        [0, 1, 2, 3].map(|c| {
            if erode {
                a[c].min(b[c])
            } else {
                a[c].max(b[c])
            }
        })
    };
    // Padded line: `before` identities, the line, then identities up to a whole block.
    let len = (before + n + after).div_ceil(k) * k;
    let at = |j: usize| {
        if j >= before && j < before + n {
            line[j - before]
        } else {
            id
        }
    };
    let mut prefix = vec![id; len];
    let mut suffix = vec![id; len];
    for b in (0..len).step_by(k) {
        let mut acc = id;
        for (j, p) in prefix[b..b + k].iter_mut().enumerate() {
            acc = op(acc, at(b + j));
            *p = acc;
        }
        let mut acc = id;
        for (j, p) in suffix[b..b + k].iter_mut().enumerate().rev() {
            acc = op(acc, at(b + j));
            *p = acc;
        }
    }
    // Output i covers padded positions i ..= i + k − 1.
    for (i, o) in out.iter_mut().enumerate() {
        let end = i + k - 1;
        *o = if i % k == 0 {
            prefix[end]
        } else {
            op(suffix[i], prefix[end])
        };
    }
}

pub(crate) fn apply(mut p: Pixmap, op: MorphologyOperator, rx: f64, ry: f64) -> Pixmap {
    if !(rx > 0.0 && ry > 0.0) || p.width == 0 || p.height == 0 {
        return Pixmap::new(p.width, p.height);
    }
    let erode = op == MorphologyOperator::Erode;
    let (w, h) = (p.width, p.height);
    // The window as resvg sizes it: columns = min(2⌈r⌉, size), target at columns/2.
    let span = |r: f64, len: usize| {
        let cols = ((r.ceil().min(1.0e9) as usize) * 2).min(len);
        let target = cols / 2;
        (target, cols - target - 1)
    };
    let (bx, ax) = span(rx, w);
    let (by, ay) = span(ry, h);
    let mut line = vec![[0u8; 4]; w.max(h)];
    for row in p.px.chunks_exact_mut(w) {
        line[..w].copy_from_slice(row);
        pass(&line[..w], row, bx, ax, erode);
    }
    let mut col = vec![[0u8; 4]; h];
    for x in 0..w {
        for (y, v) in line[..h].iter_mut().enumerate() {
            *v = p.px[y * w + x];
        }
        pass(&line[..h], &mut col, by, ay, erode);
        for (y, v) in col.iter().enumerate() {
            p.px[y * w + x] = *v;
        }
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Separable min/max equals the direct 2-D window, `2⌈r⌉` wide and ending at `+⌈r⌉ − 1`
    /// (rx 1.5: x − 2 ..= x + 1; ry 1: y − 1 ..= y).
    #[test]
    fn separable_equals_the_direct_window() {
        let (w, h) = (9, 7);
        let mut p = Pixmap::new(w, h);
        for (i, q) in p.px.iter_mut().enumerate() {
            let v = ((i * 73 + 11) % 256) as u8;
            *q = [v / 2, v / 3, v / 4, v];
        }
        for erode in [true, false] {
            let op = if erode {
                MorphologyOperator::Erode
            } else {
                MorphologyOperator::Dilate
            };
            let got = apply(p.clone(), op, 1.5, 1.0);
            for y in 0..h as i64 {
                for x in 0..w as i64 {
                    let mut acc = if erode { [255u8; 4] } else { [0u8; 4] };
                    for yy in y - 1..=y {
                        for xx in x - 2..=x + 1 {
                            if xx < 0 || yy < 0 || xx >= w as i64 || yy >= h as i64 {
                                continue;
                            }
                            let q = p.px[yy as usize * w + xx as usize];
                            for k in 0..4 {
                                acc[k] = if erode {
                                    acc[k].min(q[k])
                                } else {
                                    acc[k].max(q[k])
                                };
                            }
                        }
                    }
                    assert_eq!(got.px[y as usize * w + x as usize], acc, "{x},{y}");
                }
            }
        }
    }
}
