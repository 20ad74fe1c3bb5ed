"""A drop-in for trimesh's ray intersectors, on scanray's BVH.

``mesh.ray = scanray.ray.RayMeshIntersector(mesh)`` replaces
``trimesh.ray.ray_pyembree.RayMeshIntersector`` or
``trimesh.ray.ray_triangle.RayMeshIntersector`` in existing trimesh code: the same methods,
arguments, return types, shapes and order.

What differs, on purpose:

* Multiple hits are exact. Every hit along a ray comes from one BVH traversal that
  collects every triangle the watertight test hits (:meth:`scanray.Mesh.intersect_all`),
  not from trimesh's offset-and-requery loop, so nothing is reported twice or skipped. A
  ray exactly through an edge or vertex counts as if moved by an infinitesimal amount: a
  crossing through an edge shared by two triangles hits exactly one of them, a crossing
  through a vertex exactly one triangle of its fan, a ray grazing a silhouette edge
  meets both triangles or neither.
* ``contains_points`` counts those crossings (parity), so on a watertight mesh it is exact
  for every point not on the surface; the two-direction check and the retry of trimesh's
  ``ray_util.contains_points`` are kept for meshes with holes, with a fixed retry direction
  (trimesh draws a random one), so results are reproducible.
* A hit at ``t = 0`` (a ray starting on the surface) counts, as in both trimesh engines.
* Zero-length or non-finite ray directions and non-finite origins raise ``ValueError``.

The mesh is translated so that its bounding-box centre is the origin before it is rounded
to float32 (the rays are translated alike, in float64), which keeps float32's resolution
relative to the mesh's size at any coordinates; ``scale_to_box`` is accepted for
compatibility and has no effect (a uniform scale changes nothing in float32 but the
exponent). The BVH is built on first use and rebuilt when the mesh's data changes (its
``__hash__`` changes, as trimesh's own intersectors check).
"""

from __future__ import annotations

import numpy as np

from ._scanray import Mesh

__all__ = ["RayMeshIntersector"]

# Hits at t >= 0 count (the largest float32 below 0 is the open bound), as in both trimesh
# engines (Embree's tnear = 0 is inclusive): a ray starting on the surface hits it.
_T_MIN = -1e-45

# trimesh's own first test direction (ray_util.contains_points), then a fixed second one
# for the points whose two directions disagree.
_CONTAINS_DIRECTION = np.array([0.4395064455, 0.617598629942, 0.652231566745])
_RETRY_DIRECTION = np.array([-0.5741969394, 0.3267133412, 0.7507049165])


class RayMeshIntersector:
    """Ray queries on a trimesh mesh (or any object with ``vertices`` and ``faces``).

    Parameters
    ----------
    geometry : trimesh.Trimesh
        The mesh. Only ``vertices``, ``faces``, ``bounds`` (for ``contains_points``) and
        ``__hash__`` are used.
    scale_to_box : bool, optional
        Accepted for compatibility with ``ray_pyembree.RayMeshIntersector``; no effect.
    threads : int, optional
        Threads for the queries; ``None`` (the default) uses all cores.

    Examples
    --------
    >>> import trimesh, scanray.ray
    >>> mesh = trimesh.creation.box()
    >>> mesh.ray = scanray.ray.RayMeshIntersector(mesh)
    >>> tri, ray = mesh.ray.intersects_id([[0.1, 0.2, -5]], [[0, 0, 1]])
    >>> len(tri)
    2
    """

    def __init__(self, geometry, scale_to_box: bool = True, threads: int | None = None):
        self.mesh = geometry
        self._scale_to_box = scale_to_box
        self.threads = threads
        self._key = None
        self._built = None

    # -- the engine ---------------------------------------------------------------------

    def _engine(self):
        """``(scanray.Mesh or None for no triangles, centre, vertices, faces)``."""
        key = self.mesh.__hash__()
        if self._built is None or key != self._key:
            vertices = np.asarray(self.mesh.vertices, dtype=np.float64).reshape((-1, 3))
            faces = np.asarray(self.mesh.faces, dtype=np.int64).reshape((-1, 3))
            if len(vertices):
                centre = (vertices.min(axis=0) + vertices.max(axis=0)) / 2.0
            else:
                centre = np.zeros(3)
            engine = Mesh(vertices - centre, faces) if len(faces) else None
            self._built = (engine, centre, vertices, faces)
            self._key = key
        return self._built

    def _rays(self, ray_origins, ray_directions):
        """float64 origins and directions, shapes checked (values are checked by the
        engine: finite, non-zero directions). Directions are not normalized: no result
        depends on their length."""
        o = np.asarray(ray_origins, dtype=np.float64)
        d = np.asarray(ray_directions, dtype=np.float64)
        if o.shape != d.shape:
            raise ValueError(
                f"ray_origins and ray_directions differ in shape: {o.shape} and {d.shape}"
            )
        if o.ndim == 1 and o.shape == (3,):
            o, d = o.reshape((1, 3)), d.reshape((1, 3))
        if o.ndim != 2 or o.shape[1] != 3:
            raise ValueError(f"ray_origins: expected an N×3 array, found shape {o.shape}")
        return o, d

    def _locations(self, o, d, index_ray, index_tri, t):
        """Hit points in float64: the ray meets the hit triangle's plane (as trimesh computes
        its locations), or ``o + t·d`` with the engine's float32 ``t`` where the plane is
        nearly parallel to the ray."""
        _, centre, vertices, faces = self._engine()
        if len(index_ray) == 0:
            return np.zeros((0, 3), dtype=np.float64)
        tri = vertices[faces[index_tri]]
        a = tri[:, 0]
        n = np.cross(tri[:, 1] - a, tri[:, 2] - a)
        oo, dd = o[index_ray], d[index_ray]
        t = t.astype(np.float64)
        with np.errstate(divide="ignore", invalid="ignore"):
            tp = np.einsum("ij,ij->i", a - oo, n) / np.einsum("ij,ij->i", dd, n)
        extent = float(np.abs(vertices - centre).max()) if len(vertices) else 1.0
        near = np.isfinite(tp) & (np.abs(tp - t) <= 1e-5 * (np.abs(t) + extent))
        return oo + dd * np.where(near, tp, t)[:, None]

    # -- trimesh's API ------------------------------------------------------------------

    def intersects_id(
        self,
        ray_origins,
        ray_directions,
        multiple_hits: bool = True,
        max_hits: int | None = 20,
        return_locations: bool = False,
    ):
        """Triangles hit by each ray, optionally every hit along it.

        Parameters
        ----------
        ray_origins, ray_directions : (n, 3) array_like of float
            Rays (directions need not be unit length, but not zero).
        multiple_hits : bool, optional
            Every hit of each ray (``True``, the default) or only the first.
        max_hits : int, optional
            At most this many hits per ray, the nearest (``None``: all).
        return_locations : bool, optional
            Also return the hit points.

        Returns
        -------
        index_tri : (m,) ndarray of int64
            Index into ``mesh.faces`` of each hit.
        index_ray : (m,) ndarray of int64
            The ray of each hit. Order as ``ray_pyembree``'s: all first hits in ray order,
            then all second hits, and so on; so each ray's hits are in increasing distance.
        locations : (m, 3) ndarray of float64
            Hit points, when ``return_locations``.
        """
        o, d = self._rays(ray_origins, ray_directions)
        engine, centre, _, _ = self._engine()
        if engine is None or len(o) == 0:
            index_tri = np.zeros(0, dtype=np.int64)
            index_ray = np.zeros(0, dtype=np.int64)
            t = np.zeros(0, dtype=np.float32)
        elif multiple_hits:
            index_ray, index_tri, t, _, _ = _renamed(
                engine.intersect_all,
                o - centre,
                d,
                t_min=_T_MIN,
                max_hits=max_hits,
                threads=self.threads,
            )
            if len(index_ray):
                # Depth-major order: rank of each hit within its ray, stable sort by rank.
                starts = np.flatnonzero(np.r_[True, index_ray[1:] != index_ray[:-1]])
                counts = np.diff(np.r_[starts, len(index_ray)])
                depth = np.arange(len(index_ray)) - np.repeat(starts, counts)
                order = np.argsort(depth, kind="stable")
                index_ray, index_tri, t = index_ray[order], index_tri[order], t[order]
        else:
            t_all, prim, _, _ = _renamed(
                engine.intersect, o - centre, d, t_min=_T_MIN, threads=self.threads
            )
            index_ray = np.flatnonzero(prim >= 0).astype(np.int64)
            index_tri = prim[index_ray]
            t = t_all[index_ray]
        if return_locations:
            return index_tri, index_ray, self._locations(o, d, index_ray, index_tri, t)
        return index_tri, index_ray

    def intersects_location(self, ray_origins, ray_directions, multiple_hits: bool = True, **kwargs):
        """Hit points of each ray.

        Parameters
        ----------
        ray_origins, ray_directions : (n, 3) array_like of float
            Rays.
        multiple_hits : bool, optional
            Every hit (the default) or only the first of each ray.
        **kwargs
            ``max_hits``, as :meth:`intersects_id`.

        Returns
        -------
        locations : (m, 3) ndarray of float64
            Hit points.
        index_ray : (m,) ndarray of int64
            The ray of each hit.
        index_tri : (m,) ndarray of int64
            The triangle of each hit.
        """
        index_tri, index_ray, locations = self.intersects_id(
            ray_origins,
            ray_directions,
            multiple_hits=multiple_hits,
            return_locations=True,
            max_hits=kwargs.get("max_hits", 20),
        )
        return locations, index_ray, index_tri

    def intersects_first(self, ray_origins, ray_directions, **kwargs):
        """The first triangle each ray hits.

        Parameters
        ----------
        ray_origins, ray_directions : (n, 3) array_like of float
            Rays.

        Returns
        -------
        triangle_index : (n,) ndarray of int64
            Index into ``mesh.faces``, ``-1`` on a miss.
        """
        o, d = self._rays(ray_origins, ray_directions)
        engine, centre, _, _ = self._engine()
        if engine is None or len(o) == 0:
            return np.full(len(o), -1, dtype=np.int64)
        return _renamed(engine.intersect, o - centre, d, t_min=_T_MIN, threads=self.threads)[1]

    def intersects_any(self, ray_origins, ray_directions, **kwargs):
        """Whether each ray hits the mesh.

        Parameters
        ----------
        ray_origins, ray_directions : (n, 3) array_like of float
            Rays.

        Returns
        -------
        hit : (n,) ndarray of bool
        """
        o, d = self._rays(ray_origins, ray_directions)
        engine, centre, _, _ = self._engine()
        if engine is None or len(o) == 0:
            return np.zeros(len(o), dtype=bool)
        return _renamed(engine.occluded, o - centre, d, t_min=_T_MIN, threads=self.threads)

    def contains_points(self, points):
        """Whether each point is inside the mesh (crossing parity).

        Exact on a watertight mesh for every point not on its surface (points on the
        surface are undefined, as in trimesh). For meshes with holes, trimesh's recipe:
        cast one ray forward and one backward, trust them when their parities agree or
        one of them hits nothing, otherwise try once more in a second direction.

        Parameters
        ----------
        points : (n, 3) array_like of float
            Points in space.

        Returns
        -------
        contains : (n,) ndarray of bool
        """
        points = np.asarray(points, dtype=np.float64)
        if points.ndim != 2 or points.shape[1] != 3:
            raise ValueError(f"points: expected an N×3 array, found shape {points.shape}")
        _check_finite(points, "points")
        contains = np.zeros(len(points), dtype=bool)
        engine, centre, vertices, _ = self._engine()
        if engine is None or len(points) == 0:
            return contains
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        inside = np.flatnonzero(((points > lo) & (points < hi)).all(axis=1))
        if len(inside) == 0:
            return contains
        result, broken = self._parity(engine, points[inside] - centre, _CONTAINS_DIRECTION)
        contains[inside] = result
        if broken.any():
            again, _ = self._parity(engine, points[inside[broken]] - centre, _RETRY_DIRECTION)
            contains[inside[broken]] = again
        return contains

    def _parity(self, engine, p, direction):
        """Inside by crossing parity along ``±direction``; also which points are unsure."""
        d = np.broadcast_to(direction, p.shape)
        fwd = engine.count_hits(p, d, t_min=_T_MIN, threads=self.threads)
        back = engine.count_hits(p, -d, t_min=_T_MIN, threads=self.threads)
        odd_f, odd_b = fwd % 2 == 1, back % 2 == 1
        agree = odd_f == odd_b
        free = (fwd == 0) | (back == 0)
        # Agreeing parities are trusted; so is a ray that hits nothing (holes add hits,
        # they do not hide them); the rest is unsure (False unless a retry settles it).
        result = np.where(agree, odd_f, False)
        return result, ~agree & ~free

    # -- copying and pickling, as trimesh's intersectors ---------------------------------

    def __getstate__(self):
        state = self.__dict__.copy()
        state["_built"] = None
        state["_key"] = None
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)

    def __copy__(self, *args):
        return RayMeshIntersector(self.mesh, scale_to_box=self._scale_to_box, threads=self.threads)

    def __deepcopy__(self, *args):
        return self.__copy__()


def _renamed(call, *args, **kwargs):
    """``call(*args, **kwargs)``, with the engine's argument names in error messages
    changed to trimesh's (``origins[3]`` -> ``ray_origins[3]``)."""
    try:
        return call(*args, **kwargs)
    except ValueError as e:
        msg = str(e)
        for ours, theirs in (("origins", "ray_origins"), ("directions", "ray_directions")):
            if msg.startswith(ours):
                raise ValueError(theirs + msg[len(ours) :]) from None
        raise


def _check_finite(a, name):
    bad = np.flatnonzero(~np.isfinite(a).all(axis=1))
    if len(bad):
        raise ValueError(f"{name}[{bad[0]}]: not finite: {a[bad[0]].tolist()}")
