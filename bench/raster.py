#!/usr/bin/env python3
"""Run the raster criterion benches (scanray beside tiny-skia, vello_cpu and embedded-graphics
in the same groups) and keep their medians in bench/results/raster.json.

    python3 bench/raster.py [--quick]

The command it runs is printed and stored with the results; `report.py` makes the tables.
"""
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import results  # noqa: E402

COMMAND = ("cargo bench -p scanray-raster --bench lines_circles --bench fill -- "
           "--noplot --warm-up-time 0.5 --measurement-time {m}")


def collect(criterion_dir):
    """Median time (ns) of every benchmark criterion left under target/criterion."""
    out = {}
    for dirpath, _, files in os.walk(criterion_dir):
        if os.path.basename(dirpath) != "new" or "benchmark.json" not in files:
            continue
        with open(os.path.join(dirpath, "benchmark.json")) as f:
            meta = json.load(f)
        with open(os.path.join(dirpath, "estimates.json")) as f:
            est = json.load(f)
        group = meta["group_id"]
        name = meta["function_id"] or ""
        if meta.get("value_str"):
            name = f"{name}/{meta['value_str']}" if name else meta["value_str"]
        out.setdefault(group, {})[name] = est["median"]["point_estimate"]
    return out


def main():
    quick = "--quick" in sys.argv
    cmd = COMMAND.format(m="0.5" if quick else "1.5")
    print(cmd, flush=True)
    # Criterion writes where CRITERION_HOME says; without it, where `cargo metadata` puts the
    # target directory, which some cargo set-ups resolve per package instead.
    home = os.path.join(ROOT, "target", "criterion")
    subprocess.check_call(cmd, shell=True, cwd=ROOT, env=dict(os.environ, CRITERION_HOME=home))
    groups = collect(home)
    if not quick:
        results.save("raster", cmd, {"groups": groups})


if __name__ == "__main__":
    main()
