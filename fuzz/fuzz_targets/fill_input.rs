// Shared decoding of fuzz bytes into polygon-fill inputs (included by the polygon targets).

use scanray_raster::{FillRule, Rect};

pub struct Input {
    pub contours: Vec<Vec<[f64; 2]>>,
    pub rule: FillRule,
    pub clip: Rect,
}

/// Bytes → (contours, rule, clip). Each vertex starts with a tag byte: bit 7 starts a new
/// contour; the low 2 bits pick raw f64 bits (NaN, ∞, huge, subnormal), i16/256 (ties on
/// the 1/256 grid), i16/2 (pixel centres and edges) or i32 scaled to ±1e9.
pub fn decode(data: &[u8]) -> Option<Input> {
    if data.len() < 5 {
        return None;
    }
    let rule = if data[0] & 1 == 0 {
        FillRule::NonZero
    } else {
        FillRule::EvenOdd
    };
    let x0 = data[1] as i8 as i32;
    let y0 = data[2] as i8 as i32;
    let clip = if data[0] & 2 != 0 {
        Rect::new(i32::MIN, y0, i32::MAX, y0 + (data[4] % 48) as i32)
    } else {
        Rect::new(
            x0,
            y0,
            x0 + (data[3] % 64) as i32,
            y0 + (data[4] % 48) as i32,
        )
    };
    let mut contours: Vec<Vec<[f64; 2]>> = vec![Vec::new()];
    let mut rest = &data[5..];
    while let Some((&tag, tail)) = rest.split_first() {
        if tag & 0x80 != 0 && !contours.last().unwrap().is_empty() {
            contours.push(Vec::new());
        }
        let need = match tag & 3 {
            0 => 16,
            1 | 2 => 4,
            _ => 8,
        };
        if tail.len() < need {
            break;
        }
        let (b, t) = tail.split_at(need);
        let p = match tag & 3 {
            0 => [
                f64::from_le_bytes(b[..8].try_into().unwrap()),
                f64::from_le_bytes(b[8..].try_into().unwrap()),
            ],
            1 => [
                i16::from_le_bytes([b[0], b[1]]) as f64 / 256.0,
                i16::from_le_bytes([b[2], b[3]]) as f64 / 256.0,
            ],
            2 => [
                i16::from_le_bytes([b[0], b[1]]) as f64 / 2.0,
                i16::from_le_bytes([b[2], b[3]]) as f64 / 2.0,
            ],
            _ => [
                i32::from_le_bytes(b[..4].try_into().unwrap()) as f64 * (1e9 / i32::MAX as f64),
                i32::from_le_bytes(b[4..].try_into().unwrap()) as f64 * (1e9 / i32::MAX as f64),
            ],
        };
        contours.last_mut().unwrap().push(p);
        rest = t;
    }
    Some(Input {
        contours,
        rule,
        clip,
    })
}
