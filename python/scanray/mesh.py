"""Ray queries against a triangle mesh on numpy arrays: :class:`Mesh`.

``Mesh(vertices, faces)`` or ``Mesh.load(path)`` builds scanray's BVH once; the queries
(:meth:`Mesh.intersect`, :meth:`Mesh.occluded`, :meth:`Mesh.intersect_all`,
:meth:`Mesh.count_hits`) read float32/float64 ``(N, 3)`` arrays in place and run with the
GIL released, on all cores unless ``threads`` says otherwise. Closest hits equal the
``scanray rays`` command's output bit for bit, for any thread count.
"""

from ._scanray import Mesh

__all__ = ["Mesh"]
