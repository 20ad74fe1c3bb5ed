//! Reading and writing NumPy `.npy` float arrays (format versions 1.0, 2.0 and 3.0 read,
//! 1.0 written), for `scanray rays`.
//!
//! Layout: the magic `\x93NUMPY`, a major and minor version byte, the header length (u16
//! little-endian for 1.0, u32 for 2.0 and 3.0), then the header, a Python dict literal such
//! as `{'descr': '<f4', 'fortran_order': False, 'shape': (3, 6), }`, then the data.
//!
//! Invariants: [`parse_npy_header`] reads only the header, so that a caller can check the
//! size the header implies against the file's size before reading the data; [`parse_npy`]
//! accepts exactly that many data bytes (a short file and trailing bytes are both errors),
//! so memory is bounded by the input's length whatever the header claims. Only `f4` and
//! `f8` of either byte order are accepted; headers longer than [`MAX_HEADER_BYTES`] are
//! refused. [`for_each_row`] decodes the data bytes row by row straight from the file's
//! buffer (no intermediate array), and [`npy_header`] writes numpy's own header layout
//! (padded with spaces to a multiple of 64 bytes, ending in a newline), so that writers can
//! append raw little-endian data after it.

use std::fmt;

/// The longest header accepted, in bytes (numpy writes fewer than 128 for 2D arrays).
pub const MAX_HEADER_BYTES: usize = 1 << 16;

/// Why an `.npy` could not be read; one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NpyError(pub String);

impl fmt::Display for NpyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for NpyError {}

fn err<T>(m: impl Into<String>) -> Result<T, NpyError> {
    Err(NpyError(m.into()))
}

/// What an `.npy` header says.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NpyHeader {
    /// Byte offset of the data (magic, version, length field and header included).
    pub data_offset: usize,
    /// The array's shape.
    pub shape: Vec<u64>,
    /// Bytes per element: 4 (`f4`) or 8 (`f8`).
    pub item_size: usize,
    /// Big-endian data (`>`).
    pub big_endian: bool,
    /// Fortran (column-major) order.
    pub fortran_order: bool,
}

impl NpyHeader {
    /// The number of elements the shape implies, if it fits in `u64` (0 whenever a
    /// dimension is 0, however large the others).
    pub fn elements(&self) -> Option<u64> {
        if self.shape.contains(&0) {
            return Some(0);
        }
        self.shape.iter().try_fold(1u64, |a, &d| a.checked_mul(d))
    }

    /// The number of data bytes the header implies (as `u128`: it cannot overflow).
    pub fn data_bytes(&self) -> u128 {
        self.shape.iter().fold(self.item_size as u128, |a, &d| {
            a.saturating_mul(u128::from(d))
        })
    }

    /// The whole file size the header implies.
    pub fn file_bytes(&self) -> u128 {
        self.data_bytes().saturating_add(self.data_offset as u128)
    }

    /// `f4`/`f8` with the byte order, for messages (`<f4`).
    pub fn descr(&self) -> String {
        format!(
            "{}f{}",
            if self.big_endian { '>' } else { '<' },
            self.item_size
        )
    }
}

/// A decoded float array: its shape and its values in file order (f8 narrowed to f32).
#[derive(Debug, Clone, PartialEq)]
pub struct NpyArray {
    /// The header.
    pub header: NpyHeader,
    /// The values, in the file's order.
    pub values: Vec<f32>,
}

/// Parses the header at the start of `bytes` (which may hold only a prefix of the file).
pub fn parse_npy_header(bytes: &[u8]) -> Result<NpyHeader, NpyError> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return err("not a .npy file (no \\x93NUMPY magic)");
    }
    let (len, start) = match bytes[6] {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 => {
            let Some(b) = bytes.get(8..12) else {
                return err("the file ends inside the header length");
            };
            (u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize, 12)
        }
        v => return err(format!("unsupported .npy version {v}.{}", bytes[7])),
    };
    if len > MAX_HEADER_BYTES {
        return err(format!(
            "the header is {len} bytes, over the limit of {MAX_HEADER_BYTES}"
        ));
    }
    let Some(raw) = bytes.get(start..start + len) else {
        return err(format!(
            "the file ends inside the header ({len} bytes declared, {} present)",
            bytes.len().saturating_sub(start)
        ));
    };
    let text =
        std::str::from_utf8(raw).map_err(|_| NpyError("the header is not UTF-8 text".into()))?;
    let dict = Dict::parse(text)?;
    let descr = dict
        .descr
        .ok_or_else(|| NpyError("the header has no 'descr'".into()))?;
    let (big_endian, item_size) = match descr.as_str() {
        "<f4" | "=f4" => (false, 4),
        "<f8" | "=f8" => (false, 8),
        ">f4" => (true, 4),
        ">f8" => (true, 8),
        other => {
            return err(format!(
                "expected float32 or float64 data, found dtype '{}'",
                other.escape_debug()
            ))
        }
    };
    Ok(NpyHeader {
        data_offset: start + len,
        shape: dict
            .shape
            .ok_or_else(|| NpyError("the header has no 'shape'".into()))?,
        item_size,
        big_endian,
        fortran_order: dict
            .fortran_order
            .ok_or_else(|| NpyError("the header has no 'fortran_order'".into()))?,
    })
}

/// Parses a whole `.npy` file of `f4` or `f8` values. The data must be exactly as long as
/// the header's shape says.
pub fn parse_npy(bytes: &[u8]) -> Result<NpyArray, NpyError> {
    let header = parse_npy_header(bytes)?;
    let have = (bytes.len() - header.data_offset) as u128;
    let need = header.data_bytes();
    if have < need {
        return err(format!(
            "the header says shape {:?} of {} ({need} data bytes), but the file holds only {have}",
            header.shape,
            header.descr()
        ));
    }
    if have > need {
        return err(format!(
            "{} trailing bytes after the {need} data bytes the header describes",
            have - need
        ));
    }
    let data = &bytes[header.data_offset..];
    let big = header.big_endian;
    let values = if header.item_size == 4 {
        data.chunks_exact(4)
            .map(|c| {
                let b = [c[0], c[1], c[2], c[3]];
                if big {
                    f32::from_be_bytes(b)
                } else {
                    f32::from_le_bytes(b)
                }
            })
            .collect()
    } else {
        data.chunks_exact(8)
            .map(|c| {
                let b = [c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]];
                (if big {
                    f64::from_be_bytes(b)
                } else {
                    f64::from_le_bytes(b)
                }) as f32
            })
            .collect()
    };
    Ok(NpyArray { header, values })
}

/// Calls `f` with each row of `W` values (f8 narrowed to f32) of the data bytes `data` of
/// an array with `header` (`data` must hold whole rows; a partial last row is ignored, so
/// callers check the length first). One pass over the bytes, no intermediate array.
pub fn for_each_row<const W: usize>(header: &NpyHeader, data: &[u8], mut f: impl FnMut([f32; W])) {
    let big = header.big_endian;
    if header.item_size == 4 {
        for row in data.chunks_exact(4 * W) {
            f(std::array::from_fn(|k| {
                let b = [row[4 * k], row[4 * k + 1], row[4 * k + 2], row[4 * k + 3]];
                if big {
                    f32::from_be_bytes(b)
                } else {
                    f32::from_le_bytes(b)
                }
            }));
        }
    } else {
        for row in data.chunks_exact(8 * W) {
            f(std::array::from_fn(|k| {
                let c = &row[8 * k..8 * k + 8];
                let b = [c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]];
                (if big {
                    f64::from_be_bytes(b)
                } else {
                    f64::from_le_bytes(b)
                }) as f32
            }));
        }
    }
}

/// The version 1.0 header of a C-ordered little-endian array of `shape` with `descr`
/// (`"<f4"` or `"<f8"`), as numpy writes it: magic, version, length, the dict padded with
/// spaces so that the data starts at a multiple of 64 bytes, and a newline.
pub fn npy_header(descr: &str, shape: &[u64]) -> Vec<u8> {
    let dims = match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    };
    let mut dict = format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {dims}, }}");
    let pad = (64 - (10 + dict.len() + 1) % 64) % 64;
    dict.push_str(&" ".repeat(pad));
    dict.push('\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
    out.extend_from_slice(dict.as_bytes());
    out
}

/// The three keys of the header dict.
#[derive(Default)]
struct Dict {
    descr: Option<String>,
    fortran_order: Option<bool>,
    shape: Option<Vec<u64>>,
}

impl Dict {
    fn parse(text: &str) -> Result<Self, NpyError> {
        let bad = |what: &str| NpyError(format!("malformed header: {what}"));
        let t = text.trim_end_matches(['\n', ' ', '\0']).trim();
        let inner = t
            .strip_prefix('{')
            .and_then(|s| s.strip_suffix('}'))
            .ok_or_else(|| bad("not a {...} dict"))?;
        let mut d = Dict::default();
        let mut rest = inner.trim_start();
        while !rest.is_empty() {
            let (key, r) = quoted(rest).ok_or_else(|| bad("expected a quoted key"))?;
            let r = r
                .trim_start()
                .strip_prefix(':')
                .ok_or_else(|| bad("expected ':'"))?
                .trim_start();
            rest = match key {
                "descr" => {
                    let (v, r) = quoted(r).ok_or_else(|| bad("'descr' must be a string"))?;
                    d.descr = Some(v.to_owned());
                    r
                }
                "fortran_order" => {
                    if let Some(r) = r.strip_prefix("True") {
                        d.fortran_order = Some(true);
                        r
                    } else if let Some(r) = r.strip_prefix("False") {
                        d.fortran_order = Some(false);
                        r
                    } else {
                        return Err(bad("'fortran_order' must be True or False"));
                    }
                }
                "shape" => {
                    let r = r
                        .strip_prefix('(')
                        .ok_or_else(|| bad("'shape' must be a tuple"))?;
                    let end = r.find(')').ok_or_else(|| bad("unclosed 'shape' tuple"))?;
                    let dims = r[..end]
                        .split(',')
                        .map(str::trim)
                        .filter(|s| !s.is_empty())
                        .map(|s| s.trim_end_matches('L').parse::<u64>())
                        .collect::<Result<Vec<_>, _>>()
                        .map_err(|_| bad("'shape' must hold non-negative integers"))?;
                    d.shape = Some(dims);
                    &r[end + 1..]
                }
                other => return Err(bad(&format!("unknown key '{}'", other.escape_debug()))),
            };
            rest = rest.trim_start();
            rest = rest.strip_prefix(',').unwrap_or(rest).trim_start();
        }
        Ok(d)
    }
}

/// A `'...'` or `"..."` string at the start of `s` and the text after it.
fn quoted(s: &str) -> Option<(&str, &str)> {
    let q = s.chars().next().filter(|&c| c == '\'' || c == '"')?;
    let end = s[1..].find(q)? + 1;
    Some((&s[1..end], &s[end + 1..]))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn npy(header: &str, data: &[u8]) -> Vec<u8> {
        let mut h = header.to_owned();
        let pad = (64 - (10 + h.len() + 1) % 64) % 64;
        h.push_str(&" ".repeat(pad));
        h.push('\n');
        let mut b = b"\x93NUMPY\x01\x00".to_vec();
        b.extend_from_slice(&(h.len() as u16).to_le_bytes());
        b.extend_from_slice(h.as_bytes());
        b.extend_from_slice(data);
        b
    }

    #[test]
    fn reads_f4_and_f8_of_both_orders() {
        let le: Vec<u8> = [1.5f32, -2.0]
            .iter()
            .flat_map(|x| x.to_le_bytes())
            .collect();
        let a = parse_npy(&npy(
            "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 2), }",
            &le,
        ))
        .unwrap();
        assert_eq!(a.values, [1.5, -2.0]);
        assert_eq!(a.header.shape, [1, 2]);
        let be: Vec<u8> = [1.5f64, -2.0]
            .iter()
            .flat_map(|x| x.to_be_bytes())
            .collect();
        let a = parse_npy(&npy(
            "{'shape': (2,), 'descr': '>f8', 'fortran_order': False}",
            &be,
        ))
        .unwrap();
        assert_eq!(a.values, [1.5, -2.0]);
    }

    #[test]
    fn short_long_and_huge_files_are_errors() {
        let h = "{'descr': '<f4', 'fortran_order': False, 'shape': (1000000000000, 6), }";
        let e = parse_npy(&npy(h, &[0; 24])).unwrap_err().0;
        assert!(
            e.contains("24000000000000 data bytes") && e.contains("holds only 24"),
            "{e}"
        );
        let h = "{'descr': '<f4', 'fortran_order': False, 'shape': (1, 1), }";
        let e = parse_npy(&npy(h, &[0; 5])).unwrap_err().0;
        assert!(e.contains("1 trailing bytes"), "{e}");
        let e = parse_npy(&npy(
            "{'descr': '<i4', 'fortran_order': False, 'shape': (1,), }",
            &[0; 4],
        ))
        .unwrap_err()
        .0;
        assert!(e.contains("'<i4'"), "{e}");
        assert!(parse_npy(b"\x93NUMPY\x01\x00\xff").is_err());
        assert!(parse_npy(b"").is_err());
    }

    #[test]
    fn a_zero_dimension_means_no_elements_however_large_the_others() {
        // Found by fuzzing: the product of the dimensions before the 0 overflows u64.
        let shape = vec![999_999_999_999u64, 100_000_000_000_010, 0, 600_000, 6];
        let h = npy_header("<f4", &shape);
        let a = parse_npy(&h).unwrap();
        assert_eq!(a.header.elements(), Some(0));
        assert!(a.values.is_empty());
        assert_eq!(a.header.file_bytes(), h.len() as u128);
        let big = NpyHeader {
            shape: vec![u64::MAX, 2],
            ..a.header.clone()
        };
        assert_eq!(big.elements(), None);
    }

    #[test]
    fn written_headers_read_back_and_rows_decode() {
        for shape in [vec![3u64, 4], vec![0, 1], vec![7], vec![123_456_789, 4]] {
            let h = npy_header("<f4", &shape);
            assert_eq!(h.len() % 64, 0, "{shape:?}");
            assert_eq!(*h.last().unwrap(), b'\n');
            let back = parse_npy_header(&h).unwrap();
            assert_eq!(
                (back.shape, back.item_size, back.data_offset),
                (shape, 4, h.len())
            );
            assert!(!back.big_endian && !back.fortran_order);
        }
        let vals = [1.5f32, -2.0, 3.25, 0.0, f32::INFINITY, -7.5];
        for (descr, bytes) in [
            (
                "'<f4'",
                vals.iter()
                    .flat_map(|x| x.to_le_bytes())
                    .collect::<Vec<u8>>(),
            ),
            (
                "'>f8'",
                vals.iter()
                    .flat_map(|&x| f64::from(x).to_be_bytes())
                    .collect(),
            ),
        ] {
            let a = parse_npy(&npy(
                &format!("{{'descr': {descr}, 'fortran_order': False, 'shape': (2, 3), }}"),
                &bytes,
            ))
            .unwrap();
            let mut rows = Vec::new();
            for_each_row::<3>(&a.header, &bytes, |r| rows.push(r));
            assert_eq!(rows, [[1.5, -2.0, 3.25], [0.0, f32::INFINITY, -7.5]]);
            assert_eq!(rows.concat(), a.values);
        }
    }
}
