from os import PathLike
from typing import Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_Float = Union[npt.NDArray[np.float32], npt.NDArray[np.float64]]

class Mesh:
    """A triangle mesh with its BVH, for ray queries on numpy arrays."""

    def __init__(self, vertices: npt.ArrayLike, faces: npt.ArrayLike) -> None: ...
    @staticmethod
    def load(path: Union[str, PathLike[str]]) -> "Mesh": ...
    @property
    def vertices(self) -> npt.NDArray[np.float32]: ...
    @property
    def faces(self) -> npt.NDArray[np.int64]: ...
    @property
    def bounds(self) -> npt.NDArray[np.float32]: ...
    @property
    def warnings(self) -> list[str]: ...
    def __len__(self) -> int: ...
    def intersect(
        self,
        origins: _Float,
        directions: _Float,
        t_min: float = 0.0,
        t_max: float = ...,
        threads: Optional[int] = None,
    ) -> Tuple[
        npt.NDArray[np.float32],
        npt.NDArray[np.int64],
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
    ]: ...
    def occluded(
        self,
        origins: _Float,
        directions: _Float,
        t_min: float = 0.0,
        t_max: float = ...,
        threads: Optional[int] = None,
    ) -> npt.NDArray[np.bool_]: ...
    def intersect_all(
        self,
        origins: _Float,
        directions: _Float,
        t_min: float = 0.0,
        t_max: float = ...,
        max_hits: Optional[int] = None,
        threads: Optional[int] = None,
    ) -> Tuple[
        npt.NDArray[np.int64],
        npt.NDArray[np.int64],
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
        npt.NDArray[np.float32],
    ]: ...
    def count_hits(
        self,
        origins: _Float,
        directions: _Float,
        t_min: float = 0.0,
        t_max: float = ...,
        threads: Optional[int] = None,
    ) -> npt.NDArray[np.int64]: ...

__all__ = ["Mesh"]
