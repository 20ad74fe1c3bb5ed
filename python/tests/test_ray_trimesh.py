"""scanray.ray.RayMeshIntersector against trimesh's own intersectors.

* ``trimesh.ray.ray_triangle`` (float64, edges inclusive) on the bunny and random rays:
  first hit, any hit, every hit, locations, return types and shapes; rays within 1e-6
  (barycentric) of an edge are left out, where float32 and float64 may rightly differ
  (and where ray_triangle reports an edge hit twice);
* ``trimesh.ray.ray_pyembree`` (Embree through embreex) when embreex imports: first and any
  hit, and every ray whose multi-hit count differs from Embree's offset-and-requery loop is
  checked against the f64 brute force (scanray must be the one that is right);
* ``contains_points`` on watertight meshes against the generalized winding number (an
  f64 oracle independent of any ray), and against trimesh's own ``contains``.
"""

from pathlib import Path

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

import scanray  # noqa: E402
from scanray.ray import RayMeshIntersector  # noqa: E402
from test_mesh import brute_force, random_rays, voxel_mesh  # noqa: E402

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[1]
BUNNY = ROOT / "crates" / "mesh" / "tests" / "data" / "bun_zipper_res4.ply"
SPOT = HERE / "data" / "spot_triangulated.obj"


def bunny():
    m = scanray.Mesh.load(BUNNY)
    return trimesh.Trimesh(m.vertices.astype(np.float64), m.faces, process=False)


def bunny_rays(mesh, n, seed):
    rng = np.random.default_rng(seed)
    o, d = random_rays(rng, n, *mesh.bounds)
    return o.astype(np.float64), d.astype(np.float64)


def unsure_rays(mesh, o, d):
    """Rays with a hit too close to an edge (or a repeated triangle) to compare engines."""
    truth = brute_force(mesh.vertices, mesh.faces, o, d)
    return truth, np.array([bool(u) for _, u in truth])


def per_ray(index_ray, values, n):
    out = [[] for _ in range(n)]
    for r, v in zip(index_ray.tolist(), values.tolist()):
        out[r].append(v)
    return out


def test_first_any_every_hit_match_ray_triangle():
    mesh = bunny()
    o, d = bunny_rays(mesh, 2000, 1)
    ours = RayMeshIntersector(mesh)
    ref = trimesh.ray.ray_triangle.RayMeshIntersector(mesh)
    truth, unsure = unsure_rays(mesh, o, d)
    sure = ~unsure
    assert sure.sum() > 0.95 * len(o)

    any_ours, any_ref = ours.intersects_any(o, d), ref.intersects_any(o, d)
    assert any_ours.dtype == bool and any_ours.shape == (len(o),)
    np.testing.assert_array_equal(any_ours[sure], any_ref[sure])
    assert any_ours.sum() > 500

    first_ours, first_ref = ours.intersects_first(o, d), ref.intersects_first(o, d)
    assert first_ours.dtype == np.int64 and first_ours.shape == (len(o),)
    same = first_ours == first_ref
    # Ties: a repeated triangle (the decimated bunny has some) at the same distance.
    for i in np.flatnonzero(sure & ~same):
        s = truth[i][0]
        assert abs(s[first_ours[i]] - s[first_ref[i]]) <= 1e-9 * max(1.0, s[first_ref[i]])

    tri, ray = ours.intersects_id(o, d)
    tri_r, ray_r = ref.intersects_id(o, d)
    assert tri.dtype == np.int64 and ray.dtype == np.int64 and tri.shape == ray.shape
    ours_sets = per_ray(ray, tri, len(o))
    ref_sets = per_ray(ray_r, tri_r, len(o))
    for i in np.flatnonzero(sure):
        assert sorted(ours_sets[i]) == sorted(ref_sets[i]), i
        assert len(ours_sets[i]) == len(set(ours_sets[i]))

    # Locations: the same points as trimesh's, for the same (ray, triangle) hits.
    loc, ray_l, tri_l = ours.intersects_location(o, d)
    loc_r, ray_lr, tri_lr = ref.intersects_location(o, d)
    assert loc.shape == (len(ray_l), 3) and loc.dtype == np.float64
    # (ray_triangle keeps one of several hits at the same point: repeated triangles.)
    compared = 0
    for r, p in zip(ray_l.tolist(), loc):
        if sure[r]:
            assert np.abs(loc_r[ray_lr == r] - p).max(axis=1).min() <= 1e-9
            compared += 1
    assert compared > 500
    # Each ray's hits come in increasing distance (depth-major order, as ray_pyembree's).
    dist = np.einsum("ij,ij->i", loc - o[ray_l], d[ray_l] / np.linalg.norm(d[ray_l], axis=1)[:, None])
    for r in range(len(o)):
        assert np.all(np.diff(dist[ray_l == r]) >= -1e-12)


def test_multiple_hits_false_and_max_hits():
    mesh = bunny()
    o, d = bunny_rays(mesh, 1000, 2)
    ours = RayMeshIntersector(mesh)
    tri, ray = ours.intersects_id(o, d, multiple_hits=False)
    first = ours.intersects_first(o, d)
    np.testing.assert_array_equal(ray, np.flatnonzero(first >= 0))
    np.testing.assert_array_equal(tri, first[ray])
    tri2, ray2, loc2 = ours.intersects_id(o, d, multiple_hits=False, return_locations=True)
    np.testing.assert_array_equal(tri2, tri)
    assert loc2.shape == (len(tri), 3)
    all_tri, all_ray = ours.intersects_id(o, d, max_hits=None)
    one_tri, one_ray = ours.intersects_id(o, d, max_hits=1)
    np.testing.assert_array_equal(np.bincount(one_ray, minlength=len(o)), np.minimum(np.bincount(all_ray, minlength=len(o)), 1))
    # Depth-major order: the first hits of every ray come first, in ray order.
    k = len(one_ray)
    np.testing.assert_array_equal(all_ray[:k], one_ray)
    np.testing.assert_array_equal(all_tri[:k], one_tri)
    two_tri, two_ray = ours.intersects_id(o, d, max_hits=2)
    assert np.bincount(two_ray, minlength=len(o)).max() <= 2


def test_empty_results_have_trimesh_shapes():
    mesh = trimesh.creation.icosphere()
    ours = RayMeshIntersector(mesh)
    o = np.tile([0.0, 0.0, -5.0], (10, 1))
    d = np.tile([0.0, 1.0, 0.0], (10, 1))
    tri, ray, loc = ours.intersects_id(o, d, return_locations=True)
    assert tri.shape == (0,) and ray.shape == (0,) and loc.shape == (0, 3)
    assert tri.dtype == np.int64 and loc.dtype == np.float64
    loc, ray, tri = ours.intersects_location(o, d)
    assert loc.shape == (0, 3) and ray.shape == (0,) and tri.shape == (0,)
    np.testing.assert_array_equal(ours.intersects_first(o, d), -1)
    assert not ours.intersects_any(o, d).any()
    # Lists and a single ray work as in trimesh.
    assert ours.intersects_any([[0, 0, -5]], [[0, 0, 1]]).tolist() == [True]
    assert ours.intersects_first([0, 0, -5], [0, 0, 1]).shape == (1,)


def test_mesh_changes_rebuild_the_bvh():
    mesh = trimesh.creation.box()
    mesh.ray = RayMeshIntersector(mesh)
    o, d = [[0.0, 0.0, -5.0]], [[0.0, 0.0, 1.0]]
    loc, _, _ = mesh.ray.intersects_location(o, d, multiple_hits=False)
    np.testing.assert_allclose(loc, [[0, 0, -0.5]])
    mesh.apply_translation([0, 0, 1])
    loc, _, _ = mesh.ray.intersects_location(o, d, multiple_hits=False)
    np.testing.assert_allclose(loc, [[0, 0, 0.5]])
    import copy
    import pickle

    for other in (copy.copy(mesh.ray), copy.deepcopy(mesh.ray), pickle.loads(pickle.dumps(mesh.ray))):
        np.testing.assert_array_equal(other.intersects_first(o, d), mesh.ray.intersects_first(o, d))


def test_errors():
    ours = RayMeshIntersector(trimesh.creation.box())
    with pytest.raises(ValueError) as e:
        ours.intersects_id([[0, 0, 0]], [[0, 0, 1], [0, 1, 0]])
    assert "differ in shape" in str(e.value)
    with pytest.raises(ValueError) as e:
        ours.intersects_any([[0, 0, np.nan]], [[0, 0, 1]])
    assert "ray_origins[0]" in str(e.value)
    with pytest.raises(ValueError) as e:
        ours.intersects_first([[0, 0, 0]], [[0, 0, 0]])
    assert "zero-length" in str(e.value)
    with pytest.raises(ValueError) as e:
        ours.intersects_location([[0, 0]], [[0, 1]])
    assert "N×3" in str(e.value)
    with pytest.raises(ValueError) as e:
        ours.contains_points([[0, 0]])
    assert "points" in str(e.value)
    with pytest.raises(ValueError) as e:
        ours.contains_points([[0, 0, np.inf]])
    assert "points[0]" in str(e.value)


def test_empty_mesh_has_no_hits():
    ours = RayMeshIntersector(trimesh.Trimesh())
    assert ours.intersects_first([[0, 0, 0]], [[0, 0, 1]]).tolist() == [-1]
    assert ours.intersects_id([[0, 0, 0]], [[0, 0, 1]])[0].shape == (0,)
    assert not ours.contains_points([[0, 0, 0]]).any()


# ---------------------------------------------------------------------------------------
# Embree (embreex)
# ---------------------------------------------------------------------------------------


def embree_intersector(mesh):
    try:
        from trimesh.ray import ray_pyembree
    except Exception as e:  # embreex missing or not loadable on this platform
        pytest.skip(f"embreex not available ({e.__class__.__name__}: {e}); Embree comparisons skipped")
    return ray_pyembree.RayMeshIntersector(mesh)


def test_matches_embree_and_is_right_where_multi_hit_differs():
    mesh = bunny()
    emb = embree_intersector(mesh)
    ours = RayMeshIntersector(mesh)
    o, d = bunny_rays(mesh, 3000, 3)
    truth, unsure = unsure_rays(mesh, o, d)
    sure = ~unsure
    np.testing.assert_array_equal(ours.intersects_any(o, d)[sure], emb.intersects_any(o, d)[sure])
    f_ours, f_emb = ours.intersects_first(o, d), emb.intersects_first(o, d)
    for i in np.flatnonzero(sure & (f_ours != f_emb)):
        s = truth[i][0]
        assert abs(s[int(f_ours[i])] - s[int(f_emb[i])]) <= 1e-6 * max(1.0, s[int(f_emb[i])])
    _, ray = ours.intersects_id(o, d, max_hits=None)
    _, ray_e = emb.intersects_id(o, d)
    n_ours = np.bincount(ray, minlength=len(o))
    n_emb = np.bincount(ray_e, minlength=len(o))
    differ = np.flatnonzero(sure & (n_ours != n_emb))
    for i in differ:
        assert n_ours[i] == len(truth[i][0]), (i, n_ours[i], n_emb[i], len(truth[i][0]))
    np.testing.assert_array_equal(n_ours[sure], [len(truth[i][0]) for i in np.flatnonzero(sure)])


# ---------------------------------------------------------------------------------------
# contains_points
# ---------------------------------------------------------------------------------------


def winding_number(vertices, faces, points):
    """Generalized winding number (van Oosterom-Strackee solid angles), float64."""
    tri = vertices[faces]
    out = np.empty(len(points))
    for k in range(0, len(points), 64):
        p = points[k : k + 64, None, None, :]
        a, b, c = (tri[None, :, i, :] - p[:, :, 0, :] for i in range(3))
        la, lb, lc = (np.linalg.norm(x, axis=2) for x in (a, b, c))
        num = np.einsum("pti,pti->pt", a, np.cross(b, c))
        den = (
            la * lb * lc
            + np.einsum("pti,pti->pt", a, b) * lc
            + np.einsum("pti,pti->pt", b, c) * la
            + np.einsum("pti,pti->pt", c, a) * lb
        )
        out[k : k + 64] = 2 * np.arctan2(num, den).sum(axis=1) / (4 * np.pi)
    return out


def watertight_meshes():
    spot = trimesh.load(SPOT, process=False, force="mesh")
    # A manifold staircase of unit cubes (no edge shared by two diagonal cubes only).
    v, f, _ = voxel_mesh([(0, 0, 0), (1, 0, 0), (2, 0, 0), (2, 1, 0), (2, 2, 0), (0, 0, 1), (0, 0, 2)])
    meshes = {
        "icosphere": trimesh.creation.icosphere(subdivisions=3),
        "box": trimesh.creation.box(extents=[1, 2, 3]).subdivide(),
        "torus": trimesh.creation.torus(major_radius=1.0, minor_radius=0.3),
        "capsule": trimesh.creation.capsule(height=1.0, radius=0.4),
        "spot": trimesh.Trimesh(spot.vertices, spot.faces, process=True),
        "voxels": trimesh.Trimesh(v, f, process=False),
    }
    return meshes


@pytest.mark.parametrize("name", list(watertight_meshes()))
def test_contains_points_matches_the_winding_number_and_trimesh(name):
    mesh = watertight_meshes()[name]
    assert mesh.is_watertight
    rng = np.random.default_rng(7)
    lo, hi = mesh.bounds
    pad = 0.1 * (hi - lo)
    points = lo - pad + (hi - lo + 2 * pad) * rng.random((1500, 3))
    if name == "voxels":
        # Points in the planes of the faces and edges (but off the surface), half-integers.
        grid = rng.integers(-1, 7, (500, 3)) / 2.0
        points = np.vstack([points, grid[~np.any(grid == np.round(grid), axis=1)]])
    w = winding_number(mesh.vertices, mesh.faces, points)
    clear = np.abs(w - np.round(w)) < 0.01
    assert clear.mean() > 0.95
    ours = RayMeshIntersector(mesh).contains_points(points)
    np.testing.assert_array_equal(ours[clear], np.round(w[clear]) % 2 == 1)
    assert ours.any() and not ours.all()
    ref = trimesh.ray.ray_triangle.RayMeshIntersector(mesh).contains_points(points)
    agree = (ref == ours)[clear].mean()
    assert agree > 0.999, agree
    # Through mesh.contains, with the intersector plugged in.
    mesh.ray = RayMeshIntersector(mesh)
    np.testing.assert_array_equal(mesh.contains(points), ours)
