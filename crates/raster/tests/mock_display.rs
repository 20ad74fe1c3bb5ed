//! A mock display in the style of embedded-graphics' `MockDisplay`: it **panics** when a pixel
//! is written twice or out of bounds, and its tests state expectations as ASCII art a reader
//! can check by eye (`#` = drawn, space = untouched). The exactly-once guarantees of circles,
//! ellipses and clipped lines are checked by drawing through it.

use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use scanray_raster::{
    circle_points, circle_points_clipped, disk_spans, ellipse_points, line_points,
    line_points_clipped, Point, Rect,
};

struct MockCanvas {
    w: i32,
    h: i32,
    px: Vec<bool>,
}

impl MockCanvas {
    fn new(w: i32, h: i32) -> Self {
        Self {
            w,
            h,
            px: vec![false; (w * h) as usize],
        }
    }

    fn bounds(&self) -> Rect {
        Rect::new(0, 0, self.w, self.h)
    }

    /// Marks one pixel; panics on out-of-bounds or on a second write.
    fn set(&mut self, p: Point) {
        assert!(self.bounds().contains(p), "out of bounds: {p:?}");
        let i = (p.y * self.w + p.x) as usize;
        assert!(!self.px[i], "pixel {p:?} drawn twice");
        self.px[i] = true;
    }

    fn draw(&mut self, pts: impl IntoIterator<Item = Point>) -> &mut Self {
        for p in pts {
            self.set(p);
        }
        self
    }

    fn ascii(&self) -> Vec<String> {
        (0..self.h)
            .map(|y| {
                (0..self.w)
                    .map(|x| {
                        if self.px[(y * self.w + x) as usize] {
                            '#'
                        } else {
                            ' '
                        }
                    })
                    .collect::<String>()
                    .trim_end()
                    .to_string()
            })
            .collect()
    }

    fn assert_pattern(&self, want: &[&str]) {
        let got = self.ascii();
        let want: Vec<String> = want.iter().map(|s| s.trim_end().to_string()).collect();
        assert_eq!(got, want, "\ngot:\n{}\n", got.join("|\n"));
    }
}

#[test]
fn a_shallow_line_and_its_ties() {
    // dy/dx = 2/8: ideal y = ¼, ½, ¾ … at x = 1, 2, 3; at x = 2 and 6 the ties go up.
    let mut d = MockCanvas::new(9, 3);
    d.draw(line_points((0, 0), (8, 2)));
    d.assert_pattern(&[
        "###", //
        "   ####",
        "       ##",
    ]);
    // Same set drawn from the other end (a second draw on a fresh display).
    let mut e = MockCanvas::new(9, 3);
    e.draw(line_points((8, 2), (0, 0)));
    assert_eq!(d.ascii(), e.ascii());
}

#[test]
fn a_steep_line() {
    let mut d = MockCanvas::new(3, 7);
    d.draw(line_points((0, 0), (2, 6)));
    d.assert_pattern(&[
        "#", //
        "#", " #", " #", " #", "  #", "  #",
    ]);
}

#[test]
fn circle_of_radius_4() {
    let mut d = MockCanvas::new(9, 9);
    d.draw(circle_points((4, 4), 4));
    d.assert_pattern(&[
        // y(x) = ⌊(1 + isqrt(64 − 4x²))/2⌋: y(0) = y(1) = 4, y(2) = y(3) = 3.
        "   ###", //
        " ##   ##",
        " #     #",
        "#       #",
        "#       #",
        "#       #",
        " #     #",
        " ##   ##",
        "   ###",
    ]);
}

#[test]
fn small_circles_and_a_disk() {
    let mut d = MockCanvas::new(7, 3);
    d.draw(circle_points((1, 1), 1));
    d.draw(circle_points((5, 1), 0));
    d.assert_pattern(&[
        " #", //
        "# #  #", " #",
    ]);
    let mut e = MockCanvas::new(7, 7);
    for s in disk_spans((3, 3), 3) {
        e.draw((s.x0..s.x1).map(|x| Point::new(x, s.y)));
    }
    e.assert_pattern(&[
        "  ###", //
        " #####", "#######", "#######", "#######", " #####", "  ###",
    ]);
}

#[test]
fn an_ellipse() {
    let mut d = MockCanvas::new(13, 7);
    d.draw(ellipse_points((6, 3), 6, 3).unwrap());
    d.assert_pattern(&[
        "   #######", //
        " ##       ##",
        "#           #",
        "#           #",
        "#           #",
        " ##       ##",
        "   #######",
    ]);
}

#[test]
fn clipped_shapes_draw_each_visible_pixel_once() {
    let mut rng = Pcg64::seed_from_u64(5);
    for _ in 0..300 {
        let mut d = MockCanvas::new(64, 48);
        let clip = d.bounds();
        let c = Point::new(rng.gen_range(-100..160), rng.gen_range(-100..160));
        d.draw(circle_points_clipped(c, rng.gen_range(0..200), clip));
        let mut e = MockCanvas::new(64, 48);
        let p0 = Point::new(
            rng.gen_range(-1_000_000..1_000_000),
            rng.gen_range(-1_000..1_000),
        );
        let p1 = Point::new(
            rng.gen_range(-1_000_000..1_000_000),
            rng.gen_range(-1_000..1_000),
        );
        e.draw(line_points_clipped(p0, p1, clip));
        let mut f = MockCanvas::new(200, 200);
        f.draw(ellipse_points((100, 100), rng.gen_range(0..100), rng.gen_range(0..100)).unwrap());
    }
}
