#!/usr/bin/env python3
"""scanray vs resvg 0.48 on the copied half of resvg's test suite, as whole processes and in
one process.

    python3 bench/vs_resvg.py [--repeats N] [--resvg PATH] [--no-in-process]

Needs the release CLI (`cargo build --release`) and the resvg CLI
(`cargo install resvg --version 0.48.1 --locked`; found on PATH or in ~/.cargo/bin).
Every test SVG under crates/svg/tests/data/resvg-suite/tests is rendered by both programs
at its reference PNG's width, with the suite's fonts (and no system fonts) and file reads
under the suite's folder, to a PNG in a temporary folder: the same work a user's
`scanray draw in.svg -o out.png --width W` does, start-up, parsing, rendering and PNG
encoding included. The two programs alternate file by file, so load changes hit both
alike; each file's time is the best of --repeats runs. Files that either program
rejects (exit status not 0) are left out of both totals and counted.

In-process, `cargo bench -p scanray-svg --bench vs_resvg` (crates/svg/benches/vs_resvg.rs)
parses and renders every file with both libraries (scanray's `render_svg`; usvg's
`Tree::from_data` and `resvg::render`) to pixels, without PNG encoding, alternating file by
file, best of 3.

Results go to bench/results/resvg.json (totals per area and overall); `python3
bench/report.py` turns them into the table in docs/performance.md.
"""
import argparse
import collections
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SUITE = os.path.join(ROOT, "crates/svg/tests/data/resvg-suite")
sys.path.insert(0, HERE)


def png_width(path):
    with open(path, "rb") as f:
        head = f.read(24)
    return struct.unpack(">I", head[16:20])[0]


def find_resvg(given):
    if given:
        return given
    found = shutil.which("resvg")
    if found:
        return found
    home = os.path.expanduser("~/.cargo/bin/resvg")
    return home if os.path.exists(home) else None


def timed(cmd):
    t0 = time.perf_counter()
    r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0, r.returncode


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--resvg")
    ap.add_argument("--no-in-process", action="store_true")
    args = ap.parse_args()
    scanray = os.path.join(ROOT, "target/release/scanray")
    if not os.path.exists(scanray):
        sys.exit("bench/vs_resvg.py: build the CLI first: cargo build --release")
    resvg = find_resvg(args.resvg)
    if resvg is None:
        sys.exit("bench/vs_resvg.py: resvg not found: cargo install resvg --version 0.48.1 --locked")
    version = subprocess.run([resvg, "--version"], capture_output=True, text=True).stdout.strip()
    tests = os.path.join(SUITE, "tests")
    fonts = os.path.join(SUITE, "fonts")
    files = []
    for d, _, names in os.walk(tests):
        for n in sorted(names):
            if n.endswith(".svg") and os.path.exists(os.path.join(d, n[:-4] + ".png")):
                files.append(os.path.join(d, n))
    files.sort()
    per_area = collections.defaultdict(lambda: [0, 0.0, 0.0])
    rejected = {"scanray": 0, "resvg": 0}
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "out.png")
        for k, svg in enumerate(files):
            w = str(png_width(svg[:-4] + ".png"))
            ours = [scanray, "draw", svg, "-o", out, "--width", w, "--quiet",
                    "--font-dir", fonts, "--resources-dir", SUITE]
            theirs = [resvg, svg, out, "-w", w, "--skip-system-fonts", "--use-fonts-dir", fonts,
                      "--resources-dir", SUITE]
            best = {"scanray": float("inf"), "resvg": float("inf")}
            ok = {"scanray": True, "resvg": True}
            for _ in range(args.repeats):
                for name, cmd in (("scanray", ours), ("resvg", theirs)):
                    t, rc = timed(cmd)
                    ok[name] &= rc == 0
                    best[name] = min(best[name], t)
            for name in ok:
                if not ok[name]:
                    rejected[name] += 1
            if not all(ok.values()):
                continue
            area = os.path.relpath(svg, tests).split(os.sep)[0]
            a = per_area[area]
            a[0] += 1
            a[1] += best["scanray"]
            a[2] += best["resvg"]
            if (k + 1) % 100 == 0:
                print(f"{k + 1}/{len(files)} files", flush=True)
    rows = [{"area": area, "files": n, "scanray_s": s, "resvg_s": r}
            for area, (n, s, r) in sorted(per_area.items())]
    total = {"files": sum(r["files"] for r in rows),
             "scanray_s": sum(r["scanray_s"] for r in rows),
             "resvg_s": sum(r["resvg_s"] for r in rows)}
    print(f"{'area':16} {'files':>5} {'scanray s':>10} {'resvg s':>10} {'resvg/scanray':>14}")
    for r in rows + [{"area": "total", **total}]:
        print(f"{r['area']:16} {r['files']:5} {r['scanray_s']:10.3f} {r['resvg_s']:10.3f} "
              f"{r['resvg_s'] / r['scanray_s']:13.2f}x")
    print(f"rejected (left out of both totals): scanray {rejected['scanray']}, "
          f"resvg {rejected['resvg']}")
    in_process = None
    if not args.no_in_process:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "in_process.json")
            subprocess.check_call(["cargo", "bench", "-p", "scanray-svg", "--bench", "vs_resvg",
                                   "--", "--json", out], cwd=ROOT)
            with open(out) as f:
                in_process = json.load(f)
    import results

    results.save("resvg", "python3 bench/vs_resvg.py", {
        "resvg_version": version, "repeats": args.repeats, "rows": rows, "total": total,
        "rejected": rejected, "in_process": in_process})


if __name__ == "__main__":
    main()
