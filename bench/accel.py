#!/usr/bin/env python3
"""Run the ray-query criterion bench (scanray's triangle BVH beside tinybvh and obvhs in the
same groups) and keep its medians in bench/results/accel.json.

    python3 bench/accel.py

The bench is built with `-C target-cpu=native` in its own target directory (target-native/),
because tinybvh-rs offers tinybvh's 8-wide traversal only to builds with AVX2 enabled at
compile time; tinybvh's C++ is always compiled with -march=native. The mesh is the full
Stanford bunny from the shared data directory when present (else the repository's small
one; the bench says which). The command is printed and stored with the results;
`report.py` makes the table.
"""
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import raster  # noqa: E402
import results  # noqa: E402

COMMAND = ('RUSTFLAGS="-C target-cpu=native" CARGO_TARGET_DIR=target-native '
           "cargo bench -p scanray-trace --bench accel -- --noplot --warm-up-time 1 "
           "--measurement-time 3")


def main():
    print(COMMAND, flush=True)
    home = os.path.join(ROOT, "target-native", "criterion")
    shutil.rmtree(home, ignore_errors=True)  # no stale medians of renamed benchmarks
    subprocess.check_call(COMMAND, shell=True, cwd=ROOT, env=dict(os.environ, CRITERION_HOME=home))
    groups = {g: t for g, t in raster.collect(home).items() if g.startswith("accel/")}
    results.save("accel", COMMAND, {"groups": groups})


if __name__ == "__main__":
    main()
