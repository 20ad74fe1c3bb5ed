//! `clip-path`: a clip path's coverage rendered into an alpha layer, and layers multiplied
//! by such alpha.
//!
//! The coverage of a clip path is the union of its children's fills (strokes and paint do
//! not count; each path uses its own `clip-rule`), composited source-over as opaque black
//! into a transparent layer, in the clip path's transform after the element's; text counts
//! by its glyph outlines; a child group with a `clip-path` of its own is clipped on a layer
//! first. A `clip-path` on the clip path itself intersects (the content is multiplied by
//! both), as resvg does. Invariant: only the `region` of a layer (the box its content drew
//! on) is read or written, so a clip costs the area it covers, not the canvas's.

use crate::paint::affine;
use crate::render::{convert_path, fill_shape, is_crisp, Ctx};
use crate::SvgError;
use scanray_raster::{Affine, Canvas, FillRule, Paint, Rect, Rgba8};

/// The coverage of `clip` under `ts` (the clipped element's transform) as the alpha of a
/// canvas-sized layer.
pub(crate) fn clip_mask(
    clip: &usvg::ClipPath,
    ts: &Affine,
    width: u32,
    height: u32,
    ctx: &mut Ctx,
) -> Result<Canvas, SvgError> {
    let mut mask = Canvas::new(width, height)?;
    let t = ts.then_after(&affine(clip.transform()));
    draw_children(clip.root(), &t, &mut mask, ctx, 0)?;
    Ok(mask)
}

/// Multiplies the content by `clip`, and by the clip paths on it, over `region`.
pub(crate) fn apply(
    clip: &usvg::ClipPath,
    ts: &Affine,
    layer: &mut Canvas,
    region: Rect,
    ctx: &mut Ctx,
) -> Result<(), SvgError> {
    let mask = clip_mask(clip, ts, layer.width(), layer.height(), ctx)?;
    multiply_by(layer, region, |x, y| alpha_at(&mask, x, y));
    if let Some(inner) = clip.clip_path() {
        apply(inner, ts, layer, region, ctx)?;
    }
    Ok(())
}

fn alpha_at(c: &Canvas, x: i32, y: i32) -> u8 {
    c.data()[(y as usize * c.width() as usize + x as usize) * 4 + 3]
}

/// Multiplies every premultiplied pixel of `layer` in `region` by `m(x, y) / 255`.
pub(crate) fn multiply_by(layer: &mut Canvas, region: Rect, m: impl Fn(i32, i32) -> u8) {
    let r = region.intersect(&layer.bounds());
    if r.is_empty() {
        return;
    }
    let stride = layer.width() as usize * 4;
    let data = layer.data_mut();
    for y in r.y0..r.y1 {
        let row = y as usize * stride;
        for x in r.x0..r.x1 {
            let i = row + x as usize * 4;
            if data[i + 3] == 0 {
                continue;
            }
            let a = m(x, y);
            if a == 255 {
                continue;
            }
            for k in 0..4 {
                let t = data[i + k] as u32 * a as u32 + 128;
                data[i + k] = ((t + (t >> 8)) >> 8) as u8;
            }
        }
    }
}

const DEPTH_LIMIT: usize = 16;

fn draw_children(
    g: &usvg::Group,
    ts: &Affine,
    mask: &mut Canvas,
    ctx: &mut Ctx,
    depth: usize,
) -> Result<(), SvgError> {
    for node in g.children() {
        match node {
            usvg::Node::Path(p) => {
                if !p.is_visible() {
                    continue;
                }
                let Some(f) = p.fill() else { continue };
                let rule = match f.rule() {
                    usvg::FillRule::NonZero => FillRule::NonZero,
                    usvg::FillRule::EvenOdd => FillRule::EvenOdd,
                };
                let contours = convert_path(p.data())
                    .transform(ts)
                    .fill_contours(ctx.opts.tolerance)?;
                fill_shape(
                    &contours,
                    rule,
                    &Paint::Solid(Rgba8::BLACK),
                    is_crisp(p),
                    p.id(),
                    mask,
                    ctx,
                )?;
            }
            usvg::Node::Text(t) => draw_children(t.flattened(), ts, mask, ctx, depth)?,
            usvg::Node::Group(cg) if depth < DEPTH_LIMIT => {
                let t = ts.then_after(&affine(cg.transform()));
                match cg.clip_path() {
                    Some(inner) => {
                        // Clipped on its own layer, then added to the coverage.
                        let mut layer = Canvas::new(mask.width(), mask.height())?;
                        draw_children(cg, &t, &mut layer, ctx, depth + 1)?;
                        let all = layer.bounds();
                        apply(inner, &t, &mut layer, all, ctx)?;
                        mask.composite(&layer, all, 255, scanray_raster::BlendSpace::Srgb);
                    }
                    None => draw_children(cg, &t, mask, ctx, depth + 1)?,
                }
            }
            _ => {}
        }
    }
    Ok(())
}
