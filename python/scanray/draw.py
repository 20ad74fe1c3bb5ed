"""Drawing primitives with the conventions of :mod:`skimage.draw`.

Coordinates are (row, column); integer coordinates are pixel centres. Functions return
index arrays ``rr, cc`` of dtype ``intp`` (and ``val`` for antialiased ones), so that
``img[rr, cc] = 1`` draws. ``shape=`` clips to an image of that shape.
"""

import numpy as np

from . import _scanray


def _int(v, name):
    """A Python int from an integer-valued scalar (as skimage's Cython casts)."""
    try:
        return int(v)
    except (TypeError, ValueError, OverflowError) as e:
        raise TypeError(f"{name} must be an integer, got {v!r}") from e


def _shape2(shape):
    if shape is None:
        return None
    if len(shape) < 2:
        raise ValueError(f"shape {tuple(shape)} needs at least two dimensions")
    return (int(shape[0]), int(shape[1]))


def line(r0, c0, r1, c1, *, shape=None):
    """Generate line pixel coordinates.

    Parameters
    ----------
    r0, c0 : int
        Starting position (row, column).
    r1, c1 : int
        End position (row, column).
    shape : tuple, optional
        Image shape used to clip the output pixel coordinates (scanray extension; the
        clipping costs only the visible pixels).

    Returns
    -------
    rr, cc : (N,) ndarray of intp
        Indices of pixels that belong to the line, in order from the start to the end.
        May be used to directly index into an array, e.g.
        ``img[rr, cc] = 1``.

    Notes
    -----
    The midpoint line: one pixel per step of the major axis, at the nearest row (or
    column); where the ideal line passes exactly half-way between two pixels the smaller
    coordinate wins. Hence ``line(P, Q)`` and ``line(Q, P)`` draw the same pixel set,
    which :func:`skimage.draw.line` does not guarantee (it may differ on ties).

    Examples
    --------
    >>> import numpy as np
    >>> from scanray.draw import line
    >>> img = np.zeros((10, 10), dtype=np.uint8)
    >>> rr, cc = line(1, 1, 8, 8)
    >>> img[rr, cc] = 1
    >>> int(img.sum())
    8
    """
    return _scanray.line(
        _int(r0, "r0"), _int(c0, "c0"), _int(r1, "r1"), _int(c1, "c1"), _shape2(shape)
    )
