from . import draw as draw, explain as explain, svg as svg, trace as trace
from ._scanray import Canvas as Canvas

__all__ = ["Canvas", "draw", "explain", "svg", "trace"]
__version__: str
