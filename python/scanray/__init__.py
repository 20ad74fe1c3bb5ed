"""scanray: exact, fast scan conversion and ray tracing.

Submodules and classes
----------------------
draw
    Drop-in replacement for :mod:`skimage.draw` (``from scanray import draw``), built on
    scanray's exact scan converters.
Canvas
    An RGBA8 premultiplied canvas: exact-area polygon fills, strokes, lines, circles,
    SVG, PNG output; its pixels are a zero-copy numpy view.
svg
    ``svg.render(svg, width=None)``: an SVG document to an (H, W, 4) uint8 array.
trace
    The ray tracer: ``trace.render(scene)`` to an (H, W, 3) float32 linear-light array.
explain
    The raster algorithms step by step (``scanray explain``): traces as dicts that show
    their replay page in a notebook.
"""

from . import draw, explain, svg, trace
from ._scanray import Canvas

__all__ = ["Canvas", "draw", "explain", "svg", "trace"]
__version__ = "0.1.0"

# Ray queries on numpy arrays (scanray.Mesh) and the trimesh drop-in (scanray.ray).
from . import ray  # noqa: E402
from .mesh import Mesh  # noqa: E402

__all__ += ["Mesh", "ray"]
