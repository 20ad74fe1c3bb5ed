"""Where the benchmark scripts leave their numbers: bench/results/<name>.json.

Every script in bench/ calls `save(name, command, data)` at the end of a run; `report.py`
turns the files into the tables of docs/performance.md and the README, so no figure in the
docs is typed by hand. A file holds one run: the command that produced it, the machine it ran
on (CPU model, logical CPUs) and the script's own rows.
"""
import json
import os
import platform

HERE = os.path.dirname(os.path.abspath(__file__))
DIR = os.path.join(HERE, "results")


def machine():
    model = platform.processor() or "unknown CPU"
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return {"cpu": model, "logical_cpus": os.cpu_count(), "os": platform.system()}


def save(name, command, data):
    """Write one run's results atomically (a temporary sibling, then a rename)."""
    os.makedirs(DIR, exist_ok=True)
    path = os.path.join(DIR, name + ".json")
    tmp = path + ".tmp"
    with open(tmp, "w") as f:
        json.dump({"command": command, "machine": machine(), **data}, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(tmp, path)
    print(f"results written to {os.path.relpath(path)}")
    return path


def load(name):
    """One run's results, or None when that benchmark has not been run."""
    path = os.path.join(DIR, name + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)
