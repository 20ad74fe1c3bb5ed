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
