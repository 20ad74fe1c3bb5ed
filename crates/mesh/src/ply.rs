//! Stanford PLY: ASCII, binary little- and big-endian, read by hand from the bytes.
//!
//! The header (`ply`, `format`, `comment`/`obj_info`, `element NAME COUNT`,
//! `property TYPE NAME`, `property list COUNT_TYPE ITEM_TYPE NAME`, `end_header`) is parsed
//! line by line. Only `vertex` (`x y z`, optional `nx ny nz`, any scalar type) and `face`
//! (`vertex_indices` or `vertex_index`, a list of any integer type) are used; every other
//! property (such as the armadillo's per-face `uchar intensity`, stored before the index
//! list) and every other element is read and dropped. Polygons are fan-triangulated.
//!
//! Invariants: work and memory are bounded by the file's size. Before an element is read,
//! its declared count is checked against what is left (lines for ASCII, bytes at the
//! element's smallest encoded size for binary), so a header claiming 10^12 vertices fails
//! at once instead of looping or allocating. Errors carry the file's own line number for
//! ASCII (`file:LINE: vertex 4: ...`) and the element index and byte offset for binary.
//! Non-finite vertices are errors, whatever the encoding (`nan` in ASCII included).

use crate::{MeshError, MeshMaterial, TriangleMesh};
use std::path::Path;

/// A PLY scalar type.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn parse(name: &str) -> Option<Self> {
        Some(match name {
            "char" | "int8" => Scalar::I8,
            "uchar" | "uint8" => Scalar::U8,
            "short" | "int16" => Scalar::I16,
            "ushort" | "uint16" => Scalar::U16,
            "int" | "int32" => Scalar::I32,
            "uint" | "uint32" => Scalar::U32,
            "float" | "float32" => Scalar::F32,
            "double" | "float64" => Scalar::F64,
            _ => return None,
        })
    }

    fn name(self) -> &'static str {
        match self {
            Scalar::I8 => "char",
            Scalar::U8 => "uchar",
            Scalar::I16 => "short",
            Scalar::U16 => "ushort",
            Scalar::I32 => "int",
            Scalar::U32 => "uint",
            Scalar::F32 => "float",
            Scalar::F64 => "double",
        }
    }

    fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }

    /// Decodes one value from exactly `self.size()` bytes.
    fn decode(self, b: &[u8], big: bool) -> f64 {
        let mut a = [0u8; 8];
        let n = self.size();
        a[..n].copy_from_slice(&b[..n]);
        if big {
            a[..n].reverse();
        }
        match self {
            Scalar::I8 => f64::from(a[0] as i8),
            Scalar::U8 => f64::from(a[0]),
            Scalar::I16 => f64::from(i16::from_le_bytes([a[0], a[1]])),
            Scalar::U16 => f64::from(u16::from_le_bytes([a[0], a[1]])),
            Scalar::I32 => f64::from(i32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::U32 => f64::from(u32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::F32 => f64::from(f32::from_le_bytes([a[0], a[1], a[2], a[3]])),
            Scalar::F64 => f64::from_le_bytes(a),
        }
    }

    /// Parses one ASCII token as this type (integers must fit it exactly).
    fn parse_token(self, tok: &str) -> Option<f64> {
        if self.is_float() {
            return tok.parse::<f64>().ok();
        }
        let v: i64 = tok.parse().ok()?;
        let (lo, hi) = match self {
            Scalar::I8 => (i64::from(i8::MIN), i64::from(i8::MAX)),
            Scalar::U8 => (0, i64::from(u8::MAX)),
            Scalar::I16 => (i64::from(i16::MIN), i64::from(i16::MAX)),
            Scalar::U16 => (0, i64::from(u16::MAX)),
            Scalar::I32 => (i64::from(i32::MIN), i64::from(i32::MAX)),
            _ => (0, i64::from(u32::MAX)),
        };
        (lo..=hi).contains(&v).then_some(v as f64)
    }
}

#[derive(Debug, Clone)]
enum Kind {
    Scalar(Scalar),
    List { count: Scalar, item: Scalar },
}

#[derive(Debug, Clone)]
struct Property {
    name: String,
    kind: Kind,
}

#[derive(Debug, Clone)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Property>,
    /// The header line that declared it, for errors about the declaration.
    line: usize,
}

impl Element {
    /// The fewest bytes one binary instance can take (lists of length 0).
    fn min_binary_size(&self) -> u64 {
        self.props
            .iter()
            .map(|p| match p.kind {
                Kind::Scalar(s) => s.size() as u64,
                Kind::List { count, .. } => count.size() as u64,
            })
            .sum()
    }

    fn find(&self, names: &[&str]) -> Option<usize> {
        self.props
            .iter()
            .position(|p| names.contains(&p.name.as_str()))
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Little,
    Big,
}

struct Header {
    encoding: Encoding,
    elements: Vec<Element>,
    /// Byte offset of the body.
    body: usize,
    /// Lines before the body.
    lines: usize,
}

fn header(bytes: &[u8], file: &Path) -> Result<Header, MeshError> {
    let err = |line: usize, m: String| MeshError::new(file, Some(line), format!("PLY header: {m}"));
    let mut pos = 0usize;
    let mut line_no = 0usize;
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    loop {
        let Some(rel) = bytes[pos..].iter().position(|&b| b == b'\n') else {
            return Err(err(
                line_no + 1,
                "no `end_header` line (the file ends inside the header)".into(),
            ));
        };
        line_no += 1;
        let raw = &bytes[pos..pos + rel];
        pos += rel + 1;
        let text = std::str::from_utf8(raw)
            .map_err(|_| err(line_no, "the header is not ASCII text".into()))?;
        let text = text.trim_end_matches('\r');
        let words: Vec<&str> = text.split_ascii_whitespace().collect();
        if line_no == 1 {
            if words != ["ply"] {
                return Err(err(1, "the file does not start with `ply`".into()));
            }
            continue;
        }
        match words.first().copied() {
            Some("format") => {
                let e = match words.get(1).copied() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary_little_endian") => Encoding::Little,
                    Some("binary_big_endian") => Encoding::Big,
                    _ => {
                        return Err(err(
                            line_no,
                            "format must be ascii, binary_little_endian or binary_big_endian"
                                .into(),
                        ))
                    }
                };
                if words.get(2) != Some(&"1.0") || words.len() != 3 {
                    return Err(err(line_no, "only PLY version 1.0 is supported".into()));
                }
                encoding = Some(e);
            }
            Some("comment") | Some("obj_info") | None => {}
            Some("element") => {
                let [_, name, count] = words[..] else {
                    return Err(err(line_no, "expected `element NAME COUNT`".into()));
                };
                let count: u64 = count.parse().map_err(|_| {
                    err(
                        line_no,
                        format!("element '{name}': count '{count}' is not a non-negative integer"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_owned(),
                    count,
                    props: Vec::new(),
                    line: line_no,
                });
            }
            Some("property") => {
                let Some(el) = elements.last_mut() else {
                    return Err(err(line_no, "`property` before any `element`".into()));
                };
                let ty = |name: &str| {
                    Scalar::parse(name)
                        .ok_or_else(|| err(line_no, format!("unknown property type '{name}'")))
                };
                let prop = match words[..] {
                    [_, "list", c, i, name] => {
                        let count = ty(c)?;
                        if count.is_float() {
                            return Err(err(
                                line_no,
                                format!("list '{name}': the count type must be an integer"),
                            ));
                        }
                        Property {
                            name: name.to_owned(),
                            kind: Kind::List {
                                count,
                                item: ty(i)?,
                            },
                        }
                    }
                    [_, t, name] if t != "list" => Property {
                        name: name.to_owned(),
                        kind: Kind::Scalar(ty(t)?),
                    },
                    _ => {
                        return Err(err(
                            line_no,
                            "expected `property TYPE NAME` or `property list COUNT_TYPE ITEM_TYPE NAME`"
                                .into(),
                        ))
                    }
                };
                el.props.push(prop);
            }
            Some("end_header") => break,
            Some(other) => {
                return Err(err(line_no, format!("unknown header line '{other}'")));
            }
        }
    }
    let encoding = encoding.ok_or_else(|| err(line_no, "no `format` line".into()))?;
    Ok(Header {
        encoding,
        elements,
        body: pos,
        lines: line_no,
    })
}

/// Where an element instance is, for messages.
#[derive(Clone, Copy)]
enum Loc {
    Line(usize),
    Byte(usize),
}

/// Reads the body one instance at a time; `visit` gets each instance's property values
/// (scalars as one value, lists as their items).
struct Body<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    encoding: Encoding,
    file: &'a Path,
}

impl Body<'_> {
    fn error(&self, loc: Loc, message: String) -> MeshError {
        match loc {
            Loc::Line(l) => MeshError::new(self.file, Some(l), message),
            Loc::Byte(b) => {
                MeshError::new(self.file, None, format!("{message} (binary, byte {b})"))
            }
        }
    }

    /// Checks that `el.count` instances can fit in what is left of the file.
    fn check_count(&self, el: &Element) -> Result<(), MeshError> {
        let rest = &self.bytes[self.pos.min(self.bytes.len())..];
        let (fits, have) = match self.encoding {
            Encoding::Ascii => {
                let lines = rest.iter().filter(|&&b| b == b'\n').count() as u64
                    + u64::from(rest.last().is_some_and(|&b| b != b'\n'));
                (el.count <= lines, format!("{lines} lines follow"))
            }
            _ => {
                let need = u128::from(el.count) * u128::from(el.min_binary_size());
                (
                    need <= rest.len() as u128,
                    format!("{} bytes follow", rest.len()),
                )
            }
        };
        if fits {
            Ok(())
        } else {
            Err(MeshError::new(
                self.file,
                Some(el.line),
                format!(
                    "PLY header: element '{}' declares {} instances, more than the file holds ({have})",
                    el.name, el.count
                ),
            ))
        }
    }

    /// Reads one instance of `el` into `values` (one `Vec` per property) and returns
    /// where it started.
    fn instance(
        &mut self,
        el: &Element,
        k: u64,
        values: &mut [Vec<f64>],
    ) -> Result<Loc, MeshError> {
        for v in values.iter_mut() {
            v.clear();
        }
        match self.encoding {
            Encoding::Ascii => self.ascii(el, k, values),
            _ => self.binary(el, k, values),
        }
    }

    fn ascii(&mut self, el: &Element, k: u64, values: &mut [Vec<f64>]) -> Result<Loc, MeshError> {
        self.line += 1;
        let loc = Loc::Line(self.line);
        let rest = &self.bytes[self.pos..];
        let end = rest.iter().position(|&b| b == b'\n').unwrap_or(rest.len());
        self.pos += (end + 1).min(rest.len());
        let what = format!("{} {k}", el.name);
        let text = std::str::from_utf8(&rest[..end])
            .map_err(|_| self.error(loc, format!("{what}: the line is not ASCII text")))?;
        let mut toks = text.split_ascii_whitespace();
        for (p, out) in el.props.iter().zip(values.iter_mut()) {
            let mut next = |ty: Scalar| -> Result<f64, MeshError> {
                let tok = toks.next().ok_or_else(|| {
                    self.error(
                        loc,
                        format!("{what}: too few values (property '{}')", p.name),
                    )
                })?;
                ty.parse_token(tok).ok_or_else(|| {
                    self.error(
                        loc,
                        format!(
                            "{what}: property '{}': '{tok}' is not a valid {} value",
                            p.name,
                            ty.name()
                        ),
                    )
                })
            };
            match p.kind {
                Kind::Scalar(s) => out.push(next(s)?),
                Kind::List { count, item } => {
                    let n = next(count)?;
                    // Each item needs a token; the line bounds the count.
                    if n < 0.0 || n as usize > text.len() {
                        return Err(self.error(
                            loc,
                            format!("{what}: list '{}' has a bad length {n}", p.name),
                        ));
                    }
                    for _ in 0..n as usize {
                        out.push(next(item)?);
                    }
                }
            }
        }
        if toks.next().is_some() {
            return Err(self.error(loc, format!("{what}: more values than the header declares")));
        }
        Ok(loc)
    }

    fn binary(&mut self, el: &Element, k: u64, values: &mut [Vec<f64>]) -> Result<Loc, MeshError> {
        let start = self.pos;
        let loc = Loc::Byte(start);
        let big = self.encoding == Encoding::Big;
        for (p, out) in el.props.iter().zip(values.iter_mut()) {
            let take = |ty: Scalar, pos: &mut usize| -> Result<f64, MeshError> {
                let n = ty.size();
                let b = self.bytes.get(*pos..*pos + n).ok_or_else(|| {
                    MeshError::new(
                        self.file,
                        None,
                        format!(
                            "{} {k}: the file ends inside property '{}' (binary, byte {start})",
                            el.name, p.name
                        ),
                    )
                })?;
                *pos += n;
                Ok(ty.decode(b, big))
            };
            let mut pos = self.pos;
            match p.kind {
                Kind::Scalar(s) => out.push(take(s, &mut pos)?),
                Kind::List { count, item } => {
                    let n = take(count, &mut pos)?;
                    if n < 0.0 || (n as usize).saturating_mul(item.size()) > self.bytes.len() - pos
                    {
                        return Err(self.error(
                            loc,
                            format!("{} {k}: list '{}' has a bad length {n}", el.name, p.name),
                        ));
                    }
                    for _ in 0..n as usize {
                        out.push(take(item, &mut pos)?);
                    }
                }
            }
            self.pos = pos;
        }
        Ok(loc)
    }
}

/// Parses PLY bytes; `file` names the source in errors and warnings.
pub fn parse_ply(bytes: &[u8], file: &Path) -> Result<TriangleMesh, MeshError> {
    let h = header(bytes, file)?;
    let mut body = Body {
        bytes,
        pos: h.body,
        line: h.lines,
        encoding: h.encoding,
        file,
    };
    let mut positions: Vec<[f32; 3]> = Vec::new();
    let mut normals: Vec<[f32; 3]> = Vec::new();
    let mut has_normals = false;
    let mut indices: Vec<[u32; 3]> = Vec::new();
    let mut saw_vertex = false;
    for el in &h.elements {
        body.check_count(el)?;
        let mut values = vec![Vec::new(); el.props.len()];
        match el.name.as_str() {
            "vertex" => {
                saw_vertex = true;
                let xyz: Vec<Option<usize>> =
                    ["x", "y", "z"].iter().map(|n| el.find(&[n])).collect();
                let [Some(ix), Some(iy), Some(iz)] = xyz[..] else {
                    return Err(MeshError::new(
                        file,
                        Some(el.line),
                        "PLY header: element 'vertex' lacks an x, y or z property",
                    ));
                };
                let nxyz: Vec<Option<usize>> =
                    ["nx", "ny", "nz"].iter().map(|n| el.find(&[n])).collect();
                let normal = match nxyz[..] {
                    [Some(a), Some(b), Some(c)] => Some([a, b, c]),
                    _ => None,
                };
                has_normals = normal.is_some();
                for i in [ix, iy, iz].into_iter().chain(normal.into_iter().flatten()) {
                    if matches!(el.props[i].kind, Kind::List { .. }) {
                        return Err(MeshError::new(
                            file,
                            Some(el.line),
                            format!(
                                "PLY header: vertex property '{}' is a list",
                                el.props[i].name
                            ),
                        ));
                    }
                }
                // The count is bounded by the file's size (checked above).
                positions.reserve(el.count as usize);
                for k in 0..el.count {
                    let loc = body.instance(el, k, &mut values)?;
                    let p = [values[ix][0], values[iy][0], values[iz][0]];
                    let p32 = p.map(|c| c as f32);
                    if !p32.iter().all(|c| c.is_finite()) {
                        return Err(body.error(
                            loc,
                            format!("vertex {k} is not finite: [{}, {}, {}]", p[0], p[1], p[2]),
                        ));
                    }
                    positions.push(p32);
                    if let Some([a, b, c]) = normal {
                        normals.push([values[a][0], values[b][0], values[c][0]].map(|c| c as f32));
                    }
                }
            }
            "face" => {
                let Some(iv) = el.find(&["vertex_indices", "vertex_index"]) else {
                    return Err(MeshError::new(
                        file,
                        Some(el.line),
                        "PLY header: element 'face' has no vertex_indices list",
                    ));
                };
                match el.props[iv].kind {
                    Kind::List { item, .. } if !item.is_float() => {}
                    _ => {
                        return Err(MeshError::new(
                            file,
                            Some(el.line),
                            "PLY header: vertex_indices must be a list of integers",
                        ))
                    }
                }
                let nv = positions.len() as f64;
                for k in 0..el.count {
                    let loc = body.instance(el, k, &mut values)?;
                    let idx = &values[iv];
                    if idx.len() < 3 {
                        return Err(body.error(
                            loc,
                            format!("face {k} has {} vertices (need at least 3)", idx.len()),
                        ));
                    }
                    if let Some(bad) = idx.iter().find(|&&i| i < 0.0 || i >= nv) {
                        let why = if saw_vertex {
                            format!("vertices: {nv}")
                        } else {
                            "faces must come after the vertices".to_owned()
                        };
                        return Err(body.error(
                            loc,
                            format!("face {k}: vertex index {bad} out of range ({why})"),
                        ));
                    }
                    for j in 1..idx.len() - 1 {
                        indices.push([idx[0] as u32, idx[j] as u32, idx[j + 1] as u32]);
                    }
                }
            }
            _ if el.props.is_empty() && h.encoding != Encoding::Ascii => {}
            _ => {
                for k in 0..el.count {
                    body.instance(el, k, &mut values)?;
                }
            }
        }
    }
    if positions.len() > u32::MAX as usize {
        return Err(MeshError::new(file, None, "more than 2^32 − 1 vertices"));
    }
    let mut mesh = TriangleMesh {
        face_material: vec![0; indices.len()],
        indices,
        materials: vec![MeshMaterial::default_named("default")],
        ..TriangleMesh::default()
    };
    if has_normals && normals.iter().all(|n| n.iter().all(|c| c.is_finite())) {
        mesh.normals = Some(normals);
    }
    mesh.positions = positions;
    mesh.validate(file)?;
    if mesh.indices.is_empty() {
        mesh.warnings.push(format!(
            "{}: the mesh has no faces; every ray misses it",
            file.display()
        ));
    }
    Ok(mesh)
}

/// Loads a PLY file (a regular file of at most [`crate::MAX_MESH_BYTES`]).
pub fn load_ply(path: impl AsRef<Path>) -> Result<TriangleMesh, MeshError> {
    let file = path.as_ref();
    let bytes = crate::read_limited(file, crate::MAX_MESH_BYTES, "mesh")?;
    parse_ply(&bytes, file)
}
