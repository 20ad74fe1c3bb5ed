#!/usr/bin/env python3
"""Write the seeded pathological fill inputs of the raster docs and time `scanray draw` on them.

    python3 bench/hostile_fill.py OUT_DIR [--time]

OUT_DIR gets
  scribble10000.svg  a 10 000-point random self-crossing polygon filling a 512² canvas
                     (non-zero), the `scribble` criterion group's shape as an SVG;
  stroke100000.svg   a 100 000-point random polyline in the same box, stroke-width 3,
                     round joins: about 66 000 outline edges cross every scanline.
With --time it runs `target/release/scanray draw FILE -o OUT.png --aa MODE --quiet` for
each file and mode (none, ssaa4, exact) and prints the wall-clock seconds of each run.
"""
import os
import random
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
HEAD = '<svg xmlns="http://www.w3.org/2000/svg" width="512" height="512">'


def points(rng, n):
    return " ".join(f"{rng.uniform(0, 512):.3f},{rng.uniform(0, 512):.3f}" for _ in range(n))


def write(out_dir):
    rng = random.Random(16)
    files = {
        "scribble10000.svg": f'{HEAD}<polygon points="{points(rng, 10_000)}"/></svg>',
        "stroke100000.svg": (
            f'{HEAD}<polyline points="{points(rng, 100_000)}" fill="none" stroke="black" '
            'stroke-width="3" stroke-linejoin="round"/></svg>'
        ),
    }
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for name, text in files.items():
        path = os.path.join(out_dir, name)
        with open(path, "w") as f:
            f.write(text)
        paths.append(path)
    return paths


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    paths = write(sys.argv[1])
    if "--time" not in sys.argv:
        return
    binary = os.path.join(ROOT, "target", "release", "scanray")
    for path in paths:
        for mode in ("none", "ssaa4", "exact"):
            out = os.path.splitext(path)[0] + f"-{mode}.png"
            cmd = [binary, "draw", path, "-o", out, "--aa", mode, "--quiet"]
            t = time.perf_counter()
            rc = subprocess.run(cmd).returncode
            print(f"{os.path.basename(path)} --aa {mode}: {time.perf_counter() - t:.2f} s (rc {rc})",
                  flush=True)


if __name__ == "__main__":
    main()
