//! [`SceneError`]: one line, `file:line:column: message`.
//!
//! Lines and columns are 1-based. The column counts Unicode scalar values (characters) from
//! the start of the line, so it matches what an editor shows for any UTF-8 text. Both are
//! computed from the byte offset of the offending key or value.

use std::fmt;
use std::ops::Range;

/// A scene-file error with its location.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneError {
    /// The file name as given to the parser (e.g. `scene.toml`).
    pub file: String,
    /// 1-based line and column, or `None` when the error is about the file as a whole
    /// (it cannot be read).
    pub location: Option<(usize, usize)>,
    /// What is wrong.
    pub message: String,
}

impl SceneError {
    /// An error at byte offset `offset` of `text`.
    pub fn at(file: &str, text: &str, offset: usize, message: impl Into<String>) -> Self {
        Self {
            file: file.to_owned(),
            location: Some(line_col(text, offset)),
            message: message.into(),
        }
    }

    /// The 1-based line of the error, if it has one.
    pub fn line(&self) -> Option<usize> {
        self.location.map(|(l, _)| l)
    }

    /// The 1-based column of the error, if it has one.
    pub fn column(&self) -> Option<usize> {
        self.location.map(|(_, c)| c)
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Messages quote user text (keys, names, paths): control characters are escaped so
        // that the error stays one line and sends nothing raw to a terminal.
        let file = escape_controls(&self.file);
        let message = escape_controls(&self.message);
        match self.location {
            Some((line, col)) => write!(f, "{file}:{line}:{col}: {message}"),
            None => write!(f, "{file}: {message}"),
        }
    }
}

/// `s` with every control character (newline, ESC, DEL, C1 controls, ...) written as
/// `{:?}` would write it (`\n`, `\u{1b}`); everything else unchanged.
pub fn escape_controls(s: &str) -> String {
    if !s.chars().any(char::is_control) {
        return s.to_owned();
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        if c.is_control() {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

/// A number for a message, compactly: integers below 10^15 as integers, magnitudes in
/// [10^-4, 10^15) in plain notation, anything else in exponent notation (`1e308`, not
/// 309 digits). Every form is the shortest that reads back to the same `f64`.
pub fn fmt_number(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() || a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

impl std::error::Error for SceneError {}

/// The 1-based (line, column) of byte `offset` in `text`. Offsets past the end, or inside a
/// multi-byte character, are clamped to the nearest character boundary at or before them.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.bytes().filter(|&b| b == b'\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let col = text[line_start..offset].chars().count() + 1;
    (line, col)
}

/// A byte span, as `toml` reports it.
pub(crate) type Span = Range<usize>;
