from typing import Any, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

_I64 = npt.NDArray[np.int64]

class RayMeshIntersector:
    """Drop-in for trimesh's RayMeshIntersector (ray_pyembree / ray_triangle)."""

    mesh: Any
    threads: Optional[int]
    def __init__(
        self, geometry: Any, scale_to_box: bool = True, threads: Optional[int] = None
    ) -> None: ...
    def intersects_id(
        self,
        ray_origins: npt.ArrayLike,
        ray_directions: npt.ArrayLike,
        multiple_hits: bool = True,
        max_hits: Optional[int] = 20,
        return_locations: bool = False,
    ) -> Union[Tuple[_I64, _I64], Tuple[_I64, _I64, npt.NDArray[np.float64]]]: ...
    def intersects_location(
        self,
        ray_origins: npt.ArrayLike,
        ray_directions: npt.ArrayLike,
        multiple_hits: bool = True,
        **kwargs: Any,
    ) -> Tuple[npt.NDArray[np.float64], _I64, _I64]: ...
    def intersects_first(
        self, ray_origins: npt.ArrayLike, ray_directions: npt.ArrayLike, **kwargs: Any
    ) -> _I64: ...
    def intersects_any(
        self, ray_origins: npt.ArrayLike, ray_directions: npt.ArrayLike, **kwargs: Any
    ) -> npt.NDArray[np.bool_]: ...
    def contains_points(self, points: npt.ArrayLike) -> npt.NDArray[np.bool_]: ...

__all__ = ["RayMeshIntersector"]
