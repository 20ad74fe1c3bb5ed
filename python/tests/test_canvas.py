"""scanray.Canvas: the zero-copy view, fills against exact coverage, strokes, PNG."""

import gc

import numpy as np
import pytest

import scanray
from scanray import draw


def test_pixels_are_a_live_view_that_keeps_the_canvas_alive():
    c = scanray.Canvas(7, 5)
    p = c.pixels
    assert p.shape == (5, 7, 4) and p.dtype == np.uint8 and p.flags.writeable
    c.clear((10, 20, 30))
    assert p[4, 6].tolist() == [10, 20, 30, 255]
    p[0, 0] = [1, 2, 3, 255]
    assert c.pixels[0, 0].tolist() == [1, 2, 3, 255]
    del c
    gc.collect()
    assert p[0, 0].tolist() == [1, 2, 3, 255] and p[1, 1].tolist() == [10, 20, 30, 255]


def test_fill_alpha_is_the_exact_coverage():
    rng = np.random.default_rng(7)
    for _ in range(20):
        pts = rng.uniform(-3, 35, size=(6, 2))
        c = scanray.Canvas(32, 24)
        c.fill_polygon(pts, (0, 0, 0, 255))
        # Exact coverage with the same (x, y) -> (row, col) mapping.
        cov = draw.polygon_coverage(pts[:, 1], pts[:, 0], (24, 32))
        assert np.abs(c.pixels[..., 3].astype(int) - np.round(cov * 255)).max() <= 1


def test_aliased_fill_is_the_pixel_centre_rule():
    pts = np.array([[0.3, 0.2], [9.7, 1.1], [5.2, 7.9]])
    c = scanray.Canvas(12, 10)
    c.fill_polygon(pts, (255, 255, 255), aa="none")
    rr, cc = draw.polygon(pts[:, 1], pts[:, 0], shape=(10, 12))
    mask = np.zeros((10, 12), bool)
    mask[rr, cc] = True
    assert np.array_equal(c.pixels[..., 3] == 255, mask)
    assert set(np.unique(c.pixels[..., 3])) <= {0, 255}


def test_supersampled_fill_levels_are_multiples_of_one_sixteenth():
    c = scanray.Canvas(16, 16)
    c.fill_polygon([[1.1, 1.3], [14.2, 3.3], [6.6, 13.9]], (0, 0, 0), aa="ssaa4")
    levels = np.unique(c.pixels[..., 3].astype(int))
    assert all(min(abs(v - k * 255 / 16) for k in range(17)) <= 1 for v in levels)


def test_fill_rules_and_multiple_contours():
    outer = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float) - 0.5
    inner = np.array([[3, 3], [7, 3], [7, 7], [3, 7]], float) - 0.5
    a = scanray.Canvas(10, 10)
    a.fill_polygon([outer, inner], (0, 0, 0), rule="evenodd")
    assert a.pixels[5, 5, 3] == 0 and a.pixels[1, 1, 3] == 255
    b = scanray.Canvas(10, 10)
    b.fill_polygon([outer, inner], (0, 0, 0), rule="nonzero")
    assert b.pixels[5, 5, 3] == 255


def test_stroke_area_matches_width_times_length():
    c = scanray.Canvas(64, 16)
    c.stroke([[8.0, 8.0], [56.0, 8.0]], 4.0, (0, 0, 0))
    area = c.pixels[..., 3].astype(float).sum() / 255
    assert abs(area - 4.0 * 48.0) < 0.5
    c2 = scanray.Canvas(64, 16)
    c2.stroke([[8.0, 8.0], [56.0, 8.0]], 4.0, (0, 0, 0), cap="square")
    area2 = c2.pixels[..., 3].astype(float).sum() / 255
    assert abs(area2 - 4.0 * 52.0) < 0.5
    c3 = scanray.Canvas(64, 16)
    c3.stroke([[8.0, 8.0], [56.0, 8.0]], 4.0, (0, 0, 0), dash=[6.0, 6.0])
    area3 = c3.pixels[..., 3].astype(float).sum() / 255
    assert abs(area3 - 4.0 * 24.0) < 0.5


def test_line_and_circle_match_draw():
    c = scanray.Canvas(20, 20)
    c.line(1, 2, 17, 11, (255, 255, 255))
    rr, cc = draw.line(2, 1, 11, 17)
    mask = np.zeros((20, 20), bool)
    mask[rr, cc] = True
    assert np.array_equal(c.pixels[..., 3] == 255, mask)
    d = scanray.Canvas(20, 20)
    d.circle(10, 9, 6, (255, 255, 255), width=1, aa="none")
    rr, cc = draw.circle_perimeter(9, 10, 6)
    mask = np.zeros((20, 20), bool)
    mask[rr, cc] = True
    assert np.array_equal(d.pixels[..., 3] == 255, mask)
    e = scanray.Canvas(40, 40)
    e.circle(20, 20, 10.5, (0, 0, 0))
    assert abs(e.pixels[..., 3].astype(float).sum() / 255 - np.pi * 10.5**2) < 1.0


def test_translucent_colour_is_premultiplied():
    c = scanray.Canvas(4, 4)
    c.fill_polygon([[-1, -1], [5, -1], [5, 5], [-1, 5]], (200, 100, 50, 128))
    assert c.pixels[0, 0].tolist() == [100, 50, 25, 128]


def test_draw_svg_composites_over(tmp_path):
    c = scanray.Canvas(8, 4)
    c.clear((0, 0, 255))
    doc = (
        '<svg xmlns="http://www.w3.org/2000/svg" width="8" height="4">'
        '<rect width="4" height="4" fill="#ff0000"/></svg>'
    )
    assert c.draw_svg(doc) == []
    assert c.pixels[0, 0].tolist() == [255, 0, 0, 255]
    assert c.pixels[0, 7].tolist() == [0, 0, 255, 255]


def test_to_png_round_trip_and_atomic(tmp_path):
    PIL = pytest.importorskip("PIL.Image")
    c = scanray.Canvas(5, 3)
    c.fill_polygon([[-0.5, -0.5], [2.5, -0.5], [2.5, 2.5], [-0.5, 2.5]], (10, 200, 30))
    out = tmp_path / "c.png"
    c.to_png(out)
    img = np.asarray(PIL.open(out).convert("RGBA"))
    assert img[1, 1].tolist() == [10, 200, 30, 255] and img[1, 4, 3] == 0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png"]
    with pytest.raises(OSError):
        c.to_png(tmp_path / "no" / "such" / "dir.png")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c.png"]


def test_errors():
    with pytest.raises(ValueError):
        scanray.Canvas(0, 5)
    with pytest.raises(ValueError):
        scanray.Canvas(-1, 5)
    with pytest.raises(ValueError, match="exceeds"):
        scanray.Canvas(1 << 20, 1 << 20)
    c = scanray.Canvas(4, 4)
    with pytest.raises(ValueError, match="NaN"):
        c.fill_polygon([[0, 0], [float("nan"), 1], [2, 2]], (0, 0, 0))
    with pytest.raises(ValueError, match="shape"):
        c.fill_polygon(np.zeros((3, 3)), (0, 0, 0))
    with pytest.raises(TypeError):
        c.fill_polygon([["a", "b"]], (0, 0, 0))
    with pytest.raises(ValueError):
        c.fill_polygon([[0, 0], [1, 0], [1, 1]], (0, 0, 300))
    with pytest.raises(TypeError):
        c.fill_polygon([[0, 0], [1, 0], [1, 1]], "red")
    with pytest.raises(ValueError):
        c.fill_polygon([[0, 0], [1, 0], [1, 1]], (0, 0, 0), aa="ssaa99")
    with pytest.raises(ValueError):
        c.fill_polygon([[0, 0], [1, 0], [1, 1]], (0, 0, 0), rule="odd")
    with pytest.raises(ValueError):
        c.stroke([[0, 0], [3, 3]], -1.0, (0, 0, 0))
    with pytest.raises(ValueError):
        c.stroke([[0, 0], [3, 3]], 1.0, (0, 0, 0), join="pointy")
    with pytest.raises(ValueError):
        c.circle(1, 1, float("inf"), (0, 0, 0))
    with pytest.raises(ValueError, match="<string>:1:"):
        c.draw_svg("<svg")
