#!/usr/bin/env python3
"""Write the performance tables of docs/performance.md and README.md from the last runs.

    python3 bench/report.py          # rewrite both files from bench/results/*.json
    python3 bench/report.py --check  # exit 1 if either file differs from what it would write

Each benchmark script (raster.py, vs_povray.py, vs_embree.py, vs_resvg.py, vs_python.py) leaves one run
in bench/results/<name>.json; this script only formats those numbers, so the tables in the
docs are never typed by hand. In README.md it replaces the lines between
`<!-- perf:begin -->` and `<!-- perf:end -->`, in docs/distributed.md the blocks
`distributed-measured` and `distributed-model` (from distributed.json); docs/performance.md
it writes whole.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
sys.path.insert(0, HERE)
import results  # noqa: E402

# (label, group, scanray id, peers {column: id}) for the raster table.
RASTER_ROWS = [
    ("2000 random lines, 1024² (aliased hairline)", "lines", "scanray",
     {"tiny-skia": "tiny-skia hairline", "embedded-graphics": "embedded-graphics"}),
    ("500 random circles, 1024²", "circles", "scanray",
     {"tiny-skia": "tiny-skia hairline", "embedded-graphics": "embedded-graphics"}),
    ("1000 clipped lines, endpoints at ±1e9", "clipped_lines", "scanray endpoints ±1e9",
     {"tiny-skia": "tiny-skia hairline endpoints ±1e9"}),
]
FILL_CASES = [
    ("rect256", "rect 256²"),
    ("poly10_nz_256", "10-gon NonZero 256²"),
    ("poly10_nz_8", "10-gon NonZero 8²"),
    ("poly40_eo_256", "40-gon EvenOdd 256²"),
    ("stroke10_w5", "stroke, 10-vertex polyline, width 5"),
]


def fmt_time(ns):
    if ns is None:
        return "–"
    if ns >= 1e6:
        return f"{ns / 1e6:.2f} ms"
    if ns >= 1e3:
        return f"{ns / 1e3:.1f} µs"
    return f"{ns:.0f} ns"


def ratio(a, b):
    """How many times faster b is than a (a / b), as a table cell."""
    if a is None or b is None or b <= 0:
        return "–"
    return f"**{a / b:.2f}×**" if a / b >= 1 else f"{a / b:.2f}×"


def machine_line(run):
    m = run["machine"]
    return f"{m['cpu']}, {m['logical_cpus']} logical CPUs"


def raster_rows(run):
    g = run["groups"]
    rows = []
    for label, group, ours, peers in RASTER_ROWS:
        t = g.get(group, {})
        s = t.get(ours)
        rows.append((label, s, {k: t.get(v) for k, v in peers.items()}))
    for aa, gname in [(False, "fill_aliased"), (True, "fill_aa")]:
        t = g.get(gname, {})
        for case, label in FILL_CASES:
            s = t.get(f"scanray/{case}")
            rows.append((("AA " if aa else "aliased ") + label, s,
                         {"tiny-skia": t.get(f"tiny-skia/{case}"),
                          "vello_cpu": t.get(f"vello_cpu/{case}")}))
    return rows


def raster_table(run):
    out = ["| benchmark | scanray | tiny-skia | vello_cpu | embedded-graphics | vs tiny-skia "
           "| vs vello_cpu | vs e-g |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for label, s, peers in raster_rows(run):
        if s is None:
            continue
        ts, vc, eg = (peers.get(k) for k in ("tiny-skia", "vello_cpu", "embedded-graphics"))
        out.append(f"| {label} | {fmt_time(s)} | {fmt_time(ts)} | {fmt_time(vc)} | {fmt_time(eg)} "
                   f"| {ratio(ts, s)} | {ratio(vc, s) if vc else '–'} "
                   f"| {ratio(eg, s) if eg else '–'} |")
    return out


def povray_table(run):
    out = ["| scene | size | threads | POV-Ray wall | scanray wall | wall ratio | CPU-time ratio |",
           "|---|---|---:|---:|---:|---:|---:|"]
    for r in run["rows"]:
        out.append(f"| {r['scene']} | {r['width']}×{r['height']} | {r['threads']} "
                   f"| {r['povray_wall']:.2f} s | {r['scanray_wall']:.2f} s "
                   f"| {ratio(r['povray_wall'], r['scanray_wall'])} "
                   f"| {ratio(r['povray_cpu'], max(r['scanray_cpu'], 1e-9))} |")
    out += ["", "| scene | mean abs. difference (/255) | pixels off by > 8/255 |", "|---|---:|---:|"]
    for name, d in sorted(run["diffs"].items()):
        out.append(f"| {name} | {d['mean']:.2f} | {d['share']:.2f}% |")
    return out


def embree_table(run):
    out = ["| mesh | rays | count | Embree 1T Mrays/s | scanray 1T Mrays/s | ratio | scanray all threads "
           "| hit/miss agreement | max rel. abs(Δt) |",
           "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for r in run["rays"]:
        rel = "–" if r["max_rel_dt"] is None else f"{r['max_rel_dt']:.1e}"
        out.append(f"| {r['mesh']} | {r['rays']} | {r['count']} | {r['embree_1t']:.2f} "
                   f"| {r['scanray_1t']:.2f} | {ratio(r['scanray_1t'], r['embree_1t'])} "
                   f"| {r['scanray_all']:.2f} | {100 * r['agreement']:.4f}% | {rel} |")
    out += ["", "| mesh | triangles | Embree build 1T | scanray build 1T | Embree time / scanray time |",
            "|---|---:|---:|---:|---:|"]
    for b in run["builds"]:
        out.append(f"| {b['mesh']} | {b['triangles']} | {b['embree_1t_ms']:.1f} ms "
                   f"| {b['scanray_1t_ms']:.1f} ms | {ratio(b['embree_1t_ms'], b['scanray_1t_ms'])} |")
    return out


def accel_table(run):
    out = ["| mesh / rays | scanray batch | scanray one ray at a time | tinybvh BVH8_CPU (SAH) "
           "| tinybvh BVH8_CPU (HQ) | obvhs CWBVH | vs best tinybvh | vs obvhs |",
           "|---|---:|---:|---:|---:|---:|---:|---:|"]
    for group, t in sorted(run["groups"].items(), reverse=True):
        s = t.get("batch")
        if s is None:
            continue
        tiny = [t[k] for k in ("tinybvh BVH8_CPU SAH", "tinybvh BVH8_CPU HQ") if k in t]
        ob = t.get("obvhs CWBVH")
        out.append(f"| {group.removeprefix('accel/')} | {fmt_time(s)} | {fmt_time(t.get('one_ray'))} "
                   f"| {fmt_time(t.get('tinybvh BVH8_CPU SAH'))} "
                   f"| {fmt_time(t.get('tinybvh BVH8_CPU HQ'))} | {fmt_time(ob)} "
                   f"| {ratio(min(tiny), s) if tiny else '–'} | {ratio(ob, s)} |")
    return out


def python_table(run):
    out = ["| section | case | scanray | peer | peer time | ratio (peer / scanray) |",
           "|---|---|---:|---|---:|---:|"]
    for r in run["rows"]:
        out.append(f"| {r['section']} | {r['case']} | {fmt_time(r['scanray_ns'])} | {r['peer']} "
                   f"| {fmt_time(r['peer_ns'])} | {ratio(r['peer_ns'], r['scanray_ns'])} |")
    return out


def resvg_table(run):
    out = ["| area | files | scanray | resvg | ratio (resvg / scanray) |",
           "|---|---:|---:|---:|---:|"]
    for r in run["rows"] + [{"area": "**all**", **run["total"]}]:
        out.append(f"| {r['area']} | {r['files']} | {r['scanray_s']:.2f} s | {r['resvg_s']:.2f} s "
                   f"| {ratio(r['resvg_s'], r['scanray_s'])} |")
    rej = run["rejected"]
    out += ["", f"Left out of both totals: files rejected by scanray ({rej['scanray']}) or by "
            f"resvg ({rej['resvg']}). Peer: {run['resvg_version'] or 'resvg'}."]
    ip = run.get("in_process")
    if ip:
        out += ["", f"In one process (parse and render to pixels, no PNG encoding, best of "
                f"{ip['repeats']}; `cargo bench -p scanray-svg --bench vs_resvg`):", "",
                "| area | files | scanray | resvg | ratio (resvg / scanray) |",
                "|---|---:|---:|---:|---:|"]
        for r in ip["rows"] + [{"area": "**all**", **ip["total"]}]:
            out.append(f"| {r['area']} | {r['files']} | {r['scanray_s']:.2f} s "
                       f"| {r['resvg_s']:.2f} s | {ratio(r['resvg_s'], r['scanray_s'])} |")
        rej = ip["rejected"]
        out += ["", f"Left out: files rejected by scanray ({rej['scanray']}) or by resvg "
                f"({rej['resvg']})."]
    return out


SECTIONS = [
    ("raster", "2D rasterization against tiny-skia, vello_cpu and embedded-graphics",
     "Criterion, every contender in the same group and run; times are medians. Ratio = peer "
     "time / scanray time (> 1: scanray is faster). AA rows compare scanray's exact-area "
     "coverage with tiny-skia's 4×4 supersampling and vello_cpu's sparse-strip coverage "
     "(one vello_cpu fill is reset, fill, flush and render, single-threaded, u8 pipeline); "
     "aliased fills go through each library's path fill (vello_cpu's is its coverage "
     "threshold, which costs what its AA costs).", "python3 bench/raster.py", raster_table),
    ("povray", "Ray tracing against POV-Ray 3.7",
     "Each `examples/scenes/*.toml` converted to POV-Ray SDL and rendered by both programs; "
     "whole-process times (POV-Ray `+WTn`, `scanray --threads n`). Ratio = POV-Ray time / "
     "scanray time. The images are compared on 8-bit sRGB at the first size.",
     "python3 bench/vs_povray.py", povray_table),
    ("embree", "Ray queries against Embree",
     "The same float32 rays through embreex (`INTERSECT` / `OCCLUDED`) and `scanray rays`, "
     "both pinned to one CPU for the single-thread columns; scanray's time is its batch call "
     "(I/O excluded), repetitions interleaved, best of three. Ratio = scanray Mrays/s / "
     "Embree Mrays/s.", "python3 bench/vs_embree.py", embree_table),
    ("accel", "Ray queries against tinybvh and obvhs (Rust, in process)",
     "Criterion, one thread, the same float32 rays on the Stanford bunny (69 451 triangles; "
     "320×240 camera rays and 100 000 incoherent rays), every contender in the same group; "
     "each peer's hits are checked against scanray's before timing. tinybvh (C++ through "
     "tinybvh-rs) on its 8-wide AVX2 layout from its binned-SAH and its spatial-split "
     "builds, obvhs on its compressed 8-wide BVH from its best build preset, both one ray "
     "per call; scanray's batch call and its one-ray call. Ratio = peer time / scanray batch "
     "time.", "python3 bench/accel.py", accel_table),
    ("resvg", "SVG files against resvg",
     "Every SVG of the copied half of resvg's test suite rendered to PNG at its reference "
     "width by `scanray draw` and by the resvg 0.48 CLI, whole processes alternating file by "
     "file, each file's time the best of two runs. Ratio = resvg time / scanray time.",
     "python3 bench/vs_resvg.py", resvg_table),
    ("python", "From Python: scikit-image, Pillow, skia-python, embreex",
     "Every contender in one Python process on identical geometry. Ratio = peer time / "
     "scanray time.", "python3 bench/vs_python.py", python_table),
]


def performance_md():
    out = ["# Performance", "",
           "Every table on this page is written by `python3 bench/report.py` from the last run "
           "of each benchmark script (kept in `bench/results/`); run a script, then the report, "
           "to refresh a table.", "",
           "Peers always run in the same process or criterion group as scanray, one after the "
           "other, so the **ratio** is the figure to read: on a shared virtual machine absolute "
           "times move by up to 2× within minutes, and a ratio by 10-30% between runs. Thread "
           "scaling cannot be judged on such a machine; the single-thread columns are the "
           "comparison.", ""]
    for name, title, how, cmd, table in SECTIONS:
        run = results.load(name)
        out += [f"## {title}", "", how, "", "```sh", run["command"] if run else cmd, "```", ""]
        if run is None:
            out += ["Not run yet: no `bench/results/%s.json`." % name, ""]
            continue
        out += [f"Machine: {machine_line(run)}.", ""] + table(run) + [""]
    return "\n".join(out)


def readme_row(what, r, cmd):
    """One row; `r` is a ratio or a (least, greatest) pair of ratios."""
    cell = f"{r[0]:.2f}-{r[1]:.2f}×" if isinstance(r, tuple) else f"{r:.2f}×"
    return f"| {what} | {cell} | `{cmd}` |"


def span(xs):
    return (min(xs), max(xs))


def readme_block():
    """The README's one short table: the headline ratios of each comparison (the full
    tables are in docs/performance.md)."""
    out = ["| comparison | peer time / scanray time (> 1: scanray is faster) | reproduce |",
           "|---|---:|---|"]
    raster = results.load("raster")
    if raster:
        rows = {label: (s, p) for label, s, p in raster_rows(raster)}
        for label in ["2000 random lines, 1024² (aliased hairline)", "500 random circles, 1024²",
                      "aliased 10-gon NonZero 256²", "AA 10-gon NonZero 256²"]:
            s, p = rows.get(label, (None, {}))
            ts = p.get("tiny-skia")
            if s and ts:
                out.append(readme_row(f"{label} vs tiny-skia", ts / s, "python3 bench/raster.py"))
            vc = p.get("vello_cpu")
            if s and vc and label.startswith("AA "):
                out.append(readme_row(f"{label} vs vello_cpu 0.5", vc / s, "python3 bench/raster.py"))
    pov = results.load("povray")
    if pov:
        one = [r for r in pov["rows"] if r["threads"] == 1]
        if one:
            size = max(r["width"] * r["height"] for r in one)
            big = [r for r in one if r["width"] * r["height"] == size]
            out.append(readme_row(
                f"ray tracing vs POV-Ray 3.7, {big[0]['width']}×{big[0]['height']}, 1 thread, "
                f"{len(big)} example scenes",
                span([r["povray_wall"] / r["scanray_wall"] for r in big]),
                "python3 bench/vs_povray.py"))
    emb = results.load("embree")
    if emb:
        out.append(readme_row(
            "ray queries vs Embree, 1 thread, bunny and armadillo, primary/incoherent/shadow",
            span([r["scanray_1t"] / r["embree_1t"] for r in emb["rays"]]),
            "python3 bench/vs_embree.py"))
    ac = results.load("accel")
    if ac:
        for peer, keys in [("tinybvh", ("tinybvh BVH8_CPU SAH", "tinybvh BVH8_CPU HQ")),
                           ("obvhs", ("obvhs CWBVH",))]:
            rs = [min(t[k] for k in keys if k in t) / t["batch"] for t in ac["groups"].values()
                  if "batch" in t and any(k in t for k in keys)]
            if rs:
                out.append(readme_row(f"ray queries vs {peer} (Rust, 1 thread, bunny, primary and "
                                      "incoherent)", span(rs), "python3 bench/accel.py"))
    rv = results.load("resvg")
    if rv:
        t = rv["total"]
        out.append(readme_row(f"SVG to PNG vs resvg 0.48, whole processes, {t['files']} files of "
                              "its test suite", t["resvg_s"] / t["scanray_s"],
                              "python3 bench/vs_resvg.py"))
        ip = rv.get("in_process")
        if ip:
            t = ip["total"]
            out.append(readme_row(f"SVG parse and render vs resvg 0.48, in one process, "
                                  f"{t['files']} files of its test suite",
                                  t["resvg_s"] / t["scanray_s"], "python3 bench/vs_resvg.py"))
    py = results.load("python")
    if py:
        cmd = ".venv/bin/python bench/vs_python.py"
        rows = py["rows"]
        draw = [r for r in rows if r["section"] == "draw" and r["peer"] == "skimage"]
        if draw:
            out.append(readme_row("Python `scanray.draw` vs `skimage.draw` (7 cases)",
                                  span([r["peer_ns"] / r["scanray_ns"] for r in draw]), cmd))
        for r in rows:
            if r["section"] == "fill" and r["case"] == "fill star 256^2, antialiased":
                out.append(readme_row(f"Python AA polygon fill 256² vs {r['peer']}",
                                      r["peer_ns"] / r["scanray_ns"], cmd))
        rays = [r for r in rows if r["section"] == "rays" and r["peer"] == "embreex"
                and "1 thread" in r["case"]]
        if rays:
            out.append(readme_row("Python `scanray.Mesh.intersect` vs embreex, 1 thread",
                                  span([r["peer_ns"] / r["scanray_ns"] for r in rays]), cmd))
    return "\n".join(out)


def with_readme_block(text):
    begin, end = "<!-- perf:begin -->", "<!-- perf:end -->"
    a, b = text.index(begin) + len(begin), text.index(end)
    return text[:a] + "\n" + readme_block() + "\n" + text[b:]


def _ms(sec):
    return f"{sec * 1e3:.1f} ms"


def distributed_measured(run):
    """The measured tables of docs/distributed.md, from bench/results/distributed.json."""
    out = [f"Machine: {machine_line(run)}. Scene: `{run['scene']}` at "
           f"{run['width']}×{run['height']}, {run['samples']} spp; best of {run['repeats']}.", "",
           "| tile | tiles | one tile in process | one tile as a task | single-task overhead "
           "| image in process | image on 1 worker | amortized overhead per tile | tile result |",
           "|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in run["tiles"]:
        out.append(f"| {r['tile']} | {r['tiles']} | {_ms(r['tile_in_process_s'])} | "
                   f"{_ms(r['tile_as_task_s'])} | {r['single_task_overhead_ms']:.1f} ms | "
                   f"{r['image_in_process_s']:.3f} s | {r['image_distributed_s']:.3f} s | "
                   f"{r['amortized_overhead_per_tile_ms']:.1f} ms | "
                   f"{r['result_bytes'] // 1024} KiB |")
    b = run["bytes"]
    out += ["", f"No-op task (the scheduler's cost per task, on 1 worker): "
            f"{run['empty_task_ms']:.2f} ms.", "",
            "| what travels | bytes |", "|---|---:|",
            f"| a tile task's arguments (scene spec with its TOML text, region) | "
            f"{b['tile_task_args']:,} |",
            f"| of which the scene's TOML text | {b['scene_toml']:,} |",
            f"| a tile's result, per pixel | {b['tile_result_per_pixel']} |",
            f"| the mesh plugin ({b['mesh_triangles']:,}-triangle bunny), once per worker | "
            f"{b['mesh_plugin_once_per_worker']:,} |",
            f"| a ray task's arguments ({b['rays_per_task']:,} float64 rays) | "
            f"{b['ray_task_args_float64']:,} |",
            f"| a ray task's result (t, prim, u, v) | {b['ray_result']:,} |", ""]
    ry = run["rays"]
    out += [f"Rays: {ry['rays']:,} random rays against the bunny, chunk {ry['chunk']:,}: "
            f"{ry['in_process_s']:.3f} s in process (1 thread), {ry['distributed_s']:.3f} s on "
            f"1 worker ({ry['overhead_per_chunk_ms']:.0f} ms per chunk).", "",
            f"Scaling (tile {run['scaling']['tile']}), the four runs interleaved:", "",
            "| run | time | speed-up |", "|---|---:|---:|"]
    for r in run["scaling"]["rows"]:
        what = (f"in process, {r['n']} thread{'s' if r['n'] > 1 else ''}"
                if r["mode"] == "in process" else f"{r['n']} worker{'s' if r['n'] > 1 else ''}")
        out.append(f"| {what} | {r['seconds']:.3f} s | {r['speedup']:.2f}× |")
    return out


def distributed_model(run):
    """The speed-up model's inputs and table, computed by bench/distributed.py."""
    m = run["model"]
    rows = m["rows"]
    first = rows[0]
    out = [f"Inputs: c from the {run['width']}² in-process time; "
           f"o = {first['overhead_s'] * 1e3:.2f} ms, s = {first['scheduler_s'] * 1e3:.2f} ms, "
           f"L = {first['latency_s'] * 1e3:.1f} ms, "
           f"B = {m['bandwidth_bytes_per_s'] / 1e9:.2f} GB/s.", ""]
    workloads = []
    for r in rows:
        if r["workload"] not in workloads:
            workloads.append(r["workload"])
    counts = sorted({r["workers"] for r in rows})
    out += ["| workload | N | c per task | b per task | "
            + " | ".join(f"P = {p}" for p in counts) + " |",
            "|---|---:|---:|---:|" + "---:|" * len(counts)]
    for w in workloads:
        rs = {r["workers"]: r for r in rows if r["workload"] == w}
        r0 = rs[counts[0]]
        cells = [f"{rs[p]['speedup']:.1f}× ({rs[p]['seconds']:.1f} s)" for p in counts]
        out.append(f"| {w} | {r0['tasks']} | {r0['task_compute_s'] * 1e3:.0f} ms | "
                   f"{r0['result_bytes'] / 1e6:.2f} MB | " + " | ".join(cells) + " |")
    return out


def with_block(text, name, lines):
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    a, b = text.index(begin) + len(begin), text.index(end)
    return text[:a] + "\n" + "\n".join(lines) + "\n" + text[b:]


def distributed_md(text):
    run = results.load("distributed")
    if run is None:
        return text
    text = with_block(text, "distributed-measured", distributed_measured(run))
    return with_block(text, "distributed-model", distributed_model(run))


def main():
    check = "--check" in sys.argv
    targets = {
        os.path.join(ROOT, "docs", "performance.md"): lambda old: performance_md(),
        os.path.join(ROOT, "README.md"): with_readme_block,
        os.path.join(ROOT, "docs", "distributed.md"): distributed_md,
    }
    stale = []
    for path, make in targets.items():
        old = open(path).read() if os.path.exists(path) else ""
        new = make(old)
        if new != old:
            stale.append(os.path.relpath(path, ROOT))
            if not check:
                with open(path + ".tmp", "w") as f:
                    f.write(new)
                os.replace(path + ".tmp", path)
    if check and stale:
        print("out of date:", ", ".join(stale))
        return 1
    print(("would rewrite: " if check else "rewrote: ") + (", ".join(stale) or "nothing"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
