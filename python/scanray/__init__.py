"""scanray: exact, fast scan conversion and ray tracing.

Submodules
----------
draw
    Drop-in replacement for :mod:`skimage.draw` (``from scanray import draw``), built on
    scanray's exact scan converters.
"""

from . import draw

__all__ = ["draw"]
__version__ = "0.1.0"

# Ray queries on numpy arrays (scanray.Mesh) and the trimesh drop-in (scanray.ray).
from . import ray  # noqa: E402
from .mesh import Mesh  # noqa: E402

__all__ += ["Mesh", "ray"]
