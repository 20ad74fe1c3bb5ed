#!/usr/bin/env python3
"""scanray's Python package vs the Python libraries people draw with, in one process.

    .venv/bin/python bench/vs_python.py [--quick] [--section NAME ...]

Run after `./test` (which builds and installs `scanray` into .venv); the peers are
scikit-image and Pillow (python/requirements-test.txt) and, when installed, skia-python
and blend2d-py (`pip install skia-python blend2d-py`; missing ones are left out of the
table with a note).

Every section is a list of cases; a case maps contender names to zero-argument callables
that do the same drawing work (inputs are built once, outside the timing). Each callable
is timed with timeit's autorange, best of REPEATS, contenders interleaved so that load
changes on a shared machine hit all alike. The table gives microseconds per call and, for
each peer, its time divided by scanray's (above 1: scanray is faster).

Sections:
  draw  scanray.draw vs skimage.draw: line, polygon, disk, circle_perimeter, line_aa.
  fill  scanray.Canvas.fill_polygon vs Pillow ImageDraw.polygon, skia-python, blend2d-py
        on canvases of 8^2, 64^2 and 256^2 (a 12-vertex star scaled to the canvas;
        scanray and skia/blend2d antialiased, Pillow and scanray aa="none" aliased).
Other sections add themselves to SECTIONS (a name -> function returning cases).
"""

import argparse
import sys
import timeit

import numpy as np

REPEATS = 5


def _best(fn, repeats):
    t = timeit.Timer(fn)
    n, _ = t.autorange()
    return min(t.repeat(repeat=repeats, number=n)) / n


def draw_cases():
    import scanray.draw as sd

    try:
        import skimage.draw as kd
    except ImportError:
        print("note: scikit-image is not installed; the draw section has scanray only")
        kd = None
    rng = np.random.default_rng(1)
    poly_r = rng.uniform(0, 255, 10)
    poly_c = rng.uniform(0, 255, 10)
    cases = []

    def case(name, ours, theirs):
        c = {"scanray": ours}
        if kd is not None:
            c["skimage"] = theirs
        cases.append((name, c))

    case("line 300 px", lambda: sd.line(0, 0, 200, 300), lambda: kd.line(0, 0, 200, 300))
    case("line 3000 px", lambda: sd.line(0, 0, 2000, 3000), lambda: kd.line(0, 0, 2000, 3000))
    case(
        "polygon 10 vertices, 256^2",
        lambda: sd.polygon(poly_r, poly_c, (256, 256)),
        lambda: kd.polygon(poly_r, poly_c, (256, 256)),
    )
    case(
        "disk r=50",
        lambda: sd.disk((128, 128), 50, shape=(256, 256)),
        lambda: kd.disk((128, 128), 50, shape=(256, 256)),
    )
    case(
        "circle_perimeter r=100",
        lambda: sd.circle_perimeter(128, 128, 100),
        lambda: kd.circle_perimeter(128, 128, 100),
    )
    case("line_aa 300 px", lambda: sd.line_aa(0, 0, 200, 300), lambda: kd.line_aa(0, 0, 200, 300))
    case(
        "polygon_perimeter 10 vertices",
        lambda: sd.polygon_perimeter(poly_r, poly_c, (256, 256)),
        lambda: kd.polygon_perimeter(poly_r, poly_c, (256, 256)),
    )
    return cases


def _star(size, k=12):
    """A 12-vertex star filling most of a size x size canvas, as (x, y) points."""
    ang = np.arange(2 * k) * np.pi / k
    rad = np.where(np.arange(2 * k) % 2 == 0, 0.48, 0.22) * size
    c = size / 2
    return np.stack([c + rad * np.cos(ang), c + rad * np.sin(ang)], axis=1)


def fill_cases():
    import scanray

    peers = {}
    try:
        from PIL import Image, ImageDraw

        peers["pillow"] = (Image, ImageDraw)
    except ImportError:
        print("note: Pillow is not installed")
    try:
        import skia

        peers["skia"] = skia
    except ImportError:
        print("note: skia-python is not installed (pip install skia-python)")
    try:
        import blend2d

        peers["blend2d"] = blend2d
    except ImportError:
        print("note: blend2d-py is not installed (pip install blend2d-py)")
    cases = []
    for size in (8, 64, 256):
        pts = _star(size)
        # scanray's pixel centres are at integers; the peers' at +1/2. Shift so that all
        # draw the same shape on the same pixels.
        pts_sr = pts - 0.5
        tup = [tuple(p) for p in pts.tolist()]
        cv = scanray.Canvas(size, size)
        aa = {"scanray": lambda cv=cv, p=pts_sr: cv.fill_polygon(p, (200, 30, 30, 255))}
        al = {"scanray": lambda cv=cv, p=pts_sr: cv.fill_polygon(p, (200, 30, 30, 255), aa="none")}
        if "pillow" in peers:
            Image, ImageDraw = peers["pillow"]
            im = Image.new("RGBA", (size, size))
            dr = ImageDraw.Draw(im)
            al["pillow"] = lambda dr=dr, t=tup: dr.polygon(t, fill=(200, 30, 30, 255))
        if "skia" in peers:
            skia = peers["skia"]
            surf = skia.Surface(size, size)
            canvas = surf.getCanvas()
            path = skia.Path()
            path.moveTo(*tup[0])
            for p in tup[1:]:
                path.lineTo(*p)
            path.close()
            paint = skia.Paint(AntiAlias=True, Color=skia.ColorSetARGB(255, 200, 30, 30))
            aa["skia"] = lambda c=canvas, p=path, q=paint: c.drawPath(p, q)
            paint_al = skia.Paint(AntiAlias=False, Color=skia.ColorSetARGB(255, 200, 30, 30))
            al["skia"] = lambda c=canvas, p=path, q=paint_al: c.drawPath(p, q)
        if "blend2d" in peers:
            b2 = peers["blend2d"]
            img = b2.Image(size, size)
            ctx = b2.Context(img)
            bpath = b2.Path()
            bpath.move_to(*tup[0])
            for p in tup[1:]:
                bpath.line_to(*p)
            bpath.close()
            ctx.set_fill_style_rgba(200, 30, 30, 255)
            aa["blend2d"] = lambda c=ctx, p=bpath: c.fill_path(p)
        cases.append((f"fill star {size}^2, antialiased", aa))
        cases.append((f"fill star {size}^2, aliased", al))
    return cases


SECTIONS = {"draw": draw_cases, "fill": fill_cases}


def rays_cases():
    """scanray.Mesh and scanray.ray vs embreex and trimesh: bench/vs_python_rays.py's cases."""
    import os

    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    from vs_python_rays import rays_cases as cases

    return cases()


SECTIONS["rays"] = rays_cases


def run(sections, repeats):
    rows = []
    for name in sections:
        for case, contenders in SECTIONS[name]():
            times = {k: [] for k in contenders}
            for _ in range(repeats):
                for k, fn in contenders.items():
                    times[k].append(_best(fn, 1))
            rows.append((name, case, {k: min(v) for k, v in times.items()}))
    peers = sorted({k for _, _, t in rows for k in t if k != "scanray"})
    head = f"{'section':8} {'case':34} {'scanray us':>11}"
    for p in peers:
        head += f" {p + ' us':>12} {p + '/sr':>10}"
    print(head)
    print("-" * len(head))
    for sec, case, t in rows:
        line = f"{sec:8} {case:34} {t['scanray'] * 1e6:11.2f}"
        for p in peers:
            if p in t:
                line += f" {t[p] * 1e6:12.2f} {t[p] / t['scanray']:9.1f}x"
            else:
                line += f" {'-':>12} {'-':>10}"
        print(line)
    return rows


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="2 repeats instead of 5")
    ap.add_argument("--section", action="append", choices=sorted(SECTIONS))
    args = ap.parse_args()
    rows = run(args.section or list(SECTIONS), 2 if args.quick else REPEATS)
    if not args.quick and not args.section:
        import os

        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import results

        results.save("python", ".venv/bin/python bench/vs_python.py", {"rows": [
            dict(section=sec, case=case, scanray_ns=t["scanray"] * 1e9, peer=p,
                 peer_ns=t[p] * 1e9, headline=(sec == "draw" and p == "skimage"))
            for sec, case, t in rows for p in sorted(t) if p != "scanray"]})


if __name__ == "__main__":
    sys.exit(main())
