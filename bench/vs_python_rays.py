#!/usr/bin/env python3
"""scanray.Mesh and scanray.ray vs Embree (embreex, raw and through trimesh), in one process.

    .venv/bin/python bench/vs_python_rays.py [--quick]

Run after `./test` (which installs scanray, trimesh, rtree and embreex into .venv). Meshes:
the Stanford bunny and armadillo from the shared data folder (a missing one is skipped with
a message). Rays, fixed seed, the same float32 arrays for every contender (as in
bench/vs_embree.py): 640x480 primary camera rays framing the mesh, and 1M incoherent rays
(100k with --quick) from the bounding sphere toward uniform points in the box.

Contenders:
  scanray          scanray.Mesh.intersect(o, d, threads=1), or threads=None (all cores)
  embreex          scene.run(o, d, query="INTERSECT"): Embree's cheapest closest-hit query
                   through embreex (its rtcIntersect1 loop runs on one thread)
  trimesh-embree   trimesh.ray.ray_pyembree.RayMeshIntersector.intersects_first
  sr-dropin        scanray.ray.RayMeshIntersector.intersects_first (all cores), the same
                   call trimesh code makes
Multi-hit: intersects_id(multiple_hits=True) of scanray.ray vs trimesh's ray_pyembree
(offset-and-requery loop) on 20k incoherent rays, and vs ray_triangle on 50 rays (it takes
seconds per ray batch on these meshes).

Timing is bench/vs_python.py's: each callable timed with timeit's autorange, best of
REPEATS, contenders interleaved so that load changes hit all alike. Ratios are the peer's
time over scanray's (above 1: scanray is faster). `rays_cases()` returns the cases in
vs_python.py's SECTIONS form, so the section can be moved there as it is.
"""

import argparse
import os
import sys
import timeit

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rays import incoherent_rays, primary_rays  # noqa: E402

REPEATS = 5
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(os.path.dirname(ROOT), "shared", "data", "meshes")
if not os.path.isdir(DATA):
    DATA = "/work/shared/data/meshes"
MESHES = [
    ("bunny", os.path.join(DATA, "stanford-bunny", "bun_zipper.ply")),
    ("armadillo", os.path.join(DATA, "armadillo", "Armadillo.ply")),
]
SEED = 20131213


def _best(fn, repeats):
    t = timeit.Timer(fn)
    n, _ = t.autorange()
    return min(t.repeat(repeat=repeats, number=n)) / n


def rays_cases(quick=False):
    import scanray
    import scanray.ray
    import trimesh

    try:
        from embreex import mesh_construction, rtcore_scene
        from trimesh.ray import ray_pyembree
    except ImportError as e:
        print(f"note: embreex is not available ({e}); the rays section has scanray only")
        rtcore_scene = None
    rng = np.random.default_rng(SEED)
    cases = []
    for name, path in MESHES:
        if not os.path.exists(path):
            print(f"note: {name} skipped: {path} not found")
            continue
        tm = trimesh.load(path, process=False)
        verts = np.asarray(tm.vertices, dtype=np.float32)
        faces = np.asarray(tm.faces, dtype=np.int32)
        mesh = scanray.Mesh(verts, faces)
        lo, hi = verts.min(axis=0).astype(np.float64), verts.max(axis=0).astype(np.float64)
        sets = [
            ("primary 640x480", primary_rays(lo, hi)),
            (f"incoherent {'100k' if quick else '1M'}", incoherent_rays(lo, hi, rng, 100_000 if quick else 1_000_000)),
        ]
        dropin = scanray.ray.RayMeshIntersector(tm)
        if rtcore_scene is not None:
            scene = rtcore_scene.EmbreeScene()
            mesh_construction.TriangleMesh(scene, verts, faces)
            theirs = ray_pyembree.RayMeshIntersector(tm)
        for kind, (o, d) in sets:
            n = len(o)
            # Same answers (checked once, untimed): Embree's primID against scanray's.
            if rtcore_scene is not None:
                e = scene.run(o, d, query="INTERSECT")
                s = mesh.intersect(o, d)[1]
                print(
                    f"check {name} {kind}: hit/miss agree {np.mean((e >= 0) == (s >= 0)) * 100:.4f}%, "
                    f"same triangle {np.mean(e[(e >= 0)] == s[(e >= 0)]) * 100:.3f}% of hits"
                )
            one = {"scanray": lambda o=o, d=d: mesh.intersect(o, d, threads=1)}
            allt = {"scanray": lambda o=o, d=d: mesh.intersect(o, d)}
            drop = {"sr-dropin": lambda o=o, d=d: dropin.intersects_first(o, d)}
            if rtcore_scene is not None:
                one["embreex"] = lambda o=o, d=d: scene.run(o, d, query="INTERSECT")
                allt["embreex"] = one["embreex"]
                drop["trimesh-embree"] = lambda o=o, d=d: theirs.intersects_first(o, d)
            cases.append((f"{name} {kind}, 1 thread ({n} rays)", one))
            cases.append((f"{name} {kind}, all threads", allt))
            drop["scanray"] = drop.pop("sr-dropin")
            cases.append((f"{name} {kind}, trimesh API", drop))
        o, d = incoherent_rays(lo, hi, rng, 20_000)
        multi = {"scanray": lambda o=o, d=d: dropin.intersects_id(o, d, max_hits=None)}
        if rtcore_scene is not None:
            multi["trimesh-embree"] = lambda o=o, d=d: theirs.intersects_id(o, d)
        cases.append((f"{name} multi-hit intersects_id, 20k rays", multi))
        if name == "bunny":
            o50, d50 = o[:50], d[:50]
            rt = trimesh.ray.ray_triangle.RayMeshIntersector(tm)
            rt.intersects_id(o50[:1], d50[:1])  # builds its r-tree outside the timing
            cases.append(
                (
                    f"{name} multi-hit intersects_id, 50 rays",
                    {
                        "scanray": lambda: dropin.intersects_id(o50, d50, max_hits=None),
                        "trimesh-triangle": lambda: rt.intersects_id(o50, d50),
                    },
                )
            )
    return cases


def run(cases, repeats):
    rows = []
    for case, contenders in cases:
        times = {k: [] for k in contenders}
        for _ in range(repeats):
            for k, fn in contenders.items():
                times[k].append(_best(fn, 1))
        rows.append((case, {k: min(v) for k, v in times.items()}))
    peers = sorted({k for _, t in rows for k in t if k != "scanray"})
    head = f"| case | scanray ms |" + "".join(f" {p} ms | {p}/scanray |" for p in peers)
    print(head)
    print("|---|---:|" + "---:|---:|" * len(peers))
    for case, t in rows:
        line = f"| {case} | {t['scanray'] * 1e3:.2f} |"
        for p in peers:
            line += f" {t[p] * 1e3:.2f} | **{t[p] / t['scanray']:.2f}** |" if p in t else " – | – |"
        print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="2 repeats, 100k incoherent rays")
    args = ap.parse_args()
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
    run(rays_cases(args.quick), 2 if args.quick else REPEATS)
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())


if __name__ == "__main__":
    sys.exit(main())
