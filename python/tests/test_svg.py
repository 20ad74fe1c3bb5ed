"""scanray.svg.render: pixels, sizes, errors with file:line:column."""

import numpy as np
import pytest

from scanray import svg

RECT = (
    '<svg xmlns="http://www.w3.org/2000/svg" width="8" height="4">'
    '<rect x="0" y="0" width="4" height="4" fill="#ff0000"/>'
    '<rect x="4" y="0" width="4" height="4" fill="#0000ff" fill-opacity="0.5"/></svg>'
)


def test_render_pixels_straight_alpha():
    img = svg.render(RECT)
    assert img.dtype == np.uint8 and img.shape == (4, 8, 4)
    assert (img[:, :4] == [255, 0, 0, 255]).all()
    # Straight alpha: the blue keeps its full value at half opacity.
    assert (img[:, 4:, 2] == 255).all() and (abs(img[:, 4:, 3].astype(int) - 128) <= 1).all()


def test_width_scales_and_bytes_and_path(tmp_path):
    a = svg.render(RECT, width=16)
    assert a.shape == (8, 16, 4)
    p = tmp_path / "r.svg"
    p.write_text(RECT)
    assert np.array_equal(svg.render(p), svg.render(RECT.encode()))
    assert np.array_equal(svg.render(str(p)), svg.render(RECT))


def test_edges_are_exact_area():
    # A rect from x = 0.5 to 2.5 (SVG units): pixels 0 and 2 half covered, pixel 1 whole.
    doc = (
        '<svg xmlns="http://www.w3.org/2000/svg" width="4" height="1">'
        '<rect x="0.5" y="0" width="2" height="1" fill="#000"/></svg>'
    )
    a = svg.render(doc)[0, :, 3].astype(int)
    assert a.tolist() == [128, 255, 128, 0]


def test_warnings_name_skipped_features():
    doc = (
        '<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4">\n'
        "<text x='0' y='4'>hi</text></svg>"
    )
    img, warnings = svg.render_with_warnings(doc)
    assert img.shape == (4, 4, 4)
    assert any("<string>:2:1:" in w and "text" in w for w in warnings)


def test_syntax_error_has_line_and_column(tmp_path):
    with pytest.raises(ValueError, match=r"^<string>:2:\d+: "):
        svg.render('<svg xmlns="http://www.w3.org/2000/svg" width="4" height="4">\n<rect</svg>')
    p = tmp_path / "bad.svg"
    p.write_text('<svg xmlns="http://www.w3.org/2000/svg">\n\n  <g></svg>')
    with pytest.raises(ValueError, match=r"bad\.svg:\d+:\d+: "):
        svg.render(p)


def test_missing_file_and_bad_arguments(tmp_path):
    with pytest.raises(OSError):
        svg.render(tmp_path / "missing.svg")
    with pytest.raises(TypeError):
        svg.render(3.5)
    with pytest.raises(ValueError):
        svg.render(RECT, width=0)
    with pytest.raises(ValueError):
        svg.render(RECT, aa="fancy")
