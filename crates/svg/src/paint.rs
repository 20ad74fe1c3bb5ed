//! SVG paint servers as raster paints: solid colours, linear and radial gradients, and
//! patterns, each resolved once per fill or stroke into a [`scanray_raster::Paint`].
//!
//! - Gradients: usvg has already resolved `href` inheritance, units (object bounding box
//!   units become a transform), stop offsets and colours, and turned degenerate gradients
//!   (one stop, zero-length vector, zero radius) into solid colours. Each stop's alpha is
//!   `stop-opacity × fill-/stroke-opacity`, rounded to 8 bits; the gradient is placed by
//!   `device · path transform · gradientTransform`, and a radial gradient's focal circle
//!   has radius `fr` at `(fx, fy)`.
//! - Patterns: the tile (`pattern.root()`, in tile space after usvg's viewBox and content
//!   units) is rendered into its own canvas at the device scale of the pattern's
//!   transform — the row norms `(√(a²+c²), √(b²+d²))` of `device · path transform ·
//!   patternTransform`, tiny-skia's `get_scale`, which under a skew differ from the column
//!   norms and so change the tile's size and (through the rounding) its period —
//!   sized `round(w·sx) × round(h·sy)`, and then used as a repeating image shader placed
//!   by `device · path transform · patternTransform · translate(x, y) · scale(1/sx, 1/sy)`,
//!   as resvg does, and sampled bicubically as resvg does, or nearest-neighbour where that
//!   placement is a pure translation, as tiny-skia does (see [`sampling`]). Tiles are bounded to [`MAX_TILE_SIDE`] pixels a side (a larger one is
//!   rendered at a lower resolution) and patterns nest at most [`MAX_PATTERN_DEPTH`] deep.

use scanray_raster::{Affine, Canvas, Filter, Gradient, ImageShader, Paint, Rgba8, Spread};
use scanray_raster::{Stop, Tiling};

/// The largest side of a rendered pattern tile, in pixels.
pub const MAX_TILE_SIDE: f64 = 2048.0;

/// The deepest nesting of patterns inside pattern tiles.
pub const MAX_PATTERN_DEPTH: usize = 8;

/// A paint resolved for one fill or stroke, owning what its [`Paint`] borrows.
pub(crate) enum Resolved {
    Solid(Rgba8),
    Gradient(Gradient),
    Pattern {
        tile: Canvas,
        to_device: Affine,
        filter: Filter,
        opacity: u8,
    },
}

impl Resolved {
    /// The raster paint, `None` for one that paints nothing.
    pub(crate) fn paint(&self) -> Option<Paint<'_>> {
        match self {
            Resolved::Solid(c) if c.a == 0 => None,
            Resolved::Solid(c) => Some(Paint::Solid(*c)),
            Resolved::Gradient(g) => Some(Paint::Gradient(g.clone())),
            Resolved::Pattern {
                tile,
                to_device,
                filter,
                opacity,
            } => ImageShader::new(tile, to_device, *filter, Tiling::Repeat, *opacity)
                .map(Paint::Image),
        }
    }
}

/// The filter for a picture (a pattern tile or an `<image>`) that `place` puts on the
/// device: nearest-neighbour when `place` is a pure translation, fractional or not, and
/// `wanted` otherwise. tiny-skia, and so resvg, samples such pictures that way whatever
/// the requested quality, so a tile offset by half a pixel keeps its hard edges instead
/// of being blurred across two pixels. `straight` says that no transform that went into
/// `place` rotates or skews: rotations that undo each other can leave an exact
/// translation in f64 where tiny-skia's f32 product is not one, and resvg then samples
/// with the requested filter.
pub(crate) fn sampling(place: &Affine, straight: bool, wanted: Filter) -> Filter {
    const EPS: f64 = 1e-9;
    let [a, b, c, d, _, _] = place.0;
    let translation = (a - 1.0).abs() < EPS && (d - 1.0).abs() < EPS && b == 0.0 && c == 0.0;
    if straight && translation {
        Filter::Nearest
    } else {
        wanted
    }
}

/// Whether `t` neither rotates nor skews.
pub(crate) fn is_straight(t: &Affine) -> bool {
    t.0[1] == 0.0 && t.0[2] == 0.0
}

pub(crate) fn affine(t: usvg::Transform) -> Affine {
    Affine([
        t.sx as f64,
        t.ky as f64,
        t.kx as f64,
        t.sy as f64,
        t.tx as f64,
        t.ty as f64,
    ])
}

fn alpha8(a: f32) -> u8 {
    (a * 255.0).round().clamp(0.0, 255.0) as u8
}

fn spread(s: usvg::SpreadMethod) -> Spread {
    match s {
        usvg::SpreadMethod::Pad => Spread::Pad,
        usvg::SpreadMethod::Reflect => Spread::Reflect,
        usvg::SpreadMethod::Repeat => Spread::Repeat,
    }
}

fn stops(g: &usvg::BaseGradient, opacity: f32) -> Vec<Stop> {
    g.stops()
        .iter()
        .map(|s| {
            let c = s.color();
            Stop {
                offset: s.offset().get() as f64,
                color: Rgba8::new(c.red, c.green, c.blue, alpha8(s.opacity().get() * opacity)),
            }
        })
        .collect()
}

/// Resolves a gradient or solid colour; a pattern is [`Pattern`] (it needs the renderer).
pub(crate) enum Server<'a> {
    Done(Option<Resolved>),
    Pattern(&'a usvg::Pattern, f32),
}

/// `ts` maps the path's user space to the device.
pub(crate) fn resolve<'a>(paint: &'a usvg::Paint, opacity: f32, ts: &Affine) -> Server<'a> {
    let r = match paint {
        usvg::Paint::Color(c) => Some(Resolved::Solid(Rgba8::new(
            c.red,
            c.green,
            c.blue,
            alpha8(opacity),
        ))),
        usvg::Paint::LinearGradient(g) => {
            let to_device = ts.then_after(&affine(g.transform()));
            Gradient::linear(
                [g.x1() as f64, g.y1() as f64],
                [g.x2() as f64, g.y2() as f64],
                &stops(g, opacity),
                spread(g.spread_method()),
                &to_device,
            )
            .map(Resolved::Gradient)
        }
        usvg::Paint::RadialGradient(g) => {
            let to_device = ts.then_after(&affine(g.transform()));
            Gradient::radial(
                [g.fx() as f64, g.fy() as f64],
                g.fr().get() as f64,
                [g.cx() as f64, g.cy() as f64],
                g.r().get() as f64,
                &stops(g, opacity),
                spread(g.spread_method()),
                &to_device,
            )
            .map(Resolved::Gradient)
        }
        usvg::Paint::Pattern(p) => return Server::Pattern(p, opacity),
    };
    Server::Done(r)
}

/// The tile of a pattern: its canvas size, the transform to render its content with, and
/// the transform that places the rendered tile on the device. `None` for a tile that
/// covers no pixel or a degenerate transform.
pub(crate) fn pattern_layout(p: &usvg::Pattern, ts: &Affine) -> Option<(u32, u32, Affine, Affine)> {
    let pt = ts.then_after(&affine(p.transform()));
    let (mut sx, mut sy) = crate::filter::axis_scale(&pt);
    let r = p.rect();
    let (w, h) = (r.width() as f64, r.height() as f64);
    if !(sx.is_finite() && sy.is_finite() && sx > 0.0 && sy > 0.0) {
        return None;
    }
    sx = sx.min(MAX_TILE_SIDE / w);
    sy = sy.min(MAX_TILE_SIDE / h);
    let (tw, th) = ((w * sx).round(), (h * sy).round());
    if !(tw >= 1.0 && th >= 1.0) {
        return None;
    }
    // The content in the SVG pixel convention, shifted to scanray's pixel centres.
    let content = Affine::translate(-0.5, -0.5).then_after(&Affine::scale(sx, sy));
    let place = pt
        .then_after(&Affine::translate(r.x() as f64, r.y() as f64))
        .then_after(&Affine::scale(1.0 / sx, 1.0 / sy));
    Some((tw as u32, th as u32, content, place))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first path's fill pattern in `svg`.
    fn first_pattern(tree: &usvg::Tree) -> std::sync::Arc<usvg::Pattern> {
        for node in tree.root().children() {
            if let usvg::Node::Path(p) = node {
                if let Some(usvg::Paint::Pattern(pat)) = p.fill().map(|f| f.paint()) {
                    return pat.clone();
                }
            }
        }
        panic!("no pattern fill");
    }

    /// Under `skewX(45)` the tile is sized by the transform's row norms (√2 along x, 1 along
    /// y), as tiny-skia's `get_scale` measures it, not by its column norms (1 and √2).
    #[test]
    fn skewed_pattern_tiles_use_the_row_norms() {
        let svg = r##"<svg xmlns="http://www.w3.org/2000/svg" width="100" height="100">
            <pattern id="p" patternUnits="userSpaceOnUse" width="10" height="10"
                     patternTransform="skewX(45)">
              <rect width="5" height="5" fill="#000000"/></pattern>
            <rect width="100" height="100" fill="url(#p)"/></svg>"##;
        let (tree, _) = crate::parse(svg.as_bytes()).unwrap();
        let pat = first_pattern(&tree);
        let (w, h, _, place) = pattern_layout(&pat, &Affine::IDENTITY).unwrap();
        assert_eq!((w, h), (14, 10));
        // One tile row is exactly 10 units tall; the tile's 14 px span 14/√2 units across.
        let [a, b, c, d, _, _] = place.0;
        assert!((d - 1.0).abs() < 1e-6 && b.abs() < 1e-9, "{:?}", place.0);
        assert!((a - 1.0 / 2f64.sqrt()).abs() < 1e-6, "{:?}", place.0);
        assert!((c - 1.0).abs() < 1e-6, "{:?}", place.0);
    }
}
