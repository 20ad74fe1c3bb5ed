"""trimesh's own ray tests, run with scanray's intersector plugged in.

Ported from trimesh 5.2.5's ``tests/test_ray.py`` and ``tests/test_ray_upstream.py``
(MIT licence, Copyright (c) 2023 Michael Dawson-Haggerty). trimesh's wheel ships no tests
and its sdist ships the tests but not the model files they load (``models/``), and nothing
may be fetched at test time; so each test is kept as trimesh wrote it, with
``mesh.ray = RayMeshIntersector(mesh)`` in place of its engine choice and the model files
replaced by meshes built with ``trimesh.creation`` (noted at each test):

* ``unit_cube.STL`` -> ``creation.box()``; ``unit_sphere.STL`` -> ``creation.icosphere()``;
* ``7_8ths_cube.stl`` -> the cube [-5, 5]³ less the octant [0, 5]³, built from unit
  cubes;
* ``teapot.stl`` (not watertight) -> a subdivided box with two faces removed;
* ``featuretype.STL`` -> a capsule;
* ``test_rays`` (which needs ``ray_data`` from trimesh's test data) is replaced by the same
  cross-method consistency check on built meshes.

Where trimesh's upstream tests only *log* a known Embree limitation (issues 48 and 331),
the port asserts the correct answer, which scanray gives.
"""

import numpy as np
import pytest

trimesh = pytest.importorskip("trimesh")

from scanray.ray import RayMeshIntersector  # noqa: E402
from test_mesh import voxel_mesh  # noqa: E402


def plug(mesh, **kwargs):
    mesh.ray = RayMeshIntersector(mesh, **kwargs)
    return mesh


def random(shape):
    return np.random.default_rng(0).random(shape)


def seven_eighths_cube():
    cells = [(x, y, z) for x in (-1, 0) for y in (-1, 0) for z in (-1, 0)]
    cells.remove((0, 0, 0))
    v, f, _ = voxel_mesh(cells)
    return trimesh.Trimesh(v * 5.0, f, process=False)


# ---------------------------------------------------------------------------------------
# tests/test_ray.py
# ---------------------------------------------------------------------------------------


def test_rays():
    # Replaces trimesh's ray_data comparison: the three queries agree on every mesh.
    for mesh in (trimesh.creation.icosphere(), trimesh.creation.box(), trimesh.creation.capsule()):
        plug(mesh)
        o = random((500, 3)) * 4 - 2
        d = random((500, 3))[::-1] - 0.5
        hit_any = mesh.ray.intersects_any(o, d)
        _, index_ray, _ = mesh.ray.intersects_location(o, d)
        _, index_ray_id = mesh.ray.intersects_id(o, d)
        np.testing.assert_array_equal(hit_any, np.bincount(index_ray, minlength=len(o)) > 0)
        np.testing.assert_array_equal(hit_any, np.bincount(index_ray_id, minlength=len(o)) > 0)


def test_rps():
    dimension = (10000, 3)
    sphere = trimesh.creation.icosphere()  # unit_sphere.STL
    sphere = sphere.subdivide().subdivide().subdivide()
    plug(sphere)
    ray_origins = random(dimension)
    ray_directions = np.tile([0, 0, 1], (dimension[0], 1))
    ray_origins[:, 2] = -5
    a = sphere.ray.intersects_id(ray_origins, ray_directions)
    b = sphere.ray.intersects_location(ray_origins, ray_directions)
    assert all(len(i.shape) >= 0 for i in a)
    assert all(len(i.shape) >= 0 for i in b)


def test_empty():
    dimension = (100, 3)
    sphere = plug(trimesh.creation.icosphere())  # unit_sphere.STL
    ray_origins = random(dimension)
    ray_directions = np.tile([0, 1, 0], (dimension[0], 1))
    ray_origins[:, 2] = -5
    assert all(len(i.shape) >= 0 for i in sphere.ray.intersects_id(ray_origins, ray_directions))
    assert all(len(i.shape) >= 0 for i in sphere.ray.intersects_location(ray_origins, ray_directions))


def test_contains():
    scale = 1.5
    mesh = plug(trimesh.creation.box())  # unit_cube.STL
    test_on = mesh.ray.contains_points(mesh.vertices)  # NOQA
    test_in = mesh.ray.contains_points(mesh.vertices * (1.0 / scale))
    assert test_in.all()
    test_out = mesh.ray.contains_points(mesh.vertices * scale)
    assert not test_out.any()
    points_way_out = (random((30, 3)) * 100) + 1.0 + mesh.bounds[1]
    test_way_out = mesh.ray.contains_points(points_way_out)
    assert not test_way_out.any()
    test_centroid = mesh.ray.contains_points([mesh.center_mass])
    assert test_centroid.all()


def test_contains_cavity():
    # trimesh builds this with boolean.difference (needs the manifold3d engine): the same
    # solid is the outer box plus the inner box turned inside out.
    outer = trimesh.creation.box(extents=[1, 1, 1])
    inner = trimesh.creation.box(extents=[0.1, 0.1, 0.1])
    inner.invert()
    mesh = plug(trimesh.util.concatenate([outer, inner]))
    assert not mesh.contains([[0, 0, 0]])[0]
    assert mesh.contains([[0.3, 0.3, 0.3]])[0]


def test_on_vertex():
    m = plug(trimesh.creation.box())
    origins = np.zeros_like(m.vertices)
    vectors = m.vertices.copy()
    assert m.ray.intersects_any(ray_origins=origins, ray_directions=vectors).all()
    (_locations, index_ray, _index_tri) = m.ray.intersects_location(ray_origins=origins, ray_directions=vectors)
    hit_count = np.bincount(index_ray, minlength=len(origins))
    assert (hit_count == 1).all()


def test_on_edge():
    m = plug(seven_eighths_cube())  # 7_8ths_cube.stl
    points = [[4.5, 0, -23], [4.5, 0, -2], [0, -1e-4, 0.0], [0, 0, -1]]
    truth = [False, True, True, True]
    result = trimesh.ray.ray_util.contains_points(m.ray, points)
    assert (result == truth).all()
    assert (m.ray.contains_points(points) == truth).all()


def test_multiple_hits():
    f = np.array([1000.0, 1000.0])
    h, w = 256, 256
    ray_directions = trimesh.util.grid_arange([[-h / 2, -w / 2], [h / 2, w / 2]], step=2.0)
    ray_directions = np.column_stack((ray_directions, np.ones(len(ray_directions)) * f[0]))
    cam_t = np.array([0, 0, -15.0])
    ray_origins = np.tile(cam_t, (ray_directions.shape[0], 1))
    cube_mesh = plug(trimesh.creation.box(extents=[2, 2, 2]))
    index_triangles, _index_ray = cube_mesh.ray.intersects_id(
        ray_origins=ray_origins, ray_directions=ray_directions, multiple_hits=False
    )
    assert len(np.unique(index_triangles)) == 2
    index_triangles, _index_ray = cube_mesh.ray.intersects_id(
        ray_origins=ray_origins, ray_directions=ray_directions, multiple_hits=True
    )
    assert len(np.unique(index_triangles)) > 2


def test_contain_single():
    # teapot.stl (not watertight) -> an open box.
    mesh = trimesh.creation.box().subdivide()
    keep = np.abs(mesh.face_normals[:, 2]) < 0.5
    mesh = plug(trimesh.Trimesh(mesh.vertices, mesh.faces[keep]))
    assert not mesh.is_watertight
    points = mesh.bounding_box.sample_grid(step=0.2)
    contained = mesh.ray.contains_points(points)
    assert len(points) == len(contained)
    for point in mesh.bounding_box.vertices:
        mesh.ray.contains_points([point])


def test_box():
    mesh = plug(trimesh.creation.box())  # unit_cube.STL
    origins = trimesh.util.grid_linspace(mesh.bounds[:, :2] + np.reshape([-0.02, 0.02], (-1, 1)), 100)
    origins = np.column_stack((origins, np.ones(len(origins)) * -100))
    vectors = np.ones((len(origins), 3)) * [0, 0, 1.0]
    pos, ray, _tri = mesh.ray.intersects_location(ray_origins=origins, ray_directions=vectors)
    assert len(pos) > 0
    for p, r in zip(pos, ray):
        assert np.allclose(p[:2], origins[r][:2])
        assert np.isclose(p[2], mesh.bounds[:, 2]).any()
    # Rays inside the box's XY square (edges included) hit exactly twice (trimesh's test
    # stops short of this).
    inside = np.all(np.abs(origins[:, :2]) <= 0.5, axis=1)
    np.testing.assert_array_equal(np.bincount(ray, minlength=len(origins)), np.where(inside, 2, 0))


def test_embree_duplicate_hits():
    for scale in [1e-4, 0.1, 1.0, 10, 1e4, 1e8]:
        mesh = trimesh.creation.box().subdivide().subdivide()
        mesh.apply_scale(scale)
        plug(mesh, scale_to_box=False)
        ray_origins = np.array([[0.0, 0.0, scale / 2.0]])
        ray_directions = np.array([[0.0, 0.0, -1.0]])
        index_tri, _ = mesh.ray.intersects_id(ray_origins, ray_directions, multiple_hits=True)
        assert len(index_tri) == 2, (scale, index_tri)


# ---------------------------------------------------------------------------------------
# tests/test_ray_upstream.py (regressions of reported Embree bugs)
# ---------------------------------------------------------------------------------------


def test_issue_2504_duplicate_hits_small_scale():
    mesh = plug(trimesh.creation.box(extents=[1e-3, 1e-3, 1e-3]), scale_to_box=False)
    origins = np.array([[0.0, 0.0, 10000.0]])
    directions = np.array([[0.0, 0.0, -1.0]])
    _tri, _ray, locations = mesh.ray.intersects_id(origins, directions, multiple_hits=True, return_locations=True)
    unique_locations = np.unique(locations.round(12), axis=0)
    assert len(unique_locations) == 2
    assert len(locations) == 2


def test_issue_2324_apply_scale_breaks_embree():
    mesh = trimesh.creation.box(extents=[64, 64, 64])
    mesh.apply_scale(1 / 64)
    plug(mesh, scale_to_box=False)
    locations, index_ray, _index_tri = mesh.ray.intersects_location([[0.5, 0.5, -2.0]], [[0, 0, 1]], multiple_hits=False)
    assert len(locations) == 1
    assert index_ray.tolist() == [0]
    assert np.isclose(locations[0, 2], -0.5, atol=1e-6)


def test_issue_1496_edge_vertex_hits_any_vs_id():
    inner = plug(trimesh.creation.box(extents=[40, 40, 40]).subdivide_to_size(20))
    outer = trimesh.creation.box(extents=[60, 60, 60]).subdivide_to_size(20)
    origins = np.zeros_like(outer.vertices)
    directions = outer.vertices
    any_hit = inner.ray.intersects_any(origins, directions)
    _tri, id_hit_rays = inner.ray.intersects_id(origins, directions, multiple_hits=False)
    id_hit_mask = np.zeros(len(origins), dtype=bool)
    id_hit_mask[id_hit_rays] = True
    assert any_hit.all()
    assert np.array_equal(any_hit, id_hit_mask)
    # And every one of these rays from inside crosses the surface exactly once.
    _tri, rays = inner.ray.intersects_id(origins, directions)
    np.testing.assert_array_equal(np.bincount(rays, minlength=len(origins)), 1)


def test_issue_2317_robust_edge_hits():
    box = plug(trimesh.creation.box(extents=[2, 2, 2]), scale_to_box=False)
    origins = np.array(
        [[1, 0, 5], [-1, 0, 5], [0, 1, 5], [0, -1, 5], [1, 1, 5], [-1, -1, 5], [1, -1, 5], [-1, 1, 5]],
        dtype=np.float64,
    )
    directions = np.tile([[0.0, 0.0, -1.0]], (len(origins), 1))
    assert box.ray.intersects_any(origins, directions).all()


def test_issue_1362_many_rays_consistency():
    mesh = plug(trimesh.creation.capsule())  # featuretype.STL
    origins = mesh.vertices + mesh.vertex_normals * 0.01
    directions = -mesh.vertex_normals
    batched = mesh.ray.intersects_any(origins, directions)
    one_at_a_time = np.array(
        [mesh.ray.intersects_any([origin], [direction])[0] for origin, direction in zip(origins, directions)]
    )
    assert np.array_equal(batched, one_at_a_time)
    assert batched.all()


def test_issue_1898_locations_colinear_with_directions():
    mesh = plug(trimesh.creation.icosphere())
    rng = np.random.RandomState(seed=1)
    jitter = (rng.random_sample((8, 3)) - 0.5) * 0.1
    directions = trimesh.unitize(jitter + [[0, 0, 1]])
    origins = np.tile([[0.0, 0.0, -5.0]], (len(directions), 1))
    _tri, index_ray, locations = mesh.ray.intersects_id(origins, directions, multiple_hits=False, return_locations=True)
    assert len(index_ray) == len(origins)
    ray_vectors = locations - origins[index_ray]
    cross = np.cross(ray_vectors, directions[index_ray])
    assert np.allclose(cross, 0, atol=1e-6)


def test_issue_306_single_vs_batched_rays():
    mesh = plug(trimesh.creation.icosphere(subdivisions=3))
    origins = mesh.vertices + mesh.vertex_normals * 0.01
    directions = -mesh.vertex_normals
    batched_loc, _, _ = mesh.ray.intersects_location(origins, directions, multiple_hits=False)
    single_loc, _, _ = mesh.ray.intersects_location([origins[0]], [directions[0]], multiple_hits=False)
    assert np.allclose(batched_loc[0], single_loc[0], atol=1e-5)


def test_issue_93_triangle_index_correct_for_first_hit():
    box = plug(trimesh.creation.box(extents=[2, 2, 2]))
    origins = np.array([[0.0, 0.0, -15.0]])
    directions = np.array([[0.0, 0.0, 1.0]])
    triangle_idx, _, locations = box.ray.intersects_id(origins, directions, multiple_hits=False, return_locations=True)
    assert len(triangle_idx) == 1
    assert np.isclose(locations[0, 2], -1.0, atol=1e-6)
    assert np.allclose(box.face_normals[triangle_idx[0]], [0, 0, -1], atol=1e-6)


def test_issue_181_contains_deterministic():
    mesh = plug(trimesh.creation.icosphere())
    points = random((128, 3)) * 0.5
    first = mesh.contains(points)
    for _ in range(5):
        assert np.array_equal(mesh.contains(points), first)


def test_issue_242_contains_matches_ground_truth():
    mesh = plug(trimesh.creation.icosphere(subdivisions=4))
    inscribed_radius = np.linalg.norm(mesh.triangles_center, axis=1).min()
    circumscribed_radius = np.linalg.norm(mesh.vertices, axis=1).max()
    points = random((2048, 3)) * 2 - 1
    radii = np.linalg.norm(points, axis=1)
    definitely_inside = radii < inscribed_radius * 0.995
    definitely_outside = radii > circumscribed_radius * 1.005
    got = mesh.contains(points)
    assert got[definitely_inside].all()
    assert not got[definitely_outside].any()


def test_issue_545_contains_simple_sphere():
    mesh = plug(trimesh.creation.uv_sphere(count=[32, 32], radius=1.0))
    assert mesh.is_watertight
    inscribed_radius = np.linalg.norm(mesh.triangles_center, axis=1).min()
    points = random((1024, 3)) * 2 - 1
    radii = np.linalg.norm(points, axis=1)
    definitely_inside = radii < inscribed_radius * 0.99
    definitely_outside = radii > 1.01
    got = mesh.contains(points)
    assert got[definitely_inside].all()
    assert not got[definitely_outside].any()


def test_issue_48_large_coordinate_ray_offset():
    # trimesh only logs the large-coordinate case as a known Embree false positive; scanray
    # moves the mesh to its bounding-box centre before rounding to float32, so it is right.
    mesh = trimesh.Trimesh(
        vertices=np.array(
            [[528980.85, 183526.1, 0], [528980.85, 183526.1, 3], [528982.3, 183523.55, 0], [528982.3, 183523.55, 3]],
            dtype=np.float64,
        ),
        faces=np.array([[1, 0, 2], [1, 2, 3]]),
        process=False,
    )
    plug(mesh, scale_to_box=False)
    face_normal = trimesh.unitize(np.cross(mesh.vertices[1] - mesh.vertices[0], mesh.vertices[2] - mesh.vertices[0]))
    origin = np.mean(mesh.vertices[[0, 2]], axis=0) + [0, 0, 1] + 0.01 * face_normal
    unit_mesh = plug(trimesh.creation.box(extents=[1, 1, 1]), scale_to_box=False)
    unit_origin = np.array([0.0, 0.0, 0.5 + 0.01])
    unit_normal = np.array([0.0, 0.0, 1.0])
    assert not unit_mesh.ray.intersects_any([unit_origin], [unit_normal])[0]
    assert not mesh.ray.intersects_any([origin], [face_normal])[0]
    assert mesh.ray.intersects_any([origin], [-face_normal])[0]


def test_issue_331_surface_origin_no_self_hit():
    mesh = plug(trimesh.creation.box())
    surface_points, face_idx = trimesh.sample.sample_surface(mesh, 64, seed=0)
    outward_directions = mesh.face_normals[face_idx]
    nudged = surface_points + outward_directions * 1e-6
    assert not mesh.ray.intersects_any(nudged, outward_directions).any()


def test_issue_72_axis_aligned_voxel_hits():
    box = plug(trimesh.creation.box(extents=[2, 2, 2]), scale_to_box=False)
    xy = np.linspace(-0.9, 0.9, 40)
    origins = np.array([[x, y, -5.0] for x in xy for y in xy])
    directions = np.tile([[0.0, 0.0, 1.0]], (len(origins), 1))
    assert box.ray.intersects_any(origins, directions).all()


def test_issue_457_multihit_cylinder_count():
    mesh = plug(trimesh.creation.cylinder(radius=1.0, height=4.0, sections=32), scale_to_box=False)
    xy = np.linspace(-0.6, 0.6, 16)
    origins = np.array([[x, y, -5.0] for x in xy for y in xy])
    directions = np.tile([[0.0, 0.0, 1.0]], (len(origins), 1))
    _tri, index_ray = mesh.ray.intersects_id(origins, directions, multiple_hits=True)
    hits_per_ray = np.bincount(index_ray, minlength=len(origins))
    assert (hits_per_ray == 2).all()
    # Through the cap's centre vertex (every triangle of both fans meets there) too.
    _tri, index_ray = mesh.ray.intersects_id([[0.0, 0.0, -5.0]], [[0.0, 0.0, 1.0]])
    assert len(index_ray) == 2


def test_issue_1919_engines_agree_simple_mesh():
    mesh = trimesh.creation.icosphere(subdivisions=2)
    rng = np.random.default_rng(0)
    origins = (rng.random((200, 3)) - 0.5) * 5
    directions = trimesh.unitize(rng.random((200, 3)) - 0.5)
    ours = RayMeshIntersector(mesh).intersects_any(origins, directions)
    native = trimesh.ray.ray_triangle.RayMeshIntersector(mesh).intersects_any(origins, directions)
    assert np.array_equal(ours, native)


def test_issue_1180_first_hit_arrays_aligned():
    mesh = plug(trimesh.creation.icosphere(subdivisions=3))
    for ray_count in [1023, 1024, 1025, 2048, 10000]:
        origins = np.tile([[0.0, 0.0, -5.0]], (ray_count, 1))
        rng = np.random.default_rng(ray_count)
        directions = trimesh.unitize(rng.random((ray_count, 3)) - [0.5, 0.5, -0.2])
        locations, index_ray, index_tri = mesh.ray.intersects_location(origins, directions, multiple_hits=False)
        assert len(locations) == len(index_ray) == len(index_tri)


def test_issue_1786_contains_stable_over_many_calls():
    mesh = plug(trimesh.creation.icosphere())
    rng = np.random.default_rng(0)
    points = rng.random((256, 3)) - 0.5
    first = mesh.contains(points)
    assert first.all()
    for _ in range(50):
        assert np.array_equal(mesh.contains(points), first)


def test_issue_2462_coplanar_ray_no_error():
    rect = trimesh.Trimesh(
        vertices=np.array([[0, 0, 0], [0.1, 0, 0], [0.1, 0.3, 0], [0, 0.3, 0]], dtype=np.float64),
        faces=np.array([[0, 1, 2], [0, 2, 3]]),
        process=False,
    )
    plug(rect)
    locations, index_ray, index_tri = rect.ray.intersects_location([[-0.5, 0.1, 0.0]], [[1.0, 0.0, 0.0]], multiple_hits=False)
    # A coplanar ray: the watertight test sees no area (a miss), and the shapes are valid.
    assert locations.shape == (0, 3)
    assert len(index_ray) == 0
    assert len(index_tri) == 0
