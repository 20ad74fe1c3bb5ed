"""The seeded ray sets every ray benchmark uses (vs_embree.py, vs_python_rays.py), so each
peer gets the same float32 rays: 640x480 pinhole camera rays framing a mesh's box, and
incoherent rays from its bounding sphere toward uniform points inside the box."""
import numpy as np


def normalize(v):
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def primary_rays(lo, hi, w=640, h=480, fov=40.0):
    c = (lo + hi) / 2
    r = np.linalg.norm(hi - lo) / 2
    dist = r / np.sin(np.radians(fov) / 2) * 0.9
    eye = c + np.array([0.0, 0.0, dist])
    half_h = np.tan(np.radians(fov) / 2)
    half_w = half_h * w / h
    ys, xs = np.mgrid[0:h, 0:w]
    px = (2 * (xs + 0.5) / w - 1) * half_w
    py = (1 - 2 * (ys + 0.5) / h) * half_h
    d = np.stack([px.ravel(), py.ravel(), -np.ones(w * h)], axis=1)
    o = np.broadcast_to(eye, d.shape)
    return np.ascontiguousarray(o, dtype=np.float32), normalize(d).astype(np.float32)


def incoherent_rays(lo, hi, rng, n=1_000_000):
    c = (lo + hi) / 2
    r = np.linalg.norm(hi - lo) / 2
    o = c + r * normalize(rng.normal(size=(n, 3)))
    target = lo + (hi - lo) * rng.random((n, 3))
    return o.astype(np.float32), normalize(target - o).astype(np.float32)
