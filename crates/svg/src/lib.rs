//! `scanray-svg`: renders SVG files with scanray's rasterizer; the SVG is parsed and
//! normalised by [usvg](https://docs.rs/usvg/0.45).
//!
//! # Pipeline
//! 1. XML is parsed by roxmltree (through usvg), so syntax errors carry a line and column
//!    ([`SvgError::Syntax`]).
//! 2. usvg resolves CSS, `use`, units and percentages, shapes (rect, circle, ellipse, line,
//!    polyline, polygon become paths; arcs become cubics), inherited styles, and the `viewBox`
//!    (into the root group's transform).
//! 3. We walk the usvg tree ([`render_tree`]): groups compose their transforms; a group with
//!    opacity < 1 is rendered into a temporary layer which is then composited with that
//!    opacity, in the chosen blend space, over the box its children drew on (the union of
//!    their fills' [`scanray_raster::fill_bounds`]), by [`Canvas::composite`]. SVG's group
//!    opacity is not the same as multiplying each child's opacity: overlapping children must
//!    not show through each other. Each path is filled and/or stroked, in its `paint-order`.
//! 4. Fills: the path is mapped to device space and flattened within 0.1 px
//!    ([`scanray_raster::Path::fill_contours`]). Strokes are built in the path's *user*
//!    space (so that a skewed or non-uniformly scaled stroke has SVG's shape: the pen is
//!    transformed too), with the tolerance divided by the transform's largest stretch, and
//!    the outline is then mapped to device space. Both are scan-converted with the chosen
//!    [`Antialias`] mode by a reused [`scanray_raster::PolygonPainter`] (exact coverage
//!    streamed as runs, solid interiors as span stores), clipped to their
//!    [`scanray_raster::fill_bounds`], and blended source-over in the chosen [`BlendSpace`]
//!    (sRGB by default).
//!
//! # The coordinate mapping
//! SVG's pixel (0,0) covers the square \[0,1\]²; scanray's pixel (0,0) is centred on the
//! origin and covers [−½,½]². So **scanray = SVG − ½**: the device transform is
//! `translate(−½, −½) · scale(W / width, H / height) · (usvg transforms)`. Without this
//! shift every edge would land half a pixel off and a 1-unit frame would straddle two
//! pixel rows instead of covering one.
//!
//! 5. Paint servers become raster paints (`paint`), text is usvg's glyph outlines with
//!    [`SvgOptions::fonts`] (`text`), `<image>` files are read only as `image` allows and
//!    decoded there, and clipped, masked, blended or isolated groups go through layers
//!    (`clip`, `mask`, `blend`).
//!
//! # What is skipped
//! Filters are not rendered; each occurrence adds a [`Warning`] to the result, and so does
//! every refused image file. The library never
//! prints and never panics on input: every failure is an [`SvgError`].
#![forbid(unsafe_code)]

mod blend;
mod clip;
mod files;
mod filter;
mod image;
mod mask;
mod paint;
mod render;
mod text;

use scanray_raster::{Antialias, BlendSpace, Canvas, RasterError};
use std::fmt;
use std::path::PathBuf;

pub use image::{MAX_IMAGE_BYTES, MAX_IMAGE_PIXELS};
pub use render::render_tree;
pub use text::{FontDirStats, Fonts, MAX_FONT_BYTES};

/// How to render.
#[derive(Debug, Clone, PartialEq)]
pub struct SvgOptions {
    /// Antialiasing: exact area coverage (default), n×n supersampling, or none.
    pub aa: Antialias,
    /// Output width in pixels; the height follows the aspect ratio (rounded up, as resvg
    /// does). `None` renders at the SVG's own size.
    pub width: Option<u32>,
    /// Flattening tolerance in device pixels (default 0.1).
    pub tolerance: f64,
    /// Where antialiased edges and translucent paint are blended: on the sRGB bytes
    /// (default, as browsers and resvg do) or in linear light.
    pub blend: BlendSpace,
    /// The fonts `<text>` is laid out with (none by default: text then warns and is not
    /// drawn).
    pub fonts: Fonts,
    /// The directory that relative `<image>` hrefs resolve against: the SVG file's own
    /// directory, as browsers and resvg do. `None` (input without a file) reads no
    /// relative href.
    pub base_dir: Option<PathBuf>,
    /// The directory below which files may be read; `None` means [`SvgOptions::base_dir`].
    pub resources_dir: Option<PathBuf>,
}

impl Default for SvgOptions {
    fn default() -> Self {
        Self {
            aa: Antialias::Exact,
            width: None,
            tolerance: scanray_raster::DEFAULT_TOLERANCE,
            blend: BlendSpace::Srgb,
            fonts: Fonts::default(),
            base_dir: None,
            resources_dir: None,
        }
    }
}

/// Something in the SVG that was not rendered.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Warning {
    /// What was skipped (naming the element id when it has one).
    pub message: String,
    /// The 1-based (line, column) in the input, when known.
    pub position: Option<(u32, u32)>,
}

impl Warning {
    /// The one-line message with a file name in front: `file:line:column: what` (or
    /// `file: what` without a position).
    pub fn with_file(&self, file: &str) -> String {
        match self.position {
            Some((l, c)) => format!("{file}:{l}:{c}: {}", self.message),
            None => format!("{file}: {}", self.message),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

/// Why an SVG could not be rendered.
#[derive(Debug, Clone, PartialEq)]
pub enum SvgError {
    /// A syntax or structure error at a 1-based line and column of the input.
    Syntax {
        /// Line, from 1.
        line: u32,
        /// Column, from 1 (in characters).
        column: u32,
        /// What is wrong.
        message: String,
    },
    /// An invalid option.
    Options(String),
    /// The raster layer refused (e.g. the canvas is too large).
    Raster(RasterError),
}

impl SvgError {
    /// The one-line message with a file name in front: `file:line:column: what is wrong`
    /// (or `file: what is wrong` when there is no position).
    pub fn with_file(&self, file: &str) -> String {
        match self {
            SvgError::Syntax { .. } => format!("{file}:{self}"),
            _ => format!("{file}: {self}"),
        }
    }
}

impl fmt::Display for SvgError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SvgError::Syntax {
                line,
                column,
                message,
            } => write!(f, "{line}:{column}: {message}"),
            SvgError::Options(m) => f.write_str(m),
            SvgError::Raster(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for SvgError {}

impl From<RasterError> for SvgError {
    fn from(e: RasterError) -> Self {
        SvgError::Raster(e)
    }
}

/// The 1-based (line, column) of a byte offset, counting columns in characters.
pub fn text_position(text: &str, offset: usize) -> (u32, u32) {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|l| l.chars().count())
        .unwrap_or(0)
        + 1;
    (line as u32, col as u32)
}

/// The deepest element nesting accepted (the root `<svg>` is depth 1): usvg's own limit,
/// checked here first, iteratively, so that deeper files fail with a message naming it
/// instead of exhausting the stack in a recursive pass.
pub const MAX_NESTING: usize = 1024;

/// The most elements accepted: usvg's own limit, checked here first.
pub const MAX_ELEMENTS: usize = 1_000_000;

/// The most XML nodes (elements, text, comments, ...) roxmltree may build: room for
/// [`MAX_ELEMENTS`] elements with text between them, and a bound on the tree's memory.
const XML_NODES: usize = 4 * MAX_ELEMENTS;

/// roxmltree's limit on nested entity references (a reference inside an entity's value
/// inside another's, ...).
const ENTITY_DEPTH: usize = 10;

/// Where a file nests elements too deeply for the parser's recursion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TooDeep {
    /// The element starting at this byte offset is deeper than the limit.
    Element(usize),
    /// The DOCTYPE starting here declares entities whose expansion could nest elements
    /// deeper than the limit.
    Entities(usize),
}

/// Counts element nesting in the raw text without building a tree: `<name` opens (unless
/// the tag ends in `/>`), `</` closes; comments, CDATA, processing instructions and quoted
/// attribute values are skipped. roxmltree parses nested elements recursively, entity
/// replacement text included, so the DOCTYPE's quoted literals (entity values among them)
/// are scanned too: an expansion can add at most [`ENTITY_DEPTH`] times the deepest value's
/// nesting to the depth where it is referenced, and a file whose body nesting plus that
/// bound exceeds `limit` is refused. Linear in the input; the recursion into a literal is at
/// most two deep (a literal cannot hold its own quote character).
fn too_deep(text: &[u8], limit: usize) -> Option<TooDeep> {
    let (deepest, over, doctype) = nesting(text, limit);
    if let Some(at) = over {
        return Some(TooDeep::Element(at));
    }
    let (at, value_depth) = doctype?;
    (deepest.saturating_add(ENTITY_DEPTH.saturating_mul(value_depth)) > limit)
        .then_some(TooDeep::Entities(at))
}

/// [`too_deep`]'s scan: the deepest nesting, the offset of the first element deeper than
/// `limit`, and the offset of the first DOCTYPE with the deepest nesting of its literals.
#[allow(clippy::type_complexity)]
fn nesting(text: &[u8], limit: usize) -> (usize, Option<usize>, Option<(usize, usize)>) {
    let mut deepest = 0usize;
    let mut doctype: Option<(usize, usize)> = None;
    let find = |from: usize, pat: &[u8]| {
        text.get(from..)
            .and_then(|t| t.windows(pat.len()).position(|w| w == pat))
            .map(|p| from + p + pat.len())
    };
    let mut depth = 0usize;
    let mut i = 0usize;
    // An unterminated comment, tag or literal ends the scan: the parser rejects the file.
    let mut scan = || -> Option<usize> {
        while let Some(p) = text
            .get(i..)
            .and_then(|t| t.iter().position(|&b| b == b'<'))
        {
            let at = i + p;
            let rest = &text[at..];
            i = if rest.starts_with(b"<!--") {
                find(at + 4, b"-->")?
            } else if rest.starts_with(b"<![CDATA[") {
                find(at + 9, b"]]>")?
            } else if rest.starts_with(b"<?") {
                find(at + 2, b"?>")?
            } else if rest.starts_with(b"<!") {
                // DOCTYPE, with an optional [internal subset] whose entity values are quoted.
                let mut j = at + 2;
                let mut bracket = 0usize;
                let mut values = 0usize;
                let next = loop {
                    let Some(&b) = text.get(j) else { break None };
                    match b {
                        q @ (b'"' | b'\'') => {
                            let Some(end) = find(j + 1, &[q]) else {
                                break None;
                            };
                            values = values.max(nesting(&text[j + 1..end - 1], usize::MAX).0);
                            j = end;
                        }
                        b'[' => {
                            bracket += 1;
                            j += 1;
                        }
                        b']' => {
                            bracket = bracket.saturating_sub(1);
                            j += 1;
                        }
                        b'>' if bracket == 0 => break Some(j + 1),
                        _ => j += 1,
                    }
                };
                if values > 0 && doctype.is_none_or(|(_, v)| v < values) {
                    doctype = Some((doctype.map_or(at, |(a, _)| a), values));
                }
                next?
            } else if rest.starts_with(b"</") {
                depth = depth.saturating_sub(1);
                find(at + 2, b">")?
            } else {
                // A start tag: scan to its '>' outside quotes.
                let mut j = at + 1;
                let end = loop {
                    match *text.get(j)? {
                        q @ (b'"' | b'\'') => j = find(j + 1, &[q])?,
                        b'>' => break j,
                        _ => j += 1,
                    }
                };
                if text[end - 1] != b'/' {
                    depth += 1;
                    deepest = deepest.max(depth);
                    if depth > limit {
                        return Some(at);
                    }
                }
                end + 1
            };
        }
        None
    };
    let over = scan();
    (deepest, over, doctype)
}

/// Parses `data` (SVG text, UTF-8) into a usvg tree with default options (no fonts, no
/// file reads); see [`parse_with`].
pub fn parse(data: &[u8]) -> Result<(usvg::Tree, Vec<Warning>), SvgError> {
    parse_with(data, &SvgOptions::default())
}

/// Parses `data` (SVG text, UTF-8) into a usvg tree, mapping errors to positions, with
/// text laid out in `opts.fonts` and images read as `opts` allows. The warnings list
/// `<text>` elements when there are no fonts (usvg then drops them), and geometry attributes holding numbers that are not finite or beyond f32 (which usvg drops
/// or cannot draw). Elements nested deeper than [`MAX_NESTING`] or more than
/// [`MAX_ELEMENTS`] of them are errors, and so is an `<svg>` with neither a `viewBox` nor
/// both `width` and `height`.
pub fn parse_with(data: &[u8], opts: &SvgOptions) -> Result<(usvg::Tree, Vec<Warning>), SvgError> {
    let text = std::str::from_utf8(data).map_err(|e| {
        let valid = &data[..e.valid_up_to()];
        // The valid prefix is UTF-8 by definition.
        let (line, column) = std::str::from_utf8(valid)
            .map(|t| text_position(t, t.len()))
            .unwrap_or((1, 1));
        SvgError::Syntax {
            line,
            column,
            message: "the file is not valid UTF-8".into(),
        }
    })?;
    if let Some(deep) = too_deep(data, MAX_NESTING) {
        let (at, message) = match deep {
            TooDeep::Element(at) => (
                at,
                format!("elements are nested more than {MAX_NESTING} deep (the nesting limit)"),
            ),
            TooDeep::Entities(at) => (
                at,
                format!(
                    "the DOCTYPE's entities could expand to elements nested more than \
                     {MAX_NESTING} deep (the nesting limit)"
                ),
            ),
        };
        let (line, column) = text_position(text, at);
        return Err(SvgError::Syntax {
            line,
            column,
            message,
        });
    }
    let xml_opt = usvg::roxmltree::ParsingOptions {
        allow_dtd: true,
        nodes_limit: XML_NODES as u32,
        // External entities are never resolved: no file or URL is read through the DOCTYPE.
        entity_resolver: None,
    };
    let doc = usvg::roxmltree::Document::parse_with_options(text, xml_opt).map_err(|e| {
        let pos = e.pos();
        let msg = if matches!(e, usvg::roxmltree::Error::NodesLimitReached) {
            format!("more than {XML_NODES} XML nodes (the node limit)")
        } else {
            e.to_string()
        };
        let suffix = format!(" at {pos}");
        SvgError::Syntax {
            line: pos.row,
            column: pos.col,
            message: msg.strip_suffix(&suffix).unwrap_or(&msg).to_string(),
        }
    })?;
    let root = doc.root_element();
    let root_pos = text_position(text, root.range().start);
    // Entities can expand into elements the raw-text scan did not see: check the tree too.
    // depth[id]: the element nesting of node `id` (document order visits parents first).
    let mut depth: Vec<u32> = Vec::new();
    let mut elements = 0usize;
    for n in doc.descendants() {
        let parent = n.parent().map_or(0, |p| depth[p.id().get_usize()]);
        let d = parent + u32::from(n.is_element());
        let id = n.id().get_usize();
        if depth.len() <= id {
            depth.resize(id + 1, 0);
        }
        depth[id] = d;
        if n.is_element() {
            elements += 1;
        }
        if d as usize > MAX_NESTING || elements > MAX_ELEMENTS {
            let (line, column) = text_position(text, n.range().start);
            let message = if d as usize > MAX_NESTING {
                format!("elements are nested more than {MAX_NESTING} deep (the nesting limit)")
            } else {
                format!("more than {MAX_ELEMENTS} elements (the element limit)")
            };
            return Err(SvgError::Syntax {
                line,
                column,
                message,
            });
        }
    }
    let has = |a: &str| root.attribute(a).is_some();
    if root.has_tag_name("svg") && !has("viewBox") && !(has("width") && has("height")) {
        let (line, column) = root_pos;
        return Err(SvgError::Syntax {
            line,
            column,
            message: "the <svg> element has no size: give width and height, or a viewBox".into(),
        });
    }
    let mut warnings = Vec::new();
    for n in doc.descendants().filter(|n| n.is_element()) {
        let position = Some(text_position(text, n.range().start));
        if n.has_tag_name("text")
            && opts.fonts.is_empty()
            && n.descendants()
                .any(|t| t.text().is_some_and(|s| !s.trim().is_empty()))
        {
            warnings.push(Warning {
                message: "<text> is not drawn: no fonts are loaded".into(),
                position,
            });
        }
        if let Some(e) = oversized_region(n, text) {
            return Err(e);
        }
        for a in n.attributes() {
            if !GEOMETRY_ATTRIBUTES.contains(&a.name()) {
                continue;
            }
            if let Some(bad) = unrepresentable_number(a.value()) {
                let id = n
                    .attribute("id")
                    .map(|id| format!(" id=\"{}\"", id.escape_debug()))
                    .unwrap_or_default();
                warnings.push(Warning {
                    message: format!(
                        "<{}{id}>: `{}` holds {bad}, which is not finite or beyond ±3.4e38; the element is not drawn as written",
                        n.tag_name().name(),
                        a.name()
                    ),
                    position,
                });
                break;
            }
        }
    }
    let sink = image::Sink::default();
    let usvg_opts = usvg::Options {
        fontdb: opts.fonts.shared(),
        image_href_resolver: image::resolver(opts, opts.fonts.shared(), sink.clone()),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_xmltree(&doc, &usvg_opts).map_err(|e| {
        let (line, column) = root_pos;
        let message = match e {
            usvg::Error::InvalidSize => {
                "the <svg> element has no valid size (width, height or viewBox)".to_string()
            }
            usvg::Error::ParsingFailed(x) => x.to_string(),
            other => other.to_string(),
        };
        SvgError::Syntax {
            line,
            column,
            message,
        }
    })?;
    if let Ok(mut refused) = sink.lock() {
        warnings.append(&mut refused);
    }
    Ok((tree, warnings))
}

/// Attributes whose numbers become geometry (usvg stores them as f32).
const GEOMETRY_ATTRIBUTES: &[&str] = &[
    "d",
    "points",
    "x",
    "y",
    "width",
    "height",
    "cx",
    "cy",
    "r",
    "rx",
    "ry",
    "x1",
    "y1",
    "x2",
    "y2",
    "transform",
    "viewBox",
    "stroke-width",
];

/// The largest magnitude a region attribute (`x`, `y`, `width`, `height`) of a filter, filter
/// primitive, mask or pattern may hold. usvg scales such regions by the element's bounding
/// box and unwraps the result, which panics once the product is not finite; no drawing
/// needs regions anywhere near this size.
const MAX_REGION_NUMBER: f64 = 1.0e9;

/// An error for a region attribute beyond [`MAX_REGION_NUMBER`], at the element.
fn oversized_region(n: usvg::roxmltree::Node, text: &str) -> Option<SvgError> {
    let tag = n.tag_name().name();
    // Light sources' `x` and `y` are positions, not regions.
    let primitive = tag.starts_with("fe") && !tag.ends_with("Light");
    if !(tag == "filter" || tag == "mask" || tag == "pattern" || primitive) {
        return None;
    }
    for name in ["x", "y", "width", "height"] {
        let Some(value) = n.attribute(name) else {
            continue;
        };
        let end = value
            .trim_start()
            .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E')))
            .unwrap_or(value.trim_start().len());
        // An unparsable value is usvg's to reject or ignore; the other attributes still count.
        let Ok(number) = value.trim_start()[..end].parse::<f64>() else {
            continue;
        };
        if number.abs() > MAX_REGION_NUMBER {
            let (line, column) = text_position(text, n.range().start);
            return Some(SvgError::Syntax {
                line,
                column,
                message: format!(
                    "<{tag}>: `{name}` holds {value}, beyond the region limit ±{MAX_REGION_NUMBER:e}"
                ),
            });
        }
    }
    None
}

/// The first number-like token of `value` that is NaN, infinite, or finite in f64 but
/// beyond f32's range, quoted for a message.
fn unrepresentable_number(value: &str) -> Option<String> {
    let b = value.as_bytes();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let start = i;
        if c.is_ascii_alphabetic() {
            while i < b.len() && b[i].is_ascii_alphabetic() {
                i += 1;
            }
            let word = &value[start..i];
            let lower = word.to_ascii_lowercase();
            if lower == "nan" || lower.starts_with("inf") {
                return Some(format!("`{}`", word.escape_debug()));
            }
            continue;
        }
        if c.is_ascii_digit() || c == b'.' || c == b'-' || c == b'+' {
            i += 1;
            while i < b.len()
                && (b[i].is_ascii_digit()
                    || b[i] == b'.'
                    || ((b[i] == b'e' || b[i] == b'E')
                        && b.get(i + 1)
                            .is_some_and(|&n| n.is_ascii_digit() || n == b'-' || n == b'+')))
            {
                if b[i] == b'e' || b[i] == b'E' {
                    i += 1; // the exponent's sign or first digit
                }
                i += 1;
            }
            if let Ok(x) = value[start..i].parse::<f64>() {
                if !x.is_finite() || x.abs() > f64::from(f32::MAX) {
                    return Some(format!("`{}`", &value[start..i]));
                }
            }
            continue;
        }
        i += 1;
    }
    None
}

/// Renders an SVG document to a new canvas (transparent background). Returns the canvas
/// and the list of features that were skipped.
///
/// ```
/// use scanray_svg::{render_svg, SvgOptions};
/// let svg = br##"<svg xmlns="http://www.w3.org/2000/svg" width="4" height="2">
///                 <rect x="0" y="0" width="2" height="2" fill="#ff0000"/></svg>"##;
/// let (canvas, warnings) = render_svg(svg, &SvgOptions::default()).unwrap();
/// assert!(warnings.is_empty());
/// assert_eq!(canvas.pixel((1, 1).into()).unwrap().r, 255);
/// assert_eq!(canvas.pixel((2, 1).into()).unwrap().a, 0);
/// ```
pub fn render_svg(data: &[u8], opts: &SvgOptions) -> Result<(Canvas, Vec<Warning>), SvgError> {
    let (tree, mut warnings) = parse_with(data, opts)?;
    let (canvas, more) = render_tree(&tree, opts)?;
    warnings.extend(more);
    Ok((canvas, warnings))
}
