"""scanray.Mesh against independent oracles.

* f64 brute force (Möller-Trumbore over every triangle) on random rays: closest hit, any
  hit, every hit and hit counts, with hits within 1e-6 (barycentric) of an edge left out
  of the comparison (float32 and float64 may rightly disagree there);
* an exact rational oracle (``fractions.Fraction``) of the tie rule on integer meshes and
  dyadic rays, whose float32 arithmetic is exact, so rays through vertices and edges are
  compared exactly;
* invariants that need no oracle: a ray through a shared edge or vertex of a flat grid hits
  exactly one triangle; crossing parity equals inside/outside for closed voxel meshes
  (non-manifold edges included) for rays through their vertices and edges;
* ``scanray rays`` (the CLI) on the same mesh and rays, bit for bit;
* identical results for every thread count, float32 vs float64 input, strided input;
* every documented error.
"""

import os
import shutil
import subprocess
import threading
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest

import scanray

ROOT = Path(__file__).resolve().parents[2]
BUNNY = ROOT / "crates" / "mesh" / "tests" / "data" / "bun_zipper_res4.ply"
CUBE_OBJ = ROOT / "crates" / "mesh" / "tests" / "data" / "cube.obj"


# ---------------------------------------------------------------------------------------
# Oracles
# ---------------------------------------------------------------------------------------


def brute_force(vertices, faces, origins, directions, t_min=0.0, t_max=np.inf, edge=1e-6):
    """Möller-Trumbore in float64 over every triangle.

    Returns per ray ``(sure, unsure)``: dicts triangle -> t of the hits whose barycentric
    coordinates are all > ``edge`` (and ``t`` not within 1e-6 relative of the bounds), and
    the set of triangles too close to an edge or bound to call.
    """
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces)
    a = v[f[:, 0]]
    e1 = v[f[:, 1]] - a
    e2 = v[f[:, 2]] - a
    out = []
    for o, d in zip(np.asarray(origins, np.float64), np.asarray(directions, np.float64)):
        p = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, p)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv = 1.0 / det
            s = o - a
            u = np.einsum("ij,ij->i", s, p) * inv
            q = np.cross(s, e1)
            w = (q @ d) * inv
            t = np.einsum("ij,ij->i", e2, q) * inv
        bary = np.stack([u, w, 1.0 - u - w], axis=1)
        margin = bary.min(axis=1)
        ok = np.isfinite(t) & (det != 0)
        tol = 1e-6 * np.maximum(1.0, np.abs(t))
        inside_t = (t > t_min + tol) & (t < t_max - tol)
        border_t = (np.abs(t - t_min) <= tol) | (np.abs(t - t_max) <= tol)
        sure = ok & (margin > edge) & inside_t
        unsure = ok & (np.abs(margin) <= edge) & (t > t_min - tol) & (t < t_max + tol)
        unsure |= ok & (margin > edge) & border_t
        # Nearly parallel rays: the plane distance is ill-conditioned.
        unsure |= ok & (margin > -edge) & (np.abs(det) < 1e-12 * np.abs(d).max() ** 2)
        out.append(({int(i): float(t[i]) for i in np.flatnonzero(sure)}, set(np.flatnonzero(unsure).tolist())))
    return out


def frame(d):
    """The watertight test's sheared frame: axes (kx, ky, kz) of direction ``d``."""
    ax = [abs(c) for c in d]
    if ax[0] >= ax[1] and ax[0] >= ax[2]:
        kz = 0
    elif ax[1] >= ax[2]:
        kz = 1
    else:
        kz = 2
    kx = 0 if kz == 2 else kz + 1
    ky = 0 if kx == 2 else kx + 1
    if d[kz] < 0:
        kx, ky = ky, kx
    return kx, ky, kz


def exact_hits(vertices, faces, o, d):
    """Every hit of one ray under the documented tie rule, in exact rational arithmetic:
    the ray moved by (ε, ε²) in the sheared frame, so an edge function that is 0 takes the
    sign of its derivative, first in x, then in y. Returns {triangle: t} for t > 0."""
    o = [Fraction(float(c)) for c in o]
    d = [Fraction(float(c)) for c in d]
    kx, ky, kz = frame(d)
    sx, sy = d[kx] / d[kz], d[ky] / d[kz]

    def project(p):
        z = Fraction(float(p[kz])) - o[kz]
        return (
            (Fraction(float(p[kx])) - o[kx]) - sx * z,
            (Fraction(float(p[ky])) - o[ky]) - sy * z,
            z / d[kz],
        )

    def sign(x, y):
        e = x[0] * y[1] - x[1] * y[0]
        for val in (e, x[1] - y[1], y[0] - x[0]):
            if val != 0:
                return 1 if val > 0 else -1
        return 0

    hits = {}
    for i, (ia, ib, ic) in enumerate(faces):
        a, b, c = project(vertices[ia]), project(vertices[ib]), project(vertices[ic])
        s = (sign(c, b), sign(a, c), sign(b, a))
        if s not in ((1, 1, 1), (-1, -1, -1)):
            continue
        u = c[0] * b[1] - c[1] * b[0]
        v = a[0] * c[1] - a[1] * c[0]
        w = b[0] * a[1] - b[1] * a[0]
        det = u + v + w
        if det == 0:
            continue
        t = (u * a[2] + v * b[2] + w * c[2]) / det
        if t > 0:
            hits[i] = t
    return hits


# ---------------------------------------------------------------------------------------
# Meshes and rays
# ---------------------------------------------------------------------------------------


def triangle_soup(rng, n=300):
    centres = rng.uniform(-1, 1, (n, 1, 3))
    size = np.where(rng.random((n, 1, 1)) < 0.1, 0.6, 0.15)
    tris = centres + rng.uniform(-1, 1, (n, 3, 3)) * size
    return tris.reshape(-1, 3).astype(np.float32), np.arange(3 * n).reshape(n, 3)


def random_rays(rng, n, lo, hi):
    """Rays from a sphere around the box toward points in it, from points inside the box,
    and from anywhere in random directions (a quarter each, the first half outside)."""
    lo, hi = np.asarray(lo, np.float64), np.asarray(hi, np.float64)
    c, r = (lo + hi) / 2, np.linalg.norm(hi - lo) / 2
    o = rng.normal(size=(n, 3))
    o = c + 1.3 * r * o / np.linalg.norm(o, axis=1, keepdims=True)
    q = n // 4
    o[2 * q : 3 * q] = lo + (hi - lo) * rng.random((q, 3))
    d = lo + (hi - lo) * rng.random((n, 3)) - o
    d[3 * q :] = rng.normal(size=(n - 3 * q, 3))
    return o.astype(np.float32), d.astype(np.float32)


def grid_mesh(n=4, z=0.0):
    """An n×n unit grid in the plane z, each square split along alternating diagonals."""
    ij = np.array([(i, j) for j in range(n + 1) for i in range(n + 1)], dtype=np.float64)
    vertices = np.column_stack([ij, np.full(len(ij), z)])
    faces = []
    for j in range(n):
        for i in range(n):
            a, b = j * (n + 1) + i, j * (n + 1) + i + 1
            c, d = a + n + 1, b + n + 1
            if (i + j) % 2:
                faces += [(a, b, d), (a, d, c)]
            else:
                faces += [(a, b, c), (b, d, c)]
    return vertices, np.array(faces)


def voxel_mesh(cells):
    """The closed boundary of a union of unit cubes (integer corners), outward triangles,
    diagonals alternating with the square's position; shared vertices indexed once. Cubes
    meeting only along an edge give non-manifold edges (four triangles)."""
    cells = set(map(tuple, cells))
    index = {}
    faces = []

    def vid(p):
        return index.setdefault(p, len(index))

    for cx, cy, cz in cells:
        for axis in range(3):
            for side in (0, 1):
                nb = [cx, cy, cz]
                nb[axis] += 1 if side else -1
                if tuple(nb) in cells:
                    continue
                u, w = (axis + 1) % 3, (axis + 2) % 3
                corners = []
                for du, dw in ((0, 0), (1, 0), (1, 1), (0, 1)):
                    p = [cx, cy, cz]
                    p[axis] += side
                    p[u] += du
                    p[w] += dw
                    corners.append(vid(tuple(p)))
                if not side:
                    corners = corners[::-1]
                a, b, c, d = corners
                if (cx + cy + cz + axis) % 2:
                    faces += [(a, b, c), (a, c, d)]
                else:
                    faces += [(a, b, d), (b, c, d)]
    vertices = np.zeros((len(index), 3))
    for p, i in index.items():
        vertices[i] = p
    return vertices, np.array(faces), cells


DYADIC_DIRECTIONS = [
    (0, 0, 1),
    (0, 0, -1),
    (1, 0, 0),
    (0, -1, 0),
    (0.25, 0.5, 1),
    (-0.5, 0.25, -1),
    (1, 1, 0.5),
    (1, -1, 1),
    (0.5, -1, -0.75),
    (-1, 0.125, 0.5),
    (1, 1, 1),
    (0, 0.5, -1),
    (0.75, 0, 1),
]


def load_bunny():
    return scanray.Mesh.load(BUNNY)


# ---------------------------------------------------------------------------------------
# Basics
# ---------------------------------------------------------------------------------------


def test_one_triangle_closed_form():
    m = scanray.Mesh(np.array([[0, 0, 0], [2, 0, 0], [0, 2, 0]], np.float64), [[0, 1, 2]])
    o = np.array([[0.5, 0.25, 3.0], [0.5, 0.25, -3.0], [3.0, 3.0, 1.0]])
    d = np.array([[0.0, 0.0, -2.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    t, prim, u, v = m.intersect(o, d)
    assert t.dtype == np.float32 and prim.dtype == np.int64
    assert u.dtype == np.float32 and v.dtype == np.float32
    np.testing.assert_array_equal(t, np.array([1.5, 3.0, np.inf], np.float32))
    np.testing.assert_array_equal(prim, [0, 0, -1])
    np.testing.assert_array_equal(u, np.array([0.25, 0.25, 0.0], np.float32))
    np.testing.assert_array_equal(v, np.array([0.125, 0.125, 0.0], np.float32))
    np.testing.assert_array_equal(m.occluded(o, d), [True, True, False])
    np.testing.assert_array_equal(m.occluded(o, d, t_max=1.5), [False, False, False])
    np.testing.assert_array_equal(m.occluded(o, d, t_max=2.0), [True, False, False])
    np.testing.assert_array_equal(m.count_hits(o, d), [1, 1, 0])
    assert len(m) == 1 and m.vertices.dtype == np.float32 and m.faces.dtype == np.int64
    np.testing.assert_array_equal(m.bounds, [[0, 0, 0], [2, 2, 0]])
    assert "1 triangles" in repr(m)


def test_empty_batch():
    m = load_bunny()
    z = np.zeros((0, 3), np.float32)
    t, prim, u, v = m.intersect(z, z)
    assert t.shape == prim.shape == u.shape == v.shape == (0,)
    assert m.occluded(z, z).shape == (0,)
    assert all(a.shape == (0,) for a in m.intersect_all(z, z))
    assert m.count_hits(z, z).shape == (0,)


def test_open_interval_bounds_are_exact():
    m = scanray.Mesh([[0, 0, 0], [2, 0, 0], [0, 2, 0]], [[0, 1, 2]])
    o = np.array([[0.5, 0.25, 1.0]])
    d = np.array([[0.0, 0.0, -1.0]])
    assert m.occluded(o, d, t_max=1.0000001)[0]
    assert not m.occluded(o, d, t_max=1.0)[0]  # open: t < t_max
    assert not m.occluded(o, d, t_min=1.0)[0]  # open: t > t_min
    assert m.occluded(o, d, t_min=0.9999999)[0]
    # A float64 bound between two float32 values keeps its meaning (rounded outward).
    assert m.occluded(o, d, t_min=np.nextafter(1.0, 0.0))[0]
    assert not m.occluded(o, d, t_max=np.nextafter(1.0, 0.0))[0]
    assert m.occluded(o, d, t_max=np.nextafter(1.0, 2.0))[0]
    assert not m.occluded(o, d, t_min=np.nextafter(1.0, 2.0))[0]


def test_load_obj_and_ply_match_in_memory_mesh():
    for path in (BUNNY, CUBE_OBJ):
        loaded = scanray.Mesh.load(str(path))
        again = scanray.Mesh(loaded.vertices, loaded.faces)
        rng = np.random.default_rng(3)
        lo, hi = loaded.bounds
        o, d = random_rays(rng, 500, lo, hi)
        for a, b in zip(loaded.intersect(o, d), again.intersect(o, d)):
            np.testing.assert_array_equal(a, b)
    assert scanray.Mesh.load(Path(BUNNY)).warnings == []


# ---------------------------------------------------------------------------------------
# Against the f64 brute force
# ---------------------------------------------------------------------------------------


def compare_with_brute_force(m, vertices, faces, o, d, t_min=0.0, t_max=np.inf):
    truth = brute_force(vertices, faces, o, d, t_min, t_max)
    t, prim, _, _ = m.intersect(o, d, t_min=t_min, t_max=t_max)
    occ = m.occluded(o, d, t_min=t_min, t_max=t_max)
    ray, tri, ta, _, _ = m.intersect_all(o, d, t_min=t_min, t_max=t_max)
    counts = m.count_hits(o, d, t_min=t_min, t_max=t_max)
    assert np.all(np.diff(ray) >= 0)
    np.testing.assert_array_equal(np.bincount(ray, minlength=len(o)), counts)
    starts = np.searchsorted(ray, np.arange(len(o) + 1))
    checked = 0
    for i, (sure, unsure) in enumerate(truth):
        got = dict(zip(tri[starts[i] : starts[i + 1]].tolist(), ta[starts[i] : starts[i + 1]].tolist()))
        assert len(got) == starts[i + 1] - starts[i], f"ray {i}: a triangle reported twice"
        ts = ta[starts[i] : starts[i + 1]]
        assert np.all(np.diff(ts) >= 0), f"ray {i}: hits not sorted by t"
        missing = set(sure) - set(got)
        extra = set(got) - set(sure) - unsure
        assert not missing, f"ray {i}: hits {missing} not found"
        assert not extra, f"ray {i}: false hits {extra}"
        for k in set(sure) & set(got):
            assert abs(got[k] - sure[k]) <= 1e-5 * max(1.0, abs(sure[k])), (i, k, got[k], sure[k])
        if unsure:
            continue
        checked += 1
        # Closest and any hit: the brute force's nearest, when nothing is borderline.
        if sure:
            # The nearest, or one at the same distance (meshes may repeat a triangle).
            t0 = min(sure.values())
            nearest = {k for k, tk in sure.items() if tk <= t0 + 1e-6 * max(1.0, abs(t0))}
            assert prim[i] in nearest and abs(t[i] - t0) <= 1e-5 * max(1.0, abs(t0))
            # The every-hit query's first hit is at the closest-hit query's t, bit for bit.
            assert tri[starts[i]] in nearest and ta[starts[i]] == t[i]
            assert occ[i]
        else:
            assert prim[i] == -1 and t[i] == np.inf and not occ[i]
    assert checked > 0.95 * len(o)
    return sum(len(s) for s, _ in truth)


def test_random_soup_against_brute_force():
    rng = np.random.default_rng(11)
    for n in (1, 7, 300):
        v, f = triangle_soup(rng, n)
        m = scanray.Mesh(v, f)
        o, d = random_rays(rng, 800, v.min(0), v.max(0))
        hits = compare_with_brute_force(m, v, f, o, d)
        assert n < 300 or hits > 300
        # A finite interval, in the middle of the hits.
        compare_with_brute_force(m, v, f, o, d, t_min=0.3, t_max=0.9)


def test_bunny_against_brute_force():
    m = load_bunny()
    v, f = m.vertices, m.faces
    rng = np.random.default_rng(12)
    o, d = random_rays(rng, 1500, v.min(0), v.max(0))
    assert compare_with_brute_force(m, v, f, o, d) > 1000


# ---------------------------------------------------------------------------------------
# The tie rule: exact oracle and invariants
# ---------------------------------------------------------------------------------------


def exact_cases(vertices, targets, rng, n_per_target=3):
    """Dyadic rays through the given points (vertices, edge midpoints): every float32
    operation of the watertight test is exact on them."""
    o, d = [], []
    for p in targets:
        for _ in range(n_per_target):
            dd = np.array(DYADIC_DIRECTIONS[rng.integers(len(DYADIC_DIRECTIONS))], np.float64)
            k = [0.5, 1.5, 2.25, 3.0, -0.75][rng.integers(5)]
            o.append(np.asarray(p, np.float64) - k * dd)
            d.append(dd)
    return np.array(o), np.array(d)


def assert_exact(m, vertices, faces, o, d):
    ray, tri, t, _, _ = m.intersect_all(o, d)
    starts = np.searchsorted(ray, np.arange(len(o) + 1))
    for i in range(len(o)):
        want = exact_hits(vertices, faces, o[i], d[i])
        got = dict(zip(tri[starts[i] : starts[i + 1]].tolist(), t[starts[i] : starts[i + 1]].tolist()))
        assert set(got) == set(want), f"ray {i} {o[i]} {d[i]}: got {sorted(got)}, want {sorted(want)}"
        for k, tk in want.items():
            assert abs(got[k] - float(tk)) <= 1e-6 * max(1.0, abs(float(tk)))


def test_flat_grid_edges_and_vertices_hit_exactly_once():
    vertices, faces = grid_mesh(4)
    m = scanray.Mesh(vertices, faces)
    rng = np.random.default_rng(5)
    # Interior vertices, interior edge midpoints (axis edges and diagonals), face centres.
    targets = [(i, j, 0) for i in range(1, 4) for j in range(1, 4)]
    targets += [(i + 0.5, j, 0) for i in range(4) for j in range(1, 4)]
    targets += [(i, j + 0.5, 0) for i in range(1, 4) for j in range(4)]
    targets += [(i + 0.5, j + 0.5, 0) for i in range(4) for j in range(4)]
    o, d = exact_cases(vertices, targets, rng)
    keep = np.abs(d[:, 2]) > 0  # rays crossing the plane
    o, d = o[keep], d[keep]
    np.testing.assert_array_equal(m.count_hits(o, d) + m.count_hits(o, -d), 1)
    assert_exact(m, vertices, faces, o, d)
    # Rays lying in the plane along grid lines touch edges: both sides or neither.
    o2 = np.array([[-1.0, 2.0, 0.0], [2.0, -1.0, 0.0], [-1.0, -1.0, 0.0]])
    d2 = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    assert np.all(m.count_hits(o2, d2) % 2 == 0)
    assert_exact(m, vertices, faces, o2, d2)


VOXEL_SETS = [
    [(0, 0, 0)],
    [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (2, 1, 0)],
    # Cubes touching only along edges and at corners: non-manifold edges and vertices.
    [(0, 0, 0), (1, 1, 0), (2, 2, 1), (0, 2, 0), (1, 1, 1)],
]


@pytest.mark.parametrize("cells", VOXEL_SETS)
def test_voxel_parity_and_exact_oracle(cells):
    vertices, faces, cellset = voxel_mesh(cells)
    m = scanray.Mesh(vertices, faces)
    rng = np.random.default_rng(len(cells))
    lo, hi = vertices.min(0), vertices.max(0)
    corners = [tuple(p) for p in vertices]
    mids = [tuple((vertices[a] + vertices[b]) / 2) for a, b, _ in faces]
    o, d = exact_cases(vertices, corners + mids, rng, 12)
    # Origins on the surface planes are undefined: keep origins off every integer plane.
    off = ~np.any(np.isclose(o, np.round(o)), axis=1)
    o, d = o[off], d[off]
    assert len(o) > 50
    inside = np.array([tuple(np.floor(p).astype(int)) in cellset for p in o])
    assert inside.any() or len(cells) == 1
    counts = m.count_hits(o, d)
    np.testing.assert_array_equal(counts % 2 == 1, inside)
    np.testing.assert_array_equal(m.count_hits(o, -d) % 2 == 1, inside)
    assert_exact(m, vertices, faces, o[:150], d[:150])
    # Random (inexact) rays too: parity is exact away from the surface.
    ro = lo - 0.5 + (hi - lo + 1) * rng.random((3000, 3))
    ro = ro[~np.any(np.abs(ro - np.round(ro)) < 1e-3, axis=1)]
    rd = rng.normal(size=ro.shape)
    ins = np.array([tuple(np.floor(p).astype(int)) in cellset for p in ro])
    np.testing.assert_array_equal(m.count_hits(ro, rd) % 2 == 1, ins)


def test_max_hits_keeps_the_nearest():
    vertices, faces = grid_mesh(2)
    stack_v = np.concatenate([vertices + [0, 0, z] for z in range(6)])
    stack_f = np.concatenate([faces + len(vertices) * z for z in range(6)])
    m = scanray.Mesh(stack_v, stack_f)
    o = np.array([[0.3, 0.6, -1.0], [1.3, 0.2, 7.0]])
    d = np.array([[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    ray, tri, t, u, v = m.intersect_all(o, d)
    np.testing.assert_array_equal(ray, [0] * 6 + [1] * 6)
    np.testing.assert_allclose(t, [1, 2, 3, 4, 5, 6, 2, 3, 4, 5, 6, 7], rtol=1e-6)
    ray2, tri2, t2, _, _ = m.intersect_all(o, d, max_hits=2)
    np.testing.assert_array_equal(ray2, [0, 0, 1, 1])
    np.testing.assert_array_equal(t2, t[[0, 1, 6, 7]])
    np.testing.assert_array_equal(tri2, tri[[0, 1, 6, 7]])
    assert len(m.intersect_all(o, d, max_hits=0)[0]) == 0
    # Hit points from t, u, v agree.
    hit = o[ray] + d[ray] * t[:, None]
    tv = stack_v[stack_f[tri]]
    bary = (1 - u - v)[:, None] * tv[:, 0] + u[:, None] * tv[:, 1] + v[:, None] * tv[:, 2]
    np.testing.assert_allclose(hit, bary, atol=1e-6)


# ---------------------------------------------------------------------------------------
# Determinism, dtypes, layouts, the CLI
# ---------------------------------------------------------------------------------------


def test_identical_for_every_thread_count():
    m = load_bunny()
    rng = np.random.default_rng(21)
    o, d = random_rays(rng, 20000, *m.bounds)
    ref = m.intersect(o, d, threads=1)
    ref_all = m.intersect_all(o, d, threads=1)
    ref_occ = m.occluded(o, d, threads=1)
    ref_cnt = m.count_hits(o, d, threads=1)
    for threads in (2, 3, 8, None):
        for a, b in zip(ref, m.intersect(o, d, threads=threads)):
            np.testing.assert_array_equal(a, b)
        for a, b in zip(ref_all, m.intersect_all(o, d, threads=threads)):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(ref_occ, m.occluded(o, d, threads=threads))
        np.testing.assert_array_equal(ref_cnt, m.count_hits(o, d, threads=threads))


def test_float64_and_strided_inputs_equal_float32():
    m = load_bunny()
    rng = np.random.default_rng(22)
    o, d = random_rays(rng, 5000, *m.bounds)
    ref = m.intersect(o, d)
    # float64 holding the same values; a strided view into an N×6 array; Fortran order.
    rays = np.hstack([o, d]).astype(np.float64)
    for oo, dd in (
        (o.astype(np.float64), d.astype(np.float64)),
        (rays[:, :3], rays[:, 3:]),
        (np.asfortranarray(o), np.asfortranarray(d)),
        (np.hstack([o, d])[:, :3], np.hstack([o, d])[:, 3:]),
        (o.tolist(), d.tolist()),
    ):
        for a, b in zip(ref, m.intersect(oo, dd)):
            np.testing.assert_array_equal(a, b)
    # Every other ray of a larger array (negative and non-unit strides).
    big_o, big_d = np.repeat(o, 2, axis=0), np.repeat(d, 2, axis=0)
    for a, b in zip(ref, m.intersect(big_o[::2], big_d[::2])):
        np.testing.assert_array_equal(a, b)
    for a, b in zip(ref, m.intersect(big_o[::-2], big_d[::-2])):
        np.testing.assert_array_equal(a[::-1], b)


def scanray_cli():
    exe = os.environ.get("SCANRAY_BIN")
    if exe:
        return exe
    target = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
    for profile in ("release", "debug"):
        p = target / profile / "scanray"
        if p.exists():
            return str(p)
    if shutil.which("cargo") is None:
        pytest.skip("no scanray binary and no cargo to build one (set SCANRAY_BIN)")
    subprocess.run(["cargo", "build", "-q", "-p", "scanray", "--bin", "scanray"], cwd=ROOT, check=True)
    return str(target / "debug" / "scanray")


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_equals_the_cli(tmp_path, dtype):
    exe = scanray_cli()
    m = load_bunny()
    rng = np.random.default_rng(23)
    o, d = random_rays(rng, 30000, *m.bounds)
    # Camera rays too (coherent groups take the other traversal path).
    ys, xs = np.mgrid[0:60, 0:80]
    cam = np.stack([(xs.ravel() - 40) / 400, (ys.ravel() - 30) / 400, -np.ones(xs.size)], 1)
    o = np.vstack([o, np.broadcast_to([-0.02, 0.1, 0.6], cam.shape)]).astype(dtype)
    d = np.vstack([d, cam]).astype(dtype)
    if dtype == np.float64:
        o = o + rng.normal(size=o.shape) * 1e-9  # values that float32 must round
    rays = tmp_path / "rays.npy"
    np.save(rays, np.hstack([o, d]).astype(dtype))
    for threads in ("1", "2"):
        out = tmp_path / f"hits{threads}.npy"
        subprocess.run(
            [exe, "rays", "--mesh", str(BUNNY), "--rays", str(rays), "--out", str(out), "--threads", threads],
            check=True,
            capture_output=True,
        )
        h = np.load(out)
        t, prim, u, v = m.intersect(o, d, threads=int(threads))
        assert (prim >= 0).sum() > 5000
        np.testing.assert_array_equal(h[:, 0], t)
        np.testing.assert_array_equal(h[:, 1].astype(np.int64), prim)
        np.testing.assert_array_equal(h[:, 2], u)
        np.testing.assert_array_equal(h[:, 3], v)
        occ_out = tmp_path / "occ.npy"
        subprocess.run(
            [exe, "rays", "--mesh", str(BUNNY), "--rays", str(rays), "--out", str(occ_out), "--occluded"],
            check=True,
            capture_output=True,
        )
        np.testing.assert_array_equal(np.load(occ_out)[:, 0] == 1.0, m.occluded(o, d))


def test_queries_from_python_threads_agree():
    # The queries release the GIL; concurrent calls on one Mesh must give the same answers.
    m = load_bunny()
    rng = np.random.default_rng(24)
    o, d = random_rays(rng, 20000, *m.bounds)
    ref = m.intersect(o, d, threads=1)
    results = [None] * 4

    def work(k):
        results[k] = m.intersect(o, d, threads=1)

    threads = [threading.Thread(target=work, args=(k,)) for k in range(4)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for r in results:
        for a, b in zip(ref, r):
            np.testing.assert_array_equal(a, b)


# ---------------------------------------------------------------------------------------
# Errors
# ---------------------------------------------------------------------------------------

TRI_V = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], np.float64)
TRI_F = np.array([[0, 1, 2]])


def one_line(excinfo):
    msg = str(excinfo.value)
    assert msg and "\n" not in msg, msg
    return msg


def test_mesh_construction_errors():
    with pytest.raises(TypeError) as e:
        scanray.Mesh(TRI_V.astype(np.int64), TRI_F)
    assert "vertices" in one_line(e) and "int64" in one_line(e)
    with pytest.raises(TypeError) as e:
        scanray.Mesh(TRI_V, TRI_F.astype(np.float64))
    assert "faces" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(TRI_V[:, :2], TRI_F)
    assert "N×3" in one_line(e) and "(3, 2)" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(TRI_V, [[0, 1]])
    assert "M×3" in one_line(e)
    bad = TRI_V.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError) as e:
        scanray.Mesh(bad, TRI_F)
    assert "vertices[1]" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(TRI_V * 1e39, TRI_F)  # finite in float64, not in float32
    assert "vertices[1]" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(TRI_V, [[0, 1, 3]])
    assert "faces[0]" in one_line(e) and "3" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(TRI_V, [[0, -1, 2]])
    assert "faces[0]" in one_line(e)
    for faces in (np.zeros((0, 3), np.int64), []):
        with pytest.raises(ValueError) as e:
            scanray.Mesh(TRI_V, faces)
        assert "no triangles" in one_line(e)
    with pytest.raises(ValueError) as e:
        scanray.Mesh(np.zeros((0, 3)), np.zeros((0, 3), np.int32))
    one_line(e)


def test_query_errors():
    m = scanray.Mesh(TRI_V, TRI_F)
    o = np.array([[0.2, 0.2, 1.0], [0.1, 0.1, 1.0]])
    d = np.array([[0.0, 0.0, -1.0], [0.0, 0.0, -1.0]])
    for q in (m.intersect, m.occluded, m.intersect_all, m.count_hits):
        with pytest.raises(TypeError) as e:
            q(o.astype(np.int32), d)
        assert "origins" in one_line(e) and "int32" in one_line(e)
        with pytest.raises(TypeError) as e:
            q(o, d.astype(np.float16))
        assert "directions" in one_line(e)
        with pytest.raises(ValueError) as e:
            q(o[:, :2], d)
        assert "origins" in one_line(e) and "(2, 2)" in one_line(e)
        with pytest.raises(ValueError) as e:
            q(o.ravel(), d)
        assert "(6,)" in one_line(e)
        with pytest.raises(ValueError) as e:
            q(o, d[:1])
        assert "differ in length" in one_line(e)
        bad = o.copy()
        bad[1, 0] = np.nan
        with pytest.raises(ValueError) as e:
            q(bad, d)
        assert "origins[1]" in one_line(e) and "not finite" in one_line(e)
        bad = d.copy()
        bad[1, 2] = np.inf
        with pytest.raises(ValueError) as e:
            q(o, bad)
        assert "directions[1]" in one_line(e) and "not finite" in one_line(e)
        bad = d.copy()
        bad[1] = 0.0
        with pytest.raises(ValueError) as e:
            q(o, bad)
        assert "directions[1]" in one_line(e) and "zero-length" in one_line(e)
        bad = d.copy()
        bad[0] = [1e-60, 0.0, -1e-50]  # non-zero in float64, zero in float32
        with pytest.raises(ValueError) as e:
            q(o, bad)
        assert "directions[0]" in one_line(e)
        with pytest.raises(ValueError) as e:
            q(o, d, t_min=np.nan)
        one_line(e)
        with pytest.raises(ValueError) as e:
            q(o, d, t_min=2.0, t_max=1.0)
        one_line(e)
        with pytest.raises(ValueError) as e:
            q(o, d, threads=0)
        assert "threads" in one_line(e)
        with pytest.raises(TypeError):
            q("rays", d)
    with pytest.raises(ValueError) as e:
        m.intersect_all(o, d, max_hits=-1)
    assert "max_hits" in one_line(e)


def test_load_errors(tmp_path):
    with pytest.raises(FileNotFoundError) as e:
        scanray.Mesh.load(tmp_path / "missing.ply")
    assert "missing.ply" in one_line(e)
    with pytest.raises(OSError) as e:
        scanray.Mesh.load(tmp_path)
    one_line(e)
    bad = tmp_path / "bad.obj"
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 nan\nf 1 2 3\n")
    with pytest.raises(ValueError) as e:
        scanray.Mesh.load(bad)
    assert one_line(e).startswith(f"{bad}:3:")
    bad.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n")
    with pytest.raises(ValueError) as e:
        scanray.Mesh.load(bad)
    assert f"{bad}:4:" in one_line(e)
    empty = tmp_path / "empty.obj"
    empty.write_text("v 0 0 0\n")
    with pytest.raises(ValueError) as e:
        scanray.Mesh.load(empty)
    assert "no triangles" in one_line(e)
    ply = tmp_path / "bad.ply"
    ply.write_bytes(b"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n1\n")
    with pytest.raises(ValueError) as e:
        scanray.Mesh.load(ply)
    one_line(e)
    stl = tmp_path / "mesh.stl"
    stl.write_text("solid x\nendsolid x\n")
    with pytest.raises(ValueError) as e:
        scanray.Mesh.load(stl)
    assert "unknown mesh format" in one_line(e)


def test_docstring_examples():
    import doctest

    import scanray.ray

    runner = doctest.DocTestRunner(optionflags=doctest.NORMALIZE_WHITESPACE)
    finder = doctest.DocTestFinder()
    for obj, name in ((scanray.Mesh, "Mesh"), (scanray.ray, "scanray.ray")):
        for test in finder.find(obj, name, globs={}):
            runner.run(test)
    result = runner.summarize(verbose=False)
    assert result.attempted >= 5 and result.failed == 0
