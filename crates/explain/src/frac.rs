//! Exact fractions for the polygon traces: x at a scan line, 1/m, vertex coordinates on the
//! 1/256 grid.
//!
//! Invariants: a [`Frac`] is always reduced with a positive denominator, so equal values
//! have equal fields and the derived equality is value equality. The traces bound every
//! numerator and denominator (coordinates within ±2^30 px, at most 100 000 scan lines), so
//! the `i128` cross products of a comparison cannot overflow.

use serde::{Serialize, Serializer};
use std::cmp::Ordering;
use std::fmt;

/// An exact rational number `num/den`, reduced, `den > 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Frac {
    num: i128,
    den: i128,
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl Frac {
    /// `num/den` reduced. `den` must not be zero.
    pub fn new(num: i128, den: i128) -> Frac {
        assert!(den != 0, "fraction with zero denominator");
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Frac {
            num: s * num / g,
            den: s * den / g,
        }
    }

    /// The integer `n`.
    pub const fn int(n: i128) -> Frac {
        Frac { num: n, den: 1 }
    }

    /// Numerator (reduced, carries the sign).
    pub const fn num(self) -> i128 {
        self.num
    }

    /// Denominator (reduced, positive).
    pub const fn den(self) -> i128 {
        self.den
    }

    /// `⌊self⌋`.
    pub fn floor(self) -> i128 {
        self.num.div_euclid(self.den)
    }

    /// `⌈self⌉`.
    pub fn ceil(self) -> i128 {
        -((-self.num).div_euclid(self.den))
    }

    /// The nearest integer, halves rounded up (`⌊self + ½⌋`).
    pub fn round_half_up(self) -> i128 {
        (2 * self.num + self.den).div_euclid(2 * self.den)
    }

    /// True when the value is an integer.
    pub fn is_integer(self) -> bool {
        self.den == 1
    }

    /// The nearest `f64` (for drawing only; every decision uses the exact value).
    pub fn to_f64(self) -> f64 {
        self.num as f64 / self.den as f64
    }

    /// Mixed-number form for text: `6 2/3`, `-1 1/3`, `-3/4`, `11`.
    pub fn mixed(self) -> String {
        if self.den == 1 {
            return self.num.to_string();
        }
        let whole = self.num.abs() / self.den;
        let rest = self.num.abs() % self.den;
        let sign = if self.num < 0 { "-" } else { "" };
        if whole == 0 {
            format!("{sign}{rest}/{}", self.den)
        } else {
            format!("{sign}{whole} {rest}/{}", self.den)
        }
    }
}

impl std::ops::Add for Frac {
    type Output = Frac;
    fn add(self, o: Frac) -> Frac {
        Frac::new(self.num * o.den + o.num * self.den, self.den * o.den)
    }
}

impl std::ops::Sub for Frac {
    type Output = Frac;
    fn sub(self, o: Frac) -> Frac {
        Frac::new(self.num * o.den - o.num * self.den, self.den * o.den)
    }
}

impl std::ops::Mul for Frac {
    type Output = Frac;
    fn mul(self, o: Frac) -> Frac {
        Frac::new(self.num * o.num, self.den * o.den)
    }
}

impl Ord for Frac {
    fn cmp(&self, o: &Frac) -> Ordering {
        (self.num * o.den).cmp(&(o.num * self.den))
    }
}

impl PartialOrd for Frac {
    fn partial_cmp(&self, o: &Frac) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}

/// `a/b` form, as written in the JSON: `-3/4`, `20/3`, `11`.
impl fmt::Display for Frac {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

impl Serialize for Frac {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_str(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduces_rounds_and_prints() {
        assert_eq!(Frac::new(6, -8), Frac::new(-3, 4));
        assert_eq!(Frac::new(20, 3).mixed(), "6 2/3");
        assert_eq!(Frac::new(-4, 3).mixed(), "-1 1/3");
        assert_eq!(Frac::new(-3, 4).mixed(), "-3/4");
        assert_eq!(Frac::new(-3, 4).to_string(), "-3/4");
        assert_eq!(Frac::new(22, 2).to_string(), "11");
        assert_eq!(Frac::new(5, 2).round_half_up(), 3);
        assert_eq!(Frac::new(-5, 2).round_half_up(), -2);
        assert_eq!(Frac::new(-1, 3).floor(), -1);
        assert_eq!(Frac::new(-1, 3).ceil(), 0);
        assert!(Frac::new(1, 3) < Frac::new(1, 2));
        assert_eq!(Frac::new(1, 3) + Frac::new(1, 6), Frac::new(1, 2));
    }
}
