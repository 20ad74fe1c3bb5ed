#!/usr/bin/env python3
"""Render examples/scenes with scanray and POV-Ray 3.7 and compare time and pixels.

Usage: python3 bench/vs_povray.py [--sizes 640x480,2560x1920] [--repeat N] [--scenes a,b]
                                  [--threads 1,0]
SCANRAY_BIN=path/to/scanray skips the cargo build.

Installs what is missing: POV-Ray with `apt-get update && apt-get install -y povray`,
Pillow and numpy with pip. Builds scanray in release mode with cargo.

Each scanray scene is converted to POV-Ray SDL with this mapping:
  k_a -> finish ambient, with global ambient_light = the scene's I_a
  k_d -> diffuse, brilliance 1;  k_s -> phong;  n -> phong_size;  k_r -> reflection
  k_t, ior -> pigment transmit k_t with interior { ior }, ambient and diffuse divided by
              (1 - k_t) (POV-Ray scales them by it); for the image comparison only, an
              opaque no_image no_reflection copy of each transmissive object makes it cast
              the contract's full shadow
  assumed_gamma 1.0, antialiasing off, lights without fading (POV-Ray's default),
  max_trace_level = max_depth + 1 (POV counts the camera ray as level 1), adc_bailout 0.
POV-Ray is left-handed, so every point and vector is mirrored in x (x -> -x); the
camera is then the standard `right x*aspect, up y` one with the same vertical fov (POV's
`angle` is horizontal: 2 atan(tan(fov/2) aspect)).

Times are whole-process wall times and CPU times (user + sys; the minimum of --repeat
runs), single-threaded (POV-Ray +WT1, scanray --threads 1) and on all threads. The image difference is
measured at the first size, on the 8-bit sRGB PNGs: the mean absolute difference per
channel (in 1/255 units) and the share of pixels with any channel off by more than 8/255.
"""

import argparse
import math
import os
import resource
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def ensure_tools():
    if shutil.which("povray") is None:
        print("installing povray with apt-get ...", file=sys.stderr)
        subprocess.run(["apt-get", "update"], check=True)
        subprocess.run(["apt-get", "install", "-y", "povray"], check=True,
                       env=dict(os.environ, DEBIAN_FRONTEND="noninteractive"))
    try:
        import numpy  # noqa: F401
        import PIL  # noqa: F401
    except ImportError:
        subprocess.run([sys.executable, "-m", "pip", "install", "pillow", "numpy"], check=True)


def build_scanray():
    if os.environ.get("SCANRAY_BIN"):
        return os.environ["SCANRAY_BIN"]
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    subprocess.run(["cargo", "build", "--release", "-p", "scanray"], cwd=ROOT, check=True)
    return os.path.join(target, "release", "scanray")


def v(p):
    """A point or vector mirrored into POV-Ray's left-handed frame."""
    return "<%r, %r, %r>" % (-float(p[0]), float(p[1]), float(p[2]))


def rgb(c):
    return "rgb <%r, %r, %r>" % tuple(float(x) for x in c)


MATERIAL_DEFAULTS = dict(ambient=0.1, diffuse=0.6, specular=0.0, shininess=40.0,
                         reflect=0.0, transmit=0.0, ior=1.0)


def to_pov(scene, width, height, shadow_copies=False):
    cam = scene["camera"]
    img = scene["image"]
    world = scene.get("world", {})
    aspect = width / height
    hfov = math.degrees(2 * math.atan(math.tan(math.radians(cam["fov"]) / 2) * aspect))
    out = ["#version 3.7;"]
    out.append("global_settings { assumed_gamma 1.0 ambient_light %s max_trace_level %d "
               "adc_bailout 0 }" % (rgb(world.get("ambient", [1, 1, 1])),
                                    img.get("max_depth", 5) + 1))
    out.append("background { %s }" % rgb(world.get("background", [0, 0, 0])))
    out.append("camera { perspective location %s look_at %s sky %s up y right x*%r angle %r }"
               % (v(cam["eye"]), v(cam["look_at"]), v(cam["up"]), aspect, hfov))
    for name, m in scene.get("materials", {}).items():
        m = dict(MATERIAL_DEFAULTS, **m)
        c = [float(x) for x in m["color"]]
        kt = m["transmit"]
        pigment = ("rgbt <%r, %r, %r, %r>" % (*c, kt)) if kt else rgb(c)
        # POV-Ray scales a surface's own ambient and diffuse by (1 - transmit); undo that.
        keep = 1.0 / (1.0 - kt) if 0 < kt < 1 else 1.0
        out.append("#declare M_%s = material { texture { pigment { %s } finish { ambient %r "
                   "diffuse %r brilliance 1 phong %r phong_size %r specular 0 reflection { %r } } } "
                   "interior { ior %r } }"
                   % (name, pigment, m["ambient"] * keep, m["diffuse"] * keep, m["specular"],
                      m["shininess"], m["reflect"], m["ior"]))
    # A directional light becomes a parallel light far up-stream of the scene.
    for l in scene.get("lights", []):
        if l["type"] == "point":
            out.append("light_source { %s color %s }" % (v(l["position"]), rgb(l["color"])))
        else:
            d = [float(x) for x in l["direction"]]
            n = math.sqrt(sum(x * x for x in d))
            far = [-x / n * 1e5 for x in d]
            out.append("light_source { %s color %s parallel point_at <0, 0, 0> }"
                       % (v(far), rgb(l["color"])))
    # The contract's transmissive objects cast full shadows; POV-Ray's let light through.
    # With shadow_copies, an opaque copy that only shadow rays see (no_image no_reflection)
    # casts them. Timings use the scene without copies (less work for POV-Ray); the image
    # comparison uses the copies, so it compares the same light transport.
    transmissive = {n for n, m in scene.get("materials", {}).items() if m.get("transmit", 0)}
    objects = []
    for o in scene.get("objects", []):
        objects.append((o, "material { M_%s }" % o["material"]))
        if shadow_copies and o["material"] in transmissive:
            objects.append((o, "pigment { rgb 0 } no_image no_reflection"))
    for o, mat in objects:
        t = o["type"]
        if t == "sphere":
            out.append("sphere { %s, %r %s }" % (v(o["center"]), float(o["radius"]), mat))
        elif t == "plane":
            if "coefficients" in o:
                a, b, c, d = (float(x) for x in o["coefficients"])
            else:
                a, b, c = (float(x) for x in o["normal"])
                d = sum(float(n) * float(p) for n, p in zip(o["normal"], o["point"]))
            n = math.sqrt(a * a + b * b + c * c)
            out.append("plane { %s, %r %s }" % (v([a / n, b / n, c / n]), d / n, mat))
        elif t == "triangle":
            out.append("triangle { %s %s }" % (", ".join(v(p) for p in o["vertices"]), mat))
        elif t == "polygon":
            pts = o["vertices"] + [o["vertices"][0]]
            out.append("polygon { %d, %s %s }" % (len(pts), ", ".join(v(p) for p in pts), mat))
        elif t == "box":
            lo, hi = v(o["min"]), v(o["max"])
            out.append("box { %s, %s %s }" % (lo, hi, mat))
        else:
            raise SystemExit("vs_povray: no POV-Ray mapping for object type %r" % t)
    return "\n".join(out) + "\n"


def wall(cmd, repeat):
    """(wall seconds, CPU seconds = user + sys of the child), each the minimum of `repeat`
    runs. CPU time is reported too because on a shared machine wall time mostly measures
    the other load."""
    best, best_cpu = math.inf, math.inf
    for _ in range(repeat):
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - t0)
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        best_cpu = min(best_cpu, cpu)
    return best, best_cpu


def pov_cmd(pov_file, out_png, w, h, threads):
    cmd = ["povray", "+I" + pov_file, "+O" + out_png, "+FN8", "+W%d" % w, "+H%d" % h,
           "-A", "-D", "-P", "+Q9", "-GA", "Output_Alpha=off"]
    if threads:
        cmd.append("+WT%d" % threads)
    return cmd


def ray_cmd(bin_path, toml, out_png, w, h, threads):
    cmd = [bin_path, "render", toml, "-o", out_png, "--width", str(w), "--height", str(h),
           "--quiet"]
    if threads:
        cmd += ["--threads", str(threads)]
    return cmd


def image_diff(a_png, b_png):
    import numpy as np
    from PIL import Image
    a = np.asarray(Image.open(a_png).convert("RGB"), dtype=np.int16)
    b = np.asarray(Image.open(b_png).convert("RGB"), dtype=np.int16)
    d = np.abs(a - b)
    return float(d.mean()), float((d.max(axis=2) > 8).mean() * 100)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="640x480,2560x1920")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--scenes", default="")
    ap.add_argument("--threads", default="1,0", help="thread counts to run; 0 = all threads")
    ap.add_argument("--keep", default="", help="folder to keep the PNGs and .pov files in")
    args = ap.parse_args()
    ensure_tools()
    scanray = build_scanray()
    scene_dir = os.path.join(ROOT, "examples", "scenes")
    names = sorted(f[:-5] for f in os.listdir(scene_dir) if f.endswith(".toml"))
    if args.scenes:
        names = [n for n in names if n in args.scenes.split(",")]
    sizes = [tuple(int(x) for x in s.split("x")) for s in args.sizes.split(",")]
    work = args.keep or tempfile.mkdtemp(prefix="vs_povray-")
    os.makedirs(work, exist_ok=True)
    ncpu = os.cpu_count()
    ver = subprocess.run(["povray", "--version"], capture_output=True, text=True)
    ver = next((l for l in (ver.stdout + ver.stderr).splitlines() if l.startswith("POV-Ray")), "?")
    print("machine: %d logical CPUs; %s; scanray %s" % (ncpu, ver, scanray))
    print()
    print("| scene | size | threads | POV-Ray wall s | scanray wall s | wall ratio "
          "| POV-Ray CPU s | scanray CPU s | CPU ratio |")
    print("|---|---|---|---:|---:|---:|---:|---:|---:|")
    diffs = {}
    rows = []
    for name in names:
        toml = os.path.join(scene_dir, name + ".toml")
        with open(toml, "rb") as f:
            scene = tomllib.load(f)
        for (w, h) in sizes:
            pov = os.path.join(work, "%s_%dx%d.pov" % (name, w, h))
            with open(pov, "w") as f:
                f.write(to_pov(scene, w, h))
            for threads in [int(t) for t in args.threads.split(",")]:
                p_png = os.path.join(work, "%s_%dx%d_pov.png" % (name, w, h))
                s_png = os.path.join(work, "%s_%dx%d_scanray.png" % (name, w, h))
                tp = wall(pov_cmd(pov, p_png, w, h, threads), args.repeat)
                ts = wall(ray_cmd(scanray, toml, s_png, w, h, threads), args.repeat)
                label = "1" if threads else "all (%d)" % ncpu
                print("| %s | %dx%d | %s | %.2f | %.2f | %.2fx | %.2f | %.2f | %.2fx |"
                      % (name, w, h, label, tp[0], ts[0], tp[0] / ts[0], tp[1], ts[1],
                         tp[1] / max(ts[1], 1e-9)), flush=True)
                rows.append(dict(scene=name, width=w, height=h, threads=threads or ncpu,
                                 povray_wall=tp[0], scanray_wall=ts[0],
                                 povray_cpu=tp[1], scanray_cpu=ts[1]))
                if (w, h) == sizes[0] and threads == 1:
                    if any(m.get("transmit", 0) for m in scene.get("materials", {}).values()):
                        # re-render POV-Ray with the shadow copies for the comparison
                        cmp_pov = pov[:-4] + "_compare.pov"
                        with open(cmp_pov, "w") as f:
                            f.write(to_pov(scene, w, h, shadow_copies=True))
                        wall(pov_cmd(cmp_pov, p_png, w, h, threads), 1)
                    diffs[name] = image_diff(p_png, s_png)
    print()
    print("| scene | mean abs diff (/255) | pixels > 8/255 |")
    print("|---|---:|---:|")
    for name, (mean, share) in diffs.items():
        print("| %s | %.2f | %.2f%% |" % (name, mean, share))
    print("\nimages and .pov files in", work)
    if not args.scenes:
        sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
        import results
        cmd = "python3 bench/vs_povray.py" + "".join(
            f" --{k} {v}" for k, v in [("sizes", args.sizes), ("threads", args.threads),
                                       ("repeat", args.repeat)]
            if v != ap.get_default(k))
        results.save("povray", cmd, {"povray": ver, "rows": rows,
                                     "diffs": {k: dict(mean=m, share=s) for k, (m, s) in diffs.items()}})


if __name__ == "__main__":
    main()
