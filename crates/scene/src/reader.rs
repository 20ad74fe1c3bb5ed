//! Typed reading of a spanned TOML table: the one place that turns [`Node`]s into numbers,
//! vectors and strings, and that reports unknown, missing, mistyped and non-finite values at
//! their exact location.
//!
//! Invariant: every error names the dotted path of the value (`objects[2].radius`) and points
//! at the key or value it is about; a missing key points at its table.

use crate::error::{fmt_number, SceneError, Span};
use crate::node::{Key, Node};
use glam::DVec3;
use toml::Spanned;

/// The text being parsed, for turning spans into line and column.
#[derive(Debug, Clone, Copy)]
pub struct Source<'a> {
    /// File name for messages.
    pub file: &'a str,
    /// The whole text.
    pub text: &'a str,
}

impl Source<'_> {
    /// An error at the start of `span`.
    pub fn error(&self, span: &Span, message: impl Into<String>) -> SceneError {
        SceneError::at(self.file, self.text, span.start, message)
    }
}

/// Reads one TOML table whose dotted path is `path` (`camera`, `objects[3]`).
#[derive(Debug, Clone)]
pub struct TableReader<'a> {
    src: Source<'a>,
    path: String,
    span: Span,
    entries: &'a [(Key, Spanned<Node>)],
}

impl<'a> TableReader<'a> {
    /// Wraps `node`, which must be a table. The document root has the empty path.
    pub fn new(
        src: Source<'a>,
        path: impl Into<String>,
        node: &'a Spanned<Node>,
    ) -> Result<Self, SceneError> {
        let path = path.into();
        match node.get_ref() {
            Node::Table(entries) => Ok(Self {
                src,
                path,
                span: node.span(),
                entries,
            }),
            other => Err(src.error(
                &node.span(),
                format!("{path}: expected a table, found {}", other.type_name()),
            )),
        }
    }

    /// The table's dotted path.
    pub fn path(&self) -> &str {
        &self.path
    }

    /// The table's span.
    pub fn span(&self) -> Span {
        self.span.clone()
    }

    /// The source text.
    pub fn source(&self) -> Source<'a> {
        self.src
    }

    /// An error at `span`, prefixed with this table's path.
    pub fn error(&self, span: &Span, message: impl std::fmt::Display) -> SceneError {
        if self.path.is_empty() {
            self.src.error(span, message.to_string())
        } else {
            self.src.error(span, format!("{}: {message}", self.path))
        }
    }

    /// The keys in document order.
    pub fn keys(&self) -> impl Iterator<Item = &'a Key> {
        self.entries.iter().map(|(k, _)| k)
    }

    /// Fails at the first key that is not in `allowed`.
    pub fn allow(&self, allowed: &[&str]) -> Result<(), SceneError> {
        for key in self.keys() {
            if !allowed.contains(&key.get_ref().as_str()) {
                return Err(self.error(
                    &key.span(),
                    format!(
                        "unknown key `{}` (expected one of: {})",
                        key.get_ref(),
                        allowed.join(", ")
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The value of `key`, if present.
    pub fn get(&self, key: &str) -> Option<&'a Spanned<Node>> {
        self.entries
            .iter()
            .find(|(k, _)| k.get_ref() == key)
            .map(|(_, v)| v)
    }

    /// The span of `key` itself, if present.
    pub fn key_span(&self, key: &str) -> Option<Span> {
        self.entries
            .iter()
            .find(|(k, _)| k.get_ref() == key)
            .map(|(k, _)| k.span())
    }

    /// The value of `key`, or a "missing key" error at the table.
    pub fn required(&self, key: &str) -> Result<&'a Spanned<Node>, SceneError> {
        self.get(key)
            .ok_or_else(|| self.error(&self.span, format!("missing key `{key}`")))
    }

    fn child_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// An optional finite number (integer or float).
    pub fn number(&self, key: &str) -> Result<Option<f64>, SceneError> {
        self.get(key)
            .map(|v| number(self.src, &self.child_path(key), v))
            .transpose()
    }

    /// A required finite number.
    pub fn req_number(&self, key: &str) -> Result<f64, SceneError> {
        number(self.src, &self.child_path(key), self.required(key)?)
    }

    /// An optional `[x, y, z]` of finite numbers.
    pub fn vec3(&self, key: &str) -> Result<Option<DVec3>, SceneError> {
        self.get(key)
            .map(|v| vec3(self.src, &self.child_path(key), v))
            .transpose()
    }

    /// A required `[x, y, z]`.
    pub fn req_vec3(&self, key: &str) -> Result<DVec3, SceneError> {
        vec3(self.src, &self.child_path(key), self.required(key)?)
    }

    /// A required array of `[x, y, z]` points.
    pub fn req_points(&self, key: &str) -> Result<Vec<DVec3>, SceneError> {
        let path = self.child_path(key);
        let node = self.required(key)?;
        array(self.src, &path, node)?
            .iter()
            .enumerate()
            .map(|(i, p)| vec3(self.src, &format!("{path}[{i}]"), p))
            .collect()
    }

    /// An optional non-negative integer that fits in `u32`.
    pub fn u32(&self, key: &str) -> Result<Option<u32>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(None);
        };
        let path = self.child_path(key);
        match v.get_ref() {
            Node::Integer(i) => u32::try_from(*i).map(Some).map_err(|_| {
                self.src.error(
                    &v.span(),
                    format!("{path}: {i} is out of range (0..={})", u32::MAX),
                )
            }),
            other => Err(self.src.error(
                &v.span(),
                format!("{path}: expected an integer, found {}", other.type_name()),
            )),
        }
    }

    /// A required `u32`.
    pub fn req_u32(&self, key: &str) -> Result<u32, SceneError> {
        self.required(key)?;
        self.u32(key).map(|v| v.unwrap_or_default())
    }

    /// A required string, with the span of its value.
    pub fn req_string(&self, key: &str) -> Result<(&'a str, Span), SceneError> {
        let v = self.required(key)?;
        match v.get_ref() {
            Node::String(s) => Ok((s.as_str(), v.span())),
            other => Err(self.src.error(
                &v.span(),
                format!(
                    "{}: expected a string, found {}",
                    self.child_path(key),
                    other.type_name()
                ),
            )),
        }
    }

    /// A sub-table `key`, if present.
    pub fn table(&self, key: &str) -> Result<Option<TableReader<'a>>, SceneError> {
        self.get(key)
            .map(|v| TableReader::new(self.src, self.child_path(key), v))
            .transpose()
    }

    /// An optional array of tables (`[[key]]`), each with its index in the path.
    pub fn tables(&self, key: &str) -> Result<Vec<TableReader<'a>>, SceneError> {
        let Some(v) = self.get(key) else {
            return Ok(Vec::new());
        };
        array(self.src, &self.child_path(key), v)?
            .iter()
            .enumerate()
            .map(|(i, t)| TableReader::new(self.src, format!("{key}[{i}]"), t))
            .collect()
    }

    /// The entries of the table as (key, sub-table) pairs, for `[materials.NAME]`.
    pub fn named_tables(&self) -> Result<Vec<(&'a Key, TableReader<'a>)>, SceneError> {
        self.entries
            .iter()
            .map(|(k, v)| {
                TableReader::new(self.src, self.child_path(k.get_ref()), v).map(|t| (k, t))
            })
            .collect()
    }
}

/// The largest magnitude a scene number may have. Geometry squares and multiplies its
/// numbers (a sphere's r², a plane's n·p, the camera basis), so 10^30 keeps every product
/// of a few of them far from overflow in f64.
pub const MAX_MAGNITUDE: f64 = 1e30;
/// The smallest non-zero magnitude a scene number may have: 10^-30, the mirror of
/// [`MAX_MAGNITUDE`], so that squares and products stay normal numbers (subnormals and
/// underflow to zero would turn a tiny radius into silent misses).
pub const MIN_MAGNITUDE: f64 = 1e-30;

/// A finite number from an integer or float node, zero or of magnitude in
/// [[`MIN_MAGNITUDE`], [`MAX_MAGNITUDE`]].
pub fn number(src: Source<'_>, path: &str, node: &Spanned<Node>) -> Result<f64, SceneError> {
    let x = match *node.get_ref() {
        // i64 -> f64 rounds beyond 2^53, which is far outside any useful coordinate.
        Node::Integer(i) => i as f64,
        Node::Float(x) if x.is_finite() => x,
        Node::Float(x) => {
            return Err(src.error(
                &node.span(),
                format!("{path}: {x} is not allowed (numbers must be finite)"),
            ))
        }
        ref other => {
            return Err(src.error(
                &node.span(),
                format!("{path}: expected a number, found {}", other.type_name()),
            ))
        }
    };
    let shown = fmt_number(x);
    if x.abs() > MAX_MAGNITUDE {
        return Err(src.error(
            &node.span(),
            format!("{path}: {shown} is out of range (the limit is ±1e30)"),
        ));
    }
    if x != 0.0 && x.abs() < MIN_MAGNITUDE {
        let kind = if x.abs() < f64::MIN_POSITIVE {
            "subnormal, "
        } else {
            ""
        };
        return Err(src.error(
            &node.span(),
            format!("{path}: {shown} is too small ({kind}non-zero numbers must be at least 1e-30 in magnitude)"),
        ));
    }
    Ok(x)
}

fn array<'a>(
    src: Source<'_>,
    path: &str,
    node: &'a Spanned<Node>,
) -> Result<&'a [Spanned<Node>], SceneError> {
    match node.get_ref() {
        Node::Array(items) => Ok(items),
        other => Err(src.error(
            &node.span(),
            format!("{path}: expected an array, found {}", other.type_name()),
        )),
    }
}

/// An `[x, y, z]` of finite numbers.
pub fn vec3(src: Source<'_>, path: &str, node: &Spanned<Node>) -> Result<DVec3, SceneError> {
    let items = array(src, path, node)?;
    if items.len() != 3 {
        return Err(src.error(
            &node.span(),
            format!(
                "{path}: expected 3 numbers [x, y, z], found {}",
                items.len()
            ),
        ));
    }
    let mut v = [0.0; 3];
    for (i, item) in items.iter().enumerate() {
        v[i] = number(src, &format!("{path}[{i}]"), item)?;
    }
    Ok(DVec3::from_array(v))
}

/// An `[a, b, c, d]` of finite numbers.
pub fn vec4(src: Source<'_>, path: &str, node: &Spanned<Node>) -> Result<[f64; 4], SceneError> {
    let items = array(src, path, node)?;
    if items.len() != 4 {
        return Err(src.error(
            &node.span(),
            format!(
                "{path}: expected 4 numbers [A, B, C, D], found {}",
                items.len()
            ),
        ));
    }
    let mut v = [0.0; 4];
    for (i, item) in items.iter().enumerate() {
        v[i] = number(src, &format!("{path}[{i}]"), item)?;
    }
    Ok(v)
}
