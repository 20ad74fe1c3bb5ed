//! Drawing the outline primitives onto a [`Canvas`]: the clipped iterators of [`crate::line`],
//! [`crate::circle`] and [`crate::ellipse`] feed pixels to the canvas, which alone blends.
//!
//! Every primitive is clipped to the canvas bounds *before* it is walked, so a shape far
//! off-canvas costs only its visible part. Opaque colours take a fast path that stores the
//! premultiplied colour straight into the pixel rows (identical to source-over at full
//! coverage); other colours go through [`Canvas::plot`].

use crate::color::premultiply;
use crate::{
    circle_points_clipped, disk_spans_clipped, ellipse_points, line_points_clipped, Canvas, Point,
    RasterError, Rgba8,
};

impl Canvas {
    /// Writes every point of `points` (which must lie inside the canvas) in `color`.
    /// Opaque colours are stored directly; others are blended source-over.
    pub fn plot_points(&mut self, points: impl Iterator<Item = Point>, color: Rgba8) {
        if color.a == 255 {
            let px = premultiply(color);
            let w = self.width() as usize;
            let data = self.data_mut();
            points.for_each(|p| {
                debug_assert!(p.x >= 0 && p.y >= 0);
                let i = (p.y as usize * w + p.x as usize) * 4;
                if let Some(dst) = data.get_mut(i..i + 4) {
                    dst.copy_from_slice(&px);
                }
            });
        } else {
            for p in points {
                self.plot(p, color);
            }
        }
    }

    /// Draws the midpoint line from `p0` to `p1` (see [`crate::line_points`]), clipped to the canvas.
    pub fn draw_line(&mut self, p0: impl Into<Point>, p1: impl Into<Point>, color: Rgba8) {
        let it = line_points_clipped(p0, p1, self.bounds());
        self.plot_points(it, color);
    }

    /// Draws the midpoint circle (see [`crate::circle_points`]), clipped to the canvas; every pixel
    /// is written once, so translucent colours blend once.
    pub fn draw_circle(&mut self, center: impl Into<Point>, radius: u32, color: Rgba8) {
        let it = circle_points_clipped(center, radius, self.bounds());
        self.plot_points(it, color);
    }

    /// Fills the disk whose outline is [`Canvas::draw_circle`]'s, one span per row.
    pub fn fill_disk(&mut self, center: impl Into<Point>, radius: u32, color: Rgba8) {
        for s in disk_spans_clipped(center, radius, self.bounds()) {
            self.fill_span(s.y, s.x0, s.x1, color);
        }
    }

    /// Draws the midpoint ellipse with semi-axes `semi_x`, `semi_y` (see [`crate::ellipse_points`]),
    /// skipping off-canvas pixels. Errors when a semi-axis exceeds
    /// [`crate::MAX_SEMI_AXIS`].
    pub fn draw_ellipse(
        &mut self,
        center: impl Into<Point>,
        semi_x: u32,
        semi_y: u32,
        color: Rgba8,
    ) -> Result<(), RasterError> {
        let bounds = self.bounds();
        let it = ellipse_points(center, semi_x, semi_y)?.filter(|p| bounds.contains(*p));
        self.plot_points(it, color);
        Ok(())
    }
}
