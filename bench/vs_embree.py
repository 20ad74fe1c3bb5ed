#!/usr/bin/env python3
"""scanray vs Embree (through embreex) on the same rays, in one run.

    python3 bench/vs_embree.py [--quick]        (SCANRAY_BIN=path skips the cargo build)

Installs numpy, trimesh and embreex with pip when missing, builds `scanray` in release
mode, and for each mesh (Stanford bunny, armadillo; skipped with a message when the file
is absent) generates with a fixed seed:
  * primary: 640x480 pinhole camera rays framing the mesh (one per pixel centre);
  * incoherent: 1M rays, origins uniform on the bounding sphere, directions toward uniform
    random points inside the bounding box;
  * shadow: from every primary hit (Embree's), offset 1e-4 x radius along the normal facing
    the light, toward a point light outside the bounding sphere.
Both engines trace the same float32 rays. Reported: hit/miss agreement, max relative |dt|
over common hits, primitive agreement, Mrays/s single-threaded (both pinned to CPU 0 with
sched_setaffinity / taskset, so like is compared with like) and on all threads, and build
time. embreex calls rtcIntersect1 in a loop on the calling thread, so its queries run on one
thread whatever the core count (its build uses TBB's worker threads: measured both pinned
and unpinned). scanray's times are the ones it prints itself (I/O excluded).

Timing, fair to both sides: Embree's time is its cheapest query that still finds the
closest hit (`query="INTERSECT"`, which returns only primID; `output=1` builds six output
arrays and costs up to 30% more per ray, so its results are taken from a separate, untimed
call) or `query="OCCLUDED"`; it includes embreex's per-ray Python-to-C loop, which cannot
be avoided through embreex. scanray's time is the library's batch call inside `scanray
rays` (rays already in memory, hits not yet formatted). The repetitions of the two engines
are interleaved (Embree, scanray, Embree, ...) so that load changes on a shared machine hit
both alike; the best of REPEATS is kept for each. The load average is printed at the start
and the end of the run.
"""
import importlib
import os
import re
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(os.path.dirname(ROOT), "shared", "data", "meshes")
if not os.path.isdir(DATA):
    DATA = "/work/shared/data/meshes"
MESHES = [
    ("bunny", os.path.join(DATA, "stanford-bunny", "bun_zipper.ply")),
    ("armadillo", os.path.join(DATA, "armadillo", "Armadillo.ply")),
]
SEED = 20131213
REPEATS = 3


def ensure(pkgs):
    missing = []
    for mod, pip_name in pkgs:
        try:
            importlib.import_module(mod)
        except ImportError:
            missing.append(pip_name)
    if missing:
        print(f"installing {' '.join(missing)} with pip ...", file=sys.stderr)
        subprocess.check_call([sys.executable, "-m", "pip", "install", "--quiet", *missing])


ensure([("numpy", "numpy"), ("trimesh", "trimesh"), ("embreex", "embreex")])
import numpy as np  # noqa: E402
import trimesh  # noqa: E402
from embreex import mesh_construction, rtcore_scene  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from rays import incoherent_rays, normalize, primary_rays  # noqa: E402

ALL_CPUS = sorted(os.sched_getaffinity(0))


def build_scanray():
    if os.environ.get("SCANRAY_BIN"):  # a prebuilt release binary
        return os.environ["SCANRAY_BIN"]
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "scanray"], cwd=ROOT)
    return os.path.join(target, "release", "scanray")


def shadow_rays(o, d, hits, verts, faces, lo, hi):
    c = (lo + hi) / 2
    r = np.linalg.norm(hi - lo) / 2
    light = c + np.array([1.5, 2.0, 1.0]) * r
    m = hits["primID"] >= 0
    p = o[m].astype(np.float64) + d[m] * hits["tfar"][m, None]
    tri = verts[faces[hits["primID"][m]]].astype(np.float64)
    n = normalize(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]))
    to_light = light - p
    n *= np.sign(np.sum(n * to_light, axis=1))[:, None]
    so = p + n * (1e-4 * r)
    return so.astype(np.float32), (light - so).astype(np.float32)


def embree_build(verts, faces):
    t0 = time.perf_counter()
    scene = rtcore_scene.EmbreeScene()
    mesh_construction.TriangleMesh(scene, verts, faces)
    scene.run(np.zeros((1, 3), np.float32), np.ones((1, 3), np.float32))  # commits (builds)
    return scene, time.perf_counter() - t0


def embree_time(scene, o, d, occluded):
    """Seconds for one timed Embree query over all rays (the cheapest closest-hit query)."""
    t0 = time.perf_counter()
    scene.run(o, d, query="OCCLUDED" if occluded else "INTERSECT")
    return time.perf_counter() - t0


def embree_results(scene, o, d, occluded):
    """Embree's full answers (untimed): occlusion flags, or tfar/primID/u/v."""
    return scene.run(o, d, query="OCCLUDED") if occluded else scene.run(o, d, output=1)


def scanray_cmd(exe, mesh, o, d, occluded, threads, tmp):
    rays = os.path.join(tmp, "rays.npy")
    out = os.path.join(tmp, "hits.npy")
    np.save(rays, np.concatenate([o, d], axis=1).astype(np.float32))
    cmd = [exe, "rays", "--mesh", mesh, "--rays", rays, "--out", out, "--threads", str(threads)]
    if occluded:
        cmd.append("--occluded")
    if threads == 1:
        cmd = ["taskset", "-c", str(ALL_CPUS[0])] + cmd
    return cmd, out


def scanray_once(cmd, out):
    """One `scanray rays` run: (hits array, build seconds, intersect seconds)."""
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"scanray failed: {p.stderr.strip()}")
    b = float(re.search(r"build: ([0-9.]+) ms", p.stderr).group(1)) / 1e3
    i = float(re.search(r"intersect: ([0-9.]+) ms", p.stderr).group(1)) / 1e3
    return np.load(out), b, i


def scanray_run(exe, mesh, o, d, occluded, threads, tmp):
    cmd, out = scanray_cmd(exe, mesh, o, d, occluded, threads, tmp)
    best_i, best_b, res = float("inf"), float("inf"), None
    for _ in range(REPEATS):
        res, b, i = scanray_once(cmd, out)
        best_b, best_i = min(best_b, b), min(best_i, i)
    return res, best_b, best_i


def race(exe, mesh, scene, o, d, occluded, tmp):
    """Interleaved single-thread repetitions: Embree (pinned in-process) then scanray
    (taskset), REPEATS times. Returns (embree best s, scanray hits, build best s, best s)."""
    cmd, out = scanray_cmd(exe, mesh, o, d, occluded, 1, tmp)
    best_e = best_s = best_b = float("inf")
    res = None
    for _ in range(REPEATS):
        os.sched_setaffinity(0, {ALL_CPUS[0]})
        best_e = min(best_e, embree_time(scene, o, d, occluded))
        os.sched_setaffinity(0, set(ALL_CPUS))
        res, b, i = scanray_once(cmd, out)
        best_b, best_s = min(best_b, b), min(best_s, i)
    return best_e, res, best_b, best_s


def compare(eh, sh):
    e_hit = eh["primID"] >= 0
    s_hit = np.isfinite(sh[:, 0])
    agree = np.mean(e_hit == s_hit)
    both = e_hit & s_hit
    rel = np.abs(eh["tfar"][both] - sh[both, 0]) / np.maximum(np.abs(eh["tfar"][both]), 1e-30)
    prim = np.mean(eh["primID"][both] == sh[both, 1].astype(np.int64)) if both.any() else 1.0
    return agree, (rel.max() if rel.size else 0.0), prim, int((e_hit != s_hit).sum())


def main():
    quick = "--quick" in sys.argv
    exe = build_scanray()
    rng = np.random.default_rng(SEED)
    rows, builds = [], []
    print("load average at start: %.2f %.2f %.2f" % os.getloadavg())
    print(f"CPUs available: {len(ALL_CPUS)}; embreex queries are single-threaded (rtcIntersect1 loop)")
    for name, path in MESHES:
        if not os.path.exists(path):
            print(f"skipping {name}: {path} not found")
            continue
        tm = trimesh.load(path, process=False)
        verts = np.asarray(tm.vertices, dtype=np.float32)
        faces = np.asarray(tm.faces, dtype=np.int32)
        lo, hi = verts.min(axis=0).astype(np.float64), verts.max(axis=0).astype(np.float64)
        # Best of REPEATS builds for Embree too (scanray's build time is its best run).
        os.sched_setaffinity(0, {ALL_CPUS[0]})
        builds1 = [embree_build(verts, faces) for _ in range(REPEATS)]
        scene1, eb1 = builds1[-1][0], min(t for _, t in builds1)
        del builds1[:-1]
        os.sched_setaffinity(0, set(ALL_CPUS))
        eball = min(embree_build(verts, faces)[1] for _ in range(REPEATS))
        po, pd = primary_rays(lo, hi)
        io_, id_ = incoherent_rays(lo, hi, rng, 100_000 if quick else 1_000_000)
        with tempfile.TemporaryDirectory() as tmp:
            os.sched_setaffinity(0, {ALL_CPUS[0]})
            e_prim = embree_results(scene1, po, pd, False)
            so, sd = shadow_rays(po, pd, e_prim, verts, faces, lo, hi)
            os.sched_setaffinity(0, set(ALL_CPUS))
            sb1 = sball = None
            for kind, o, d, occ in [("primary", po, pd, False), ("incoherent", io_, id_, False),
                                    ("shadow", so, sd, True)]:
                os.sched_setaffinity(0, {ALL_CPUS[0]})
                eh = embree_results(scene1, o, d, occ)
                os.sched_setaffinity(0, set(ALL_CPUS))
                et, sh1, b1, st1 = race(exe, path, scene1, o, d, occ, tmp)
                shn, bn, stn = scanray_run(exe, path, o, d, occ, len(ALL_CPUS), tmp)
                sb1 = b1 if sb1 is None else min(sb1, b1)
                sball = bn if sball is None else min(sball, bn)
                assert np.array_equal(sh1, shn, equal_nan=True), "thread count changed results"
                if occ:
                    e_occ = eh >= 0
                    s_occ = sh1[:, 0] > 0.5
                    agree, rel, prim, dis = np.mean(e_occ == s_occ), float("nan"), float("nan"), int((e_occ != s_occ).sum())
                else:
                    agree, rel, prim, dis = compare(eh, sh1)
                n = len(o)
                rows.append((name, kind, n, n / et / 1e6, n / st1 / 1e6, n / stn / 1e6, agree, dis, rel, prim))
        builds.append((name, len(faces), eb1 * 1e3, eball * 1e3, sb1 * 1e3, sball * 1e3))

    print()
    print("| mesh | rays | count | Embree 1T Mrays/s | scanray 1T Mrays/s | ratio 1T | scanray all-T Mrays/s "
          "| hit/miss agreement | disagreeing rays | max rel abs(dt) | same prim |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
    for name, kind, n, e, s1, sn, agree, dis, rel, prim in rows:
        rel_s = "–" if np.isnan(rel) else f"{rel:.2e}"
        prim_s = "–" if np.isnan(prim) else f"{100 * prim:.3f}%"
        print(f"| {name} | {kind} | {n} | {e:.2f} | {s1:.2f} | {s1 / e:.2f} | {sn:.2f} | {100 * agree:.4f}% "
              f"| {dis} | {rel_s} | {prim_s} |")
    print()
    print("| mesh | triangles | Embree build 1T ms | Embree build all-T ms | scanray build 1T ms "
          "| scanray build all-T ms | scanray/Embree 1T |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, nt, e1, en, s1, sn in builds:
        print(f"| {name} | {nt} | {e1:.1f} | {en:.1f} | {s1:.1f} | {sn:.1f} | {s1 / e1:.2f} |")
    print()
    print("load average at end: %.2f %.2f %.2f" % os.getloadavg())
    print("Embree timed with query=INTERSECT / OCCLUDED; repetitions interleaved, best of", REPEATS)
    ok = all(r[6] >= 0.9999 and (np.isnan(r[8]) or r[8] <= 1e-4) for r in rows)
    print()
    print("agreement >= 99.99% and max rel dt <= 1e-4:", "PASS" if ok else "FAIL")
    if not quick:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import results
        results.save("embree", "python3 bench/vs_embree.py", {
            "rays": [dict(mesh=name, rays=kind, count=n, embree_1t=e, scanray_1t=s1, scanray_all=sn,
                          agreement=agree, disagreeing=dis,
                          max_rel_dt=None if np.isnan(rel) else float(rel))
                     for name, kind, n, e, s1, sn, agree, dis, rel, prim in rows],
            "builds": [dict(mesh=name, triangles=nt, embree_1t_ms=e1, embree_all_ms=en,
                            scanray_1t_ms=s1, scanray_all_ms=sn)
                       for name, nt, e1, en, s1, sn in builds],
            "pass": bool(ok)})
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
