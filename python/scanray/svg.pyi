import os
from typing import List, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_Svg = Union[str, bytes, os.PathLike]

__all__: list[str]

def render(svg: _Svg, width: Optional[int] = None, *, aa: str = "exact") -> npt.NDArray[np.uint8]: ...
def render_with_warnings(svg: _Svg, width: Optional[int] = None, *, aa: str = "exact") -> Tuple[npt.NDArray[np.uint8], List[str]]: ...
