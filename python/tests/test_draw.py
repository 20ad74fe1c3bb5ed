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
