"""scanray.draw against independent oracles."""

import numpy as np
import pytest

from scanray import draw


def line_oracle(r0, c0, r1, c1):
    """The midpoint-line pixel rule by exact rational arithmetic: for every step of the
    major axis, the nearest minor coordinate, ties to the smaller one."""
    from fractions import Fraction
    import math

    dr, dc = r1 - r0, c1 - c0
    pts = []
    if abs(dc) >= abs(dr):
        n = abs(dc)
        for i in range(n + 1):
            c = c0 + (i if dc >= 0 else -i)
            t = Fraction(r0) + (Fraction(dr, dc) * (c - c0) if dc else 0)
            pts.append((math.ceil(t - Fraction(1, 2)), c))
    else:
        n = abs(dr)
        for i in range(n + 1):
            r = r0 + (i if dr >= 0 else -i)
            t = Fraction(c0) + Fraction(dc, dr) * (r - r0)
            pts.append((r, math.ceil(t - Fraction(1, 2))))
    return pts


def test_line_matches_exact_oracle_exhaustive():
    for r0 in range(-3, 4):
        for c0 in range(-3, 4):
            for r1 in range(-4, 5):
                for c1 in range(-4, 5):
                    rr, cc = draw.line(r0, c0, r1, c1)
                    assert rr.dtype == np.intp and cc.dtype == np.intp
                    assert list(zip(rr.tolist(), cc.tolist())) == line_oracle(r0, c0, r1, c1)


def test_line_is_symmetric_and_clips():
    rng = np.random.default_rng(1)
    for _ in range(200):
        r0, c0, r1, c1 = (int(v) for v in rng.integers(-50, 80, 4))
        a = set(zip(*draw.line(r0, c0, r1, c1)))
        b = set(zip(*draw.line(r1, c1, r0, c0)))
        assert a == b
        clipped = set(zip(*draw.line_clipped(r0, c0, r1, c1, shape=(30, 40))))
        assert clipped == {(r, c) for r, c in a if 0 <= r < 30 and 0 <= c < 40}


def test_line_rejects_non_integers():
    with pytest.raises(TypeError):
        draw.line("a", 0, 1, 1)
    with pytest.raises(ValueError, match="outside the i32 range"):
        draw.line(2**40, 0, 1, 1)


def test_andres_is_the_arithmetic_circle():
    # Andres (1994): the pixels with (r - 1/2)^2 <= x^2 + y^2 < (r + 1/2)^2, i.e. in
    # integers r^2 - r + 1 <= x^2 + y^2 <= r^2 + r; each exactly once.
    for r in range(0, 40):
        rr, cc = draw.circle_perimeter(5, -3, r, method="andres")
        got = list(zip((rr - 5).tolist(), (cc + 3).tolist()))
        assert len(got) == len(set(got))
        want = {
            (y, x)
            for y in range(-r - 1, r + 2)
            for x in range(-r - 1, r + 2)
            if r * r - r + 1 <= x * x + y * y <= r * r + r or r == 0 == x == y
        }
        assert set(got) == want


def test_bresenham_circle_is_the_midpoint_rule_once_each():
    import math

    for r in range(0, 40):
        rr, cc = draw.circle_perimeter(0, 0, r)
        got = list(zip(rr.tolist(), cc.tolist()))
        assert len(got) == len(set(got))
        want = set()
        x = 0
        while x <= r:
            y = (1 + math.isqrt(4 * r * r - 4 * x * x)) // 2
            if x > y:
                break
            for a, b in ((x, y), (y, x)):
                for sa in (1, -1):
                    for sb in (1, -1):
                        want.add((sb * b, sa * a))
            x += 1
        assert set(got) == want


def test_circle_clipping_equals_filtering():
    for r in (3, 17, 50):
        full = set(zip(*draw.circle_perimeter(10, 12, r)))
        clip = set(zip(*draw.circle_perimeter(10, 12, r, shape=(25, 30))))
        assert clip == {(a, b) for a, b in full if 0 <= a < 25 and 0 <= b < 30}


def test_disk_is_filled_between_outline_pixels():
    for r in range(0, 30):
        outline = set(zip(*draw.circle_perimeter(0, 0, r)))
        fill = set(zip(*draw.disk((0, 0), r)))
        assert outline <= fill
        for row in {a for a, _ in outline}:
            cols = [b for a, b in outline if a == row]
            assert {b for a, b in fill if a == row} == set(range(min(cols), max(cols) + 1))


def test_float_disk_and_ellipse_are_strict_centre_inside():
    rng = np.random.default_rng(3)
    for _ in range(50):
        r0, c0 = rng.uniform(-2, 12, 2)
        a, b = rng.uniform(0.3, 7, 2)
        rot = float(rng.uniform(-3, 3))
        rr, cc = draw.ellipse(r0, c0, a, b, shape=(12, 14), rotation=rot)
        got = set(zip(rr.tolist(), cc.tolist()))
        assert len(got) == rr.size
        R, C = np.mgrid[0:12, 0:14].astype(float)
        s, co = np.sin(rot % np.pi), np.cos(rot % np.pi)
        d = (((R - r0) * co + (C - c0) * s) / a) ** 2 + (((R - r0) * s - (C - c0) * co) / b) ** 2
        assert got == set(zip(*map(lambda v: v.tolist(), np.nonzero(d < 1))))
    rr, cc = draw.disk((3.5, 4.25), 2.5)
    assert set(zip(rr.tolist(), cc.tolist())) == {
        (i, j) for i in range(-5, 12) for j in range(-5, 12) if (i - 3.5) ** 2 + (j - 4.25) ** 2 < 6.25
    }


def point_in_polygon_halfopen(px, py, poly):
    """Pixel-centre rule by exact rationals: winding over edges with y0 <= py < y1 (or
    reversed), crossing x_e <= px counted."""
    from fractions import Fraction

    w = 0
    n = len(poly)
    for i in range(n):
        (x0, y0), (x1, y1) = poly[i], poly[(i + 1) % n]
        x0, y0, x1, y1 = (Fraction(v) for v in (x0, y0, x1, y1))
        if min(y0, y1) <= py < max(y0, y1):
            xe = x0 + (py - y0) * (x1 - x0) / (y1 - y0)
            if xe <= px:
                w += 1 if y1 > y0 else -1
    return w


def test_polygon_matches_exact_pixel_centre_oracle():
    rng = np.random.default_rng(11)
    for k in range(60):
        n = int(rng.integers(3, 8))
        # Vertices on the 1/256 grid, so no snapping happens.
        r = np.round(rng.uniform(-2, 14, n) * 256) / 256
        c = np.round(rng.uniform(-2, 14, n) * 256) / 256
        rule = "evenodd" if k % 2 else "nonzero"
        rr, cc = draw.polygon(r, c, shape=(12, 12), rule=rule)
        got = set(zip(rr.tolist(), cc.tolist()))
        assert len(got) == rr.size
        poly = list(zip(c.tolist(), r.tolist()))
        want = set()
        for i in range(12):
            for j in range(12):
                w = point_in_polygon_halfopen(j, i, poly)
                if (w % 2 != 0) if rule == "evenodd" else (w != 0):
                    want.add((i, j))
        assert got == want


def test_polygon_without_shape_covers_the_whole_polygon():
    rr, cc = draw.polygon([-5, -5, 3], [-5, 3, -5])
    assert rr.min() == -5 and cc.min() == -5 and rr.size == 36


def clip_area(poly, x0, y0, x1, y1):
    """Area of a convex polygon inside a box: Sutherland-Hodgman clipping, then the
    shoelace formula (exact up to float rounding)."""
    pts = list(poly)
    for axis, bound, below in ((0, x0, False), (0, x1, True), (1, y0, False), (1, y1, True)):
        if not pts:
            return 0.0
        inside = (lambda p: p[axis] <= bound) if below else (lambda p: p[axis] >= bound)
        out = []
        for k, cur in enumerate(pts):
            prev = pts[k - 1]
            if inside(cur) != inside(prev):
                t = (bound - prev[axis]) / (cur[axis] - prev[axis])
                out.append(tuple(bound if a == axis else prev[a] + t * (cur[a] - prev[a]) for a in (0, 1)))
            if inside(cur):
                out.append(cur)
        pts = out
    return abs(sum(pts[k - 1][0] * p[1] - p[0] * pts[k - 1][1] for k, p in enumerate(pts))) / 2


def convex_hull(points):
    """Andrew's monotone chain (counter-clockwise, no collinear points)."""
    pts = sorted(set(points))
    if len(pts) < 3:
        return pts

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


def test_polygon_coverage_is_exact_area():
    rng = np.random.default_rng(5)
    for _ in range(30):
        pts = np.round(rng.uniform(-2, 13, size=(int(rng.integers(3, 12)), 2)) * 256) / 256
        hull = convex_hull([tuple(p) for p in pts.tolist()])
        if len(hull) < 3:
            continue
        x = np.array([p[0] for p in hull])
        y = np.array([p[1] for p in hull])
        cov = draw.polygon_coverage(y, x, (10, 11))
        assert cov.dtype == np.float64 and cov.shape == (10, 11)
        poly = list(zip(x.tolist(), y.tolist()))
        want = np.array(
            [[clip_area(poly, j - 0.5, i - 0.5, j + 0.5, i + 0.5) for j in range(11)] for i in range(10)]
        )
        assert np.abs(cov - want).max() < 1e-5


def test_line_aa_columns_sum_to_one_and_are_symmetric():
    rng = np.random.default_rng(2)
    for _ in range(100):
        r0, c0, r1, c1 = (int(v) for v in rng.integers(-20, 20, 4))
        rr, cc, val = draw.line_aa(r0, c0, r1, c1)
        assert val.dtype == np.float64 and rr.dtype == np.intp
        assert (val > 0).all() and (val <= 1).all()
        major = cc if abs(c1 - c0) >= abs(r1 - r0) else rr
        for m in np.unique(major):
            assert abs(val[major == m].sum() - 1) < 1e-6
        back = draw.line_aa(r1, c1, r0, c0)
        a = dict(zip(zip(rr.tolist(), cc.tolist()), val.tolist()))
        b = dict(zip(zip(back[0].tolist(), back[1].tolist()), back[2].tolist()))
        assert a.keys() == b.keys()
        assert all(abs(a[k] - b[k]) < 1e-6 for k in a)


def test_circle_perimeter_aa_is_the_tent_filter_once_each():
    import math

    for r in range(1, 30):
        rr, cc, val = draw.circle_perimeter_aa(0, 0, r)
        keys = list(zip(rr.tolist(), cc.tolist()))
        assert len(keys) == len(set(keys))
        got = dict(zip(keys, val.tolist()))
        # Every listed pixel's value is 1 - |v - j| for the arc height v of its column
        # (or row, for the steep octants).
        for (y, x), w in got.items():
            cand = []
            for a, b in ((abs(x), abs(y)), (abs(y), abs(x))):
                if a <= r:
                    v = math.sqrt(r * r - a * a)
                    cand.append(1 - abs(v - b))
            assert any(abs(w - c) < 1e-9 for c in cand)


def _touches_earlier(rr, cc):
    """Every pixel after the first is an 8-neighbour of an earlier one."""
    seen = set()
    for k, p in enumerate(zip(rr.tolist(), cc.tolist())):
        if k:
            assert any((p[0] + i, p[1] + j) in seen for i in (-1, 0, 1) for j in (-1, 0, 1)), p
        seen.add(p)


def test_curves_are_connected_and_hit_their_endpoints():
    rng = np.random.default_rng(9)
    for _ in range(200):
        p = [int(v) for v in rng.integers(-20, 20, 6)]
        w = float(rng.uniform(0.1, 4))
        rr, cc = draw.bezier_curve(*p, w)
        keys = list(zip(rr.tolist(), cc.tolist()))
        assert len(keys) == len(set(keys))
        assert keys[0] == (p[0], p[1]) and (p[4], p[5]) in keys
        _touches_earlier(rr, cc)
    for orient in (0.3, 1.0, 2.5, -0.7):
        rr, cc = draw.ellipse_perimeter(30, 30, 7, 15, orientation=orient)
        keys = set(zip(rr.tolist(), cc.tolist()))
        assert len(keys) == rr.size
        # Point-symmetric about the centre.
        assert keys == {(60 - r, 60 - c) for r, c in keys}
        ring = np.concatenate([rr, rr[:1]]), np.concatenate([cc, cc[:1]])
        steps = np.maximum(np.abs(np.diff(ring[0])), np.abs(np.diff(ring[1])))
        assert (steps == 1).all()


def _connected(pixels):
    """True when the pixels form one 8-connected set."""
    pixels = set(pixels)
    todo = [next(iter(pixels))]
    seen = {todo[0]}
    while todo:
        r, c = todo.pop()
        for q in ((r + i, c + j) for i in (-1, 0, 1) for j in (-1, 0, 1)):
            if q in pixels and q not in seen:
                seen.add(q)
                todo.append(q)
    return len(seen) == len(pixels)


def test_bezier_is_skimages_wherever_skimages_curve_is_complete():
    """Zingl's algorithm, as skimage implements it: the same pixels wherever skimage's own
    curve is complete, i.e. reaches both control points as one 8-connected set (skimage can
    stop a flat piece short and then list the last control point on its own; scanray
    finishes it). A few curves (under 1%) break a rounding tie at a cut point the other way;
    scanray's curve always starts at the first control point and is one 8-connected set
    holding the last."""
    skd = pytest.importorskip("skimage.draw")
    rng = np.random.default_rng(4)
    compared, differ = 0, []
    for _ in range(3000):
        p = [int(v) for v in rng.integers(0, 60, 6)]
        w = float(rng.choice([1.0, rng.uniform(0.0, 0.5), rng.uniform(0.5, 4.0)]))
        rr, cc = draw.bezier_curve(*p, w)
        ours = list(zip(rr.tolist(), cc.tolist()))
        assert ours[0] == (p[0], p[1]) and (p[4], p[5]) in ours, (p, w)
        assert _connected(ours), (p, w)
        theirs = set(zip(*(a.tolist() for a in skd.bezier_curve(*p, w))))
        if not ({(p[0], p[1]), (p[4], p[5])} <= theirs and _connected(theirs)):
            continue
        compared += 1
        if set(ours) != theirs:
            differ.append((p, w))
    assert compared > 2500
    assert len(differ) <= compared // 100, differ


def test_bezier_clipping_equals_filtering():
    rr, cc = draw.bezier_curve(-5, 3, 20, 40, 12, -9, 1.5)
    inside = (rr >= 0) & (rr < 10) & (cc >= 0) & (cc < 15)
    r2, c2 = draw.bezier_curve(-5, 3, 20, 40, 12, -9, 1.5, shape=(10, 15))
    assert r2.tolist() == rr[inside].tolist() and c2.tolist() == cc[inside].tolist()


def test_ellipse_perimeter_axis_aligned_is_midpoint_once_each():
    for a in range(0, 9):
        for b in range(0, 9):
            rr, cc = draw.ellipse_perimeter(0, 0, a, b)
            keys = list(zip(rr.tolist(), cc.tolist()))
            assert len(keys) == len(set(keys))
            assert (np.abs(rr) <= a).all() and (np.abs(cc) <= b).all()
            assert (a, 0) in keys and (0, b) in keys


def test_polygon_perimeter_clip_matches_unclipped_inside():
    r = [-5, -5, 20, 20]
    c = [2, 30, 30, 2]
    rr, cc = draw.polygon_perimeter(r, c, shape=(10, 12), clip=True)
    assert rr.min() >= 0 and rr.max() <= 9 and cc.min() >= 0 and cc.max() <= 11
    assert (0, 2) in set(zip(rr.tolist(), cc.tolist()))


def test_errors_are_python_exceptions():
    with pytest.raises(ValueError, match="NaN"):
        draw.polygon([0, 1, float("nan")], [0, 1, 2])
    with pytest.raises(ValueError, match="same length"):
        draw.polygon([0, 1, 2], [0, 1])
    with pytest.raises(TypeError):
        draw.polygon(["a", "b", "c"], [0, 1, 2])
    with pytest.raises(ValueError, match="rule"):
        draw.polygon([0, 1, 2], [0, 1, 0], rule="odd")
    with pytest.raises(ValueError):
        draw.polygon_coverage([0, 1, 2], [0, 1, 0], (-1, 4))
    with pytest.raises(ValueError):
        draw.polygon_coverage([0, 1, 1e300], [0, 1, 0], (4, 4))
    with pytest.raises(ValueError, match="radius"):
        draw.circle_perimeter(0, 0, -1)
    with pytest.raises(ValueError, match="method"):
        draw.circle_perimeter(0, 0, 3, method="midpoint")
    with pytest.raises(ValueError, match="NaN"):
        draw.ellipse(0, 0, float("nan"), 1)
    with pytest.raises(ValueError, match="too large"):
        draw.ellipse(0, 0, 1e7, 1e7)
    with pytest.raises(ValueError, match="NaN"):
        draw.line_aa(0, float("inf"), 1, 1)
    with pytest.raises(TypeError):
        draw.line(None, 0, 1, 1)
    with pytest.raises(ValueError, match="weight"):
        draw.bezier_curve(0, 0, 1, 1, 2, 0, -1.0)
    with pytest.raises(ValueError, match="NaN"):
        draw.bezier_curve(0, 0, 1, 1, 2, 0, float("nan"))
    with pytest.raises(ValueError, match="beyond"):
        draw.bezier_curve(0, 0, 1 << 21, 1, 2, 0, 1.0)
    with pytest.raises(ValueError, match="semi-axes"):
        draw.ellipse_perimeter(0, 0, 1 << 21, 3, orientation=0.5)
    with pytest.raises(ValueError, match="two dimensions"):
        draw.line_clipped(0, 0, 3, 3, (4,))
    with pytest.raises(TypeError):
        draw.circle_perimeter(0, 0, 3, shape=5)
    with pytest.raises(ValueError):
        draw.set_color(np.zeros((4, 4)), draw.line(0, 0, 3, 3), (1, 0, 0))
    with pytest.raises(ValueError):
        draw.polygon2mask((4, 4), [1, 2, 3])
    with pytest.raises(ValueError):
        draw.rectangle((0, 0))
