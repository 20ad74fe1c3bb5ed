//! Walking the usvg tree: transforms, group layers, fills and strokes.
//!
//! Invariants: only [`Canvas`] methods write pixels; every coordinate is mapped through one
//! [`Affine`] per node (`device = translate(−½,−½) · scale · group transforms`); a node that
//! cannot be rendered adds a [`Warning`] and is skipped, it never aborts the render.

use crate::paint::{affine, pattern_layout, resolve, Resolved, Server, MAX_PATTERN_DEPTH};
use crate::{SvgError, SvgOptions, Warning};
use scanray_raster::{fill_bounds, Affine, Antialias, Canvas, Paint, Path, PolygonPainter};
use scanray_raster::{Dash, FillRule, LineCap, LineJoin, RasterError, Rect, Stroke};
use scanray_raster::{Filter, ImageShader, Tiling};
use usvg::tiny_skia_path::PathSegment;

/// The deepest group nesting rendered with layers (each layer is a canvas-sized buffer, of
/// which only the drawn region is ever touched).
const MAX_LAYER_DEPTH: usize = 16;

pub(crate) struct Ctx<'a> {
    pub(crate) opts: &'a SvgOptions,
    /// The scan converters and their buffers, reused across every fill and stroke.
    painter: PolygonPainter,
    warnings: Vec<Warning>,
    /// How many pattern tiles are being rendered inside each other.
    pattern_depth: usize,
    /// The pixels the current canvas or layer may have had written since its group began:
    /// the union of every fill's clipped bounding box. A layer is composited over this
    /// region only, since every pixel outside it is still transparent.
    dirty: Rect,
}

impl Ctx<'_> {
    /// Adds `r` to the current layer's drawn region.
    fn mark(&mut self, r: Rect) {
        if r.is_empty() {
            return;
        }
        self.dirty = if self.dirty.is_empty() {
            r
        } else {
            Rect::new(
                self.dirty.x0.min(r.x0),
                self.dirty.y0.min(r.y0),
                self.dirty.x1.max(r.x1),
                self.dirty.y1.max(r.y1),
            )
        };
    }

    pub(crate) fn warn(&mut self, message: String) {
        // Keep the list bounded on hostile input.
        if self.warnings.len() < 1000 {
            self.warnings.push(Warning {
                message,
                position: None,
            });
        }
    }
}

/// Renders a parsed tree; see [`crate::render_svg`].
pub fn render_tree(
    tree: &usvg::Tree,
    opts: &SvgOptions,
) -> Result<(Canvas, Vec<Warning>), SvgError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0) {
        return Err(SvgError::Options(format!(
            "tolerance must be a positive number, got {}",
            opts.tolerance
        )));
    }
    if let Antialias::Supersample(n) = opts.aa {
        if !(1..=16).contains(&n) {
            return Err(SvgError::Options(format!(
                "supersampling factor {n} is not in 1..=16"
            )));
        }
    }
    let size = tree.size();
    let (sw, sh) = (size.width() as f64, size.height() as f64);
    let (width, height) = match opts.width {
        Some(0) => {
            return Err(SvgError::Options(
                "the output width must be at least 1".into(),
            ))
        }
        Some(w) => (w, (w as f64 * sh / sw).ceil().max(1.0)),
        None => (sw.ceil().max(1.0) as u32, sh.ceil().max(1.0)),
    };
    if height > u32::MAX as f64 {
        return Err(SvgError::Options("the output height is too large".into()));
    }
    let height = height as u32;
    let mut canvas = Canvas::new(width, height)?;
    let device = Affine::translate(-0.5, -0.5)
        .then_after(&Affine::scale(width as f64 / sw, height as f64 / sh));
    let mut ctx = Ctx {
        opts,
        painter: PolygonPainter::new(),
        warnings: Vec::new(),
        pattern_depth: 0,
        dirty: Rect::default(),
    };
    group(tree.root(), &device, &mut canvas, &mut ctx, 0)?;
    Ok((canvas, ctx.warnings))
}

fn label(id: &str, what: &str) -> String {
    if id.is_empty() {
        what.to_string()
    } else {
        format!("{what} '{id}'")
    }
}

fn group(
    g: &usvg::Group,
    parent: &Affine,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    let ts = parent.then_after(&affine(g.transform()));
    if !g.filters().is_empty() {
        return filtered(g, &ts, canvas, ctx, depth);
    }
    let opacity = g.opacity().get();
    let clipped = g.clip_path().is_some() || g.mask().is_some();
    let blended = g.blend_mode() != usvg::BlendMode::Normal;
    if (opacity < 1.0 || clipped || blended || g.isolate()) && depth < MAX_LAYER_DEPTH {
        let alpha = (opacity * 255.0).round() as u8;
        if alpha == 0 {
            return Ok(());
        }
        // The layer is zero-filled memory that the OS maps lazily: only the pages that the
        // children draw on (and the composite reads) are ever touched.
        let mut layer = Canvas::new(canvas.width(), canvas.height())?;
        let outer = std::mem::take(&mut ctx.dirty);
        children(g, &ts, &mut layer, ctx, depth + 1)?;
        let drawn = std::mem::take(&mut ctx.dirty);
        ctx.dirty = outer;
        finish_layer(g, &ts, canvas, layer, drawn, ctx, depth)
    } else {
        children(g, &ts, canvas, ctx, depth)
    }
}

/// Clips and masks a group's layer, then composites it with the group's opacity and blend
/// mode. `drawn` bounds the pixels the layer may have written.
fn finish_layer(
    g: &usvg::Group,
    ts: &Affine,
    canvas: &mut Canvas,
    mut layer: Canvas,
    drawn: Rect,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    let alpha = (g.opacity().get() * 255.0).round() as u8;
    let outer = std::mem::take(&mut ctx.dirty);
    // The clip and mask layers' own fills are not part of what this layer drew.
    if let Some(clip) = g.clip_path() {
        crate::clip::apply(clip, ts, &mut layer, drawn, ctx)?;
    }
    if let Some(mask) = g.mask() {
        crate::mask::apply(mask, ts, &mut layer, drawn, ctx, depth + 1)?;
    }
    ctx.dirty = outer;
    if g.blend_mode() != usvg::BlendMode::Normal {
        crate::blend::composite(canvas, &layer, drawn, alpha, g.blend_mode());
    } else {
        canvas.composite(&layer, drawn, alpha, ctx.opts.blend);
    }
    ctx.mark(drawn);
    Ok(())
}

/// A group with filters: its content is drawn into a layer covering the union of the filter
/// regions (in device pixels, clipped to the canvas widened by twice its size on each side,
/// which is as far as resvg looks too), each filter runs on that layer in turn, and the result
/// is clipped, masked and composited like any group layer.
fn filtered(
    g: &usvg::Group,
    ts: &Affine,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    let name = label(g.id(), "group");
    let alpha = (g.opacity().get() * 255.0).round() as u8;
    if alpha == 0 {
        return Ok(());
    }
    if depth >= MAX_LAYER_DEPTH {
        ctx.warn(format!(
            "{name}: filters nested more than {MAX_LAYER_DEPTH} deep are not drawn"
        ));
        return Ok(());
    }
    // Pixel (i, j) covers [i, i+1) × [j, j+1) here; `ts` puts pixel centres on integers.
    let to_pixels = Affine::translate(0.5, 0.5).then_after(ts);
    let mut area: Option<Rect> = None;
    for f in g.filters() {
        // A region that is not finite draws nothing (resvg: an invalid filter region).
        let Some(r) = crate::filter::pixel_box(f.rect(), &to_pixels) else {
            return Ok(());
        };
        area = Some(match area {
            None => r,
            Some(a) => Rect::new(
                a.x0.min(r.x0),
                a.y0.min(r.y0),
                a.x1.max(r.x1),
                a.y1.max(r.y1),
            ),
        });
    }
    let Some(area) = area else {
        return Ok(());
    };
    let (w, h) = (canvas.width() as i64, canvas.height() as i64);
    let reach = Rect::new(
        (-2 * w).max(i32::MIN as i64) as i32,
        (-2 * h).max(i32::MIN as i64) as i32,
        (3 * w).min(i32::MAX as i64) as i32,
        (3 * h).min(i32::MAX as i64) as i32,
    );
    let area = area.intersect(&reach);
    if area.is_empty() {
        return Ok(());
    }
    let pixels = area.width() as u64 * area.height() as u64;
    let steps: u64 = g
        .filters()
        .iter()
        .map(|f| f.primitives().len() as u64 + 2)
        .sum();
    if pixels > crate::filter::MAX_REGION_PIXELS
        || pixels.saturating_mul(steps) > crate::filter::MAX_IMAGE_PIXELS
    {
        ctx.warn(format!(
            "{name}: its filter region ({} × {} px) is over the filter budget; not drawn",
            area.width(),
            area.height()
        ));
        return Ok(());
    }
    let shift = Affine::translate(-area.x0 as f64, -area.y0 as f64);
    let mut layer = Canvas::new(area.width() as u32, area.height() as u32)?;
    let outer = std::mem::take(&mut ctx.dirty);
    children(g, &shift.then_after(ts), &mut layer, ctx, depth + 1)?;
    let to_layer = shift.then_after(&to_pixels);
    for f in g.filters() {
        crate::filter::apply(f, &to_layer, &mut layer, ctx, depth + 1)?;
    }
    ctx.dirty = outer;
    // Move the filtered pixels into a canvas-sized layer for the clip, mask and composite.
    let drawn = area.intersect(&canvas.bounds());
    if drawn.is_empty() {
        return Ok(());
    }
    let mut full = Canvas::new(canvas.width(), canvas.height())?;
    let (lw, cw) = (layer.width() as usize * 4, canvas.width() as usize * 4);
    for y in drawn.y0..drawn.y1 {
        let src = (y - area.y0) as usize * lw + (drawn.x0 - area.x0) as usize * 4;
        let dst = y as usize * cw + drawn.x0 as usize * 4;
        let n = drawn.width() as usize * 4;
        full.data_mut()[dst..dst + n].copy_from_slice(&layer.data()[src..src + n]);
    }
    finish_layer(g, ts, canvas, full, drawn, ctx, depth)
}

/// Draws `g`'s children onto `canvas` on their own (an `feImage`'s content), keeping the
/// current layer's drawn region untouched.
pub(crate) fn draw_detached(
    g: &usvg::Group,
    ts: &Affine,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    if depth >= MAX_LAYER_DEPTH {
        return Ok(());
    }
    let outer = std::mem::take(&mut ctx.dirty);
    let r = children(g, ts, canvas, ctx, depth + 1);
    ctx.dirty = outer;
    r
}

pub(crate) fn children(
    g: &usvg::Group,
    ts: &Affine,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    for node in g.children() {
        match node {
            usvg::Node::Group(cg) => group(cg, ts, canvas, ctx, depth)?,
            usvg::Node::Path(p) => path(p, ts, canvas, ctx)?,
            usvg::Node::Image(i) => image(i, ts, canvas, ctx, depth)?,
            usvg::Node::Text(t) => {
                if crate::text::missing_glyphs(t) {
                    ctx.warn(format!(
                        "{}: none of its fonts is available; not drawn",
                        label(t.id(), "text")
                    ));
                }
                // usvg has laid the text out as glyph paths, in the text's user space.
                group(t.flattened(), ts, canvas, ctx, depth)?;
            }
        }
    }
    Ok(())
}

/// An `<image>`: usvg has placed it (preserveAspectRatio, with a clip for `slice`) so that
/// it covers `(0, 0)–size` in `ts`. A nested SVG is drawn as a group; a raster image fills
/// that rectangle with an image shader, nearest-neighbour for `pixelated`, `crisp-edges`
/// and `optimizeSpeed`, bilinear for `smooth`, bicubic otherwise (resvg's choices).
fn image(
    i: &usvg::Image,
    ts: &Affine,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    if !i.is_visible() {
        return Ok(());
    }
    if let usvg::ImageKind::SVG(tree) = i.kind() {
        return group(tree.root(), ts, canvas, ctx, depth);
    }
    let name = label(i.id(), "image");
    let picture = match crate::image::decode(i.kind()) {
        Ok(p) => p,
        Err(why) => {
            ctx.warn(format!("{name}: not drawn: {why}"));
            return Ok(());
        }
    };
    let size = i.size();
    let (w, h) = (size.width() as f64, size.height() as f64);
    let filter = match i.rendering_mode() {
        usvg::ImageRendering::OptimizeSpeed
        | usvg::ImageRendering::CrispEdges
        | usvg::ImageRendering::Pixelated => Filter::Nearest,
        usvg::ImageRendering::Smooth => Filter::Bilinear,
        usvg::ImageRendering::OptimizeQuality | usvg::ImageRendering::HighQuality => {
            Filter::Bicubic
        }
    };
    let place = ts.then_after(&Affine::scale(
        w / picture.width() as f64,
        h / picture.height() as f64,
    ));
    let filter = crate::paint::sampling(&place, true, filter);
    let Some(shader) = ImageShader::new(&picture, &place, filter, Tiling::Clamp, 255) else {
        return Ok(());
    };
    let mut rect = Path::new();
    rect.move_to(0.0, 0.0)
        .line_to(w, 0.0)
        .line_to(w, h)
        .line_to(0.0, h)
        .close();
    let contours = rect.transform(ts).fill_contours(ctx.opts.tolerance)?;
    fill(
        &contours,
        FillRule::NonZero,
        &Paint::Image(shader),
        &name,
        canvas,
        ctx,
    )
}

/// usvg's path data as a scanray [`Path`] (still in user space).
pub(crate) fn convert_path(data: &usvg::tiny_skia_path::Path) -> Path {
    let mut p = Path::new();
    let v = |q: usvg::tiny_skia_path::Point| [q.x as f64, q.y as f64];
    for seg in data.segments() {
        match seg {
            PathSegment::MoveTo(a) => {
                p.move_to(a.x as f64, a.y as f64);
            }
            PathSegment::LineTo(a) => {
                p.line_to(a.x as f64, a.y as f64);
            }
            PathSegment::QuadTo(c, a) => {
                p.quad_to(c.x as f64, c.y as f64, a.x as f64, a.y as f64);
            }
            PathSegment::CubicTo(c1, c2, a) => {
                p.cubic_to(v(c1), v(c2), v(a));
            }
            PathSegment::Close => {
                p.close();
            }
        }
    }
    p
}

/// The paint of a fill or stroke in user space `ts`: a colour or gradient directly, a
/// pattern by rendering its tile.
fn paint_of(
    paint: &usvg::Paint,
    opacity: f32,
    ts: &Affine,
    what: &str,
    ctx: &mut Ctx,
) -> Result<Option<Resolved>, SvgError> {
    match resolve(paint, opacity, ts) {
        Server::Done(r) => Ok(r),
        Server::Pattern(p, opacity) => {
            if ctx.pattern_depth >= MAX_PATTERN_DEPTH {
                ctx.warn(format!(
                    "{what}: patterns nested more than {MAX_PATTERN_DEPTH} deep are not drawn"
                ));
                return Ok(None);
            }
            let Some((w, h, content, place)) = pattern_layout(p, ts) else {
                return Ok(None);
            };
            let mut tile = Canvas::new(w, h)?;
            let outer = std::mem::take(&mut ctx.dirty);
            ctx.pattern_depth += 1;
            let r = children(p.root(), &content, &mut tile, ctx, 0);
            ctx.pattern_depth -= 1;
            ctx.dirty = outer;
            r?;
            let straight =
                crate::paint::is_straight(ts) && crate::paint::is_straight(&affine(p.transform()));
            Ok(Some(Resolved::Pattern {
                tile,
                filter: crate::paint::sampling(&place, straight, Filter::Bicubic),
                to_device: place,
                opacity: (opacity * 255.0).round().clamp(0.0, 255.0) as u8,
            }))
        }
    }
}

fn path(p: &usvg::Path, ts: &Affine, canvas: &mut Canvas, ctx: &mut Ctx) -> Result<(), SvgError> {
    if !p.is_visible() {
        return Ok(());
    }
    let user = convert_path(p.data());
    let name = label(p.id(), "path");
    let stroke_first = p.paint_order() == usvg::PaintOrder::StrokeAndFill;
    if stroke_first {
        stroke(p, &user, ts, &name, canvas, ctx)?;
    }
    if let Some(f) = p.fill() {
        if let Some(r) = paint_of(f.paint(), f.opacity().get(), ts, &name, ctx)? {
            if let Some(paint) = r.paint() {
                let rule = match f.rule() {
                    usvg::FillRule::NonZero => FillRule::NonZero,
                    usvg::FillRule::EvenOdd => FillRule::EvenOdd,
                };
                let contours = user.transform(ts).fill_contours(ctx.opts.tolerance)?;
                fill_shape(&contours, rule, &paint, is_crisp(p), &name, canvas, ctx)?;
            }
        }
    }
    if !stroke_first {
        stroke(p, &user, ts, &name, canvas, ctx)?;
    }
    Ok(())
}

fn stroke(
    p: &usvg::Path,
    user: &Path,
    ts: &Affine,
    name: &str,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
) -> Result<(), SvgError> {
    let Some(s) = p.stroke() else {
        return Ok(());
    };
    let Some(r) = paint_of(s.paint(), s.opacity().get(), ts, name, ctx)? else {
        return Ok(());
    };
    let Some(paint) = r.paint() else {
        return Ok(());
    };
    let scale = ts.max_scale();
    if !(scale.is_finite() && scale > 0.0) {
        return Ok(()); // a degenerate transform paints nothing
    }
    let join = match s.linejoin() {
        usvg::LineJoin::Miter => LineJoin::Miter(s.miterlimit().get() as f64),
        usvg::LineJoin::MiterClip => {
            ctx.warn(format!("{name}: miter-clip joins are drawn as miter joins"));
            LineJoin::Miter(s.miterlimit().get() as f64)
        }
        usvg::LineJoin::Round => LineJoin::Round,
        usvg::LineJoin::Bevel => LineJoin::Bevel,
    };
    let cap = match s.linecap() {
        usvg::LineCap::Butt => LineCap::Butt,
        usvg::LineCap::Round => LineCap::Round,
        usvg::LineCap::Square => LineCap::Square,
    };
    let dash = s
        .dasharray()
        .map(|a| Dash::new(a.iter().map(|&v| v as f64).collect(), s.dashoffset() as f64));
    let style = Stroke {
        width: s.width().get() as f64,
        cap,
        join,
        dash,
    };
    let outline = style.outline(user, ctx.opts.tolerance / scale)?;
    let device: Vec<Vec<[f64; 2]>> = outline
        .into_iter()
        .map(|c| c.into_iter().map(|q| ts.apply(q)).collect())
        .collect();
    let crisp = is_crisp(p);
    fill_shape(&device, FillRule::NonZero, &paint, crisp, name, canvas, ctx)
}

/// Scan-converts contours over their bounding box (clipped to the canvas) and blends them
/// through [`PolygonPainter`]. A shape whose exact coverage is over the raster crate's work
/// limit (which fails before drawing anything) is drawn with 4×4 supersampling instead,
/// with a warning, so that such a file still renders in bounded time.
pub(crate) fn fill(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    paint: &Paint<'_>,
    name: &str,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
) -> Result<(), SvgError> {
    fill_shape(contours, rule, paint, false, name, canvas, ctx)
}

/// Whether a path asks for no antialiasing: `shape-rendering="crispEdges"` and
/// `"optimizeSpeed"` do (usvg also sets them on the glyphs of `text-rendering="optimizeSpeed"`
/// text), as resvg reads them.
pub(crate) fn is_crisp(p: &usvg::Path) -> bool {
    !p.rendering_mode().use_shape_antialiasing()
}

/// [`fill`], or with `crisp` a fill sampled once per pixel at its centre. A centre that lies
/// exactly on an edge counts as inside the shape above or left of that edge, not the one
/// below or right of it (tiny-skia rounds its edges half up, so resvg does the same): the
/// contours move 1/256 px down and right, one step of the raster's coordinate grid, which
/// flips only those ties.
pub(crate) fn fill_shape(
    contours: &[Vec<[f64; 2]>],
    rule: FillRule,
    paint: &Paint<'_>,
    crisp: bool,
    name: &str,
    canvas: &mut Canvas,
    ctx: &mut Ctx,
) -> Result<(), SvgError> {
    let nudged: Vec<Vec<[f64; 2]>>;
    let (contours, aa) = if crisp {
        const STEP: f64 = 1.0 / 256.0;
        nudged = contours
            .iter()
            .map(|c| c.iter().map(|q| [q[0] + STEP, q[1] + STEP]).collect())
            .collect();
        (&nudged[..], Antialias::None)
    } else {
        (contours, ctx.opts.aa)
    };
    if contours.is_empty() {
        return Ok(());
    }
    let Some(bbox) = fill_bounds(contours) else {
        return Ok(()); // overflowed geometry paints nothing
    };
    ctx.mark(bbox.intersect(&canvas.bounds()));
    // The painter streams exact coverage as runs (solid interiors as span fills) and
    // blends in the chosen space; the bounding box keeps supersampling's mask small.
    let blend = ctx.opts.blend;
    match ctx
        .painter
        .fill_paint_in(canvas, bbox, contours, rule, paint, aa, blend)
    {
        Err(RasterError::WorkLimit(why)) if aa == Antialias::Exact => {
            ctx.warn(format!(
                "{name}: {why}; drawn with 4x4 supersampling instead"
            ));
            let ssaa = Antialias::Supersample(4);
            ctx.painter
                .fill_paint_in(canvas, bbox, contours, rule, paint, ssaa, blend)?;
        }
        r => r?,
    }
    Ok(())
}
