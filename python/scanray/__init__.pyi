from . import draw as draw, svg as svg, trace as trace
from ._scanray import Canvas as Canvas

__all__ = ["Canvas", "draw", "svg", "trace"]
__version__: str
