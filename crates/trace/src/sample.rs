//! The pixel sample pattern: stratified, jittered, seeded per pixel.
//!
//! For `n` samples in pixel (i, j), sample `s` (0-based) has offset (sx, sy) ∈ [0,1)²:
//! - n = 1: (½, ½), the pixel centre.
//! - n = m² a perfect square: the m × m grid, cell (s mod m, s div m) — column from the
//!   left, row from the top — jittered uniformly inside the cell:
//!   sx = (s mod m + ξ₁)/m, sy = (s div m + ξ₂)/m.
//! - otherwise, n-rooks (Latin hypercube): sx = (s + ξ₁)/n, sy = (π(s) + ξ₂)/n, with the
//!   permutation π(s) = (s·g) mod n, where g is the integer nearest n/φ (φ the golden ratio)
//!   that is coprime to n (searching g, g+1, …), so each row and each column of the n × n
//!   grid holds exactly one sample.
//!
//! The jitter (ξ₁, ξ₂) ∈ [0,1)² comes from SplitMix64 (Steele, Lea and Flood 2014) seeded
//! with `key = i + 2³²·j` and advanced per sample: state = mix(key) + (s + 1)·0x9E3779B97F4A7C15,
//! ξ₁ = top 53 bits of mix(state), ξ₂ = top 53 bits of mix(state + 0x9E3779B97F4A7C15), each
//! scaled by 2⁻⁵³. It depends only on (i, j, s), so any thread count or tile order gives
//! bit-identical images.

/// SplitMix64's increment (2⁶⁴/φ).
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// SplitMix64's output function (a bijective 64-bit mixer).
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[inline]
fn unit(bits: u64) -> f64 {
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// The jitter pair (ξ₁, ξ₂) ∈ [0,1)² of sample `s` of pixel (i, j).
#[inline]
pub fn jitter(i: u32, j: u32, s: u32) -> (f64, f64) {
    let key = i as u64 | (j as u64) << 32;
    let state = mix64(key).wrapping_add((s as u64 + 1).wrapping_mul(GOLDEN));
    (unit(mix64(state)), unit(mix64(state.wrapping_add(GOLDEN))))
}

/// A sample pattern for `n` samples per pixel, with its precomputed constants.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SamplePattern {
    n: u32,
    /// √n when n is a perfect square, else 0.
    grid: u32,
    /// The n-rooks multiplier g (coprime to n).
    g: u32,
}

fn gcd(mut a: u64, mut b: u64) -> u64 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl SamplePattern {
    /// The pattern for `n >= 1` samples (0 is treated as 1).
    pub fn new(n: u32) -> Self {
        let n = n.max(1);
        let r = (n as f64).sqrt().round() as u32;
        let grid = if r as u64 * r as u64 == n as u64 {
            r
        } else {
            0
        };
        let phi = (1.0 + 5f64.sqrt()) / 2.0;
        let mut g = ((n as f64 / phi).round() as u64).max(1);
        while gcd(g, n as u64) != 1 {
            g += 1;
        }
        Self {
            n,
            grid,
            g: g as u32,
        }
    }

    /// Samples per pixel.
    pub fn count(&self) -> u32 {
        self.n
    }

    /// The offset (sx, sy) ∈ [0,1)² of sample `s < n` of pixel (i, j).
    #[inline]
    pub fn offset(&self, i: u32, j: u32, s: u32) -> (f64, f64) {
        if self.n == 1 {
            return (0.5, 0.5);
        }
        let (x1, x2) = jitter(i, j, s);
        let (cx, cy, m) = if self.grid > 0 {
            (s % self.grid, s / self.grid, self.grid)
        } else {
            let py = (s as u64 * self.g as u64 % self.n as u64) as u32;
            (s, py, self.n)
        };
        let m = m as f64;
        // min keeps the offset below 1 if (c + ξ)/m rounds up to 1
        let below_one = 1.0 - f64::EPSILON / 2.0;
        (
            ((cx as f64 + x1) / m).min(below_one),
            ((cy as f64 + x2) / m).min(below_one),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strata_hold_one_sample_each() {
        for n in [2u32, 3, 4, 5, 6, 8, 9, 12, 16, 25] {
            let p = SamplePattern::new(n);
            let m = if p.grid > 0 { p.grid } else { n };
            let mut cells = std::collections::HashSet::new();
            let mut rows = std::collections::HashSet::new();
            for s in 0..n {
                let (x, y) = p.offset(7, 11, s);
                assert!((0.0..1.0).contains(&x) && (0.0..1.0).contains(&y));
                let c = ((x * m as f64) as u32, (y * m as f64) as u32);
                assert!(cells.insert(c), "n={n}: two samples in cell {c:?}");
                if p.grid == 0 {
                    assert!(rows.insert(c.1), "n={n}: two samples in row {}", c.1);
                }
            }
        }
        assert_eq!(SamplePattern::new(1).offset(3, 4, 0), (0.5, 0.5));
    }
}
